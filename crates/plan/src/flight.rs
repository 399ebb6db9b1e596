//! The state propagator: one edge of a tree is a constant control held for a
//! duration; this module integrates the kinematics (1) exactly and the
//! battery (9) with the harvest (4) and the motor power (8), and checks the
//! constraints along the whole arc.
//!
//! **The canonical dynamics.** An edge of duration `T` is cut into
//! `m = ⌈T / 1 s⌉` equal sub-steps. In each sub-step the powers are taken at
//! its midpoint (attitude θ, ψ exact — they are linear in time —, position at
//! the middle of the chord between the sub-step's ends, which the exact
//! kinematics give; sun direction and terrain shadow at that instant) and held
//! constant, so the battery step is exact for that piecewise-constant power.
//! The chord's middle lies within `V²Δt²κ/8` of the arc's (0.1 m at full
//! bank), and saves a second closed-form evaluation per sub-step. The planner, the replay of a tour and
//! the trajectory output all use this one definition; the validator
//! (`validate`) recomputes it with its own, brute-force world queries.
//!
//! **Wind.** With a wind field `w` ([`FlightModel::wind`]) the ground
//! position is the air position plus the drift `∫ w dt`; the attitude, and so
//! every power, is the still-air one (θ̇ = μ and ψ̇ = g tan φ / V hold in the air
//! mass). The drift over a sub-step is `Δt · w(m, t_mid)` at the sub-step's
//! predicted middle `m` (the air chord's middle plus the drift so far plus half
//! a sub-step of the previous sub-step's wind): exact for a uniform wind, whose
//! drift is `w t`; second order in Δt otherwise (the independent check integrates
//! the same equations by RK4 at its own steps).
//!
//! **Constraints along the arc.** Clearance (10d) is checked at every
//! sub-step boundary against a clearance map built for
//! `d_s + (V + W)·Δt/2` (the caller builds it so; W bounds the wind's speed,
//! [`FlightModel::max_ground_speed_m_s`]): the distance to the surface is
//! 1-Lipschitz along a path travelled at ground speed at most V + W, so
//! clearance at the boundaries with that extra half-step proves it for every
//! point of the arc (with a varying wind, for the path the sub-steps define). Energy is linear inside a sub-step, so checking the boundaries proves
//! (10e) for the whole arc. `|θ| ≤ θ_max` holds on the arc iff it holds at
//! both ends (θ is linear).
//!
//! **Queries skipped by certificates.** Clearance at a boundary and the line
//! of sight at a sub-step's midpoint are asked of the world only where no
//! certificate already answers them: a query may answer with a ball
//! ([`Environment::clear_radius_m`], [`Environment::sight_ball`]) inside which
//! the world's own answer is the same (clear; lit, or in shade), and the points of the next
//! sub-steps, at most `(V + W) Δt` apart, are taken as answered while they
//! stay inside it. This changes no answer, so no edge, boundary or energy
//! (tested against asking at every sub-step); it only saves the queries.
//!
//! **The sun along a tree's edges.** The sun at a sub-step's midpoint
//! depends on its instant alone, and a tree's edges share their instants
//! (SuitableInput's candidates start at one vertex, the vertices of one depth
//! at one sum of δ's): a tree keeps the values it looked up
//! ([`SunAlongEdges`]), the same bits as looking them up again.

use solar_uav_model::battery::{battery_net_power_w, battery_step};
use solar_uav_model::harvest::{
    cloud_attenuation_factor, cosine_of_incidence, panel_normal_enu_from_sin_cos, solar_power_w,
    CloudLayer,
};
use solar_uav_model::kinematics::{
    discrete_control_set, propagate_exact, Control, State, UniformArcStepper,
};
use solar_uav_model::power::{
    motor_power_from_sin_cos_w, Airframe, MotorPowerTerms, NegativeThrustPolicy,
};
use solar_uav_model::sun::SunTrack;
use solar_uav_world::weather::{CloudField, WindField};
pub use solar_uav_world::SightBall;
use std::sync::Arc;

