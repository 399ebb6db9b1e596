//! `solar-uav replan`: the rest of a mission planned again from a state in
//! the air: the state of a planned tour at a time (`DIR/ALG --at-s T`), a
//! JSON state (`--state`) or the last state in a MAVLink telemetry log
//! (`--state-from-tlog`). The rest of the mission is a scenario of its own
//! (its start the state's time, its sites the remaining ones in order, its
//! depot the original one or `--home`), prepared with the state as the
//! initial state and planned, checked and written exactly as `plan` does.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{ArgGroup, Args};
use serde_json::{json, Value};
use solar_uav_io::outputs::read_controls_csv;
use solar_uav_io::summary_reader::{
    read_input_file, read_summary_air_start, read_summary_scenario,
};
use solar_uav_plan::tour::state_at;
use solar_uav_plan::Method;
use solar_uav_scenario::{
    utc_offset, Altitude, GeoPosition, InitialHeading, Point, Scenario, ScenarioError,
    VisitingOrder,
};
use solar_uav_setup::terrain::absolutize_file_paths;
use solar_uav_setup::world::{build_world, build_world_resolving_within};
use solar_uav_setup::{budget, planning::visiting_order, prepare_from, Prepared};

use super::plan::{
    check_flags, check_output_folder, prepare_within_budget, run_and_report, set_overrides, Run,
    RunArgs, SummaryExtras,
};
use super::replan_state::{read_state_json, read_state_tlog, AirState, Labels, Position};
use crate::input::load_scenario;
use crate::Failure;

/// Examples and exit codes, after the flags in `replan --help`.
const AFTER_HELP: &str = "\
The state is the position, attitude, energy and time of day; the sites already visited are not \
planned again. The rest of the mission is flown from that state (t = 0 at its time) through the \
remaining sites and back to the depot (or --home), planned, checked by the independent validator \
and written like `plan` writes a mission: OUT/summary.json (its initial_state the state, and a \
\"replan\" object: where the state came from, the state as a --state file would give it, the \
sites visited and the sites planned), OUT/<method>/{controls,trajectory}.csv, the ground-station \
exports and OUT/report.html. `solar-uav validate OUT/<method>` checks a re-planned tour from its \
own start.

Order of the remaining sites: the order of --remaining when given; otherwise the order of the \
original tour (DIR/ALG) or, from --state or a log, the order `plan` visits the scenario's sites \
in (visiting_order \"given\": the file's; \"tsp\" and \"fastest\": the shortest closed tour from \
the depot), without the sites visited. From a state with every site visited the rest of the \
mission is the flight back to the depot (or --home) alone.

The state's conventions: positions are WGS 84 with altitudes above mean sea level, or x_m, y_m, z_m \
in the scenario's local frame (every scenario has one, at place.latitude_deg/longitude_deg, the \
built-in synthetic range too); heading_deg is the true heading, clockwise from north, turned into \
the planner's ψ (counter-clockwise from east) at the state's own position; pitch_deg is the flight \
path angle θ, nose up positive (the point-mass model has no angle of attack). From a log: \
GLOBAL_POSITION_INT lat/lon (1e-7 deg), alt (mm), hdg (cdeg; ATTITUDE.yaw when it is unknown); \
ATTITUDE pitch; BATTERY_STATUS energy_consumed (hJ, the energy drawn since the battery was full at \
E_max, to 0.014 Wh) or battery_remaining (% of E_max, to 0.5 %); SYSTEM_TIME time_unix_usec, \
advanced to the position's time_boot_ms; only the messages of the vehicle (the system id of the \
last GLOBAL_POSITION_INT). docs/MODEL.md has the details.

Examples:
  solar-uav plan my.toml --out out
  solar-uav replan out/fastest --at-s 1800 --out out-replan
  solar-uav replan my.toml --state state.json --methods fastest --out out-replan
  solar-uav replan my.toml --state-from-tlog flight.tlog --home -33.70,151.40,7600 --out out-home

Exit codes: 0 a validated tour of the rest of the mission; 1 none found (the reason is printed; \
summary.json says how far each method got); 2 bad input (one line naming the file or flag, the \
value and what is allowed), nothing written.";

