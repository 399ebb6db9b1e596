//! The memory guard of `solar-uav plan --memory-budget-mb`: an upper estimate
//! of what a run allocates, made from the scenario alone (the terrain's size
//! from `[terrain.synthetic]` or the ESRI grid's header, nothing read or
//! allocated yet), and a refusal, before anything large is allocated, if it
//! exceeds the budget.
//!
//! What is counted (bytes; N terrain nodes, M clearance-map nodes, S shadow
//! slices, L legs = sites + 1, K samples per tree):
//!
//! * terrain: `4 N` (`f32` heights);
//! * clearance map while it is built: `12 M` (an `f64` and an `f32` per map
//!   node) plus `28` per terrain cell (seven `f32` per-cell tables) plus its
//!   scatter table `8 (d/s + 1)²`; kept afterwards: `4 M + 4` per cell;
//! * shadow maps: `S (4 (N + 10 max(ncols, nrows)) + 8 max(ncols, nrows))`,
//!   every slice of the horizon counted as built (they are built lazily and
//!   kept) at its dense size, which a map holds only while it is built: a
//!   built map keeps only the blocks of its lattice where terrain rises above
//!   the rays toward the sun, usually far less (0.33 MiB instead of 43.6 MiB
//!   a map on a 3080 × 3694-node tile under a sun above 50°; at most a few
//!   per cent more than dense if every block were stored; see
//!   `solar_uav_world::shadow`);
//! * trees: Algorithms 1 and 2 together, `2 L (K + 1) · VERTEX_BYTES` plus the
//!   per-tree bucket index, `2 L · 24 B` per 1 km bucket of the terrain;
//!   `VERTEX_BYTES` allows for each vector's doubling growth.
//!
//! Peak = terrain + max(clearance map while built, kept map + shadow + trees).
//! On the built-in scenario this estimates 461 MiB; its measured peak resident
//! size is 100 MiB (240 MiB before the shadow maps were stored sparsely; both
//! `/usr/bin/time -v solar-uav plan --seed 1 --no-report`), since not every
//! shadow slice of the 10 h horizon is used and the built ones are small (see
//! docs/RELIABILITY.md).

use solar_uav_world::clearance::{DEFAULT_MAX_MAP_NODES, DEFAULT_SPACING_DIVISOR};
use solar_uav_world::HeightField;

use crate::tunables::{
    PLANNER_CLEARANCE_MAX_NODES, PLANNER_CLEARANCE_SPACING_M, SHADOW_SLICE_S, SUBSTEP_S,
};
use solar_uav_scenario::ScenarioError;
use solar_uav_scenario::{Scenario, TerrainSource};

/// The budget `solar-uav plan` applies unless `--memory-budget-mb` says otherwise [MiB].
pub const DEFAULT_MEMORY_BUDGET_MB: u64 = 4096;

/// Bytes per tree vertex, upper bound: the vertex (104 B) and its entries in
/// the children lists (24 B + 4 B), the dead flags (1 B), and the bucket index
/// (4 B + 24 B + 1 B), each doubled for vector growth, rounded up.
pub const VERTEX_BYTES: u64 = 336;

const MIB: f64 = 1024.0 * 1024.0;

/// The size of a terrain grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSize {
    /// Node columns.
    pub ncols: u64,
    /// Node rows.
    pub nrows: u64,
    /// Cell size [m].
    pub cell_size_m: f64,
}

impl GridSize {
    /// The size of a loaded height field.
    pub fn of(field: &HeightField) -> Self {
        GridSize {
            ncols: field.ncols() as u64,
            nrows: field.nrows() as u64,
            cell_size_m: field.cell_size_m(),
        }
    }
}

/// What a run is estimated to allocate [bytes].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryEstimate {
    /// Terrain heights.
    pub terrain: f64,
    /// The clearance map while it is built.
    pub clearance_build: f64,
    /// The clearance map kept for planning.
    pub clearance: f64,
    /// Every shadow slice of the horizon.
    pub shadow: f64,
    /// The trees of Algorithms 1 and 2.
    pub trees: f64,
}

