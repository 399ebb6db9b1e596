//! Wiring a scenario to the planner: the flight model, the world as the
//! planner sees it (inflated clearance map and shadow cache), the goals in
//! visiting order, the tree settings, and the validation setup.

use std::sync::{Arc, Mutex};

use chrono::{DateTime, FixedOffset};
use solar_uav_model::harvest::{peak_solar_power_w, CloudLayer};
use solar_uav_model::kinematics::State;
use solar_uav_model::power::{Airframe, NegativeThrustPolicy};
use solar_uav_model::sun::SunTrack;
use solar_uav_plan::bound::{
    connected_lower_bound, straight_gap_lower_bound_in_uniform_wind_s, BoundInput,
};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::flight::SubstepPowers;
use solar_uav_plan::flight::{EdgeStart, Environment, FlightModel, UavPhysics};
use solar_uav_plan::order::{best_orders, visiting_order_tsp};
use solar_uav_plan::planner::NeighbourhoodGoal;
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::shorten::ShortenSettings;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::{sample_tour, Sample, Segment};
use solar_uav_plan::trees::{SampleBox, TreeSettings};
use solar_uav_plan::validate::{validate_tour, ValidationReport, ValidationSetup};
use solar_uav_world::clearance::ClearanceMap;
use solar_uav_world::height_field::HeightField;
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};
use solar_uav_world::shadow::{ShadowCache, SharedShadowMaps, SightBall};

pub use crate::tunables::{
    PLANNER_CLEARANCE_MAX_NODES, PLANNER_CLEARANCE_SPACING_M, SHADOW_SLICE_S, SUBSTEP_S,
    SUN_TABLE_STEP_S,
};

use crate::enterable::{check_goals_enterable, Goals};
use crate::world::{ResolvedSite, World};
use solar_uav_scenario::ScenarioError;
use solar_uav_scenario::{defaults, InitialHeading, NegativeThrust, Scenario, VisitingOrder};

/// The lower bound's sampling of each disk's boundary [m] (its error is
/// subtracted, so a coarser value only weakens the bound).
pub const BOUND_EPSILON_M: f64 = 10.0;
/// The lower bound's most rounds of obstacle generation (fewer only weaken it).
pub const BOUND_MAX_ROUNDS: usize = 64;

/// The planner's view of the world: clearance for `d_s + V·Δt/2` and the
/// terrain shadow per time slice.
pub struct PlanningWorld {
    /// Clearance map at the inflated distance (shared between the plans of a
    /// sweep that need the same one: [`SharedMaps`]).
    pub clearance: Arc<ClearanceMap>,
    /// Shadow maps.
    pub shadow: ShadowCache,
    /// The flight space's horizontal bounds `(x_min, x_max, y_min, y_max)` [m]
    /// when smaller than the clearance map (the mission's region of a DEM):
    /// nothing outside is clear.
    pub flight_region_m: Option<crate::region::Rect>,
    /// Where the DEM has no terrain data (and d_s around it): nothing there is clear.
    pub no_data: Option<Arc<solar_uav_world::no_data::NoDataMask>>,
}

