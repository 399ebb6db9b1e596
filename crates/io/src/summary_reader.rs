//! Reading back a plan for `solar-uav validate`, `export` and `replan`: the
//! tour folder `DIR/METHOD` and `summary.json` beside it, the JSON itself,
//! its `scenario` key as a [`Scenario`], that scenario's values, and the
//! start of a re-planned tour. Every error is one line naming the file, the
//! key and what was expected.

use std::path::{Path, PathBuf};

use solar_uav_model::kinematics::State;
use solar_uav_plan::{Method, MethodSet};
use solar_uav_scenario::Scenario;
use solar_uav_setup::AirStart;

/// A tour folder `DIR/METHOD` that `solar-uav plan --out DIR` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct TourFolder {
    /// `DIR/summary.json`.
    pub summary_path: PathBuf,
    /// The method the folder is named after.
    pub method: Method,
}

/// Checks that `tour_dir` names a tour folder of a plan: its last component
/// a method's name, the folder there, and `summary.json` beside it; each
/// error one line with the path and the form expected.
pub fn tour_folder(tour_dir: &Path) -> Result<TourFolder, String> {
    let shown = tour_dir.display();
    let form = format!(
        "allowed: a tour folder DIR/METHOD that `solar-uav plan --out DIR` wrote, METHOD one of {} (e.g. out/fastest)",
        MethodSet::all().names().replace(',', ", ")
    );
    let name = tour_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let Some(method) = Method::from_name(&name) else {
        return Err(format!("{shown}: not a method's folder; {form}"));
    };
    if !tour_dir.is_dir() {
        return Err(format!("{shown}: no such folder; {form}"));
    }
    let parent = match tour_dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let summary_path = parent.join("summary.json");
    if !summary_path.is_file() {
        return Err(format!(
            "{}: no such file beside {shown}; {form}",
            summary_path.display()
        ));
    }
    Ok(TourFolder {
        summary_path,
        method,
    })
}

/// Largest input file `validate` reads [bytes]: `summary.json`, `controls.csv`
/// or `trajectory.csv` (a 48 h tour sampled every second gives about 30 MB of
/// trajectory).
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Longest tour `validate` re-simulates [s]: the largest planning horizon (48 h).
pub const MAX_TOUR_DURATION_S: f64 = 48.0 * 3600.0;

/// Parses `summary.json` text and returns its validated scenario (that of a
/// re-planned tour, the summary having a `replan` object, may have no site
/// left). `file` names it in errors.
pub fn read_summary_scenario(text: &str, file: &str) -> Result<Scenario, String> {
    let summary: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("{file}: not JSON: {e}"))?;
    let Some(value) = summary.get("scenario") else {
        return Err(format!(
            "{file}: key \"scenario\" is missing; expected the summary.json written by `solar-uav plan`"
        ));
    };
    let scenario: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        format!(
            "{file}: key \"scenario.{path}\": not a scenario: {}",
            e.inner()
        )
    })?;
    let shown = format!("{file} (scenario)");
    if summary.get("replan").is_some() {
        scenario.validate_rest_of_mission(&shown)
    } else {
        scenario.validate(&shown)
    }
    .map_err(|e| e.to_string())?;
    Ok(scenario)
}

/// The start of the tour a `summary.json` describes: `None` for a tour from
/// the depot; for a re-planned tour (the summary has a `replan` object) its
/// `initial_state` (`x_m`, `y_m`, `z_m`, `theta_rad`, `psi_rad`, `energy_wh`),
/// written with every digit, so the tour is re-simulated from exactly where it
/// was planned from. `file` names the summary in errors.
pub fn read_summary_air_start(text: &str, file: &str) -> Result<Option<AirStart>, String> {
    let summary: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("{file}: not JSON: {e}"))?;
    if summary.get("replan").is_none() {
        return Ok(None);
    }
    let number = |key: &str| -> Result<f64, String> {
        summary
            .get("initial_state")
            .and_then(|i| i.get(key))
            .and_then(serde_json::Value::as_f64)
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                format!(
                    "{file}: key \"initial_state.{key}\" is missing or not a finite number; expected the start of the re-planned tour (the summary has \"replan\")"
                )
            })
    };
    Ok(Some(AirStart {
        state: State {
            x_m: number("x_m")?,
            y_m: number("y_m")?,
            z_m: number("z_m")?,
            theta_rad: number("theta_rad")?,
            psi_rad: number("psi_rad")?,
        },
        energy_wh: number("energy_wh")?,
    }))
}

/// Reads a file `validate` needs as text, refusing one larger than
/// [`MAX_INPUT_BYTES`] before reading it. The error names the path.
pub fn read_input_file(path: &std::path::Path) -> Result<String, String> {
    let meta =
        std::fs::metadata(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!(
            "{}: cannot read: not a regular file",
            path.display()
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(format!(
            "{}: {} bytes; allowed: at most {MAX_INPUT_BYTES} bytes",
            path.display(),
            meta.len()
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{}: not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

#[cfg(test)]
mod tour_folder_tests {
    use super::*;

    #[test]
    fn a_tour_folder_is_named_after_a_method_exists_and_has_a_summary_beside_it() {
        let root =
            std::env::temp_dir().join(format!("solar-uav-tour-folder-{}", std::process::id()));
        let tour = root.join("fastest");
        std::fs::create_dir_all(&tour).unwrap();
        let e = tour_folder(Path::new("p")).unwrap_err();
        assert!(
            e.starts_with("p: not a method's folder; allowed: a tour folder DIR/METHOD"),
            "{e}"
        );
        assert!(e.contains("rrt, rrt_star, shortened, fastest"), "{e}");
        let e = tour_folder(&root.join("rrt")).unwrap_err();
        assert!(e.contains("rrt: no such folder"), "{e}");
        let e = tour_folder(&tour).unwrap_err();
        assert!(e.contains("summary.json: no such file beside"), "{e}");
        std::fs::write(root.join("summary.json"), "{}").unwrap();
        let f = tour_folder(&tour).unwrap();
        assert_eq!(f.method, Method::Fastest);
        assert_eq!(f.summary_path, root.join("summary.json"));
        // A bare method name is a folder in the current directory, its summary beside it.
        let e = tour_folder(Path::new("rrt_star")).unwrap_err();
        assert!(e.starts_with("rrt_star: no such folder"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
