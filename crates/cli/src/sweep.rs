//! `solar-uav sweep k` and `solar-uav sweep start-time`: argument parsing,
//! the progress bar, Ctrl-C, and the wiring of `solar_uav_report::sweep`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use solar_uav_report::sweep::shard::{run_k_shard, run_start_time_shard, Shard};
use solar_uav_report::sweep::{
    parse_hhmm, parse_u64_list, run_k_sweep, run_start_time_sweep, KGrid, RunOptions, StartGrid,
    SweepEnd, DEFAULT_START_FROM_MIN, DEFAULT_START_STEP_MIN, DEFAULT_START_TO_MIN,
};

use crate::commands::load_scenario;
use crate::Failure;

/// Arguments of `solar-uav sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(subcommand)]
    sweep: SweepKind,
}

#[derive(Subcommand, Debug)]
enum SweepKind {
    /// Residual energy and computation time of Algorithms 1 and 2 against K (Figure 12).
    K(KArgs),
    /// Residual energy and completion time of Algorithms 2 and 3 against the start time (Figure 13).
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
    /// Worker threads (default: RAYON_NUM_THREADS, else every core).
    #[arg(long)]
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
struct KArgs {
    #[command(flatten)]
    common: Common,
    /// K values: a list such as 500,1000,2000 (ranges a-b count by one).
    #[arg(long, default_value = "500,1000,2000,3000,5000,7500,10000")]
    k: String,
    /// Seeds: a list or range, e.g. 1-5 or 1,4,9.
    #[arg(long, default_value = "1-5")]
    seeds: String,
}

#[derive(Args, Debug)]
struct StartArgs {
    #[command(flatten)]
    common: Common,
    /// First start time, local HH:MM.
    #[arg(long, default_value = "06:00")]
    from: String,
    /// Last start time, local HH:MM (included when on the step).
    #[arg(long, default_value = "20:00")]
    to: String,
    /// Step between start times [min].
    #[arg(long = "step-min", default_value_t = DEFAULT_START_STEP_MIN)]
    step_min: u32,
    /// Seeds: a list or range, e.g. 1 or 1-3.
    #[arg(long, default_value = "1-3")]
    seeds: String,
    /// Samples per tree K for every case (default: the scenario's planner.k).
    #[arg(long)]
    k: Option<u64>,
}

/// Set by the first Ctrl-C: no new case starts.
static STOP: AtomicBool = AtomicBool::new(false);
static PRESSES: AtomicUsize = AtomicUsize::new(0);
/// How to resume, printed by the second Ctrl-C.
static RESUME_HINT: OnceLock<String> = OnceLock::new();
static BAR: Mutex<Option<ProgressBar>> = Mutex::new(None);

/// The command line as typed, with `--resume`.
fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args()
        .map(|a| {
            if a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./:=,".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect();
    if let Some(first) = args.first_mut() {
        *first = "solar-uav".to_string();
    }
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".to_string());
    }
    args.join(" ")
}

fn install_ctrl_c(journal: PathBuf) {
    let _ = RESUME_HINT.set(format!(
        "completed cases are saved in {}; resume with: {}",
        journal.display(),
        resume_command()
    ));
    let _ = ctrlc::set_handler(|| {
        let n = PRESSES.fetch_add(1, Ordering::SeqCst);
        STOP.store(true, Ordering::SeqCst);
        if let Ok(mut b) = BAR.lock() {
            if let Some(b) = b.take() {
                b.abandon();
            }
        }
        if n == 0 {
            eprintln!(
                "\ninterrupted: finishing the cases in progress, then stopping (Ctrl-C again to stop at once; {})",
                RESUME_HINT.get().map(String::as_str).unwrap_or("")
            );
        } else {
            eprintln!(
                "\nstopped at once: {}",
                RESUME_HINT.get().map(String::as_str).unwrap_or("")
            );
            std::process::exit(130);
        }
    });
}

fn bar(total: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} cases, ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    b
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
    let shard = match &args.sweep {
        SweepKind::K(a) => &a.common.shard,
        SweepKind::StartTime(a) => &a.common.shard,
    }
    .as_deref()
    .map(Shard::parse)
    .transpose()
    .map_err(Failure::input)?;
    let (common, run): (&Common, Box<RunSweep>) = match &args.sweep {
        SweepKind::K(a) => {
            let k_values = parse_list("--k", &a.k)?;
            if let Some(&bad) = k_values.iter().find(|&&k| !(1..=10_000_000).contains(&k)) {
                return Err(Failure::input(format!(
                    "--k {bad}: allowed: 1 to 10000000 samples per tree"
                )));
            }
            let grid = KGrid {
                k_values,
                seeds: parse_list("--seeds", &a.seeds)?,
            };
            let (s, file) = load_scenario(a.common.scenario.as_ref())?;
            let world = solar_uav_mission::world::build_world(&s, &file)?;
            (
                &a.common,
                Box::new(move |o: &RunOptions| {
                    match shard {
                        Some(sh) => run_k_shard(&s, &world, &file, &grid, sh, o),
                        None => run_k_sweep(&s, &world, &file, &grid, o),
                    }
                    .map_err(Failure::input)
                }),
            )
        }
        SweepKind::StartTime(a) => {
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
                if !(1..=10_000_000).contains(&k) {
                    return Err(Failure::input(format!(
                        "--k {k}: allowed: 1 to 10000000 samples per tree"
                    )));
                }
            }
            let grid =
                StartGrid::every(from, to, a.step_min, parse_list("--seeds", &a.seeds)?, a.k);
            let (s, file) = load_scenario(a.common.scenario.as_ref())?;
            let world = solar_uav_mission::world::build_world(&s, &file)?;
            (
                &a.common,
                Box::new(move |o: &RunOptions| {
                    match shard {
                        Some(sh) => run_start_time_shard(&s, &world, &file, &grid, sh, o),
                        None => run_start_time_sweep(&s, &world, &file, &grid, o),
                    }
                    .map_err(Failure::input)
                }),
            )
        }
    };
    let _ = (DEFAULT_START_FROM_MIN, DEFAULT_START_TO_MIN);
    if let Some(n) = common.threads {
        if n == 0 {
            return Err(Failure::input("--threads 0: allowed: 1 or more threads"));
        }
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    let stem = match &args.sweep {
        SweepKind::K(_) => "sweep_k",
        SweepKind::StartTime(_) => "sweep_start_time",
    };
    let stem = shard.map_or(stem.to_string(), |sh| sh.file_stem(stem));
    install_ctrl_c(common.out.join(format!("{stem}.journal")));
    let quiet = common.quiet;
    let on_case_done = |done: usize, total: usize| {
        if let Ok(mut b) = BAR.lock() {
            let b = b.get_or_insert_with(|| {
                let b = bar(total, quiet);
                b.set_position(done as u64);
                b.reset_eta();
                b
            });
            b.set_position(done as u64);
        }
    };
    let opts = RunOptions {
        out_dir: &common.out,
        resume: common.resume,
        stop: &STOP,
        on_case_done: &on_case_done,
    };
    let end = run(&opts);
    if let Ok(mut b) = BAR.lock() {
        if let Some(b) = b.take() {
            b.finish_and_clear();
        }
    }
    match end? {
        SweepEnd::Complete { files, ran, total } => {
            if !quiet {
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
