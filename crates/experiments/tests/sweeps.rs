//! The sweeps on a reduced grid over a small scenario: the CSVs' rows, order
//! and summaries, a stopped sweep resumed to the same CSV, and a journal of
//! another grid refused.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use solar_uav_experiments::sweep::*;
use solar_uav_experiments::ExperimentError;
use solar_uav_plan::Method;
use solar_uav_scenario::Scenario;
use solar_uav_setup::world::build_world;
use solar_uav_testkit::files::{read_text as read, without_last_column as without_time};

/// A 12 km × 12 km plateau with one peak and two sites, clouds off, 4 h horizon.
fn small() -> Scenario {
    let s = solar_uav_testkit::fixtures::small_plateau();
    s.validate("<test>").unwrap();
    s
}

fn scratch(name: &str) -> PathBuf {
    solar_uav_testkit::files::scratch_dir("sweeps", name)
}

/// The rows of `csv` split into fields, after asserting that its first line is `header`.
fn rows_under<'a>(csv: &'a str, header: &str) -> Vec<Vec<&'a str>> {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(header));
    lines.map(|l| l.split(',').collect()).collect()
}

/// Options of a run into `dir` that is never stopped and reports no progress.
fn never_stopped(dir: &Path, resume: bool) -> RunOptions<'_> {
    static NEVER: AtomicBool = AtomicBool::new(false);
    fn ignore(_done: usize, _total: usize) {}
    RunOptions {
        out_dir: dir,
        resume,
        stop: &NEVER,
        on_case_done: &ignore,
    }
}

fn grid() -> KGrid {
    KGrid {
        k_values: vec![40, 120],
        seeds: vec![1, 2],
    }
}

fn run_k(dir: &Path, resume: bool, stop_after: Option<usize>) -> Result<SweepEnd, ExperimentError> {
    let s = small();
    let world = build_world(&s, "<test>").unwrap();
    let stop = AtomicBool::new(false);
    let on_done = |done: usize, _total: usize| {
        if stop_after.is_some_and(|n| done >= n) {
            stop.store(true, Ordering::SeqCst);
        }
    };
    let opts = RunOptions {
        out_dir: dir,
        resume,
        stop: &stop,
        on_case_done: &on_done,
    };
    run_k_sweep(&s, &world, "<test>", &grid(), &opts)
}

