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
//!
//! The `.plan` and `.waypoints` missions wrap the waypoints in the items a
//! ground station needs to fly them ([`mission::mission_items`]): a takeoff
//! and a speed setting before them, and a loiter over the depot or a return
//! to launch after them ([`TourEnd`]). [`ExportOptions::max_items`] caps the
//! number of mission items by thinning to a larger tolerance
//! ([`TourExport::tolerance_m`]). A tour over the synthetic range
//! (`terrain.source = "synthetic"`) carries [`TourMeta::synthetic_notice`]
//! in every format that has room for text (all but `.waypoints`), and a
//! tour planned in a wind or under a cloud forecast carries the weather
//! ([`TourMeta::weather`]) in the same formats.

pub mod geojson;
pub mod kml;
pub mod mission;
pub mod qgc_plan;
pub mod thin;
pub mod wpl;

use std::path::{Path, PathBuf};

use chrono::{DateTime, FixedOffset, SecondsFormat};
use serde_json::Value;
use solar_uav_world::geodesy::LocalFrame;

use crate::atomic::{write_atomically, WriteError};
use crate::weather::Weather;
use solar_uav_scenario::{Scenario, TerrainSource};

/// The stated largest distance [m] of the flown path from the exported legs.
pub const THINNING_TOLERANCE_M: f64 = 50.0;
/// What the thinning keeps in hand for the arcs between 1 s samples [m].
pub const CHORD_MARGIN_M: f64 = 0.5;
/// Mission items besides the waypoints: the takeoff, the speed setting and the end.
pub const ITEMS_BESIDES_WAYPOINTS: usize = 3;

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

/// How the mission ends after the tour's last waypoint (`--end`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TourEnd {
    /// MAV_CMD_NAV_LOITER_UNLIM (17) over the depot at the tour's final
    /// altitude, on a circle no tighter than the bank limit allows.
    #[default]
    Loiter,
    /// MAV_CMD_NAV_RETURN_TO_LAUNCH (20): the autopilot's own return, at
    /// the altitude its parameters give.
    Rtl,
}

impl TourEnd {
    /// Parses `loiter` or `rtl`.
    pub fn parse(s: &str) -> Option<TourEnd> {
        match s {
            "loiter" => Some(TourEnd::Loiter),
            "rtl" => Some(TourEnd::Rtl),
            _ => None,
        }
    }

    /// `loiter` or `rtl`.
    pub fn name(&self) -> &'static str {
        match self {
            TourEnd::Loiter => "loiter",
            TourEnd::Rtl => "rtl",
        }
    }
}

/// Choices of an export beyond the tour itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExportOptions {
    /// How the mission ends.
    pub end: TourEnd,
    /// Largest number of mission items (every item after the home position:
    /// the `.plan`'s `items`, the `.waypoints` rows after row 0); `None`: no cap.
    pub max_items: Option<usize>,
}

/// What the exports say about a tour besides its path.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TourMeta {
    /// The method's label (`"Algorithm 2 (energy RRT*)"`), if the algorithm is a method.
    pub method_label: Option<String>,
    /// The mission start, with the scenario's UTC offset.
    pub start: Option<DateTime<FixedOffset>>,
    /// Φ_max, the bank limit [deg].
    pub bank_max_deg: Option<f64>,
    /// θ_max, the bound on the flight path angle [deg]: the takeoff's pitch.
    pub theta_max_deg: Option<f64>,
    /// d_s, the least distance [m] the planned path keeps from the terrain.
    pub safety_distance_m: Option<f64>,
    /// Said by every export of a tour over terrain that is not a place on
    /// Earth (the synthetic range); `None` for real terrain.
    pub synthetic_notice: Option<String>,
    /// The weather the tour was planned in, from its `summary.json` (which
    /// holds the planner's bound on the wind's speed); `None` in still air
    /// under the flat cloud layer, whose exports say nothing of the weather.
    pub weather: Option<Weather>,
}