impl Environment for PlanningWorld {
    fn is_clear(&self, x_m: f64, y_m: f64, z_m: f64) -> bool {
        if let Some((x0, x1, y0, y1)) = self.flight_region_m {
            if !(x_m >= x0 && x_m <= x1 && y_m >= y0 && y_m <= y1) {
                return false;
            }
        }
        if let Some(m) = &self.no_data {
            if !m.allows(x_m, y_m) {
                return false;
            }
        }
        self.clearance.is_clear(x_m, y_m, z_m)
    }
    fn is_lit(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> bool {
        self.shadow.is_lit(x_m, y_m, z_m, t_s)
    }
    fn clear_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> Option<f64> {
        // The flight region's edges bound the ball (less a slack far above
        // the coordinates' rounding), and so does the no-data mask's disc.
        let mut region_edge_m = f64::INFINITY;
        if let Some((x0, x1, y0, y1)) = self.flight_region_m {
            if !(x_m >= x0 && x_m <= x1 && y_m >= y0 && y_m <= y1) {
                return None;
            }
            region_edge_m = (x_m - x0).min(x1 - x_m).min(y_m - y0).min(y1 - y_m) - 1e-6;
        }
        let mut allowed_m = f64::INFINITY;
        if let Some(m) = &self.no_data {
            allowed_m = m.allowed_radius_m(x_m, y_m)?;
        }
        self.clearance
            .clear_radius_m(x_m, y_m, z_m)
            .map(|r| r.min(region_edge_m).min(allowed_m).max(0.0))
    }
    fn sight_ball(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> SightBall {
        self.shadow.sight_ball(x_m, y_m, z_m, t_s)
    }
}

/// The part of a cylinder neighbourhood inside the flight space: its top cut
/// at the ceiling `ceiling_m` [m] (nothing above it can be flown, so the goal
/// set the trees can enter is the same), so that goal-biased samples, drawn in
/// the upper half of the cylinder, lie where the UAV can fly instead of
/// pulling branches against the ceiling. Spheres, and cylinders whose base is
/// at or above the ceiling, are kept as they are.
pub fn within_flight_space(n: Neighbourhood, ceiling_m: f64) -> Neighbourhood {
    match n.shape {
        NeighbourhoodShape::Cylinder { radius_m, height_m }
            if ceiling_m.is_finite() && ceiling_m > n.site_m[2] =>
        {
            Neighbourhood {
                site_m: n.site_m,
                shape: NeighbourhoodShape::Cylinder {
                    radius_m,
                    height_m: height_m.min(ceiling_m - n.site_m[2]),
                },
            }
        }
        _ => n,
    }
}

/// Everything needed to plan one scenario.
pub struct Planning {
    /// Start instant.
    pub start: DateTime<FixedOffset>,
    /// Sites in visiting order.
    pub ordered_sites: Vec<ResolvedSite>,
    /// Goals: the sites' neighbourhoods in order, then the depot's.
    pub goals: Vec<NeighbourhoodGoal>,
    /// Names of the goals.
    pub goal_names: Vec<String>,
    /// Dynamics.
    pub model: FlightModel,
    /// Planner's world.
    pub env: PlanningWorld,
    /// Tree tunables.
    pub settings: TreeSettings,
    /// Initial state.
    pub initial: EdgeStart,
    /// The sun, for the validator: SPA per call (azimuth, elevation) [rad].
    pub sun_direct: Arc<dyn Fn(f64) -> (f64, f64) + Send + Sync>,
    /// The wind, for the validator: its own evaluation of the scenario's
    /// (`crate::weather::check_wind`); `None` in still air.
    pub wind_for_check: Option<crate::weather::CheckWind>,
    /// A forecast's clouds, for the validator: its own evaluation
    /// (`crate::weather::check_clouds`); `None` for the flat layer.
    pub clouds_for_check: Option<crate::weather::CheckClouds>,
}

/// Subdivision of the terrain cells for the planner's clearance map.
pub fn planner_clearance_subdivision(terrain: &solar_uav_world::HeightField) -> usize {
    let k = ((terrain.cell_size_m() / PLANNER_CLEARANCE_SPACING_M).ceil() as usize).clamp(1, 16);
    let nodes = ((terrain.ncols() as u64 - 1) * k as u64 + 1)
        * ((terrain.nrows() as u64 - 1) * k as u64 + 1);
    if nodes <= PLANNER_CLEARANCE_MAX_NODES {
        k
    } else {
        ClearanceMap::default_subdivision(terrain, 100.0)
    }
}

/// Highest altitude [m] of a neighbourhood: the cylinder's top, or the
/// sphere's centre plus half its radius (the upper part a UAV enters from).
pub fn neighbourhood_top_m(n: &Neighbourhood) -> f64 {
    match n.shape {
        solar_uav_world::neighbourhood::NeighbourhoodShape::Cylinder { height_m, .. } => {
            n.site_m[2] + height_m
        }
        solar_uav_world::neighbourhood::NeighbourhoodShape::Sphere { radius_m } => {
            n.site_m[2] + 0.5 * radius_m
        }
    }
}

/// The airframe of eq. (8) from the scenario.
pub fn airframe(s: &Scenario) -> Airframe {
    let a = &s.aircraft;
    Airframe {
        motor_efficiency: a.motor_efficiency,
        wing_area_m2: a.wing_area_m2,
        weight_n: a.weight_n,
        speed_m_s: a.speed_m_s,
        parasitic_drag_coefficient: a.parasitic_drag_coefficient,
        aspect_ratio: a.aspect_ratio,
        oswald_efficiency: a.oswald_efficiency,
        air_density_kg_m3: a.air_density_kg_m3,
    }
}

/// The negative-thrust policy.
pub fn negative_thrust(s: &Scenario) -> NegativeThrustPolicy {
    match s.aircraft.negative_thrust {
        NegativeThrust::FloorAtZero => NegativeThrustPolicy::FloorAtZero,
        NegativeThrust::AsWritten => NegativeThrustPolicy::AsWritten,
    }
}

/// The cloud layer, or `None` when clouds are off.
pub fn clouds(s: &Scenario) -> Option<CloudLayer> {
    s.clouds.enabled.then_some(CloudLayer {
        z_low_m: s.clouds.z_low_m,
        z_up_m: s.clouds.z_up_m,
        beta_c_per_m: s.clouds.beta_c_per_m,
    })
}

/// U_max [rad/s].
pub fn mu_max_rad_s(s: &Scenario) -> f64 {
    s.aircraft.pitch_rate_max_deg_per_min.to_radians() / 60.0
}

/// The visiting order (indices into the file's sites).
/// For `"fastest"`, the TSP order: [`prepare`] then tries the
/// [`FASTEST_ORDER_CANDIDATES`] shortest orders with `fastest`.
pub fn visiting_order(s: &Scenario, world: &World) -> Vec<usize> {
    match s.mission.visiting_order {
        VisitingOrder::Given => (0..world.sites.len()).collect(),
        VisitingOrder::Tsp | VisitingOrder::Fastest => {
            let d = s.mission.depot;
            let pts: Vec<[f64; 3]> = world.sites.iter().map(|w| w.position_m).collect();
            visiting_order_tsp(&[d.x_m, d.y_m, d.z_m], &pts)
        }
    }
}

/// How many of the shortest Euclidean orders `visiting_order = "fastest"` plans.
pub const FASTEST_ORDER_CANDIDATES: usize = 5;

/// `visiting_order = "fastest"`: of the [`FASTEST_ORDER_CANDIDATES`] shortest
/// Euclidean orders (`order::best_orders`), the one whose `fastest` tour
/// (its own construction, deterministic) finishes first; ties and orders
/// without a tour keep the shorter order. Sets the planning's sites, goals
/// and initial heading to it.
fn choose_fastest_order(planning: &mut Planning, s: &Scenario, world: &World) {
    let d = s.mission.depot;
    let pts: Vec<[f64; 3]> = world.sites.iter().map(|w| w.position_m).collect();
    let own = FastestSettings {
        fallback_to_trees: false,
        ..FastestSettings::default()
    };
    let mut best: Option<(f64, Vec<ResolvedSite>)> = None;
    for order in best_orders(&[d.x_m, d.y_m, d.z_m], &pts, FASTEST_ORDER_CANDIDATES) {
        let sites: Vec<ResolvedSite> = order.iter().map(|&i| world.sites[i].clone()).collect();
        set_order(planning, s, sites.clone());
        let run = plan_fastest_with(&planning.problem(), &Termination::never(), &own);
        let completion_s = match &run.outcome {
            Outcome::Feasible(t) => t.completion_s(),
            Outcome::Infeasible { .. } => f64::INFINITY,
        };
        if best.as_ref().is_none_or(|(b, _)| completion_s < *b) {
            best = Some((completion_s, sites));
        }
    }
    if let Some((_, sites)) = best {
        set_order(planning, s, sites);
    }
}

/// The planning's sites, goals and initial heading for the sites in `ordered_sites`' order.
fn set_order(planning: &mut Planning, s: &Scenario, ordered_sites: Vec<ResolvedSite>) {
    let (goals, goal_names) = goals_in_order(s, &ordered_sites);
    planning.initial = initial_edge_start(s, &ordered_sites[0].position_m);
    planning.goals = goals;
    planning.goal_names = goal_names;
    planning.ordered_sites = ordered_sites;
}

/// The initial heading ψ₀ [rad].
pub fn initial_psi_rad(s: &Scenario, first_site: &[f64; 3]) -> f64 {
    match s.mission.initial_psi_deg {
        InitialHeading::Degrees(d) => d.to_radians(),
        InitialHeading::TowardFirstSite => {
            let d = s.mission.depot;
            (first_site[1] - d.y_m).atan2(first_site[0] - d.x_m)
        }
    }
}

/// Where a tour starts when it does not start at the depot: a re-plan from the
/// air. The tour starts in `state` with `energy_wh` at the scenario's start time
/// (t = 0), flies the scenario's sites in the order of the file and ends in
/// the depot's neighbourhood.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirStart {
    /// Position [m] in the local frame and attitude (θ, ψ) [rad].
    pub state: State,
    /// Energy in the battery [Wh].
    pub energy_wh: f64,
}

impl AirStart {
    /// The planner's initial state: this one at t = 0.
    pub fn edge_start(&self) -> EdgeStart {
        EdgeStart {
            state: self.state,
            energy_wh: self.energy_wh,
            t_s: 0.0,
        }
    }
}

/// Builds everything needed to plan `s` over `world`. `file` names the scenario in errors.
pub fn prepare(s: &Scenario, world: &World, file: &str) -> Result<Planning, ScenarioError> {
    prepare_with(s, world, file, None, None)
}

/// [`prepare`], taking the planner's maps from `shared` where a plan
/// prepared on the same world has already built them: the clearance map when
/// it is the same one (same terrain, flight region, distance and coverage)
/// and every shadow map whose sun direction is the same, bit for bit (start
/// times a whole number of shadow slices apart); the rest are built and kept
/// there. The maps are functions of those alone, so the plan is the same,
/// bit for bit, as [`prepare`]'s; a sweep over start times builds each once.
pub fn prepare_sharing_maps(
    s: &Scenario,
    world: &World,
    file: &str,
    shared: &SharedMaps,
) -> Result<Planning, ScenarioError> {
    prepare_with(s, world, file, None, Some(shared))
}

/// The planner's maps built by [`prepare_sharing_maps`] for the plans of one
/// sweep, kept as long as it lives. Each entry holds its terrain (so the
/// terrain's address, part of the key, is not reused while the entry lives).
#[derive(Default)]
pub struct SharedMaps {
    clearance: Mutex<Vec<(ClearanceKey, Arc<ClearanceMap>)>>,
    /// One store of shadow maps per shadow terrain.
    shadow: Mutex<Vec<Arc<SharedShadowMaps>>>,
}

// Debug shows how many maps are kept, not the maps.
impl std::fmt::Debug for SharedMaps {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let clearance = self.clearance.lock().map_or(0, |built| built.len());
        let shadow: usize = self
            .shadow
            .lock()
            .map_or(0, |stores| stores.iter().map(|s| s.map_count()).sum());
        write!(f, "SharedMaps({clearance} clearance, {shadow} shadow)")
    }
}