/// Arguments of `solar-uav replan`.
#[derive(Args, Debug)]
#[command(
    group(ArgGroup::new("from").required(true).args(["at_s", "state", "state_from_tlog"])),
    after_long_help = AFTER_HELP
)]
pub struct ReplanArgs {
    /// With --at-s: a tour folder written by `plan` or `replan` (DIR/ALG; DIR holds
    /// summary.json). With --state or --state-from-tlog: the scenario file (default: the
    /// built-in scenario).
    pub source: Option<PathBuf>,
    /// Re-plan from the tour DIR/ALG as it is T seconds after its start: its state replayed
    /// exactly from controls.csv (a trajectory.csv row when T is on one); the sites entered
    /// at or before T are visited. From 0 to below the tour's completion.
    #[arg(
        long = "at-s",
        value_name = "T",
        requires = "source",
        allow_hyphen_values = true
    )]
    pub at_s: Option<f64>,
    /// Re-plan from the state in this JSON file: lat_deg, lon_deg, alt_amsl_m (or x_m, y_m,
    /// z_m in the local frame), heading_deg (true, clockwise from north), pitch_deg (nose up
    /// positive), energy_wh, time (RFC 3339) and visited (site names, default none).
    #[arg(long, value_name = "FILE")]
    pub state: Option<PathBuf>,
    /// Re-plan from the vehicle's last GLOBAL_POSITION_INT, ATTITUDE, BATTERY_STATUS and
    /// SYSTEM_TIME in this MAVLink telemetry log. Energy: E_max − energy_consumed, or
    /// battery_remaining % of E_max when the autopilot does not estimate the energy.
    #[arg(long = "state-from-tlog", value_name = "FILE.tlog")]
    pub state_from_tlog: Option<PathBuf>,
    /// The sites to fly, comma-separated, in this order (default: those not yet visited, in
    /// the original order).
    #[arg(long, value_name = "NAMES")]
    pub remaining: Option<String>,
    /// With --state-from-tlog: the sites already visited, comma-separated (default: those
    /// whose neighbourhood a logged GLOBAL_POSITION_INT lies in).
    #[arg(long, value_name = "NAMES")]
    pub visited: Option<String>,
    /// End the tour here instead of the depot: latitude and longitude [deg] and the altitude
    /// above sea level [m], e.g. -33.70,151.40,7600.
    #[arg(long, value_name = "LAT,LON,ALT", allow_hyphen_values = true)]
    pub home: Option<String>,
    /// Output folder (not the folder of the tour re-planned from).
    #[arg(long, default_value = "out-replan")]
    pub out: PathBuf,
    /// The flags `replan` shares with `plan`.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Where the rest of the mission comes from: the mission's scenario, the state,
/// and the mission's sites in the order the tour flies them.
struct Origin {
    /// The mission's scenario (the stored one of a planned tour).
    base: Scenario,
    /// Its name in messages.
    file: String,
    /// The file relative terrain paths are taken from.
    scenario_path: Option<PathBuf>,
    /// The state.
    state: AirState,
    /// Every site of the mission in the order its tour flies them.
    order: Vec<String>,
    /// What summary.json's `replan` says of the origin.
    record: serde_json::Map<String, Value>,
}

