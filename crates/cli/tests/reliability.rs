//! Every class of bad input, one row each: the binary exits with code 2, says
//! in one line which file, which field or position, which value and what is
//! allowed, does not panic, and leaves no output behind. docs/RELIABILITY.md
//! lists the same classes with the answers.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{built_in_toml, plan, read_summary, run, stderr, sun_args, with_esri_terrain};

fn scratch(name: &str) -> PathBuf {
    common::scratch("rel", name)
}

/// `text` with `old` replaced once; panics if `old` is absent (so a changed
/// built-in cannot silently turn a case into a no-op).
fn edit(text: &str, old: &str, new: &str) -> String {
    assert!(text.contains(old), "the built-in scenario lacks {old:?}");
    text.replacen(old, new, 1)
}

/// Asserts exit code 2, one line on stderr holding every needle, no panic.
fn assert_refused(o: &Output, case: &str, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{case}: {e}");
    assert!(!e.contains("panicked"), "{case}: {e}");
    for n in needles {
        assert!(e.contains(n), "{case}: {n:?} not in {e}");
    }
}

fn assert_one_line(o: &Output, case: &str) {
    let e = stderr(o);
    assert_eq!(e.lines().count(), 1, "{case}: {e}");
    assert!(e.starts_with("error: "), "{case}: {e}");
}

/// Scenario-file classes: (class, the edit, what the message must name).
type Case = (&'static str, Box<dyn Fn(&str) -> String>, Vec<&'static str>);

