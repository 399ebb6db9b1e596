//! The subcommands: argument structs and the wiring of library calls.

use std::path::PathBuf;

use chrono::{DateTime, FixedOffset, SecondsFormat, Timelike};
use clap::Args;
use solar_uav_mission::Scenario;

use crate::outln;
use crate::Failure;
use solar_uav_mission::atomic::write_atomically;

/// Name used in messages for the built-in scenario.
const BUILT_IN: &str = "<built-in>";

/// Loads and validates the scenario at `path`, or the built-in one.
pub(crate) fn load_scenario(path: Option<&PathBuf>) -> Result<(Scenario, String), Failure> {
    match path {
        None => Ok((Scenario::paper(), BUILT_IN.to_string())),
        Some(p) => {
            let name = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| Failure::input(format!("{name}: cannot read the scenario: {e}")))?;
            Ok((Scenario::from_toml_str_validated(&text, &name)?, name))
        }
    }
}

/// Arguments of `solar-uav scenario`.
#[derive(Args, Debug)]
pub struct ScenarioArgs {
    /// A scenario file to validate and print (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
}

/// `solar-uav scenario`: prints the scenario as annotated TOML.
pub fn scenario(args: ScenarioArgs) -> Result<(), Failure> {
    let (s, file) = load_scenario(args.scenario.as_ref())?;
    let world = solar_uav_mission::world::build_world(&s, &file)?;
    if args.scenario.is_some() {
        // Also what needs the planner's world: every neighbourhood can be entered.
        solar_uav_mission::planning::prepare(&s, &world, &file)?;
    }
    crate::write_stdout(&s.to_toml_string());
    Ok(())
}

/// Arguments of `solar-uav sun`.
#[derive(Args, Debug)]
pub struct SunArgs {
    /// Latitude [deg], −90..90, north positive.
    #[arg(long, allow_hyphen_values = true)]
    pub lat: f64,
    /// Longitude [deg], −180..180, east positive.
    #[arg(long, allow_hyphen_values = true)]
    pub lon: f64,
    /// Instant, RFC 3339 with an offset, e.g. 2021-01-01T13:00:00+11:00.
    #[arg(long)]
    pub time: String,
    /// Print JSON with keys azimuth_deg, elevation_deg, apparent_elevation_deg, sunrise, sunset.
    #[arg(long)]
    pub json: bool,
}

/// `solar-uav sun`: sun position and that local day's sunrise and sunset.
pub fn sun(args: SunArgs) -> Result<(), Failure> {
    if !(args.lat.is_finite() && (-90.0..=90.0).contains(&args.lat)) {
        return Err(Failure::input(format!(
            "--lat {}: allowed: a latitude in degrees from -90 to 90",
            args.lat
        )));
    }
    if !(args.lon.is_finite() && (-180.0..=180.0).contains(&args.lon)) {
        return Err(Failure::input(format!(
            "--lon {}: allowed: a longitude in degrees from -180 to 180",
            args.lon
        )));
    }
    let time = DateTime::<FixedOffset>::parse_from_rfc3339(&args.time).map_err(|e| {
        Failure::input(format!(
            "--time {:?}: allowed: an RFC 3339 time with offset such as 2021-01-01T13:00:00+11:00 ({e})",
            args.time
        ))
    })?;
    let pos = solar_uav_model::sun::sun_position(args.lat, args.lon, 0.0, &time)
        .map_err(|e| Failure::input(format!("--time {:?}: {e}", args.time)))?;
    let events =
        solar_uav_model::sun::sun_events(args.lat, args.lon, time.date_naive(), time.offset())
            .map_err(|e| Failure::input(format!("--time {:?}: {e}", args.time)))?;
    let fmt = |t: Option<DateTime<FixedOffset>>| {
        t.map(|t| {
            t.with_nanosecond(0)
                .unwrap_or(t)
                .to_rfc3339_opts(SecondsFormat::Secs, true)
        })
    };
    let (sunrise, sunset) = (fmt(events.sunrise), fmt(events.sunset));
    if args.json {
        let v = serde_json::json!({
            "azimuth_deg": pos.azimuth_deg,
            "elevation_deg": pos.elevation_deg,
            "apparent_elevation_deg": pos.apparent_elevation_deg,
            "sunrise": sunrise,
            "sunset": sunset,
        });
        outln!(
            "{}",
            serde_json::to_string_pretty(&v).expect("JSON of plain values")
        );
    } else {
        let none = if events.always_up {
            "none (the sun stays up all day)"
        } else if events.always_down {
            "none (the sun stays down all day)"
        } else {
            "none"
        };
        outln!(
            "azimuth_deg            {:>10.4}  clockwise from north",
            pos.azimuth_deg
        );
        outln!(
            "elevation_deg          {:>10.4}  geometric",
            pos.elevation_deg
        );
        outln!(
            "apparent_elevation_deg {:>10.4}  with standard refraction",
            pos.apparent_elevation_deg
        );
        outln!(
            "sunrise                {}",
            sunrise.as_deref().unwrap_or(none)
        );
        outln!(
            "sunset                 {}",
            sunset.as_deref().unwrap_or(none)
        );
    }
    Ok(())
}

