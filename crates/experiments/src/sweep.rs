//! The sweeps of the paper's section 5: residual energy and computation time
//! against K (Figure 12), and residual energy and completion time against the
//! start time (Figure 13).
//!
//! A sweep is a list of *cases* (one plan each), run in parallel with rayon.
//! Every case is independent and deterministic (its own sample streams, see
//! `solar_uav_plan::trees::sample_stream`), and the rows are written in the
//! grid's order, so the CSVs are byte-identical whatever the thread count —
//! except the `computation_time_s` column, which is a measured wall time.
//!
//! No lost work: each case's rows are appended to `DIR/<sweep>.journal` and
//! flushed as soon as the case completes; a sweep that was stopped (Ctrl-C)
//! resumes with `--resume`, which skips the cases in the journal and writes
//! the same final CSV. The journal's first line is a fingerprint of the
//! scenario and the grid, so a journal is never resumed with other settings.
//!
//! Beyond one machine: [`shard`] runs one share of a campaign's cases
//! (`--shard I/N`) into its own CSV and journal, and [`merge`] joins the
//! shards' CSVs into the files a single run writes. [`launch_window`] plans
//! one day's start times with the recommended method and picks the best.

pub mod launch_window;
pub mod merge;
pub mod shard;

use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;
use solar_uav_plan::planner::{AlgorithmRun, Outcome, MAX_K_PER_GROWTH};
use solar_uav_plan::termination::Termination;
use solar_uav_plan::{Method, MethodSet};
use solar_uav_scenario::Scenario;
use solar_uav_setup::{prepare, prepare_sharing_maps, Planning, SharedMaps, World};

use crate::error::ExperimentError;

/// Header of `sweep_k.csv`.
pub const K_HEADER: &str = "k,seed,algorithm,status,completion_time_h,residual_energy_wh,energy_consumed_wh,energy_harvested_wh,vertices,computation_time_s";
/// Header of `sweep_k_summary.csv`.
pub const K_SUMMARY_HEADER: &str = "k,algorithm,cases,feasible,residual_energy_mean_wh,residual_energy_sd_wh,residual_energy_min_wh,residual_energy_max_wh,computation_time_mean_s,computation_time_sd_s";
/// Header of `sweep_start_time.csv`.
pub const START_HEADER: &str = "start_local,seed,algorithm,status,completion_time_h,residual_energy_wh,energy_consumed_wh,energy_harvested_wh,in_shadow_ratio,computation_time_s";
/// Header of `sweep_start_time_summary.csv`.
pub const START_SUMMARY_HEADER: &str = "start_local,algorithm,cases,feasible,residual_energy_mean_wh,residual_energy_sd_wh,completion_time_mean_h,completion_time_sd_h,completion_time_min_h,completion_time_max_h";

/// Default K values of `sweep k` (500 … 10 000).
pub const DEFAULT_K_VALUES: [u64; 7] = [500, 1000, 2000, 3000, 5000, 7500, 10_000];
/// Default seeds of `sweep k`.
pub const DEFAULT_K_SEEDS: [u64; 5] = [1, 2, 3, 4, 5];
/// Default seeds of `sweep start-time`.
pub const DEFAULT_START_SEEDS: [u64; 3] = [1, 2, 3];
/// Default first start of `sweep start-time` [minutes after local midnight] (06:00).
pub const DEFAULT_START_FROM_MIN: u32 = 6 * 60;
/// Default last start [minutes after local midnight] (20:00).
pub const DEFAULT_START_TO_MIN: u32 = 20 * 60;
/// Default step of `sweep start-time` [min].
pub const DEFAULT_START_STEP_MIN: u32 = 30;

/// A list of numbers as the flags take it: `a-b` for a run of consecutive
/// numbers, else comma-separated (the inverse of [`parse_u64_list`]).
pub fn list_text(values: &[u64]) -> String {
    let consecutive = values.len() > 2 && values.windows(2).all(|w| w[1] == w[0] + 1);
    match (consecutive, values.first(), values.last()) {
        (true, Some(a), Some(b)) => format!("{a}-{b}"),
        _ => values
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(","),
    }
}

/// The grid of `sweep k`.
#[derive(Debug, Clone, PartialEq)]
pub struct KGrid {
    /// K values, in the order of the CSV.
    pub k_values: Vec<u64>,
    /// Seeds.
    pub seeds: Vec<u64>,
}

/// The grid of `sweep start-time`.
#[derive(Debug, Clone, PartialEq)]
pub struct StartGrid {
    /// Start times [minutes after local midnight of the scenario's date].
    pub starts_min: Vec<u32>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// K for every case (`None`: the scenario's).
    pub k: Option<u64>,
    /// The methods every case runs, each a row ([`start_methods`] by default).
    pub methods: MethodSet,
}

impl StartGrid {
    /// Starts from `from_min` to `to_min` (inclusive) every `step_min` minutes,
    /// each case running `methods`.
    pub fn every(
        from_min: u32,
        to_min: u32,
        step_min: u32,
        seeds: Vec<u64>,
        k: Option<u64>,
        methods: MethodSet,
    ) -> Self {
        let starts_min = (from_min..=to_min)
            .step_by(step_min.max(1) as usize)
            .collect();
        StartGrid {
            starts_min,
            seeds,
            k,
            methods,
        }
    }