/// `solar-uav replan`: the rest of the mission from a state in the air.
pub fn replan(args: ReplanArgs) -> Result<(), Failure> {
    let started = Instant::now();
    let methods = check_flags(&args.run)?;
    check_output_folder(&args.out)?;
    if args.visited.is_some() && args.state_from_tlog.is_none() {
        return Err(Failure::input(
            "--visited: allowed: with --state-from-tlog only (from --at-s the sites visited are those entered by T; a --state file lists them in its field visited)",
        ));
    }
    let home = args.home.as_deref().map(parse_home).transpose()?;
    let origin = if let Some(t) = args.at_s {
        from_tour(&args, t)?
    } else if let Some(p) = &args.state {
        from_state_file(&args, p)?
    } else if let Some(p) = &args.state_from_tlog {
        from_tlog(&args, p)?
    } else {
        return Err(Failure::input(
            "one of --at-s, --state, --state-from-tlog is required",
        ));
    };
    let Origin {
        base,
        file,
        scenario_path,
        state,
        order,
        mut record,
    } = origin;
    let (remaining, order_from) = match &args.remaining {
        Some(list) => (
            site_names(list, "--remaining", &base, &file)?,
            "--remaining",
        ),
        None => (
            order
                .iter()
                .filter(|n| !state.visited.contains(n))
                .cloned()
                .collect(),
            "the original order",
        ),
    };
    let frame = base.local_frame(&file)?;
    let offset = utc_offset(base.place.utc_offset_h).ok_or_else(|| {
        Failure::input(format!(
            "{file}: place.utc_offset_h = {}: allowed: a UTC offset in quarter hours",
            base.place.utc_offset_h
        ))
    })?;
    let mut checked = base.clone();
    set_overrides(&mut checked, &args.run);
    state.check_pitch_and_energy(&checked)?;
    let mut rest = rest_of_mission(&base, &state, &remaining, &frame, &offset)?;
    if let Some((lat, lon, alt, _)) = home {
        rest.mission.depot = Point {
            x_m: f64::NAN,
            y_m: f64::NAN,
            z_m: alt,
            geo: Some(GeoPosition {
                lat_deg: lat,
                lon_deg: lon,
                altitude: Some(Altitude::AmslM(alt)),
            }),
        };
    }
    let home_shown = args.home.clone();
    let as_home = |e: ScenarioError| -> Failure {
        match &home_shown {
            Some(h) if e.field.starts_with("mission.depot") => {
                Failure::input(format!("--home {h}: {}", e.message))
            }
            _ => Failure::from(e),
        }
    };
    set_overrides(&mut rest, &args.run);
    rest.validate_rest_of_mission(&file).map_err(|e| {
        Failure::input(format!(
            "{e} (the scenario of the rest of the mission from {}, after --seed/--k/--reserve-wh)",
            state.labels.source
        ))
    })?;
    absolutize_file_paths(&mut rest, scenario_path.as_deref());
    budget::check_before_loading(&rest, args.run.memory_budget_mb, &file)?;
    let world = build_world_resolving_within(&mut rest, &file, Some(args.run.memory_budget_mb))
        .map_err(as_home)?;
    if let Some(note) = &world.terrain_note {
        eprintln!("{note}");
    }
    world.check_memory_budget(&rest, args.run.memory_budget_mb, &file)?;
    let air = state.air_start(&rest, &world, &frame)?;
    let planning = prepare_from(&rest, &world, &file, Some(&air)).map_err(as_home)?;
    let prepared = Prepared {
        scenario: rest,
        world,
        planning,
    };
    record.insert("state".into(), state.to_json(&offset));
    record.insert("visited".into(), json!(state.visited));
    record.insert("sites".into(), json!(remaining));
    record.insert("order_from".into(), json!(order_from));
    record.insert(
        "home".into(),
        match home {
            Some((lat, lon, alt, _)) => json!({"lat_deg": lat, "lon_deg": lon, "alt_amsl_m": alt}),
            None => Value::Null,
        },
    );
    eprintln!(
        "re-planning from {}: {} (visited: {}), back to {}",
        state.labels.source,
        if remaining.is_empty() {
            "no site left".to_string()
        } else {
            format!("sites {}", remaining.join(", "))
        },
        if state.visited.is_empty() {
            "none".to_string()
        } else {
            state.visited.join(", ")
        },
        if home.is_some() {
            "--home"
        } else {
            "the depot"
        }
    );
    let run = Run {
        args: &args.run,
        methods,
        out: &args.out,
        file: &file,
        started,
    };
    run_and_report(
        &prepared,
        &run,
        SummaryExtras {
            min_initial_energy: None,
            replan: Some(Value::Object(record)),
        },
    )
}

