//! Building the world of a scenario: the terrain height field, the sites on
//! the terrain and their neighbourhoods (2), and every check that needs the
//! terrain (the depot's clearance (3) among them). The planner's clearance map
//! is built once, by `planning::prepare`.

use std::sync::Arc;

use solar_uav_world::clearance::minimum_safe_altitude_brute_force_m;
use solar_uav_world::height_field::HeightField;
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};
use solar_uav_world::no_data::NoDataMask;

use solar_uav_scenario::{Scenario, ScenarioError, ShapeKind};

use crate::region::Rect;
use crate::terrain::{load_terrain_within, LoadedTerrain};

/// A site placed in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedSite {
    /// Name from the scenario.
    pub name: String,
    /// Position [m], ENU; `z_m` is the terrain height when the file omits it.
    pub position_m: [f64; 3],
    /// Its neighbourhood N_i.
    pub neighbourhood: Neighbourhood,
}

/// The terrain-dependent part of a scenario, ready for planning.
pub struct World {
    /// Terrain heights [m above sea level].
    pub terrain: Arc<HeightField>,
    /// The sites in file order.
    pub sites: Vec<ResolvedSite>,
    /// The flight space's horizontal bounds `(x_min, x_max, y_min, y_max)`
    /// [m] when it is smaller than the terrain grid (a DEM planned over the
    /// mission's region, the grid reaching beyond it for the terrain that can
    /// shade it); `None`: the whole grid.
    pub flight_region_m: Option<Rect>,
    /// One line for standard error when the terrain's spacing was coarsened
    /// to fit the memory budget.
    pub terrain_note: Option<String>,
    /// Where the DEM has no terrain data (its nodata outside the data
    /// region): the cells within d_s of it are outside the flight space, for
    /// the planner and the check. `None` when every node has data.
    pub no_data: Option<Arc<NoDataMask>>,
    /// The terrain the shadows are cast by: [`Self::terrain`], except that
    /// nodes without data stand at the lowest data node's height, so that the
    /// placeholder heights there cast no shadow (docs/MODEL.md, "Terrain
    /// without data").
    pub shadow_terrain: Arc<HeightField>,
}

impl World {
    /// The memory check once the world is built (any source), before the
    /// clearance map, the shadow maps and the trees are allocated: the
    /// terrain grid, and the flight region's grid the clearance map covers,
    /// against `budget_mb` [MiB] (`crate::budget::check_split`).
    pub fn check_memory_budget(
        &self,
        s: &Scenario,
        budget_mb: u64,
        file: &str,
    ) -> Result<(), ScenarioError> {
        let g = crate::budget::GridSize::of(&self.terrain);
        let flight = match self.flight_region_m {
            Some(r) => {
                crate::region::flight_grid_size(s, self.terrain.x0_m(), self.terrain.y0_m(), &g, r)
            }
            None => g,
        };
        crate::budget::check_split(s, &g, &flight, budget_mb, file)
    }

    /// The flight space's horizontal bounds [m]: the region, or the terrain's extent.
    pub fn flight_bounds_m(&self) -> Rect {
        self.flight_region_m
            .unwrap_or_else(|| self.terrain.extent_m())
    }
}

/// Builds the world of a validated scenario and checks what needs the
/// terrain: every site inside the terrain and not below its surface, the
/// depot inside the terrain and at least d_s from it. Geographic positions
/// are resolved on a copy of the scenario (use [`build_world_resolving`] to
/// have them written into it, as planning needs).
pub fn build_world(scenario: &Scenario, file: &str) -> Result<World, ScenarioError> {
    let terrain = load_terrain_within(scenario, file, None)?;
    if scenario.has_geographic_positions() {
        let mut s = scenario.clone();
        crate::positions::resolve_positions(&mut s, &terrain.field, file)?;
        return build_world_with_terrain(&s, file, terrain);
    }
    build_world_with_terrain(scenario, file, terrain)
}