/// What a planner's clearance map is a function of: the terrain, the flight
/// region and the halo kept around it (bits), and the inflated distance (bits).
struct ClearanceKey {
    terrain: Arc<HeightField>,
    region_and_halo: Option<([u64; 4], u64)>,
    inflated_bits: u64,
}

impl ClearanceKey {
    fn same_as(&self, other: &ClearanceKey) -> bool {
        Arc::ptr_eq(&self.terrain, &other.terrain)
            && self.region_and_halo == other.region_and_halo
            && self.inflated_bits == other.inflated_bits
    }
}

impl SharedMaps {
    /// The store of shadow maps over `terrain`, made now if this is the first.
    fn shadow_maps_over(&self, terrain: &Arc<HeightField>) -> Arc<SharedShadowMaps> {
        // A panic while the lock is held (a bug) poisons it; the entries are still whole.
        let mut stores = self.shadow.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(store) = stores.iter().find(|s| Arc::ptr_eq(s.field(), terrain)) {
            return Arc::clone(store);
        }
        let store = Arc::new(SharedShadowMaps::new(Arc::clone(terrain)));
        stores.push(Arc::clone(&store));
        store
    }

    /// The clearance map for `key`, built by `build` (under the lock, so that
    /// threads needing the same map wait for one build) unless already kept.
    fn clearance_map<E>(
        &self,
        key: ClearanceKey,
        build: impl FnOnce() -> Result<ClearanceMap, E>,
    ) -> Result<Arc<ClearanceMap>, E> {
        // A panic while building (a bug) poisons the lock; the entries are still whole.
        let mut built = self.clearance.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, map)) = built.iter().find(|(k, _)| k.same_as(&key)) {
            return Ok(Arc::clone(map));
        }
        let map = Arc::new(build()?);
        built.push((key, Arc::clone(&map)));
        Ok(map)
    }
}