impl MemoryEstimate {
    /// The estimated peak [bytes].
    pub fn peak(&self) -> f64 {
        self.terrain
            + self
                .clearance_build
                .max(self.clearance + self.shadow + self.trees)
    }
}

/// Map nodes per axis for `cells` terrain cells at subdivision `k`.
fn map_nodes(g: &GridSize, k: u64) -> u64 {
    ((g.ncols - 1) * k + 1).saturating_mul((g.nrows - 1) * k + 1)
}

/// The planner's clearance-map subdivision for a grid of this size: the same
/// rule as [`crate::planning::planner_clearance_subdivision`] (12.5 m spacing
/// up to 20 million map nodes, else `ClearanceMap::default_subdivision` for
/// 100 m), from the size alone (tested equal).
pub fn planner_subdivision_for(g: &GridSize) -> u64 {
    let k = ((g.cell_size_m / PLANNER_CLEARANCE_SPACING_M).ceil() as u64).clamp(1, 16);
    if map_nodes(g, k) <= PLANNER_CLEARANCE_MAX_NODES {
        return k;
    }
    let target = 100.0 / DEFAULT_SPACING_DIVISOR;
    let mut k = ((g.cell_size_m / target).ceil() as u64).clamp(1, 64);
    while k > 1 && map_nodes(g, k) > DEFAULT_MAX_MAP_NODES {
        k -= 1;
    }
    k
}

/// The estimate for scenario `s` over a terrain of size `g`, flown all over.
pub fn estimate(s: &Scenario, g: &GridSize) -> MemoryEstimate {
    estimate_split(s, g, g)
}

/// The estimate for scenario `s` over a terrain grid of size `g` (the
/// heights and the shadow maps) whose flight space, with the halo the
/// clearance map needs, has size `flight` (the clearance map and the trees'
/// bucket index).
pub fn estimate_split(s: &Scenario, g: &GridSize, flight: &GridSize) -> MemoryEstimate {
    let n = (g.ncols * g.nrows) as f64;
    let long_side = g.ncols.max(g.nrows) as f64;
    let f = flight;
    let cells = ((f.ncols - 1) * (f.nrows - 1)) as f64;
    let k = planner_subdivision_for(f);
    let m = map_nodes(f, k) as f64;
    let wind_m_s = wind_speed_bound_m_s(s).unwrap_or(0.0);
    let inflated =
        s.mission.safety_distance_m + 0.5 * (s.aircraft.speed_m_s + wind_m_s) * SUBSTEP_S;
    let table_side = inflated / (f.cell_size_m / k as f64) + 1.0;
    let horizon_s = s.planner.horizon_h * 3600.0 + 3600.0;
    let slices = (horizon_s / SHADOW_SLICE_S).ceil().max(1.0);
    let legs = s.sites.len() as f64 + 1.0;
    let samples = s.planner.k as f64 + 1.0;
    let width_km = ((f.ncols - 1) as f64 * f.cell_size_m / 1000.0)
        .ceil()
        .clamp(1.0, 4096.0);
    let depth_km = ((f.nrows - 1) as f64 * f.cell_size_m / 1000.0)
        .ceil()
        .clamp(1.0, 4096.0);
    MemoryEstimate {
        terrain: 4.0 * n,
        clearance_build: 12.0 * m + 28.0 * cells + 8.0 * table_side * table_side,
        clearance: 4.0 * m + 4.0 * cells,
        shadow: slices * (4.0 * (n + 10.0 * long_side) + 8.0 * long_side),
        trees: 2.0 * legs * (samples * VERTEX_BYTES as f64 + 24.0 * width_km * depth_km),
    }
}

