//! Ground-station exports of a planned tour: QGroundControl `.plan`
//! ([`qgc_plan`]), `QGC WPL 110` waypoints ([`wpl`]), KML ([`kml`]) and
//! GeoJSON ([`geojson`]).
//!
//! Every format carries the same waypoints: the 1 s trajectory thinned
//! ([`thin::thin_path`]) so that every trajectory sample lies within
//! [`THINNING_TOLERANCE_M`] − [`CHORD_MARGIN_M`] of the straight legs between
//! waypoints; between two 1 s samples the flown arc leaves its chord by at
//! most V²/(8R) (0.11 m at 15 m/s on the 262 m circle of a 5° bank), so the
//! whole flown path is within [`THINNING_TOLERANCE_M`] = 50 m of the
//! waypoint legs. The first sample (the depot), every site entry (the first
//! sample inside its neighbourhood) and the last sample are always
//! waypoints. Positions are WGS 84 latitude and longitude of the local
//! frame's `(x, y)` and altitudes above mean sea level (the planner's `z`).

pub mod geojson;
pub mod kml;
pub mod qgc_plan;
pub mod thin;
pub mod wpl;

use std::path::{Path, PathBuf};

use serde_json::Value;
use solar_uav_world::geodesy::LocalFrame;

use crate::atomic::{write_atomically, WriteError};
use solar_uav_scenario::Scenario;

/// The stated largest distance [m] of the flown path from the exported legs.
pub const THINNING_TOLERANCE_M: f64 = 50.0;
/// What the thinning keeps in hand for the arcs between 1 s samples [m].
pub const CHORD_MARGIN_M: f64 = 0.5;

/// A waypoint of an export.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Time after the start [s].
    pub t_s: f64,
    /// Local frame position [m].
    pub local_m: [f64; 3],
    /// Latitude [deg].
    pub lat_deg: f64,
    /// Longitude [deg].
    pub lon_deg: f64,
    /// Altitude above mean sea level [m].
    pub alt_amsl_m: f64,
    /// Name of the goal entered here, if this is a visit.
    pub visit: Option<String>,
}

/// A named point (site or depot) for placemarks.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Name.
    pub name: String,
    /// `"site"` or `"depot"`.
    pub kind: &'static str,
    /// Latitude [deg].
    pub lat_deg: f64,
    /// Longitude [deg].
    pub lon_deg: f64,
    /// Altitude above mean sea level [m].
    pub alt_amsl_m: f64,
}

/// Everything the writers need.
#[derive(Debug, Clone, PartialEq)]
pub struct TourExport {
    /// Algorithm name (`rrt`, `rrt_star`, `shortened`).
    pub algorithm: String,
    /// Home: the depot.
    pub home: Mark,
    /// Sites in visiting order.
    pub sites: Vec<Mark>,
    /// Thinned waypoints, first = start at the depot.
    pub waypoints: Vec<Waypoint>,
    /// Airspeed [m/s].
    pub cruise_speed_m_s: f64,
    /// Samples of the 1 s trajectory the waypoints were thinned from.
    pub samples: usize,
    /// Largest distance of a trajectory sample from the waypoint legs [m].
    pub max_deviation_m: f64,
}

/// The export formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// QGroundControl `.plan` (JSON).
    Plan,
    /// `QGC WPL 110` text (`.waypoints`).
    Waypoints,
    /// KML.
    Kml,
    /// GeoJSON.
    Geojson,
}

impl ExportFormat {
    /// All formats.
    pub const ALL: [ExportFormat; 4] = [
        ExportFormat::Plan,
        ExportFormat::Waypoints,
        ExportFormat::Kml,
        ExportFormat::Geojson,
    ];

    /// The file name written in a tour folder.
    pub fn file_name(&self) -> &'static str {
        match self {
            ExportFormat::Plan => "tour.plan",
            ExportFormat::Waypoints => "tour.waypoints",
            ExportFormat::Kml => "tour.kml",
            ExportFormat::Geojson => "tour.geojson",
        }
    }

    /// Parses `plan`, `waypoints`, `kml` or `geojson`.
    pub fn parse(s: &str) -> Option<ExportFormat> {
        match s {
            "plan" => Some(ExportFormat::Plan),
            "waypoints" => Some(ExportFormat::Waypoints),
            "kml" => Some(ExportFormat::Kml),
            "geojson" => Some(ExportFormat::Geojson),
            _ => None,
        }
    }

    /// Writes `tour` in this format.
    pub fn write(&self, w: &mut dyn std::io::Write, tour: &TourExport) -> std::io::Result<()> {
        match self {
            ExportFormat::Plan => qgc_plan::write_qgc_plan(w, tour),
            ExportFormat::Waypoints => wpl::write_qgc_wpl(w, tour),
            ExportFormat::Kml => kml::write_kml(w, tour),
            ExportFormat::Geojson => geojson::write_geojson(w, tour),
        }
    }
}