#[test]
fn k_sweep_writes_every_case_in_grid_order_and_the_mean_of_the_feasible_ones() {
    let d = scratch("k");
    let end = run_k(&d, false, None).unwrap();
    assert!(
        matches!(
            end,
            SweepEnd::Complete {
                ran: 8,
                total: 8,
                ..
            }
        ),
        "{end:?}"
    );
    let csv = read(&d.join("sweep_k.csv"));
    let rows = rows_under(&csv, K_HEADER);
    // Grid order: K slowest, then seed, then algorithm.
    let keys: Vec<(&str, &str, &str)> = rows.iter().map(|r| (r[0], r[1], r[2])).collect();
    let mut expected = Vec::new();
    for k in ["40", "120"] {
        for seed in ["1", "2"] {
            for a in ["rrt", "rrt_star"] {
                expected.push((k, seed, a));
            }
        }
    }
    assert_eq!(keys, expected);
    for r in &rows {
        assert_eq!(r.len(), 10);
        assert!(
            [STATUS_FEASIBLE, STATUS_NO_TOUR, STATUS_REJECTED].contains(&r[3]),
            "{r:?}"
        );
        // Numbers exactly when there is a validated tour.
        assert_eq!(r[3] == STATUS_FEASIBLE, !r[5].is_empty(), "{r:?}");
        assert!(r[9].parse::<f64>().unwrap() >= 0.0);
    }
    assert!(
        rows.iter().any(|r| r[3] == STATUS_FEASIBLE),
        "some case finds a tour:\n{csv}"
    );
    // The summary's mean is the mean of the feasible rows, recomputed here from the CSV.
    let summary = read(&d.join("sweep_k_summary.csv"));
    let srows = rows_under(&summary, K_SUMMARY_HEADER);
    assert_eq!(srows.len(), 4);
    for s in &srows {
        let mine: Vec<f64> = rows
            .iter()
            .filter(|r| r[0] == s[0] && r[2] == s[1] && r[3] == STATUS_FEASIBLE)
            .map(|r| r[5].parse().unwrap())
            .collect();
        assert_eq!(s[2], "2");
        assert_eq!(s[3], mine.len().to_string());
        if mine.is_empty() {
            assert_eq!(s[4], "");
        } else {
            let mean = mine.iter().sum::<f64>() / mine.len() as f64;
            let got: f64 = s[4].parse().unwrap();
            assert!((got - mean).abs() < 2e-6, "{s:?} vs {mean}");
            let lo = mine.iter().copied().fold(f64::INFINITY, f64::min);
            assert!((s[6].parse::<f64>().unwrap() - lo).abs() < 2e-6);
        }
    }
    // Figure 12's points: one per K and method, in the summary's order.
    let Some(SweepFigure::K(points)) = figure_of(&end) else {
        panic!("{end:?}")
    };
    let keys: Vec<(u64, Method)> = points.iter().map(|p| (p.k, p.method)).collect();
    assert_eq!(
        keys,
        [
            (40, Method::Rrt),
            (40, Method::RrtStar),
            (120, Method::Rrt),
            (120, Method::RrtStar)
        ]
    );
}

fn figure_of(end: &SweepEnd) -> Option<&SweepFigure> {
    match end {
        SweepEnd::Complete { figure, .. } => figure.as_ref(),
        SweepEnd::Stopped { .. } => None,
    }
}

#[test]
fn a_stopped_k_sweep_keeps_its_cases_and_resumes_to_the_same_csv() {
    let full = scratch("full");
    run_k(&full, false, None).unwrap();
    let d = scratch("stopped");
    let end = run_k(&d, false, Some(1)).unwrap();
    let SweepEnd::Stopped {
        done,
        total,
        journal,
    } = end
    else {
        panic!("expected a stop: {end:?}");
    };
    assert_eq!(total, 8);
    assert!((1..8).contains(&done), "{done}");
    assert!(!d.join("sweep_k.csv").exists(), "no CSV before the end");
    let j = read(&journal);
    assert_eq!(
        j.lines().count(),
        done + 1,
        "header and one line per case:\n{j}"
    );
    // A line cut by a kill is dropped on resume.
    {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&journal)
            .unwrap();
        f.write_all(b"7\t120,2,rrt_star,feas").unwrap();
    }
    let end = run_k(&d, true, None).unwrap();
    assert!(
        matches!(end, SweepEnd::Complete { ran, total: 8, .. } if ran == 8 - done),
        "{end:?}"
    );
    assert_eq!(
        without_time(&read(&d.join("sweep_k.csv"))),
        without_time(&read(&full.join("sweep_k.csv")))
    );
    // Resuming a complete sweep runs nothing and writes the same CSV again.
    let end = run_k(&d, true, None).unwrap();
    assert!(matches!(end, SweepEnd::Complete { ran: 0, .. }), "{end:?}");
}

#[test]
fn a_journal_of_another_grid_is_not_resumed() {
    let d = scratch("other");
    run_k(&d, false, Some(1)).unwrap();
    let s = small();
    let world = build_world(&s, "<test>").unwrap();
    let opts = never_stopped(&d, true);
    let other = KGrid {
        k_values: vec![40, 120],
        seeds: vec![1, 3],
    };
    let e = run_k_sweep(&s, &world, "<test>", &other, &opts).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("sweep_k.journal:1:"), "{msg}");
    assert!(msg.contains("without --resume"), "{msg}");
}

