//! What the commands that run many cases share (`sweep k`, `sweep
//! start-time`, `launch-window`): the progress bar on standard error, Ctrl-C
//! (the first finishes the cases in progress and stops, the second stops at
//! once, both print how to resume), and the `--resume` command line.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use solar_uav_experiments::sweep::RunOptions;
use solar_uav_io::outputs::shell_command_line;

/// Set by the first Ctrl-C: no new case starts.
static STOP: AtomicBool = AtomicBool::new(false);
static PRESSES: AtomicUsize = AtomicUsize::new(0);
/// How to resume, printed by the second Ctrl-C.
static RESUME_HINT: OnceLock<String> = OnceLock::new();
static BAR: Mutex<Option<Progress>> = Mutex::new(None);

/// The bar, and the cases done when it appeared (the journal's): an ETA is
/// shown only once a case of this run has finished, since before that there
/// is nothing to estimate it from.
struct Progress {
    bar: ProgressBar,
    done_at_start: usize,
    eta_shown: bool,
}

/// The command line as typed, with `--resume` (the binary as `solar-uav`).
pub fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    if let Some(first) = args.first_mut() {
        *first = "solar-uav".to_string();
    }
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".to_string());
    }
    shell_command_line(&args)
}

/// Installs the Ctrl-C handler; `journal` is where the completed cases are.
pub fn install_ctrl_c(journal: PathBuf) {
    let _ = RESUME_HINT.set(format!(
        "completed cases are saved in {}; resume with: {}",
        journal.display(),
        resume_command()
    ));
    let _ = ctrlc::set_handler(|| {
        let n = PRESSES.fetch_add(1, Ordering::SeqCst);
        STOP.store(true, Ordering::SeqCst);
        if let Ok(mut b) = BAR.lock() {
            if let Some(p) = b.take() {
                p.bar.abandon();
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

/// The bar's look before any case of this run has finished: no ETA.
const TEMPLATE_NO_ETA: &str = "{elapsed_precise} [{bar:40}] {pos}/{len} cases";
/// The bar's look once a case has finished.
const TEMPLATE_ETA: &str = "{elapsed_precise} [{bar:40}] {pos}/{len} cases, ETA {eta}";

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
}

/// A bar of `total` cases on standard error when it is a terminal (hidden
/// with `quiet` or when standard error is a file or a pipe).
fn bar(total: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    b.set_style(style(TEMPLATE_NO_ETA));
    b
}

/// Whether the bar shows an ETA after `done` cases, when it appeared at
/// `done_at_start`: only once one case of this run has finished.
pub fn shows_eta(done: usize, done_at_start: usize) -> bool {
    done > done_at_start
}

/// Runs `run` with the options of a campaign in `out` and the progress bar.
pub fn run_with_progress<T>(
    out: &Path,
    resume: bool,
    quiet: bool,
    run: impl FnOnce(&RunOptions) -> T,
) -> T {
    let on_case_done = |done: usize, total: usize| {
        if let Ok(mut b) = BAR.lock() {
            let p = b.get_or_insert_with(|| {
                let bar = bar(total, quiet);
                bar.set_position(done as u64);
                bar.reset_eta();
                Progress {
                    bar,
                    done_at_start: done,
                    eta_shown: false,
                }
            });
            if !p.eta_shown && shows_eta(done, p.done_at_start) {
                p.bar.set_style(style(TEMPLATE_ETA));
                p.eta_shown = true;
            }
            p.bar.set_position(done as u64);
        }
    };
    let opts = RunOptions {
        out_dir: out,
        resume,
        stop: &STOP,
        on_case_done: &on_case_done,
    };
    let end = run(&opts);
    if let Ok(mut b) = BAR.lock() {
        if let Some(p) = b.take() {
            p.bar.finish_and_clear();
        }
    }
    end
}

/// Sets the number of worker threads (`--threads N`), if given: the size of
/// rayon's global pool, which the world's builders follow too, so it must
/// come before anything runs on the pool (the pool is made once, on first use).
pub fn set_threads(threads: Option<usize>) -> Result<(), crate::Failure> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(crate::Failure::input(
                "--threads 0: allowed: 1 or more threads",
            ));
        }
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
        debug_assert_eq!(
            rayon::current_num_threads(),
            n,
            "--threads is set before anything runs on the pool"
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_eta_is_shown_before_a_case_of_this_run_finishes() {
        // A fresh run: nothing done yet.
        assert!(!shows_eta(0, 0));
        assert!(shows_eta(1, 0));
        // A resumed run with 5 cases from the journal.
        assert!(!shows_eta(5, 5));
        assert!(shows_eta(6, 5));
    }

    #[test]
    fn both_templates_parse() {
        for t in [TEMPLATE_NO_ETA, TEMPLATE_ETA] {
            assert!(ProgressStyle::with_template(t).is_ok(), "{t}");
        }
        assert!(!TEMPLATE_NO_ETA.contains("eta"));
    }
}
