//! The `solar-uav` binary as a user meets it: its commands, outputs, exit codes
//! and error messages.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{
    bin, plan, read_summary, run, stderr, stdout, sun_args, text, two_site_toml, with_esri_terrain,
};

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli", name)
}

#[test]
fn scenario_prints_the_built_in_scenario_which_parses_back() {
    let o = run(&["scenario"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("longitude_deg = 151.21"));
    let d = scratch("scenario");
    let f = d.join("s.toml");
    std::fs::write(&f, &text).unwrap();
    let again = run(&["scenario", f.to_str().unwrap()]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(stdout(&again), text);
}

#[test]
fn sun_json_has_exactly_the_documented_keys_and_pvlib_values() {
    let mut args = sun_args("-33.87", "151.21", "2021-01-01T13:00:00+11:00");
    args.push("--json");
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "apparent_elevation_deg",
            "azimuth_deg",
            "elevation_deg",
            "sunrise",
            "sunset"
        ]
    );
    assert!((v["azimuth_deg"].as_f64().unwrap() - 358.334).abs() < 0.001);
    assert!((v["elevation_deg"].as_f64().unwrap() - 79.12).abs() < 0.005);
    assert!(v["apparent_elevation_deg"].as_f64().unwrap() > v["elevation_deg"].as_f64().unwrap());
    assert_eq!(v["sunrise"], "2021-01-01T05:47:40+11:00");
    assert_eq!(v["sunset"], "2021-01-01T20:09:25+11:00");
}

#[test]
fn sun_text_output_and_polar_night() {
    let o = run(&sun_args("80", "0", "2021-01-01T12:00:00+00:00"));
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    assert!(
        t.contains("azimuth_deg") && t.contains("stays down all day"),
        "{t}"
    );
    let mut args = sun_args("80", "0", "2021-01-01T12:00:00+00:00");
    args.push("--json");
    let j = run(&args);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).unwrap();
    assert!(v["sunrise"].is_null() && v["sunset"].is_null());
}

#[test]
fn sun_refuses_bad_flags_with_exit_code_2() {
    for (args, needle) in [
        (sun_args("95", "0", "2021-01-01T12:00:00Z"), "--lat 95"),
        (sun_args("0", "200", "2021-01-01T12:00:00Z"), "--lon 200"),
        (sun_args("0", "0", "yesterday"), "--time \"yesterday\""),
        (sun_args("NaN", "0", "2021-01-01T12:00:00Z"), "--lat NaN"),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.contains(needle) && e.lines().count() == 1,
            "{args:?}: {e}"
        );
    }
}