    /// Whether the grid runs other methods than [`START_METHODS`] (only then
    /// do its fingerprint and a shard's first line name them, so that the
    /// default's journals and shards are those written before `--methods`).
    pub fn methods_differ_from_default(&self) -> bool {
        self.methods != start_methods()
    }
}

/// [`START_METHODS`] as a [`MethodSet`]: the methods of `sweep start-time`
/// without `--methods`.
pub fn start_methods() -> MethodSet {
    MethodSet::new(&START_METHODS).expect("Algorithms 2 and 3 make a set")
}

/// The points of a sweep's figure, one per grid point and method (mean,
/// spread and feasibility over the seeds).
#[derive(Debug, Clone, PartialEq)]
pub enum SweepFigure {
    /// Figure 12: residual energy and computation time over K.
    K(Vec<KPoint>),
    /// Figure 13: residual energy and completion time over the start time.
    StartTime(Vec<StartPoint>),
}

/// Where and how a sweep runs.
pub struct RunOptions<'a> {
    /// Output folder.
    pub out_dir: &'a Path,
    /// Skip the cases already in the journal.
    pub resume: bool,
    /// Set (by a Ctrl-C handler) to start no new case; cases in progress finish.
    pub stop: &'a AtomicBool,
    /// Called after each completed case with (completed, total), including resumed ones.
    pub on_case_done: &'a (dyn Fn(usize, usize) + Sync),
}

/// How a sweep ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepEnd {
    /// Every case ran: the CSVs are written.
    Complete {
        /// Files written.
        files: Vec<PathBuf>,
        /// What the sweep's figure shows (none for a shard, which has no summary).
        figure: Option<SweepFigure>,
        /// Cases that ran now (the others came from the journal).
        ran: usize,
        /// All cases.
        total: usize,
    },
    /// Stopped before the end: the completed cases are in the journal.
    Stopped {
        /// Cases completed (journal).
        done: usize,
        /// All cases.
        total: usize,
        /// The journal.
        journal: PathBuf,
    },
}

/// One sweep: its name, CSV, cases and how to run one.
trait Spec: Sync {
    /// File stem: `sweep_k` or `sweep_start_time`.
    fn stem(&self) -> &'static str;
    fn header(&self) -> &'static str;
    fn fingerprint_text(&self) -> String;
    fn cases(&self) -> usize;
    /// Rows a case writes.
    fn rows_per_case(&self) -> usize;
    /// A rough relative cost of case `i`, to start the long ones first.
    fn cost(&self, i: usize) -> f64;
    fn run_case(&self, i: usize) -> Result<Vec<String>, ExperimentError>;
    /// Cases with the same key run together, as one [`Spec::run_group`]
    /// (by default every case alone).
    fn group_key(&self, i: usize) -> usize {
        i
    }
    /// The rows of each of `cases` (ascending, all of one group), in their
    /// order: by default each case run on its own.
    fn run_group(&self, cases: &[usize]) -> Result<Vec<Vec<String>>, ExperimentError> {
        cases.iter().map(|&i| self.run_case(i)).collect()
    }
    /// Called once before the first case runs (not when every case is in the journal).
    fn before_cases(&self) {}
    /// Stem of the journal's file name and first line (a shard's differs from the sweep's).
    fn file_stem(&self) -> String {
        self.stem().to_string()
    }
}

/// 64-bit FNV-1a of `text` (a stable fingerprint; not a security hash).
pub fn fnv1a64(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The journal's first line.
fn journal_header(spec: &dyn Spec) -> String {
    format!(
        "# solar-uav {} journal v1 fingerprint {:016x}",
        spec.file_stem(),
        fnv1a64(&spec.fingerprint_text())
    )
}

/// Reads the journal: completed case index → its rows. Lines that do not
/// parse as a complete case (a line cut by a kill) are dropped.
fn read_journal(
    path: &Path,
    spec: &dyn Spec,
) -> Result<BTreeMap<usize, Vec<String>>, ExperimentError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(BTreeMap::new()),
        Err(e) => return Err(ExperimentError::io(path, e)),
    };
    let mut lines = text.split('\n');
    let header = lines.next().unwrap_or_default();
    if header.trim() != journal_header(spec) {
        return Err(ExperimentError::Journal {
            path: path.display().to_string(),
            line: 1,
            message: format!(
                "{header:?} is not the journal of this sweep (the scenario, grid, seeds, K or methods differ; expected {:?}); rerun without --resume to start afresh",
                journal_header(spec)
            ),
        });
    }
    let columns = spec.header().split(',').count();
    let mut done = BTreeMap::new();
    // The last piece after the final '\n' is empty for a complete journal, or a cut line.
    let body: Vec<&str> = lines.collect();
    let complete = body.len().saturating_sub(1);
    for line in &body[..complete] {
        let mut parts = line.split('\t');
        let Some(Ok(i)) = parts.next().map(|p| p.parse::<usize>()) else {
            continue;
        };
        let rows: Vec<String> = parts.map(str::to_string).collect();
        if i < spec.cases()
            && rows.len() == spec.rows_per_case()
            && rows.iter().all(|r| r.split(',').count() == columns)
        {
            done.insert(i, rows);
        }
    }
    Ok(done)
}