/// [`prepare`], the tour starting at `start` instead of the depot when it is
/// given. Then the sites are flown in the order of the file whatever
/// `mission.visiting_order` says (the orders it chooses are closed tours from
/// the depot; a re-plan decides its order itself), and the initial state is
/// `start` at t = 0: the planner, the lower bound, the validator and
/// summary.json all start there.
pub fn prepare_from(
    s: &Scenario,
    world: &World,
    file: &str,
    air_start: Option<&AirStart>,
) -> Result<Planning, ScenarioError> {
    prepare_with(s, world, file, air_start, None)
}

fn prepare_with(
    s: &Scenario,
    world: &World,
    file: &str,
    air_start: Option<&AirStart>,
    shared: Option<&SharedMaps>,
) -> Result<Planning, ScenarioError> {
    let start = s.start_time()?.fixed_offset();
    let horizon_s = s.planner.horizon_h * 3600.0;
    let sun = crate::sun_table::sun_track(s, &start, horizon_s, file)?;
    let order = match air_start {
        Some(_) => (0..world.sites.len()).collect(),
        None => visiting_order(s, world),
    };
    let ordered_sites: Vec<ResolvedSite> = order.iter().map(|&i| world.sites[i].clone()).collect();
    let (goals, goal_names) = goals_in_order(s, &ordered_sites);
    // Each forecast is read (and its coverage checked) once, for the planner and the check.
    let forecasts = crate::weather::Forecasts::read(s, world, file)?;
    let mut model = flight_model(s, &sun, crate::weather::wind_field(s, &forecasts, file)?);
    model.cloud_field = crate::weather::cloud_field(s, &forecasts, file)?;
    let env = planning_world(
        s,
        world,
        &sun,
        (model.max_ground_speed_m_s(), horizon_s),
        file,
        shared,
    )?;
    let settings = tree_settings(s, sample_box(s, world, &ordered_sites), horizon_s);
    let initial = match air_start {
        Some(a) => a.edge_start(),
        None => initial_edge_start(s, &ordered_sites[0].position_m),
    };
    let mut planning = Planning {
        start,
        ordered_sites,
        goals,
        goal_names,
        model,
        env,
        settings,
        initial,
        sun_direct: sun_by_spa(s, start),
        wind_for_check: crate::weather::check_wind(s, &forecasts, file)?,
        clouds_for_check: crate::weather::check_clouds(s, &forecasts, file)?,
    };
    if air_start.is_none() && s.mission.visiting_order == VisitingOrder::Fastest {
        choose_fastest_order(&mut planning, s, world);
    }
    let goals = Goals {
        clearance: &planning.env.clearance,
        ceiling_m: planning.model.ceiling_m,
        goals: &planning.goals,
        ordered_sites: &planning.ordered_sites,
    };
    check_goals_enterable(&goals, s, file)?;
    Ok(planning)
}

/// The goals: the sites' neighbourhoods in visiting order, then the depot's
/// (of the same shape), each within the flight space; and their names.
fn goals_in_order(
    s: &Scenario,
    ordered_sites: &[ResolvedSite],
) -> (Vec<NeighbourhoodGoal>, Vec<String>) {
    let d = s.mission.depot;
    let depot_goal = Neighbourhood {
        site_m: [d.x_m, d.y_m, d.z_m],
        shape: crate::world::neighbourhood_shape(s),
    };
    let mut goals: Vec<NeighbourhoodGoal> = ordered_sites
        .iter()
        .map(|r| NeighbourhoodGoal(within_flight_space(r.neighbourhood, s.mission.ceiling_m)))
        .collect();
    goals.push(NeighbourhoodGoal(within_flight_space(
        depot_goal,
        s.mission.ceiling_m,
    )));
    let mut goal_names: Vec<String> = ordered_sites.iter().map(|r| r.name.clone()).collect();
    goal_names.push("the depot".to_string());
    (goals, goal_names)
}