/// The world as the planner sees it: the validity checker and the shadow.
pub trait Environment: Sync {
    /// Eq. (3) with the planner's inflated safety distance: true when
    /// `(x, y, z)` [m] is at least that far from the terrain (false outside it).
    fn is_clear(&self, x_m: f64, y_m: f64, z_m: f64) -> bool;
    /// Line of sight `l` of eq. (4) at `(x, y, z)` [m] and `t_s` [s after the start].
    fn is_lit(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> bool;
    /// [`Environment::is_clear`] with a certificate: `Some(r)` when the point
    /// is clear, every point within `r` [m] (Euclidean) of it being clear as
    /// well, by `is_clear`'s own answer; `None` when it is not clear. The
    /// default knows nothing around a point (`r` = 0).
    fn clear_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> Option<f64> {
        self.is_clear(x_m, y_m, z_m).then_some(0.0)
    }
    /// [`Environment::is_lit`] with a certificate either way: the line of
    /// sight at the point and `t_s`, every point within the ball's radius of
    /// it having the same answer by `is_lit`, at every instant from `t_s` to
    /// the ball's `until_s`. The default knows nothing around a point
    /// (radius 0, until `t_s`).
    fn sight_ball(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> SightBall {
        SightBall {
            lit: self.is_lit(x_m, y_m, z_m, t_s),
            radius_m: 0.0,
            until_s: t_s,
        }
    }
}

/// The UAV's physics, the same for the planner and the independent check:
/// the airframe and power of (5)–(8), the panels and clouds of (4), the
/// battery of (9) and the bounds on θ and its rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavPhysics {
    /// Airframe of eq. (8).
    pub airframe: Airframe,
    /// What eq. (8) does where negative.
    pub negative_thrust: NegativeThrustPolicy,
    /// P_0 [W].
    pub static_power_w: f64,
    /// η_s A_s G [W].
    pub peak_solar_power_w: f64,
    /// Cloud layer, `None` when clouds are off.
    pub clouds: Option<CloudLayer>,
    /// E_max [Wh].
    pub e_max_wh: f64,
    /// Bound on |θ| [rad].
    pub theta_max_rad: f64,
    /// U_max [rad/s].
    pub mu_max_rad_s: f64,
}

/// Everything the dynamics need besides the world.
#[derive(Debug, Clone)]
pub struct FlightModel {
    /// The UAV's physics.
    pub physics: UavPhysics,
    /// The control set U.
    pub controls: Vec<Control>,
    /// Sun over the mission.
    pub sun: SunTrack,
    /// Longest sub-step of the energy integration [s] (1 s).
    pub max_substep_s: f64,
    /// Highest altitude a sub-step boundary may have [m] (the ceiling of the
    /// flight space less the overshoot possible between boundaries);
    /// `f64::INFINITY` for none.
    pub ceiling_m: f64,
    /// The wind the UAV flies in, `None` for still air.
    pub wind: Option<Arc<dyn WindField>>,
    /// Where the cloud is when a forecast gives it (its base and top vary
    /// over the ground and in time; β_c is the layer's of
    /// [`UavPhysics::clouds`]); `None`: the flat layer of
    /// [`UavPhysics::clouds`].
    pub cloud_field: Option<Arc<dyn CloudField>>,
}

impl FlightModel {
    /// True when the state can still stay under the ceiling: climbing at θ > 0,
    /// the least further rise is the one pitching down at U_max until level,
    /// `V (1 − cos θ) / U_max` (exact for eq. (1)); a state that cannot avoid
    /// the ceiling is an inevitable violation and is refused at once.
    pub fn can_stay_below_ceiling(&self, state: &State) -> bool {
        self.can_stay_below_ceiling_at(state.z_m, state.theta_rad, state.theta_rad.cos())
    }

    /// [`FlightModel::can_stay_below_ceiling`] from the altitude `z_m` [m], θ
    /// [rad] and its cosine [1].
    pub fn can_stay_below_ceiling_at(&self, z_m: f64, theta_rad: f64, cos_theta: f64) -> bool {
        if !self.ceiling_m.is_finite() {
            return true;
        }
        let rise = if theta_rad > 0.0 {
            self.physics.airframe.speed_m_s * (1.0 - cos_theta) / self.physics.mu_max_rad_s
        } else {
            0.0
        };
        z_m + rise <= self.ceiling_m
    }
}

impl FlightModel {
    /// The largest ground speed [m/s]: the airspeed V plus the bound on the
    /// wind's speed (V in still air).
    pub fn max_ground_speed_m_s(&self) -> f64 {
        self.physics.airframe.speed_m_s + self.wind.as_ref().map_or(0.0, |w| w.max_speed_m_s())
    }

    /// The wind's drift [m, ENU] over `duration_s` [s] from `state` at `t_s`
    /// [s after the start], as far as it can be told without flying: exact
    /// (`true`) in still air (zero) and in a uniform wind (`w · duration`);
    /// otherwise the wind at the start held for the duration (`false`: an
    /// estimate, for choosing controls, never for proving anything).
    pub fn drift_estimate_m(&self, state: &State, t_s: f64, duration_s: f64) -> ([f64; 3], bool) {
        match &self.wind {
            None => ([0.0; 3], true),
            Some(w) => {
                let v = w.wind_enu_m_s(state.x_m, state.y_m, state.z_m, t_s);
                (v.map(|c| c * duration_s), w.is_uniform())
            }
        }
    }

