//! Small seeded scenarios for the `fastest` and bound tests: a plain at
//! 7.3 km with Gaussian peaks rising above the 8 km ceiling, clouds up to
//! the ceiling as in the built-in scenario, two or three sites on the plain
//! and a depot at 7.85 km; the planner's world (clearance map and shadow
//! cache) and the independent validator's setup built the way a mission
//! builds them.

#![allow(dead_code)]

use std::sync::Arc;

use solar_uav_model::harvest::{peak_solar_power_w, CloudLayer};
use solar_uav_model::kinematics::State;
use solar_uav_model::power::{Airframe, NegativeThrustPolicy};
use solar_uav_model::sun::{sun_position, SunTrack};
use solar_uav_plan::bound::{connected_lower_bound, BoundInput, ConnectedBound};
use solar_uav_plan::flight::{EdgeStart, Environment, FlightModel, UavPhysics};
use solar_uav_plan::planner::{MissionProblem, NeighbourhoodGoal};
use solar_uav_plan::shorten::ShortenSettings;
use solar_uav_plan::trees::{GoalRegion, SampleBox, TreeSettings};
use solar_uav_plan::validate::{brute_force_overestimate_m, ValidationSetup};
use solar_uav_world::clearance::ClearanceMap;
use solar_uav_world::height_field::HeightField;
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};
use solar_uav_world::shadow::ShadowCache;
use solar_uav_world::synthetic::{splitmix64, Peak, SyntheticRange};

/// Ceiling of the flight space [m].
pub const CEILING_M: f64 = 8000.0;
/// d_s [m].
pub const SAFETY_M: f64 = 100.0;
/// V [m/s].
pub const SPEED_M_S: f64 = 15.0;

/// A number in [0, 1) from `(seed, i)`.
pub fn uniform(seed: u64, i: u64) -> f64 {
    (splitmix64(seed ^ splitmix64(i.wrapping_add(0x5151))) >> 11) as f64 / (1u64 << 53) as f64
}

/// The planner's world: clearance for d_s + V·Δt/2 + the check's search error, and shadows.
pub struct World {
    pub clearance: ClearanceMap,
    pub shadow: ShadowCache,
}

impl Environment for World {
    fn is_clear(&self, x: f64, y: f64, z: f64) -> bool {
        self.clearance.is_clear(x, y, z)
    }
    fn is_lit(&self, x: f64, y: f64, z: f64, t: f64) -> bool {
        self.shadow.is_lit(x, y, z, t)
    }
}

/// Everything a test needs.
pub struct Scenario {
    pub terrain: Arc<HeightField>,
    pub world: World,
    pub model: FlightModel,
    pub goals: Vec<NeighbourhoodGoal>,
    /// The validator's neighbourhoods (not cut at the ceiling).
    pub neighbourhoods: Vec<Neighbourhood>,
    pub settings: TreeSettings,
    pub initial: EdgeStart,
    pub start: chrono::DateTime<chrono::FixedOffset>,
    pub sun: Arc<dyn Fn(f64) -> (f64, f64) + Send + Sync>,
    pub reserve_wh: f64,
}

/// What to vary.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub seed: u64,
    pub sites: usize,
    pub peaks: usize,
    pub e0_wh: f64,
    pub start_hour: u32,
    pub reserve_wh: f64,
    pub k: u64,
    /// Side of the square terrain [m].
    pub side_m: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 1,
            sites: 2,
            peaks: 4,
            e0_wh: 10.0,
            start_hour: 13,
            reserve_wh: 0.0,
            k: 1500,
            side_m: 16_000.0,
        }
    }
}

fn airframe() -> Airframe {
    Airframe {
        motor_efficiency: 0.65,
        wing_area_m2: 0.787,
        weight_n: 25.0,
        speed_m_s: SPEED_M_S,
        parasitic_drag_coefficient: 0.011,
        aspect_ratio: 3.2,
        oswald_efficiency: 0.8,
        air_density_kg_m3: 1.29,
    }
}