/// The planner's dynamics: the airframe, power and sun of the scenario, the
/// paper's control set, and the ceiling lowered by what the altitude can
/// overshoot between two sub-step boundaries, in the wind `wind`.
fn flight_model(
    s: &Scenario,
    sun: &SunTrack,
    wind: Option<Arc<dyn solar_uav_world::weather::WindField>>,
) -> FlightModel {
    let air = airframe(s);
    FlightModel {
        physics: UavPhysics {
            airframe: air,
            negative_thrust: negative_thrust(s),
            static_power_w: s.aircraft.static_power_w,
            peak_solar_power_w: peak_solar_power_w(
                s.aircraft.panel_efficiency,
                s.aircraft.panel_area_m2,
                s.energy.irradiance_w_m2,
            ),
            clouds: clouds(s),
            e_max_wh: s.energy.e_max_wh,
            theta_max_rad: s.aircraft.theta_max_deg.to_radians(),
            mu_max_rad_s: mu_max_rad_s(s),
        },
        controls: FlightModel::control_set(
            mu_max_rad_s(s),
            s.aircraft.bank_max_deg.to_radians(),
            s.aircraft.n_mu,
            s.aircraft.n_phi,
        ),
        sun: sun.clone(),
        max_substep_s: SUBSTEP_S,
        // Between two boundaries Δt apart the altitude can exceed both ends by at most
        // V·Δt/2 · sin θ_max (|ż| ≤ V sin θ_max): the ceiling is lowered by that.
        ceiling_m: s.mission.ceiling_m
            - 0.5 * air.speed_m_s * SUBSTEP_S * s.aircraft.theta_max_deg.to_radians().sin(),
        wind,
        cloud_field: None,
    }
}

/// The planner's world: the inflated clearance map and the shadow cache.
fn planning_world(
    s: &Scenario,
    world: &World,
    sun: &SunTrack,
    (max_ground_speed_m_s, horizon_s): (f64, f64),
    file: &str,
    shared: Option<&SharedMaps>,
) -> Result<PlanningWorld, ScenarioError> {
    // Clearance proven along arcs: the map is built for d_s plus half a sub-step's travel at
    // the largest ground speed (airspeed plus the wind's bound),
    // plus the independent check's search error (`brute_force_overestimate_m`: its nearest-
    // surface search may overstate a distance by that much, so it asks for d_s plus it). Without
    // the second term a tour grazing the map's bound on steep terrain (slope 6: 9.2 m > 7.5 m)
    // is proven safe by the planner and then rejected by the check.
    let inflated = s.mission.safety_distance_m
        + 0.5 * max_ground_speed_m_s * SUBSTEP_S
        + solar_uav_plan::validate::brute_force_overestimate_m(&world.terrain);
    // Over the mission's region the map covers the region and the terrain within the
    // inflated distance of it (the grid beyond is there for the shadows).
    let region_and_halo = world.flight_region_m.map(|r| {
        let halo = crate::region::clearance_halo_m(s, world.terrain.cell_size_m())
            .max(inflated + 2.0 * world.terrain.cell_size_m());
        (r, halo)
    });
    let build = || {
        let cropped = region_and_halo.map(|(r, halo)| crate::region::crop(&world.terrain, r, halo));
        let map_terrain = cropped.as_ref().unwrap_or(&world.terrain);
        ClearanceMap::build_with_subdivision(
            map_terrain,
            inflated,
            planner_clearance_subdivision(map_terrain),
        )
        .map_err(|e| {
            ScenarioError::value(
                file,
                "mission.safety_distance_m",
                s.mission.safety_distance_m,
                e,
            )
        })
    };
    let clearance = match shared {
        Some(shared) => {
            let key = ClearanceKey {
                terrain: Arc::clone(&world.terrain),
                region_and_halo: region_and_halo.map(|((x0, x1, y0, y1), halo)| {
                    (
                        [x0.to_bits(), x1.to_bits(), y0.to_bits(), y1.to_bits()],
                        halo.to_bits(),
                    )
                }),
                inflated_bits: inflated.to_bits(),
            };
            shared.clearance_map(key, build)?
        }
        None => Arc::new(build()?),
    };
    let sun_for_shadow = sun.clone();
    let sun_direction_at: solar_uav_world::shadow::SunDirectionFn =
        Box::new(move |t| sun_for_shadow.azimuth_elevation_rad_at(t));
    let shadow = match shared {
        Some(shared) => ShadowCache::sharing(
            shared.shadow_maps_over(&world.shadow_terrain),
            sun_direction_at,
            SHADOW_SLICE_S,
            horizon_s + 3600.0,
        ),
        None => ShadowCache::new(
            Arc::clone(&world.shadow_terrain),
            sun_direction_at,
            SHADOW_SLICE_S,
            horizon_s + 3600.0,
        ),
    }
    .map_err(|e| ScenarioError::value(file, "planner.horizon_h", s.planner.horizon_h, e))?;
    Ok(PlanningWorld {
        clearance,
        shadow,
        flight_region_m: world.flight_region_m,
        no_data: world.no_data.clone(),
    })
}

