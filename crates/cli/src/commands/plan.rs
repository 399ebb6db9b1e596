//! `solar-uav plan`: every method on the scenario, each tour checked by the
//! independent validator before it is reported; Table 3 on screen, the tours,
//! `summary.json`, the ground-station exports and the report in DIR.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::Args;
use rayon::prelude::*;
use solar_uav_io::export::{tour_export_from_dir, write_exports, ExportFormat};
use solar_uav_io::outputs::{program_json, summary_json, write_controls_csv, write_trajectory_csv};
use solar_uav_io::table3::{table3_cell, table3_lower_bound_h, TABLE3_ROWS};
use solar_uav_io::write_atomically;
use solar_uav_model::kinematics::State;
use solar_uav_plan::flight::SubstepPowers;
use solar_uav_plan::planner::{AlgorithmRun, Outcome};
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::{segment_bits, Sample, Segment};
use solar_uav_plan::validate::clearance_for_report_m;
use solar_uav_plan::{Method, MethodSet};
use solar_uav_report::mission_report::{plan_report_files, TourInput};
use solar_uav_scenario::{apply_start, Scenario, Start, Zone};
use solar_uav_setup::budget;
use solar_uav_setup::terrain::absolutize_file_paths;
use solar_uav_setup::world::build_world_resolving_within;
use solar_uav_setup::{prepare_from, AirStart, Prepared};

use super::plan_report;
use crate::input::load_scenario;
use crate::outln;
use crate::plan_progress::with_plan_progress;
use crate::Failure;

/// Arguments of `solar-uav plan`.
#[derive(Args, Debug)]
#[command(after_help = PLAN_HELP)]
pub struct PlanArgs {
    /// Scenario file (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Launch time, overriding the scenario's time.start_local: `now`, an RFC 3339 instant
    /// (2021-01-01T13:00:00+11:00) or a local YYYY-MM-DDTHH:MM (in --tz, else at the scenario's
    /// place.utc_offset_h).
    #[arg(long, value_name = "TIME")]
    pub start: Option<String>,
    /// Time zone of the launch, overriding place.utc_offset_h: an IANA name (Australia/Sydney),
    /// whose daylight-saving offset on the start's date is used, or an offset (+11:00, -03:30).
    /// Alone, it reads the scenario's local start time in that zone.
    #[arg(long, value_name = "ZONE")]
    pub tz: Option<String>,
    /// The flags `plan` shares with `replan`.
    #[command(flatten)]
    pub run: RunArgs,
    /// Find the least initial energy E_0 (to 0.1 Wh) for which a tour exists, then plan with it.
    #[arg(long = "min-initial-energy", conflicts_with = "time_limit")]
    pub min_initial_energy: bool,
    /// With --min-initial-energy: the tour must be complete within this many hours.
    #[arg(long = "deadline-h", requires = "min_initial_energy")]
    pub deadline_h: Option<f64>,
}

/// The flags of `plan` that `replan` takes too, with the same meanings: the
/// methods, the sample streams, the energy reserve, the report, the time limit
/// and the memory budget.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Seed of the sample streams (overrides planner.seed; the built-in scenario's is 1).
    #[arg(long, value_parser = crate::value_parsers::seed)]
    pub seed: Option<u64>,
    /// Samples per tree K (overrides planner.k; the built-in scenario's is 5000).
    #[arg(long, value_parser = crate::value_parsers::samples_per_tree)]
    pub k: Option<u64>,
    /// Energy reserve [Wh]: require E(t) ≥ R instead of E(t) > 0 (overrides energy.reserve_wh).
    #[arg(long = "reserve-wh")]
    pub reserve_wh: Option<f64>,
    /// The methods to run, comma-separated: rrt (Algorithm 1), rrt_star (Algorithm 2),
    /// shortened (Algorithm 3, which needs rrt_star).
    #[arg(long, value_name = "LIST", default_value_t = MethodSet::all().names())]
    pub methods: String,
    /// No progress line on standard error (it is shown only when standard error is a terminal).
    #[arg(long)]
    pub quiet: bool,
    /// Skip the plots (DIR/*.png, *.svg) and DIR/report.html.
    #[arg(long = "no-report")]
    pub no_report: bool,
    /// Wall-clock limit [s] for the whole command: the trees stop sampling when it is reached
    /// and the best validated tours found so far are reported (exit 1 if none).
    #[arg(long = "time-limit", value_name = "SECONDS")]
    pub time_limit: Option<f64>,
    /// Refuse (exit 2), before allocating, a run estimated to need more memory than this [MiB].
    #[arg(long = "memory-budget-mb", value_name = "MB", default_value_t = budget::DEFAULT_MEMORY_BUDGET_MB)]
    pub memory_budget_mb: u64,
}