/// The terrain's size from the scenario alone, without reading or generating
/// the heights: `[terrain.synthetic]`'s extent and spacing, or the ESRI
/// grid's header. `None` for a source whose size is known only once loaded
/// (checked then, with `World::check_memory_budget`).
pub fn grid_size_before_loading(
    s: &Scenario,
    file: &str,
) -> Result<Option<GridSize>, ScenarioError> {
    #[allow(unreachable_patterns)]
    match s.terrain.source {
        TerrainSource::Synthetic => {
            let Some(t) = &s.terrain.synthetic else {
                return Ok(None);
            };
            let range = crate::synthetic::synthetic_range(t);
            let (ncols, nrows) = range
                .grid_dimensions()
                .map_err(|e| ScenarioError::value(file, "terrain.synthetic", "(the range)", e))?;
            Ok(Some(GridSize {
                ncols: ncols as u64,
                nrows: nrows as u64,
                cell_size_m: t.cell_size_m,
            }))
        }
        TerrainSource::EsriAscii => {
            let rel = s.terrain.path.clone().unwrap_or_default();
            let base = std::path::Path::new(file)
                .parent()
                .unwrap_or(std::path::Path::new("."));
            let path = if std::path::Path::new(&rel).is_absolute() {
                std::path::PathBuf::from(&rel)
            } else {
                base.join(&rel)
            };
            let header = std::fs::File::open(&path)
                .map_err(solar_uav_world::WorldError::from)
                .and_then(solar_uav_world::esri_ascii::read_esri_ascii_header)
                .map_err(|e| {
                    ScenarioError::value(
                        file,
                        "terrain.path",
                        format!("{rel:?}"),
                        format!("a valid ESRI ASCII grid ({}: {e})", path.display()),
                    )
                })?;
            Ok(Some(GridSize {
                ncols: header.ncols as u64,
                nrows: header.nrows as u64,
                cell_size_m: header.cell_size_m,
            }))
        }
        // GeoTIFF and SRTM grids are sized once loaded (`World::check_memory_budget`).
        _ => Ok(None),
    }
}

/// Refuses `s` over a terrain of size `g` if its estimated peak exceeds
/// `budget_mb` MiB. The message names the largest part and how to shrink it.
pub fn check(s: &Scenario, g: &GridSize, budget_mb: u64, file: &str) -> Result<(), ScenarioError> {
    check_split(s, g, g, budget_mb, file)
}

/// [`check`] for a terrain grid of size `g` whose flight space has size
/// `flight` ([`estimate_split`]).
pub fn check_split(
    s: &Scenario,
    g: &GridSize,
    flight: &GridSize,
    budget_mb: u64,
    file: &str,
) -> Result<(), ScenarioError> {
    let e = estimate_split(s, g, flight);
    let peak = e.peak();
    if peak <= budget_mb as f64 * MIB {
        return Ok(());
    }
    let parts = [
        (
            e.trees,
            "planner.k",
            s.planner.k.to_string(),
            "fewer samples K or fewer sites",
        ),
        if resampled_dem(s) {
            (
                e.shadow,
                "terrain",
                format!(
                    "{} x {} nodes of {} m (their shadow maps)",
                    g.ncols, g.nrows, g.cell_size_m
                ),
                "a smaller terrain.region_margin_m, a smaller region, or a larger terrain.cell_size_m",
            )
        } else {
            (
                e.shadow,
                "planner.horizon_h",
                s.planner.horizon_h.to_string(),
                "a shorter horizon or a coarser terrain grid",
            )
        },
        (
            e.clearance_build.max(e.clearance) + e.terrain,
            "terrain",
            format!("{} x {} nodes of {} m", g.ncols, g.nrows, g.cell_size_m),
            "a coarser or smaller terrain grid",
        ),
    ];
    let (_, field, value, fix) = parts
        .iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .expect("three parts");
    Err(ScenarioError::value(
        file,
        field,
        value,
        format!(
            "a run within the memory budget of {budget_mb} MiB (--memory-budget-mb); this one would need about {:.0} MiB (trees {:.0}, shadow maps {:.0}, clearance map {:.0} while built and {:.0} kept, terrain {:.0}): choose {fix}, or raise --memory-budget-mb",
            peak / MIB,
            e.trees / MIB,
            e.shadow / MIB,
            e.clearance_build / MIB,
            e.clearance / MIB,
            e.terrain / MIB
        ),
    ))
}