impl TourMeta {
    /// The metadata of a tour of `scenario` planned by `algorithm`, without
    /// the weather (which [`tour_export_from_dir`] reads from the summary).
    pub fn of_scenario(scenario: &Scenario, algorithm: &str) -> TourMeta {
        TourMeta {
            method_label: solar_uav_plan::Method::from_name(algorithm)
                .map(|m| m.label().to_string()),
            start: scenario.start_time().ok(),
            bank_max_deg: Some(scenario.aircraft.bank_max_deg),
            theta_max_deg: Some(scenario.aircraft.theta_max_deg),
            safety_distance_m: Some(scenario.mission.safety_distance_m),
            synthetic_notice: (scenario.terrain.source == TerrainSource::Synthetic).then(|| {
                synthetic_terrain_notice(scenario.place.latitude_deg, scenario.place.longitude_deg)
            }),
            weather: None,
        }
    }

    /// The start as RFC 3339 with its offset (`2021-01-01T13:00:00+11:00`).
    pub fn start_time(&self) -> Option<String> {
        self.start
            .map(|t| t.to_rfc3339_opts(SecondsFormat::Secs, false))
    }

    /// The instant `t_s` seconds after the start, as RFC 3339 with its offset.
    pub fn time_after_start(&self, t_s: f64) -> Option<String> {
        let ms = (t_s * 1000.0).round();
        if !ms.is_finite() || ms.abs() > 1e15 {
            return None;
        }
        self.start.map(|t| {
            (t + chrono::Duration::milliseconds(ms as i64))
                .to_rfc3339_opts(SecondsFormat::AutoSi, false)
        })
    }
}

/// The notice of every export of a tour over the synthetic range, whose
/// frame origin is placed at (`lat_deg`, `lon_deg`) only for the sun.
pub fn synthetic_terrain_notice(lat_deg: f64, lon_deg: f64) -> String {
    format!(
        "NOT A REAL PLACE: this tour flies over a synthetic mountain range (terrain.source = \"synthetic\"), placed at the scenario's place ({lat_deg}, {lon_deg}) only to compute the sun; its positions and altitudes do not match the ground there. Do not fly this mission."
    )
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
    /// The stated largest distance [m] of the flown path from the waypoint
    /// legs: [`THINNING_TOLERANCE_M`], or the whole metres a cap on the
    /// mission items needed.
    pub tolerance_m: f64,
    /// Mission items of the tour at [`THINNING_TOLERANCE_M`], before any cap.
    pub items_within_default_tolerance: usize,
    /// Mission items no cap can remove: the takeoff, the speed setting, the
    /// start, every visit (the return to the depot too) and the end.
    pub mandatory_items: usize,
    /// How the mission ends.
    pub end: TourEnd,
    /// Method, start time, limits, the synthetic-terrain notice and the weather.
    pub meta: TourMeta,
}

impl TourExport {
    /// Number of mission items (after the home position) of the `.plan` and `.waypoints`.
    pub fn mission_item_count(&self) -> usize {
        self.waypoints.len() + ITEMS_BESIDES_WAYPOINTS
    }

    /// The altitude [m above sea level] at which the tour ends.
    pub fn final_alt_amsl_m(&self) -> f64 {
        self.waypoints
            .last()
            .map(|w| w.alt_amsl_m)
            .unwrap_or(self.home.alt_amsl_m)
    }

    /// Radius [m] of the end loiter: the turn radius V²/(g tan Φ_max) at the
    /// bank limit, up to the next metre; 0 (the autopilot's default) when the
    /// bank limit is unknown.
    pub fn loiter_radius_m(&self) -> f64 {
        match self.meta.bank_max_deg {
            Some(b) if b > 0.0 && b < 90.0 => {
                let r = solar_uav_model::kinematics::turn_radius_m(
                    b.to_radians(),
                    self.cruise_speed_m_s,
                );
                if r.is_finite() {
                    r.ceil()
                } else {
                    0.0
                }
            }
            _ => 0.0,
        }
    }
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

