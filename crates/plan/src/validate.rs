//! The independent check of a tour: re-simulates a control sequence at steps
//! of at most 1 s with its *own* machinery — RK4 on eq. (1) instead of the
//! closed form, the sun from SPA at every step instead of the table, the
//! terrain shadow by a fine ray march instead of the lowest-lit-altitude
//! maps, the clearance by a brute-force nearest-surface search instead of
//! the clearance map — and checks (10a)–(10e), `E ≤ E_max`, the control and
//! pitch bounds, and that the sites are entered in order. In a wind it
//! integrates the ground-frame equations by RK4 with the wind evaluated by
//! the caller's own function ([`ValidationSetup::wind`]). It shares only the
//! one-line physics functions of the model layer (eqs. (4), (8), (9)).

use solar_uav_model::battery::{battery_net_power_w, battery_step};
use solar_uav_model::harvest::{
    cloud_attenuation_factor, cosine_of_incidence, panel_normal_enu, solar_power_w,
};
use solar_uav_model::kinematics::{propagate_rk4, propagate_rk4_in_wind, State};
use solar_uav_model::power::motor_power_w;
use solar_uav_world::{HeightField, Neighbourhood};

use crate::flight::UavPhysics;
use crate::tour::{Sample, Segment};

/// A cloud's `(x, y, t) → (base, top)` [m, s → m]: `None` for a clear sky.
pub type CloudsAt = dyn Fn(f64, f64, f64) -> Option<(f64, f64)> + Sync;

/// Everything the check needs, from the scenario (not from the planner).
pub struct ValidationSetup<'a> {
    /// Terrain.
    pub terrain: &'a HeightField,
    /// The terrain that casts the shadows: `terrain`, or where the DEM has no
    /// data a copy whose nodes there are lowered so as to cast none.
    pub shadow_terrain: &'a HeightField,
    /// Where the DEM has no terrain data, with d_s around it: outside the
    /// flight space. `None`: data everywhere.
    pub no_data: Option<&'a solar_uav_world::no_data::NoDataMask>,
    /// The flight space's horizontal bounds `(x_min, x_max, y_min, y_max)`
    /// [m] when smaller than the terrain (the mission's region of a DEM,
    /// whose terrain reaches beyond it for the shadows); `None`: the terrain's
    /// extent.
    pub flight_region_m: Option<(f64, f64, f64, f64)>,
    /// d_s [m].
    pub safety_distance_m: f64,
    /// The UAV's physics (the planner's, which it shares).
    pub physics: UavPhysics,
    /// E_0 [Wh].
    pub e0_wh: f64,
    /// (10e): energy must stay above this [Wh] (0, or the reserve).
    pub reserve_wh: f64,
    /// Φ_max [rad].
    pub phi_max_rad: f64,
    /// (10a): the initial state.
    pub initial: State,
    /// Top of the flight space X [m].
    pub ceiling_m: f64,
    /// Sites in visiting order, then the depot's neighbourhood (10b).
    pub goals: Vec<Neighbourhood>,
    /// Names of the goals, for messages.
    pub goal_names: Vec<String>,
    /// Sun (azimuth [rad, clockwise from north], geometric elevation [rad]) at `t` [s after the start].
    pub sun: &'a (dyn Fn(f64) -> (f64, f64) + Sync),
    /// Step of the check [s], ≤ 1.
    pub step_s: f64,
    /// The wind `(x, y, z, t) → [east, north, up]` [m, s → m/s], evaluated
    /// independently of the planner's field; `None` for still air.
    pub wind: Option<&'a (dyn Fn(f64, f64, f64, f64) -> [f64; 3] + Sync)>,
    /// The cloud's `(x, y, t) → (base, top)` [m, s → m] where a forecast
    /// gives it (`None` there: clear sky), evaluated independently of the
    /// planner's field; `None`: the flat layer of [`UavPhysics::clouds`].
    pub clouds_at: Option<&'a CloudsAt>,
}