/// Arguments of `solar-uav terrain`.
#[derive(Args, Debug)]
pub struct TerrainArgs {
    /// Scenario file (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// Output ESRI ASCII grid (.asc).
    #[arg(long)]
    pub out: PathBuf,
}

/// `solar-uav terrain`: writes the scenario's height field as an ESRI ASCII grid.
pub fn terrain(args: TerrainArgs) -> Result<(), Failure> {
    let (s, file) = load_scenario(args.scenario.as_ref())?;
    let field = solar_uav_mission::world::load_terrain(&s, &file)?;
    write_atomically(&args.out, |w| {
        solar_uav_world::esri_ascii::write_esri_ascii(&field, w)
    })
    .map_err(Failure::io)?;
    let (x0, x1, y0, y1) = field.extent_m();
    eprintln!(
        "wrote {} ({} x {} nodes, {} m cells, x {x0}..{x1} m east, y {y0}..{y1} m north, heights {:.0}..{:.0} m above sea level)",
        args.out.display(),
        field.ncols(),
        field.nrows(),
        field.cell_size_m(),
        field.min_height_m(),
        field.max_height_m()
    );
    Ok(())
}

/// Arguments of `solar-uav plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Scenario file (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Seed of the sample streams (overrides planner.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Samples per tree K (overrides planner.k).
    #[arg(long)]
    pub k: Option<u64>,
    /// Energy reserve [Wh]: require E(t) ≥ R instead of E(t) > 0 (overrides energy.reserve_wh).
    #[arg(long = "reserve-wh")]
    pub reserve_wh: Option<f64>,
    /// Find the least initial energy E_0 (to 0.1 Wh) for which a tour exists, then plan with it.
    #[arg(long = "min-initial-energy")]
    pub min_initial_energy: bool,
    /// With --min-initial-energy: the tour must be complete within this many hours.
    #[arg(long = "deadline-h", requires = "min_initial_energy")]
    pub deadline_h: Option<f64>,
    /// Skip the plots (DIR/*.png, *.svg) and DIR/report.html.
    #[arg(long = "no-report")]
    pub no_report: bool,
    /// Wall-clock limit [s] for the whole command: the trees stop sampling when it is reached
    /// and the best validated tours found so far are reported (exit 1 if none).
    #[arg(
        long = "time-limit",
        value_name = "SECONDS",
        conflicts_with = "min_initial_energy"
    )]
    pub time_limit: Option<f64>,
    /// Refuse (exit 2), before allocating, a run estimated to need more memory than this [MiB].
    #[arg(long = "memory-budget-mb", value_name = "MB", default_value_t = solar_uav_mission::budget::DEFAULT_MEMORY_BUDGET_MB)]
    pub memory_budget_mb: u64,
}

/// Part of `--time-limit` (counted from the command's start) after which the trees stop:
/// the rest is for Algorithm 3, validating the tours found and writing them.
pub const TREES_SHARE_OF_TIME_LIMIT: f64 = 0.75;

