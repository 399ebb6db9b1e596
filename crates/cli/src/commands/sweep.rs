//! `solar-uav sweep k` and `solar-uav sweep start-time`: argument parsing,
//! the progress bar, Ctrl-C, and the wiring of `solar_uav_report::sweep`.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use solar_uav_experiments::sweep::shard::{run_k_shard, run_start_time_shard, Shard};
use solar_uav_experiments::sweep::{
    hhmm, list_text, parse_hhmm, parse_u64_list, run_k_sweep, run_start_time_sweep, start_methods,
    KGrid, RunOptions, StartGrid, SweepEnd, DEFAULT_K_SEEDS, DEFAULT_K_VALUES,
    DEFAULT_START_FROM_MIN, DEFAULT_START_SEEDS, DEFAULT_START_STEP_MIN, DEFAULT_START_TO_MIN,
};
use solar_uav_plan::MethodSet;
use solar_uav_report::plots::sweep_figure;
use solar_uav_scenario::{apply_date_and_zone, parse_date, Zone};

use crate::campaign::{install_ctrl_c, resume_command, run_with_progress, set_threads};
use crate::input::load_scenario;
use crate::Failure;

/// Arguments of `solar-uav sweep`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  solar-uav sweep k --k 500,1000,2000 --seeds 1-3 --out sweep-k
  solar-uav sweep start-time my.toml --from 08:00 --to 18:00 --step-min 60 --methods fastest
  solar-uav sweep k --shard 2/4 --out shards      one of four shares, for a batch scheduler

Exit status: 0 complete; 2 on bad input; 130 stopped by Ctrl-C (the completed cases are kept:
rerun with --resume).")]
pub struct SweepArgs {
    #[command(subcommand)]
    sweep: SweepKind,
}

#[derive(Subcommand, Debug)]
enum SweepKind {
    /// Residual energy and computation time of Algorithms 1 and 2 against K (Figure 12).
    K(KArgs),
    /// Residual energy and completion time of Algorithms 2 and 3 (or --methods) against the start
    /// time (Figure 13).
    #[command(name = "start-time")]
    StartTime(StartArgs),
}

/// Flags both sweeps share.
#[derive(Args, Debug)]
struct Common {
    /// Scenario file (default: the built-in paper scenario).
    scenario: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// No progress bar and no summary on standard error (errors are still printed).
    #[arg(long)]
    quiet: bool,
    /// Skip the cases already completed in DIR's journal (after an interruption).
    #[arg(long)]
    resume: bool,
    /// Worker threads, for the cases and for building the terrain and its maps (default:
    /// RAYON_NUM_THREADS, else every core).
    #[arg(long, value_parser = crate::value_parsers::count)]
    threads: Option<usize>,
    /// Run only shard I of N of the campaign (1-based: 1/4 … 4/4), e.g.
    /// --shard $SLURM_ARRAY_TASK_ID/4 in a Slurm array job with --array=1-4, or
    /// GNU parallel's {}/4 with ::: 1 2 3 4. Cases are dealt to the shards back and
    /// forth in the order of the CSV. Writes DIR/<sweep>.shard-I-of-N.csv and its own
    /// journal (--resume works per shard), no summary and no plot; `solar-uav merge`
    /// joins the shards into the files the unsharded sweep writes.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
}

#[derive(Args, Debug)]
#[command(
    after_help = "Each case plans the scenario with Algorithms 1 and 2 at one K and one seed; the summary gives
the mean and spread over the seeds, the figure the residual energy and the planning time.

Examples:
  solar-uav sweep k                                    the default K and seeds (see --k, --seeds), built-in scenario
  solar-uav sweep k my.toml --k 500,1000,2000 --seeds 1-3 --out sweep-k --threads 2

Exit status: 0 complete; 2 on bad input; 130 stopped by Ctrl-C (the completed cases are kept:
rerun with --resume)."
)]
struct KArgs {
    #[command(flatten)]
    common: Common,
    /// K values: a list such as 500,1000,2000 (ranges a-b count by one).
    #[arg(long, default_value_t = list_text(&DEFAULT_K_VALUES))]
    k: String,
    /// Seeds: a list or range, e.g. 1-5 or 1,4,9.
    #[arg(long, default_value_t = list_text(&DEFAULT_K_SEEDS))]
    seeds: String,
}