    /// The control set U of section 4.1 from U_max [rad/s], Φ_max [rad], n_μ, n_φ.
    pub fn control_set(mu_max_rad_s: f64, phi_max_rad: f64, n_mu: u32, n_phi: u32) -> Vec<Control> {
        discrete_control_set(mu_max_rad_s, phi_max_rad, n_mu, n_phi)
    }

    /// Powers at one instant: (P_s, P_m, lit) [W, W, bool], for `state`, bank
    /// `phi_rad` [rad] and `t_s` [s].
    pub fn powers_at(
        &self,
        env: &dyn Environment,
        state: &State,
        phi_rad: f64,
        t_s: f64,
    ) -> (f64, f64, bool) {
        let (p_s, p_m, lit, _) = self.powers_at_attitude(
            env,
            [state.x_m, state.y_m, state.z_m],
            state.theta_rad.sin_cos(),
            state.psi_rad.sin_cos(),
            phi_rad.sin_cos(),
            t_s,
        );
        (p_s, p_m, lit)
    }

    /// [`FlightModel::powers_at`] from the position [m] and the `(sin, cos)`
    /// pairs [1] of θ, ψ and φ at `t_s` [s]: (P_s [W], P_m [W], lit, sun
    /// elevation [°]).
    pub fn powers_at_attitude(
        &self,
        env: &dyn Environment,
        position_m: [f64; 3],
        sin_cos_theta: (f64, f64),
        sin_cos_psi: (f64, f64),
        sin_cos_phi: (f64, f64),
        t_s: f64,
    ) -> (f64, f64, bool, f64) {
        let p_m = self.motor_power_w(sin_cos_theta);
        let (p_s, lit, elevation) = self.solar_power_at_attitude(
            env,
            position_m,
            sin_cos_theta,
            sin_cos_psi,
            sin_cos_phi,
            t_s,
        );
        (p_s, p_m, lit, elevation)
    }

    /// P_m of eq. (8) without P_0 [W] from the `(sin, cos)` of θ [1].
    pub fn motor_power_w(&self, sin_cos_theta: (f64, f64)) -> f64 {
        motor_power_from_sin_cos_w(
            &self.physics.airframe,
            sin_cos_theta.0,
            sin_cos_theta.1,
            self.physics.negative_thrust,
        )
    }

    /// P_s of eq. (4) at the position [m] and attitude (`(sin, cos)` pairs
    /// [1] of θ, ψ, φ) at `t_s` [s]: (P_s [W], lit, sun elevation [°]).
    pub fn solar_power_at_attitude(
        &self,
        env: &dyn Environment,
        position_m: [f64; 3],
        sin_cos_theta: (f64, f64),
        sin_cos_psi: (f64, f64),
        sin_cos_phi: (f64, f64),
        t_s: f64,
    ) -> (f64, bool, f64) {
        self.solar_power_with_line_of_sight(
            position_m,
            sin_cos_theta,
            sin_cos_psi,
            sin_cos_phi,
            t_s,
            || env.is_lit(position_m[0], position_m[1], position_m[2], t_s),
        )
    }

    /// [`FlightModel::solar_power_at_attitude`] with the line of sight `l`
    /// of eq. (4) given by `line_of_sight`, asked only when the sun is up.
    pub fn solar_power_with_line_of_sight(
        &self,
        position_m: [f64; 3],
        sin_cos_theta: (f64, f64),
        sin_cos_psi: (f64, f64),
        sin_cos_phi: (f64, f64),
        t_s: f64,
        line_of_sight: impl FnOnce() -> bool,
    ) -> (f64, bool, f64) {
        let (sun, elevation) = self.sun.unit_vector_enu_and_elevation_deg_at(t_s);
        self.solar_power_in_sun(
            position_m,
            sin_cos_theta,
            sin_cos_psi,
            sin_cos_phi,
            t_s,
            (sun, elevation),
            line_of_sight,
        )
    }