/// `--home lat,lon,alt`: latitude, longitude [deg], altitude [m] and the text.
fn parse_home(text: &str) -> Result<(f64, f64, f64, String), Failure> {
    let bad = || {
        Failure::input(format!(
            "--home {text}: allowed: LAT,LON,ALT: a latitude from -90 to 90 and a longitude from -180 to 180 [deg] and an altitude above sea level [m], e.g. -33.70,151.40,7600"
        ))
    };
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let [lat, lon, alt] = parts[..] else {
        return Err(bad());
    };
    let valid = alt.is_finite() && (-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon);
    if !valid {
        return Err(bad());
    }
    Ok((lat, lon, alt, text.to_string()))
}

/// Names of `list` (comma-separated), each a site of `s` and none twice.
fn site_names(list: &str, flag: &str, s: &Scenario, file: &str) -> Result<Vec<String>, Failure> {
    let mut names: Vec<String> = Vec::new();
    for n in list.split(',').map(str::trim) {
        if !s.sites.iter().any(|site| site.name == n) {
            return Err(Failure::input(format!(
                "{flag} {list}: {n:?} is not a site of {file}; allowed: names of its sites ({})",
                site_list(s)
            )));
        }
        if names.iter().any(|m| m == n) {
            return Err(Failure::input(format!(
                "{flag} {list}: {n:?} is named twice; allowed: each site once"
            )));
        }
        names.push(n.to_string());
    }
    Ok(names)
}