/// What `plan --help` says after the flags.
const PLAN_HELP: &str = "Methods: rrt is the paper's Algorithm 1 (random trees), rrt_star its Algorithm 2 (trees that
prefer energy-saving branches), shortened its Algorithm 3 (Algorithm 2's tour with shortcuts),
fastest the time-optimal method (a route through the sites' neighbourhoods, flown as turns and
straights). Every tour is re-simulated by an independent check before it is reported.

The table on standard output is the paper's Table 3, one column per method: completion time,
its ratio to a proven lower bound (1.00 would be optimal), residual energy at the end, energy
consumed and harvested, the least energy along the tour and when, the time in the terrain's
shadow, and the planning time.

Examples:
  solar-uav plan                                           the built-in scenario, every method, into out/
  solar-uav plan my.toml --out my-plan --methods fastest   only the time-optimal method
  solar-uav plan my.toml --start 2021-07-01T09:30 --tz Australia/Sydney --reserve-wh 2

Exit status: 0 with at least one checked tour; 1 without (the line says why: the sun down, too
few samples, too little E_0); 2 on bad input or an output folder that cannot be written.";

/// Least part of `--time-limit` the trees get, however long the checks of
/// their tours are predicted to take.
pub const TREES_SHARE_OF_TIME_LIMIT: f64 = 0.2;

/// Part of `--time-limit` Algorithm 3 gets after the trees to try replacements.
pub const SHORTENING_SHARE_OF_TIME_LIMIT: f64 = 0.1;

/// Seconds of level flight from the start that the two probes of the
/// checks' speed sample, check and write, to predict what the tours will
/// cost: the difference of their times over the difference of their lengths
/// is the cost of a second of tour, without the fixed cost of a first call.
pub const CHECK_PROBE_FLIGHTS_S: [f64; 2] = [60.0, 360.0];

/// How much more a second of a planned tour costs to check than a second of
/// the level probe: tours turn, climb and cross shadow edges, where the check
/// works harder (measured on the built-in scenario: 1.2-1.4e-4 s per second
/// of the trees' tours against 6.4-6.8e-5 s for the probe, on this 2-core
/// machine with `plan --time-limit`).
pub const CHECK_RATE_MARGIN: f64 = 2.0;

/// The length of a tree method's tour the reserve plans for, in proven lower
/// bounds (the built-in's trees fly 2.6-4.4 of them: docs/RESULTS.md; a longer tour
/// is left unchecked rather than let the checks overrun the limit).
pub const TREE_TOUR_IN_LOWER_BOUNDS: f64 = 3.0;

/// The length of the fastest method's tour the reserve plans for, in lower
/// bounds (it flies within 1.02 of it on the scenarios of docs/RESULTS.md).
pub const FASTEST_TOUR_IN_LOWER_BOUNDS: f64 = 1.1;

/// Seconds the reserve adds for the summary, the exports and, without
/// `--no-report`, the plots and report.html (measured: 0.2 s and 0.4-0.6 s
/// on the built-in scenario).
pub const WRITING_RESERVE_S: f64 = 0.3;
/// Seconds the reserve adds for the report's plots and page.
pub const REPORT_RESERVE_S: f64 = 0.7;

/// The wall time [s] the work after the methods is predicted to take: the
/// independent check of every tour, side by side on the worker threads, at
/// the speed a probe measures on this machine now (sampling, checking and
/// writing level flights of [`CHECK_PROBE_FLIGHTS_S`]), for tours as long as
/// [`TREE_TOUR_IN_LOWER_BOUNDS`] and [`FASTEST_TOUR_IN_LOWER_BOUNDS`] say;
/// then the writing.
fn post_methods_reserve_s(prepared: &Prepared, methods: &MethodSet, no_report: bool) -> CheckCost {
    use solar_uav_model::kinematics::Control;
    use solar_uav_plan::tour::Segment;
    let terrain = &prepared.world.terrain;
    let clearance = |st: &State| {
        clearance_for_report_m(terrain, st.x_m, st.y_m, st.z_m, CLEARANCE_REPORT_CAP_M)
    };
    let frame = prepared.scenario.local_frame("").ok();
    // (wall seconds, rows) of sampling, checking and writing `duration_s` of level flight.
    let probe = |duration_s: f64| {
        let t0 = Instant::now();
        let flight = [Segment {
            control: Control {
                mu_rad_s: 0.0,
                phi_rad: 0.0,
            },
            duration_s,
        }];
        let checked = prepared.sample_and_check(&flight);
        if let Some(frame) = &frame {
            let _ = write_trajectory_csv(
                &mut std::io::sink(),
                &checked.rows,
                &clearance,
                frame,
                wind_columns(prepared),
            );
        }
        (t0.elapsed().as_secs_f64(), checked.rows.len() as f64)
    };
    let [short, long] = CHECK_PROBE_FLIGHTS_S.map(probe);
    // A flight the check stops early (terrain ahead) gives fewer rows: the marginal
    // cost per row, or the long probe's average where the two have as many rows.
    let per_tour_second = CHECK_RATE_MARGIN
        * if long.1 > short.1 {
            ((long.0 - short.0) / (long.1 - short.1)).max(0.0)
        } else {
            long.0 / long.1.max(1.0)
        };
    let bound_s = prepared.lower_bound_s();
    let horizon_s = prepared.planning.settings.horizon_s;
    let tours_s: Vec<f64> = methods
        .methods()
        .iter()
        .map(|m| match m {
            Method::Fastest => FASTEST_TOUR_IN_LOWER_BOUNDS * bound_s,
            _ => TREE_TOUR_IN_LOWER_BOUNDS * bound_s,
        })
        .map(|t| t.min(horizon_s))
        .collect();
    let threads = rayon::current_num_threads().max(1) as f64;
    let longest = tours_s.iter().copied().fold(0.0, f64::max);
    let checks_s = per_tour_second * (tours_s.iter().sum::<f64>() / threads).max(longest);
    let writing_s = WRITING_RESERVE_S + if no_report { 0.0 } else { REPORT_RESERVE_S };
    CheckCost {
        per_tour_second,
        writing_s,
        reserve_s: checks_s + writing_s,
    }
}

/// What checking and writing the tours is predicted to cost on this machine.
#[derive(Debug, Clone, Copy)]
struct CheckCost {
    /// Wall seconds per second of tour to sample, check and write it.
    per_tour_second: f64,
    /// Seconds to write the summary, the exports and the report.
    writing_s: f64,
    /// The whole reserve before the tours are known [s].
    reserve_s: f64,
}

/// The order in which tours are checked when `--time-limit` cannot hold all
/// the checks: the fastest method first, then Algorithm 3, 2 and 1.
const CHECK_PREFERENCE: [Method; 4] = [
    Method::Fastest,
    Method::Shortened,
    Method::RrtStar,
    Method::Rrt,
];

/// The methods whose tours are left unchecked (and so not reported) because
/// their checks, side by side on the worker threads at `cost`'s speed, would
/// end after the limit of `limit_s` [s] (counted from `started`): tours are
/// taken in [`CHECK_PREFERENCE`] while they fit, the first one always.
fn tours_left_unchecked(
    runs: &[(Method, AlgorithmRun)],
    cost: &CheckCost,
    limit_s: f64,
    started: Instant,
) -> Vec<Method> {
    let tours: Vec<(Method, f64)> = runs
        .iter()
        .filter_map(|(m, run)| match &run.outcome {
            Outcome::Feasible(tour) => Some((*m, tour.completion_s())),
            Outcome::Infeasible { .. } => None,
        })
        .collect();
    let budget = CheckBudget {
        per_tour_second: cost.per_tour_second,
        writing_s: cost.writing_s,
        left_s: limit_s - started.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads().max(1),
    };
    checks_that_do_not_fit(&tours, &budget)
}

/// The time left for the checks and how fast they go.
#[derive(Debug, Clone, Copy)]
struct CheckBudget {
    /// Wall seconds per second of tour to check.
    per_tour_second: f64,
    /// Seconds the writing after the checks takes.
    writing_s: f64,
    /// Seconds left until the limit.
    left_s: f64,
    /// Checks run side by side.
    threads: usize,
}

/// Of the tours `(method, length [s])`, those whose checks do not fit in
/// `budget`: taken in [`CHECK_PREFERENCE`], each kept while the checks so far
/// (side by side: the longer of their sum over the threads and the longest)
/// and the writing end within the time left; the first is always kept.
fn checks_that_do_not_fit(tours: &[(Method, f64)], budget: &CheckBudget) -> Vec<Method> {
    let threads = budget.threads.max(1) as f64;
    let mut taken: Vec<f64> = Vec::new();
    let mut left = Vec::new();
    for m in CHECK_PREFERENCE {
        let Some(&(_, length_s)) = tours.iter().find(|(t, _)| *t == m) else {
            continue;
        };
        let mut with = taken.clone();
        with.push(budget.per_tour_second * length_s);
        let longest = with.iter().copied().fold(0.0, f64::max);
        let wall = (with.iter().sum::<f64>() / threads).max(longest);
        if taken.is_empty() || wall + budget.writing_s <= budget.left_s {
            taken = with;
        } else {
            left.push(m);
        }
    }
    left
}

/// Longest `--time-limit` accepted [s] (one week).
pub const MAX_TIME_LIMIT_S: f64 = 7.0 * 86_400.0;

/// Resolution of `--min-initial-energy` [Wh].
pub const MIN_ENERGY_TOLERANCE_WH: f64 = 0.1;

/// `clearance_m` in `trajectory.csv` is exact below this and capped at it [m].
pub const CLEARANCE_REPORT_CAP_M: f64 = 500.0;

/// `solar-uav plan`: the methods, each tour validated, with Table 3 and the output files.
pub fn plan(args: PlanArgs) -> Result<(), Failure> {
    let started = Instant::now();
    let methods = check_flags(&args.run)?;
    let (start, zone) = start_flags(&args)?;
    check_output_folder(&args.out)?;
    let (mut s, file) = load_scenario(args.scenario.as_ref())?;
    apply_start(&mut s, start, zone, chrono::Utc::now()).map_err(Failure::input)?;
    apply_overrides(&mut s, &args.run, &file)?;
    if let Some(h) = args.deadline_h {
        if !(h.is_finite() && h > 0.0) {
            return Err(Failure::input(format!(
                "--deadline-h {h}: allowed: a positive number of hours"
            )));
        }
    }
    let mut prepared = prepare_within_budget(
        s,
        args.scenario.as_deref(),
        args.run.memory_budget_mb,
        &file,
        None,
    )?;
    let min_energy_json = if args.min_initial_energy {
        Some(find_min_initial_energy(
            &mut prepared,
            args.deadline_h,
            args.run.quiet,
        )?)
    } else {
        None
    };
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
            min_initial_energy: min_energy_json,
            replan: None,
        },
    )
}