    /// [`FlightModel::solar_power_with_line_of_sight`] with the sun's unit
    /// vector (ENU) and elevation [°] at `t_s` given, as
    /// [`SunTrack::unit_vector_enu_and_elevation_deg_at`] gives them.
    #[allow(clippy::too_many_arguments)]
    fn solar_power_in_sun(
        &self,
        position_m: [f64; 3],
        sin_cos_theta: (f64, f64),
        sin_cos_psi: (f64, f64),
        sin_cos_phi: (f64, f64),
        t_s: f64,
        (sun, elevation): ([f64; 3], f64),
        line_of_sight: impl FnOnce() -> bool,
    ) -> (f64, bool, f64) {
        if elevation <= 0.0 {
            return (0.0, false, elevation);
        }
        let [x, y, z] = position_m;
        if !line_of_sight() {
            return (0.0, false, elevation);
        }
        let cos = cosine_of_incidence(
            &panel_normal_enu_from_sin_cos(sin_cos_theta, sin_cos_psi, sin_cos_phi),
            &sun,
        );
        let cloud = match (&self.cloud_field, &self.physics.clouds) {
            (Some(field), Some(layer)) => {
                let here = field
                    .cloud_base_and_top_m(x, y, t_s)
                    .map(|(base, top)| CloudLayer {
                        z_low_m: base,
                        z_up_m: top,
                        beta_c_per_m: layer.beta_c_per_m,
                    });
                cloud_attenuation_factor(z, here.as_ref())
            }
            _ => cloud_attenuation_factor(z, self.physics.clouds.as_ref()),
        };
        (
            solar_power_w(self.physics.peak_solar_power_w, true, cos, cloud, elevation),
            true,
            elevation,
        )
    }
}

/// Running totals of a flight [Wh, s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Totals {
    /// ∫ (P_m + P_0) dt [Wh].
    pub consumed_wh: f64,
    /// ∫ P_s dt [Wh].
    pub harvested_wh: f64,
    /// Harvest lost to a full battery [Wh].
    pub wasted_wh: f64,
    /// Time with the sun up but hidden by terrain [s].
    pub shadow_s: f64,
}

impl Totals {
    /// Adds one sub-step of `dt` [s]: consumption `consumed_w` and harvest
    /// `harvested_w` [W], the harvest the full battery threw away `wasted_wh`
    /// [Wh], and whether the UAV was in the terrain's shadow with the sun up.
    pub fn add_substep(
        &mut self,
        consumed_w: f64,
        harvested_w: f64,
        wasted_wh: f64,
        in_shadow: bool,
        dt: f64,
    ) {
        self.consumed_wh += consumed_w * dt / 3600.0;
        self.harvested_wh += harvested_w * dt / 3600.0;
        self.wasted_wh += wasted_wh;
        if in_shadow {
            self.shadow_s += dt;
        }
    }

    /// Sum of two totals.
    pub fn plus(&self, o: &Totals) -> Totals {
        Totals {
            consumed_wh: self.consumed_wh + o.consumed_wh,
            harvested_wh: self.harvested_wh + o.harvested_wh,
            wasted_wh: self.wasted_wh + o.wasted_wh,
            shadow_s: self.shadow_s + o.shadow_s,
        }
    }
}

/// Why an edge is not valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeViolation {
    /// Above the ceiling of the flight space, or unable to avoid it, at `t_s`.
    Ceiling {
        /// Time [s after the start].
        t_s: f64,
    },
    /// Closer than the safety distance to the terrain, or outside it, at `t_s`.
    Collision {
        /// Time [s after the start].
        t_s: f64,
    },
    /// Energy at or below the floor at `t_s`.
    Energy {
        /// Time [s after the start].
        t_s: f64,
        /// Energy there [Wh].
        energy_wh: f64,
    },
    /// |θ| beyond θ_max at the edge's end.
    PitchBound,
}

/// One edge flown: where it ends and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// State at the end.
    pub end: State,
    /// Energy at the end [Wh].
    pub energy_wh: f64,
    /// Time at the end [s after the start].
    pub t_end_s: f64,
    /// Totals over the edge.
    pub totals: Totals,
    /// Least energy at a sub-step boundary [Wh].
    pub min_energy_wh: f64,
    /// First sub-step boundary time inside the goal set, if any [s].
    pub goal_entry_s: Option<f64>,
    /// Energy at that boundary [Wh] (NaN without an entry).
    pub goal_entry_energy_wh: f64,
    /// First violated constraint, if any (the edge is then invalid).
    pub violation: Option<EdgeViolation>,
}

/// Start of an edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeStart {
    /// State.
    pub state: State,
    /// Energy [Wh].
    pub energy_wh: f64,
    /// Time [s after the start].
    pub t_s: f64,
}

/// Number of sub-steps for an edge of `duration_s` [s] with sub-steps of at most `max_substep_s` [s].
pub fn substep_count(duration_s: f64, max_substep_s: f64) -> usize {
    ((duration_s / max_substep_s) - 1e-9).ceil().max(1.0) as usize
}