/// Runs the cases of `spec` not yet done, journaling each as it completes;
/// returns all rows in case order when every case is done.
fn run_spec(
    spec: &dyn Spec,
    opts: &RunOptions,
) -> Result<(Option<Vec<String>>, usize, PathBuf), ExperimentError> {
    std::fs::create_dir_all(opts.out_dir).map_err(|e| ExperimentError::io(opts.out_dir, e))?;
    let journal_path = opts.out_dir.join(format!("{}.journal", spec.file_stem()));
    let mut done = if opts.resume {
        read_journal(&journal_path, spec)?
    } else {
        BTreeMap::new()
    };
    // Rewrite the journal with only the complete cases (drops a cut last line), atomically.
    {
        let mut text = journal_header(spec);
        text.push('\n');
        for (i, rows) in &done {
            text.push_str(&journal_line(*i, rows));
        }
        solar_uav_io::write_atomically(&journal_path, |w| w.write_all(text.as_bytes()))
            .map_err(ExperimentError::from)?;
    }
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&journal_path)
        .map_err(|e| ExperimentError::io(&journal_path, e))?;
    let journal = Mutex::new(file);
    let total = spec.cases();
    let completed = AtomicUsize::new(done.len());
    (opts.on_case_done)(done.len(), total);
    // The cases left, by group (each group's cases ascending).
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for i in (0..total).filter(|i| !done.contains_key(i)) {
        groups.entry(spec.group_key(i)).or_default().push(i);
    }
    let mut todo: Vec<Vec<usize>> = groups.into_values().collect();
    // Longest first (a better packing on few cores); ties in grid order.
    let group_cost = |g: &[usize]| g.iter().map(|&i| spec.cost(i)).fold(0.0, f64::max);
    todo.sort_by(|a, b| {
        group_cost(b)
            .total_cmp(&group_cost(a))
            .then(a[0].cmp(&b[0]))
    });
    let ran = todo.iter().map(Vec::len).sum();
    if ran > 0 && !opts.stop.load(Ordering::SeqCst) {
        spec.before_cases();
    }
    type GroupResult = Result<Vec<(usize, Vec<String>)>, ExperimentError>;
    let run_one_group = |cases: &Vec<usize>| -> GroupResult {
        let rows = spec.run_group(cases)?;
        let mut finished = Vec::with_capacity(cases.len());
        for (&i, rows) in cases.iter().zip(rows) {
            {
                let mut f = journal.lock().unwrap_or_else(|p| p.into_inner());
                f.write_all(journal_line(i, &rows).as_bytes())
                    .and_then(|_| f.flush())
                    .map_err(|e| ExperimentError::io(&journal_path, e))?;
            }
            let n = completed.fetch_add(1, Ordering::SeqCst) + 1;
            (opts.on_case_done)(n, total);
            finished.push((i, rows));
        }
        Ok(finished)
    };
    // Each thread that comes free takes the next group in that order (a parallel iterator
    // over the list would deal it out in halves, the long groups all to one thread).
    let mut results: Vec<(usize, GroupResult)> = todo
        .iter()
        .enumerate()
        .par_bridge()
        .map(|(order, cases)| {
            if opts.stop.load(Ordering::SeqCst) {
                return (order, Ok(Vec::new()));
            }
            (order, run_one_group(cases))
        })
        .collect();
    // In the list's order, so that the first error reported is the same on every run.
    results.sort_by_key(|(order, _)| *order);
    for (_, r) in results {
        for (i, rows) in r? {
            done.insert(i, rows);
        }
    }
    if done.len() < total {
        return Ok((None, ran, journal_path));
    }
    let rows = done.into_values().flatten().collect();
    Ok((Some(rows), ran, journal_path))
}

fn journal_line(i: usize, rows: &[String]) -> String {
    let mut s = i.to_string();
    for r in rows {
        s.push('\t');
        s.push_str(r);
    }
    s.push('\n');
    s
}

/// Writes `header` and `rows` to `path` atomically.
fn write_csv(path: &Path, header: &str, rows: &[String]) -> Result<(), ExperimentError> {
    solar_uav_io::write_atomically(path, |w| {
        writeln!(w, "{header}")?;
        for r in rows {
            writeln!(w, "{r}")?;
        }
        Ok(())
    })
    .map_err(ExperimentError::from)
}

/// What one algorithm run gave, checked by the independent validator.
#[derive(Debug, Clone, Copy)]
struct CaseFigures {
    status: &'static str,
    completion_h: f64,
    residual_wh: f64,
    consumed_wh: f64,
    harvested_wh: f64,
    shadow_ratio: f64,
}