/// One run of the methods on a prepared problem, as `plan` and `replan` make it.
pub struct Run<'a> {
    /// The shared flags.
    pub args: &'a RunArgs,
    /// The methods to run (`--methods`, checked).
    pub methods: MethodSet,
    /// The output folder.
    pub out: &'a Path,
    /// The scenario's name in messages.
    pub file: &'a str,
    /// When the command started (for `--time-limit`).
    pub started: Instant,
}

/// Everything after the problem is prepared, the same for `plan` and
/// `replan`: the methods (under `--time-limit`, the trees stopped where the
/// predicted checks and writing still fit), each
/// tour checked by the independent validator, the tours, `summary.json`
/// (with `extras`), the ground-station exports, Table 3 and the report. Ok
/// with a validated tour; exit 1 with the reason without one.
pub fn run_and_report(
    prepared: &Prepared,
    run: &Run,
    extras: SummaryExtras,
) -> Result<(), Failure> {
    let (args, methods, out) = (run.args, &run.methods, run.out);
    let mut check_cost = None;
    // With a limit: the trees stop where what is predicted to follow (Algorithm 3's
    // share, the checks, the writing) still fits, but not before a fifth of it.
    let termination = match args.time_limit {
        Some(t) => {
            let cost = post_methods_reserve_s(prepared, methods, args.no_report);
            check_cost = Some(cost);
            let reserve = cost.reserve_s;
            let spent = run.started.elapsed().as_secs_f64();
            let shortening_end = (t - reserve)
                .max(spent + (TREES_SHARE_OF_TIME_LIMIT + SHORTENING_SHARE_OF_TIME_LIMIT) * t);
            let trees_end = (shortening_end - SHORTENING_SHARE_OF_TIME_LIMIT * t)
                .max(spent + TREES_SHARE_OF_TIME_LIMIT * t);
            let at = |s: f64| run.started + Duration::from_secs_f64(s);
            Termination::at(at(trees_end)).then_until(at(shortening_end))
        }
        None => Termination::never(),
    };
    let runs = with_plan_progress(args.quiet, methods, termination, |term| {
        prepared.planning.problem().run_methods(methods, term)
    });
    let limit_reached = termination.reached();
    if limit_reached {
        eprintln!(
            "time limit: the trees were stopped before their K samples, leaving the predicted time of the checks and the writing within --time-limit {} s; {:.1} s so far",
            args.time_limit.unwrap_or_default(),
            run.started.elapsed().as_secs_f64()
        );
    }
    // Under a limit, the checks that would end after it are not made: those tours are
    // not reported (a tour is reported only once checked).
    let unchecked = match (args.time_limit, check_cost) {
        (Some(t), Some(cost)) => tours_left_unchecked(&runs, &cost, t, run.started),
        _ => Vec::new(),
    };
    let reported = write_tours(prepared, &runs, &unchecked, out, run.file)?;
    let time_limit = args.time_limit.map(|seconds| (seconds, limit_reached));
    let summary = write_summary(prepared, &runs, &reported, extras, time_limit, out)?;
    write_ground_station_exports(&reported, out)?;
    print_table3(&summary, methods);
    if args.no_report {
        // No plots or page of an earlier run stay beside this run's summary.
        for f in plan_report_files() {
            let _ = std::fs::remove_file(out.join(f));
        }
    } else {
        let tours: Vec<TourInput> = reported
            .iter()
            .map(|r| TourInput {
                method: r.method,
                rows: r.rows.as_deref(),
                verdict: r.verdict,
            })
            .collect();
        plan_report::write_plan_report(out, prepared, &summary, &tours)?;
    }
    eprintln!("wrote {}", out.display());
    if reported.iter().any(|r| r.verdict == Some(true)) {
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
            message: format!(
                "no feasible tour: {} (see summary.json)",
                no_tour_reason(prepared, methods)
            ),
        })
    }
}