/// Heading rate of a control [rad/s] at `speed_m_s` [m/s] (eq. (1)).
fn heading_rate(control: &Control, speed_m_s: f64) -> f64 {
    solar_uav_model::kinematics::heading_rate_rad_s(control.phi_rad, speed_m_s)
}

/// Powers of one sub-step (at its midpoint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubstepPowers {
    /// P_s [W].
    pub solar_w: f64,
    /// P_m of eq. (8) without P_0 [W].
    pub motor_w: f64,
    /// Line of sight l.
    pub lit: bool,
}

/// What an observer of an edge sees at the start and at every sub-step boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    /// Time [s after the start of the mission].
    pub t_s: f64,
    /// State there.
    pub state: State,
    /// Energy there [Wh].
    pub energy_wh: f64,
    /// Powers of the sub-step that ends here (`None` at the edge's start).
    pub powers: Option<SubstepPowers>,
}

/// Steer + Gain + CollisionFree of section 4.1 in one pass: flies `control`
/// for `duration_s` [s] from `start` under the canonical dynamics, checking
/// clearance and energy (`> energy_floor_wh`) at every sub-step boundary.
/// `observe` is called at the start and at every boundary; when it returns
/// `true` the edge stops there (its end is that boundary). Integration stops
/// at the first violation.
///
/// One function for one loop: the sub-step integration is the planner's hot
/// path (about 10⁷ sub-steps a plan), and its state (energy, totals, the arc
/// stepper, the previous boundary) lives in this loop rather than in a struct
/// passed around; its checks are [`Totals::add_substep`] and the boundary
/// checks in named functions.
pub fn fly_edge(
    model: &FlightModel,
    env: &dyn Environment,
    start: &EdgeStart,
    control: &Control,
    duration_s: f64,
    energy_floor_wh: f64,
    observe: &mut dyn FnMut(&Boundary) -> bool,
) -> Edge {
    fly_edge_in_sun(
        model,
        env,
        start,
        control,
        duration_s,
        energy_floor_wh,
        observe,
        None,
    )
}

