//! Scratch folders and output files as text, for tests.

use std::path::{Path, PathBuf};

/// A fresh, empty folder `solar-uav-<prefix>-<pid>-<name>` under the temp
/// dir (emptied first if a run before left one).
pub fn scratch_dir(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("solar-uav-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A file's text (panics naming the file).
pub fn read_text(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The CSV without its last column (a sweep CSV's measured computation
/// time), lines joined by `\n` with no final one.
pub fn without_last_column(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The CSV without its last two columns (`sweep_k_summary.csv`'s measured
/// computation times), lines joined by `\n` with no final one.
pub fn without_last_two_columns(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplitn(3, ',').last().unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
}
