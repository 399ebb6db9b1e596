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
place.latitude_deg/longitude_deg), readable by GIS tools (QGIS, GDAL); nodes without terrain data (a DEM's
nodata reaching its edge) are written as NODATA.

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
    let loaded = solar_uav_setup::terrain::load_terrain_within(&s, &file, None)?;
    let (field, no_data) = (&loaded.field, loaded.no_data_nodes.as_deref());
    write_atomically(&args.out, |w| {
        solar_uav_world::esri_ascii::write_esri_ascii_with_no_data(field, no_data, w)
    })
    .map_err(Failure::io)?;
    let (x0, x1, y0, y1) = field.extent_m();
    // The heights of the nodes with data (those without are placeholders, written as NODATA).
    let with_data = || {
        field
            .heights_m()
            .iter()
            .enumerate()
            .filter(|(i, _)| no_data.is_none_or(|m| !m[*i]))
            .map(|(_, &h)| h as f64)
    };
    let low = with_data().fold(f64::INFINITY, f64::min);
    let high = with_data().fold(f64::NEG_INFINITY, f64::max);
    let without = no_data.map_or(0, |m| m.iter().filter(|&&n| n).count());
    let nodata_note = if without > 0 {
        format!(", {without} nodes without terrain data written as NODATA")
    } else {
        String::new()
    };
    eprintln!(
        "wrote {} ({} x {} nodes, {} m cells, x {x0}..{x1} m east, y {y0}..{y1} m north, heights {low:.0}..{high:.0} m above sea level{nodata_note})",
        args.out.display(),
        field.ncols(),
        field.nrows(),
        field.cell_size_m(),
    );
    Ok(())
}