/// [`fly_edge`] taking the sun at the sub-steps' midpoints from `sun` where
/// an earlier edge with the same start instant and sub-step length put it
/// (the same values: the same instants looked up in the same table).
#[allow(clippy::too_many_arguments)]
fn fly_edge_in_sun(
    model: &FlightModel,
    env: &dyn Environment,
    start: &EdgeStart,
    control: &Control,
    duration_s: f64,
    energy_floor_wh: f64,
    observe: &mut dyn FnMut(&Boundary) -> bool,
    sun: Option<&SunAlongEdges>,
) -> Edge {
    let speed = model.physics.airframe.speed_m_s;
    let m = substep_count(duration_s, model.max_substep_s);
    let dt = duration_s / m as f64;
    let mut sun_samples = sun.map(|memo| memo.samples(start.t_s, dt));
    let mut energy = start.energy_wh;
    let mut totals = Totals::default();
    let mut min_energy = energy;
    let mut violation = None;
    let mut end = Edge {
        end: start.state,
        energy_wh: energy,
        t_end_s: start.t_s,
        totals,
        min_energy_wh: energy,
        goal_entry_s: None,
        goal_entry_energy_wh: f64::NAN,
        violation: None,
    };
    // Clearance and the line of sight are asked of the world only where no
    // certificate already answers them (see `Stretch`).
    let reach_per_substep_m = model.max_ground_speed_m_s() * dt * (1.0 + 1e-9);
    let mut clear = Stretch::NONE;
    let (x0, y0, z0) = (start.state.x_m, start.state.y_m, start.state.z_m);
    if !clear.answer(
        0,
        start.t_s,
        reach_per_substep_m,
        || env.is_clear(x0, y0, z0),
        || clear_certificate(env.clear_radius_m(x0, y0, z0)),
    ) {
        end.violation = Some(EdgeViolation::Collision { t_s: start.t_s });
        return end;
    }
    let mut lit = Stretch::NONE;
    if observe(&Boundary {
        t_s: start.t_s,
        state: start.state,
        energy_wh: energy,
        powers: None,
    }) {
        return end;
    }
    let end_theta = start.state.theta_rad + control.mu_rad_s * duration_s;
    if end_theta.abs() > model.physics.theta_max_rad + 1e-12 {
        end.violation = Some(EdgeViolation::PitchBound);
        return end;
    }
    let mut stopped = None;
    let omega = crate::flight::heading_rate(control, speed);
    let sin_cos_phi = control.phi_rad.sin_cos();
    let mut stepper = UniformArcStepper::new(&start.state, control, speed, dt);
    let mut prev = [start.state.x_m, start.state.y_m, start.state.z_m];
    // The wind's drift so far [m] and the wind of the last sub-step [m/s].
    let wind = model.wind.as_deref();
    let mut drift = [0.0; 3];
    let mut motor = ((f64::NAN, f64::NAN), 0.0);
    let motor_terms = MotorPowerTerms::of(&model.physics.airframe);
    let mut last_wind = wind.map_or([0.0; 3], |w| {
        w.wind_enu_m_s(start.state.x_m, start.state.y_m, start.state.z_m, start.t_s)
    });
    for k in 0..m {
        let t_mid = start.t_s + (k as f64 + 0.5) * dt;
        let sub = stepper.step();
        let air_end = sub.end_m;
        // The sub-step's midpoint: exact attitude (θ and ψ are linear in time), position at the
        // chord's middle, within V²Δt²κ/8 of the arc's (0.1 m at full bank).
        let mut mid = [
            0.5 * (prev[0] + air_end[0]),
            0.5 * (prev[1] + air_end[1]),
            0.5 * (prev[2] + air_end[2]),
        ];
        prev = air_end;
        let mut end = air_end;
        if let Some(w) = wind {
            let predicted: [f64; 3] =
                std::array::from_fn(|i| mid[i] + drift[i] + 0.5 * dt * last_wind[i]);
            let here = w.wind_enu_m_s(predicted[0], predicted[1], predicted[2], t_mid);
            for i in 0..3 {
                mid[i] += drift[i] + 0.5 * dt * here[i];
                drift[i] += dt * here[i];
                end[i] += drift[i];
            }
            last_wind = here;
        }
        // P_m depends on θ alone: held at a constant θ (μ = 0, whose phasor keeps
        // θ's sine and cosine to the bit), it is computed once.
        if motor.0 != sub.mid_sin_cos_theta {
            let (sin_t, cos_t) = sub.mid_sin_cos_theta;
            motor = (
                sub.mid_sin_cos_theta,
                motor_terms.motor_power_w(sin_t, cos_t, model.physics.negative_thrust),
            );
        }
        let p_m = motor.1;
        let sun_here = match sun_samples.as_mut() {
            Some(samples) => {
                samples.at(k, || model.sun.unit_vector_enu_and_elevation_deg_at(t_mid))
            }
            None => model.sun.unit_vector_enu_and_elevation_deg_at(t_mid),
        };
        let (p_s, lit_here, elevation) = model.solar_power_in_sun(
            mid,
            sub.mid_sin_cos_theta,
            sub.mid_sin_cos_psi,
            sin_cos_phi,
            t_mid,
            sun_here,
            || {
                lit.answer(
                    k,
                    t_mid,
                    reach_per_substep_m,
                    || env.is_lit(mid[0], mid[1], mid[2], t_mid),
                    || {
                        let ball = env.sight_ball(mid[0], mid[1], mid[2], t_mid);
                        (ball.lit, ball.radius_m, ball.until_s)
                    },
                )
            },
        );
        let net = battery_net_power_w(p_s, p_m, model.physics.static_power_w);
        let step = battery_step(energy, net, dt, model.physics.e_max_wh);
        energy = step.energy_wh;
        totals.add_substep(
            p_m + model.physics.static_power_w,
            p_s,
            step.wasted_wh,
            !lit_here && elevation > 0.0,
            dt,
        );
        let t_b = start.t_s + (k as f64 + 1.0) * dt;
        let b = State {
            x_m: end[0],
            y_m: end[1],
            z_m: end[2],
            theta_rad: start.state.theta_rad + control.mu_rad_s * (k as f64 + 1.0) * dt,
            psi_rad: start.state.psi_rad + omega * (k as f64 + 1.0) * dt,
        };
        min_energy = min_energy.min(energy);
        violation = boundary_violation(
            model,
            &b,
            sub.end_cos_theta,
            (t_b, energy, energy_floor_wh),
            || {
                clear.answer(
                    k + 1,
                    t_b,
                    reach_per_substep_m,
                    || env.is_clear(b.x_m, b.y_m, b.z_m),
                    || clear_certificate(env.clear_radius_m(b.x_m, b.y_m, b.z_m)),
                )
            },
        );
        let powers = SubstepPowers {
            solar_w: p_s,
            motor_w: p_m,
            lit: lit_here,
        };
        let stop = observe(&Boundary {
            t_s: t_b,
            state: b,
            energy_wh: energy,
            powers: Some(powers),
        });
        if violation.is_some() || stop {
            stopped = Some((b, t_b));
            break;
        }
    }
    let (end_state, t_end) = stopped.unwrap_or_else(|| {
        let mut air = propagate_exact(&start.state, control, speed, duration_s);
        if wind.is_some() {
            air.x_m += drift[0];
            air.y_m += drift[1];
            air.z_m += drift[2];
        }
        (air, start.t_s + duration_s)
    });
    Edge {
        end: end_state,
        energy_wh: energy,
        t_end_s: t_end,
        totals,
        min_energy_wh: min_energy,
        goal_entry_s: None,
        goal_entry_energy_wh: f64::NAN,
        violation,
    }
}