/// Why no method found a tour, as far as the scenario and the flags tell: a
/// start in the air too close to the terrain for the planner, the sun down at
/// the start, too few samples per tree, or too little initial energy; one
/// clause for the person reading it.
fn no_tour_reason(prepared: &Prepared, methods: &MethodSet) -> String {
    let s = &prepared.scenario;
    let start = prepared.planning.start;
    let initial = prepared.planning.initial;
    let p = initial.state;
    if !solar_uav_plan::flight::Environment::is_clear(&prepared.planning.env, p.x_m, p.y_m, p.z_m) {
        return format!(
            "the start ({:.1}, {:.1}, {:.1}) m is closer to the terrain than the {:.1} m the planner's clearance map proves (d_s = {} m plus what the UAV flies in half a sub-step and the check's search error), so no edge can leave it; start higher",
            p.x_m,
            p.y_m,
            p.z_m,
            prepared.planning.env.clearance.safety_distance_m(),
            s.mission.safety_distance_m
        );
    }
    let e0_wh = initial.energy_wh;
    let clock = |t: chrono::DateTime<chrono::FixedOffset>| t.format("%H:%M").to_string();
    if let Ok(events) = solar_uav_model::sun::sun_events(
        s.place.latitude_deg,
        s.place.longitude_deg,
        start.date_naive(),
        start.offset(),
    ) {
        let down = events.always_down
            || events.sunset.is_some_and(|set| start >= set)
            || events.sunrise.is_some_and(|rise| start < rise);
        if down {
            let when = match (events.sunrise, events.sunset) {
                (Some(rise), Some(set)) => {
                    format!(" (sunrise {}, sunset {} local)", clock(rise), clock(set))
                }
                _ => " (the sun stays down all day)".to_string(),
            };
            return format!(
                "the sun is down at the {} start{when}, so the panels give nothing and the tour must be flown on E_0 = {} Wh; start in daylight (time.start_local)",
                clock(start),
                e0_wh
            );
        }
    }
    let trees_ran = [Method::Rrt, Method::RrtStar]
        .iter()
        .any(|&m| methods.contains(m));
    if trees_ran && s.planner.k < SMALL_K {
        return format!(
            "K = {} samples per tree may be too few for the trees to reach every site; raise --k (the built-in scenario plans with 5000)",
            s.planner.k
        );
    }
    let d = s.mission.depot;
    let in_the_air = p.x_m != d.x_m || p.y_m != d.y_m || p.z_m != d.z_m;
    if in_the_air && e0_wh < s.energy.e_max_wh {
        return format!(
            "the {e0_wh} Wh in the battery at the start may be too little for the rest of the mission (E_max = {} Wh); fewer sites (--remaining) or a nearer end (--home) need less",
            s.energy.e_max_wh
        );
    }
    if let Some(w) = (0..prepared.planning.goals.len())
        .find_map(|leg| headwind_beyond_airspeed(prepared, leg).map(|w| (leg, w)))
    {
        return format!("leg {}: {}", w.0 + 1, w.1);
    }
    if let Some(field) = prepared.planning.model.wind.as_deref() {
        if trees_ran && !methods.contains(Method::Fastest) {
            return format!(
                "the wind (up to {:.1} m/s) drifts the paper's random-control trees; plan with --methods fastest, which steers against it",
                field.max_speed_m_s()
            );
        }
    }
    if e0_wh < s.energy.e_max_wh {
        return format!(
            "E_0 = {} Wh may be too little; --min-initial-energy finds the least E_0, up to E_max = {} Wh, for which a tour exists",
            e0_wh, s.energy.e_max_wh
        );
    }
    "every method's tree or route missed a neighbourhood; summary.json names the leg each reached"
        .to_string()
}

/// Below this K the no-tour message suggests raising it.
const SMALL_K: u64 = 1000;

/// The flags checked on their own, before anything is read; the methods to run.
pub(crate) fn check_flags(args: &RunArgs) -> Result<MethodSet, Failure> {
    let methods = MethodSet::parse(&args.methods)
        .map_err(|why| Failure::input(format!("--methods {:?}: allowed: {why}", args.methods)))?;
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
    Ok(methods)
}