/// Status of a feasible tour that the independent validator accepted.
pub const STATUS_FEASIBLE: &str = "feasible";
/// Status of a case where the planner found no tour.
pub const STATUS_NO_TOUR: &str = "no-tour";
/// Status of a planner's tour that the independent validator rejected.
pub const STATUS_REJECTED: &str = "rejected";

fn figures(
    planning: &Planning,
    scenario: &Scenario,
    world: &World,
    outcome: &Outcome,
) -> CaseFigures {
    let none = |status| CaseFigures {
        status,
        completion_h: f64::NAN,
        residual_wh: f64::NAN,
        consumed_wh: f64::NAN,
        harvested_wh: f64::NAN,
        shadow_ratio: f64::NAN,
    };
    let Outcome::Feasible(tour) = outcome else {
        return none(STATUS_NO_TOUR);
    };
    if !planning
        .sample_and_check(scenario, world, &tour.segments)
        .is_valid()
    {
        return none(STATUS_REJECTED);
    }
    let tot = tour.totals();
    let flight_s = tour.completion_s();
    CaseFigures {
        status: STATUS_FEASIBLE,
        completion_h: flight_s / 3600.0,
        residual_wh: tour.residual_energy_wh(),
        consumed_wh: tot.consumed_wh,
        harvested_wh: tot.harvested_wh,
        shadow_ratio: if flight_s > 0.0 {
            tot.shadow_s / flight_s
        } else {
            0.0
        },
    }
}

/// A number for a CSV cell: fixed decimals, empty when not a number.
fn cell(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        String::new()
    }
}

struct KSpec<'a> {
    scenario: &'a Scenario,
    world: &'a World,
    planning: &'a Planning,
    grid: &'a KGrid,
    /// The figures of every tour checked so far, by its segments' bits: the check is a
    /// function of the tour alone, and the cases of a sweep over K often find the same
    /// tour (a larger K that adds nothing, or Algorithms 1 and 2 alike).
    checked: Mutex<HashMap<Vec<[u64; 3]>, CaseFigures>>,
    /// The grid's K values, ascending, each once.
    distinct_k: Vec<u64>,
}

/// The methods of `sweep k` (Figure 12), in the order of its rows.
pub const K_METHODS: [Method; 2] = [Method::Rrt, Method::RrtStar];
/// The default methods of `sweep start-time` (Figure 13), in the order of
/// its rows: Algorithms 2 and 3 (`--methods` runs others, see [`StartGrid::methods`]).
pub const START_METHODS: [Method; 2] = [Method::RrtStar, Method::Shortened];

impl<'a> KSpec<'a> {
    fn new(
        scenario: &'a Scenario,
        world: &'a World,
        planning: &'a Planning,
        grid: &'a KGrid,
    ) -> Self {
        let mut distinct_k = grid.k_values.clone();
        distinct_k.sort_unstable();
        distinct_k.dedup();
        KSpec {
            scenario,
            world,
            planning,
            grid,
            checked: Mutex::new(HashMap::new()),
            distinct_k,
        }
    }

    /// The figures of `outcome`, checked once per tour.
    fn figures_once(&self, outcome: &Outcome) -> CaseFigures {
        let Outcome::Feasible(tour) = outcome else {
            return figures(self.planning, self.scenario, self.world, outcome);
        };
        let bits = solar_uav_plan::tour::segment_bits(&tour.segments);
        let known = self
            .checked
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&bits)
            .copied();
        known.unwrap_or_else(|| {
            // Two threads may check one tour at once; both find the same figures.
            let f = figures(self.planning, self.scenario, self.world, outcome);
            self.checked
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .insert(bits, f);
            f
        })
    }

    /// Case `i` → (K, seed, algorithm): K slowest, then seed, then algorithm.
    fn case(&self, i: usize) -> (u64, u64, Method) {
        let per_k = self.grid.seeds.len() * 2;
        let k = self.grid.k_values[i / per_k];
        let seed = self.grid.seeds[(i % per_k) / 2];
        (k, seed, K_METHODS[i % 2])
    }

    /// The CSV row of case `i` from its run.
    fn row(&self, i: usize, run: &AlgorithmRun, f: &CaseFigures) -> String {
        let (k, seed, method) = self.case(i);
        format!(
            "{k},{seed},{},{},{},{},{},{},{},{:.3}",
            method.name(),
            f.status,
            cell(f.completion_h, 6),
            cell(f.residual_wh, 6),
            cell(f.consumed_wh, 6),
            cell(f.harvested_wh, 6),
            run.vertices,
            run.planning_time_s
        )
    }
}

