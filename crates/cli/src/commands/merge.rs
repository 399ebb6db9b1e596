//! `solar-uav merge`: argument parsing and the wiring of
//! `solar_uav_experiments::sweep::merge` and the drawing of its figure.

use std::path::PathBuf;

use clap::Args;
use solar_uav_experiments::sweep::merge::merge_shards;
use solar_uav_report::plots::sweep_figure;

use crate::Failure;

/// Arguments of `solar-uav merge`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  solar-uav merge shards/ --out sweep          every shard CSV in shards/
  solar-uav merge a/sweep_k.shard-1-of-2.csv b/sweep_k.shard-2-of-2.csv --out sweep

Exit status: 0 written; 2 on bad input (a missing or repeated shard, shards of different
campaigns, a malformed CSV) or an output that cannot be written.")]
pub struct MergeArgs {
    /// Shard CSVs (<sweep>.shard-I-of-N.csv, written by `sweep … --shard I/N`) or folders
    /// holding them; all of one sweep and campaign, every shard once.
    #[arg(required = true, value_name = "FILES_OR_DIRS")]
    inputs: Vec<PathBuf>,
    /// Output folder: <sweep>.csv, <sweep>_summary.csv and the figure, as the unsharded sweep
    /// writes them.
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

/// `solar-uav merge …`.
pub fn merge(args: MergeArgs) -> Result<(), Failure> {
    let mut m = merge_shards(&args.inputs, &args.out).map_err(Failure::input)?;
    m.files
        .extend(sweep_figure(&args.out, &m.figure).map_err(Failure::io)?);
    eprintln!(
        "{} shards of {} ({} cases of {}); wrote {}",
        m.shards,
        m.count,
        m.cases,
        m.stem,
        m.files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
