//! `solar-uav export DIR/METHOD`: a planned tour for a ground station.

use std::path::PathBuf;

use clap::Args;
use solar_uav_io::export::{ExportFormat, ExportOptions, TourEnd, TourExport};
use solar_uav_io::write_atomically;

use crate::Failure;

/// The long help of `solar-uav export` after the flags.
const EXPORT_HELP: &str = "\
Mission items of tour.plan and tour.waypoints, numbered from 1 (the .plan's doJumpId, the .waypoints row; row 0 of .waypoints is the home position, the depot):
  1      NAV_TAKEOFF (22) at the depot to the tour's start altitude, pitch = the scenario's theta_max. The planned tour starts in flight at the depot: the climb from the ground is not part of the checked tour.
  2      DO_CHANGE_SPEED (178): airspeed (type 0), the scenario's airspeed V in m/s, throttle -1 (unchanged).
  3..    NAV_WAYPOINT (16), hold 0, one per waypoint; the first is the start at the depot, the last the return into the depot's neighbourhood.
  last   --end loiter: NAV_LOITER_UNLIM (17) over the depot at the tour's final altitude, radius = the turn radius at the bank limit (V^2 / (g tan phi_max)); --end rtl: NAV_RETURN_TO_LAUNCH (20), at the altitude the autopilot's parameters give (not checked against the terrain).
All positions are WGS 84 with altitudes above mean sea level (MAV_FRAME_GLOBAL).

Site visits: a visit is the NAV_WAYPOINT at the first trajectory sample inside the site's neighbourhood, an ordinary waypoint so that the flown path stays the planned one (a loiter item would circle or turn short of the point). Its item number is listed in the .plan's top-level \"solarUav\".\"visits\" (with the site's name), in the KML and GeoJSON visit placemarks (named \"visit K: NAME\") and on standard error.

Metadata: the KML's ExtendedData and TimeSpan and the GeoJSON tour's properties hold the method, the start time, the airspeed and bank limit and the thinning tolerance; the .plan holds them in \"solarUav\".

