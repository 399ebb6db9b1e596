//! `solar-uav`: plan the flight of a solar-powered UAV over a tour of mountain
//! sites. This binary parses arguments and hands each subcommand to its
//! module in [`commands`], which wires the library crates; errors map to exit
//! codes: 0 success, 1 a check that failed (an infeasible or invalid tour),
//! 2 bad input (a message naming file, field and value).

mod commands;
mod failure;
mod input;
mod stdout;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use failure::Failure;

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
    Scenario(commands::scenario::ScenarioArgs),
    /// Sun azimuth and elevation (NREL SPA) and that day's sunrise and sunset.
    Sun(commands::sun::SunArgs),
    /// Write the scenario's terrain as an ESRI ASCII grid in the local frame.
    Terrain(commands::terrain::TerrainArgs),
    /// Plan the tour with Algorithms 1, 2 and 3; print Table 3 and write DIR/.
    Plan(commands::plan::PlanArgs),
    /// Plan the rest of a mission from a state in the air: a planned tour at a time, a JSON state or a MAVLink log.
    Replan(commands::replan::ReplanArgs),
    /// Re-simulate a planned tour independently and check constraints (10a)-(10e).
    Validate(commands::validate::ValidateArgs),
    /// Sweeps of section 5: `sweep k` (Figure 12) and `sweep start-time` (Figure 13).
    Sweep(commands::sweep::SweepArgs),
    /// Write a planned tour for a ground station: QGroundControl .plan, QGC WPL 110, KML, GeoJSON.
    Export(commands::export::ExportArgs),
    /// Join the CSVs of a sharded sweep (`sweep … --shard I/N`) into the unsharded sweep's CSV, summary and plots.
    Merge(commands::merge::MergeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