/// The sun at the midpoints of edges' sub-steps, kept by start instant and
/// sub-step length for one [`FlightModel`]'s sun, so that the next edge
/// with the same two takes them instead of looking them up again.
///
/// A tree's edges all last δ, and the candidates SuitableInput flies from
/// one vertex start at its instant, as do the vertices of one depth (each
/// instant the same sum of δ's): most edges find their sun here. A sample
/// is the table's value at `t_start + (k + ½) Δt`, the instant the flight
/// computes, so an edge's energies are the same bits with or without this
/// memo (tested: `the_sun_memo_leaves_every_edge_unchanged`). Direct-mapped: a
/// start instant that falls on a slot held by another replaces it. Not
/// `Sync`: one per tree (its thread).
#[derive(Debug)]
pub struct SunAlongEdges {
    slots: std::cell::RefCell<Vec<SunSlot>>,
}

#[derive(Debug, Default)]
struct SunSlot {
    /// The start instant's and the sub-step length's bits; `None`: empty.
    key: Option<(u64, u64)>,
    /// Unit vector toward the sun (ENU) and elevation [°] of sub-step k, for
    /// the first sub-steps some edge has flown.
    samples: Vec<([f64; 3], f64)>,
}

/// Slots of [`SunAlongEdges`] (a power of two).
const SUN_SLOTS: usize = 64;

impl Default for SunAlongEdges {
    fn default() -> Self {
        SunAlongEdges {
            slots: std::cell::RefCell::new((0..SUN_SLOTS).map(|_| SunSlot::default()).collect()),
        }
    }
}

impl SunAlongEdges {
    /// The slot of an edge starting at `t_start_s` [s] with sub-steps of
    /// `dt_s` [s], emptied first if it held another.
    fn samples(&self, t_start_s: f64, dt_s: f64) -> SunSamples<'_> {
        let key = (t_start_s.to_bits(), dt_s.to_bits());
        let hash = (key.0 ^ key.1.rotate_left(29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let index = (hash >> (64 - SUN_SLOTS.trailing_zeros())) as usize;
        let slots = self.slots.borrow_mut();
        let mut slot = std::cell::RefMut::map(slots, |s| &mut s[index]);
        if slot.key != Some(key) {
            slot.key = Some(key);
            slot.samples.clear();
        }
        SunSamples { slot }
    }
}

/// One edge's view of its [`SunAlongEdges`] slot.
struct SunSamples<'a> {
    slot: std::cell::RefMut<'a, SunSlot>,
}

impl SunSamples<'_> {
    /// The sun of sub-step `k`, from the slot or from `look_up` (then kept);
    /// sub-steps are asked in order from 0, so `k` is at most the count kept.
    fn at(&mut self, k: usize, look_up: impl FnOnce() -> ([f64; 3], f64)) -> ([f64; 3], f64) {
        if let Some(&sample) = self.slot.samples.get(k) {
            return sample;
        }
        debug_assert_eq!(k, self.slot.samples.len());
        let sample = look_up();
        self.slot.samples.push(sample);
        sample
    }
}

/// A clearance certificate ([`Environment::clear_radius_m`]) as
/// [`Stretch::answer`] takes it: clear within the radius for good, or not
/// clear with nothing known around.
fn clear_certificate(radius_m: Option<f64>) -> (bool, f64, f64) {
    match radius_m {
        Some(r) => (true, r, f64::INFINITY),
        None => (false, -1.0, f64::NEG_INFINITY),
    }
}