/// Longest `--time-limit` accepted [s] (one week).
pub const MAX_TIME_LIMIT_S: f64 = 7.0 * 86_400.0;

/// Resolution of `--min-initial-energy` [Wh].
pub const MIN_ENERGY_TOLERANCE_WH: f64 = 0.1;

/// `clearance_m` in `trajectory.csv` is exact below this and capped at it [m].
pub const CLEARANCE_REPORT_CAP_M: f64 = 500.0;

/// Names of the algorithms in outputs, in order.
pub const ALGORITHMS: [&str; 3] = ["rrt", "rrt_star", "shortened"];

/// `solar-uav plan`: Algorithms 1, 2 and 3, validated, with Table 3 and the output files.
pub fn plan(args: PlanArgs) -> Result<(), Failure> {
    let started = std::time::Instant::now();
    if let Some(t) = args.time_limit {
        if !(t.is_finite() && t > 0.0 && t <= MAX_TIME_LIMIT_S) {
            return Err(Failure::input(format!(
                "--time-limit {t}: allowed: a wall-clock limit in seconds above 0 and at most {MAX_TIME_LIMIT_S} (one week)"
            )));
        }
    }
    if args.memory_budget_mb == 0 {
        return Err(Failure::input(
            "--memory-budget-mb 0: allowed: a budget of at least 1 MiB",
        ));
    }
    let (mut s, file) = load_scenario(args.scenario.as_ref())?;
    if let Some(seed) = args.seed {
        s.planner.seed = seed;
    }
    if let Some(k) = args.k {
        s.planner.k = k;
    }
    if let Some(r) = args.reserve_wh {
        s.energy.reserve_wh = r;
    }
    s.validate(&file).map_err(|e| {
        Failure::input(format!(
            "{e} (after the command-line overrides --seed/--k/--reserve-wh)"
        ))
    })?;
    // A terrain file is recorded by its absolute path, so that summary.json's scenario (which
    // `validate` rebuilds the world from) does not depend on where the scenario file was.
    if let Some(rel) = s.terrain.path.clone() {
        let base = args
            .scenario
            .as_ref()
            .and_then(|p| p.parent().map(|d| d.to_path_buf()))
            .unwrap_or_default();
        let joined = if std::path::Path::new(&rel).is_absolute() {
            PathBuf::from(&rel)
        } else {
            base.join(&rel)
        };
        if let Ok(abs) = std::fs::canonicalize(&joined) {
            s.terrain.path = Some(abs.display().to_string());
        }
    }
    if let Some(h) = args.deadline_h {
        if !(h.is_finite() && h > 0.0) {
            return Err(Failure::input(format!(
                "--deadline-h {h}: allowed: a positive number of hours"
            )));
        }
    }
    solar_uav_mission::geography::absolutize_terrain_paths(&mut s, args.scenario.as_deref());
    solar_uav_mission::budget::check_before_loading(&s, args.memory_budget_mb, &file)?;
    let world = solar_uav_mission::world::build_world_resolving(&mut s, &file)?;
    solar_uav_mission::budget::check_loaded(&s, &world.terrain, args.memory_budget_mb, &file)?;
    let mut planning = solar_uav_mission::planning::prepare(&s, &world, &file)?;
    let mut min_energy_json = None;
    if args.min_initial_energy {
        let problem = planning.problem();
        let deadline_s = args
            .deadline_h
            .map_or(planning.settings.horizon_s, |h| h * 3600.0);
        let low = planning.settings.energy_floor_wh;
        match problem.minimum_initial_energy(
            low,
            s.energy.e_max_wh,
            MIN_ENERGY_TOLERANCE_WH,
            deadline_s,
        ) {
            None => {
                let within = args
                    .deadline_h
                    .map(|h| format!(" within {h} h"))
                    .unwrap_or_default();
                return Err(Failure {
                    code: 1,
                    message: format!(
                        "no tour{within} even with E_0 = E_max = {} Wh",
                        s.energy.e_max_wh
                    ),
                });
            }
            Some(m) => {
                eprintln!(
                    "least initial energy: E_0 = {:.2} Wh (a tour exists; none found at {:.2} Wh; {} probes of Algorithms 2 and 3 on the same samples)",
                    m.energy_wh, m.infeasible_below_wh, m.probes
                );
                min_energy_json = Some(serde_json::json!({
                    "energy_wh": m.energy_wh,
                    "infeasible_below_wh": m.infeasible_below_wh,
                    "tolerance_wh": MIN_ENERGY_TOLERANCE_WH,
                    "deadline_h": args.deadline_h,
                    "probes": m.probes,
                }));
                s.energy.e0_wh = m.energy_wh;
                planning.initial.energy_wh = m.energy_wh;
            }
        }
    }
    let problem = planning.problem();
    let termination = match args.time_limit {
        Some(t) => solar_uav_plan::termination::Termination::at(
            started + std::time::Duration::from_secs_f64(t * TREES_SHARE_OF_TIME_LIMIT),
        ),
        None => solar_uav_plan::termination::Termination::never(),
    };
    let runs = problem.run_all_until(&termination);
    let limit_reached = termination.reached();
    if limit_reached {
        eprintln!(
            "time limit: the trees were stopped before their K samples after {:.1} s ({}% of --time-limit {} s, the rest is for validation)",
            started.elapsed().as_secs_f64(),
            TREES_SHARE_OF_TIME_LIMIT * 100.0,
            args.time_limit.unwrap_or_default()
        );
    }
    let setup = planning.validation_setup(&s, &world);
    let mut verdicts = Vec::new();
    let mut rejections = Vec::new();
    let mut tour_rows = Vec::new();
    let mut any_feasible = false;
    for (name, run) in ALGORITHMS
        .iter()
        .zip([&runs.rrt, &runs.rrt_star, &runs.shortened])
    {
        let dir = args.out.join(name);
        match &run.outcome {
            solar_uav_plan::planner::Outcome::Feasible(tour) => {
                let rows = solar_uav_plan::tour::sample_tour(
                    &planning.model,
                    &planning.env,
                    &planning.initial,
                    &tour.segments,
                );
                let samples: Vec<_> = rows.iter().map(|(s, _)| *s).collect();
                let report =
                    solar_uav_plan::validate::validate_tour(&setup, &tour.segments, &samples);
                if let Some(v) = &report.violation {
                    eprintln!("{name}: the planner's tour fails the independent check ({v}); not reported");
                    rejections.push((*name, v.to_string()));
                    verdicts.push(Some(false));
                    remove_tour_files(&dir);
                    continue;
                }
                any_feasible = true;
                verdicts.push(Some(true));
                let terrain = &world.terrain;
                let clearance = |st: &solar_uav_model::kinematics::State| {
                    solar_uav_plan::validate::clearance_for_report_m(
                        terrain,
                        st.x_m,
                        st.y_m,
                        st.z_m,
                        CLEARANCE_REPORT_CAP_M,
                    )
                };
                write_atomically(&dir.join("controls.csv"), |w| {
                    solar_uav_mission::outputs::write_controls_csv(w, &tour.segments)
                })
                .map_err(Failure::io)?;
                let frame = solar_uav_mission::geography::local_frame(&s, &file)?;
                write_atomically(&dir.join("trajectory.csv"), |w| {
                    solar_uav_mission::outputs::write_trajectory_csv(w, &rows, &clearance, &frame)
                })
                .map_err(Failure::io)?;
                tour_rows.push((*name, rows));
            }
            solar_uav_plan::planner::Outcome::Infeasible {
                failed_leg,
                best_energy_wh,
                ..
            } => {
                let to = planning
                    .goal_names
                    .get(*failed_leg)
                    .cloned()
                    .unwrap_or_default();
                eprintln!(
                    "{name}: no tour: leg {} (to {to}) never entered its neighbourhood; best residual energy reached there {best_energy_wh:.2} Wh",
                    failed_leg + 1
                );
                verdicts.push(None);
                remove_tour_files(&dir);
            }
        }
    }
    let runs_named: Vec<(&str, &solar_uav_plan::planner::AlgorithmRun, Option<bool>)> = vec![
        ("rrt", &runs.rrt, verdicts[0]),
        ("rrt_star", &runs.rrt_star, verdicts[1]),
        ("shortened", &runs.shortened, verdicts[2]),
    ];
    let mut summary = solar_uav_mission::outputs::summary_json(&s, &planning, &runs_named);
    if let Some(m) = min_energy_json {
        summary["min_initial_energy"] = m;
    }
    if let Some(t) = args.time_limit {
        summary["time_limit"] = serde_json::json!({
            "seconds": t,
            "reached": limit_reached,
        });
    }
    // A tour that failed the independent check is not reported (`algorithm_json` leaves
    // out its metrics); the check's finding says why.
    for (name, v) in &rejections {
        summary["algorithms"][*name]["rejection"] = serde_json::Value::String(v.clone());
    }
    let text = serde_json::to_string_pretty(&summary).expect("summary serialises");
    write_atomically(&args.out.join("summary.json"), |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })
    .map_err(Failure::io)?;
    // Ground-station exports of every reported tour (they read summary.json back).
    for (name, _, verdict) in &runs_named {
        if *verdict == Some(true) {
            let dir = args.out.join(name);
            let tour =
                solar_uav_mission::export::tour_export_from_dir(&dir).map_err(Failure::io)?;
            solar_uav_mission::export::write_exports(
                &dir,
                &tour,
                &solar_uav_mission::export::ExportFormat::ALL,
            )
            .map_err(Failure::io)?;
        }
    }
    print_table3(&summary);
    if !args.no_report {
        crate::report::write_plan_report(
            &args.out, &s, &world, &planning, &summary, &tour_rows, &verdicts,
        )?;
    }
    eprintln!("wrote {}", args.out.display());
    if any_feasible {
        Ok(())
    } else if limit_reached {
        Err(Failure {
            code: 1,
            message: format!(
                "no tour within the limit of {} s (--time-limit; see summary.json)",
                args.time_limit.unwrap_or_default()
            ),
        })
    } else {
        Err(Failure {
            code: 1,
            message: "no feasible tour (see summary.json)".to_string(),
        })
    }
}