impl Spec for KSpec<'_> {
    fn stem(&self) -> &'static str {
        "sweep_k"
    }
    fn header(&self) -> &'static str {
        K_HEADER
    }
    fn fingerprint_text(&self) -> String {
        format!(
            "k\n{}\n{:?}\n{:?}",
            self.scenario.to_plain_toml_string(),
            self.grid.k_values,
            self.grid.seeds
        )
    }
    fn cases(&self) -> usize {
        self.grid.k_values.len() * self.grid.seeds.len() * 2
    }
    fn rows_per_case(&self) -> usize {
        1
    }
    fn cost(&self, i: usize) -> f64 {
        let (k, _, m) = self.case(i);
        k as f64 * if m == Method::RrtStar { 1.5 } else { 1.0 }
    }
    /// Every terrain-shadow map of the horizon is built once, in parallel, before the
    /// cases, so that the measured computation times are those of the trees alone and
    /// comparable between cases (otherwise the first case to reach a time slice pays for
    /// its map).
    fn before_cases(&self) {
        let shadow = &self.planning.env.shadow;
        (0..shadow.slice_count()).into_par_iter().for_each(|i| {
            shadow.map_for_slice(i);
        });
    }
    fn run_case(&self, i: usize) -> Result<Vec<String>, ExperimentError> {
        let mut rows = self.run_group(&[i])?;
        Ok(rows.pop().unwrap_or_default())
    }
    /// The cases of one seed and algorithm share their trees: a tree of K
    /// samples is the first K samples of a larger K's
    /// ([`solar_uav_plan::planner::MissionProblem::run_trees_at_each_k`]),
    /// up to `MAX_K_PER_GROWTH` K a group (the smallest K together, then the
    /// next ones), so that a long list of K is journaled group by group.
    fn group_key(&self, i: usize) -> usize {
        let per_k = self.grid.seeds.len() * 2;
        let rank = self.distinct_k.partition_point(|&k| k < self.case(i).0);
        (rank / MAX_K_PER_GROWTH) * per_k + i % per_k
    }
    fn run_group(&self, cases: &[usize]) -> Result<Vec<Vec<String>>, ExperimentError> {
        let Some(&first) = cases.first() else {
            return Ok(Vec::new());
        };
        let (_, seed, method) = self.case(first);
        let mut problem = self.planning.problem();
        problem.settings.seed = seed;
        let ks: Vec<u64> = cases.iter().map(|&i| self.case(i).0).collect();
        let trees = method.trees().expect("the K sweep's methods grow trees");
        let runs = problem.run_trees_at_each_k(trees, &ks);
        // The tours are checked in parallel (a thread that has no group left takes some).
        Ok(cases
            .par_iter()
            .zip(&runs)
            .map(|(&i, run)| vec![self.row(i, run, &self.figures_once(&run.outcome))])
            .collect())
    }
}

/// The scenario with its start moved to `minutes` after local midnight of its date.
pub fn with_start(s: &Scenario, minutes: u32) -> Scenario {
    let mut c = s.clone();
    let date = s
        .time
        .start_local
        .get(..10)
        .unwrap_or("2021-01-01")
        .to_string();
    c.time.start_local = format!("{date}T{}:00", hhmm(minutes));
    c
}

/// `HH:MM` of `minutes` after midnight.
pub fn hhmm(minutes: u32) -> String {
    format!("{:02}:{:02}", minutes / 60, minutes % 60)
}

struct StartSpec<'a> {
    scenario: &'a Scenario,
    world: &'a World,
    file: &'a str,
    grid: &'a StartGrid,
    /// The planner's maps shared by the cases: the clearance map, and each
    /// shadow map of a sun direction several cases see, built once.
    maps: SharedMaps,
}

impl StartSpec<'_> {
    fn case(&self, i: usize) -> (u32, u64) {
        let n = self.grid.seeds.len();
        (self.grid.starts_min[i / n], self.grid.seeds[i % n])
    }
}

impl Spec for StartSpec<'_> {
    fn stem(&self) -> &'static str {
        "sweep_start_time"
    }
    fn header(&self) -> &'static str {
        START_HEADER
    }
    fn fingerprint_text(&self) -> String {
        let mut text = format!(
            "start-time\n{}\n{:?}\n{:?}\n{:?}",
            self.scenario.to_plain_toml_string(),
            self.grid.starts_min,
            self.grid.seeds,
            self.grid.k
        );
        // Only other methods than the default's: the default's fingerprint is
        // the one of the journals written before `--methods`.
        if self.grid.methods_differ_from_default() {
            text.push_str(&format!("\nmethods {}", self.grid.methods.names()));
        }
        text
    }
    fn cases(&self) -> usize {
        self.grid.starts_min.len() * self.grid.seeds.len()
    }
    fn rows_per_case(&self) -> usize {
        self.grid.methods.methods().len()
    }
    fn cost(&self, i: usize) -> f64 {
        // Toward dawn and dusk the legs that find no tour grow all of their samples at
        // a low sun: the built-in's longest cases start at 07:00–08:00 and 19:00, several
        // times as long as those at 09:00–14:00, though the seed matters more than the
        // start and the first and last half hours of light are short. With dozens of
        // cases on a few threads the order changes the sweep's time little.
        let (m, _) = self.case(i);
        1.0 + (f64::from(m) - 720.0).abs()
    }
    fn run_case(&self, i: usize) -> Result<Vec<String>, ExperimentError> {
        let (minutes, seed) = self.case(i);
        let mut s = with_start(self.scenario, minutes);
        s.planner.seed = seed;
        if let Some(k) = self.grid.k {
            s.planner.k = k;
        }
        let planning = prepare_sharing_maps(&s, self.world, self.file, &self.maps)?;
        let problem = planning.problem();
        let runs = problem.run_methods(&self.grid.methods, &Termination::never());
        let start = hhmm(minutes);
        let mut rows = Vec::new();
        for (method, run) in &runs {
            let name = method.name();
            let f = figures(&planning, &s, self.world, &run.outcome);
            rows.push(format!(
                "{start},{seed},{name},{},{},{},{},{},{},{:.3}",
                f.status,
                cell(f.completion_h, 6),
                cell(f.residual_wh, 6),
                cell(f.consumed_wh, 6),
                cell(f.harvested_wh, 6),
                cell(f.shadow_ratio, 6),
                run.planning_time_s
            ));
        }
        Ok(rows)
    }
}

