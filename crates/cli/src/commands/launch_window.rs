//! `solar-uav launch-window`: the scenario planned at every start time of a
//! day with the recommended method, each tour validated; a table on
//! standard output, the best start, `DIR/launch_window.csv` and its figure.

use std::path::PathBuf;

use clap::Args;
use solar_uav_experiments::sweep::launch_window::{
    run_launch_window, LaunchEnd, LaunchGrid, LaunchRow, LaunchWindow, LAUNCH_METHOD,
};
use solar_uav_experiments::sweep::{
    hhmm, parse_hhmm, SweepEnd, DEFAULT_START_FROM_MIN, DEFAULT_START_STEP_MIN,
    DEFAULT_START_TO_MIN,
};
use solar_uav_report::launch_window_figure::launch_window_figure;
use solar_uav_scenario::{apply_date_and_zone, parse_date, Zone};

use super::plan::check_output_folder;
use crate::campaign::{install_ctrl_c, resume_command, run_with_progress, set_threads};
use crate::input::load_scenario;
use crate::{outln, Failure};

/// Arguments of `solar-uav launch-window`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  solar-uav launch-window                                  the built-in scenario, 06:00 to 20:00 every 30 min
  solar-uav launch-window my.toml --from 09:00 --to 15:00 --step-min 15 --out window
  solar-uav launch-window my.toml --date 2021-07-01 --tz Australia/Sydney

Exit status: 0 with a best start, 1 when no start has a validated tour,
2 on bad input, 130 when stopped by Ctrl-C (resume with --resume).")]
pub struct LaunchWindowArgs {
    /// Scenario file (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// First start time, local HH:MM.
    #[arg(long, default_value_t = hhmm(DEFAULT_START_FROM_MIN))]
    pub from: String,
    /// Last start time, local HH:MM (included when on the step).
    #[arg(long, default_value_t = hhmm(DEFAULT_START_TO_MIN))]
    pub to: String,
    /// Step between start times [min].
    #[arg(long = "step-min", default_value_t = DEFAULT_START_STEP_MIN)]
    pub step_min: u32,
    /// The day, YYYY-MM-DD (default: the date of the scenario's time.start_local).
    #[arg(long, value_name = "DATE")]
    pub date: Option<String>,
    /// Time zone of --from/--to: an IANA name (Australia/Sydney; its offset on that day) or an
    /// offset (+11:00), overriding place.utc_offset_h.
    #[arg(long, value_name = "ZONE")]
    pub tz: Option<String>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// No table, progress bar or summary (errors are still printed).
    #[arg(long)]
    pub quiet: bool,
    /// Skip the starts already planned in DIR's journal (after an interruption).
    #[arg(long)]
    pub resume: bool,
    /// Worker threads, for the cases and for building the terrain and its maps (default:
    /// RAYON_NUM_THREADS, else every core).
    #[arg(long, value_parser = crate::value_parsers::count)]
    pub threads: Option<usize>,
}

/// `solar-uav launch-window`.
pub fn launch_window(a: LaunchWindowArgs) -> Result<(), Failure> {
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
    let grid = LaunchGrid::every(from, to, a.step_min);
    let date = a.date.as_deref().map(parse_date).transpose();
    let zone = a.tz.as_deref().map(Zone::parse).transpose();
    let (date, zone) = (date.map_err(Failure::input)?, zone.map_err(Failure::input)?);
    set_threads(a.threads)?;
    check_output_folder(&a.out)?;
    let (mut s, file) = load_scenario(a.scenario.as_ref())?;
    apply_date_and_zone(&mut s, date, zone, &grid.starts_min).map_err(Failure::input)?;
    let world = solar_uav_setup::world::build_world(&s, &file)?;
    install_ctrl_c(a.out.join("launch_window.journal"));
    let end = run_with_progress(&a.out, a.resume, a.quiet, |o| {
        run_launch_window(&s, &world, &file, &grid, o)
    })
    .map_err(Failure::input)?;
    let (window, ran, total) = match end {
        LaunchEnd::Complete { window, ran, total } => (window, ran, total),
        LaunchEnd::Stopped(SweepEnd::Stopped {
            done,
            total,
            journal,
        }) => {
            return Err(Failure {
                code: 130,
                message: format!(
                    "stopped: {done} of {total} starts planned and saved in {}; resume with: {}",
                    journal.display(),
                    resume_command()
                ),
            })
        }
        LaunchEnd::Stopped(other) => unreachable!("a stopped launch window: {other:?}"),
    };
    let mut files = vec![window.csv.clone()];
    files.extend(launch_window_figure(&a.out, &window).map_err(Failure::io)?);
    let offset = s.start_time()?.offset().to_string();
    if !a.quiet {
        print_table(&window, &offset);
        eprintln!(
            "{total} starts ({ran} planned now, {} from the journal); wrote {}",
            total - ran,
            files
                .iter()
                .map(|f| f.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    match window.best {
        Some(_) => Ok(()),
        None => Err(Failure {
            code: 1,
            message: format!(
                "no start from {} to {} has a validated tour (see {})",
                a.from,
                a.to,
                window.csv.display()
            ),
        }),
    }
}

/// A number for the table, `—` when absent.
fn shown(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "—".to_string()
    }
}

/// The table on standard output, then the best start.
fn print_table(w: &LaunchWindow, offset: &str) {
    let day = w
        .rows
        .first()
        .map_or(String::new(), |r| r.start_local.date().to_string());
    outln!(
        "Launch window {day} (UTC{offset}), {}: each start planned and its tour validated",
        LAUNCH_METHOD.label()
    );
    outln!(
        "{:<7}{:<11}{:>16}{:>9}{:>16}{:>20}{:>10}",
        "start",
        "tour",
        "completion [h]",
        "finish",
        "residual [Wh]",
        "least energy [Wh]",
        "at [min]"
    );
    for r in &w.rows {
        outln!("{}", table_row(r));
    }
    match w.best {
        Some(i) => {
            let r = &w.rows[i];
            outln!(
                "best start: {}, finishing at {} ({} h), least energy {} Wh",
                r.start_local.format("%H:%M"),
                r.finish_local
                    .map_or(String::new(), |f| f.format("%H:%M").to_string()),
                shown(r.completion_h, 2),
                shown(r.least_energy_wh, 1)
            );
        }
        None => outln!("best start: none (no start has a validated tour)"),
    }
}

fn table_row(r: &LaunchRow) -> String {
    let tour = match r.status.as_str() {
        "feasible" => "validated",
        "rejected" => "rejected",
        _ => "none",
    };
    format!(
        "{:<7}{:<11}{:>16}{:>9}{:>16}{:>20}{:>10}",
        r.start_local.format("%H:%M").to_string(),
        tour,
        shown(r.completion_h, 2),
        r.finish_local
            .map_or("—".to_string(), |f| f.format("%H:%M").to_string()),
        shown(r.residual_wh, 1),
        shown(r.least_energy_wh, 1),
        shown(r.least_energy_time_s / 60.0, 0)
    )
}
