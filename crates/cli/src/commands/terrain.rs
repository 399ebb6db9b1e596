//! `solar-uav terrain`: the scenario's height field as an ESRI ASCII grid.

use std::path::PathBuf;

use clap::Args;
use solar_uav_io::write_atomically;

use crate::input::load_scenario;
use crate::Failure;

/// Arguments of `solar-uav terrain`.
#[derive(Args, Debug)]
#[command(
    after_help = "The grid is the terrain the planner uses, in the scenario's local frame (metres east and north of
place.latitude_deg/longitude_deg), readable by GIS tools (QGIS, GDAL).

Examples:
  solar-uav terrain --out range.asc
  solar-uav terrain my.toml --out my-terrain.asc

Exit status: 0 written; 2 on bad input or an output that cannot be written."
)]
pub struct TerrainArgs {
    /// Scenario file (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// Output ESRI ASCII grid (.asc).
    #[arg(long)]
    pub out: PathBuf,
}

/// `solar-uav terrain`: writes the scenario's height field as an ESRI ASCII grid.
pub fn terrain(args: TerrainArgs) -> Result<(), Failure> {
    let (s, file) = load_scenario(args.scenario.as_ref())?;
    let field = solar_uav_setup::terrain::load_terrain(&s, &file)?;
    write_atomically(&args.out, |w| {
        solar_uav_world::esri_ascii::write_esri_ascii(&field, w)
    })
    .map_err(Failure::io)?;
    let (x0, x1, y0, y1) = field.extent_m();
    eprintln!(
        "wrote {} ({} x {} nodes, {} m cells, x {x0}..{x1} m east, y {y0}..{y1} m north, heights {:.0}..{:.0} m above sea level)",
        args.out.display(),
        field.ncols(),
        field.nrows(),
        field.cell_size_m(),
        field.min_height_m(),
        field.max_height_m()
    );
    Ok(())
}