/// The checks of a K grid before anything runs (shared by the whole sweep and
/// each of its shards): at least one K and one seed.
pub(crate) fn check_k_grid(grid: &KGrid) -> Result<(), ExperimentError> {
    check_grid(grid.k_values.is_empty(), "--k", "at least one K")?;
    check_grid(grid.seeds.is_empty(), "--seeds", "at least one seed")
}

/// `sweep k`: Algorithms 1 and 2 for every K and seed of `grid`, on the same
/// samples (a larger K extends the same sample streams). Writes
/// `sweep_k.csv`, `sweep_k_summary.csv` and Figure 12 (`fig12_k.{png,svg}`).
pub fn run_k_sweep(
    scenario: &Scenario,
    world: &World,
    file: &str,
    grid: &KGrid,
    opts: &RunOptions,
) -> Result<SweepEnd, ExperimentError> {
    check_k_grid(grid)?;
    let planning = prepare(scenario, world, file)?;
    let spec = KSpec::new(scenario, world, &planning, grid);
    let (rows, ran, journal) = run_spec(&spec, opts)?;
    let total = spec.cases();
    let Some(rows) = rows else {
        return Ok(stopped(&journal, opts, &spec, total));
    };
    let csv = opts.out_dir.join("sweep_k.csv");
    write_csv(&csv, K_HEADER, &rows)?;
    let records = parse_k_rows(&rows);
    let summary = k_summary(&records, grid);
    let summary_path = opts.out_dir.join("sweep_k_summary.csv");
    write_csv(&summary_path, K_SUMMARY_HEADER, &summary.rows)?;
    Ok(SweepEnd::Complete {
        files: vec![csv, summary_path],
        figure: Some(SweepFigure::K(summary.points)),
        ran,
        total,
    })
}

/// The checks of a start-time grid before any case runs (the same for the
/// whole sweep and for each of its shards, so that every shard of a campaign
/// refuses the same bad grid): at least one start and one seed, and every
/// start (with the grid's K) a valid scenario.
pub(crate) fn check_start_grid(
    scenario: &Scenario,
    file: &str,
    grid: &StartGrid,
) -> Result<(), ExperimentError> {
    check_grid(
        grid.starts_min.is_empty(),
        "--from/--to",
        "at least one start time",
    )?;
    check_grid(grid.seeds.is_empty(), "--seeds", "at least one seed")?;
    for &m in &grid.starts_min {
        let mut s = with_start(scenario, m);
        if let Some(k) = grid.k {
            s.planner.k = k;
        }
        s.validate(file)?;
    }
    Ok(())
}

/// `sweep start-time`: the grid's methods (by default Algorithms 2 and 3)
/// for every start and seed of `grid`, a row each. Writes
/// `sweep_start_time.csv`, `sweep_start_time_summary.csv` and Figure 13
/// (`fig13_start_time.{png,svg}`).
pub fn run_start_time_sweep(
    scenario: &Scenario,
    world: &World,
    file: &str,
    grid: &StartGrid,
    opts: &RunOptions,
) -> Result<SweepEnd, ExperimentError> {
    check_start_grid(scenario, file, grid)?;
    let spec = StartSpec {
        scenario,
        world,
        file,
        grid,
        maps: SharedMaps::default(),
    };
    let (rows, ran, journal) = run_spec(&spec, opts)?;
    let total = spec.cases();
    let Some(rows) = rows else {
        return Ok(stopped(&journal, opts, &spec, total));
    };
    let csv = opts.out_dir.join("sweep_start_time.csv");
    write_csv(&csv, START_HEADER, &rows)?;
    let records = parse_start_rows(&rows);
    let summary = start_summary(&records, grid);
    let summary_path = opts.out_dir.join("sweep_start_time_summary.csv");
    write_csv(&summary_path, START_SUMMARY_HEADER, &summary.rows)?;
    Ok(SweepEnd::Complete {
        files: vec![csv, summary_path],
        figure: Some(SweepFigure::StartTime(summary.points)),
        ran,
        total,
    })
}

fn stopped(journal: &Path, opts: &RunOptions, spec: &dyn Spec, total: usize) -> SweepEnd {
    let done = read_journal(journal, spec).map(|d| d.len()).unwrap_or(0);
    let _ = opts;
    SweepEnd::Stopped {
        done,
        total,
        journal: journal.to_path_buf(),
    }
}

