//! The launch time on the command line: `plan --start/--tz` and
//! `sweep start-time --date/--tz` plan exactly what a scenario file with
//! that start and offset plans; bad values are refused in one line, exit 2,
//! before anything is written.

mod common;

use std::path::Path;

use common::{plan, read, read_summary, run, scratch, small_scenario, stderr, without_time};

/// `small_scenario` with its start and offset replaced, written beside it.
fn small_scenario_at(dir: &Path, start_local: &str, offset_h: f64) -> std::path::PathBuf {
    let mut s = solar_uav_testkit::fixtures::small_plateau();
    s.planner.k = 120;
    s.time.start_local = start_local.to_string();
    s.place.utc_offset_h = offset_h;
    let p = dir.join("moved.toml");
    std::fs::write(&p, s.to_toml_string()).unwrap();
    p
}

/// summary.json without the lines that differ between two equal plans: the
/// measured planning times and the command line.
fn comparable(summary: &serde_json::Value) -> serde_json::Value {
    let mut s = summary.clone();
    s.as_object_mut().unwrap().remove("program");
    for a in s["algorithms"].as_object_mut().unwrap().values_mut() {
        a.as_object_mut().unwrap().remove("planning_time_s");
    }
    s
}

#[test]
fn plan_start_and_tz_plan_what_the_scenario_file_with_that_start_plans() {
    let dir = scratch("launch-time", "plan");
    let scenario = small_scenario(&dir);
    // Sydney in July is AEST, UTC+10: 2021-07-01T09:30 there is 2021-06-30T23:30Z.
    let by_flags = dir.join("by-flags");
    let o = plan(
        &scenario,
        &by_flags,
        &[
            "--no-report",
            "--start",
            "2021-07-01T09:30",
            "--tz",
            "Australia/Sydney",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let flags = read_summary(&by_flags);
    assert_eq!(
        flags["initial_state"]["start_time"], "2021-07-01T09:30:00+10:00",
        "{}",
        flags["initial_state"]
    );
    // The same instant as RFC 3339 in UTC, shown in the zone.
    let by_instant = dir.join("by-instant");
    let o = plan(
        &scenario,
        &by_instant,
        &[
            "--no-report",
            "--start",
            "2021-06-30T23:30:00Z",
            "--tz",
            "Australia/Sydney",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let instant = read_summary(&by_instant);
    // And the scenario file that says so.
    let moved = small_scenario_at(&dir, "2021-07-01T09:30:00", 10.0);
    let by_file = dir.join("by-file");
    let o = plan(&moved, &by_file, &["--no-report"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let file = read_summary(&by_file);
    assert_eq!(comparable(&flags), comparable(&file));
    assert_eq!(comparable(&instant), comparable(&file));
    for name in ["rrt", "fastest"] {
        let csv = |d: &Path| read(&d.join(name).join("trajectory.csv"));
        assert_eq!(csv(&by_flags), csv(&by_file), "{name}");
    }
}

#[test]
fn sweep_start_time_date_and_tz_sweep_the_day_the_scenario_file_would() {
    let dir = scratch("launch-time", "sweep");
    let scenario = small_scenario(&dir);
    let grid = [
        "--from",
        "12:00",
        "--to",
        "13:00",
        "--step-min",
        "60",
        "--seeds",
        "1",
        "--methods",
        "fastest",
    ];
    let by_flags = dir.join("by-flags");
    let mut args = vec![
        "sweep",
        "start-time",
        scenario.to_str().unwrap(),
        "--out",
        by_flags.to_str().unwrap(),
        "--quiet",
        "--date",
        "2021-07-01",
        "--tz",
        "Australia/Sydney",
    ];
    args.extend(grid);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    // The fixture starts at 13:00; the date moves, the clock time stays, the offset is AEST's.
    let start_local = solar_uav_testkit::fixtures::small_plateau()
        .time
        .start_local;
    let moved = small_scenario_at(&dir, &format!("2021-07-01{}", &start_local[10..]), 10.0);
    let by_file = dir.join("by-file");
    let mut args = vec![
        "sweep",
        "start-time",
        moved.to_str().unwrap(),
        "--out",
        by_file.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(grid);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = |d: &Path| without_time(&read(&d.join("sweep_start_time.csv")));
    assert_eq!(csv(&by_flags), csv(&by_file));
    // A July day is not January's: the sweep of the fixture's own date differs.
    let january = dir.join("january");
    let mut args = vec![
        "sweep",
        "start-time",
        scenario.to_str().unwrap(),
        "--out",
        january.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(grid);
    assert!(run(&args).status.success());
    assert_ne!(csv(&january), csv(&by_file));
}

#[test]
fn bad_launch_times_are_refused_in_one_line_before_anything_is_written() {
    let dir = scratch("launch-time", "refusals");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    for (more, says) in [
        (
            vec!["--start", "13:00"],
            "--start = \"13:00\": allowed: now, an RFC 3339 instant",
        ),
        (
            vec!["--tz", "Australia/Sidney"],
            "--tz = \"Australia/Sidney\": allowed: an IANA zone name",
        ),
        (
            vec!["--start", "2021-10-03T02:30", "--tz", "Australia/Sydney"],
            "does not exist in Australia/Sydney",
        ),
        (
            vec!["--tz", "+14:30"],
            "--tz = \"+14:30\": allowed: an offset from -12:00 to +14:00",
        ),
    ] {
        let o = plan(&scenario, &out, &more);
        assert_eq!(o.status.code(), Some(2), "{more:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(says), "{more:?}: {e}");
        assert!(!out.exists(), "{more:?} wrote {}", out.display());
    }
    let o = run(&[
        "sweep",
        "start-time",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--date",
        "2021-10-03",
        "--tz",
        "Australia/Sydney",
        "--from",
        "01:00",
        "--to",
        "04:00",
        "--step-min",
        "180",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("changes from +10:00 to +11:00 between the starts 01:00 and"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}