#[test]
fn terrain_writes_an_esri_grid_in_the_local_frame() {
    let d = scratch("terrain");
    let f = d.join("t.asc");
    let o = run(&["terrain", "--out", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&f).unwrap();
    let header: Vec<&str> = text.lines().take(6).collect();
    assert_eq!(
        header,
        [
            "ncols 801",
            "nrows 601",
            "xllcorner -25",
            "yllcorner -25",
            "cellsize 50",
            "NODATA_value -9999"
        ]
    );
    let field = solar_uav_world::esri_ascii::read_esri_ascii(text.as_bytes()).unwrap();
    let built = solar_uav_setup::terrain::load_terrain(
        &solar_uav_scenario::Scenario::paper(),
        "<built-in>",
    )
    .unwrap();
    for (x, y) in [
        (0.0, 0.0),
        (13_100.0, 22_500.0),
        (20_000.0, 15_000.0),
        (40_000.0, 30_000.0),
    ] {
        let (a, b) = (
            field.height_at_m(x, y).unwrap(),
            built.height_at_m(x, y).unwrap(),
        );
        assert!((a - b).abs() < 1e-3, "({x}, {y}): {a} vs {b}");
    }
    assert!(!d.read_dir().unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
}

fn write_scenario(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let text = common::built_in_toml();
    let f = dir.join("s.toml");
    std::fs::write(&f, edit(text)).unwrap();
    f
}

/// An edit of the printed scenario's text.
type Edit = Box<dyn Fn(String) -> String>;

#[test]
fn malformed_scenarios_exit_2_with_one_line_naming_the_field() {
    let d = scratch("malformed");
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|t: String| t.replace("weight_n = 25.0  # W, N\n", "")),
            "weight_n",
        ),
        (
            Box::new(|t: String| t.replace("weight_n = 25.0", "weight_n = \"heavy\"")),
            "aircraft.weight_n",
        ),
        (
            Box::new(|t: String| t.replace("speed_m_s = 15.0", "speed_m_s = nan")),
            "aircraft.speed_m_s = NaN",
        ),
        (
            Box::new(|t: String| t.replace("weight_n = 25.0", "weight_n = -25.0")),
            "aircraft.weight_n = -25",
        ),
        (
            Box::new(|t: String| t.replace("latitude_deg = -33.87", "latitude_deg = 95.0")),
            "place.latitude_deg = 95",
        ),
        (
            Box::new(|t: String| t.replacen("x_m = 13100.0", "x_m = 99000.0", 1)),
            "inside the terrain",
        ),
        (
            Box::new(|t: String| t.replacen("y_m = 22500.0\n", "y_m = 22500.0\nz_m = 6000.0\n", 1)),
            "inside a mountain",
        ),
    ];
    for (edit, needle) in cases {
        let f = write_scenario(&d, edit);
        let o = run(&["scenario", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{needle}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(needle) && e.contains("s.toml") && e.lines().count() == 1,
            "{needle}: {e}"
        );
    }
}

#[test]
fn a_missing_scenario_file_is_bad_input() {
    let o = run(&["plan", "/nonexistent/scenario.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/scenario.toml"));
}

/// A small, quick variant of the built-in scenario for end-to-end tests:
/// two sites, no clouds, K = 400 ([`two_site_toml`]).
fn quick_scenario(dir: &Path) -> PathBuf {
    let f = dir.join("s.toml");
    std::fs::write(&f, two_site_toml()).unwrap();
    f
}

/// Plans the quick scenario in a fresh scratch folder `name` into its `out`
/// with `more` arguments: the scenario file, the output folder and the run.
fn plan_quick(name: &str, more: &[&str]) -> (PathBuf, PathBuf, Output) {
    let d = scratch(name);
    let f = quick_scenario(&d);
    let out = d.join("out");
    let o = plan(&f, &out, more);
    (f, out, o)
}

