#![warn(missing_docs)]
//! Layer 2 of solar-uav: the world the UAV flies in.
//!
//! Terrain height fields and their readers, the Euclidean clearance of eq. (3),
//! the terrain shadow (line-of-sight indicator `l` of eq. (4)), and site
//! neighbourhoods (eq. (2)). Frames and conventions are in `docs/MODEL.md`.

/// Implements `Debug` for a type whose stored values are too many to print,
/// as `Type { name: value, … }` over the summary fields given: `this` names
/// `&self` in the value expressions.
macro_rules! summary_debug {
    ($ty:ident, |$this:ident| { $($name:ident: $value:expr),+ $(,)? }) => {
        impl std::fmt::Debug for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                let $this = self;
                f.debug_struct(stringify!($ty))
                    $(.field(stringify!($name), &$value))+
                    .finish()
            }
        }
    };
}

pub mod clearance;
pub mod dem;
pub mod error;
pub mod esri_ascii;
pub mod geodesy;
pub mod height_field;
pub mod neighbourhood;
pub mod shadow;
pub mod synthetic;
pub mod tile_maxima;

pub use clearance::ClearanceMap;
pub use error::WorldError;
pub use height_field::HeightField;
pub use shadow::{LowestLitAltitudeMap, ShadowCache};
