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

/// Two adjacent SRTM tiles of a made-up Alpine range, `N46E010.hgt` and
/// `N46E011.hgt` (2° × 1° at 46.5° N): the DEM of the mission-region tests
/// and of the two-tile performance targets.
pub mod alpine_tiles {
    use std::path::Path;

    use solar_uav_world::dem::srtm_hgt::write_srtm_hgt;

    /// The tiles' file names, west to east.
    pub const FILE_NAMES: [&str; 2] = ["N46E010.hgt", "N46E011.hgt"];

    /// Four sites (name, latitude [°], longitude [°]) on a 34.5 km × 33.3 km
    /// rectangle around (46.51° N, 11.005° E).
    pub const SITES: [(&str, f64, f64); 4] = [
        ("south-west", 46.36, 10.78),
        ("south-east", 46.36, 11.23),
        ("north-east", 46.66, 11.23),
        ("north-west", 46.66, 10.78),
    ];

    /// Local metres east and north of (46.5° N, 11° E), roughly (for the
    /// terrain's shape only): `(lat [°], lon [°])` → `(x, y)` [m].
    fn xy(lat: f64, lon: f64) -> (f64, f64) {
        (
            (lon - 11.0) * 111_320.0 * 46.5f64.to_radians().cos(),
            (lat - 46.5) * 110_900.0,
        )
    }

    /// The terrain's height [m] at `(lat, lon)` [°]: a plateau at 6000 m
    /// undulating by ±150 m with Gaussian peaks, three inside the sites'
    /// box, two south and east of it (terrain that can shade it) and one far
    /// off in the west tile.
    pub fn height_m(lat: f64, lon: f64) -> f64 {
        let (x, y) = xy(lat, lon);
        let peaks = [
            (46.50, 10.90, 900.0, 2500.0),
            (46.45, 11.10, 800.0, 2000.0),
            (46.60, 11.00, 700.0, 3000.0),
            (46.28, 11.00, 1000.0, 2000.0),
            (46.51, 11.42, 1000.0, 2500.0),
            (46.80, 10.30, 1000.0, 3000.0),
        ];
        let mut h = 6000.0 + 150.0 * (x / 7000.0).sin() * (y / 9000.0).cos();
        for (plat, plon, ph, r) in peaks {
            let (px, py) = xy(plat, plon);
            let d2 = (x - px).powi(2) + (y - py).powi(2);
            h += ph * (-d2 / (2.0 * r * r)).exp();
        }
        h
    }

    /// Writes the two tiles into `dir` with `samples` samples a side (1201
    /// for 3″, 3601 for 1″).
    pub fn write(dir: &Path, samples: usize) -> std::io::Result<()> {
        for name in FILE_NAMES {
            write_srtm_hgt(&dir.join(name), samples, |lat, lon| {
                Some(height_m(lat, lon))
            })?;
        }
        Ok(())
    }
}
