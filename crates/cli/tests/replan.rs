//! `solar-uav replan`: the rest of a mission planned from a state in the air.
//!
//! On the small plateau of the other tests (two sites, A then B) with
//! `fastest` only: a replan from the middle of a planned tour visits exactly
//! the remaining site, is validated and starts in the tour's state there; at
//! T = 0 it plans the whole tour again; after the last site it plans the
//! flight back to the depot alone; `--remaining` and `--home` change the
//! sites and the end; a JSON state gives the same replan as `--at-s`; a
//! telemetry log written by pymavlink gives the state of the JSON it was
//! written from; and bad input is refused with one line and exit code 2.
//!
//! The log is written by `clients/write_tlog.py` with the venv `.ci/run`
//! makes (`.ci/venv`, or `SOLAR_UAV_PYTHON`); without it those checks are
//! skipped with a message, except under CI (`CI=true`), where a missing venv
//! fails.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use solar_uav_world::geodesy::LocalFrame;

mod common;
use common::{read, read_summary, run, small_scenario, stderr, text, workspace};

/// Every command runs `fastest` only, without the report: quick.
const QUICK: [&str; 3] = ["--methods", "fastest", "--no-report"];

fn scratch(name: &str) -> PathBuf {
    common::scratch("replan", name)
}

/// The small scenario planned into `dir/plan`; its scenario file and the plan's folder.
fn planned(dir: &Path) -> (PathBuf, PathBuf) {
    let scenario = small_scenario(dir);
    let out = dir.join("plan");
    let o = common::plan(&scenario, &out, &QUICK);
    assert!(o.status.success(), "{}", text(&o));
    (scenario, out)
}

/// `solar-uav replan ARGS… --out OUT` with [`QUICK`].
fn replan(args: &[&str], out: &Path) -> Output {
    let mut a = vec!["replan"];
    a.extend(args);
    a.extend(["--out", out.to_str().unwrap()]);
    a.extend(QUICK);
    run(&a)
}

/// The site names of a summary, in visiting order.
fn sites(summary: &Value) -> Vec<String> {
    summary["sites"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap().to_string())
        .collect()
}