    /// True for the formats that can hold [`TourMeta::synthetic_notice`]
    /// (all but `QGC WPL 110`, which has no field or comment line for text).
    pub fn holds_text(&self) -> bool {
        !matches!(self, ExportFormat::Waypoints)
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

/// What a tour export is built from: the tour's 1 s trajectory `samples`
/// (time [s] and local position [m]), the entry times into its goals
/// (`entries_s`, named by `goal_names`: the sites in order, then the depot),
/// the sites' positions in order, the depot, the frame, the airspeed and
/// the metadata.
#[derive(Debug, Clone)]
pub struct TourInput<'a> {
    /// Algorithm name.
    pub algorithm: &'a str,
    /// The scenario's local frame.
    pub frame: &'a LocalFrame,
    /// Time [s] and local position [m] of every 1 s sample.
    pub samples: &'a [(f64, [f64; 3])],
    /// Entry times into the goals [s].
    pub entries_s: &'a [f64],
    /// Names of the goals (the sites in order, then the depot).
    pub goal_names: &'a [String],
    /// Sites in visiting order with their local positions [m].
    pub sites: &'a [(String, [f64; 3])],
    /// The depot [m].
    pub depot_m: [f64; 3],
    /// Airspeed V [m/s].
    pub cruise_speed_m_s: f64,
    /// Method, start, limits, notice.
    pub meta: TourMeta,
}

/// Builds the export of a tour: its 1 s trajectory `samples` (time [s] and
/// local position [m]), the entry times into its goals (`entries_s`, named by
/// `goal_names`: the sites in order, then the depot), the sites' positions
/// in order, the depot, the frame and the airspeed; no metadata
/// ([`TourMeta::default`]), ending with a loiter, not capped.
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
    build_tour_export_with(
        &TourInput {
            algorithm,
            frame,
            samples,
            entries_s,
            goal_names,
            sites,
            depot_m,
            cruise_speed_m_s,
            meta: TourMeta::default(),
        },
        &ExportOptions::default(),
    )
}

/// The kept samples of `path` for a stated tolerance [m] (the thinning
/// keeps [`CHORD_MARGIN_M`] in hand).
fn thin_to(path: &[[f64; 3]], keep: &[usize], tolerance_m: f64) -> Vec<usize> {
    thin::thin_path(path, keep, tolerance_m - CHORD_MARGIN_M)
}

/// The kept samples and the stated tolerance [m] within `max_items`
/// mission items: [`THINNING_TOLERANCE_M`] if that fits, else the least
/// whole number of metres that fits (found by bisection; more tolerance
/// never keeps more than the anchors, which always fit).
fn thin_within(
    path: &[[f64; 3]],
    keep: &[usize],
    anchors: &[usize],
    max_items: Option<usize>,
    at_default: Vec<usize>,
) -> (Vec<usize>, f64) {
    let fits = |kept: &[usize]| match max_items {
        None => true,
        Some(n) => kept.len() + ITEMS_BESIDES_WAYPOINTS <= n,
    };
    if fits(&at_default) {
        return (at_default, THINNING_TOLERANCE_M);
    }
    // At `hi` only the anchors are kept: every sample is within hi − margin of them.
    let worst = thin::max_deviation_m(path, anchors);
    let mut hi = (worst + CHORD_MARGIN_M).ceil().max(THINNING_TOLERANCE_M) + 1.0;
    let mut lo = THINNING_TOLERANCE_M;
    let mut best = thin_to(path, keep, hi);
    while hi - lo > 1.0 {
        let mid = ((lo + hi) / 2.0).floor();
        let kept = thin_to(path, keep, mid);
        if fits(&kept) {
            hi = mid;
            best = kept;
        } else {
            lo = mid;
        }
    }
    (best, hi)
}