fn scenario_cases() -> Vec<Case> {
    let e = |old: &'static str, new: &'static str| -> Box<dyn Fn(&str) -> String> {
        Box::new(move |t: &str| edit(t, old, new))
    };
    vec![
        (
            "missing field",
            e("weight_n = 25.0  # W, N\n", ""),
            vec!["aircraft", "missing field `weight_n`"],
        ),
        (
            "unknown field",
            e("weight_n = 25.0", "weight_n = 25.0\nwieght_n = 1.0"),
            vec!["aircraft.wieght_n", "unknown field"],
        ),
        (
            "wrong type",
            e("weight_n = 25.0", "weight_n = \"heavy\""),
            vec!["aircraft.weight_n", "invalid type", "expected f64"],
        ),
        (
            "NaN",
            e("speed_m_s = 15.0", "speed_m_s = nan"),
            vec![
                "aircraft.speed_m_s = NaN",
                "allowed: an airspeed from 1 to 100 m/s",
            ],
        ),
        (
            "+inf",
            e("z_up_m = 8000.0", "z_up_m = inf"),
            vec!["clouds.z_up_m = inf", "allowed"],
        ),
        (
            "-inf",
            e("z_low_m = 3500.0", "z_low_m = -inf"),
            vec!["clouds.z_low_m = -inf", "allowed"],
        ),
        (
            "zero mass",
            e("weight_n = 25.0", "weight_n = 0.0"),
            vec!["aircraft.weight_n = 0", "positive"],
        ),
        (
            "negative mass",
            e("weight_n = 25.0", "weight_n = -25.0"),
            vec!["aircraft.weight_n = -25", "positive"],
        ),
        (
            "zero area",
            e("wing_area_m2 = 0.787", "wing_area_m2 = 0.0"),
            vec!["aircraft.wing_area_m2 = 0", "positive"],
        ),
        (
            "negative area",
            e("panel_area_m2 = 0.525", "panel_area_m2 = -0.5"),
            vec!["aircraft.panel_area_m2 = -0.5", "≥ 0"],
        ),
        (
            "efficiency above 1",
            e("motor_efficiency = 0.65", "motor_efficiency = 1.2"),
            vec!["aircraft.motor_efficiency = 1.2", "at most 1"],
        ),
        (
            "E_0 > E_max",
            e("e0_wh = 10.0", "e0_wh = 25.0"),
            vec!["energy.e0_wh = 25", "at most energy.e_max_wh = 20"],
        ),
        (
            "K = 0",
            e("k = 5000", "k = 0"),
            vec!["planner.k = 0", "from 1 to 10000000"],
        ),
        (
            "K absurd",
            e("k = 5000", "k = 100000000000"),
            vec!["planner.k = 100000000000", "from 1 to 10000000"],
        ),
        (
            "K beyond u64",
            e("k = 5000", "k = 99999999999999999999"),
            vec!["planner.k", "expected u64"],
        ),
        (
            "δ = 0",
            e("delta_s = 120.0", "delta_s = 0.0"),
            vec!["planner.delta_s = 0", "positive"],
        ),
        (
            "δ < 0",
            e("delta_s = 120.0", "delta_s = -120.0"),
            vec!["planner.delta_s = -120", "positive"],
        ),
        (
            "n_μ = 0",
            e("n_mu = 2", "n_mu = 0"),
            vec!["aircraft.n_mu = 0", "from 1 to 50"],
        ),
        (
            "latitude beyond 90",
            e("latitude_deg = -33.87", "latitude_deg = -90.5"),
            vec!["place.latitude_deg = -90.5", "from -90 to 90"],
        ),
        (
            "longitude beyond 180",
            e("longitude_deg = 151.21", "longitude_deg = 181.0"),
            vec!["place.longitude_deg = 181", "from -180 to 180"],
        ),
        (
            "invalid time",
            e("2021-01-01T13:00:00", "2021-02-30T13:00:00"),
            vec![
                "time.start_local = \"2021-02-30T13:00:00\"",
                "YYYY-MM-DDTHH:MM:SS",
            ],
        ),
        (
            "time beyond the sun model",
            e("2021-01-01T13:00:00", "3001-01-01T13:00:00"),
            vec!["time.start_local", "years -500 to 3000"],
        ),
        (
            "invalid offset",
            e("utc_offset_h = 11.0", "utc_offset_h = 5.3"),
            vec!["place.utc_offset_h = 5.3", "quarter hours"],
        ),
        (
            "offset beyond 14",
            e("utc_offset_h = 11.0", "utc_offset_h = 15.0"),
            vec!["place.utc_offset_h = 15", "from -12 to 14"],
        ),
        (
            "duplicate site names",
            e("name = \"south-west flank\"", "name = \"north-west flank\""),
            vec![
                "sites[1].name = \"north-west flank\"",
                "not used by another site",
            ],
        ),
        (
            "empty site name",
            e("name = \"south-west flank\"", "name = \"\""),
            vec!["sites[1].name", "non-empty"],
        ),
        (
            "empty site list",
            Box::new(|t: &str| format!("sites = []\n{}", &t[..t.find("[[sites]]").unwrap()])),
            vec!["sites = []", "at least one"],
        ),
        (
            "site outside the terrain",
            e("x_m = 28085.0", "x_m = 99085.0"),
            vec!["sites[2]", "(99085, 7500)", "inside the terrain"],
        ),
        (
            "site under the ground",
            e("y_m = 7500.0\n", "y_m = 7500.0\nz_m = 1000.0\n"),
            vec!["sites[1].z_m", "= 1000", "inside a mountain"],
        ),
        (
            "depot outside the terrain",
            e("x_m = 20000.0  # m east", "x_m = -5.0"),
            vec!["mission.depot = (-5, 15000)", "inside the terrain"],
        ),
        (
            "depot under the ground",
            e("z_m = 7850.0", "z_m = 6000.0"),
            vec!["mission.depot.z_m = 6000", "at least d_s = 100 m"],
        ),
        (
            "depot closer than d_s",
            e("z_m = 7850.0", "z_m = 7350.0"),
            vec!["mission.depot.z_m = 7350", "at least d_s = 100 m"],
        ),
        (
            "neighbourhood unenterable (too small)",
            Box::new(|t: &str| {
                let t = edit(t, "height_m = 500.0  # m, cylinder only", "height_m = 50.0");
                edit(&t, "radius_m = 2000.0", "radius_m = 50.0")
            }),
            vec!["sites[", "without coming closer than d_s = 100 m"],
        ),
        (
            "neighbourhood unenterable (above the ceiling)",
            e("y_m = 7500.0\n", "y_m = 7500.0\nz_m = 8100.0\n"),
            vec!["sites[1] (\"south-west flank\")", "ceiling"],
        ),
        (
            "safety distance absurd",
            e("safety_distance_m = 100.0", "safety_distance_m = 1e9"),
            vec!["mission.safety_distance_m = 1000000000", "at most 1000 m"],
        ),
        (
            "airspeed absurd",
            e("speed_m_s = 15.0", "speed_m_s = 1e300"),
            vec!["aircraft.speed_m_s = 1e300", "from 1 to 100"],
        ),
        (
            "sample band above the ceiling",
            e(
                "horizon_h = 10.0",
                "horizon_h = 10.0\nsample_z_min_m = 9000.0",
            ),
            vec!["planner.sample_z_min_m = 9000", "below mission.ceiling_m"],
        ),
        (
            "leg sample margin not positive",
            e(
                "horizon_h = 10.0",
                "horizon_h = 10.0\nleg_sample_margin_m = -5.0",
            ),
            vec![
                "planner.leg_sample_margin_m = -5",
                "a positive finite number",
            ],
        ),
        (
            "unknown enum value",
            e("shape = \"cylinder\"", "shape = \"cube\""),
            vec!["neighbourhood.shape", "unknown variant `cube`"],
        ),
        (
            "terrain file missing",
            e(
                "source = \"synthetic\"",
                "source = \"esri-ascii\"\npath = \"nope.asc\"",
            ),
            vec!["terrain.path = \"nope.asc\"", "No such file"],
        ),
        (
            "syntax error",
            e("weight_n = 25.0", "weight_n = = 25.0"),
            vec!["s.toml:", "extra `=`"],
        ),
        (
            "duplicate key",
            e("weight_n = 25.0", "weight_n = 25.0\nweight_n = 26.0"),
            vec!["s.toml:", "duplicate key"],
        ),
    ]
}