Synthetic terrain: a tour over the synthetic range (terrain.source = \"synthetic\", as the built-in scenario) is not a place on Earth; the range is placed at the scenario's place only to compute the sun. Every export that can hold text says so: the KML's description and ExtendedData \"notice\", the GeoJSON's \"synthetic_terrain\": true and \"notice\" on every feature, the .plan's top-level \"notice\" (QGroundControl ignores keys it does not know). QGC WPL 110 has no field or comment line that QGroundControl or Mission Planner accept, so tour.waypoints carries no notice: it is printed on standard error instead.

Examples:
  solar-uav export out/shortened                                  # all four files, ending with a loiter
  solar-uav export out/rrt_star --format waypoints --end rtl --max-waypoints 100 --out mission.waypoints

Exit codes: 0 written; 2 bad input (a missing or unreadable tour folder, a tour that is not feasible, a bad flag value, --max-waypoints below the mandatory items) or an output that cannot be written, with one line naming the flag or file, the value and what is allowed.";

/// Arguments of `solar-uav export`.
#[derive(Args, Debug)]
#[command(after_long_help = EXPORT_HELP)]
pub struct ExportArgs {
    /// A tour folder written by `solar-uav plan`, e.g. out/shortened (its parent holds summary.json).
    pub tour: PathBuf,
    /// plan (QGroundControl .plan), waypoints (QGC WPL 110), kml, geojson, or all.
    #[arg(long, default_value = "all")]
    pub format: String,
    /// Output file (one format only; default: DIR/ALG/tour.plan, tour.waypoints, tour.kml, tour.geojson).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// How the mission ends after the last waypoint: loiter (NAV_LOITER_UNLIM over the depot at
    /// the tour's final altitude) or rtl (NAV_RETURN_TO_LAUNCH).
    #[arg(long, value_name = "loiter|rtl", default_value = "loiter")]
    pub end: String,
    /// Largest number of mission items (takeoff, speed, waypoints, end; not the home row): the
    /// waypoints are thinned to a larger tolerance than 50 m until they fit, every site visit
    /// kept, and standard error says which tolerance that took. Refused (exit 2) below the
    /// tour's mandatory items (takeoff, speed, start, one per site visit, return, end).
    /// Default: no cap.
    #[arg(long = "max-waypoints", value_name = "N", allow_hyphen_values = true)]
    pub max_waypoints: Option<String>,
}

/// The options of `args`, or a one-line refusal.
fn options(args: &ExportArgs) -> Result<ExportOptions, Failure> {
    let end = TourEnd::parse(&args.end)
        .ok_or_else(|| Failure::input(format!("--end {:?}: allowed: loiter or rtl", args.end)))?;
    let max_items = match &args.max_waypoints {
        None => None,
        Some(v) => Some(
            v.trim()
                .parse::<usize>()
                .ok()
                .filter(|&n| n > 0)
                .ok_or_else(|| {
                    Failure::input(format!(
                        "--max-waypoints {v:?}: allowed: a whole number of mission items, at least the tour's mandatory ones (takeoff, speed, start, site visits, return, end)"
                    ))
                })?,
        ),
    };
    Ok(ExportOptions { end, max_items })
}

/// The stderr line about the cap: how many items the default tolerance
/// gives and which tolerance the cap needed.
fn cap_line(tour: &TourExport, cap: usize) -> String {
    let at_default = tour.items_within_default_tolerance;
    let d = solar_uav_io::export::THINNING_TOLERANCE_M;
    if at_default <= cap {
        format!("export: {at_default} mission items within {d} m; within the cap of {cap}")
    } else {
        let clearance = match tour.meta.safety_distance_m {
            Some(ds) if tour.tolerance_m >= ds => format!(
                "; the legs may pass up to {} m nearer the terrain than the checked path, which keeps the {ds} m safety distance",
                tour.tolerance_m
            ),
            _ => String::new(),
        };
        format!(
            "export: {at_default} mission items within {d} m; capped at {cap} → tolerance {} m ({} items){clearance}",
            tour.tolerance_m,
            tour.mission_item_count()
        )
    }
}

/// The stderr line listing the site visits' mission item numbers (names are
/// in the .plan, KML and GeoJSON; not printed, so that no scenario text
/// reaches the terminal).
fn visits_line(tour: &TourExport) -> String {
    let items: Vec<String> = tour
        .waypoints
        .iter()
        .enumerate()
        .filter(|(_, w)| w.visit.is_some())
        .map(|(k, _)| solar_uav_io::export::mission::waypoint_item_number(k).to_string())
        .collect();
    format!(
        "export: visits (in order, the last the return to the depot) at mission items {}",
        items.join(", ")
    )
}

/// `solar-uav export DIR/ALG --format FMT`: writes the tour for a ground station.
pub fn export(args: ExportArgs) -> Result<(), Failure> {
    use solar_uav_io::export::{tour_export_from_dir_with, write_exports};
    let formats: Vec<ExportFormat> = if args.format == "all" {
        ExportFormat::ALL.to_vec()
    } else {
        vec![ExportFormat::parse(&args.format).ok_or_else(|| {
            Failure::input(format!(
                "--format {:?}: allowed: plan, waypoints, kml, geojson or all",
                args.format
            ))
        })?]
    };
    if args.out.is_some() && formats.len() != 1 {
        return Err(Failure::input(
            "--out FILE: allowed only with one --format (plan, waypoints, kml or geojson)",
        ));
    }
    let options = options(&args)?;
    let tour = tour_export_from_dir_with(&args.tour, &options).map_err(Failure::input)?;
    if let Some(cap) = options.max_items {
        eprintln!("{}", cap_line(&tour, cap));
    }
    let written = match &args.out {
        Some(path) => {
            let f = formats[0];
            write_atomically(path, |w| f.write(w, &tour)).map_err(Failure::io)?;
            vec![path.clone()]
        }
        None => write_exports(&args.tour, &tour, &formats).map_err(Failure::io)?,
    };
    for p in written {
        eprintln!(
            "wrote {} ({} waypoints from {} samples, at most {:.1} m from the flown path)",
            p.display(),
            tour.waypoints.len(),
            tour.samples,
            tour.max_deviation_m
        );
    }
    eprintln!("{}", visits_line(&tour));
    if let Some(notice) = &tour.meta.synthetic_notice {
        let waypoints = formats.iter().any(|f| !f.holds_text());
        eprintln!(
            "export: {notice}{}",
            if waypoints {
                " (the .waypoints format has no room for this notice; the other formats carry it)"
            } else {
                ""
            }
        );
    }
    Ok(())
}