/// The first violated constraint.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Time [s after the start].
    pub t_s: f64,
    /// Which constraint, e.g. "(10d)".
    pub constraint: &'static str,
    /// What was found.
    pub message: String,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "t = {:.1} s: {} {}",
            self.t_s, self.constraint, self.message
        )
    }
}

/// What the check found.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    /// First violation, or `None` when the tour is valid.
    pub violation: Option<Violation>,
    /// Entry time into each goal [s], as far as they were entered.
    pub goal_entries_s: Vec<f64>,
    /// Energy at the end [Wh].
    pub final_energy_wh: f64,
    /// Least energy [Wh].
    pub min_energy_wh: f64,
    /// Least of the figures the check compares with d_s (plus its search
    /// error) over the steps [m]. Where a point is far above every surface
    /// point within that distance horizontally, the figure is its height above
    /// the highest of them: that proves the distance is at least d_s, but can
    /// lie above or below the distance itself; so this is neither the measured
    /// least clearance ([`Self::measured_min_clearance_m`]) nor a bound on it.
    pub min_clearance_m: f64,
    /// Least distance to the terrain [m] over the steps, measured by the
    /// brute-force nearest-surface search (as `trajectory.csv`'s
    /// `clearance_m`); NaN unless asked for
    /// ([`validate_tour_measuring_clearance`]).
    pub measured_min_clearance_m: f64,
    /// Largest position difference from the given trajectory samples [m].
    pub max_position_difference_m: f64,
    /// Largest energy difference from the given trajectory samples [Wh].
    pub max_energy_difference_wh: f64,
    /// Steps checked.
    pub steps: usize,
}

/// Brute-force Euclidean distance [m] from `(x, y, z)` to the bilinear surface,
/// or a lower bound on it that is at least `d_s` when the point is that far
/// above every surface point within `d_s` horizontally (then the distance is
/// certainly at least `d_s`, and the search is skipped).
pub fn terrain_distance_m(terrain: &HeightField, x: f64, y: f64, z: f64, d_s: f64) -> f64 {
    let Some(ground) = terrain.height_at_m(x, y) else {
        return f64::NEG_INFINITY;
    };
    if z < ground {
        return -(ground - z);
    }
    let top = highest_node_near_m(terrain, x, y, d_s);
    if z - top >= d_s {
        return z - top;
    }
    let step = brute_force_step_m(terrain);
    let search = (z - ground).min(d_s + 8.0 * step).max(step);
    solar_uav_world::clearance::distance_to_surface_lattice_pruned_m(terrain, x, y, z, search, step)
}

/// Highest node height [m] in the square of half-side `radius_m` [m] (widened
/// to whole cells) around `(x, y)`: an upper bound of the bilinear surface in
/// the disc of that radius.
pub fn highest_node_near_m(terrain: &HeightField, x: f64, y: f64, radius_m: f64) -> f64 {
    let c = terrain.cell_size_m();
    let col0 = (((x - radius_m - terrain.x0_m()) / c).floor().max(0.0)) as usize;
    let row0 = (((y - radius_m - terrain.y0_m()) / c).floor().max(0.0)) as usize;
    let col1 = ((((x + radius_m - terrain.x0_m()) / c).ceil()) as usize).min(terrain.ncols() - 1);
    let row1 = ((((y + radius_m - terrain.y0_m()) / c).ceil()) as usize).min(terrain.nrows() - 1);
    let mut top = f64::NEG_INFINITY;
    for r in row0..=row1 {
        for k in col0..=col1 {
            top = top.max(terrain.node_height_m(k, r));
        }
    }
    top
}

/// Lattice step of the brute-force distance search [m]: a tenth of a cell, at most 2 m.
pub fn brute_force_step_m(terrain: &HeightField) -> f64 {
    (terrain.cell_size_m() / 10.0).min(2.0)
}

/// Largest slope |∇h| of the bilinear surface [1]: on each cell the gradient is
/// bounded by the largest edge differences along x and along y.
pub fn max_slope(terrain: &HeightField) -> f64 {
    let c = terrain.cell_size_m();
    let mut g: f64 = 0.0;
    for r in 0..terrain.nrows() - 1 {
        for k in 0..terrain.ncols() - 1 {
            let h = terrain.cell_corner_heights_m(k, r);
            let gx = (h[1] - h[0]).abs().max((h[3] - h[2]).abs()) / c;
            let gy = (h[2] - h[0]).abs().max((h[3] - h[1]).abs()) / c;
            g = g.max(gx.hypot(gy));
        }
    }
    g
}

