//! `solar-uav`: plan the flight of a solar-powered UAV over a tour of mountain
//! sites. This binary only parses arguments and wires the library layers;
//! errors map to exit codes: 0 success, 1 a check that failed (an infeasible
//! or invalid tour), 2 bad input (a message naming file, field and value).

mod commands;
mod merge;
mod report;
mod sweep;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Plan the flight of a solar-powered UAV over a tour of mountain sites.
#[derive(Parser, Debug)]
#[command(name = "solar-uav", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a scenario as TOML: the built-in paper scenario, or SCENARIO after validation.
    Scenario(commands::ScenarioArgs),
    /// Sun azimuth and elevation (NREL SPA) and that day's sunrise and sunset.
    Sun(commands::SunArgs),
    /// Write the scenario's terrain as an ESRI ASCII grid in the local frame.
    Terrain(commands::TerrainArgs),
    /// Plan the tour with Algorithms 1, 2 and 3; print Table 3 and write DIR/.
    Plan(commands::PlanArgs),
    /// Re-simulate a planned tour independently and check constraints (10a)-(10e).
    Validate(commands::ValidateArgs),
    /// Sweeps of section 5: `sweep k` (Figure 12) and `sweep start-time` (Figure 13).
    Sweep(sweep::SweepArgs),
    /// Write a planned tour for a ground station: QGroundControl .plan, QGC WPL 110, KML, GeoJSON.
    Export(commands::ExportArgs),
    /// Join the CSVs of a sharded sweep (`sweep … --shard I/N`) into the unsharded sweep's CSV, summary and plots.
    Merge(merge::MergeArgs),
}

/// Writes to standard output; a closed pipe (`solar-uav scenario | head`)
/// ends the program quietly with success instead of a panic.
pub fn write_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

/// `println!` through [`write_stdout`].
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::write_stdout(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// An error and the exit code it maps to.
#[derive(Debug)]
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// One-line message.
    pub message: String,
}

impl Failure {
    /// Bad input: exit code 2.
    pub fn input(message: impl std::fmt::Display) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
    /// An I/O failure writing outputs: exit code 2 (the named path is the culprit).
    pub fn io(message: impl std::fmt::Display) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
}

impl From<solar_uav_mission::ScenarioError> for Failure {
    fn from(e: solar_uav_mission::ScenarioError) -> Self {
        Failure::input(e)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Scenario(a) => commands::scenario(a),
        Command::Sun(a) => commands::sun(a),
        Command::Terrain(a) => commands::terrain(a),
        Command::Plan(a) => commands::plan(a),
        Command::Validate(a) => commands::validate(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Export(a) => commands::export(a),
        Command::Merge(a) => merge::merge(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