#[test]
fn every_class_of_bad_scenario_is_refused_with_exit_2_and_one_line() {
    let d = scratch("scenario");
    let base = built_in_toml();
    for (i, (case, edit, needles)) in scenario_cases().into_iter().enumerate() {
        let f = d.join("s.toml");
        std::fs::write(&f, edit(&base)).unwrap();
        let out = d.join(format!("out{i}"));
        let o = plan(&f, &out, &["--k", "1"]);
        assert_refused(&o, case, &needles);
        assert!(
            stderr(&o).contains("s.toml"),
            "{case}: the file is not named: {}",
            stderr(&o)
        );
        assert_one_line(&o, case);
        assert!(!out.exists(), "{case}: {} was left behind", out.display());
    }
}

#[test]
fn unreadable_scenario_files_are_refused() {
    let d = scratch("files");
    let binary = d.join("binary.toml");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x01]).unwrap();
    let out = d.join("out");
    for (case, path, needle) in [
        (
            "missing file",
            d.join("none.toml"),
            "cannot read the scenario",
        ),
        ("a folder", d.clone(), "cannot read the scenario"),
        ("not UTF-8", binary, "cannot read the scenario"),
    ] {
        let o = plan(&path, &out, &[]);
        assert_refused(&o, case, &[path.to_str().unwrap(), needle]);
        assert_one_line(&o, case);
        assert!(!out.exists(), "{case}");
    }
}