fn check_grid(empty: bool, flag: &str, allowed: &str) -> Result<(), ExperimentError> {
    if empty {
        Err(ExperimentError::Grid(format!(
            "{flag}: empty; allowed: {allowed}"
        )))
    } else {
        Ok(())
    }
}

/// One parsed row of `sweep_k.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct KRecord {
    /// K.
    pub k: u64,
    /// Seed.
    pub seed: u64,
    /// `rrt` or `rrt_star`.
    pub algorithm: String,
    /// Status (`feasible`, `no-tour`, `rejected`).
    pub status: String,
    /// Residual energy [Wh] (NaN without a tour).
    pub residual_energy_wh: f64,
    /// Completion time [h] (NaN without a tour).
    pub completion_time_h: f64,
    /// Measured computation time [s].
    pub computation_time_s: f64,
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or(f64::NAN)
}

/// Parses the rows of `sweep_k.csv` (without header); malformed rows are skipped.
pub fn parse_k_rows(rows: &[String]) -> Vec<KRecord> {
    rows.iter()
        .filter_map(|r| {
            let f: Vec<&str> = r.split(',').collect();
            (f.len() == 10).then(|| KRecord {
                k: f[0].parse().unwrap_or(0),
                seed: f[1].parse().unwrap_or(0),
                algorithm: f[2].to_string(),
                status: f[3].to_string(),
                completion_time_h: num(f[4]),
                residual_energy_wh: num(f[5]),
                computation_time_s: num(f[9]),
            })
        })
        .collect()
}

/// One parsed row of `sweep_start_time.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct StartRecord {
    /// `HH:MM`.
    pub start_local: String,
    /// Seed.
    pub seed: u64,
    /// The method's name (`rrt_star`, `shortened`, `fastest`, …).
    pub algorithm: String,
    /// Status.
    pub status: String,
    /// Completion time [h] (NaN without a tour).
    pub completion_time_h: f64,
    /// Residual energy [Wh] (NaN without a tour).
    pub residual_energy_wh: f64,
}

/// Parses the rows of `sweep_start_time.csv` (without header).
pub fn parse_start_rows(rows: &[String]) -> Vec<StartRecord> {
    rows.iter()
        .filter_map(|r| {
            let f: Vec<&str> = r.split(',').collect();
            (f.len() == 10).then(|| StartRecord {
                start_local: f[0].to_string(),
                seed: f[1].parse().unwrap_or(0),
                algorithm: f[2].to_string(),
                status: f[3].to_string(),
                completion_time_h: num(f[4]),
                residual_energy_wh: num(f[5]),
            })
        })
        .collect()
}

/// Mean, sample standard deviation (NaN below two values), min and max.
pub fn stats(v: &[f64]) -> (f64, f64, f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        f64::NAN
    };
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, sd, min, max)
}

/// A point of Figure 12: one K and algorithm over the seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct KPoint {
    /// K.
    pub k: u64,
    /// One of [`K_METHODS`].
    pub method: Method,
    /// Cases and feasible cases.
    pub cases: usize,
    /// Feasible (validated) cases.
    pub feasible: usize,
    /// Residual energy over feasible cases: mean, sd, min, max [Wh].
    pub residual: (f64, f64, f64, f64),
    /// Computation time over all cases: mean, sd, min, max [s].
    pub time: (f64, f64, f64, f64),
}

/// The summary rows and points of `sweep k`.
pub struct KSummary {
    /// Rows of `sweep_k_summary.csv`.
    pub rows: Vec<String>,
    /// Points for Figure 12.
    pub points: Vec<KPoint>,
}

/// Mean and spread over the seeds for each K and algorithm.
pub fn k_summary(records: &[KRecord], grid: &KGrid) -> KSummary {
    let mut rows = Vec::new();
    let mut points = Vec::new();
    for &k in &grid.k_values {
        for method in K_METHODS {
            let name = method.name();
            let these: Vec<&KRecord> = records
                .iter()
                .filter(|r| r.k == k && r.algorithm == name)
                .collect();
            let res: Vec<f64> = these
                .iter()
                .filter(|r| r.status == STATUS_FEASIBLE)
                .map(|r| r.residual_energy_wh)
                .collect();
            let times: Vec<f64> = these.iter().map(|r| r.computation_time_s).collect();
            let p = KPoint {
                k,
                method,
                cases: these.len(),
                feasible: res.len(),
                residual: stats(&res),
                time: stats(&times),
            };
            rows.push(format!(
                "{k},{name},{},{},{},{},{},{},{},{}",
                p.cases,
                p.feasible,
                cell(p.residual.0, 6),
                cell(p.residual.1, 6),
                cell(p.residual.2, 6),
                cell(p.residual.3, 6),
                cell(p.time.0, 3),
                cell(p.time.1, 3)
            ));
            points.push(p);
        }
    }
    KSummary { rows, points }
}

