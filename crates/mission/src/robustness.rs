//! One entry point per input reader, fed arbitrary bytes by the cargo-fuzz
//! targets (`fuzz/`) and, in plain `cargo test`, by the regression test over
//! the committed corpus and crash inputs (`tests/fuzz_regressions.rs`). Each
//! must return for every input — an error is fine, a panic, a hang or an
//! allocation the input does not justify is a bug — and each checks the
//! reader's invariants on what it accepts (round trips), panicking if one
//! breaks, so that the fuzzer reports it.

use solar_uav_world::esri_ascii::{read_esri_ascii, read_esri_ascii_header, write_esri_ascii};

use crate::outputs::{read_controls_csv, read_trajectory_csv, write_controls_csv};
use crate::scenario::{Scenario, TerrainSource};

/// Largest synthetic grid [nodes] whose world the scenario entry point also builds.
pub const WORLD_CHECK_MAX_NODES: f64 = 4096.0;
/// Largest d_s [m] for which the scenario entry point also builds the world
/// (the depot's brute-force clearance check costs O(d_s²)).
pub const WORLD_CHECK_MAX_SAFETY_DISTANCE_M: f64 = 200.0;

/// The scenario parser and validator. An accepted scenario must print as TOML
/// that parses back to an equal scenario; a small synthetic one also has its
/// world built (terrain checks, depot clearance).
pub fn scenario_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = Scenario::from_toml_str_validated(text, "fuzz.toml") else {
        return;
    };
    let printed = s.to_toml_string();
    let back = Scenario::from_toml_str_validated(&printed, "printed.toml").unwrap_or_else(|e| {
        panic!("a validated scenario prints as TOML that is refused: {e}\n{printed}")
    });
    assert_eq!(back, s, "the printed scenario parses back to another one");
    if s.terrain.source != TerrainSource::Synthetic
        || s.mission.safety_distance_m > WORLD_CHECK_MAX_SAFETY_DISTANCE_M
    {
        return;
    }
    if let Some(t) = &s.terrain.synthetic {
        let nodes = (t.width_m / t.cell_size_m + 1.0) * (t.depth_m / t.cell_size_m + 1.0);
        if nodes <= WORLD_CHECK_MAX_NODES {
            let _ = crate::world::build_world(&s, "fuzz.toml");
        }
    }
}

/// The ESRI ASCII grid reader. An accepted grid has a header the header-only
/// reader agrees with, and writes and reads back to the same heights.
pub fn esri_ascii(data: &[u8]) {
    let header = read_esri_ascii_header(data);
    let Ok(field) = read_esri_ascii(data) else {
        return;
    };
    let header =
        header.unwrap_or_else(|e| panic!("the header reader refuses an accepted grid: {e}"));
    assert_eq!(
        (header.ncols, header.nrows, header.cell_size_m),
        (field.ncols(), field.nrows(), field.cell_size_m())
    );
    let mut bytes = Vec::new();
    if write_esri_ascii(&field, &mut bytes).is_err() {
        return; // a height equal to the writer's NODATA value, refused by design
    }
    let back = read_esri_ascii(bytes.as_slice())
        .unwrap_or_else(|e| panic!("a written grid is refused: {e}"));
    assert_eq!(back.heights_m(), field.heights_m());
    assert_eq!((back.ncols(), back.nrows()), (field.ncols(), field.nrows()));
}

/// The `controls.csv` reader. Accepted controls write and read back equal.
pub fn controls_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(segments) = read_controls_csv(text, "controls.csv") else {
        return;
    };
    let mut bytes = Vec::new();
    write_controls_csv(&mut bytes, &segments).expect("writing to memory");
    let again = read_controls_csv(std::str::from_utf8(&bytes).expect("UTF-8"), "again.csv")
        .unwrap_or_else(|e| panic!("written controls are refused: {e}"));
    assert_eq!(again, segments);
}

/// The `trajectory.csv` reader.
pub fn trajectory_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(samples) = read_trajectory_csv(text, "trajectory.csv") {
        assert!(samples
            .iter()
            .all(|s| s.t_s.is_finite() && s.energy_wh.is_finite()));
    }
}

/// The `summary.json` reader of `validate` (JSON, its `scenario` key, the values).
pub fn summary_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = crate::summary_reader::read_summary_scenario(text, "summary.json") {
        assert!(s.validate("again").is_ok());
    }
}

/// The entry point of a fuzz target by its name (the folder names under
/// `fuzz/corpus/` and `tests/fuzz_regressions/`).
pub fn entry_point(target: &str) -> Option<fn(&[u8])> {
    Some(match target {
        "scenario_toml" => scenario_toml,
        "esri_ascii" => esri_ascii,
        "controls_csv" => controls_csv,
        "trajectory_csv" => trajectory_csv,
        "summary_json" => summary_json,
        _ => return None,
    })
}

/// Every fuzz target, by name.
pub const TARGETS: [&str; 5] = [
    "scenario_toml",
    "esri_ascii",
    "controls_csv",
    "trajectory_csv",
    "summary_json",
];