/// The site names of `s`, comma-separated.
fn site_list(s: &Scenario) -> String {
    s.sites
        .iter()
        .map(|x| x.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The state's visited sites are sites of `s`, each once.
fn check_visited(state: &AirState, s: &Scenario, file: &str) -> Result<(), Failure> {
    for (i, n) in state.visited.iter().enumerate() {
        if !s.sites.iter().any(|site| &site.name == n) {
            return Err(Failure::input(format!(
                "{}: {} names {n:?}, which is not a site of {file}; allowed: names of its sites ({})",
                state.labels.source,
                state.labels.visited,
                site_list(s)
            )));
        }
        if state.visited[..i].contains(n) {
            return Err(Failure::input(format!(
                "{}: {} names {n:?} twice; allowed: each site once",
                state.labels.source, state.labels.visited
            )));
        }
    }
    Ok(())
}

/// The scenario of the rest of the mission: `base` starting at the state's
/// time, in its attitude and with its energy, through `remaining` in that
/// order (the file order, `visiting_order = "given"`).
fn rest_of_mission(
    base: &Scenario,
    state: &AirState,
    remaining: &[String],
    frame: &solar_uav_world::geodesy::LocalFrame,
    offset: &chrono::FixedOffset,
) -> Result<Scenario, Failure> {
    let mut rest = base.clone();
    rest.sites = remaining
        .iter()
        .filter_map(|n| base.sites.iter().find(|s| &s.name == n).cloned())
        .collect();
    rest.mission.visiting_order = VisitingOrder::Given;
    rest.time.start_local = state
        .time
        .with_timezone(offset)
        .naive_local()
        .format("%Y-%m-%dT%H:%M:%S%.f")
        .to_string();
    rest.energy.e0_wh = state.energy_wh;
    rest.mission.initial_theta_deg = state.pitch_deg;
    let psi = match state.position {
        Position::Geo {
            lat_deg, lon_deg, ..
        } => Some(frame.psi_of_heading_rad(lat_deg, lon_deg, state.heading_deg)),
        Position::Local { x_m, y_m, .. } => frame
            .to_geographic(x_m, y_m)
            .map(|(lat, lon)| frame.psi_of_heading_rad(lat, lon, state.heading_deg)),
    };
    if let Some(psi) = psi {
        rest.mission.initial_psi_deg = InitialHeading::Degrees(psi.to_degrees());
    }
    Ok(rest)
}

/// `replan DIR/ALG --at-s T`: the tour's state at T, replayed from its controls.
fn from_tour(args: &ReplanArgs, t: f64) -> Result<Origin, Failure> {
    let Some(dir) = args.source.as_deref() else {
        return Err(Failure::input(
            "--at-s: allowed: with a tour folder DIR/ALG",
        ));
    };
    let shown = dir.display().to_string();
    let method = dir
        .file_name()
        .and_then(|n| n.to_str())
        .and_then(Method::from_name)
        .ok_or_else(|| {
            Failure::input(format!(
                "{shown}: allowed: a tour folder DIR/ALG written by plan or replan, ALG one of {}",
                Method::ALL.map(Method::name).join(", ")
            ))
        })?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    refuse_same_folder(&args.out, &parent)?;
    let summary_path = parent.join("summary.json");
    let name = summary_path.display().to_string();
    let text = read_input_file(&summary_path).map_err(Failure::input)?;
    let mut scenario = read_summary_scenario(&text, &name).map_err(Failure::input)?;
    let air = read_summary_air_start(&text, &name).map_err(Failure::input)?;
    let summary: Value = serde_json::from_str(&text)
        .map_err(|e| Failure::input(format!("{name}: not JSON: {e}")))?;
    let alg = &summary["algorithms"][method.name()];
    if alg["validated"] != Value::Bool(true) {
        return Err(Failure::input(format!(
            "{shown}: {name} has no validated tour of {}; allowed: a tour that plan or replan reported (\"validated\": true)",
            method.name()
        )));
    }
    let sites: Vec<String> = summary["sites"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|s| s["name"].as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let entries: Vec<f64> = alg["site_entry_times_s"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    // A plan has a site; a re-plan after the last site has none, only the depot.
    let replanned = summary.get("replan").is_some();
    if (sites.is_empty() && !replanned) || entries.len() != sites.len() + 1 {
        return Err(Failure::input(format!(
            "{name}: algorithms.{}.site_entry_times_s has {} entries for {} sites; allowed: one per site and one for the depot",
            method.name(),
            entries.len(),
            sites.len()
        )));
    }
    let completion = entries[entries.len() - 1];
    if !(t.is_finite() && t >= 0.0 && t < completion) {
        return Err(Failure::input(format!(
            "--at-s {t}: allowed: a time from 0 to below the tour's completion at {completion} s ({shown})"
        )));
    }
    let controls_path = dir.join("controls.csv");
    let controls = read_controls_csv(
        &read_input_file(&controls_path).map_err(Failure::input)?,
        &controls_path.display().to_string(),
    )
    .map_err(Failure::input)?;
    absolutize_file_paths(&mut scenario, Some(&summary_path));
    let original = prepare_within_budget(
        scenario.clone(),
        Some(&summary_path),
        args.run.memory_budget_mb,
        &name,
        air.as_ref(),
    )?;
    let p = &original.planning;
    let at = state_at(&p.model, &p.env, &p.initial, &controls, t).map_err(|(i, v)| {
        Failure::input(format!(
            "{}: segment {} ({v:?}) before --at-s {t}; allowed: a tour that passes `solar-uav validate {shown}`",
            controls_path.display(),
            i + 1
        ))
    })?;
    let frame = original.scenario.local_frame(&name)?;
    let (lat, lon) = frame
        .to_geographic(at.state.x_m, at.state.y_m)
        .ok_or_else(|| {
            Failure::input(format!("{shown}: the state at --at-s {t} is off the Earth"))
        })?;
    let time = p.start + chrono::Duration::nanoseconds((t * 1e9).round() as i64);
    let mut visited: Vec<String> = summary["replan"]["visited"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    visited.extend(
        sites
            .iter()
            .zip(&entries)
            .filter(|(_, &e)| e <= t)
            .map(|(s, _)| s.clone()),
    );
    let source = format!("{shown} at --at-s {t}");
    let label = |what: &str| format!("the state's {what}");
    let state = AirState {
        position: Position::Geo {
            lat_deg: lat,
            lon_deg: lon,
            alt_amsl_m: at.state.z_m,
        },
        heading_deg: frame.heading_of_psi_deg(lat, lon, at.state.psi_rad),
        pitch_deg: at.state.theta_rad.to_degrees(),
        energy_wh: at.energy_wh,
        time,
        visited,
        labels: Labels {
            source: source.clone(),
            position: label("position"),
            altitude: label("altitude"),
            pitch: label("pitch"),
            energy: label("energy"),
            visited: label("visited sites"),
        },
    };
    let mut record = serde_json::Map::new();
    record.insert("from".into(), json!(shown));
    record.insert("at_s".into(), json!(t));
    record.insert("visited_from".into(), json!("site_entry_times_s"));
    Ok(Origin {
        base: scenario,
        file: name,
        scenario_path: Some(summary_path),
        state,
        order: sites,
        record,
    })
}

/// Refuses an output folder that is the folder re-planned from.
fn refuse_same_folder(out: &Path, source: &Path) -> Result<(), Failure> {
    let same = match (std::fs::canonicalize(out), std::fs::canonicalize(source)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(Failure::input(format!(
            "--out {}: allowed: a folder other than {} (it holds the tour re-planned from)",
            out.display(),
            source.display()
        )));
    }
    Ok(())
}

/// The mission's scenario (SCENARIO or the built-in one) for `--state` and
/// `--state-from-tlog`, and its sites in the order `plan` flies them.
fn mission_scenario(args: &ReplanArgs) -> Result<(Scenario, String, Vec<String>), Failure> {
    let (mut s, file) = load_scenario(args.source.as_ref())?;
    absolutize_file_paths(&mut s, args.source.as_deref());
    let order = match s.mission.visiting_order {
        VisitingOrder::Given => s.sites.iter().map(|x| x.name.clone()).collect(),
        VisitingOrder::Tsp | VisitingOrder::Fastest => {
            budget::check_before_loading(&s, args.run.memory_budget_mb, &file)?;
            let world = build_world(&s, &file)?;
            visiting_order(&s, &world)
                .into_iter()
                .map(|i| world.sites[i].name.clone())
                .collect()
        }
    };
    Ok((s, file, order))
}

/// `replan SCENARIO --state state.json`.
fn from_state_file(args: &ReplanArgs, path: &Path) -> Result<Origin, Failure> {
    let state = read_state_json(path)?;
    let (base, file, order) = mission_scenario(args)?;
    check_visited(&state, &base, &file)?;
    let mut record = serde_json::Map::new();
    record.insert("from".into(), json!(path.display().to_string()));
    record.insert("visited_from".into(), json!("the state file"));
    Ok(Origin {
        base,
        file,
        scenario_path: args.source.clone(),
        state,
        order,
        record,
    })
}

/// `replan SCENARIO --state-from-tlog FILE.tlog`.
fn from_tlog(args: &ReplanArgs, path: &Path) -> Result<Origin, Failure> {
    let (base, file, order) = mission_scenario(args)?;
    let log = read_state_tlog(path, base.energy.e_max_wh)?;
    let mut state = log.state;
    let visited_from = match &args.visited {
        Some(list) => {
            state.visited = site_names(list, "--visited", &base, &file)?;
            "--visited"
        }
        None => {
            state.visited = visited_along(&log.track, &base, &file, args.run.memory_budget_mb)?;
            "the logged track"
        }
    };
    let mut record = serde_json::Map::new();
    record.insert("from".into(), json!(path.display().to_string()));
    record.insert("visited_from".into(), json!(visited_from));
    record.insert("energy_from".into(), json!(log.energy_from));
    Ok(Origin {
        base,
        file,
        scenario_path: args.source.clone(),
        state,
        order,
        record,
    })
}

/// The sites of `s` whose neighbourhood some position of `track` (latitude,
/// longitude [deg], altitude [m]) lies in, in the order first entered.
fn visited_along(
    track: &[[f64; 3]],
    s: &Scenario,
    file: &str,
    memory_budget_mb: u64,
) -> Result<Vec<String>, Failure> {
    budget::check_before_loading(s, memory_budget_mb, file)?;
    let world = build_world(s, file)?;
    let frame = s.local_frame(file)?;
    let mut first: Vec<(usize, String)> = Vec::new();
    for site in &world.sites {
        let entered = track.iter().position(|&[lat, lon, alt]| {
            let (x, y) = frame.to_local_xy(lat, lon);
            site.neighbourhood.contains_point(x, y, alt)
        });
        if let Some(k) = entered {
            first.push((k, site.name.clone()));
        }
    }
    first.sort();
    Ok(first.into_iter().map(|(_, n)| n).collect())
}
