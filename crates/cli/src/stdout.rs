//! Standard output that a closed pipe (`solar-uav scenario | head`) ends
//! quietly with success instead of a panic.

/// Writes `text` to standard output; a closed pipe exits with success.
pub fn write_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

/// `println!` through [`write_stdout`].
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::stdout::write_stdout(&format!("{}\n", format_args!($($arg)*)))
    };
}