/// Rounds to `decimals` places (so that files hold no float noise).
pub(crate) fn round_to(x: f64, decimals: i32) -> f64 {
    let f = 10f64.powi(decimals);
    (x * f).round() / f
}

fn mark(frame: &LocalFrame, name: &str, kind: &'static str, p: [f64; 3]) -> Result<Mark, String> {
    let (lat_deg, lon_deg) = frame
        .to_geographic(p[0], p[1])
        .ok_or_else(|| format!("{name}: ({}, {}) m has no geographic position", p[0], p[1]))?;
    Ok(Mark {
        name: name.to_string(),
        kind,
        lat_deg,
        lon_deg,
        alt_amsl_m: p[2],
    })
}

/// Builds the export of a tour: its 1 s trajectory `samples` (time [s] and
/// local position [m]), the entry times into its goals (`entries_s`, named by
/// `goal_names`: the sites in order, then the depot), the sites' positions
/// in order, the depot, the frame and the airspeed.
#[allow(clippy::too_many_arguments)]
pub fn build_tour_export(
    algorithm: &str,
    frame: &LocalFrame,
    samples: &[(f64, [f64; 3])],
    entries_s: &[f64],
    goal_names: &[String],
    sites: &[(String, [f64; 3])],
    depot_m: [f64; 3],
    cruise_speed_m_s: f64,
) -> Result<TourExport, String> {
    if samples.len() < 2 {
        return Err(format!(
            "{algorithm}: {} trajectory samples; a tour has at least 2",
            samples.len()
        ));
    }
    // Each entry at the sample nearest its time (entries happen at sample times).
    let mut visits: Vec<(usize, String)> = Vec::new();
    for (k, &t) in entries_s.iter().enumerate() {
        let i = samples
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 .0 - t).abs().total_cmp(&(b.1 .0 - t).abs()))
            .map(|(i, _)| i)
            .unwrap_or(0);
        let name = goal_names
            .get(k)
            .cloned()
            .unwrap_or_else(|| format!("goal {}", k + 1));
        visits.push((i, name));
    }
    let path: Vec<[f64; 3]> = samples.iter().map(|s| s.1).collect();
    let keep: Vec<usize> = visits.iter().map(|v| v.0).collect();
    let kept = thin::thin_path(&path, &keep, THINNING_TOLERANCE_M - CHORD_MARGIN_M);
    let max_deviation_m = thin::max_deviation_m(&path, &kept);
    let mut waypoints = Vec::with_capacity(kept.len());
    for &i in &kept {
        let (t_s, p) = samples[i];
        let m = mark(frame, "waypoint", "waypoint", p)?;
        let visit = visits
            .iter()
            .filter(|v| v.0 == i)
            .map(|v| v.1.clone())
            .collect::<Vec<_>>();
        waypoints.push(Waypoint {
            t_s,
            local_m: p,
            lat_deg: m.lat_deg,
            lon_deg: m.lon_deg,
            alt_amsl_m: p[2],
            visit: (!visit.is_empty()).then(|| visit.join(", ")),
        });
    }
    Ok(TourExport {
        algorithm: algorithm.to_string(),
        home: mark(frame, "depot", "depot", depot_m)?,
        sites: sites
            .iter()
            .map(|(n, p)| mark(frame, n, "site", *p))
            .collect::<Result<_, _>>()?,
        waypoints,
        cruise_speed_m_s,
        samples: samples.len(),
        max_deviation_m,
    })
}