#[derive(Args, Debug)]
#[command(
    after_help = "Each case plans the scenario at one start time and one seed with the methods of --methods.

Examples:
  solar-uav sweep start-time                           06:00 to 20:00 every 30 min, seeds 1-3
  solar-uav sweep start-time my.toml --from 08:00 --to 18:00 --step-min 60 --methods fastest
  solar-uav sweep start-time my.toml --date 2021-07-01 --tz Australia/Sydney --out winter

Exit status: 0 complete; 2 on bad input; 130 stopped by Ctrl-C (the completed cases are kept:
rerun with --resume)."
)]
struct StartArgs {
    #[command(flatten)]
    common: Common,
    /// First start time, local HH:MM.
    #[arg(long, default_value_t = hhmm(DEFAULT_START_FROM_MIN))]
    from: String,
    /// Last start time, local HH:MM (included when on the step).
    #[arg(long, default_value_t = hhmm(DEFAULT_START_TO_MIN))]
    to: String,
    /// Step between start times [min].
    #[arg(long = "step-min", default_value_t = DEFAULT_START_STEP_MIN)]
    step_min: u32,
    /// The day of the starts, YYYY-MM-DD (default: the date of the scenario's time.start_local).
    #[arg(long, value_name = "DATE")]
    date: Option<String>,
    /// Time zone of --from/--to: an IANA name (Australia/Sydney; its offset on that day) or an
    /// offset (+11:00), overriding place.utc_offset_h.
    #[arg(long, value_name = "ZONE")]
    tz: Option<String>,
    /// Seeds: a list or range, e.g. 1 or 1-3.
    #[arg(long, default_value_t = list_text(&DEFAULT_START_SEEDS))]
    seeds: String,
    /// Samples per tree K for every case (default: the scenario's planner.k).
    #[arg(long, value_parser = crate::value_parsers::samples_per_tree)]
    k: Option<u64>,
    /// The methods each case runs, a row each, comma-separated: rrt (Algorithm 1), rrt_star
    /// (Algorithm 2), shortened (Algorithm 3, which needs rrt_star), fastest (time-optimal).
    #[arg(long, value_name = "LIST", default_value_t = start_methods().names())]
    methods: String,
}

fn parse_list(flag: &str, text: &str) -> Result<Vec<u64>, Failure> {
    parse_u64_list(text).ok_or_else(|| {
        Failure::input(format!(
            "{flag} {text:?}: allowed: a list of distinct whole numbers such as 1,2,3 or a range such as 1-5"
        ))
    })
}

/// A prepared sweep, run with the options.
type RunSweep = dyn Fn(&RunOptions) -> Result<SweepEnd, Failure>;

/// `solar-uav sweep …`.
pub fn sweep(args: SweepArgs) -> Result<(), Failure> {
    let (common, stem) = match &args.sweep {
        SweepKind::K(a) => (&a.common, "sweep_k"),
        SweepKind::StartTime(a) => (&a.common, "sweep_start_time"),
    };
    let shard = common
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(Failure::input)?;
    // Before the world is built: its builders use as many threads as the pool has.
    set_threads(common.threads)?;
    let run: Box<RunSweep> = match &args.sweep {
        SweepKind::K(a) => k_sweep(a, shard)?,
        SweepKind::StartTime(a) => start_time_sweep(a, shard)?,
    };
    let stem = shard.map_or(stem.to_string(), |sh| sh.file_stem(stem));
    install_ctrl_c(common.out.join(format!("{stem}.journal")));
    let end = run_with_progress(&common.out, common.resume, common.quiet, |o| run(o));
    report_end(end?, common, shard)
}

/// `--k` as a list of K values, each in range.
fn parse_k_values(text: &str) -> Result<Vec<u64>, Failure> {
    let k_values = parse_list("--k", text)?;
    if let Some(&bad) = k_values.iter().find(|&&k| !(1..=MAX_K).contains(&k)) {
        return Err(Failure::input(format!(
            "--k {bad}: allowed: 1 to {MAX_K} samples per tree"
        )));
    }
    Ok(k_values)
}