/// [`build_world`] that also writes the local coordinates of every
/// geographic position (depot and sites) into `scenario`, loading the terrain once.
pub fn build_world_resolving(scenario: &mut Scenario, file: &str) -> Result<World, ScenarioError> {
    build_world_resolving_within(scenario, file, None)
}

/// [`build_world_resolving`] with a DEM's grid spacing coarsened, where the
/// scenario leaves it to the DEM, until the run's memory estimate fits
/// `budget_mb` MiB ([`crate::region::choose_layout`]); the spacing chosen is
/// then written into `scenario` as `terrain.cell_size_m`, so that the
/// scenario recorded with the tours rebuilds the same world.
pub fn build_world_resolving_within(
    scenario: &mut Scenario,
    file: &str,
    budget_mb: Option<u64>,
) -> Result<World, ScenarioError> {
    let terrain = load_terrain_within(scenario, file, budget_mb)?;
    if let Some(c) = terrain.coarsened_cell_size_m {
        scenario.terrain.cell_size_m = Some(c);
    }
    crate::positions::resolve_positions(scenario, &terrain.field, file)?;
    build_world_with_terrain(scenario, file, terrain)
}

fn build_world_with_terrain(
    scenario: &Scenario,
    file: &str,
    loaded: LoadedTerrain,
) -> Result<World, ScenarioError> {
    let LoadedTerrain {
        field: terrain,
        flight_region_m,
        note: terrain_note,
        no_data_nodes,
        ..
    } = loaded;
    let d_s = scenario.mission.safety_distance_m;
    let no_data = no_data_nodes
        .as_ref()
        .map(|m| NoDataMask::new(&terrain, m, d_s));
    let dem_name = || {
        let t = &scenario.terrain;
        t.path
            .clone()
            .or_else(|| t.paths.as_ref().map(|p| p.join(", ")))
            .unwrap_or_default()
    };
    let (x0, x1, y0, y1) = flight_region_m.unwrap_or_else(|| terrain.extent_m());
    let extent = format!("x from {x0} to {x1} m and y from {y0} to {y1} m");
    let inside =
        |x: f64, y: f64| flight_region_m.is_none() || (x >= x0 && x <= x1 && y >= y0 && y <= y1);
    let shape = neighbourhood_shape(scenario);
    let mut sites = Vec::with_capacity(scenario.sites.len());
    for (i, s) in scenario.sites.iter().enumerate() {
        let ground = terrain
            .height_at_m(s.x_m, s.y_m)
            .filter(|_| inside(s.x_m, s.y_m))
            .ok_or_else(|| {
                ScenarioError::value(
                    file,
                    &format!("sites[{i}] ({:?})", s.name),
                    format!("({}, {})", s.x_m, s.y_m),
                    format!("a position inside the terrain: {extent}"),
                )
            })?;
        if no_data
            .as_ref()
            .is_some_and(|m| m.over_no_data(s.x_m, s.y_m))
        {
            return Err(ScenarioError::value(
                file,
                &format!("sites[{i}] ({:?})", s.name),
                format!("({:.1}, {:.1}) m", s.x_m, s.y_m),
                format!(
                    "a position over the DEM's data: {} has no data there (nodata reaching the DEM's edge: outside its data, where nothing is flown)",
                    dem_name()
                ),
            ));
        }
        let z = match s.z_m {
            Some(z) if z < ground - SITE_BELOW_GROUND_TOLERANCE_M => {
                return Err(ScenarioError::value(
                    file,
                    &format!("sites[{i}].z_m ({:?})", s.name),
                    z,
                    format!("an altitude not below the terrain there ({ground:.1} m): the site is inside a mountain"),
                ))
            }
            Some(z) => z,
            None => ground,
        };
        sites.push(ResolvedSite {
            name: s.name.clone(),
            position_m: [s.x_m, s.y_m, z],
            neighbourhood: Neighbourhood {
                site_m: [s.x_m, s.y_m, z],
                shape,
            },
        });
    }
    let d = scenario.mission.depot;
    let ground = terrain
        .height_at_m(d.x_m, d.y_m)
        .filter(|_| inside(d.x_m, d.y_m))
        .ok_or_else(|| {
            ScenarioError::value(
                file,
                "mission.depot",
                format!("({}, {})", d.x_m, d.y_m),
                format!("a position inside the terrain: {extent}"),
            )
        })?;
    if no_data.as_ref().is_some_and(|m| !m.allows(d.x_m, d.y_m)) {
        return Err(ScenarioError::value(
            file,
            "mission.depot",
            format!("({:.1}, {:.1}) m", d.x_m, d.y_m),
            format!(
                "a position at least d_s = {d_s} m from where the DEM has no data: {} has none within that distance (nodata reaching the DEM's edge: outside its data, where nothing is flown)",
                dem_name()
            ),
        ));
    }
    // One point: the max-filter of eq. (3) evaluated there directly, on a
    // 0.5 m lattice (within G·0.35 m of the exact bound, G the local slope).
    let need = minimum_safe_altitude_brute_force_m(&terrain, d.x_m, d.y_m, d_s, DEPOT_CHECK_STEP_M)
        .unwrap_or(f64::INFINITY);
    if d.z_m < need {
        return Err(ScenarioError::value(
            file,
            "mission.depot.z_m",
            d.z_m,
            format!(
                "an altitude at least d_s = {d_s} m from the terrain (ground {ground:.1} m; at least {need:.1} m here)"
            ),
        ));
    }
    let terrain = Arc::new(terrain);
    let shadow_terrain = match &no_data_nodes {
        Some(m) => Arc::new(without_shadows_from_no_data(&terrain, m)),
        None => Arc::clone(&terrain),
    };
    Ok(World {
        terrain,
        sites,
        flight_region_m,
        terrain_note,
        no_data: no_data.map(Arc::new),
        shadow_terrain,
    })
}