/// How much the brute-force search may overestimate the distance [m]:
/// `step · √((1 + G²)/2)` (see `distance_to_surface_brute_force_m`). The
/// check demands `d_s` plus this.
pub fn brute_force_overestimate_m(terrain: &HeightField) -> f64 {
    let g = max_slope(terrain);
    brute_force_step_m(terrain) * ((1.0 + g * g) / 2.0).sqrt()
}

fn solar_and_lit(setup: &ValidationSetup, s: &State, phi: f64, t: f64) -> (f64, bool) {
    let (az, el) = (setup.sun)(t);
    if el <= 0.0 {
        return (0.0, false);
    }
    let step = setup.shadow_terrain.cell_size_m() / 4.0;
    let lit = solar_uav_world::shadow::is_lit_brute_force(
        setup.shadow_terrain,
        s.x_m,
        s.y_m,
        s.z_m,
        az,
        el,
        step,
    );
    if !lit {
        return (0.0, false);
    }
    let sun = [el.cos() * az.sin(), el.cos() * az.cos(), el.sin()];
    let cos = cosine_of_incidence(&panel_normal_enu(s.theta_rad, s.psi_rad, phi), &sun);
    let cloud = match (setup.clouds_at, &setup.physics.clouds) {
        (Some(at), Some(layer)) => {
            let here = at(s.x_m, s.y_m, t).map(|(base, top)| solar_uav_model::CloudLayer {
                z_low_m: base,
                z_up_m: top,
                beta_c_per_m: layer.beta_c_per_m,
            });
            cloud_attenuation_factor(s.z_m, here.as_ref())
        }
        _ => cloud_attenuation_factor(s.z_m, setup.physics.clouds.as_ref()),
    };
    (
        solar_power_w(
            setup.physics.peak_solar_power_w,
            true,
            cos,
            cloud,
            el.to_degrees(),
        ),
        true,
    )
}

/// Checks the tour `segments` from the scenario's initial state. When
/// `samples` (the planner's `trajectory.csv`) are given, also measures how
/// far they are from this independent re-simulation at the same instants.
pub fn validate_tour(
    setup: &ValidationSetup,
    segments: &[Segment],
    samples: &[Sample],
) -> ValidationReport {
    validate_tour_with(setup, segments, samples, false)
}

/// [`validate_tour`], also measuring the least distance to the terrain over
/// the steps ([`ValidationReport::measured_min_clearance_m`]): one
/// brute-force search per step, pruned by the least distance found so far.
pub fn validate_tour_measuring_clearance(
    setup: &ValidationSetup,
    segments: &[Segment],
    samples: &[Sample],
) -> ValidationReport {
    validate_tour_with(setup, segments, samples, true)
}

fn validate_tour_with(
    setup: &ValidationSetup,
    segments: &[Segment],
    samples: &[Sample],
    measure_clearance: bool,
) -> ValidationReport {
    let mut check = Check::new(setup, samples);
    if measure_clearance {
        check.report.measured_min_clearance_m = f64::INFINITY;
        check.measure_clearance();
    }
    // (10a) the start: the tour begins at the initial state with E_0 (this is how it is
    // simulated), which must itself be clear of the terrain.
    let mut violation = check.start_violation();
    check.compare_with_samples();
    check.enter_goals();
    for (i, seg) in segments.iter().enumerate() {
        if violation.is_some() {
            break;
        }
        violation = check.control_violation(i, seg);
        if violation.is_some() {
            break;
        }
        violation = check.fly_segment(seg);
    }
    if violation.is_none() {
        violation = check.unvisited_goal_violation();
    }
    check.report.violation = violation;
    check.report.goal_entries_s = check.entries;
    check.report.final_energy_wh = check.energy;
    check.report
}