#[test]
fn bad_command_line_flags_are_refused_with_exit_2() {
    let d = scratch("flags");
    let out = d.join("out");
    let o_ = out.to_str().unwrap();
    let cases: Vec<(&str, Vec<&str>, Vec<&str>, bool)> = vec![
        // (class, arguments, needles, one line)
        (
            "--k 0",
            vec!["plan", "--k", "0", "--out", o_],
            vec!["planner.k = 0", "--k"],
            true,
        ),
        (
            "--k not a number",
            vec!["plan", "--k", "many", "--out", o_],
            vec!["--k", "many"],
            false,
        ),
        (
            "--seed negative",
            vec!["plan", "--seed=-1", "--out", o_],
            vec!["--seed"],
            false,
        ),
        (
            "--reserve-wh NaN",
            vec!["plan", "--reserve-wh", "NaN", "--out", o_],
            vec!["energy.reserve_wh = NaN"],
            true,
        ),
        (
            "--reserve-wh above E_0",
            vec!["plan", "--reserve-wh", "15", "--out", o_],
            vec!["energy.reserve_wh = 15", "below energy.e0_wh = 10"],
            true,
        ),
        (
            "--deadline-h negative",
            vec![
                "plan",
                "--min-initial-energy",
                "--deadline-h=-1",
                "--out",
                o_,
            ],
            vec!["--deadline-h -1", "positive"],
            true,
        ),
        (
            "--deadline-h without --min-initial-energy",
            vec!["plan", "--deadline-h", "2", "--out", o_],
            vec!["--min-initial-energy"],
            false,
        ),
        (
            "--time-limit 0",
            vec!["plan", "--time-limit", "0", "--out", o_],
            vec!["--time-limit 0", "above 0"],
            true,
        ),
        (
            "--time-limit NaN",
            vec!["plan", "--time-limit", "NaN", "--out", o_],
            vec!["--time-limit NaN", "above 0"],
            true,
        ),
        (
            "--time-limit with --min-initial-energy",
            vec![
                "plan",
                "--time-limit",
                "5",
                "--min-initial-energy",
                "--out",
                o_,
            ],
            vec!["--time-limit", "--min-initial-energy"],
            false,
        ),
        (
            "--memory-budget-mb 0",
            vec!["plan", "--memory-budget-mb", "0", "--out", o_],
            vec!["--memory-budget-mb 0", "at least 1 MiB"],
            true,
        ),
        (
            "memory budget exceeded",
            vec!["plan", "--memory-budget-mb", "100", "--out", o_],
            vec![
                "<built-in>",
                "planner.horizon_h",
                "memory budget of 100 MiB",
                "would need about",
            ],
            true,
        ),
        (
            "unknown flag",
            vec!["plan", "--fast", "--out", o_],
            vec!["--fast"],
            false,
        ),
        ("unknown command", vec!["fly"], vec!["fly"], false),
        (
            "sun --lat beyond 90",
            sun_args("95", "0", "2021-01-01T12:00:00Z"),
            vec!["--lat 95", "from -90 to 90"],
            true,
        ),
        (
            "sun --lon beyond 180",
            sun_args("0", "-181", "2021-01-01T12:00:00Z"),
            vec!["--lon -181", "from -180 to 180"],
            true,
        ),
        (
            "sun --time garbage",
            sun_args("0", "0", "noon"),
            vec!["--time \"noon\"", "RFC 3339"],
            true,
        ),
        (
            "sun --time beyond the sun model",
            sun_args("0", "0", "3500-01-01T12:00:00Z"),
            vec!["--time", "3000"],
            true,
        ),
        (
            "validate a missing folder",
            vec!["validate", "/nonexistent/rrt"],
            vec!["/nonexistent/rrt: no such folder", "DIR/METHOD"],
            true,
        ),
        (
            "validate a folder not named after a method",
            vec!["validate", "p"],
            vec!["p: not a method's folder", "DIR/METHOD", "fastest"],
            true,
        ),
        (
            "export a plan's folder instead of a tour's",
            vec!["export", "/tmp"],
            vec!["/tmp: not a method's folder", "e.g. out/fastest"],
            true,
        ),
    ];
    for (case, args, needles, one_line) in cases {
        let o = run(&args);
        assert_refused(&o, case, &needles);
        if one_line {
            assert_one_line(&o, case);
        }
        assert!(!out.exists(), "{case}: output left behind");
    }
}