/// The box the trees sample from: the flight space's horizontal bounds (the
/// terrain's extent, or the mission's region of a DEM), and in altitude the
/// scenario's band or by default from the lowest neighbourhood top (or the
/// depot) up to 500 m above the cloud top (or above the highest neighbourhood
/// top without clouds). Samples lower than every neighbourhood's top only drag
/// branches into the cloud; the goal bias still draws samples inside the
/// neighbourhoods, down to the sites.
fn sample_box(s: &Scenario, world: &World, ordered_sites: &[ResolvedSite]) -> SampleBox {
    let d = s.mission.depot;
    let (x0, x1, y0, y1) = world.flight_bounds_m();
    let tops: Vec<f64> = ordered_sites
        .iter()
        .map(|r| neighbourhood_top_m(&r.neighbourhood))
        .collect();
    let z_lo = tops
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(d.z_m);
    let highest_top = tops.iter().copied().fold(d.z_m, f64::max);
    let z_hi = s.mission.ceiling_m.min(if s.clouds.enabled {
        (s.clouds.z_up_m + 500.0).max(highest_top)
    } else {
        highest_top + 500.0
    });
    SampleBox {
        x_min_m: x0,
        x_max_m: x1,
        y_min_m: y0,
        y_max_m: y1,
        z_min_m: s.planner.sample_z_min_m.unwrap_or(z_lo),
        z_max_m: s.planner.sample_z_max_m.unwrap_or(z_hi),
    }
}

/// The trees' tunables: the scenario's and the fixed ones of [`defaults`].
fn tree_settings(s: &Scenario, sample_box: SampleBox, horizon_s: f64) -> TreeSettings {
    TreeSettings {
        delta_s: s.planner.delta_s,
        k: s.planner.k,
        seed: s.planner.seed,
        goal_bias: s.planner.goal_bias,
        energy_floor_wh: s.energy.reserve_wh + s.planner.energy_margin_wh,
        sample_box,
        leg_sample_margin_m: s.planner.leg_sample_margin_m,
        horizon_s,
        suitable_tolerance_m: s.planner.suitable_tolerance_m,
        suitable_candidates: defaults::SUITABLE_CANDIDATES,
        connect_position_tolerance_m: s.planner.connect_position_tolerance_m,
        connect_heading_tolerance_rad: s.planner.connect_heading_tolerance_deg.to_radians(),
        connect_theta_tolerance_rad: defaults::CONNECT_THETA_TOLERANCE_DEG.to_radians(),
        near_gamma_m: s.planner.near_gamma_m,
        near_radius_max_m: s.planner.near_radius_max_m,
        rewire_subtree_limit: s.planner.rewire_subtree_limit as usize,
        min_improvement_wh: defaults::MIN_IMPROVEMENT_WH,
    }
}

/// Algorithm 3's tunables, fixed in [`defaults`].
pub fn shorten_settings() -> ShortenSettings {
    ShortenSettings {
        position_tolerance_m: defaults::SHORTEN_POSITION_TOLERANCE_M,
        heading_tolerance_rad: defaults::SHORTEN_HEADING_TOLERANCE_DEG.to_radians(),
    }
}

/// The initial state: at the depot, heading ψ₀, pitch θ₀, energy E₀, time 0.
fn initial_edge_start(s: &Scenario, first_site: &[f64; 3]) -> EdgeStart {
    let d = s.mission.depot;
    EdgeStart {
        state: State {
            x_m: d.x_m,
            y_m: d.y_m,
            z_m: d.z_m,
            theta_rad: s.mission.initial_theta_deg.to_radians(),
            psi_rad: initial_psi_rad(s, first_site),
        },
        energy_wh: s.energy.e0_wh,
        t_s: 0.0,
    }
}

/// The sun for the validator: NREL SPA at every call, (azimuth, elevation) [rad]
/// at `t` [s after `start`].
fn sun_by_spa(
    s: &Scenario,
    start: DateTime<FixedOffset>,
) -> Arc<dyn Fn(f64) -> (f64, f64) + Send + Sync> {
    let (lat, lon) = (s.place.latitude_deg, s.place.longitude_deg);
    // The check of every tour of a plan asks for the same instants (the tours share the
    // start and the one-second sub-step grid): each instant's SPA result is kept, so it is
    // computed once, and every answer is still SPA's at that instant.
    let known: std::sync::Mutex<std::collections::HashMap<i64, (f64, f64)>> = Default::default();
    Arc::new(move |t: f64| {
        let micros = (t * 1e6).round() as i64;
        let lookup =
            |known: &std::collections::HashMap<i64, (f64, f64)>| known.get(&micros).copied();
        if let Some(direction) = known.lock().ok().as_deref().and_then(lookup) {
            return direction;
        }
        let when = start + chrono::Duration::microseconds(micros);
        let direction = match solar_uav_model::sun::sun_position(lat, lon, 0.0, &when) {
            Ok(p) => (p.azimuth_deg.to_radians(), p.elevation_deg.to_radians()),
            Err(_) => (0.0, -1.0),
        };
        if let Ok(mut known) = known.lock() {
            known.insert(micros, direction);
        }
        direction
    })
}