/// The seeded scenario.
pub fn scenario(o: &Options) -> Scenario {
    let side = o.side_m;
    let depot = [side / 2.0, side / 2.0, 7850.0];
    // Sites on the plain, 4 km from the depot and each other at least, 2 km in from the edges.
    let mut sites: Vec<[f64; 2]> = Vec::new();
    let mut i = 0u64;
    while sites.len() < o.sites && i < 100_000 {
        let p = [
            2000.0 + (side - 4000.0) * uniform(o.seed, 2 * i),
            2000.0 + (side - 4000.0) * uniform(o.seed, 2 * i + 1),
        ];
        i += 1;
        let far = |q: [f64; 2], d: f64| (p[0] - q[0]).hypot(p[1] - q[1]) >= d;
        if far([depot[0], depot[1]], 4000.0) && sites.iter().all(|s| far(*s, 4000.0)) {
            sites.push(p);
        }
    }
    // Peaks 1.2–2.5 km above the plain (above the ceiling), 2.4 km from sites and depot.
    let mut peaks = Vec::new();
    let mut j = 0u64;
    while peaks.len() < o.peaks && j < 100_000 {
        let p = [
            side * uniform(o.seed ^ 0xabc, 2 * j),
            side * uniform(o.seed ^ 0xabc, 2 * j + 1),
        ];
        j += 1;
        let far = |q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) >= 2400.0;
        if far([depot[0], depot[1]]) && sites.iter().all(|s| far(*s)) {
            peaks.push(Peak {
                x_m: p[0],
                y_m: p[1],
                height_m: 1200.0 + 1300.0 * uniform(o.seed ^ 0xdef, j),
                radius_m: 300.0 + 300.0 * uniform(o.seed ^ 0x123, j),
            });
        }
    }
    let range = SyntheticRange {
        x_min_m: 0.0,
        y_min_m: 0.0,
        width_m: side,
        depth_m: side,
        cell_size_m: 50.0,
        base_height_m: 7300.0,
        peaks,
        ridges: vec![],
        noise_amplitude_m: 60.0,
        noise_wavelength_m: 2500.0,
        seed: o.seed,
    };
    let terrain = Arc::new(range.generate_height_field().expect("terrain"));
    let start = chrono::DateTime::parse_from_rfc3339(&format!(
        "2021-01-01T{:02}:00:00+11:00",
        o.start_hour
    ))
    .expect("time");
    let horizon_s = 10.0 * 3600.0;
    let sun = SunTrack::compute(-33.87, 151.21, &start, horizon_s + 3600.0, 60.0).expect("sun");
    let inflated = SAFETY_M + 0.5 * SPEED_M_S + brute_force_overestimate_m(&terrain);
    let clearance = ClearanceMap::build_with_subdivision(&terrain, inflated, 4).expect("clearance");
    let sun_for_shadow = sun.clone();
    let shadow = ShadowCache::new(
        Arc::clone(&terrain),
        Box::new(move |t| sun_for_shadow.azimuth_elevation_rad_at(t)),
        180.0,
        horizon_s + 3600.0,
    )
    .expect("shadow");
    let theta_max = 10f64.to_radians();
    let mu_max = 1f64.to_radians() / 60.0;
    let model = FlightModel {
        physics: UavPhysics {
            airframe: airframe(),
            negative_thrust: NegativeThrustPolicy::FloorAtZero,
            static_power_w: 3.9,
            peak_solar_power_w: peak_solar_power_w(0.17, 0.525, 1367.0),
            clouds: Some(CloudLayer {
                z_low_m: 3500.0,
                z_up_m: 8000.0,
                beta_c_per_m: 0.01,
            }),
            e_max_wh: 20.0,
            theta_max_rad: theta_max,
            mu_max_rad_s: mu_max,
        },
        controls: FlightModel::control_set(mu_max, 5f64.to_radians(), 2, 2),
        sun,
        max_substep_s: 1.0,
        ceiling_m: CEILING_M - 0.5 * SPEED_M_S * theta_max.sin(),
        wind: None,
        cloud_field: None,
    };
    let shape = NeighbourhoodShape::Cylinder {
        radius_m: 1500.0,
        height_m: 500.0,
    };
    let mut neighbourhoods: Vec<Neighbourhood> = sites
        .iter()
        .map(|p| Neighbourhood {
            site_m: [
                p[0],
                p[1],
                terrain
                    .height_at_m(p[0], p[1])
                    .expect("site on the terrain"),
            ],
            shape,
        })
        .collect();
    neighbourhoods.push(Neighbourhood {
        site_m: depot,
        shape,
    });
    let goals = neighbourhoods
        .iter()
        .map(|n| {
            let cut = match n.shape {
                NeighbourhoodShape::Cylinder { radius_m, height_m } => {
                    NeighbourhoodShape::Cylinder {
                        radius_m,
                        height_m: height_m.min(CEILING_M - n.site_m[2]),
                    }
                }
                s => s,
            };
            NeighbourhoodGoal(Neighbourhood {
                site_m: n.site_m,
                shape: cut,
            })
        })
        .collect();
    let settings = TreeSettings {
        delta_s: 120.0,
        k: o.k,
        seed: o.seed,
        goal_bias: 0.15,
        energy_floor_wh: o.reserve_wh + 0.2,
        sample_box: SampleBox {
            x_min_m: 0.0,
            x_max_m: side,
            y_min_m: 0.0,
            y_max_m: side,
            z_min_m: 7700.0,
            z_max_m: CEILING_M,
        },
        leg_sample_margin_m: None,
        horizon_s,
        suitable_tolerance_m: 10.0,
        suitable_candidates: 3,
        connect_position_tolerance_m: 100.0,
        connect_heading_tolerance_rad: 3f64.to_radians(),
        connect_theta_tolerance_rad: 0.01f64.to_radians(),
        near_gamma_m: 3000.0,
        near_radius_max_m: 800.0,
        rewire_subtree_limit: 256,
        min_improvement_wh: 1e-6,
    };
    let first = neighbourhoods[0].site_m;
    let initial = EdgeStart {
        state: State {
            x_m: depot[0],
            y_m: depot[1],
            z_m: depot[2],
            theta_rad: 0.0,
            psi_rad: (first[1] - depot[1]).atan2(first[0] - depot[0]),
        },
        energy_wh: o.e0_wh,
        t_s: 0.0,
    };
    let sun_direct: Arc<dyn Fn(f64) -> (f64, f64) + Send + Sync> = Arc::new(move |t: f64| {
        let when = start + chrono::Duration::microseconds((t * 1e6).round() as i64);
        match sun_position(-33.87, 151.21, 0.0, &when) {
            Ok(p) => (p.azimuth_deg.to_radians(), p.elevation_deg.to_radians()),
            Err(_) => (0.0, -1.0),
        }
    });
    Scenario {
        terrain,
        world: World { clearance, shadow },
        model,
        goals,
        neighbourhoods,
        settings,
        initial,
        start,
        sun: sun_direct,
        reserve_wh: o.reserve_wh,
    }
}