/// The built-in scenario with its terrain read from `grid` (an ESRI file in `dir`).
fn scenario_with_grid(dir: &Path, grid: &str) -> PathBuf {
    let f = dir.join("s.toml");
    std::fs::write(&f, with_esri_terrain(&built_in_toml(), "t.asc")).unwrap();
    std::fs::write(dir.join("t.asc"), grid).unwrap();
    f
}

#[test]
fn every_class_of_bad_esri_grid_is_refused_naming_the_position() {
    let d = scratch("esri");
    let h = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "NODATA cell",
            format!("{h}1 2 3\n4 -9999 6\n"),
            vec!["data row 1", "column 1", "NODATA"],
        ),
        (
            "truncated",
            format!("{h}1 2 3\n4 5\n"),
            vec!["truncated", "promises 6", "only 5"],
        ),
        (
            "trailing values",
            format!("{h}1 2 3\n4 5 6 7\n"),
            vec!["unexpected \"7\""],
        ),
        (
            "not a number",
            format!("{h}1 2 x\n4 5 6\n"),
            vec!["\"x\"", "data row 0", "column 2", "not a number"],
        ),
        (
            "height absurd",
            format!("{h}1 2 1e39\n4 5 6\n"),
            vec!["\"1e39\"", "column 2", "within ±100000 m"],
        ),
        (
            "unknown header key",
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\nspacing 1\n1 2\n3 4\n".to_string(),
            vec!["unknown header key `spacing`"],
        ),
        (
            "missing header key",
            "ncols 2\nnrows 2\nxllcorner 0\ncellsize 1\n1 2\n3 4\n".to_string(),
            vec!["`yllcorner (or yllcenter)` is missing"],
        ),
        (
            "cell size 0",
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0\n1 2\n3 4\n".to_string(),
            vec!["cellsize", "greater than 0"],
        ),
        (
            "cell size absurd",
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1e-300\n1 2\n3 4\n".to_string(),
            vec!["cellsize", "from 0.001 to 100000 m"],
        ),
        (
            "grid too large",
            "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n".to_string(),
            vec!["100000 × 100000", "too large"],
        ),
        (
            "grid too small",
            "ncols 1\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n".to_string(),
            vec!["at least 2 columns"],
        ),
        (
            "non-square cells",
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ndx 1\n1 2\n3 4\n".to_string(),
            vec!["non-square"],
        ),
        (
            "binary garbage",
            String::from_utf8_lossy(&[0x7f; 400]).into_owned(),
            vec!["ESRI ASCII"],
        ),
    ];
    for (i, (case, grid, needles)) in cases.into_iter().enumerate() {
        let f = scenario_with_grid(&d, &grid);
        let out = d.join(format!("out{i}"));
        let o = plan(&f, &out, &["--k", "1"]);
        let mut all = vec!["s.toml", "terrain.path = \"", "t.asc"];
        all.extend(needles);
        assert_refused(&o, case, &all);
        assert_one_line(&o, case);
        assert!(!out.exists(), "{case}: output left behind");
    }
}

/// (class, summary.json, controls.csv, trajectory.csv or none, needles).
type ValidateCase = (
    &'static str,
    String,
    String,
    Option<String>,
    Vec<&'static str>,
);

/// A planned output folder whose files the cases then spoil: a small, quick
/// scenario (no tour needed: `validate` reads the files before re-simulating).
fn planned_output(d: &Path) -> PathBuf {
    let f = d.join("quick.toml");
    std::fs::write(
        &f,
        format!(
            "{}{}",
            common::built_in_toml_without_sites(),
            common::SITE_A
        ),
    )
    .unwrap();
    let out = d.join("planned");
    let o = plan(&f, &out, &["--k", "1"]);
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{}",
        stderr(&o)
    );
    assert!(out.join("summary.json").exists());
    out
}