impl Planning {
    /// The planner's problem: dynamics, world, goals in order, tunables and initial state.
    pub fn problem(&self) -> solar_uav_plan::planner::MissionProblem<'_> {
        solar_uav_plan::planner::MissionProblem {
            model: &self.model,
            env: &self.env,
            goals: self
                .goals
                .iter()
                .map(|g| g as &dyn solar_uav_plan::trees::GoalRegion)
                .collect(),
            settings: self.settings.clone(),
            shortening: shorten_settings(),
            initial: self.initial,
        }
    }

    /// The independent validator's setup for this scenario.
    pub fn validation_setup<'a>(&'a self, s: &Scenario, world: &'a World) -> ValidationSetup<'a> {
        ValidationSetup {
            // The aircraft the planner models: the check is independent in its integrator,
            // sun, shadow and clearance, not in the physics of the UAV.
            physics: self.model.physics,
            terrain: &world.terrain,
            shadow_terrain: &world.shadow_terrain,
            no_data: world.no_data.as_deref(),
            flight_region_m: world.flight_region_m,
            safety_distance_m: s.mission.safety_distance_m,
            // The tour's own E_0: the scenario's, or the energy of a start in the air.
            e0_wh: self.initial.energy_wh,
            reserve_wh: s.energy.reserve_wh,
            phi_max_rad: s.aircraft.bank_max_deg.to_radians(),
            initial: self.initial.state,
            ceiling_m: s.mission.ceiling_m,
            // The scenario's neighbourhoods, not the planner's (cut at the ceiling): the
            // validator checks the ceiling itself. Every site and the depot share one shape.
            goals: self
                .goals
                .iter()
                .map(|g| match self.ordered_sites.first() {
                    Some(r) => Neighbourhood {
                        site_m: g.0.site_m,
                        shape: r.neighbourhood.shape,
                    },
                    None => g.0,
                })
                .collect(),
            goal_names: self.goal_names.clone(),
            sun: &*self.sun_direct,
            step_s: 1.0,
            wind: self
                .wind_for_check
                .as_deref()
                .map(|w| w as &(dyn Fn(f64, f64, f64, f64) -> [f64; 3] + Sync)),
            clouds_at: self
                .clouds_for_check
                .as_deref()
                .map(|c| c as &solar_uav_plan::validate::CloudsAt),
        }
    }
}

/// A tour sampled every second by the planner's dynamics and checked by the
/// independent validator.
#[derive(Debug, Clone)]
pub struct CheckedTour {
    /// The samples with their powers: the rows of `trajectory.csv`.
    pub rows: Vec<(Sample, SubstepPowers)>,
    /// The validator's verdict and figures.
    pub report: ValidationReport,
}

impl CheckedTour {
    /// Whether the independent validator accepted the tour.
    pub fn is_valid(&self) -> bool {
        self.report.violation.is_none()
    }
}

/// A scenario ready to plan: the scenario with every position resolved, its
/// world and its planning problem, which every step after setup needs together.
pub struct Prepared {
    /// The scenario, geographic positions resolved into the local frame.
    pub scenario: Scenario,
    /// Its world.
    pub world: World,
    /// Its planning problem.
    pub planning: Planning,
}

impl Prepared {
    /// Builds the world of `scenario` (resolving its geographic positions) and
    /// its planning problem. `file` names the scenario in errors.
    pub fn new(scenario: Scenario, file: &str) -> Result<Prepared, ScenarioError> {
        Prepared::new_from(scenario, file, None)
    }

    /// [`Prepared::new`] for a tour that starts at `air_start` when it is
    /// given ([`prepare_from`]).
    pub fn new_from(
        mut scenario: Scenario,
        file: &str,
        air_start: Option<&AirStart>,
    ) -> Result<Prepared, ScenarioError> {
        let world = crate::world::build_world_resolving(&mut scenario, file)?;
        let planning = prepare_from(&scenario, &world, file, air_start)?;
        Ok(Prepared {
            scenario,
            world,
            planning,
        })
    }