/// Builds the export of a tour from `input` with `options` (the end item
/// and the cap on mission items). Refuses a cap below the mandatory items.
pub fn build_tour_export_with(
    input: &TourInput,
    options: &ExportOptions,
) -> Result<TourExport, String> {
    let TourInput {
        algorithm,
        frame,
        samples,
        entries_s,
        goal_names,
        ..
    } = *input;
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
    let anchors = thin::thin_path(&path, &keep, f64::INFINITY);
    let mandatory_items = anchors.len() + ITEMS_BESIDES_WAYPOINTS;
    let at_default = thin_to(&path, &keep, THINNING_TOLERANCE_M);
    let items_within_default_tolerance = at_default.len() + ITEMS_BESIDES_WAYPOINTS;
    if let Some(n) = options.max_items {
        if n < mandatory_items {
            let site_visits = entries_s.len().saturating_sub(1);
            return Err(format!(
                "--max-waypoints {n}: allowed: at least {mandatory_items} for this tour, its mandatory mission items (the takeoff, the speed setting, the start at the depot, {site_visits} site visit{}, the return to the depot and the end)",
                if site_visits == 1 { "" } else { "s" }
            ));
        }
    }
    let (kept, tolerance_m) = thin_within(&path, &keep, &anchors, options.max_items, at_default);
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
        home: mark(frame, "depot", "depot", input.depot_m)?,
        sites: input
            .sites
            .iter()
            .map(|(n, p)| mark(frame, n, "site", *p))
            .collect::<Result<_, _>>()?,
        waypoints,
        cruise_speed_m_s: input.cruise_speed_m_s,
        samples: samples.len(),
        max_deviation_m,
        tolerance_m,
        items_within_default_tolerance,
        mandatory_items,
        end: options.end,
        meta: input.meta.clone(),
    })
}

/// The export of the tour in `tour_dir` (`DIR/ALG`, as `solar-uav plan`
/// writes it): `DIR/summary.json` and `DIR/ALG/trajectory.csv`, with the
/// default options (a loiter at the end, no cap).
pub fn tour_export_from_dir(tour_dir: &Path) -> Result<TourExport, String> {
    tour_export_from_dir_with(tour_dir, &ExportOptions::default())
}