#[test]
fn every_class_of_bad_validate_input_is_refused_naming_file_and_position() {
    let d = scratch("validate");
    let out = planned_output(&d);
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let tour = out.join("rrt");
    std::fs::create_dir_all(&tour).unwrap();
    let header = "start_s,duration_s,mu_rad_s,phi_rad\n";
    let traj_header = "t_s,x_m,y_m,z_m,theta_rad,psi_rad,mu_rad_s,phi_rad,energy_wh,p_solar_w,p_motor_w,lit,clearance_m\n";
    let good_controls = format!("{header}0,120,0,0\n");
    let huge_json = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    // (class, summary.json, controls.csv, trajectory.csv or none, needles)
    let cases: Vec<ValidateCase> = vec![
        (
            "controls: empty",
            summary.clone(),
            String::new(),
            None,
            vec!["controls.csv", "empty file"],
        ),
        (
            "controls: wrong header",
            summary.clone(),
            "t,mu\n0,0\n".into(),
            None,
            vec![
                "controls.csv:1",
                "header \"t,mu\"",
                "expected start_s,duration_s",
            ],
        ),
        (
            "controls: no rows",
            summary.clone(),
            header.into(),
            None,
            vec!["controls.csv", "no control rows"],
        ),
        (
            "controls: field count",
            summary.clone(),
            format!("{header}0,120,0\n"),
            None,
            vec!["controls.csv:2", "3 fields; expected 4"],
        ),
        (
            "controls: not a number",
            summary.clone(),
            format!("{header}0,120,x,0\n"),
            None,
            vec!["controls.csv:2", "column mu_rad_s = \"x\""],
        ),
        (
            "controls: NaN",
            summary.clone(),
            format!("{header}0,NaN,0,0\n"),
            None,
            vec!["controls.csv:2", "duration_s = NaN", "finite"],
        ),
        (
            "controls: infinite",
            summary.clone(),
            format!("{header}0,120,inf,0\n"),
            None,
            vec!["controls.csv:2", "mu_rad_s = inf", "finite"],
        ),
        (
            "controls: gap in time",
            summary.clone(),
            format!("{header}0,120,0,0\n100,120,0,0\n"),
            None,
            vec!["controls.csv:3", "start_s = 100", "expected 120"],
        ),
        (
            "controls: zero duration",
            summary.clone(),
            format!("{header}0,0,0,0\n"),
            None,
            vec!["controls.csv:2", "duration_s = 0", "above 0"],
        ),
        (
            "controls: tour too long",
            summary.clone(),
            format!("{header}0,86400,0,0\n86400,86400,0,0\n172800,86400,0,0\n"),
            None,
            vec!["controls.csv:4", "lasts 259200 s", "at most 172800 s"],
        ),
        (
            "trajectory: field count",
            summary.clone(),
            good_controls.clone(),
            Some(format!("{traj_header}0,1,2\n")),
            vec!["trajectory.csv:2", "3 fields; expected 13"],
        ),
        (
            "trajectory: wrong header",
            summary.clone(),
            good_controls.clone(),
            Some("t_s\n0\n".into()),
            vec!["trajectory.csv:1", "header"],
        ),
        (
            "summary: not JSON",
            "{".into(),
            good_controls.clone(),
            None,
            vec!["summary.json", "not JSON"],
        ),
        (
            "summary: too deeply nested",
            huge_json,
            good_controls.clone(),
            None,
            vec!["summary.json", "not JSON", "recursion limit"],
        ),
        (
            "summary: no scenario",
            "{\"algorithms\": {}}".into(),
            good_controls.clone(),
            None,
            vec!["summary.json", "key \"scenario\" is missing"],
        ),
        (
            "summary: scenario of the wrong type",
            summary.replacen("\"speed_m_s\": 15.0", "\"speed_m_s\": \"fast\"", 1),
            good_controls.clone(),
            None,
            vec![
                "summary.json",
                "scenario.aircraft.speed_m_s",
                "invalid type",
            ],
        ),
        (
            "summary: scenario value out of range",
            summary.replacen("\"speed_m_s\": 15.0", "\"speed_m_s\": 1e300", 1),
            good_controls.clone(),
            None,
            vec![
                "summary.json (scenario)",
                "aircraft.speed_m_s = 1e300",
                "from 1 to 100",
            ],
        ),
    ];
    for (case, s, c, t, needles) in cases {
        std::fs::write(out.join("summary.json"), s).unwrap();
        std::fs::write(tour.join("controls.csv"), c).unwrap();
        let _ = std::fs::remove_file(tour.join("trajectory.csv"));
        if let Some(t) = t {
            std::fs::write(tour.join("trajectory.csv"), t).unwrap();
        }
        let o = run(&["validate", tour.to_str().unwrap()]);
        assert_refused(&o, case, &needles);
        assert_one_line(&o, case);
    }
}