#[test]
fn plan_writes_validated_tours_byte_identical_for_the_same_seed() {
    let d = scratch("plan");
    let f = quick_scenario(&d);
    let (a, b) = (d.join("a"), d.join("b"));
    for out in [&a, &b] {
        let o = plan(&f, out, &["--seed", "7"]);
        assert!(o.status.success(), "{}", text(&o));
        assert!(stdout(&o).contains("Completion time [h]"));
    }
    let summary = read_summary(&a);
    for key in [
        "scenario",
        "place",
        "initial_state",
        "neighbourhood",
        "safety_distance_m",
        "energy_reserve_wh",
        "sites",
        "algorithms",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    for alg in ["rrt", "rrt_star", "shortened"] {
        let s = &summary["algorithms"][alg];
        if s["feasible"] != true {
            continue;
        }
        for f in [
            "controls.csv",
            "trajectory.csv",
            "tour.plan",
            "tour.waypoints",
            "tour.kml",
            "tour.geojson",
        ] {
            assert_eq!(
                std::fs::read(a.join(alg).join(f)).unwrap(),
                std::fs::read(b.join(alg).join(f)).unwrap(),
                "{alg}/{f}"
            );
        }
        let traj = std::fs::read_to_string(a.join(alg).join("trajectory.csv")).unwrap();
        assert!(traj.starts_with("t_s,x_m,y_m,z_m,theta_rad,psi_rad,mu_rad_s,phi_rad,energy_wh,p_solar_w,p_motor_w,lit,clearance_m,lat_deg,lon_deg,alt_amsl_m\n"));
        let v = run(&["validate", a.join(alg).to_str().unwrap()]);
        assert!(v.status.success(), "{alg}: {}", text(&v));
        // Energy bookkeeping: residual = E_0 + harvested − consumed − wasted.
        let r = s["residual_energy_wh"].as_f64().unwrap();
        let sum = 10.0 + s["energy_harvested_wh"].as_f64().unwrap()
            - s["energy_consumed_wh"].as_f64().unwrap()
            - s["energy_wasted_wh"].as_f64().unwrap();
        assert!((r - sum).abs() < 1e-6, "{alg}: {r} vs {sum}");
    }
    assert!(
        summary["algorithms"]["shortened"]["feasible"] == true,
        "{summary}"
    );
}

/// `validate` prints the least clearance it measured (the brute-force distance, as
/// trajectory.csv's `clearance_m`), not the check's lower bound, which it labels as one.
#[test]
fn validate_prints_the_measured_least_clearance_and_labels_the_bound() {
    let (_, out, o) = plan_quick("least-clearance", &["--seed", "7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = out.join("rrt_star");
    let v = run(&["validate", dir.to_str().unwrap()]);
    assert!(v.status.success(), "{}", stdout(&v));
    let line = stdout(&v);
    let number_after = |key: &str| -> f64 {
        let rest = &line[line.find(key).unwrap_or_else(|| panic!("{key}: {line}")) + key.len()..];
        rest.split(' ').next().unwrap().parse().unwrap()
    };
    let measured = number_after("least clearance ");
    let bound = number_after("the check proved at least ");
    assert!(
        line.contains(&format!("least clearance {measured:.1} m (measured;")),
        "{line}"
    );
    // The least clearance_m of trajectory.csv's rows (capped at 500 m), which sample the
    // same flight less often: the measured least is at most it, and not far below it.
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "clearance_m").unwrap();
    let csv_least = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!(
        measured <= csv_least + 0.05 && measured >= csv_least - 25.0,
        "measured {measured} m, trajectory.csv's least {csv_least} m: {line}"
    );
    // What the check proves at every step is d_s (the scenario's 100 m), which a valid tour's
    // measured least clearance is never below.
    assert_eq!(bound, 100.0, "{line}");
    assert!(bound <= measured, "{line}");
}

#[test]
fn validate_rejects_a_tour_with_one_control_altered() {
    let (_, out, o) = plan_quick("tamper", &["--seed", "7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let controls = out.join("rrt_star").join("controls.csv");
    let text = std::fs::read_to_string(&controls).unwrap();
    // Dive: set the pitch rate of the first row far beyond U_max.
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let f1: Vec<&str> = lines[1].split(',').collect();
    lines[1] = format!("{},{},{},{}", f1[0], f1[1], -0.01, f1[3]);
    std::fs::write(&controls, lines.join("\n") + "\n").unwrap();
    let v = run(&["validate", out.join("rrt_star").to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(1), "{}", stdout(&v));
    assert!(stdout(&v).contains("INVALID"), "{}", stdout(&v));
}

#[test]
fn too_little_initial_energy_reports_infeasibility_cleanly() {
    let d = scratch("starved");
    let f = write_scenario(&d, |t| {
        t.replace("e0_wh = 10.0", "e0_wh = 0.3")
            .replace("k = 5000", "k = 200")
    });
    let out = d.join("out");
    let o = plan(&f, &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(stderr(&o).contains("leg 1"), "{}", stderr(&o));
    let summary = read_summary(&out);
    for alg in ["rrt", "rrt_star", "shortened"] {
        assert_eq!(summary["algorithms"][alg]["feasible"], false);
    }
    assert!(!out.join("rrt").join("controls.csv").exists());
}

#[test]
fn min_initial_energy_finds_a_least_e0_within_the_deadline_and_plans_with_it() {
    let (_, out, o) = plan_quick("minenergy", &["--min-initial-energy", "--deadline-h", "2"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        stderr(&o).contains("least initial energy"),
        "{}",
        stderr(&o)
    );
    let summary = read_summary(&out);
    let m = &summary["min_initial_energy"];
    let (e, below) = (
        m["energy_wh"].as_f64().unwrap(),
        m["infeasible_below_wh"].as_f64().unwrap(),
    );
    assert!(e - below <= 0.1 + 1e-9 && e > below, "{m}");
    assert_eq!(summary["initial_state"]["energy_wh"].as_f64().unwrap(), e);
    assert!(
        summary["algorithms"]["shortened"]["completion_time_h"]
            .as_f64()
            .unwrap()
            <= 2.0
    );
}

#[test]
fn reserve_is_kept_along_the_whole_tour() {
    let (f, out, o) = plan_quick("reserve", &["--reserve-wh", "5"]);
    assert!(o.status.success(), "{}", text(&o));
    let summary = read_summary(&out);
    assert_eq!(summary["energy_reserve_wh"], 5.0);
    let traj = std::fs::read_to_string(out.join("shortened").join("trajectory.csv")).unwrap();
    let least = traj
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(8).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert!(least >= 5.0, "energy fell to {least} Wh");
    let v = run(&["validate", out.join("shortened").to_str().unwrap()]);
    assert!(v.status.success(), "{}", stdout(&v));
    let bad = plan(&f, &out, &["--reserve-wh", "15"]);
    assert_eq!(
        bad.status.code(),
        Some(2),
        "a reserve above E_0 is bad input: {}",
        stderr(&bad)
    );
    assert!(
        stderr(&bad).contains("energy.reserve_wh = 15"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn a_terrain_file_scenario_plans_and_validates_from_another_folder() {
    let d = scratch("esri");
    let asc = d.join("t.asc");
    assert!(run(&["terrain", "--out", asc.to_str().unwrap()])
        .status
        .success());
    let f = quick_scenario(&d);
    let quick = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, with_esri_terrain(&quick, "t.asc")).unwrap();
    let out = d.join("out");
    let o = plan(&f, &out, &["--seed", "7"]);
    assert!(o.status.success(), "{}", text(&o));
    let v = bin()
        .current_dir(std::env::temp_dir())
        .args(["validate", out.join("shortened").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(v.status.success(), "{}", text(&v));
    let missing = d.join("missing.toml");
    std::fs::write(
        &missing,
        std::fs::read_to_string(&f)
            .unwrap()
            .replace("t.asc", "nope.asc"),
    )
    .unwrap();
    let m = plan(&missing, &out, &[]);
    assert_eq!(m.status.code(), Some(2));
    assert!(
        stderr(&m).contains("terrain.path") && stderr(&m).contains("nope.asc"),
        "{}",
        stderr(&m)
    );
}

#[test]
fn sphere_neighbourhoods_and_a_start_at_dusk_plan_or_fail_cleanly() {
    let d = scratch("variants");
    let base = std::fs::read_to_string(quick_scenario(&d)).unwrap();
    let sphere = d.join("sphere.toml");
    std::fs::write(
        &sphere,
        base.replace("shape = \"cylinder\"", "shape = \"sphere\""),
    )
    .unwrap();
    let dusk = d.join("dusk.toml");
    std::fs::write(
        &dusk,
        base.replace(
            "start_local = \"2021-01-01T13:00:00\"",
            "start_local = \"2021-01-01T19:45:00\"",
        )
        .replace("e0_wh = 10.0", "e0_wh = 2.0"),
    )
    .unwrap();
    for (f, name) in [(&sphere, "sphere"), (&dusk, "dusk")] {
        let out = d.join(name);
        let o = plan(f, &out, &[]);
        assert!(
            matches!(o.status.code(), Some(0) | Some(1)),
            "{name}: {}",
            stderr(&o)
        );
        let summary = read_summary(&out);
        for alg in ["rrt", "rrt_star", "shortened"] {
            if summary["algorithms"][alg]["feasible"] == true {
                let v = run(&["validate", out.join(alg).to_str().unwrap()]);
                assert!(v.status.success(), "{name}/{alg}: {}", stdout(&v));
            }
        }
    }
}