/// `terrain` with its nodes without data (`no_data_nodes`, row-major) lowered
/// to the lowest height of a node with data: a caster no higher than every
/// point of the data region shadows none of them (a point at altitude
/// z ≥ that height is shaded only by terrain above z).
pub fn without_shadows_from_no_data(terrain: &HeightField, no_data_nodes: &[bool]) -> HeightField {
    let lowest = terrain
        .heights_m()
        .iter()
        .zip(no_data_nodes)
        .filter(|(_, &n)| !n)
        .map(|(&h, _)| h)
        .fold(f32::INFINITY, f32::min);
    let heights = terrain
        .heights_m()
        .iter()
        .zip(no_data_nodes)
        .map(|(&h, &n)| if n { lowest } else { h })
        .collect();
    HeightField::new(
        terrain.x0_m(),
        terrain.y0_m(),
        terrain.cell_size_m(),
        terrain.ncols(),
        terrain.nrows(),
        heights,
    )
    .expect("the same grid with finite heights")
}

/// Lattice step of the depot's clearance check [m].
pub const DEPOT_CHECK_STEP_M: f64 = 0.5;

/// How far below the interpolated terrain a given site altitude may be [m]
/// before it counts as inside the mountain (rounding in surveyed heights).
pub const SITE_BELOW_GROUND_TOLERANCE_M: f64 = 1.0;

/// The shape of every neighbourhood, the sites' and the depot's (`[neighbourhood]`).
pub fn neighbourhood_shape(scenario: &Scenario) -> NeighbourhoodShape {
    match scenario.neighbourhood.shape {
        ShapeKind::Cylinder => NeighbourhoodShape::Cylinder {
            radius_m: scenario.neighbourhood.radius_m,
            height_m: scenario.neighbourhood.height_m,
        },
        ShapeKind::Sphere => NeighbourhoodShape::Sphere {
            radius_m: scenario.neighbourhood.radius_m,
        },
    }
}