/// Two sites on the built-in terrain, no clouds, K = 400 (`cli.rs`'s quick
/// scenario), with the ceiling raised to 9.5 km.
fn quick_scenario(dir: &Path) -> PathBuf {
    let s = edit(
        &common::two_site_toml(),
        "ceiling_m = 8000.0",
        "ceiling_m = 9500.0",
    );
    let f = dir.join("quick.toml");
    std::fs::write(&f, s).unwrap();
    f
}

#[test]
fn a_time_limit_reports_validated_tours_or_no_tour_within_the_limit() {
    let d = scratch("limit");
    let f = quick_scenario(&d);
    // A limit that is not reached changes nothing: the same files as without one.
    let (free, limited) = (d.join("free"), d.join("limited"));
    let a = plan(&f, &free, &[]);
    let b = plan(&f, &limited, &["--time-limit", "3600"]);
    assert_eq!(a.status.code(), Some(0), "{}", stderr(&a));
    assert_eq!(b.status.code(), Some(0), "{}", stderr(&b));
    let summary = read_summary(&limited);
    assert_eq!(summary["time_limit"]["seconds"], 3600.0);
    assert_eq!(summary["time_limit"]["reached"], false);
    for alg in ["rrt", "rrt_star", "shortened"] {
        for file in ["controls.csv", "trajectory.csv"] {
            let p = |o: &Path| std::fs::read(o.join(alg).join(file)).ok();
            assert_eq!(p(&free), p(&limited), "{alg}/{file}");
        }
    }
    // A limit shorter than the clearance map takes to build: the trees get no time at all.
    let out = d.join("none");
    let o = run(&[
        "plan",
        "--out",
        out.to_str().unwrap(),
        "--time-limit",
        "0.01",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no tour within the limit of 0.01 s"),
        "{}",
        stderr(&o)
    );
    let summary = read_summary(&out);
    assert_eq!(summary["time_limit"]["reached"], true);
    assert!(!out.join("rrt").join("controls.csv").exists());
}

#[test]
fn under_a_time_limit_every_reported_tour_was_checked_and_an_unchecked_one_says_so() {
    // A limit tight enough that the built-in's trees are cut short and some checks may
    // not fit: whichever tours the machine's speed lets through, each one reported has
    // passed the independent check and has its files; a tour found but left unchecked
    // carries `not_checked`, has no metrics and no files.
    let d = scratch("limit-checks");
    let out = d.join("out");
    let o = run(&[
        "plan",
        "--out",
        out.to_str().unwrap(),
        "--time-limit",
        "3",
        "--no-report",
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let summary = read_summary(&out);
    let algorithms = summary["algorithms"].as_object().unwrap();
    assert!(!algorithms.is_empty());
    for (name, a) in algorithms {
        let files = out.join(name).join("trajectory.csv").exists();
        if a["feasible"] == true {
            assert_eq!(a["validated"], true, "{name}: {a}");
            assert!(files, "{name}: a reported tour has its trajectory");
            assert!(a.get("not_checked").is_none(), "{name}: {a}");
        } else {
            assert!(!files, "{name}: no tour reported, yet files: {a}");
            assert!(a["completion_time_h"].is_null(), "{name}: {a}");
            if let Some(why) = a.get("not_checked") {
                assert!(why.as_str().unwrap().contains("--time-limit"), "{why}");
                assert!(
                    stderr(&o).contains(&format!("{name}: found a tour of")),
                    "{}",
                    stderr(&o)
                );
            }
        }
    }
}
