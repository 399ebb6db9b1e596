//! Helpers shared by the sweep tests (`sweep_and_report.rs`, `sweep_shards.rs`):
//! the binary, scratch folders, the small test scenario, and the CSVs
//! without their measured-time columns.
#![allow(dead_code)] // each test file uses its own subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `solar-uav` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_solar-uav"))
}

/// A fresh, empty folder `solar-uav-<prefix>-<pid>-<name>` under the temp dir.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("solar-uav-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Standard output and standard error, as text.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A file's text (panics naming the file).
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A 12 km × 12 km plateau with one peak and two sites, clouds off, 4 h horizon, K = 120.
pub fn small_scenario(dir: &Path) -> PathBuf {
    let mut s = solar_uav_testkit::fixtures::small_plateau();
    s.planner.k = 120;
    let p = dir.join("small.toml");
    std::fs::write(&p, s.to_toml_string()).unwrap();
    p
}

/// The CSV without its last column (the measured computation time).
pub fn without_time(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `sweep_k_summary.csv` without its two measured-time columns.
pub fn without_two(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplitn(3, ',').last().unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Both sweeps' outputs in `got` equal those in `want`: `sweep_k.csv` and
/// `sweep_start_time.csv` but for their measured time column, `sweep_k_summary.csv`
/// but for its two, `sweep_start_time_summary.csv` byte for byte (it has no
/// measured column); and `got` holds both figures.
pub fn assert_same_sweep_outputs(got: &Path, want: &Path) {
    assert_eq!(
        without_time(&read(&got.join("sweep_k.csv"))),
        without_time(&read(&want.join("sweep_k.csv")))
    );
    assert_eq!(
        without_two(&read(&got.join("sweep_k_summary.csv"))),
        without_two(&read(&want.join("sweep_k_summary.csv")))
    );
    assert_eq!(
        without_time(&read(&got.join("sweep_start_time.csv"))),
        without_time(&read(&want.join("sweep_start_time.csv")))
    );
    assert_eq!(
        read(&got.join("sweep_start_time_summary.csv")),
        read(&want.join("sweep_start_time_summary.csv"))
    );
    for name in [
        "fig12_k.png",
        "fig12_k.svg",
        "fig13_start_time.png",
        "fig13_start_time.svg",
    ] {
        assert!(got.join(name).exists(), "{name}");
    }
}