/// The export of the tour in `tour_dir` (`DIR/ALG`, as `solar-uav plan`
/// writes it): `DIR/summary.json` and `DIR/ALG/trajectory.csv`.
pub fn tour_export_from_dir(tour_dir: &Path) -> Result<TourExport, String> {
    let algorithm = tour_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let parent = tour_dir
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let summary_path = parent.join("summary.json");
    let read = |p: &Path| {
        std::fs::read_to_string(p).map_err(|e| format!("{}: cannot read: {e}", p.display()))
    };
    let summary_name = summary_path.display().to_string();
    let summary: Value = serde_json::from_str(&read(&summary_path)?)
        .map_err(|e| format!("{summary_name}: not JSON: {e}"))?;
    let scenario: Scenario = serde_json::from_value(summary["scenario"].clone())
        .map_err(|e| format!("{summary_name}: key \"scenario\": not a scenario: {e}"))?;
    let frame = scenario
        .local_frame(&summary_name)
        .map_err(|e| e.to_string())?;
    let alg = &summary["algorithms"][&algorithm];
    if alg.is_null() {
        return Err(format!(
            "{summary_name}: no algorithm {algorithm:?}; allowed: a tour folder rrt, rrt_star or shortened"
        ));
    }
    if alg["feasible"].as_bool() != Some(true) {
        return Err(format!(
            "{summary_name}: algorithms.{algorithm}.feasible is not true: there is no tour to export"
        ));
    }
    let entries: Vec<f64> = alg["site_entry_times_s"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    let mut sites = Vec::new();
    for (i, s) in summary["sites"]
        .as_array()
        .into_iter()
        .flatten()
        .enumerate()
    {
        let num = |k: &str| {
            s[k].as_f64()
                .ok_or_else(|| format!("{summary_name}: sites[{i}].{k}: expected a number"))
        };
        sites.push((
            s["name"].as_str().unwrap_or("site").to_string(),
            [num("x_m")?, num("y_m")?, num("z_m")?],
        ));
    }
    let mut goal_names: Vec<String> = sites.iter().map(|s| s.0.clone()).collect();
    goal_names.push("the depot".into());
    let traj_path = tour_dir.join("trajectory.csv");
    let traj =
        crate::outputs::read_trajectory_csv(&read(&traj_path)?, &traj_path.display().to_string())?;
    let samples: Vec<(f64, [f64; 3])> = traj
        .iter()
        .map(|s| (s.t_s, [s.state.x_m, s.state.y_m, s.state.z_m]))
        .collect();
    let d = scenario.mission.depot;
    build_tour_export(
        &algorithm,
        &frame,
        &samples,
        &entries,
        &goal_names,
        &sites,
        [d.x_m, d.y_m, d.z_m],
        scenario.aircraft.speed_m_s,
    )
}

/// Writes the given formats into `tour_dir` (as [`ExportFormat::file_name`]),
/// each atomically; returns the paths written.
pub fn write_exports(
    tour_dir: &Path,
    tour: &TourExport,
    formats: &[ExportFormat],
) -> Result<Vec<PathBuf>, WriteError> {
    let mut written = Vec::new();
    for f in formats {
        let path = tour_dir.join(f.file_name());
        write_atomically(&path, |w| f.write(w, tour))?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small synthetic tour: a 262 m circle around a site, back to the start.
    pub(crate) fn sample_tour() -> TourExport {
        let frame = LocalFrame::new(36.6, -84.25).unwrap();
        let samples: Vec<(f64, [f64; 3])> = (0..300)
            .map(|i| {
                let a = i as f64 * 15.0 / 262.0;
                (
                    i as f64,
                    [
                        262.0 * a.sin(),
                        262.0 * (1.0 - a.cos()),
                        1200.0 + i as f64 * 0.2,
                    ],
                )
            })
            .collect();
        build_tour_export(
            "shortened",
            &frame,
            &samples,
            &[57.0, 299.0],
            &["north <ridge> & co".to_string(), "the depot".to_string()],
            &[("north <ridge> & co".to_string(), [0.0, 524.0, 900.0])],
            [0.0, 0.0, 1200.0],
            15.0,
        )
        .unwrap()
    }

    #[test]
    fn visits_and_ends_are_waypoints_and_the_deviation_is_bounded() {
        let t = sample_tour();
        assert_eq!(t.waypoints.first().unwrap().t_s, 0.0);
        assert_eq!(t.waypoints.last().unwrap().t_s, 299.0);
        let v: Vec<_> = t.waypoints.iter().filter(|w| w.visit.is_some()).collect();
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].t_s, 57.0);
        assert!(t.max_deviation_m <= THINNING_TOLERANCE_M - CHORD_MARGIN_M);
        assert!(t.waypoints.len() < 300 / 5, "{}", t.waypoints.len());
        // The home is the frame's origin.
        assert!((t.home.lat_deg - 36.6).abs() < 1e-12 && (t.home.lon_deg + 84.25).abs() < 1e-12);
    }
}
