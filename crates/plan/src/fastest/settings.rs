//! Every tunable of `fastest`, declared once with its range and default.

/// Tunables of [`super::plan_fastest_with`]. Each field states its range
/// and default; [`FastestSettings::default`] is the default.
#[derive(Debug, Clone, PartialEq)]
pub struct FastestSettings {
    /// Control period: every segment of the tour lasts this long (the last
    /// one of a loiter may be shorter) [s]; (0, 60], default 2.
    pub step_s: f64,
    /// Turn radius of the reference path as a multiple of the least turn
    /// radius V²/(g tan Φ_max) [1]; [1.02, 5], default 1.15 (the steering law
    /// keeps the rest of the bank for corrections).
    pub turn_radius_factor: f64,
    /// Vertical acceleration the altitude profile plans with, as a fraction of
    /// V·U_max [1]; (0, 1], default 0.7.
    pub vertical_accel_fraction: f64,
    /// |θ| the altitude profile plans with, as a fraction of θ_max [1]; (0, 1], default 0.8.
    pub theta_fraction: f64,
    /// Cruise this far below the model's ceiling [m]; ≥ 0, default 3.
    pub cruise_below_ceiling_m: f64,
    /// Depth of a touching point inside its goal's disk [m]; ≥ 0, default 60.
    pub goal_margin_m: f64,
    /// Depth of a touching point below the top of its goal's band (and above
    /// its bottom) [m]; ≥ 0, default 8.
    pub goal_altitude_margin_m: f64,
    /// Cell of the route's obstacle raster [m]; 0 chooses the larger side of
    /// the area over 500 within [40, 250]; default 0.
    pub route_cell_m: f64,
    /// Obstacles are inflated by this [m]; ≥ 0, default 150.
    pub obstacle_margin_m: f64,
    /// Obstacles of a leg are taken this far below its altitude, and the
    /// path is checked this far below the profile [m]; ≥ 0, default 10.
    pub obstacle_altitude_margin_m: f64,
    /// Take each leg's obstacles at the lower of its two ends' entry
    /// altitudes instead of the cruise altitude (the path is checked at the
    /// profile's altitude either way); default false.
    pub low_legs: bool,
    /// Spacing of the candidate touching points [m]; > 0, default 60.
    pub touch_spacing_m: f64,
    /// Lateral law's length L [m]; > 0, default 200.
    pub lateral_length_m: f64,
    /// Lateral law's heading gain [1/s]; > 0, default 0.25.
    pub heading_gain_per_s: f64,
    /// Altitude tracking's natural frequency [rad/s]; > 0, default 0.02.
    pub vertical_omega_rad_s: f64,
    /// Altitude tracking's damping [1]; > 0, default 0.9.
    pub vertical_damping: f64,
    /// A goal is missed once the progress is this far past its touching point [m]; > 0, default 400.
    pub miss_after_m: f64,
    /// Loiter circles' radius as a multiple of the least turn radius [1]; ≥ 1.02, default 1.2.
    pub loiter_radius_factor: f64,
    /// Least net power of circling for a loiter to charge there [W]; > 0, default 3.
    pub loiter_min_net_w: f64,
    /// Most circles in one loiter; ≥ 1, default 400.
    pub loiter_max_circles: u32,
    /// Most repairs (re-route, re-profile or loiter) of one attempt; ≥ 1, default 60.
    pub max_repairs: usize,
    /// Rounds of constraint generation of the route; ≥ 1, default 64.
    pub max_route_rounds: usize,
    /// When no attempt gives a tour, run Algorithms 1–3 and return
    /// Algorithm 3's tour if it has one; default true.
    pub fallback_to_trees: bool,
}

impl Default for FastestSettings {
    fn default() -> Self {
        FastestSettings {
            step_s: 2.0,
            turn_radius_factor: 1.15,
            vertical_accel_fraction: 0.7,
            theta_fraction: 0.8,
            cruise_below_ceiling_m: 3.0,
            goal_margin_m: 60.0,
            goal_altitude_margin_m: 8.0,
            route_cell_m: 0.0,
            obstacle_margin_m: 150.0,
            obstacle_altitude_margin_m: 10.0,
            low_legs: false,
            touch_spacing_m: 60.0,
            lateral_length_m: 200.0,
            heading_gain_per_s: 0.25,
            vertical_omega_rad_s: 0.02,
            vertical_damping: 0.9,
            miss_after_m: 400.0,
            loiter_radius_factor: 1.2,
            loiter_min_net_w: 3.0,
            loiter_max_circles: 400,
            max_repairs: 60,
            max_route_rounds: 64,
            fallback_to_trees: true,
        }
    }
}

impl FastestSettings {
    /// The settings with every value brought into its range (NaN to the default).
    pub fn clamped(&self) -> FastestSettings {
        let d = FastestSettings::default();
        let c =
            |v: f64, lo: f64, hi: f64, def: f64| if v.is_finite() { v.clamp(lo, hi) } else { def };
        FastestSettings {
            step_s: c(self.step_s, 0.05, 60.0, d.step_s),
            turn_radius_factor: c(self.turn_radius_factor, 1.02, 5.0, d.turn_radius_factor),
            vertical_accel_fraction: c(
                self.vertical_accel_fraction,
                0.01,
                1.0,
                d.vertical_accel_fraction,
            ),
            theta_fraction: c(self.theta_fraction, 0.01, 1.0, d.theta_fraction),
            cruise_below_ceiling_m: c(
                self.cruise_below_ceiling_m,
                0.0,
                1e5,
                d.cruise_below_ceiling_m,
            ),
            goal_margin_m: c(self.goal_margin_m, 0.0, 1e5, d.goal_margin_m),
            goal_altitude_margin_m: c(
                self.goal_altitude_margin_m,
                0.0,
                1e5,
                d.goal_altitude_margin_m,
            ),
            route_cell_m: c(self.route_cell_m, 0.0, 1e4, d.route_cell_m),
            obstacle_margin_m: c(self.obstacle_margin_m, 0.0, 1e4, d.obstacle_margin_m),
            obstacle_altitude_margin_m: c(
                self.obstacle_altitude_margin_m,
                0.0,
                1e4,
                d.obstacle_altitude_margin_m,
            ),
            low_legs: self.low_legs,
            touch_spacing_m: c(self.touch_spacing_m, 1.0, 1e4, d.touch_spacing_m),
            lateral_length_m: c(self.lateral_length_m, 1.0, 1e5, d.lateral_length_m),
            heading_gain_per_s: c(self.heading_gain_per_s, 1e-4, 10.0, d.heading_gain_per_s),
            vertical_omega_rad_s: c(
                self.vertical_omega_rad_s,
                1e-5,
                10.0,
                d.vertical_omega_rad_s,
            ),
            vertical_damping: c(self.vertical_damping, 1e-3, 10.0, d.vertical_damping),
            miss_after_m: c(self.miss_after_m, 1.0, 1e6, d.miss_after_m),
            loiter_radius_factor: c(
                self.loiter_radius_factor,
                1.02,
                50.0,
                d.loiter_radius_factor,
            ),
            loiter_min_net_w: c(self.loiter_min_net_w, 1e-3, 1e4, d.loiter_min_net_w),
            loiter_max_circles: self.loiter_max_circles.max(1),
            max_repairs: self.max_repairs.max(1),
            max_route_rounds: self.max_route_rounds.max(1),
            fallback_to_trees: self.fallback_to_trees,
        }
    }
}
