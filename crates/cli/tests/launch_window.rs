//! `solar-uav launch-window`: every start of the grid planned with the
//! fastest method and validated; the best start is feasible and finishes
//! earliest in its table; `plan --start` at that start flies the same tour;
//! the CSV, the table and the figure agree; `--resume` plans nothing again.

mod common;

use common::{plan, read, read_summary, run, scratch, small_scenario, stderr, stdout};

/// The rows of `launch_window.csv` as maps from column to cell.
fn csv_rows(text: &str) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn the_best_start_is_feasible_finishes_earliest_and_plan_flies_it() {
    let dir = scratch("launch-window", "best");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    let args = [
        "launch-window",
        scenario.to_str().unwrap(),
        "--from",
        "10:00",
        "--to",
        "19:00",
        "--step-min",
        "180",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = csv_rows(&read(&out.join("launch_window.csv")));
    assert_eq!(
        rows.iter()
            .map(|r| r["start_local"].as_str())
            .collect::<Vec<_>>(),
        [
            "2021-01-01T10:00:00",
            "2021-01-01T13:00:00",
            "2021-01-01T16:00:00",
            "2021-01-01T19:00:00"
        ]
    );
    // The earliest finish among the validated tours (the timestamps sort as text).
    let best = rows
        .iter()
        .filter(|r| r["status"] == "feasible")
        .min_by(|a, b| a["finish_local"].cmp(&b["finish_local"]))
        .expect("some start has a validated tour");
    let table = stdout(&o);
    let best_hhmm = &best["start_local"][11..16];
    let best_line = table
        .lines()
        .find(|l| l.starts_with("best start:"))
        .unwrap();
    assert!(
        best_line.starts_with(&format!(
            "best start: {best_hhmm}, finishing at {}",
            &best["finish_local"][11..16]
        )),
        "{best_line}\n{table}"
    );
    // Every start is a row of the table, with the CSV's completion time.
    for r in &rows {
        let line = table
            .lines()
            .find(|l| l.starts_with(&r["start_local"][11..16]))
            .unwrap_or_else(|| panic!("no row for {}:\n{table}", r["start_local"]));
        match r["completion_time_h"].parse::<f64>() {
            Ok(h) => assert!(
                line.contains(&format!("{h:.2}")) && line.contains("validated"),
                "{line}"
            ),
            Err(_) => assert!(
                r["status"] != "feasible" && !line.contains("validated"),
                "{line}"
            ),
        }
    }
    for r in &rows {
        assert!(
            ["feasible", "no-tour", "rejected"].contains(&r["status"].as_str()),
            "{r:?}"
        );
    }
    // `plan --start` at the best start with the same method flies the same tour.
    let again = dir.join("plan");
    let o = plan(
        &scenario,
        &again,
        &[
            "--no-report",
            "--methods",
            "fastest",
            "--start",
            &best["start_local"][..16],
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read_summary(&again);
    let fastest = &summary["algorithms"]["fastest"];
    assert_eq!(fastest["validated"], true);
    let planned = fastest["completion_time_h"].as_f64().unwrap();
    let listed: f64 = best["completion_time_h"].parse().unwrap();
    assert!((planned - listed).abs() < 1e-6, "{planned} vs {listed}");
    let least: f64 = best["least_energy_wh"].parse().unwrap();
    assert!((fastest["least_energy_wh"].as_f64().unwrap() - least).abs() < 1e-6);
    // The figure is written.
    for f in ["launch_window.png", "launch_window.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    // --resume: every start from the journal, the same CSV but for the measured time.
    let before = read(&out.join("launch_window.csv"));
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let o = run(&resumed);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("(0 planned now, 4 from the journal)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read(&out.join("launch_window.csv")), before);
}

#[test]
fn a_window_without_any_tour_exits_1_and_bad_grids_exit_2() {
    let dir = scratch("launch-window", "none");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    // At 01:00 the sun is down: the 9 min tour (about 50 W) must be flown on E_0, and
    // 1 Wh is a sixth of what it needs. No start has a tour: exit 1, the CSV still written.
    let mut dark = solar_uav_testkit::fixtures::small_plateau();
    dark.planner.k = 120;
    dark.energy.e0_wh = 1.0;
    let dark_path = dir.join("dark.toml");
    std::fs::write(&dark_path, dark.to_toml_string()).unwrap();
    let o = run(&[
        "launch-window",
        dark_path.to_str().unwrap(),
        "--from",
        "01:00",
        "--to",
        "02:00",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no start from 01:00 to 02:00 has a validated tour"),
        "{}",
        stderr(&o)
    );
    let rows = csv_rows(&read(&out.join("launch_window.csv")));
    assert_eq!(rows.len(), 3);
    assert!(rows.iter().all(|r| r["status"] == "no-tour"), "{rows:?}");
    assert!(stdout(&o).is_empty(), "--quiet printed {}", stdout(&o));
    for (more, says) in [
        (
            vec!["--from", "25:00"],
            "--from \"25:00\": allowed: a local time HH:MM",
        ),
        (
            vec!["--from", "14:00", "--to", "13:00"],
            "--to 13:00: allowed: a time not before --from 14:00",
        ),
        (
            vec!["--step-min", "0"],
            "--step-min 0: allowed: 1 to 1440 minutes",
        ),
        (
            vec!["--date", "2021-02-30"],
            "--date = \"2021-02-30\": allowed: a date YYYY-MM-DD",
        ),
        (vec!["--tz", "Nowhere/City"], "--tz = \"Nowhere/City\""),
        (
            vec!["--threads", "0"],
            "--threads 0: allowed: 1 or more threads",
        ),
    ] {
        let bad = dir.join("bad");
        let mut args = vec![
            "launch-window",
            scenario.to_str().unwrap(),
            "--out",
            bad.to_str().unwrap(),
        ];
        args.extend(more.iter());
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{more:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(says), "{more:?}: {e}");
        assert!(!bad.exists(), "{more:?} wrote {}", bad.display());
    }
}