/// Largest K a sweep accepts.
const MAX_K: u64 = solar_uav_scenario::limits::MAX_SAMPLES_PER_TREE;

/// `sweep k`: its grid checked, its scenario and world loaded.
fn k_sweep(a: &KArgs, shard: Option<Shard>) -> Result<Box<RunSweep>, Failure> {
    let grid = KGrid {
        k_values: parse_k_values(&a.k)?,
        seeds: parse_list("--seeds", &a.seeds)?,
    };
    let (s, file) = load_scenario(a.common.scenario.as_ref())?;
    let world = solar_uav_setup::world::build_world(&s, &file)?;
    Ok(Box::new(move |o: &RunOptions| {
        match shard {
            Some(sh) => run_k_shard(&s, &world, &file, &grid, sh, o),
            None => run_k_sweep(&s, &world, &file, &grid, o),
        }
        .map_err(Failure::input)
    }))
}

/// `sweep start-time`: its grid checked, its scenario and world loaded.
fn start_time_sweep(a: &StartArgs, shard: Option<Shard>) -> Result<Box<RunSweep>, Failure> {
    let hm = |flag: &str, v: &str| {
        parse_hhmm(v).ok_or_else(|| {
            Failure::input(format!(
                "{flag} {v:?}: allowed: a local time HH:MM from 00:00 to 23:59"
            ))
        })
    };
    let (from, to) = (hm("--from", &a.from)?, hm("--to", &a.to)?);
    if to < from {
        return Err(Failure::input(format!(
            "--to {}: allowed: a time not before --from {}",
            a.to, a.from
        )));
    }
    if a.step_min == 0 || a.step_min > 24 * 60 {
        return Err(Failure::input(format!(
            "--step-min {}: allowed: 1 to 1440 minutes",
            a.step_min
        )));
    }
    if let Some(k) = a.k {
        parse_k_values(&k.to_string())?;
    }
    let methods = MethodSet::parse(&a.methods)
        .map_err(|why| Failure::input(format!("--methods {:?}: allowed: {why}", a.methods)))?;
    let grid = StartGrid::every(
        from,
        to,
        a.step_min,
        parse_list("--seeds", &a.seeds)?,
        a.k,
        methods,
    );
    let date = a.date.as_deref().map(parse_date).transpose();
    let zone = a.tz.as_deref().map(Zone::parse).transpose();
    let (date, zone) = (date.map_err(Failure::input)?, zone.map_err(Failure::input)?);
    let (mut s, file) = load_scenario(a.common.scenario.as_ref())?;
    apply_date_and_zone(&mut s, date, zone, &grid.starts_min).map_err(Failure::input)?;
    let world = solar_uav_setup::world::build_world(&s, &file)?;
    Ok(Box::new(move |o: &RunOptions| {
        match shard {
            Some(sh) => run_start_time_shard(&s, &world, &file, &grid, sh, o),
            None => run_start_time_sweep(&s, &world, &file, &grid, o),
        }
        .map_err(Failure::input)
    }))
}

/// Draws the figure of a complete sweep and says what was written, or how to
/// resume a stopped one (exit 130).
fn report_end(end: SweepEnd, common: &Common, shard: Option<Shard>) -> Result<(), Failure> {
    match end {
        SweepEnd::Complete {
            mut files,
            figure,
            ran,
            total,
        } => {
            if let Some(figure) = &figure {
                files.extend(sweep_figure(&common.out, figure).map_err(Failure::io)?);
            }
            if !common.quiet {
                let of_shard = shard.map_or(String::new(), |sh| format!(" of shard {sh}"));
                eprintln!(
                    "{total} cases{of_shard} ({ran} run now, {} from the journal); wrote {}",
                    total - ran,
                    files
                        .iter()
                        .map(|f| f.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                );
                if shard.is_some() {
                    eprintln!(
                        "no summary or plot for a shard: when every shard is done, `solar-uav merge {}` writes them",
                        common.out.display()
                    );
                }
            }
            Ok(())
        }
        SweepEnd::Stopped {
            done,
            total,
            journal,
        } => Err(Failure {
            code: 130,
            message: format!(
                "stopped: {done} of {total} cases completed and saved in {}; resume with: {}",
                journal.display(),
                resume_command()
            ),
        }),
    }
}