/// True for a DEM resampled onto the local frame (geotiff, srtm-hgt, esri-ascii with a CRS).
fn resampled_dem(s: &Scenario) -> bool {
    match s.terrain.source {
        TerrainSource::Geotiff | TerrainSource::SrtmHgt => true,
        TerrainSource::EsriAscii => s.terrain.crs.is_some(),
        TerrainSource::Synthetic => false,
    }
}

/// The check before loading the terrain (when its size is known from the scenario).
pub fn check_before_loading(s: &Scenario, budget_mb: u64, file: &str) -> Result<(), ScenarioError> {
    match grid_size_before_loading(s, file)? {
        Some(g) => check(s, &g, budget_mb, file),
        None => Ok(()),
    }
}

/// A bound on the wind's speed [m/s] known from the scenario alone (0 in
/// still air; the fastest layer of a profile); `None` where only the
/// forecast file tells (its bound then only widens the clearance map's
/// search table a little, which the estimate leaves out).
fn wind_speed_bound_m_s(s: &Scenario) -> Option<f64> {
    use solar_uav_scenario::WindModel;
    let w = &s.wind;
    match w.model {
        WindModel::None => Some(0.0),
        WindModel::Constant => Some(w.speed_m_s.unwrap_or(0.0)),
        WindModel::Layers => Some(w.layers.iter().map(|l| l.speed_m_s).fold(0.0, f64::max)),
        WindModel::Grib2 => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subdivision_from_the_size_matches_the_planners() {
        for (nc, nr, c) in [
            (801, 601, 50.0),
            (41, 31, 100.0),
            (3601, 3601, 30.0),
            (101, 101, 12.5),
            (11, 11, 400.0),
        ] {
            let field = HeightField::new(0.0, 0.0, c, nc, nr, vec![0.0; nc * nr]).unwrap();
            let g = GridSize::of(&field);
            assert_eq!(
                planner_subdivision_for(&g) as usize,
                crate::planning::planner_clearance_subdivision(&field),
                "{nc} x {nr} at {c} m"
            );
        }
    }

    #[test]
    fn built_in_estimate_is_stated_and_within_the_default_budget() {
        let s = Scenario::paper();
        let g = grid_size_before_loading(&s, "<built-in>").unwrap().unwrap();
        assert_eq!((g.ncols, g.nrows), (801, 601));
        let e = estimate(&s, &g);
        // Terrain: 801·601·4 B = 1.84 MiB.
        assert!((e.terrain / MIB - 801.0 * 601.0 * 4.0 / MIB).abs() < 1e-9);
        // Shadow: ceil(11 h / 180 s) = 220 slices of 4·(481 401 + 8010) + 8·801 B = 1.87 MiB each.
        let per_slice = 4.0 * (801.0 * 601.0 + 8010.0) + 8.0 * 801.0;
        assert!((e.shadow - 220.0 * per_slice).abs() < 1.0);
        // Trees: 2 algorithms · 5 legs · 5001 vertices · 336 B + 2·5·24·40·30 B.
        assert!((e.trees - (2.0 * 5.0 * 5001.0 * 336.0 + 2.0 * 5.0 * 24.0 * 1200.0)).abs() < 1.0);
        assert!(check(&s, &g, DEFAULT_MEMORY_BUDGET_MB, "<built-in>").is_ok());
        assert!(
            e.peak() / MIB > 400.0 && e.peak() / MIB < 600.0,
            "{}",
            e.peak() / MIB
        );
    }

    #[test]
    fn a_huge_k_is_refused_naming_planner_k() {
        let mut s = Scenario::paper();
        s.planner.k = 10_000_000;
        let e = check_before_loading(&s, DEFAULT_MEMORY_BUDGET_MB, "s.toml").unwrap_err();
        assert_eq!(e.field, "planner.k");
        assert!(e.to_string().contains("--memory-budget-mb"), "{e}");
        // The same scenario passes a budget large enough: 2·5·(10⁷+1)·336 B ≈ 32 GiB.
        assert!(check_before_loading(&s, 40_000, "s.toml").is_ok());
    }
}