/// The violation of `constraint` at `t` [s], found as `message`.
fn violation_at(t: f64, constraint: &'static str, message: String) -> Option<Violation> {
    Some(Violation {
        t_s: t,
        constraint,
        message,
    })
}

/// The re-simulation under way: the state, energy and time reached, the
/// goals entered, and the report's running figures.
struct Check<'a> {
    setup: &'a ValidationSetup<'a>,
    /// The planner's trajectory samples to compare with, in time order.
    samples: &'a [Sample],
    /// The next sample not yet passed.
    sample_idx: usize,
    /// Largest step [s].
    h_max: f64,
    /// The distance to the terrain demanded: d_s plus the search's overestimate [m].
    need_m: f64,
    state: State,
    energy: f64,
    t: f64,
    /// The next goal to enter, and the entry times so far.
    next_goal: usize,
    entries: Vec<f64>,
    report: ValidationReport,
}

impl<'a> Check<'a> {
    fn new(setup: &'a ValidationSetup<'a>, samples: &'a [Sample]) -> Self {
        let energy = setup.e0_wh;
        Self {
            setup,
            samples,
            sample_idx: 0,
            h_max: setup.step_s.clamp(1e-3, 1.0),
            need_m: setup.safety_distance_m + brute_force_overestimate_m(setup.terrain),
            state: setup.initial,
            energy,
            t: 0.0,
            next_goal: 0,
            entries: Vec::new(),
            report: ValidationReport {
                violation: None,
                goal_entries_s: Vec::new(),
                final_energy_wh: energy,
                min_energy_wh: energy,
                min_clearance_m: f64::INFINITY,
                measured_min_clearance_m: f64::NAN,
                max_position_difference_m: 0.0,
                max_energy_difference_wh: 0.0,
                steps: 0,
            },
        }
    }

    /// The initial position too close to the terrain, if it is.
    fn start_violation(&self) -> Option<Violation> {
        let s = &self.state;
        let d0 = terrain_distance_m(self.setup.terrain, s.x_m, s.y_m, s.z_m, self.need_m);
        if d0 < self.need_m {
            return violation_at(
                0.0,
                "(10a)/(10d)",
                format!(
                    "the initial position is {d0:.1} m from the terrain, below d_s = {} m",
                    self.setup.safety_distance_m
                ),
            );
        }
        None
    }

    /// Compares the state and energy now with the sample at this instant, if any.
    fn compare_with_samples(&mut self) {
        let (t, s, e) = (self.t, &self.state, self.energy);
        let samples = self.samples;
        while self.sample_idx < samples.len() && samples[self.sample_idx].t_s < t - 1e-6 {
            self.sample_idx += 1;
        }
        if let Some(row) = samples.get(self.sample_idx) {
            if (row.t_s - t).abs() <= 1e-6 {
                let dp = ((row.state.x_m - s.x_m).powi(2)
                    + (row.state.y_m - s.y_m).powi(2)
                    + (row.state.z_m - s.z_m).powi(2))
                .sqrt();
                let report = &mut self.report;
                report.max_position_difference_m = report.max_position_difference_m.max(dp);
                report.max_energy_difference_wh = report
                    .max_energy_difference_wh
                    .max((row.energy_wh - e).abs());
            }
        }
    }

    /// Records the entry, now, into every goal in order that contains the position.
    fn enter_goals(&mut self) {
        let (goals, s) = (&self.setup.goals, &self.state);
        while self.next_goal < goals.len()
            && goals[self.next_goal].contains_point(s.x_m, s.y_m, s.z_m)
        {
            self.entries.push(self.t);
            self.next_goal += 1;
        }
    }

    /// Segment `i`'s control outside the bounds, or its duration not positive.
    fn control_violation(&self, i: usize, seg: &Segment) -> Option<Violation> {
        let (setup, c) = (self.setup, seg.control);
        let within_bounds = c.mu_rad_s.abs() <= setup.physics.mu_max_rad_s * (1.0 + 1e-9)
            && c.phi_rad.abs() <= setup.phi_max_rad * (1.0 + 1e-9)
            && seg.duration_s > 0.0;
        if !within_bounds {
            return violation_at(self.t, "(controls)", format!("segment {i}: μ = {} rad/s, φ = {} rad, duration {} s outside |μ| ≤ U_max, |φ| ≤ Φ_max, duration > 0", c.mu_rad_s, c.phi_rad, seg.duration_s));
        }
        None
    }