/// [`tour_export_from_dir`] with `options`.
pub fn tour_export_from_dir_with(
    tour_dir: &Path,
    options: &ExportOptions,
) -> Result<TourExport, String> {
    let folder = crate::summary_reader::tour_folder(tour_dir)?;
    let algorithm = folder.method.name().to_string();
    let summary_path = folder.summary_path;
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
            "{summary_name}: no entry for {algorithm:?} (that plan did not run it; see its \"algorithms\")"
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
    let mut meta = TourMeta::of_scenario(&scenario, &algorithm);
    meta.weather = Weather::of_summary(&summary);
    build_tour_export_with(
        &TourInput {
            algorithm: &algorithm,
            frame: &frame,
            samples: &samples,
            entries_s: &entries,
            goal_names: &goal_names,
            sites: &sites,
            depot_m: [d.x_m, d.y_m, d.z_m],
            cruise_speed_m_s: scenario.aircraft.speed_m_s,
            meta,
        },
        options,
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

    /// The samples of [`sample_tour`]: a 262 m circle around a site, back to the start.
    fn circle_samples() -> Vec<(f64, [f64; 3])> {
        (0..300)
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
            .collect()
    }

    /// The metadata of [`sample_tour`]: the built-in's limits, a synthetic range.
    pub(crate) fn sample_meta() -> TourMeta {
        TourMeta::of_scenario(&Scenario::paper(), "shortened")
    }

    /// A small synthetic tour with `options`: a 262 m circle around a site, back to the start.
    pub(crate) fn sample_tour_with(options: &ExportOptions) -> Result<TourExport, String> {
        let frame = LocalFrame::new(36.6, -84.25).unwrap();
        let samples = circle_samples();
        build_tour_export_with(
            &TourInput {
                algorithm: "shortened",
                frame: &frame,
                samples: &samples,
                entries_s: &[57.0, 299.0],
                goal_names: &["north <ridge> & co".to_string(), "the depot".to_string()],
                sites: &[("north <ridge> & co".to_string(), [0.0, 524.0, 900.0])],
                depot_m: [0.0, 0.0, 1200.0],
                cruise_speed_m_s: 15.0,
                meta: sample_meta(),
            },
            options,
        )
    }

    /// [`sample_tour_with`] the default options.
    pub(crate) fn sample_tour() -> TourExport {
        sample_tour_with(&ExportOptions::default()).unwrap()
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
        assert_eq!(t.tolerance_m, THINNING_TOLERANCE_M);
        assert_eq!(t.items_within_default_tolerance, t.mission_item_count());
        // Start, visit, return: 3 waypoints no cap can drop, plus takeoff, speed, end.
        assert_eq!(t.mandatory_items, 6);
    }

    #[test]
    fn build_tour_export_gives_the_same_path_without_metadata() {
        let frame = LocalFrame::new(36.6, -84.25).unwrap();
        let plain = build_tour_export(
            "shortened",
            &frame,
            &circle_samples(),
            &[57.0, 299.0],
            &["north <ridge> & co".to_string(), "the depot".to_string()],
            &[("north <ridge> & co".to_string(), [0.0, 524.0, 900.0])],
            [0.0, 0.0, 1200.0],
            15.0,
        )
        .unwrap();
        let new = sample_tour();
        assert_eq!(plain.waypoints, new.waypoints);
        assert_eq!(plain.meta, TourMeta::default());
        assert_eq!(plain.loiter_radius_m(), 0.0);
    }

    #[test]
    fn a_cap_raises_the_tolerance_keeps_the_visits_and_refuses_too_few() {
        let full = sample_tour();
        let n = full.mission_item_count();
        assert!(n > 8, "{n}");
        let cap = n - 3;
        let t = sample_tour_with(&ExportOptions {
            max_items: Some(cap),
            ..ExportOptions::default()
        })
        .unwrap();
        assert!(t.mission_item_count() <= cap);
        assert!(t.tolerance_m > THINNING_TOLERANCE_M && t.tolerance_m == t.tolerance_m.floor());
        assert!(t.max_deviation_m <= t.tolerance_m - CHORD_MARGIN_M);
        assert_eq!(t.items_within_default_tolerance, n);
        // One metre less would not have fitted.
        let one_less = thin_to(
            &circle_samples().iter().map(|s| s.1).collect::<Vec<_>>(),
            &[0, 57, 299],
            t.tolerance_m - 1.0,
        );
        assert!(one_less.len() + ITEMS_BESIDES_WAYPOINTS > cap);
        assert_eq!(t.waypoints.iter().filter(|w| w.visit.is_some()).count(), 2);
        // Exactly the mandatory items: only the anchors.
        let t = sample_tour_with(&ExportOptions {
            max_items: Some(6),
            ..ExportOptions::default()
        })
        .unwrap();
        assert_eq!(t.mission_item_count(), 6);
        let times: Vec<f64> = t.waypoints.iter().map(|w| w.t_s).collect();
        assert_eq!(times, [0.0, 57.0, 299.0]);
        // Fewer: refused, naming the flag, the value and the least allowed.
        let e = sample_tour_with(&ExportOptions {
            max_items: Some(5),
            ..ExportOptions::default()
        })
        .unwrap_err();
        assert!(
            e.starts_with("--max-waypoints 5: allowed: at least 6 for this tour"),
            "{e}"
        );
        assert!(e.contains("1 site visit,"), "{e}");
        // A cap the default already meets changes nothing.
        let t = sample_tour_with(&ExportOptions {
            max_items: Some(n),
            ..ExportOptions::default()
        })
        .unwrap();
        assert_eq!(t.waypoints, full.waypoints);
        assert_eq!(t.tolerance_m, THINNING_TOLERANCE_M);
    }

    #[test]
    fn metadata_of_the_built_in_and_of_real_terrain() {
        let m = sample_meta();
        assert_eq!(m.method_label.as_deref(), Some("Algorithm 3 (shortened)"));
        assert_eq!(m.start_time().as_deref(), Some("2021-01-01T13:00:00+11:00"));
        assert_eq!(
            m.time_after_start(3600.5).as_deref(),
            Some("2021-01-01T14:00:00.500+11:00")
        );
        assert_eq!(m.bank_max_deg, Some(5.0));
        let notice = m.synthetic_notice.unwrap();
        assert!(notice.contains("NOT A REAL PLACE") && notice.contains("(-33.87, 151.21)"));
        let mut real = Scenario::paper();
        real.terrain.source = TerrainSource::Geotiff;
        assert_eq!(TourMeta::of_scenario(&real, "rrt").synthetic_notice, None);
        assert_eq!(TourMeta::of_scenario(&real, "mine").method_label, None);
        // The loiter circle is the 5° turn at 15 m/s, 262.3 m, up to the metre.
        assert_eq!(sample_tour().loiter_radius_m(), 263.0);
    }
}