#[test]
fn start_time_sweep_marks_the_night_infeasible_and_shortening_never_lengthens() {
    let d = scratch("start");
    let s = small();
    let world = build_world(&s, "<test>").unwrap();
    let opts = never_stopped(&d, false);
    // 06:00, 13:00 and 20:00 (step 7 h), K = 120.
    let g = StartGrid::every(6 * 60, 20 * 60, 7 * 60, vec![1], Some(120), start_methods());
    assert_eq!(g.starts_min, vec![360, 780, 1200]);
    let end = run_start_time_sweep(&s, &world, "<test>", &g, &opts).unwrap();
    assert!(
        matches!(end, SweepEnd::Complete { total: 3, .. }),
        "{end:?}"
    );
    let csv = read(&d.join("sweep_start_time.csv"));
    let rows = rows_under(&csv, START_HEADER);
    assert_eq!(rows.len(), 6);
    let get = |start: &str, alg: &str| {
        rows.iter()
            .find(|r| r[0] == start && r[2] == alg)
            .unwrap_or_else(|| panic!("{start} {alg}"))
            .clone()
    };
    // At 20:00 the sun sets 9 minutes later (Sydney, 1 January: 20:09 local) and
    // E_0 = 10 Wh lasts about 12 minutes of level flight (48.6 W): no tour of
    // 0.3 h or more can be flown.
    for alg in ["rrt_star", "shortened"] {
        assert_eq!(get("20:00", alg)[3], STATUS_NO_TOUR, "{csv}");
    }
    let (star, short) = (get("13:00", "rrt_star"), get("13:00", "shortened"));
    assert_eq!(star[3], STATUS_FEASIBLE, "{csv}");
    assert_eq!(short[3], STATUS_FEASIBLE, "{csv}");
    assert!(short[4].parse::<f64>().unwrap() <= star[4].parse::<f64>().unwrap());
    let summary = read(&d.join("sweep_start_time_summary.csv"));
    assert!(summary.starts_with(START_SUMMARY_HEADER));
    assert!(summary.contains("\n20:00,rrt_star,1,0,"), "{summary}");
    assert!(
        matches!(figure_of(&end), Some(SweepFigure::StartTime(p)) if p.len() == 6),
        "{end:?}"
    );
}

#[test]
fn start_time_sweep_runs_the_methods_of_its_grid_and_journals_them() {
    let d = scratch("methods");
    let s = small();
    let world = build_world(&s, "<test>").unwrap();
    // 13:00 only, seeds 1 and 2, K = 120, with fastest beside Algorithms 2 and 3.
    let three = solar_uav_plan::MethodSet::parse("rrt_star,shortened,fastest").unwrap();
    let g = StartGrid::every(13 * 60, 13 * 60, 60, vec![1, 2], Some(120), three);
    assert!(g.methods_differ_from_default());
    let end = run_start_time_sweep(&s, &world, "<test>", &g, &never_stopped(&d, false)).unwrap();
    let csv = read(&d.join("sweep_start_time.csv"));
    let rows = rows_under(&csv, START_HEADER);
    let keys: Vec<(&str, &str)> = rows.iter().map(|r| (r[1], r[2])).collect();
    assert_eq!(
        keys,
        [
            ("1", "rrt_star"),
            ("1", "shortened"),
            ("1", "fastest"),
            ("2", "rrt_star"),
            ("2", "shortened"),
            ("2", "fastest"),
        ]
    );
    // The summary and Figure 13's points: one per method, in canonical order.
    let summary = read(&d.join("sweep_start_time_summary.csv"));
    let names: Vec<&str> = rows_under(&summary, START_SUMMARY_HEADER)
        .iter()
        .map(|r| r[1])
        .collect();
    assert_eq!(names, ["rrt_star", "shortened", "fastest"]);
    let Some(SweepFigure::StartTime(points)) = figure_of(&end) else {
        panic!("{end:?}")
    };
    let methods: Vec<Method> = points.iter().map(|p| p.method).collect();
    assert_eq!(
        methods,
        [Method::RrtStar, Method::Shortened, Method::Fastest]
    );
    // The journal of three methods is not resumed as the default's, nor the other way.
    let journal = read(&d.join("sweep_start_time.journal"));
    assert_eq!(journal.lines().count(), 1 + 2);
    assert!(journal
        .lines()
        .skip(1)
        .all(|l| l.split('\t').count() == 1 + 3));
    let default = StartGrid::every(13 * 60, 13 * 60, 60, vec![1, 2], Some(120), start_methods());
    let e = run_start_time_sweep(&s, &world, "<test>", &default, &never_stopped(&d, true))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sweep_start_time.journal:1:") && e.contains("methods"),
        "{e}"
    );
}