    /// Flies `seg` in equal steps of at most `h_max`, checking after each; the
    /// first violation ends it.
    fn fly_segment(&mut self, seg: &Segment) -> Option<Violation> {
        let n = (seg.duration_s / self.h_max - 1e-9).ceil().max(1.0) as usize;
        let h = seg.duration_s / n as f64;
        for _ in 0..n {
            self.step(seg, h);
            self.compare_with_samples();
            self.report.min_energy_wh = self.report.min_energy_wh.min(self.energy);
            let found = self
                .state_violation()
                .or_else(|| self.clearance_violation());
            if found.is_some() {
                return found;
            }
            self.enter_goals();
        }
        None
    }

    /// One step of `h` [s] with `seg`'s control: energy by the powers at the
    /// step's mid-point, state by RK4.
    fn step(&mut self, seg: &Segment, h: f64) {
        let (setup, c) = (self.setup, seg.control);
        let v = setup.physics.airframe.speed_m_s;
        let fly = |duration_s: f64, steps: usize| match setup.wind {
            None => propagate_rk4(&self.state, &c, v, duration_s, steps),
            Some(w) => propagate_rk4_in_wind(&self.state, &c, v, (self.t, duration_s, steps), w),
        };
        let mid = fly(0.5 * h, 2);
        let p_m = motor_power_w(
            &setup.physics.airframe,
            mid.theta_rad,
            setup.physics.negative_thrust,
        );
        let (p_s, _) = solar_and_lit(setup, &mid, c.phi_rad, self.t + 0.5 * h);
        let step = battery_step(
            self.energy,
            battery_net_power_w(p_s, p_m, setup.physics.static_power_w),
            h,
            setup.physics.e_max_wh,
        );
        self.energy = step.energy_wh;
        self.state = fly(h, 4);
        self.t += h;
        self.report.steps += 1;
    }

    /// (10e), E ≤ E_max, |θ| ≤ θ_max and the ceiling of X, in that order, now.
    fn state_violation(&self) -> Option<Violation> {
        let (setup, t, energy, state) = (self.setup, self.t, self.energy, &self.state);
        if energy <= setup.reserve_wh {
            return violation_at(
                t,
                "(10e)",
                format!("energy {energy:.4} Wh is not above {} Wh", setup.reserve_wh),
            );
        }
        if energy > setup.physics.e_max_wh + 1e-9 {
            return violation_at(
                t,
                "(E ≤ E_max)",
                format!(
                    "energy {energy:.4} Wh above E_max = {} Wh",
                    setup.physics.e_max_wh
                ),
            );
        }
        if state.theta_rad.abs() > setup.physics.theta_max_rad + 1e-9 {
            return violation_at(
                t,
                "(|θ| ≤ θ_max)",
                format!(
                    "θ = {:.3}° beyond ±{:.3}°",
                    state.theta_rad.to_degrees(),
                    setup.physics.theta_max_rad.to_degrees()
                ),
            );
        }
        if let Some((x0, x1, y0, y1)) = setup.flight_region_m {
            if !(state.x_m >= x0 && state.x_m <= x1 && state.y_m >= y0 && state.y_m <= y1) {
                return violation_at(
                    t,
                    "(X)",
                    format!(
                        "position ({:.1}, {:.1}) m outside the flight space's region x {x0:.1}..{x1:.1} m, y {y0:.1}..{y1:.1} m",
                        state.x_m, state.y_m
                    ),
                );
            }
        }
        if setup
            .no_data
            .is_some_and(|m| !m.allows(state.x_m, state.y_m))
        {
            return violation_at(
                t,
                "(X)",
                format!(
                    "position ({:.1}, {:.1}) m within d_s = {} m of where the DEM has no terrain data",
                    state.x_m, state.y_m, setup.safety_distance_m
                ),
            );
        }
        if state.z_m > setup.ceiling_m + 1e-6 {
            return violation_at(
                t,
                "(X)",
                format!(
                    "altitude {:.2} m above the ceiling of the flight space, {} m",
                    state.z_m, setup.ceiling_m
                ),
            );
        }
        None
    }