/// A point of Figure 13: one start time and algorithm over the seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct StartPoint {
    /// Start [minutes after local midnight].
    pub start_min: u32,
    /// One of the grid's methods ([`StartGrid::methods`]).
    pub method: Method,
    /// Cases.
    pub cases: usize,
    /// Feasible (validated) cases.
    pub feasible: usize,
    /// Residual energy over feasible cases: mean, sd, min, max [Wh].
    pub residual: (f64, f64, f64, f64),
    /// Completion time over feasible cases: mean, sd, min, max [h].
    pub completion: (f64, f64, f64, f64),
}

/// The summary rows and points of `sweep start-time`.
pub struct StartSummary {
    /// Rows of `sweep_start_time_summary.csv`.
    pub rows: Vec<String>,
    /// Points for Figure 13.
    pub points: Vec<StartPoint>,
}

/// Mean and spread over the seeds for each start time and method of the grid.
pub fn start_summary(records: &[StartRecord], grid: &StartGrid) -> StartSummary {
    let mut rows = Vec::new();
    let mut points = Vec::new();
    for &m in &grid.starts_min {
        let start = hhmm(m);
        for &method in grid.methods.methods() {
            let name = method.name();
            let these: Vec<&StartRecord> = records
                .iter()
                .filter(|r| r.start_local == start && r.algorithm == name)
                .collect();
            let ok: Vec<&&StartRecord> = these
                .iter()
                .filter(|r| r.status == STATUS_FEASIBLE)
                .collect();
            let res: Vec<f64> = ok.iter().map(|r| r.residual_energy_wh).collect();
            let ct: Vec<f64> = ok.iter().map(|r| r.completion_time_h).collect();
            let p = StartPoint {
                start_min: m,
                method,
                cases: these.len(),
                feasible: ok.len(),
                residual: stats(&res),
                completion: stats(&ct),
            };
            rows.push(format!(
                "{start},{name},{},{},{},{},{},{},{},{}",
                p.cases,
                p.feasible,
                cell(p.residual.0, 6),
                cell(p.residual.1, 6),
                cell(p.completion.0, 6),
                cell(p.completion.1, 6),
                cell(p.completion.2, 6),
                cell(p.completion.3, 6)
            ));
            points.push(p);
        }
    }
    StartSummary { rows, points }
}

/// Parses `HH:MM` (00:00 … 23:59) into minutes after midnight.
pub fn parse_hhmm(text: &str) -> Option<u32> {
    let (h, m) = text.trim().split_once(':')?;
    let (h, m): (u32, u32) = (h.parse().ok()?, m.parse().ok()?);
    (h < 24 && m < 60 && text.trim().len() == 5).then_some(h * 60 + m)
}

/// Parses a list of non-negative integers: `1,2,7`, a range `1-5`, or both
/// (`1-3,8`). Returns `None` on anything else or an empty list; duplicates
/// are refused.
pub fn parse_u64_list(text: &str) -> Option<Vec<u64>> {
    let mut out = Vec::new();
    for part in text.split(',') {
        let part = part.trim();
        if let Some((a, b)) = part.split_once('-') {
            let (a, b): (u64, u64) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
            if b < a || b - a > 100_000 {
                return None;
            }
            out.extend(a..=b);
        } else {
            out.push(part.parse().ok()?);
        }
    }
    let mut sorted = out.clone();
    sorted.sort_unstable();
    sorted.dedup();
    (!out.is_empty() && sorted.len() == out.len()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_times_parse_and_refuse() {
        assert_eq!(parse_u64_list("1-3,8"), Some(vec![1, 2, 3, 8]));
        assert_eq!(parse_u64_list("500,1000"), Some(vec![500, 1000]));
        assert_eq!(parse_u64_list(""), None);
        assert_eq!(parse_u64_list("3-1"), None);
        assert_eq!(parse_u64_list("1,1"), None);
        assert_eq!(parse_u64_list("x"), None);
        assert_eq!(parse_hhmm("06:00"), Some(360));
        assert_eq!(parse_hhmm("20:30"), Some(1230));
        assert_eq!(parse_hhmm("24:00"), None);
        assert_eq!(parse_hhmm("6:00"), None);
        // 06:00 to 20:00 every 30 min: (20 − 6) · 2 + 1 = 29 starts.
        let g = StartGrid::every(360, 1200, 30, vec![1], None, start_methods());
        assert_eq!(g.starts_min.len(), 29);
        assert_eq!(g.starts_min.last(), Some(&1200));
    }

    #[test]
    fn stats_by_hand() {
        // 1, 2, 3: mean 2, sample variance (1 + 0 + 1) / 2 = 1.
        let (m, sd, lo, hi) = stats(&[1.0, 2.0, 3.0]);
        assert_eq!((m, sd, lo, hi), (2.0, 1.0, 1.0, 3.0));
        assert!(stats(&[4.0]).1.is_nan());
    }

    #[test]
    fn start_moves_only_the_clock() {
        let s = Scenario::paper();
        let t = with_start(&s, 6 * 60 + 30);
        assert_eq!(t.time.start_local, "2021-01-01T06:30:00");
        assert_eq!(t.planner, s.planner);
    }
}