/// Each row of `sweep k` is what a run of its K alone gives: the sweep grows one tree per
/// leg, seed and algorithm for all its K and checks a tour that several cases found once.
/// On the built-in scenario these K fail, share goal vertices and part (see
/// `same_samples_as_k_grows.rs`), and give several tours.
#[test]
fn every_k_sweep_row_is_what_a_run_of_its_k_alone_gives() {
    use solar_uav_plan::planner::Outcome;
    use solar_uav_plan::termination::Termination;
    let d = scratch("k-alone");
    let mut s = Scenario::paper();
    s.planner.k = 600;
    let world = build_world(&s, "<built-in>").unwrap();
    let grid = KGrid {
        k_values: vec![300, 400, 600, 800],
        seeds: vec![1],
    };
    run_k_sweep(&s, &world, "<built-in>", &grid, &never_stopped(&d, false)).unwrap();
    let csv = read(&d.join("sweep_k.csv"));
    let rows = rows_under(&csv, K_HEADER);
    let planning = solar_uav_setup::prepare(&s, &world, "<built-in>").unwrap();
    let cell = |x: f64| {
        if x.is_finite() {
            format!("{x:.6}")
        } else {
            String::new()
        }
    };
    let mut tours = Vec::new();
    for r in &rows {
        let mut problem = planning.problem();
        problem.settings.k = r[0].parse().unwrap();
        problem.settings.seed = r[1].parse().unwrap();
        let algorithm = Method::from_name(r[2]).unwrap().trees().unwrap();
        let (run, _) = problem.run_trees(algorithm, &Termination::never());
        let expected: Vec<String> = match &run.outcome {
            Outcome::Feasible(tour) => {
                tours.push(format!("{:?}", tour.segments));
                let valid = planning
                    .sample_and_check(&s, &world, &tour.segments)
                    .is_valid();
                let t = tour.totals();
                if valid {
                    vec![
                        STATUS_FEASIBLE.to_string(),
                        cell(tour.completion_s() / 3600.0),
                        cell(tour.residual_energy_wh()),
                        cell(t.consumed_wh),
                        cell(t.harvested_wh),
                    ]
                } else {
                    vec![
                        STATUS_REJECTED.to_string(),
                        "".into(),
                        "".into(),
                        "".into(),
                        "".into(),
                    ]
                }
            }
            Outcome::Infeasible { .. } => {
                vec![
                    STATUS_NO_TOUR.to_string(),
                    "".into(),
                    "".into(),
                    "".into(),
                    "".into(),
                ]
            }
        };
        assert_eq!(r[3..8], expected[..], "{r:?}");
        assert_eq!(r[8], run.vertices.to_string(), "{r:?}");
    }
    tours.sort();
    tours.dedup();
    assert!(
        tours.len() >= 3,
        "{} tours: the check's reuse is not exercised",
        tours.len()
    );
    assert!(
        rows.iter().filter(|r| r[3] == STATUS_FEASIBLE).count() > tours.len(),
        "no tour found twice:\n{csv}"
    );
}