    /// Lowers the measured least clearance to the distance now, when
    /// measuring (the running value is not NaN).
    fn measure_clearance(&mut self) {
        let least = self.report.measured_min_clearance_m;
        if !least.is_nan() {
            let s = &self.state;
            self.report.measured_min_clearance_m =
                least_clearance_so_far_m(self.setup.terrain, s.x_m, s.y_m, s.z_m, least);
        }
    }

    /// (10d) now, recording the least distance to the terrain.
    fn clearance_violation(&mut self) -> Option<Violation> {
        self.measure_clearance();
        let (setup, need_m, state) = (self.setup, self.need_m, &self.state);
        let d = terrain_distance_m(setup.terrain, state.x_m, state.y_m, state.z_m, need_m);
        self.report.min_clearance_m = self.report.min_clearance_m.min(d);
        if d < need_m {
            return violation_at(
                self.t,
                "(10d)",
                format!(
                    "distance to the terrain {d:.1} m < d_s = {} m (+{:.2} m search error) at ({:.1}, {:.1}, {:.1})",
                    setup.safety_distance_m,
                    need_m - setup.safety_distance_m,
                    state.x_m,
                    state.y_m,
                    state.z_m
                ),
            );
        }
        None
    }

    /// (10b) or (10c): a goal the tour did not enter, in order.
    fn unvisited_goal_violation(&self) -> Option<Violation> {
        let (setup, next_goal) = (self.setup, self.next_goal);
        if next_goal < setup.goals.len() {
            let name = setup.goal_names.get(next_goal).cloned().unwrap_or_default();
            let constraint = if next_goal + 1 == setup.goals.len() {
                "(10b)"
            } else {
                "(10c)"
            };
            return violation_at(self.t, constraint, format!("the tour ends without entering the neighbourhood of {name} (goal {} of {} in order)", next_goal + 1, setup.goals.len()));
        }
        None
    }
}

/// The least distance to the terrain [m] of a path so far, given `least_m`,
/// the least before the point `(x, y, z)` [m] (∞ at the start): the smaller
/// of `least_m` and the point's distance by [`clearance_for_report_m`]. The
/// point's height above the ground right below it is an upper bound of its
/// distance, so the search never reaches beyond the smaller of that and
/// `least_m`. Below the ground: minus the depth; outside the terrain: NaN.
pub fn least_clearance_so_far_m(
    terrain: &HeightField,
    x: f64,
    y: f64,
    z: f64,
    least_m: f64,
) -> f64 {
    let Some(ground) = terrain.height_at_m(x, y) else {
        return f64::NAN;
    };
    let cap = least_m.min(z - ground);
    if cap <= 0.0 {
        return cap;
    }
    clearance_for_report_m(terrain, x, y, z, cap)
}

/// Distance to the terrain [m] for reports (`trajectory.csv`'s `clearance_m`),
/// exact to the brute-force search's error when below `cap_m`, else `cap_m`
/// (meaning "at least"). Below the ground: minus the depth.
pub fn clearance_for_report_m(terrain: &HeightField, x: f64, y: f64, z: f64, cap_m: f64) -> f64 {
    let Some(ground) = terrain.height_at_m(x, y) else {
        return f64::NAN;
    };
    if z < ground {
        return z - ground;
    }
    // Highest node within cap_m (plus a cell) horizontally bounds the surface there.
    let c = terrain.cell_size_m();
    let top = highest_node_near_m(terrain, x, y, cap_m);
    if z - top >= cap_m {
        return cap_m;
    }
    let radius = (z - ground).min(cap_m);
    solar_uav_world::clearance::distance_to_surface_lattice_pruned_m(
        terrain,
        x,
        y,
        z,
        radius,
        (c / 5.0).min(radius.max(0.5)),
    )
    .min(cap_m)
}