/// Checks, before any planning, that the output folder can be written: it is
/// a folder, or can be made in the nearest existing folder above it, and that
/// folder takes a file. Nothing is left behind (a bad input leaves no empty
/// output folder); the folder itself is made when the first output is written.
pub(crate) fn check_output_folder(out: &Path) -> Result<(), Failure> {
    let shown = out.display();
    if out.exists() && !out.is_dir() {
        return Err(Failure::input(format!(
            "--out {shown}: allowed: a folder (this is a file)"
        )));
    }
    let existing = out
        .ancestors()
        .find(|a| a.as_os_str().is_empty() || a.exists())
        .map(|a| {
            if a.as_os_str().is_empty() {
                Path::new(".")
            } else {
                a
            }
        })
        .unwrap_or(Path::new("."));
    if !existing.is_dir() {
        return Err(Failure::input(format!(
            "--out {shown}: allowed: a folder ({} is a file)",
            existing.display()
        )));
    }
    let probe = existing.join(format!(".solar-uav-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| {
        Failure::input(format!(
            "--out {shown}: allowed: a folder this program can write in ({}: {e})",
            existing.display()
        ))
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// `--start` and `--tz`, parsed.
fn start_flags(args: &PlanArgs) -> Result<(Option<Start>, Option<Zone>), Failure> {
    let start = args.start.as_deref().map(Start::parse).transpose();
    let zone = args.tz.as_deref().map(Zone::parse).transpose();
    Ok((
        start.map_err(Failure::input)?,
        zone.map_err(Failure::input)?,
    ))
}

/// `--seed`, `--k` and `--reserve-wh` into the scenario (not checked).
pub(crate) fn set_overrides(s: &mut Scenario, args: &RunArgs) {
    if let Some(seed) = args.seed {
        s.planner.seed = seed;
    }
    if let Some(k) = args.k {
        s.planner.k = k;
    }
    if let Some(r) = args.reserve_wh {
        s.energy.reserve_wh = r;
    }
}

/// `--seed`, `--k` and `--reserve-wh` into the scenario, checked again.
fn apply_overrides(s: &mut Scenario, args: &RunArgs, file: &str) -> Result<(), Failure> {
    set_overrides(s, args);
    s.validate(file).map_err(|e| {
        Failure::input(format!(
            "{e} (after the command-line overrides --seed/--k/--reserve-wh/--start/--tz)"
        ))
    })?;
    Ok(())
}

/// The world and the planning problem (from `air_start` when it is given),
/// refused before allocating when the memory estimate exceeds
/// `memory_budget_mb`. Terrain files are recorded by their absolute paths,
/// taken relative to `scenario_path`'s folder, so that summary.json's scenario
/// (which `validate` rebuilds the world from) does not depend on where the
/// scenario file was.
pub(crate) fn prepare_within_budget(
    mut s: Scenario,
    scenario_path: Option<&Path>,
    memory_budget_mb: u64,
    file: &str,
    air_start: Option<&AirStart>,
) -> Result<Prepared, Failure> {
    absolutize_file_paths(&mut s, scenario_path);
    budget::check_before_loading(&s, memory_budget_mb, file)?;
    let world = build_world_resolving_within(&mut s, file, Some(memory_budget_mb))?;
    if let Some(note) = &world.terrain_note {
        eprintln!("{note}");
    }
    world.check_memory_budget(&s, memory_budget_mb, file)?;
    let planning = prepare_from(&s, &world, file, air_start)?;
    Ok(Prepared {
        scenario: s,
        world,
        planning,
    })
}

/// `--min-initial-energy`: the least E_0 for which Algorithms 2 and 3 find a
/// tour (within `--deadline-h`), set as the scenario's E_0; its figures for
/// summary.json.
fn find_min_initial_energy(
    prepared: &mut Prepared,
    deadline_h: Option<f64>,
    quiet: bool,
) -> Result<serde_json::Value, Failure> {
    let planning = &prepared.planning;
    let deadline_s = deadline_h.map_or(planning.settings.horizon_s, |h| h * 3600.0);
    let e_max_wh = prepared.scenario.energy.e_max_wh;
    // The probes grow Algorithm 2's trees (Algorithm 3 shortens them).
    let probed = MethodSet::new(&[Method::RrtStar]).expect("one method is a set");
    let found = with_plan_progress(quiet, &probed, Termination::never(), |term| {
        planning.problem().minimum_initial_energy(
            planning.settings.energy_floor_wh,
            e_max_wh,
            MIN_ENERGY_TOLERANCE_WH,
            deadline_s,
            term,
        )
    });
    let Some(m) = found else {
        let within = deadline_h
            .map(|h| format!(" within {h} h"))
            .unwrap_or_default();
        return Err(Failure {
            code: 1,
            message: format!("no tour{within} even with E_0 = E_max = {e_max_wh} Wh"),
        });
    };
    eprintln!(
        "least initial energy: E_0 = {:.2} Wh (a tour exists; none found at {:.2} Wh; {} probes of Algorithms 2 and 3 on the same samples)",
        m.energy_wh, m.infeasible_below_wh, m.probes
    );
    prepared.scenario.energy.e0_wh = m.energy_wh;
    prepared.planning.initial.energy_wh = m.energy_wh;
    Ok(serde_json::json!({
        "energy_wh": m.energy_wh,
        "infeasible_below_wh": m.infeasible_below_wh,
        "tolerance_wh": MIN_ENERGY_TOLERANCE_WH,
        "deadline_h": deadline_h,
        "probes": m.probes,
    }))
}

/// One method's result as `plan` reports it.
struct ReportedTour {
    /// The method.
    method: Method,
    /// The independent check's verdict: `Some(true)` accepted, `Some(false)`
    /// rejected (with the finding in `rejection`), `None` no tour.
    verdict: Option<bool>,
    /// The check's finding on a rejected tour.
    rejection: Option<String>,
    /// Why a tour found was not checked (`--time-limit`), so not reported.
    not_checked: Option<String>,
    /// The trajectory samples of an accepted tour.
    rows: Option<Vec<(Sample, SubstepPowers)>>,
}

/// Samples and checks every method's tour; writes `DIR/METHOD/controls.csv`
/// and `trajectory.csv` of each accepted one, and removes the tour files of
/// the others.
fn write_tours(
    prepared: &Prepared,
    runs: &[(Method, AlgorithmRun)],
    unchecked: &[Method],
    out: &Path,
    file: &str,
) -> Result<Vec<ReportedTour>, Failure> {
    let frame = prepared.scenario.local_frame(file)?;
    let terrain = &prepared.world.terrain;
    // The tours of one plan often share stretches (Algorithm 3 keeps most of the
    // tour it shortens), and a shared row is the same position to the bit: its
    // distance to the terrain, a pure function of the position, is searched once.
    let distances = std::cell::RefCell::new(std::collections::HashMap::new());
    let clearance = |st: &State| {
        let key = [st.x_m.to_bits(), st.y_m.to_bits(), st.z_m.to_bits()];
        *distances.borrow_mut().entry(key).or_insert_with(|| {
            clearance_for_report_m(terrain, st.x_m, st.y_m, st.z_m, CLEARANCE_REPORT_CAP_M)
        })
    };
    let mut reported = Vec::new();
    // A method not run leaves no tour of an earlier run behind.
    for method in Method::ALL {
        if !runs.iter().any(|(m, _)| *m == method) {
            remove_tour_files(&out.join(method.name()));
        }
    }
    // The independent checks, one per tour, side by side (each is deterministic); two
    // methods that found the same tour (Algorithms 1 and 2 often do) share its check.
    let tour_of = |i: usize| -> Option<&[Segment]> {
        match &runs[i].1.outcome {
            Outcome::Feasible(feasible) if !unchecked.contains(&runs[i].0) => {
                Some(&feasible.segments)
            }
            _ => None,
        }
    };
    // For each run, the first run with the same tour (itself if none before).
    let first_with_tour: Vec<usize> = (0..runs.len())
        .map(|i| match tour_of(i) {
            Some(t) => (0..i)
                .find(|&j| tour_of(j).is_some_and(|u| segment_bits(t) == segment_bits(u)))
                .unwrap_or(i),
            None => i,
        })
        .collect();
    let distinct: Vec<Option<_>> = (0..runs.len())
        .into_par_iter()
        .map(|i| {
            let t = tour_of(i).filter(|_| first_with_tour[i] == i)?;
            Some(prepared.sample_and_check(t))
        })
        .collect();
    let mut checks: Vec<Option<_>> = (0..runs.len())
        .map(|i| tour_of(i).and(distinct[first_with_tour[i]].clone()))
        .collect();
    for ((method, run), checked) in runs.iter().zip(checks.iter_mut()) {
        let method = *method;
        let name = method.name();
        let dir = out.join(name);
        let mut tour = ReportedTour {
            method,
            verdict: None,
            rejection: None,
            not_checked: None,
            rows: None,
        };
        match &run.outcome {
            Outcome::Feasible(feasible) if unchecked.contains(&method) => {
                let why = format!(
                    "found a tour of {:.2} h, not checked: its check would end after --time-limit",
                    feasible.completion_s() / 3600.0
                );
                eprintln!("{name}: {why}; not reported");
                tour.not_checked = Some(why);
                remove_tour_files(&dir);
            }
            Outcome::Feasible(feasible) => {
                let checked = checked.take().expect("a feasible tour was checked");
                if let Some(v) = &checked.report.violation {
                    eprintln!("{name}: the planner's tour fails the independent check ({v}); not reported");
                    tour.verdict = Some(false);
                    tour.rejection = Some(v.to_string());
                    remove_tour_files(&dir);
                } else {
                    write_atomically(&dir.join("controls.csv"), |w| {
                        write_controls_csv(w, &feasible.segments)
                    })?;
                    write_atomically(&dir.join("trajectory.csv"), |w| {
                        write_trajectory_csv(
                            w,
                            &checked.rows,
                            &clearance,
                            &frame,
                            wind_columns(prepared),
                        )
                    })?;
                    tour.verdict = Some(true);
                    tour.rows = Some(checked.rows);
                }
            }
            Outcome::Infeasible {
                failed_leg,
                best_energy_wh,
                leg_start,
                ..
            } => {
                let to = prepared
                    .planning
                    .goal_names
                    .get(*failed_leg)
                    .cloned()
                    .unwrap_or_default();
                let wind = headwind_beyond_airspeed(prepared, *failed_leg)
                    .into_iter()
                    .chain(leg_start.and_then(|(at, e)| climb_to_light_costs_more(prepared, at, e)))
                    .map(|w| format!("; {w}"))
                    .collect::<String>();
                eprintln!(
                    "{name}: no tour: leg {} (to {to:?}) never entered its neighbourhood; best residual energy reached there {best_energy_wh:.2} Wh{wind}",
                    failed_leg + 1
                );
                remove_tour_files(&dir);
            }
        }
        reported.push(tour);
    }
    Ok(reported)
}

/// Under the flat cloud layer, whether the climb from a failed leg's start
/// `at_m` [m] back to the light (the cloud top, where eq. (4) no longer
/// attenuates) costs more than the energy `energy_wh` [Wh] the leg starts
/// with: then the sentence says what the climb costs and what would help.
/// The climb is taken at the steepest pitch θ_max, the cheapest in energy
/// (eq. (8)'s climb power W V sin θ / η buys height at a fixed price, while
/// the other powers last as long as the climb), from level and at once (an
/// estimate: the pitch-up at U_max is left out), and its harvest is bounded
/// from above by the layer's attenuation at full sun and incidence:
/// `P_s,max (1 − e^{−β_c Δz}) / (β_c v_z)` over the climb.
fn climb_to_light_costs_more(
    prepared: &Prepared,
    at_m: [f64; 3],
    energy_wh: f64,
) -> Option<String> {
    let m = &prepared.planning.model;
    let phys = &m.physics;
    let layer = phys.clouds.filter(|_| m.cloud_field.is_none())?;
    let climb_m = layer.z_up_m - at_m[2];
    if climb_m.is_nan() || climb_m <= 0.0 || !energy_wh.is_finite() {
        return None;
    }
    let rate_m_s = phys.airframe.speed_m_s * phys.theta_max_rad.sin();
    let time_s = climb_m / rate_m_s;
    let consumed_w = m.motor_power_w(phys.theta_max_rad.sin_cos()) + phys.static_power_w;
    let beta = layer.beta_c_per_m;
    let harvest_j = if beta > 0.0 {
        phys.peak_solar_power_w * (1.0 - (-beta * climb_m).exp()) / (beta * rate_m_s)
    } else {
        phys.peak_solar_power_w * time_s
    };
    let net_wh = (consumed_w * time_s - harvest_j) / 3600.0;
    (net_wh > energy_wh).then(|| {
        let (against, more_energy) = if net_wh > phys.e_max_wh {
            (
                format!("more than the battery holds (E_max = {:.0} Wh)", phys.e_max_wh),
                String::new(),
            )
        } else {
            (
                format!("more than the {energy_wh:.1} Wh the leg starts with"),
                format!(", a larger energy.e0_wh (up to E_max = {:.0} Wh)", phys.e_max_wh),
            )
        };
        format!(
            "from its start at {:.0} m, under the cloud top at {:.0} m, the climb back to the light at the steepest pitch (θ_max = {:.0}°) takes {:.1} min and costs about {net_wh:.1} Wh, {against}: a higher approach to the sites (nearer {:.0} m){more_energy} or another start (solar-uav launch-window) would help",
            at_m[2],
            layer.z_up_m,
            phys.theta_max_rad.to_degrees(),
            time_s / 60.0,
            layer.z_up_m,
        )
    })
}

/// Points along a leg where [`headwind_beyond_airspeed`] looks at the wind.
const LEG_WIND_SAMPLES: usize = 64;

/// In a wind, whether leg `leg` (from the previous goal's site, or the start,
/// to its goal's site, in a straight line at altitudes between theirs, at the
/// start of the mission) meets a headwind at least the airspeed V somewhere:
/// then no heading makes headway there, and the sentence says so, with the
/// stretch where it happens.
fn headwind_beyond_airspeed(prepared: &Prepared, leg: usize) -> Option<String> {
    let p = &prepared.planning;
    let field = p.model.wind.as_deref()?;
    let speed = p.model.physics.airframe.speed_m_s;
    let to = p.goals.get(leg)?.0.site_m;
    let from = match leg {
        0 => {
            let s = p.initial.state;
            [s.x_m, s.y_m, s.z_m]
        }
        _ => p.goals[leg - 1].0.site_m,
    };
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let length = dx.hypot(dy);
    if length == 0.0 {
        return None;
    }
    let (ux, uy) = (dx / length, dy / length);
    let mut strongest = (f64::MIN, 0.0, 0.0);
    let mut stretch: Option<(f64, f64)> = None;
    for i in 0..=LEG_WIND_SAMPLES {
        let f = i as f64 / LEG_WIND_SAMPLES as f64;
        let at: [f64; 3] = std::array::from_fn(|k| from[k] + f * (to[k] - from[k]));
        let [e, n, _] = field.wind_enu_m_s(at[0], at[1], at[2], p.initial.t_s);
        let head = -(e * ux + n * uy);
        if head > strongest.0 {
            strongest = (head, at[0], at[1]);
        }
        if head >= speed {
            let s = f * length;
            stretch = Some(stretch.map_or((s, s), |(a, _)| (a, s)));
        }
    }
    let (a, b) = stretch?;
    Some(format!(
        "the headwind on the way reaches {:.1} m/s, at least the airspeed {speed:.1} m/s, from {:.1} to {:.1} km along the {:.1} km leg: no heading makes headway there",
        strongest.0,
        a / 1000.0,
        b / 1000.0,
        length / 1000.0
    ))
}

/// What summary.json says beyond the scenario, the methods and the time limit.
pub struct SummaryExtras {
    /// `plan --min-initial-energy`'s result.
    pub min_initial_energy: Option<serde_json::Value>,
    /// `replan`: where the re-planned mission came from.
    pub replan: Option<serde_json::Value>,
}

/// Writes `DIR/summary.json`: the scenario as planned, each method's figures
/// (a rejected tour with the check's finding instead), the
/// `--min-initial-energy` result, `--time-limit` [s] and whether it was
/// reached, and a re-plan's origin.
fn write_summary(
    prepared: &Prepared,
    runs: &[(Method, AlgorithmRun)],
    reported: &[ReportedTour],
    extras: SummaryExtras,
    time_limit: Option<(f64, bool)>,
    out: &Path,
) -> Result<serde_json::Value, Failure> {
    let runs_named: Vec<_> = reported
        .iter()
        .zip(runs)
        .map(|(r, (_, run))| (r.method, run, r.verdict))
        .collect();
    let mut summary = summary_json(prepared, &runs_named);
    summary["program"] = program_json(
        env!("CARGO_PKG_VERSION"),
        &std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect::<Vec<_>>(),
    );
    if let Some(m) = extras.min_initial_energy {
        summary["min_initial_energy"] = m;
    }
    if let Some(r) = extras.replan {
        summary["replan"] = r;
    }
    if let Some((seconds, reached)) = time_limit {
        summary["time_limit"] = serde_json::json!({
            "seconds": seconds,
            "reached": reached,
        });
    }
    if let Some(weather) = weather_json(prepared, reported) {
        summary["weather"] = weather;
    }
    for r in reported {
        if let Some(v) = &r.rejection {
            summary["algorithms"][r.method.name()]["rejection"] =
                serde_json::Value::String(v.clone());
        }
        if let Some(v) = &r.not_checked {
            summary["algorithms"][r.method.name()]["not_checked"] =
                serde_json::Value::String(v.clone());
        }
    }
    let text = serde_json::to_string_pretty(&summary).expect("summary serialises");
    write_atomically(&out.join("summary.json"), |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })?;
    Ok(summary)
}

/// The wind for `trajectory.csv`'s wind columns: the field and the airspeed
/// V [m/s]; `None` in still air (no columns).
fn wind_columns(prepared: &Prepared) -> Option<(&dyn solar_uav_world::weather::WindField, f64)> {
    let model = &prepared.planning.model;
    model
        .wind
        .as_deref()
        .map(|w| (w, model.physics.airframe.speed_m_s))
}

/// `summary.json`'s `weather` in a wind or under a cloud forecast (`None`
/// in still air under the flat layer, so that such a summary is unchanged): the wind and cloud models and their
/// sources, the bound on the wind's speed, and along each reported tour the
/// mean and the largest headwind and crosswind [m/s] (headwind positive
/// against the heading; crosswind as a magnitude), from its samples.
fn weather_json(prepared: &Prepared, reported: &[ReportedTour]) -> Option<serde_json::Value> {
    use solar_uav_model::wind::headwind_and_crosswind_m_s;
    let s = &prepared.scenario;
    let cloud_forecast = s.clouds.source == solar_uav_scenario::CloudSource::Grib2;
    let calm = solar_uav_world::ConstantWind {
        east_m_s: 0.0,
        north_m_s: 0.0,
    };
    let field: &dyn solar_uav_world::weather::WindField =
        match prepared.planning.model.wind.as_deref() {
            Some(w) => w,
            None if cloud_forecast => &calm,
            None => return None,
        };
    let mut tours = serde_json::Map::new();
    for r in reported {
        let Some(rows) = &r.rows else { continue };
        let (mut head_sum, mut cross_sum, mut head_max, mut cross_max) =
            (0.0, 0.0, f64::MIN, 0.0f64);
        for (sample, _) in rows {
            let st = &sample.state;
            let [e, n, _] = field.wind_enu_m_s(st.x_m, st.y_m, st.z_m, sample.t_s);
            let (head, cross) = headwind_and_crosswind_m_s(st.psi_rad, e, n);
            head_sum += head;
            cross_sum += cross.abs();
            head_max = head_max.max(head);
            cross_max = cross_max.max(cross.abs());
        }
        let count = rows.len().max(1) as f64;
        tours.insert(
            r.method.name().to_string(),
            serde_json::json!({
                "mean_headwind_m_s": head_sum / count,
                "max_headwind_m_s": if rows.is_empty() { 0.0 } else { head_max },
                "mean_crosswind_m_s": cross_sum / count,
                "max_crosswind_m_s": cross_max,
            }),
        );
    }
    let model = serde_json::to_value(s.wind.model).expect("a wind model serialises");
    let source = match s.wind.model {
        solar_uav_scenario::WindModel::Grib2 => serde_json::json!(s.wind.paths),
        _ => serde_json::json!("scenario"),
    };
    Some(serde_json::json!({
        "wind": {
            "model": model,
            "source": source,
            "max_speed_m_s": field.max_speed_m_s(),
        },
        "clouds": {
            "source": if cloud_forecast { serde_json::json!(s.clouds.paths) } else { serde_json::json!("layer") },
            "enabled": s.clouds.enabled,
        },
        "tours": tours,
    }))
}

/// The ground-station exports of every accepted tour (they read summary.json back).
/// A tour over the synthetic range gets one line on standard error with the
/// notice its exports carry (all but tour.waypoints, which has no room for it).
fn write_ground_station_exports(reported: &[ReportedTour], out: &Path) -> Result<(), Failure> {
    let mut notice = None;
    for r in reported.iter().filter(|r| r.verdict == Some(true)) {
        let dir = out.join(r.method.name());
        let tour = tour_export_from_dir(&dir).map_err(Failure::io)?;
        write_exports(&dir, &tour, &ExportFormat::ALL)?;
        notice = notice.or(tour.meta.synthetic_notice);
    }
    if let Some(n) = notice {
        eprintln!(
            "exports: {n} (said in {}/*/tour.plan, tour.kml and tour.geojson; tour.waypoints has no room for it)",
            out.display()
        );
    }
    Ok(())
}

/// The files `plan` writes into a method's folder.
const TOUR_FILES: [&str; 6] = [
    "controls.csv",
    "trajectory.csv",
    "tour.plan",
    "tour.waypoints",
    "tour.kml",
    "tour.geojson",
];

fn remove_tour_files(dir: &Path) {
    for f in TOUR_FILES {
        let _ = std::fs::remove_file(dir.join(f));
    }
}

/// Prints the paper's Table 3 for the methods run.
fn print_table3(summary: &serde_json::Value, methods: &MethodSet) {
    let mut heading = format!("{:<26}", "Table 3");
    for m in methods.methods() {
        heading.push_str(&format!("{:>15}", m.column_heading()));
    }
    outln!("{heading}");
    for (label, key, scale, dec) in TABLE3_ROWS {
        let mut line = format!("{label:<26}");
        for &m in methods.methods() {
            line.push_str(&format!("{:>15}", table3_cell(summary, m, key, scale, dec)));
        }
        outln!("{line}");
    }
    outln!(
        "{:<26}{:>15.2}  (proven, for this visiting order)",
        "Lower bound [h]",
        table3_lower_bound_h(summary, methods.methods()[0])
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checks_kept_are_the_preferred_ones_that_fit_and_the_first_always() {
        // 1e-4 s per tour second on two threads; 0.5 s of writing; 2 s left.
        let budget = CheckBudget {
            per_tour_second: 1e-4,
            writing_s: 0.5,
            left_s: 2.0,
            threads: 2,
        };
        // Checks: fastest 0.4 s, shortened 1.0 s, rrt_star 1.2 s, rrt 1.4 s.
        let tours = [
            (Method::Rrt, 14_000.0),
            (Method::RrtStar, 12_000.0),
            (Method::Shortened, 10_000.0),
            (Method::Fastest, 4_000.0),
        ];
        // fastest: 0.4 + 0.5 ≤ 2; + shortened: max(1.4 / 2, 1.0) + 0.5 = 1.5 ≤ 2;
        // + rrt_star: max(2.6 / 2, 1.2) + 0.5 = 1.8 ≤ 2; + rrt: max(4.0 / 2, 1.4) + 0.5 = 2.5 > 2.
        assert_eq!(checks_that_do_not_fit(&tours, &budget), [Method::Rrt]);
        // No time at all: the preferred tour is still checked, the others not.
        let none = CheckBudget {
            left_s: 0.0,
            ..budget
        };
        assert_eq!(
            checks_that_do_not_fit(&tours, &none),
            [Method::Shortened, Method::RrtStar, Method::Rrt]
        );
        // Without the fastest method, Algorithm 3's tour comes first.
        assert_eq!(
            checks_that_do_not_fit(&tours[..3], &none),
            [Method::RrtStar, Method::Rrt]
        );
        // Time enough: every tour checked.
        let ample = CheckBudget {
            left_s: 60.0,
            ..budget
        };
        assert!(checks_that_do_not_fit(&tours, &ample).is_empty());
    }
}
