//! `solar-uav`: plan the flight of a solar-powered UAV over a tour of mountain
//! sites. This binary parses arguments and hands each subcommand to its
//! module in [`commands`], which wires the library crates; errors map to exit
//! codes: 0 success, 1 a check that failed (an infeasible or invalid tour),
//! 2 bad input (a message naming file, field and value).

mod campaign;
mod commands;
mod failure;
mod input;
mod plan_progress;
mod stdout;
mod value_parsers;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

pub use failure::Failure;

/// Plan the flight of a solar-powered UAV over a tour of mountain sites.
#[derive(Parser, Debug)]
#[command(
    name = "solar-uav",
    version,
    about,
    long_about = None,
    after_help = "Start here:
  solar-uav plan                         plan the built-in scenario with every method, write out/
  solar-uav scenario > my.toml           the built-in scenario as a commented file to edit
  solar-uav plan my.toml --out my-plan   plan your own scenario
  solar-uav launch-window my.toml        when to launch today

Exit status (every command): 0 success; 1 a check that failed (no tour found, a tour that fails
the independent check); 2 bad input or an output that cannot be written, with one line naming
the file or flag, the value and what is allowed; 130 a sweep or launch window stopped by Ctrl-C."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a scenario as TOML: the built-in paper scenario, or SCENARIO after validation (--schema: the file's JSON Schema).
    Scenario(commands::scenario::ScenarioArgs),
    /// Sun azimuth and elevation (NREL SPA) and that day's sunrise and sunset.
    Sun(commands::sun::SunArgs),
    /// Write the scenario's terrain as an ESRI ASCII grid in the local frame.
    Terrain(commands::terrain::TerrainArgs),
    /// Plan the tour with every method (the paper's three and the time-optimal one), check each, write DIR/.
    Plan(commands::plan::PlanArgs),
    /// Plan the rest of a mission from a state in the air: a planned tour at a time, a JSON state or a MAVLink log.
    Replan(commands::replan::ReplanArgs),
    /// Check a planned tour independently: clearance, energy, pitch, ceiling and every site visited.
    Validate(commands::validate::ValidateArgs),
    /// Repeat the plan over K (samples per tree) or over the start time, as the paper's Figures 12 and 13.
    Sweep(commands::sweep::SweepArgs),
    /// Write a planned tour for a ground station: QGroundControl .plan, QGC WPL 110, KML, GeoJSON.
    Export(commands::export::ExportArgs),
    /// Plan the scenario at every start time of a day with the fastest method; print the best start.
    #[command(name = "launch-window")]
    LaunchWindow(commands::launch_window::LaunchWindowArgs),
    /// Join the CSVs of a sharded sweep (`sweep … --shard I/N`) into the unsharded sweep's CSV, summary and plots.
    Merge(commands::merge::MergeArgs),
}

/// The command line's definition: every option that takes a value accepts
/// one that starts with `-` (`--k -5`, `--lat -33.9`), so that a negative
/// number reaches the option's own check and its message, not clap's tip
/// to write `-- -5`.
fn command_line() -> clap::Command {
    fn negative_values(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_action().takes_values() && !a.is_positional() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
        .mut_subcommands(negative_values)
    }
    negative_values(Cli::command())
}

/// A command-line error as one line (`error: …`, then where help is), or
/// `None` for help and version output, which clap prints as it is.
fn one_line_usage_error(e: &clap::Error) -> Option<String> {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        return None;
    }
    let text = e.render().to_string();
    // The first paragraph is the message (a list of missing flags continues it on
    // indented lines); the usage and tips follow after blank lines.
    let mut paragraphs = text.split("\n\n").map(str::trim).filter(|p| !p.is_empty());
    let first = paragraphs
        .next()
        .unwrap_or("error: invalid command line")
        .trim_start_matches("error: ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    // clap's "to pass '--x' as a value, use '-- --x'" misleads for a mistyped flag.
    let tips: Vec<&str> = paragraphs
        .flat_map(str::lines)
        .map(str::trim)
        .filter(|l| l.starts_with("tip:") && !l.starts_with("tip: to pass"))
        .collect();
    let command = std::env::args()
        .nth(1)
        .filter(|c| !c.starts_with('-') && e.kind() != ErrorKind::InvalidSubcommand);
    let help = match command {
        Some(c) => format!("solar-uav {c} --help"),
        None => "solar-uav --help".to_string(),
    };
    let tips = tips.iter().map(|t| format!("; {t}")).collect::<String>();
    Some(format!("{first}{tips} (see `{help}`)"))
}

fn parse_command_line() -> Result<Cli, ExitCode> {
    let parsed = command_line()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m));
    parsed.map_err(|e| match one_line_usage_error(&e) {
        None => {
            let _ = e.print();
            ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2))
        }
        Some(line) => {
            eprintln!("error: {line}");
            ExitCode::from(2)
        }
    })
}

fn main() -> ExitCode {
    let cli = match parse_command_line() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let result = match cli.command {
        Command::Scenario(a) => commands::scenario::scenario(a),
        Command::Sun(a) => commands::sun::sun(a),
        Command::Terrain(a) => commands::terrain::terrain(a),
        Command::Plan(a) => commands::plan::plan(a),
        Command::Replan(a) => commands::replan::replan(a),
        Command::Validate(a) => commands::validate::validate(a),
        Command::Sweep(a) => commands::sweep::sweep(a),
        Command::Export(a) => commands::export::export(a),
        Command::Merge(a) => commands::merge::merge(a),
        Command::LaunchWindow(a) => commands::launch_window::launch_window(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