impl Scenario {
    /// The planning problem.
    pub fn problem(&self) -> MissionProblem<'_> {
        MissionProblem {
            model: &self.model,
            env: &self.world,
            goals: self.goals.iter().map(|g| g as &dyn GoalRegion).collect(),
            settings: self.settings.clone(),
            shortening: ShortenSettings {
                position_tolerance_m: 800.0,
                heading_tolerance_rad: 20f64.to_radians(),
            },
            initial: self.initial,
        }
    }

    /// The independent validator's setup.
    pub fn validation(&self) -> ValidationSetup<'_> {
        ValidationSetup {
            physics: UavPhysics {
                airframe: self.model.physics.airframe,
                negative_thrust: self.model.physics.negative_thrust,
                static_power_w: self.model.physics.static_power_w,
                peak_solar_power_w: self.model.physics.peak_solar_power_w,
                clouds: self.model.physics.clouds,
                e_max_wh: self.model.physics.e_max_wh,
                theta_max_rad: self.model.physics.theta_max_rad,
                mu_max_rad_s: self.model.physics.mu_max_rad_s,
            },
            terrain: &self.terrain,
            shadow_terrain: &self.terrain,
            no_data: None,
            flight_region_m: None,
            safety_distance_m: SAFETY_M,
            e0_wh: self.initial.energy_wh,
            reserve_wh: self.reserve_wh,
            phi_max_rad: 5f64.to_radians(),
            initial: self.initial.state,
            ceiling_m: CEILING_M,
            goals: self.neighbourhoods.clone(),
            goal_names: (0..self.neighbourhoods.len())
                .map(|i| format!("goal {i}"))
                .collect(),
            sun: &*self.sun,
            step_s: 1.0,
            wind: None,
            clouds_at: None,
        }
    }

    /// The start [m].
    pub fn start_m(&self) -> [f64; 3] {
        let s = self.initial.state;
        [s.x_m, s.y_m, s.z_m]
    }

    /// The connected lower bound of this scenario (ε = 10 m, 64 rounds).
    pub fn connected_bound(&self) -> ConnectedBound {
        connected_lower_bound(&BoundInput {
            start_m: self.start_m(),
            goals: &self.neighbourhoods,
            terrain: &self.terrain,
            safety_distance_m: SAFETY_M,
            ceiling_m: CEILING_M,
            speed_m_s: SPEED_M_S,
            epsilon_m: 10.0,
            max_rounds: 64,
        })
    }
}
