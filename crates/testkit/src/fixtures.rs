//! Small scenarios for tests, examples and benchmarks: quick to plan, built
//! from the built-in scenario's aircraft and place; and DEM files of a given
//! surface.

use solar_uav_scenario::{Peak, Point, Scenario, Site, SyntheticTerrain};

/// A 12 km × 12 km plateau at 6 km with one 1.2 km peak at (3, 9) km, its
/// noise `noise_amplitude_m` high (2 km wavelength) from `terrain_seed`; the
/// depot at (6, 6, 7) km, clouds off, ceiling 9 km, 4 h horizon; `sites` at
/// the given (x, y), 6.7 km high, named `s0`, `s1`, …; everything else as
/// [`Scenario::paper`].
pub fn plateau(noise_amplitude_m: f64, terrain_seed: u64, sites: &[(f64, f64)]) -> Scenario {
    let mut s = Scenario::paper();
    s.clouds.enabled = false;
    s.mission.ceiling_m = 9000.0;
    s.mission.depot = Point::xyz(6000.0, 6000.0, 7000.0);
    s.planner.horizon_h = 4.0;
    s.terrain.synthetic = Some(SyntheticTerrain {
        x_min_m: 0.0,
        y_min_m: 0.0,
        width_m: 12_000.0,
        depth_m: 12_000.0,
        cell_size_m: 100.0,
        base_height_m: 6000.0,
        noise_amplitude_m,
        noise_wavelength_m: 2000.0,
        seed: terrain_seed,
        peaks: vec![Peak {
            x_m: 3000.0,
            y_m: 9000.0,
            height_m: 1200.0,
            radius_m: 900.0,
        }],
        ridges: vec![],
    });
    s.sites = sites
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| Site {
            name: format!("s{i}"),
            x_m: x,
            y_m: y,
            z_m: Some(6700.0),
            geo: None,
        })
        .collect();
    s
}

/// The [`plateau`] with 100 m of noise (terrain seed 7) and two sites, A at
/// (3, 3) km and B at (9, 9) km.
pub fn small_plateau() -> Scenario {
    let mut s = plateau(100.0, 7, &[(3000.0, 3000.0), (9000.0, 9000.0)]);
    s.sites[0].name = "A".into();
    s.sites[1].name = "B".into();
    s
}

/// How the header of [`geographic_esri_grid`] places the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EsriOrigin {
    /// `xllcorner`/`yllcorner`: the south-west corner of the south-west cell,
    /// half a cell west and south of its node.
    Corner,
    /// `xllcenter`/`yllcenter`: the south-west node itself.
    Center,
}

/// The text of an ESRI ASCII grid in EPSG:4326 sampling `height(lat, lon)`:
/// `ncols` × `nrows` nodes `cell_deg` apart, the south-west one at
/// (`lat0`, `lon0`), each height written with `decimals` decimals, NODATA
/// −9999 (never used); `origin` says how the header places it.
#[allow(clippy::too_many_arguments)]
pub fn geographic_esri_grid(
    ncols: usize,
    nrows: usize,
    lat0: f64,
    lon0: f64,
    cell_deg: f64,
    origin: EsriOrigin,
    decimals: usize,
    height: impl Fn(f64, f64) -> f64,
) -> String {
    let origin = match origin {
        EsriOrigin::Corner => format!(
            "xllcorner {}\nyllcorner {}",
            lon0 - cell_deg / 2.0,
            lat0 - cell_deg / 2.0
        ),
        EsriOrigin::Center => format!("xllcenter {lon0}\nyllcenter {lat0}"),
    };
    let mut text = format!(
        "ncols {ncols}\nnrows {nrows}\n{origin}\ncellsize {cell_deg}\nNODATA_value -9999\n"
    );
    for row in (0..nrows).rev() {
        let line: Vec<String> = (0..ncols)
            .map(|col| {
                format!(
                    "{:.*}",
                    decimals,
                    height(lat0 + row as f64 * cell_deg, lon0 + col as f64 * cell_deg)
                )
            })
            .collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    text
}