/// `fastest`'s site entry times [s] in a summary.
fn entries(summary: &Value) -> Vec<f64> {
    summary["algorithms"]["fastest"]["site_entry_times_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// The rows of a `trajectory.csv`, as numbers.
fn trajectory(dir: &Path) -> Vec<Vec<f64>> {
    read(&dir.join("trajectory.csv"))
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect()
}

/// Column indices of `trajectory.csv`.
const T: usize = 0;
const X: usize = 1;
const Y: usize = 2;
const Z: usize = 3;
const THETA: usize = 4;
const PSI: usize = 5;
const ENERGY: usize = 8;
const LAT: usize = 13;
const LON: usize = 14;

/// `a − b` reduced to (−π, π].
fn angle_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// The instant of an RFC 3339 string.
fn instant(s: &Value) -> chrono::DateTime<chrono::FixedOffset> {
    chrono::DateTime::parse_from_rfc3339(s.as_str().unwrap()).unwrap()
}

/// The tour in `dir` passes `solar-uav validate`.
fn assert_validates(dir: &Path) {
    let o = run(&["validate", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
}

/// A replan's summary reports a validated `fastest` tour of `want` sites.
fn assert_validated_tour_of(summary: &Value, want: &[&str]) {
    assert_eq!(sites(summary), want);
    let f = &summary["algorithms"]["fastest"];
    assert_eq!(f["validated"], Value::Bool(true), "{f}");
    assert_eq!(entries(summary).len(), want.len() + 1);
}

/// The trajectory row nearest the middle between the first two site entries.
fn middle_row(plan: &Path) -> Vec<f64> {
    let e = entries(&read_summary(plan));
    let mid = 0.5 * (e[0] + e[1]);
    trajectory(&plan.join("fastest"))
        .into_iter()
        .min_by(|a, b| (a[T] - mid).abs().total_cmp(&(b[T] - mid).abs()))
        .unwrap()
}

#[test]
fn replan_from_the_middle_visits_the_remaining_site_and_starts_in_the_tours_state() {
    let dir = scratch("middle");
    let (_, plan) = planned(&dir);
    let original = read_summary(&plan);
    assert_eq!(sites(&original), ["A", "B"]);
    let row = middle_row(&plan);
    let t = row[T];
    let e = entries(&original);
    assert!(e[0] < t && t < e[1], "{t} between {e:?}");

    // On a trajectory row: the state of that row.
    let out = dir.join("middle");
    let tour = plan.join("fastest");
    let o = replan(&[tour.to_str().unwrap(), "--at-s", &t.to_string()], &out);
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    assert_validates(&out.join("fastest"));
    let i = &s["initial_state"];
    let f = |k: &str| i[k].as_f64().unwrap();
    // trajectory.csv has 3 decimals of metres, 9 of radians and 6 of watt-hours.
    assert!((f("x_m") - row[X]).abs() < 6e-4, "{i} vs {row:?}");
    assert!((f("y_m") - row[Y]).abs() < 6e-4, "{i} vs {row:?}");
    assert!((f("z_m") - row[Z]).abs() < 6e-4, "{i} vs {row:?}");
    assert!((f("theta_rad") - row[THETA]).abs() < 1e-8);
    assert!(angle_difference(f("psi_rad"), row[PSI]).abs() < 1e-8);
    assert!((f("energy_wh") - row[ENERGY]).abs() < 6e-7);
    let start = instant(&original["initial_state"]["start_time"]);
    let want = start + chrono::Duration::milliseconds((t * 1000.0).round() as i64);
    assert_eq!(instant(&i["start_time"]), want);
    let r = &s["replan"];
    assert_eq!(r["from"], tour.display().to_string());
    assert_eq!(r["at_s"].as_f64(), Some(t));
    assert_eq!(r["visited"], serde_json::json!(["A"]));
    assert_eq!(r["sites"], serde_json::json!(["B"]));
    assert!(!out.join("report.html").exists());

    // Between two rows: the row before flown on under its control for the rest.
    let t_off = t + 0.37;
    let out_off = dir.join("off");
    let o = replan(
        &[tour.to_str().unwrap(), "--at-s", &t_off.to_string()],
        &out_off,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out_off);
    assert_validated_tour_of(&s, &["B"]);
    let i = &s["initial_state"];
    let speed = original["scenario"]["aircraft"]["speed_m_s"]
        .as_f64()
        .unwrap();
    let start = solar_uav_model_state(&row);
    let control = solar_uav_model::kinematics::Control {
        mu_rad_s: row[6],
        phi_rad: row[7],
    };
    let flown = solar_uav_model::kinematics::propagate_exact(&start, &control, speed, 0.37);
    let f = |k: &str| i[k].as_f64().unwrap();
    assert!((f("x_m") - flown.x_m).abs() < 2e-3, "{i} vs {flown:?}");
    assert!((f("y_m") - flown.y_m).abs() < 2e-3, "{i} vs {flown:?}");
    assert!((f("z_m") - flown.z_m).abs() < 2e-3, "{i} vs {flown:?}");
    assert!(angle_difference(f("psi_rad"), flown.psi_rad).abs() < 1e-7);
    let want = start_time_plus(&original, t_off);
    assert_eq!(instant(&i["start_time"]), want);

    // A replan of a replan: from its own start, the sites visited before kept.
    let out2 = dir.join("again");
    let e2 = entries(&read_summary(&out));
    let t2 = (0.5 * e2[1]).round();
    let o = replan(
        &[
            out.join("fastest").to_str().unwrap(),
            "--at-s",
            &t2.to_string(),
        ],
        &out2,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s2 = read_summary(&out2);
    assert_validated_tour_of(&s2, &["B"]);
    assert_eq!(s2["replan"]["visited"], serde_json::json!(["A"]));
    assert_validates(&out2.join("fastest"));
}

/// The state of a `trajectory.csv` row.
fn solar_uav_model_state(row: &[f64]) -> solar_uav_model::kinematics::State {
    solar_uav_model::kinematics::State {
        x_m: row[X],
        y_m: row[Y],
        z_m: row[Z],
        theta_rad: row[THETA],
        psi_rad: row[PSI],
    }
}

/// The plan's start time plus `t` [s] (to the nanosecond).
fn start_time_plus(summary: &Value, t: f64) -> chrono::DateTime<chrono::FixedOffset> {
    instant(&summary["initial_state"]["start_time"])
        + chrono::Duration::nanoseconds((t * 1e9).round() as i64)
}

#[test]
fn every_method_reported_from_the_middle_is_validated() {
    let dir = scratch("methods");
    let (_, plan) = planned(&dir);
    let t = middle_row(&plan)[T].to_string();
    let out = dir.join("all");
    let tour = plan.join("fastest");
    let o = run(&[
        "replan",
        tour.to_str().unwrap(),
        "--at-s",
        &t,
        "--out",
        out.to_str().unwrap(),
        "--no-report",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_eq!(sites(&s), ["B"]);
    let algorithms = s["algorithms"].as_object().unwrap();
    assert_eq!(algorithms.len(), 4, "{s}");
    for (name, a) in algorithms {
        if a["feasible"] == Value::Bool(true) {
            assert_eq!(a["validated"], Value::Bool(true), "{name}: {a}");
            assert_validates(&out.join(name));
        } else {
            assert!(!out.join(name).join("controls.csv").exists(), "{name}");
        }
    }
    assert_eq!(s["algorithms"]["fastest"]["validated"], Value::Bool(true));
}

#[test]
fn too_little_energy_gives_no_tour_with_the_reason() {
    let dir = scratch("no-tour");
    let (scenario, plan) = planned(&dir);
    let mut state = state_of_row(&plan, &middle_row(&plan));
    state["energy_wh"] = serde_json::json!(0.001);
    let path = dir.join("empty.json");
    write_json(&path, &state);
    let out = dir.join("out");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state",
            path.to_str().unwrap(),
        ],
        &out,
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let err = stderr(&o);
    assert!(err.contains("no feasible tour"), "{err}");
    assert!(
        err.contains("0.001 Wh in the battery at the start"),
        "{err}"
    );
    assert_eq!(
        read_summary(&out)["algorithms"]["fastest"]["feasible"],
        Value::Bool(false)
    );
}

/// After the last site, the rest of the mission is the flight back to the
/// depot: no site, one goal (the depot's neighbourhood, entered where the
/// tour ends), every method's tour validated again by `validate`, and a
/// replan of that replan accepted too.
#[test]
fn replan_after_the_last_site_flies_back_to_the_depot() {
    let dir = scratch("home");
    let (_, plan) = planned(&dir);
    let e = entries(&read_summary(&plan));
    let after_last = (0.5 * (e[e.len() - 2] + e[e.len() - 1]))
        .round()
        .to_string();
    let out = dir.join("back");
    let tour = plan.join("fastest");
    let o = run(&[
        "replan",
        tour.to_str().unwrap(),
        "--at-s",
        &after_last,
        "--out",
        out.to_str().unwrap(),
        "--no-report",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        stderr(&o).contains("no site left (visited: A, B), back to the depot"),
        "{}",
        text(&o)
    );
    let s = read_summary(&out);
    assert!(sites(&s).is_empty(), "{s}");
    assert_eq!(s["replan"]["sites"], serde_json::json!([]));
    assert_eq!(s["replan"]["visited"], serde_json::json!(["A", "B"]));
    let mut feasible = 0;
    for (name, a) in s["algorithms"].as_object().unwrap() {
        if a["feasible"] == Value::Bool(true) {
            feasible += 1;
            assert_eq!(a["validated"], Value::Bool(true), "{name}: {a}");
            assert_eq!(
                a["site_entry_times_s"].as_array().unwrap().len(),
                1,
                "{name}: {a}"
            );
            assert_validates(&out.join(name));
        }
    }
    assert!(
        s["algorithms"]["fastest"]["feasible"] == Value::Bool(true),
        "{s}"
    );
    assert!(feasible >= 1);
    // The tour ends in the depot's neighbourhood (radius 2 km on the small plateau).
    let last = trajectory(&out.join("fastest")).pop().unwrap();
    let depot = &s["scenario"]["mission"]["depot"];
    let (dx, dy) = (
        last[X] - depot["x_m"].as_f64().unwrap(),
        last[Y] - depot["y_m"].as_f64().unwrap(),
    );
    let radius = s["scenario"]["neighbourhood"]["radius_m"].as_f64().unwrap();
    assert!(dx.hypot(dy) <= radius + 1e-6, "{dx} {dy}");
    // The return re-planned again from its own middle.
    let again = dir.join("again");
    let mid = (0.5 * entries(&s)[0]).round().to_string();
    let back = out.join("fastest");
    let o = replan(&[back.to_str().unwrap(), "--at-s", &mid], &again);
    assert!(o.status.success(), "{}", text(&o));
    assert!(sites(&read_summary(&again)).is_empty());
}

#[test]
fn replan_at_zero_plans_the_whole_tour_again() {
    let dir = scratch("zero");
    let (_, plan) = planned(&dir);
    let out = dir.join("zero");
    let tour = plan.join("fastest");
    let o = replan(&[tour.to_str().unwrap(), "--at-s", "0"], &out);
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["A", "B"]);
    assert_validates(&out.join("fastest"));
    let (a, b) = (&s["initial_state"], &read_summary(&plan)["initial_state"]);
    for k in ["x_m", "y_m", "z_m", "theta_rad", "energy_wh"] {
        assert!(
            (a[k].as_f64().unwrap() - b[k].as_f64().unwrap()).abs() < 1e-6,
            "{k}: {a} vs {b}"
        );
    }
    assert_eq!(a["start_time"], b["start_time"]);
    assert_eq!(s["replan"]["visited"], serde_json::json!([]));
}

#[test]
fn replan_with_remaining_and_with_home() {
    let dir = scratch("remaining");
    let (_, plan) = planned(&dir);
    let tour = plan.join("fastest");
    let t = middle_row(&plan)[T].to_string();

    // --remaining: these sites, in this order (A again, then B).
    let out = dir.join("remaining");
    let o = replan(
        &[tour.to_str().unwrap(), "--at-s", &t, "--remaining", "B"],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    assert_eq!(s["replan"]["order_from"], "--remaining");
    let out = dir.join("again-a");
    let o = replan(
        &[tour.to_str().unwrap(), "--at-s", &t, "--remaining", "A,B"],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    assert_validated_tour_of(&read_summary(&out), &["A", "B"]);
    assert_validates(&out.join("fastest"));

    // --home: the tour ends at the home's neighbourhood, which summary.json's depot is.
    let frame = LocalFrame::new(-33.87, 151.21).unwrap();
    let (lat, lon) = frame.to_geographic(9000.0, 3000.0).unwrap();
    let home = format!("{lat},{lon},7000");
    let out = dir.join("home");
    let o = replan(
        &[tour.to_str().unwrap(), "--at-s", &t, "--home", &home],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    let depot = &s["scenario"]["mission"]["depot"];
    assert!(
        (depot["x_m"].as_f64().unwrap() - 9000.0).abs() < 1e-3,
        "{depot}"
    );
    assert!(
        (depot["y_m"].as_f64().unwrap() - 3000.0).abs() < 1e-3,
        "{depot}"
    );
    assert_eq!(s["replan"]["home"]["alt_amsl_m"], 7000.0);
    assert_validates(&out.join("fastest"));
    // The last sample is in the home's neighbourhood (2 km), not the depot's at (6, 6) km.
    let last = trajectory(&out.join("fastest")).pop().unwrap();
    assert!(
        (last[X] - 9000.0).hypot(last[Y] - 3000.0) <= 2000.0 + 1e-6,
        "{last:?}"
    );
}

#[test]
fn a_relative_terrain_path_in_the_summary_resolves_from_its_folder() {
    let dir = scratch("terrain");
    let small = small_scenario(&dir);
    let dem = dir.join("dem.asc");
    let o = run(&[
        "terrain",
        small.to_str().unwrap(),
        "--out",
        dem.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let scenario = dir.join("esri.toml");
    std::fs::write(
        &scenario,
        common::with_esri_terrain(&read(&small), "dem.asc"),
    )
    .unwrap();
    let plan = dir.join("plan");
    let o = common::plan(&scenario, &plan, &QUICK);
    assert!(o.status.success(), "{}", text(&o));
    // summary.json with the terrain relative to its own folder, as validate reads it.
    let mut summary = read_summary(&plan);
    summary["scenario"]["terrain"]["path"] = Value::String("../dem.asc".into());
    write_json(&plan.join("summary.json"), &summary);
    let t = middle_row(&plan)[T].to_string();
    let out = dir.join("out");
    let o = common::bin()
        .current_dir(std::env::temp_dir())
        .args([
            "replan",
            plan.join("fastest").to_str().unwrap(),
            "--at-s",
            &t,
        ])
        .args(["--out", out.to_str().unwrap()])
        .args(QUICK)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    let path = s["scenario"]["terrain"]["path"].as_str().unwrap();
    assert_eq!(Path::new(path), dem.canonicalize().unwrap());
    assert_validates(&out.join("fastest"));
}

/// A JSON state of a `trajectory.csv` row of the tour planned in `plan`, A visited.
fn state_of_row(plan: &Path, row: &[f64]) -> Value {
    let summary = read_summary(plan);
    let frame = LocalFrame::new(-33.87, 151.21).unwrap();
    let time = start_time_plus(&summary, row[T]);
    serde_json::json!({
        "lat_deg": row[LAT],
        "lon_deg": row[LON],
        "alt_amsl_m": row[Z],
        "heading_deg": frame.heading_of_psi_deg(row[LAT], row[LON], row[PSI]),
        "pitch_deg": row[THETA].to_degrees(),
        "energy_wh": row[ENERGY],
        "time": time.to_rfc3339(),
        "visited": ["A"],
    })
}

/// Writes `v` as JSON to `path`.
fn write_json(path: &Path, v: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(v).unwrap()).unwrap();
}

/// The initial states of two summaries agree to `position_m` [m], `angle_rad` and `energy_wh`.
fn assert_same_start(a: &Value, b: &Value, position_m: f64, angle_rad: f64, energy_wh: f64) {
    let (i, j) = (&a["initial_state"], &b["initial_state"]);
    let d = |k: &str| (i[k].as_f64().unwrap() - j[k].as_f64().unwrap()).abs();
    for k in ["x_m", "y_m", "z_m"] {
        assert!(d(k) <= position_m, "{k}: {i} vs {j}");
    }
    assert!(d("theta_rad") <= angle_rad, "{i} vs {j}");
    let dpsi = angle_difference(
        i["psi_rad"].as_f64().unwrap(),
        j["psi_rad"].as_f64().unwrap(),
    );
    assert!(dpsi.abs() <= angle_rad, "{i} vs {j}");
    assert!(d("energy_wh") <= energy_wh, "{i} vs {j}");
    assert_eq!(instant(&i["start_time"]), instant(&j["start_time"]));
}

#[test]
fn a_json_state_gives_the_same_replan_as_at_s() {
    let dir = scratch("json");
    let (scenario, plan) = planned(&dir);
    let tour = plan.join("fastest");
    let row = middle_row(&plan);
    let at = dir.join("at");
    let o = replan(
        &[tour.to_str().unwrap(), "--at-s", &row[T].to_string()],
        &at,
    );
    assert!(o.status.success(), "{}", text(&o));
    let at_summary = read_summary(&at);

    // From the trajectory row (8 decimals of degrees: a millimetre).
    let state = dir.join("state.json");
    write_json(&state, &state_of_row(&plan, &row));
    let out = dir.join("json");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state",
            state.to_str().unwrap(),
        ],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    assert_validates(&out.join("fastest"));
    assert_same_start(&s, &at_summary, 2e-3, 1e-8, 6e-7);
    assert_eq!(s["replan"]["visited"], serde_json::json!(["A"]));

    // In the local frame instead (x_m, y_m, z_m: 3 decimals).
    let mut local = state_of_row(&plan, &row);
    let o_ = local.as_object_mut().unwrap();
    for k in ["lat_deg", "lon_deg", "alt_amsl_m"] {
        o_.remove(k);
    }
    o_.insert("x_m".into(), row[X].into());
    o_.insert("y_m".into(), row[Y].into());
    o_.insert("z_m".into(), row[Z].into());
    let local_path = dir.join("local.json");
    write_json(&local_path, &local);
    let out = dir.join("local");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state",
            local_path.to_str().unwrap(),
        ],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    assert_same_start(&s, &at_summary, 6e-4, 1e-8, 6e-7);

    // From the state `--at-s` recorded: the same tour, byte for byte.
    let recorded = dir.join("recorded.json");
    write_json(&recorded, &at_summary["replan"]["state"]);
    let out = dir.join("recorded");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state",
            recorded.to_str().unwrap(),
        ],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    // The same state to the last bit or two (serde_json reads a number back to within an ulp).
    assert_same_start(&s, &at_summary, 1e-9, 1e-12, 1e-12);
    assert_eq!(
        read(&out.join("fastest/trajectory.csv")),
        read(&at.join("fastest/trajectory.csv"))
    );
    assert_eq!(
        read(&out.join("fastest/controls.csv")),
        read(&at.join("fastest/controls.csv"))
    );
}

/// The venv's Python, or `None` (skip) outside CI; panics under CI=true.
fn venv_python() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("SOLAR_UAV_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = workspace().join(".ci/venv/bin/python");
    if p.exists() {
        return Some(p);
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "CI=true but there is no Python venv at {} (bash .ci/run creates it): the tlog checks cannot be skipped under CI",
            p.display()
        );
    }
    eprintln!(
        "SKIPPED: no Python venv at {} (run bash .ci/run, or set SOLAR_UAV_PYTHON)",
        p.display()
    );
    None
}

/// E_max of the small scenario [Wh].
fn e_max_wh(scenario: &Path) -> String {
    let s = solar_uav_scenario::Scenario::from_toml_str(&read(scenario), "small.toml").unwrap();
    s.energy.e_max_wh.to_string()
}

/// `write_tlog.py STATE OUT --e-max E_MAX MORE…` with pymavlink.
fn write_tlog(py: &Path, state: &Path, out: &Path, e_max: &str, more: &[&str]) {
    let o = Command::new(py)
        .arg(workspace().join("crates/cli/tests/clients/write_tlog.py"))
        .args([
            state.to_str().unwrap(),
            out.to_str().unwrap(),
            "--e-max",
            e_max,
        ])
        .args(more)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn a_tlog_gives_the_state_of_the_json_it_was_written_from() {
    let Some(py) = venv_python() else { return };
    let dir = scratch("tlog");
    let (scenario, plan) = planned(&dir);
    let row = middle_row(&plan);
    let mut state = state_of_row(&plan, &row);
    // A time to the microsecond: SYSTEM_TIME's resolution.
    state["time"] =
        Value::String(start_time_plus(&read_summary(&plan), row[T].round()).to_rfc3339());
    let state_path = dir.join("state.json");
    write_json(&state_path, &state);
    let json_out = dir.join("json");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state",
            state_path.to_str().unwrap(),
        ],
        &json_out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let from_json = read_summary(&json_out);

    let e_max = e_max_wh(&scenario);
    let tlog = dir.join("flight.tlog");
    write_tlog(&py, &state_path, &tlog, &e_max, &[]);
    let out = dir.join("tlog");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state-from-tlog",
            tlog.to_str().unwrap(),
            "--visited",
            "A",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    assert_validates(&out.join("fastest"));
    // The MAVLink fields' precision: lat/lon in 1e-7 deg (1.1 cm; rounded, so within
    // 0.6 cm), alt in mm (0.5 mm), hdg in cdeg (0.005 deg = 8.7e-5 rad), pitch in float32
    // (6e-8 of 0.17 rad), energy_consumed in hJ (0.5 hJ = 0.014 Wh), time in µs.
    assert_same_start(&s, &from_json, 0.01, 1e-4, 0.014);
    assert_eq!(s["replan"]["visited_from"], "--visited");
    assert_eq!(s["replan"]["energy_from"], "BATTERY_STATUS.energy_consumed");

    // Without --visited: the sites the logged track entered (a position over A first).
    let frame = LocalFrame::new(-33.87, 151.21).unwrap();
    let (lat, lon) = frame.to_geographic(3000.0, 3000.0).unwrap();
    let track = format!("--track={lat},{lon},6900");
    let tracked = dir.join("tracked.tlog");
    write_tlog(&py, &state_path, &tracked, &e_max, &[&track]);
    let out = dir.join("tracked");
    let o = replan(
        &[
            scenario.to_str().unwrap(),
            "--state-from-tlog",
            tracked.to_str().unwrap(),
        ],
        &out,
    );
    assert!(o.status.success(), "{}", text(&o));
    let s = read_summary(&out);
    assert_validated_tour_of(&s, &["B"]);
    assert_eq!(s["replan"]["visited"], serde_json::json!(["A"]));
    assert_eq!(s["replan"]["visited_from"], "the logged track");

    // Refused: a log cut short, a log without BATTERY_STATUS.
    let bytes = std::fs::read(&tlog).unwrap();
    let cut = dir.join("cut.tlog");
    std::fs::write(&cut, &bytes[..bytes.len() - 5]).unwrap();
    let no_battery = dir.join("no-battery.tlog");
    write_tlog(
        &py,
        &state_path,
        &no_battery,
        &e_max,
        &["--omit", "BATTERY_STATUS"],
    );
    for (log, want) in [
        (&cut, vec!["cut.tlog", "cut short", "byte"]),
        (
            &no_battery,
            vec!["no-battery.tlog", "no BATTERY_STATUS message"],
        ),
    ] {
        let out = dir.join("refused");
        let o = replan(
            &[
                scenario.to_str().unwrap(),
                "--state-from-tlog",
                log.to_str().unwrap(),
            ],
            &out,
        );
        assert_refused(&o, &want, &out);
    }
}

/// Exit code 2, one line naming each of `want`, nothing written to `out`.
fn assert_refused(o: &Output, want: &[&str], out: &Path) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{}", text(o));
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    for w in want {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "{} was written", out.display());
}

#[test]
fn bad_input_is_refused_with_one_line() {
    let dir = scratch("refused");
    let (scenario, plan) = planned(&dir);
    let tour = plan.join("fastest");
    let tour_s = tour.to_str().unwrap();
    let sc = scenario.to_str().unwrap();
    let completion = *entries(&read_summary(&plan)).last().unwrap();
    let out = dir.join("never");
    let c = completion.to_string();
    for (args, want) in [
        (
            vec![tour_s, "--at-s", "-1"],
            vec!["--at-s -1", "from 0 to below", "completion"],
        ),
        (vec![tour_s, "--at-s", &c], vec!["--at-s", &c, "completion"]),
        (vec![tour_s, "--at-s", "NaN"], vec!["--at-s NaN"]),
        (
            vec![tour_s, "--at-s", "10", "--remaining", "A,Z"],
            vec!["--remaining A,Z", "\"Z\" is not a site", "A, B"],
        ),
        (
            vec![tour_s, "--at-s", "10", "--home", "1,2"],
            vec!["--home 1,2", "LAT,LON,ALT"],
        ),
        (
            vec![tour_s, "--at-s", "10", "--home", "-33.87,151.21,100"],
            vec!["--home -33.87,151.21,100", "d_s"],
        ),
        (
            vec![tour_s, "--at-s", "10", "--home", "-30,151.21,8000"],
            vec!["--home -30,151.21,8000", "inside the terrain"],
        ),
        (
            vec![plan.to_str().unwrap(), "--at-s", "10"],
            vec!["tour folder DIR/ALG"],
        ),
        (
            vec![tour_s, "--at-s", "10", "--visited", "A"],
            vec!["--visited", "--state-from-tlog"],
        ),
    ] {
        let o = replan(&args, &out);
        assert_refused(&o, &want, &out);
    }
    // The source's own folder as the output.
    let o = replan(&[tour_s, "--at-s", "10"], &plan);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(stderr(&o).contains("--out"), "{}", text(&o));

    // JSON states, each with one bad field.
    let row = middle_row(&plan);
    let good = state_of_row(&plan, &row);
    let frame = LocalFrame::new(-33.87, 151.21).unwrap();
    let (far_lat, far_lon) = frame.to_geographic(-5000.0, 6000.0).unwrap();
    let (low_lat, low_lon) = frame.to_geographic(6000.0, 6000.0).unwrap();
    let cases: Vec<(&str, Value, Vec<&str>)> = vec![
        (
            "visited",
            serde_json::json!(["A", "Q"]),
            vec!["field visited", "\"Q\"", "not a site"],
        ),
        (
            "energy_wh",
            serde_json::json!(0.0),
            vec!["field energy_wh = 0 Wh", "above 0", "E_max"],
        ),
        (
            "energy_wh",
            serde_json::json!(1e6),
            vec!["field energy_wh = 1000000 Wh", "at most E_max"],
        ),
        (
            "pitch_deg",
            serde_json::json!(30.0),
            vec!["field pitch_deg = 30 deg", "theta_max_deg"],
        ),
        (
            "time",
            serde_json::json!("yesterday at noon"),
            vec!["field time = \"yesterday at noon\"", "RFC 3339"],
        ),
        (
            "heading_deg",
            serde_json::json!(400.0),
            vec!["field heading_deg = 400", "0 to 360"],
        ),
        (
            "speed",
            serde_json::json!(3.0),
            vec!["\"speed\" is not a state field"],
        ),
    ];
    let state = dir.join("bad.json");
    for (key, value, want) in cases {
        let mut v = good.clone();
        v[key] = value;
        write_json(&state, &v);
        let o = replan(&[sc, "--state", state.to_str().unwrap()], &out);
        let mut want = want;
        want.push("bad.json");
        assert_refused(&o, &want, &out);
    }
    for (lat, lon, alt, want) in [
        (far_lat, far_lon, 7500.0, "a position over the terrain"),
        (low_lat, low_lon, 6050.0, "at least d_s"),
    ] {
        let mut v = good.clone();
        v["lat_deg"] = serde_json::json!(lat);
        v["lon_deg"] = serde_json::json!(lon);
        v["alt_amsl_m"] = serde_json::json!(alt);
        write_json(&state, &v);
        let o = replan(&[sc, "--state", state.to_str().unwrap()], &out);
        assert_refused(&o, &["bad.json", want], &out);
    }
    let mut v = good.clone();
    v.as_object_mut().unwrap().remove("energy_wh");
    write_json(&state, &v);
    let o = replan(&[sc, "--state", state.to_str().unwrap()], &out);
    assert_refused(&o, &["bad.json", "field energy_wh is missing"], &out);
    std::fs::write(&state, "{ not json").unwrap();
    let o = replan(&[sc, "--state", state.to_str().unwrap()], &out);
    assert_refused(&o, &["bad.json", "not JSON"], &out);

    // Not a telemetry log at all.
    let garbage = dir.join("garbage.tlog");
    std::fs::write(&garbage, b"0123456789abcdefghij").unwrap();
    let o = replan(&[sc, "--state-from-tlog", garbage.to_str().unwrap()], &out);
    assert_refused(
        &o,
        &["garbage.tlog", "does not start a MAVLink frame"],
        &out,
    );
}