    /// The independent validator's setup.
    pub fn validation_setup(&self) -> ValidationSetup<'_> {
        self.planning.validation_setup(&self.scenario, &self.world)
    }

    /// The proven lower bound on the completion time for this visiting order
    /// [s]: the shortest connected path from the start through the
    /// neighbourhoods in order, around every column the ceiling leaves no
    /// room to pass, with the least vertical travel, over V
    /// (`solar_uav_plan::bound`; docs/PLANNER.md says why it is a bound).
    /// In a wind it goes at the fastest ground speed V + |w| around the
    /// terrain; in a uniform wind it is also at least the straight-gap bound
    /// that takes each leg's direction against the wind into account
    /// ([`straight_gap_lower_bound_in_uniform_wind_s`]).
    pub fn lower_bound_s(&self) -> f64 {
        let setup = self.validation_setup();
        let s = setup.initial;
        let uniform = self
            .planning
            .model
            .wind
            .as_deref()
            .filter(|w| w.is_uniform())
            .map(|w| {
                straight_gap_lower_bound_in_uniform_wind_s(
                    [s.x_m, s.y_m, s.z_m],
                    &setup.goals,
                    self.planning.model.physics.airframe.speed_m_s,
                    w.wind_enu_m_s(s.x_m, s.y_m, s.z_m, 0.0),
                )
            })
            .unwrap_or(0.0);
        let around = connected_lower_bound(&BoundInput {
            start_m: [s.x_m, s.y_m, s.z_m],
            goals: &setup.goals,
            terrain: &self.world.terrain,
            safety_distance_m: self.scenario.mission.safety_distance_m,
            ceiling_m: self.scenario.mission.ceiling_m,
            // The fastest the UAV can go over the ground: the airspeed plus the wind's bound.
            speed_m_s: self.planning.model.max_ground_speed_m_s(),
            epsilon_m: BOUND_EPSILON_M,
            max_rounds: BOUND_MAX_ROUNDS,
        })
        .time_s;
        around.max(uniform)
    }

    /// Samples the tour `segments` every second and runs the independent check on it.
    pub fn sample_and_check(&self, segments: &[Segment]) -> CheckedTour {
        self.planning
            .sample_and_check(&self.scenario, &self.world, segments)
    }
}

impl Planning {
    /// Samples the tour `segments` every second with the planner's dynamics
    /// and runs the independent check of `scenario` over `world` on it.
    pub fn sample_and_check(
        &self,
        scenario: &Scenario,
        world: &World,
        segments: &[Segment],
    ) -> CheckedTour {
        let rows = sample_tour(&self.model, &self.env, &self.initial, segments);
        let samples: Vec<Sample> = rows.iter().map(|(s, _)| *s).collect();
        let setup = self.validation_setup(scenario, world);
        let report = validate_tour(&setup, segments, &samples);
        CheckedTour { rows, report }
    }
}

#[cfg(test)]
mod within_flight_space_tests {
    use super::*;

    fn cylinder(z: f64, h: f64) -> Neighbourhood {
        Neighbourhood {
            site_m: [0.0, 0.0, z],
            shape: NeighbourhoodShape::Cylinder {
                radius_m: 2000.0,
                height_m: h,
            },
        }
    }

    #[test]
    fn cylinder_is_cut_at_the_ceiling_and_nothing_flyable_is_lost() {
        // Depot at 7850 m, 500 m high, ceiling 8000 m: the planner's goal is 150 m high.
        let cut = within_flight_space(cylinder(7850.0, 500.0), 8000.0);
        assert_eq!(cut, cylinder(7850.0, 150.0));
        // Every point under the ceiling is in the cut goal iff it is in the original.
        for z in [7849.0, 7850.0, 7900.0, 7999.9, 8000.0] {
            for x in [0.0, 1999.0, 2001.0] {
                assert_eq!(
                    cut.contains_point(x, 0.0, z),
                    cylinder(7850.0, 500.0).contains_point(x, 0.0, z)
                );
            }
        }
        assert!(!cut.contains_point(0.0, 0.0, 8000.1));
    }

    #[test]
    fn low_cylinders_spheres_and_no_ceiling_are_kept() {
        assert_eq!(
            within_flight_space(cylinder(7000.0, 500.0), 8000.0),
            cylinder(7000.0, 500.0)
        );
        assert_eq!(
            within_flight_space(cylinder(8100.0, 500.0), 8000.0),
            cylinder(8100.0, 500.0)
        );
        assert_eq!(
            within_flight_space(cylinder(7850.0, 500.0), f64::INFINITY),
            cylinder(7850.0, 500.0)
        );
        let sphere = Neighbourhood {
            site_m: [0.0, 0.0, 7900.0],
            shape: NeighbourhoodShape::Sphere { radius_m: 500.0 },
        };
        assert_eq!(within_flight_space(sphere, 8000.0), sphere);
    }
}

#[cfg(test)]
mod sun_by_spa_tests {
    use super::*;

    /// The check's sun answers SPA's own result at every instant, whether it
    /// is asked for the first time or again (its kept results are SPA's),
    /// for instants on and off the whole second.
    #[test]
    fn the_checks_sun_is_spa_at_every_instant_asked_again_or_not() {
        let s = Scenario::paper();
        let start = s.start_time().unwrap().fixed_offset();
        let sun = sun_by_spa(&s, start);
        let spa = |t: f64| {
            let when = start + chrono::Duration::microseconds((t * 1e6).round() as i64);
            let p = solar_uav_model::sun::sun_position(
                s.place.latitude_deg,
                s.place.longitude_deg,
                0.0,
                &when,
            )
            .unwrap();
            (p.azimuth_deg.to_radians(), p.elevation_deg.to_radians())
        };
        let times = [
            0.0, 1.0, 2.0, 2.5, 3600.0, 0.0, 7200.0, 7200.25, 2.5, 3600.0,
        ];
        for t in times {
            let (a, e) = sun(t);
            let (a_spa, e_spa) = spa(t);
            assert_eq!(
                (a.to_bits(), e.to_bits()),
                (a_spa.to_bits(), e_spa.to_bits()),
                "t = {t}"
            );
        }
        // Kept results are per instant: a second later is another sun.
        assert_ne!(sun(10.0), sun(11.0));
    }
}