fn remove_tour_files(dir: &std::path::Path) {
    for f in [
        "controls.csv",
        "trajectory.csv",
        "tour.plan",
        "tour.waypoints",
        "tour.kml",
        "tour.geojson",
    ] {
        let _ = std::fs::remove_file(dir.join(f));
    }
}

/// Prints the paper's Table 3 for the three algorithms.
fn print_table3(summary: &serde_json::Value) {
    let a = &summary["algorithms"];
    let cell = |name: &str, key: &str, scale: f64, decimals: usize| -> String {
        match a[name][key].as_f64() {
            Some(v) if a[name]["feasible"].as_bool() == Some(true) || key == "planning_time_s" => {
                format!("{:.*}", decimals, v * scale)
            }
            _ => "—".to_string(),
        }
    };
    outln!(
        "{:<26}{:>15}{:>15}{:>15}",
        "Table 3",
        "rrt (1)",
        "rrt_star (2)",
        "shortened (3)"
    );
    let rows: [(&str, &str, f64, usize); 6] = [
        ("Completion time [h]", "completion_time_h", 1.0, 2),
        ("Residual energy [Wh]", "residual_energy_wh", 1.0, 1),
        ("Energy consumption [Wh]", "energy_consumed_wh", 1.0, 1),
        ("Energy harvesting [Wh]", "energy_harvested_wh", 1.0, 1),
        ("In-shadow ratio [%]", "in_shadow_ratio", 100.0, 1),
        ("Planning time [s]", "planning_time_s", 1.0, 2),
    ];
    for (label, key, scale, dec) in rows {
        outln!(
            "{:<26}{:>15}{:>15}{:>15}",
            label,
            cell("rrt", key, scale, dec),
            cell("rrt_star", key, scale, dec),
            cell("shortened", key, scale, dec)
        );
    }
    outln!(
        "{:<26}{:>15.2}  (proven, for this visiting order)",
        "Lower bound [h]",
        a["rrt"]["lower_bound_h"].as_f64().unwrap_or(f64::NAN)
    );
}

