//! The bundled font: DejaVu Sans (Debian package `fonts-dejavu-core` 2.37,
//! Bitstream Vera licence with public-domain DejaVu changes; see
//! `vendor/fonts/DejaVu-copyright.txt`), registered with plotters as
//! `sans-serif` so that no system font is needed.

use std::sync::Once;

/// DejaVu Sans, as shipped.
pub static DEJAVU_SANS: &[u8] = include_bytes!("../vendor/fonts/DejaVuSans.ttf");

/// Font family every plot uses.
pub const FAMILY: &str = "sans-serif";

/// Registers the bundled font with plotters (once; later calls do nothing).
pub fn ensure_registered() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font (checked by the test below).
        let _ =
            plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, DEJAVU_SANS);
    });
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_bundled_font_registers() {
        assert!(plotters::style::register_font(
            "test-family",
            plotters::style::FontStyle::Normal,
            super::DEJAVU_SANS
        )
        .is_ok());
    }
}