/// A stretch of an edge on which a world query's answer is known without
/// asking: every point within `radius_m` [m] of the point asked at sub-step
/// `anchor` has the answer `answer` (clear; lit, or in shade) up to
/// `until_s` [s]. The point of sub-step
/// `n` is at most `(n − anchor)` sub-steps of travel from the anchor, each
/// at most `(V + W) Δt` long (the chord of an air arc is at most its length
/// `V Δt`, the drift at most `W Δt`; a sub-step's midpoint moves by the same
/// bound from one sub-step to the next), so the certificate covers it while
/// that distance is within the radius.
///
/// A certificate costs more than the plain query; where they cover nothing
/// (near terrain, in and around shade) the plain query is asked instead,
/// for a run of sub-steps that doubles with each useless certificate (up to
/// [`Stretch::MAX_BACKOFF`]) and starts again at one after a useful one.
#[derive(Debug, Clone, Copy)]
struct Stretch {
    anchor: usize,
    answer: bool,
    radius_m: f64,
    until_s: f64,
    /// The first sub-step at which a certificate is asked again.
    retry_at: usize,
    /// Plain queries after the next useless certificate.
    backoff: usize,
}

impl Stretch {
    /// The longest run of plain queries between certificates.
    const MAX_BACKOFF: usize = 16;

    /// A stretch covering nothing yet.
    const NONE: Stretch = Stretch {
        anchor: 0,
        answer: false,
        radius_m: -1.0,
        until_s: f64::NEG_INFINITY,
        retry_at: 0,
        backoff: 1,
    };

    /// The world's answer at sub-step `n` and `t_s` [s], each sub-step
    /// moving at most `reach_per_substep_m` [m]: known when the stretch
    /// covers it, else `plain()` or `certified()` (`(answer, radius [m],
    /// until [s])`, a negative radius for nothing known around), which may
    /// start a new stretch.
    #[inline]
    fn answer(
        &mut self,
        n: usize,
        t_s: f64,
        reach_per_substep_m: f64,
        plain: impl FnOnce() -> bool,
        certified: impl FnOnce() -> (bool, f64, f64),
    ) -> bool {
        if n >= self.anchor
            && t_s <= self.until_s
            && (n - self.anchor) as f64 * reach_per_substep_m <= self.radius_m
        {
            return self.answer;
        }
        if n < self.retry_at {
            return plain();
        }
        let (answer, radius_m, until_s) = certified();
        if radius_m >= 0.0 {
            self.anchor = n;
            self.answer = answer;
            self.radius_m = radius_m;
            self.until_s = until_s;
        }
        if radius_m >= reach_per_substep_m {
            self.backoff = 1;
        } else {
            self.retry_at = n + 1 + self.backoff;
            self.backoff = (2 * self.backoff).min(Self::MAX_BACKOFF);
        }
        answer
    }
}

/// The first constraint a sub-step boundary `b` at `(t_b [s], energy [Wh],
/// floor [Wh])` violates, in the order the integrator checks them: energy
/// above the floor, clearance (`is_clear`, asked only then), and the ceiling
/// with the braking rise (`end_cos_theta` = cos θ there).
fn boundary_violation(
    model: &FlightModel,
    b: &State,
    end_cos_theta: f64,
    (t_b, energy_wh, energy_floor_wh): (f64, f64, f64),
    is_clear: impl FnOnce() -> bool,
) -> Option<EdgeViolation> {
    if energy_wh <= energy_floor_wh {
        Some(EdgeViolation::Energy {
            t_s: t_b,
            energy_wh,
        })
    } else if !is_clear() {
        Some(EdgeViolation::Collision { t_s: t_b })
    } else if !model.can_stay_below_ceiling_at(b.z_m, b.theta_rad, end_cos_theta) {
        Some(EdgeViolation::Ceiling { t_s: t_b })
    } else {
        None
    }
}

/// [`fly_edge`] for a tree edge: the full duration, reporting the
/// first boundary (or the start) inside `goal`, a predicate on positions [m];
/// with `sun`, the sun at the sub-steps is kept there for the next edges
/// that start at the same instant (see [`SunAlongEdges`]).
#[allow(clippy::too_many_arguments)]
pub fn fly_tree_edge(
    model: &FlightModel,
    env: &dyn Environment,
    start: &EdgeStart,
    control: &Control,
    duration_s: f64,
    energy_floor_wh: f64,
    goal: Option<&dyn Fn(f64, f64, f64) -> bool>,
    sun: Option<&SunAlongEdges>,
) -> Edge {
    let mut entry: Option<(f64, f64)> = None;
    let mut observe = |b: &Boundary| {
        if entry.is_none() && goal.is_some_and(|g| g(b.state.x_m, b.state.y_m, b.state.z_m)) {
            entry = Some((b.t_s, b.energy_wh));
        }
        false
    };
    let mut e = fly_edge_in_sun(
        model,
        env,
        start,
        control,
        duration_s,
        energy_floor_wh,
        &mut observe,
        sun,
    );
    if let Some((t, en)) = entry {
        e.goal_entry_s = Some(t);
        e.goal_entry_energy_wh = en;
    }
    e
}