/// Arguments of `solar-uav validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// A tour folder written by `solar-uav plan`, e.g. out/rrt_star (its parent holds summary.json).
    pub tour: PathBuf,
}

/// `solar-uav validate DIR/ALG`: re-simulates the tour independently and checks (10a)–(10e).
pub fn validate(args: ValidateArgs) -> Result<(), Failure> {
    let dir = &args.tour;
    let parent = dir
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|| PathBuf::from("."));
    let summary_path = parent.join("summary.json");
    let read = |p: &std::path::Path| {
        solar_uav_mission::summary_reader::read_input_file(p).map_err(Failure::input)
    };
    let summary_text = read(&summary_path)?;
    let name = summary_path.display().to_string();
    let mut scenario =
        solar_uav_mission::summary_reader::read_summary_scenario(&summary_text, &name)
            .map_err(Failure::input)?;
    let controls_path = dir.join("controls.csv");
    let segments = solar_uav_mission::outputs::read_controls_csv(
        &read(&controls_path)?,
        &controls_path.display().to_string(),
    )
    .map_err(Failure::input)?;
    let traj_path = dir.join("trajectory.csv");
    let samples = match traj_path.exists().then(|| read(&traj_path)).transpose()? {
        Some(t) => {
            solar_uav_mission::outputs::read_trajectory_csv(&t, &traj_path.display().to_string())
                .map_err(Failure::input)?
        }
        None => Vec::new(),
    };
    // The world (clearance map) only once every input file has been read and checked.
    let world = solar_uav_mission::world::build_world_resolving(&mut scenario, &name)?;
    let planning = solar_uav_mission::planning::prepare(&scenario, &world, &name)?;
    let setup = planning.validation_setup(&scenario, &world);
    let report = solar_uav_plan::validate::validate_tour(&setup, &segments, &samples);
    if let Some(v) = &report.violation {
        outln!("INVALID {}: {v}", dir.display());
        return Err(Failure {
            code: 1,
            message: format!("{}: {v}", dir.display()),
        });
    }
    // The replay must reproduce the trajectory the planner wrote.
    if !samples.is_empty()
        && (report.max_position_difference_m > 1.0 || report.max_energy_difference_wh > 0.1)
    {
        let msg = format!(
            "{}: trajectory.csv is not the replay of controls.csv (position differs by up to {:.3} m, energy by {:.4} Wh)",
            dir.display(),
            report.max_position_difference_m,
            report.max_energy_difference_wh
        );
        outln!("INVALID {msg}");
        return Err(Failure {
            code: 1,
            message: msg,
        });
    }
    outln!(
        "valid {}: {} steps of ≤ 1 s; sites entered at {:?} s; least energy {:.3} Wh; least clearance {:.1} m; final energy {:.3} Wh; replay matches trajectory.csv to {:.3} m and {:.4} Wh",
        dir.display(),
        report.steps,
        report.goal_entries_s.iter().map(|t| t.round() as i64).collect::<Vec<_>>(),
        report.min_energy_wh,
        report.min_clearance_m,
        report.final_energy_wh,
        report.max_position_difference_m,
        report.max_energy_difference_wh
    );
    Ok(())
}

/// Arguments of `solar-uav export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// A tour folder written by `solar-uav plan`, e.g. out/shortened (its parent holds summary.json).
    pub tour: PathBuf,
    /// plan (QGroundControl .plan), waypoints (QGC WPL 110), kml, geojson, or all.
    #[arg(long, default_value = "all")]
    pub format: String,
    /// Output file (one format only; default: DIR/ALG/tour.plan, tour.waypoints, tour.kml, tour.geojson).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `solar-uav export DIR/ALG --format FMT`: writes the tour for a ground station.
pub fn export(args: ExportArgs) -> Result<(), Failure> {
    use solar_uav_mission::export::{tour_export_from_dir, write_exports, ExportFormat};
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
    let tour = tour_export_from_dir(&args.tour).map_err(Failure::input)?;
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
    Ok(())
}
