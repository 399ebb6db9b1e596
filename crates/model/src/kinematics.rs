//! Eq. (1): the UAV's point-mass kinematics.
//!
//! ```text
//! ẋ = V cos θ cos ψ      ẏ = V cos θ sin ψ      ż = V sin θ
//! θ̇ = μ                  ψ̇ = g tan φ / V
//! ```
//!
//! Frame: local east-north-up, x east, y north, z up [m]. `ψ` is measured from
//! the x axis (east) toward the y axis (north), i.e. counter-clockwise seen from
//! above, as in the paper's Figure 2; `θ > 0` climbs; `φ > 0` increases `ψ`
//! (a left, counter-clockwise turn). Under a constant control `(μ, φ)` the angles
//! are linear in time and the position integrals have closed forms, which
//! [`propagate_exact`] evaluates without any step size.

use crate::STANDARD_GRAVITY_M_S2;

/// The UAV state `x = {p, θ, ψ}` of eq. (1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// East coordinate [m].
    pub x_m: f64,
    /// North coordinate [m].
    pub y_m: f64,
    /// Altitude above sea level [m].
    pub z_m: f64,
    /// Flight path angle θ [rad], positive climbing.
    pub theta_rad: f64,
    /// Heading ψ [rad], from east toward north (counter-clockwise from above).
    pub psi_rad: f64,
}

/// The control input `u = {μ, φ}` of eq. (1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// Flight path angle rate μ [rad/s].
    pub mu_rad_s: f64,
    /// Bank angle φ [rad]; positive turns toward increasing ψ.
    pub phi_rad: f64,
}

/// Heading rate `ψ̇ = g tan φ / V` of eq. (1), fifth line.
///
/// `phi_rad` bank angle [rad]; `speed_m_s` airspeed V [m/s]. Returns [rad/s].
pub fn heading_rate_rad_s(phi_rad: f64, speed_m_s: f64) -> f64 {
    STANDARD_GRAVITY_M_S2 * phi_rad.tan() / speed_m_s
}

/// Turn radius `V / ψ̇ = V² / (g tan φ)` [m] for a bank angle [rad] and speed
/// [m/s]; infinite for `φ = 0`.
pub fn turn_radius_m(phi_rad: f64, speed_m_s: f64) -> f64 {
    speed_m_s / heading_rate_rad_s(phi_rad, speed_m_s).abs()
}

/// `sin(x)/x`, continuous at 0.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        // Taylor: 1 − x²/6 + x⁴/120, error < 1e-20 here.
        let x2 = x * x;
        1.0 - x2 / 6.0 + x2 * x2 / 120.0
    } else {
        x.sin() / x
    }
}

/// Eq. (1) integrated exactly: the state after flying `duration_s` [s] from
/// `state` under the constant `control`, at airspeed `speed_m_s` [m/s].
///
/// With `θ(s) = θ₀ + μ s` and `ψ(s) = ψ₀ + ω s` (`ω` from
/// [`heading_rate_rad_s`]), `cos θ cos ψ = ½[cos(θ+ψ) + cos(θ−ψ)]` and
/// `cos θ sin ψ = ½[sin(θ+ψ) − sin(θ−ψ)]`, so every coordinate is a sum of
/// integrals of sines and cosines of linear phases, which have closed forms.
/// The heading is returned unwrapped (not reduced modulo 2π).
pub fn propagate_exact(state: &State, control: &Control, speed_m_s: f64, duration_s: f64) -> State {
    ArcOfControl::new(control, speed_m_s, duration_s).end_from(state)
}

/// The factors of [`propagate_exact`] that depend on the control, the
/// airspeed and the duration alone: ω, and for each linear phase of rate b
/// its half turn `b t / 2` [rad] and `sinc(b t / 2)`. Made once, they give
/// the end of that arc from any state ([`ArcOfControl::end_from`]) with the
/// same bits as [`propagate_exact`], which is made of them; a tree makes one
/// per control for its edge duration δ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcOfControl {
    /// μ [rad/s].
    mu_rad_s: f64,
    /// ω [rad/s].
    omega_rad_s: f64,
    /// V [m/s].
    speed_m_s: f64,
    /// t [s].
    duration_s: f64,
    /// `(μ + ω) t / 2` [rad] and its sinc.
    sum_half_turn_rad: f64,
    sum_sinc: f64,
    /// `(μ − ω) t / 2` [rad] and its sinc.
    diff_half_turn_rad: f64,
    diff_sinc: f64,
    /// `μ t / 2` [rad] and its sinc.
    pitch_half_turn_rad: f64,
    pitch_sinc: f64,
}

impl ArcOfControl {
    /// The arc of `control` flown for `duration_s` [s] at `speed_m_s` [m/s].
    pub fn new(control: &Control, speed_m_s: f64, duration_s: f64) -> Self {
        let omega = heading_rate_rad_s(control.phi_rad, speed_m_s);
        let mu = control.mu_rad_s;
        let t = duration_s;
        // `0.5 · b · t`, as `∫ cos(a + b s) ds = t cos(a + b t/2) sinc(b t/2)` evaluates it.
        let half_turn = |b: f64| 0.5 * b * t;
        let (sum, diff, pitch) = (half_turn(mu + omega), half_turn(mu - omega), half_turn(mu));
        ArcOfControl {
            mu_rad_s: mu,
            omega_rad_s: omega,
            speed_m_s,
            duration_s,
            sum_half_turn_rad: sum,
            sum_sinc: sinc(sum),
            diff_half_turn_rad: diff,
            diff_sinc: sinc(diff),
            pitch_half_turn_rad: pitch,
            pitch_sinc: sinc(pitch),
        }
    }

    /// The arc's duration t [s].
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The state at the arc's end from `state` (see [`propagate_exact`]).
    pub fn end_from(&self, state: &State) -> State {
        let (th, ps, t) = (state.theta_rad, state.psi_rad, self.duration_s);
        let half_v = 0.5 * self.speed_m_s;
        let sum_phase = th + ps;
        let diff_phase = th - ps;
        // `t · cos(a + b t/2) · sinc(b t/2)` and the same with sin, term by term.
        let cos_integral = |a: f64, half_turn: f64, s: f64| t * (a + half_turn).cos() * s;
        let sin_integral = |a: f64, half_turn: f64, s: f64| t * (a + half_turn).sin() * s;
        let dx = half_v
            * (cos_integral(sum_phase, self.sum_half_turn_rad, self.sum_sinc)
                + cos_integral(diff_phase, self.diff_half_turn_rad, self.diff_sinc));
        let dy = half_v
            * (sin_integral(sum_phase, self.sum_half_turn_rad, self.sum_sinc)
                - sin_integral(diff_phase, self.diff_half_turn_rad, self.diff_sinc));
        let dz = self.speed_m_s * sin_integral(th, self.pitch_half_turn_rad, self.pitch_sinc);
        State {
            x_m: state.x_m + dx,
            y_m: state.y_m + dy,
            z_m: state.z_m + dz,
            theta_rad: th + self.mu_rad_s * t,
            psi_rad: ps + self.omega_rad_s * t,
        }
    }
}

/// A unit phasor `cos a + i sin a`, rotated by complex multiplication.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Phasor {
    re: f64,
    im: f64,
}

impl Phasor {
    fn at(angle_rad: f64) -> Phasor {
        let (im, re) = angle_rad.sin_cos();
        Phasor { re, im }
    }
    fn times(self, o: Phasor) -> Phasor {
        Phasor {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
}

/// What [`UniformArcStepper::step`] gives for one sub-step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcSubstep {
    /// Position at the sub-step's end [m].
    pub end_m: [f64; 3],
    /// `(sin θ, cos θ)` at the sub-step's middle instant [1].
    pub mid_sin_cos_theta: (f64, f64),
    /// `(sin ψ, cos ψ)` at the sub-step's middle instant [1].
    pub mid_sin_cos_psi: (f64, f64),
    /// `cos θ` at the sub-step's end [1].
    pub end_cos_theta: f64,
}

/// Eq. (1) integrated exactly on a uniform grid of sub-steps of `dt` [s]
/// under a constant control, without a trigonometric call per sub-step.
///
/// The position increment over a sub-step is the closed form of
/// [`propagate_exact`] taken over that sub-step alone:
/// `Δx = (V dt / 2)[S₊ cos(θ+ψ)ₘ + S₋ cos(θ−ψ)ₘ]`,
/// `Δy = (V dt / 2)[S₊ sin(θ+ψ)ₘ − S₋ sin(θ−ψ)ₘ]`, `Δz = V dt S_z sin θₘ`,
/// with `(·)ₘ` at the sub-step's middle instant and `S₊, S₋, S_z` the
/// constants `sinc((μ±ω) dt/2)`, `sinc(μ dt/2)`. The phases are linear in
/// time, so their phasors advance by one constant rotation per sub-step (a
/// complex multiplication). Rounding grows like the number of sub-steps
/// times 1e-16: under 1e-9 m against [`propagate_exact`] over an edge of
/// 120 s (tested). Positions are the running sum of the increments.
#[derive(Debug, Clone)]
pub struct UniformArcStepper {
    position_m: [f64; 3],
    sum_phase: Phasor,
    diff_phase: Phasor,
    theta_phase: Phasor,
    sum_rotation: Phasor,
    diff_rotation: Phasor,
    theta_rotation: Phasor,
    half_theta_rotation: Phasor,
    k_sum_m: f64,
    k_diff_m: f64,
    k_z_m: f64,
}

impl UniformArcStepper {
    /// A stepper from `state` under `control` at `speed_m_s` [m/s] with
    /// sub-steps of `dt_s` [s].
    pub fn new(state: &State, control: &Control, speed_m_s: f64, dt_s: f64) -> Self {
        let omega = heading_rate_rad_s(control.phi_rad, speed_m_s);
        let mu = control.mu_rad_s;
        let theta_mid = state.theta_rad + 0.5 * mu * dt_s;
        let psi_mid = state.psi_rad + 0.5 * omega * dt_s;
        UniformArcStepper {
            position_m: [state.x_m, state.y_m, state.z_m],
            sum_phase: Phasor::at(theta_mid + psi_mid),
            diff_phase: Phasor::at(theta_mid - psi_mid),
            theta_phase: Phasor::at(theta_mid),
            sum_rotation: Phasor::at((mu + omega) * dt_s),
            diff_rotation: Phasor::at((mu - omega) * dt_s),
            theta_rotation: Phasor::at(mu * dt_s),
            half_theta_rotation: Phasor::at(0.5 * mu * dt_s),
            k_sum_m: 0.5 * speed_m_s * dt_s * sinc(0.5 * (mu + omega) * dt_s),
            k_diff_m: 0.5 * speed_m_s * dt_s * sinc(0.5 * (mu - omega) * dt_s),
            k_z_m: speed_m_s * dt_s * sinc(0.5 * mu * dt_s),
        }
    }

    /// Flies the next sub-step.
    pub fn step(&mut self) -> ArcSubstep {
        let (sp, dp, tp) = (self.sum_phase, self.diff_phase, self.theta_phase);
        self.position_m[0] += self.k_sum_m * sp.re + self.k_diff_m * dp.re;
        self.position_m[1] += self.k_sum_m * sp.im - self.k_diff_m * dp.im;
        self.position_m[2] += self.k_z_m * tp.im;
        // exp(iψ) = exp(i(θ+ψ)) · exp(−iθ).
        let psi = Phasor {
            re: sp.re * tp.re + sp.im * tp.im,
            im: sp.im * tp.re - sp.re * tp.im,
        };
        let end_theta = tp.times(self.half_theta_rotation);
        self.sum_phase = sp.times(self.sum_rotation);
        self.diff_phase = dp.times(self.diff_rotation);
        self.theta_phase = tp.times(self.theta_rotation);
        ArcSubstep {
            end_m: self.position_m,
            mid_sin_cos_theta: (tp.im, tp.re),
            mid_sin_cos_psi: (psi.im, psi.re),
            end_cos_theta: end_theta.re,
        }
    }
}

/// Right-hand side of eq. (1): the state derivative
/// `[ẋ, ẏ, ż, θ̇, ψ̇]` [m/s, m/s, m/s, rad/s, rad/s].
pub fn state_derivative(state: &State, control: &Control, speed_m_s: f64) -> [f64; 5] {
    let (st, ct) = state.theta_rad.sin_cos();
    let (sp, cp) = state.psi_rad.sin_cos();
    [
        speed_m_s * ct * cp,
        speed_m_s * ct * sp,
        speed_m_s * st,
        control.mu_rad_s,
        heading_rate_rad_s(control.phi_rad, speed_m_s),
    ]
}

/// Eq. (1) integrated by classical fourth-order Runge–Kutta with `steps`
/// equal steps over `duration_s` [s]. A reference for [`propagate_exact`].
pub fn propagate_rk4(
    state: &State,
    control: &Control,
    speed_m_s: f64,
    duration_s: f64,
    steps: usize,
) -> State {
    let calm = |_: f64, _: f64, _: f64, _: f64| [0.0; 3];
    propagate_rk4_in_wind(state, control, speed_m_s, (0.0, duration_s, steps), &calm)
}

/// Eq. (1) over the ground in a wind, integrated by classical fourth-order
/// Runge–Kutta with `steps` equal steps over `duration_s` [s] from `state` at
/// `t0_s` [s]: `ṗ = V (cos θ cos ψ, cos θ sin ψ, sin θ) + w(p, t)`, with the
/// wind `wind(x, y, z, t)` [m/s, ENU] (`crate::wind`); θ and ψ move as in
/// still air. The independent check's integrator.
pub fn propagate_rk4_in_wind(
    state: &State,
    control: &Control,
    speed_m_s: f64,
    (t0_s, duration_s, steps): (f64, f64, usize),
    wind: &dyn Fn(f64, f64, f64, f64) -> [f64; 3],
) -> State {
    let h = duration_s / steps.max(1) as f64;
    let derivative = |s: &State, t: f64| {
        let mut d = state_derivative(s, control, speed_m_s);
        let w = wind(s.x_m, s.y_m, s.z_m, t);
        d[0] += w[0];
        d[1] += w[1];
        d[2] += w[2];
        d
    };
    let add = |s: &State, k: &[f64; 5], f: f64| State {
        x_m: s.x_m + f * k[0],
        y_m: s.y_m + f * k[1],
        z_m: s.z_m + f * k[2],
        theta_rad: s.theta_rad + f * k[3],
        psi_rad: s.psi_rad + f * k[4],
    };
    let mut s = *state;
    let mut t = t0_s;
    for _ in 0..steps.max(1) {
        let k1 = derivative(&s, t);
        let k2 = derivative(&add(&s, &k1, 0.5 * h), t + 0.5 * h);
        let k3 = derivative(&add(&s, &k2, 0.5 * h), t + 0.5 * h);
        let k4 = derivative(&add(&s, &k3, h), t + h);
        let mut k = [0.0; 5];
        for i in 0..5 {
            k[i] = (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
        }
        s = add(&s, &k, h);
        t += h;
    }
    s
}

/// The discrete control set U of section 4.1:
/// `μ = j_μ U_max / n_μ`, `j_μ = −n_μ..=n_μ`, and `φ = j_φ Φ_max / n_φ`,
/// `j_φ = −n_φ..=n_φ`; `(2n_μ+1)(2n_φ+1)` controls, ordered by `j_μ` then `j_φ`.
///
/// `mu_max_rad_s` U_max [rad/s]; `phi_max_rad` Φ_max [rad]; `n_mu`, `n_phi` ≥ 1.
pub fn discrete_control_set(
    mu_max_rad_s: f64,
    phi_max_rad: f64,
    n_mu: u32,
    n_phi: u32,
) -> Vec<Control> {
    let (nm, np) = (n_mu as i64, n_phi as i64);
    let mut controls = Vec::with_capacity(((2 * nm + 1) * (2 * np + 1)) as usize);
    for j_mu in -nm..=nm {
        for j_phi in -np..=np {
            controls.push(Control {
                mu_rad_s: j_mu as f64 * mu_max_rad_s / nm as f64,
                phi_rad: j_phi as f64 * phi_max_rad / np as f64,
            });
        }
    }
    controls
}

/// Unit vector of the velocity (the body's forward axis) in ENU for flight
/// path angle `theta_rad` [rad] and heading `psi_rad` [rad].
pub fn forward_unit_vector_enu(theta_rad: f64, psi_rad: f64) -> [f64; 3] {
    let (st, ct) = theta_rad.sin_cos();
    let (sp, cp) = psi_rad.sin_cos();
    [ct * cp, ct * sp, st]
}

#[cfg(test)]
mod tests {
    use super::*;

    const V: f64 = 15.0;

    /// Level at the origin, heading east (θ = ψ = 0).
    fn origin_heading_east() -> State {
        State {
            x_m: 0.0,
            y_m: 0.0,
            z_m: 0.0,
            theta_rad: 0.0,
            psi_rad: 0.0,
        }
    }

    fn control(mu_rad_s: f64, phi_rad: f64) -> Control {
        Control { mu_rad_s, phi_rad }
    }

    /// Straight-line distance between two states' positions [m].
    fn distance_m(a: &State, b: &State) -> f64 {
        ((a.x_m - b.x_m).powi(2) + (a.y_m - b.y_m).powi(2) + (a.z_m - b.z_m).powi(2)).sqrt()
    }

    fn s0() -> State {
        State {
            x_m: 100.0,
            y_m: -50.0,
            z_m: 7000.0,
            theta_rad: 0.03,
            psi_rad: 1.0,
        }
    }

    #[test]
    fn straight_level_flight_golden() {
        // θ = 0, ψ = 0, μ = φ = 0: x grows by V t = 15 · 120 = 1800 m, nothing else moves.
        let s = origin_heading_east();
        let c = control(0.0, 0.0);
        let e = propagate_exact(&s, &c, V, 120.0);
        assert!((e.x_m - 1800.0).abs() < 1e-9 && e.y_m.abs() < 1e-9 && e.z_m.abs() < 1e-9);
    }

    #[test]
    fn level_turn_is_a_circle_golden() {
        // θ = 0, φ = 5°: ω = g tan 5° / V = 9.80665 · 0.0874887 / 15 = 0.0571985 rad/s,
        // radius R = V/ω = 262.245 m; after a half turn (t = π/ω) the UAV has moved
        // 2R to the left of its heading: from heading east, to y = 2R, x = 0.
        let s = origin_heading_east();
        let c = control(0.0, 5f64.to_radians());
        let w = heading_rate_rad_s(c.phi_rad, V);
        assert!((w - 0.057_198_5).abs() < 1e-6);
        let r = turn_radius_m(c.phi_rad, V);
        assert!((r - 262.245).abs() < 1e-2, "{r}");
        let e = propagate_exact(&s, &c, V, std::f64::consts::PI / w);
        assert!(e.x_m.abs() < 1e-9, "{e:?}");
        assert!((e.y_m - 2.0 * r).abs() < 1e-9, "{e:?}");
        assert!((e.psi_rad - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn climb_with_pitch_rate_golden() {
        // ψ = 0, θ₀ = 0, μ = 1°/min, t = 120 s: θ(t) = 2°, z = V (1 − cos θ(t)) / μ
        // = 15 · (1 − cos 2°) / (π/180/60) = 15 · 6.0917e-4 / 2.90888e-4 = 31.412 m.
        let s = origin_heading_east();
        let mu = 1f64.to_radians() / 60.0;
        let e = propagate_exact(&s, &control(mu, 0.0), V, 120.0);
        let expected_z = V * (1.0 - 2f64.to_radians().cos()) / mu;
        assert!((e.z_m - expected_z).abs() < 1e-9);
        assert!((expected_z - 31.412).abs() < 1e-3, "{expected_z}");
        assert!((e.theta_rad - 2f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn exact_matches_fine_rk4_within_a_centimetre_over_two_minutes_for_every_control() {
        for c in discrete_control_set(1f64.to_radians() / 60.0, 5f64.to_radians(), 2, 2) {
            let a = propagate_exact(&s0(), &c, V, 120.0);
            let b = propagate_rk4(&s0(), &c, V, 120.0, 12_000);
            let d = distance_m(&a, &b);
            assert!(d < 1e-6, "control {c:?}: {d} m");
            assert!((a.theta_rad - b.theta_rad).abs() < 1e-12);
            assert!((a.psi_rad - b.psi_rad).abs() < 1e-9);
        }
    }

    #[test]
    fn straight_flight_in_a_constant_wind_drifts_by_w_t_golden() {
        // Level, heading east at 15 m/s for 120 s in a wind of (3, −4) m/s: the air path is
        // 1800 m east; the wind adds (3, −4) · 120 = (360, −480) m: the end is (2160, −480, 0).
        let wind = |_: f64, _: f64, _: f64, _: f64| [3.0, -4.0, 0.0];
        let e = propagate_rk4_in_wind(
            &origin_heading_east(),
            &control(0.0, 0.0),
            V,
            (0.0, 120.0, 120),
            &wind,
        );
        assert!((e.x_m - 2160.0).abs() < 1e-9, "{e:?}");
        assert!((e.y_m + 480.0).abs() < 1e-9, "{e:?}");
        assert!(e.z_m.abs() < 1e-9 && e.psi_rad.abs() < 1e-15);
    }

    #[test]
    fn a_full_bank_circle_in_a_constant_wind_is_a_trochoid_whose_centre_drifts_by_w_golden() {
        // φ = 5°: ω = 0.0571985 rad/s, R = 262.245 m (as in level_turn_is_a_circle_golden). In
        // still air a full turn (t = 2π/ω = 109.849 s) returns to the start; in a wind w the
        // air-mass circle's centre moves by w t, so after a full turn the UAV is at w · 2π/ω,
        // and halfway (t = π/ω) it is at (0, 2R) + w π/ω.
        let c = control(0.0, 5f64.to_radians());
        let w_rad_s = heading_rate_rad_s(c.phi_rad, V);
        let r = turn_radius_m(c.phi_rad, V);
        let wind_v = [2.0, 1.0, 0.0];
        let wind = move |_: f64, _: f64, _: f64, _: f64| wind_v;
        let full = 2.0 * std::f64::consts::PI / w_rad_s;
        assert!((full - 109.849).abs() < 1e-3, "{full}");
        let s = origin_heading_east();
        let e = propagate_rk4_in_wind(&s, &c, V, (0.0, full, 2000), &wind);
        assert!((e.x_m - 2.0 * full).abs() < 1e-6, "{e:?}");
        assert!((e.y_m - full).abs() < 1e-6, "{e:?}");
        let h = propagate_rk4_in_wind(&s, &c, V, (0.0, 0.5 * full, 1000), &wind);
        assert!((h.x_m - full).abs() < 1e-6, "{h:?}");
        assert!((h.y_m - (2.0 * r + 0.5 * full)).abs() < 1e-6, "{h:?}");
    }

    #[test]
    fn rk4_in_a_calm_wind_is_the_still_air_rk4() {
        let calm = |_: f64, _: f64, _: f64, _: f64| [0.0; 3];
        let c = control(2e-4, -0.05);
        let a = propagate_rk4_in_wind(&s0(), &c, V, (0.0, 120.0, 40), &calm);
        let b = propagate_rk4(&s0(), &c, V, 120.0, 40);
        assert!(distance_m(&a, &b) < 1e-12);
    }

    #[test]
    fn control_set_has_paper_cardinality_and_bounds() {
        let u = discrete_control_set(0.5, 0.1, 2, 2);
        assert_eq!(u.len(), 25);
        assert!(u
            .iter()
            .all(|c| c.mu_rad_s.abs() <= 0.5 + 1e-15 && c.phi_rad.abs() <= 0.1 + 1e-15));
        assert!(u.contains(&control(0.0, 0.0)));
        assert!(u.contains(&control(-0.25, 0.05)));
    }

    #[test]
    fn speed_is_constant_along_the_exact_arc() {
        // |ṗ| = V: the chord of a short piece of arc approaches V·dt.
        let c = control(2.9e-4, -0.06);
        let a = propagate_exact(&s0(), &c, V, 60.0);
        let b = propagate_exact(&a, &c, V, 1e-3);
        let d = distance_m(&a, &b);
        assert!((d / 1e-3 - V).abs() < 1e-5);
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig {
                rng_seed: proptest::test_runner::RngSeed::Fixed(1),
                failure_persistence: None,
                ..ProptestConfig::default()
            })]
            /// The closed form made of [`ArcOfControl`]'s factors gives the bits
            /// of the formula term by term, each integral
            /// `t · cos(a + b t/2) · sinc(b t/2)` evaluated whole; also for
            /// controls with μ = 0 or φ = 0 (the sinc's series branch), and one
            /// arc serves many states.
            #[test]
            fn an_arc_of_control_gives_the_bits_of_the_closed_form_term_by_term(
                x in -5e4f64..5e4, y in -5e4f64..5e4, z in 0.0f64..1e4,
                theta in -0.2f64..0.2, psi in -20.0f64..20.0,
                mu in prop_oneof![Just(0.0), -3e-4f64..3e-4],
                phi in prop_oneof![Just(0.0), -0.6f64..0.6],
                t in prop_oneof![Just(120.0), 0.0f64..400.0],
                speed in 8.0f64..40.0,
            ) {
                fn integral_of_cos_linear_phase(a: f64, b: f64, t: f64) -> f64 {
                    t * (a + 0.5 * b * t).cos() * sinc(0.5 * b * t)
                }
                fn integral_of_sin_linear_phase(a: f64, b: f64, t: f64) -> f64 {
                    t * (a + 0.5 * b * t).sin() * sinc(0.5 * b * t)
                }
                let c = Control { mu_rad_s: mu, phi_rad: phi };
                let arc = ArcOfControl::new(&c, speed, t);
                for shift in [0.0, 1.0, -2.5] {
                    let s = State { x_m: x, y_m: y, z_m: z, theta_rad: theta, psi_rad: psi + shift };
                    let omega = heading_rate_rad_s(phi, speed);
                    let (sum, diff) = (theta + s.psi_rad, theta - s.psi_rad);
                    let half_v = 0.5 * speed;
                    let want = State {
                        x_m: x + half_v
                            * (integral_of_cos_linear_phase(sum, mu + omega, t)
                                + integral_of_cos_linear_phase(diff, mu - omega, t)),
                        y_m: y + half_v
                            * (integral_of_sin_linear_phase(sum, mu + omega, t)
                                - integral_of_sin_linear_phase(diff, mu - omega, t)),
                        z_m: z + speed * integral_of_sin_linear_phase(theta, mu, t),
                        theta_rad: theta + mu * t,
                        psi_rad: s.psi_rad + omega * t,
                    };
                    for got in [arc.end_from(&s), propagate_exact(&s, &c, speed, t)] {
                        prop_assert_eq!(got.x_m.to_bits(), want.x_m.to_bits());
                        prop_assert_eq!(got.y_m.to_bits(), want.y_m.to_bits());
                        prop_assert_eq!(got.z_m.to_bits(), want.z_m.to_bits());
                        prop_assert_eq!(got.theta_rad.to_bits(), want.theta_rad.to_bits());
                        prop_assert_eq!(got.psi_rad.to_bits(), want.psi_rad.to_bits());
                    }
                }
            }

            /// Propagating over t1 then t2 equals propagating over t1 + t2.
            #[test]
            fn propagation_composes(
                theta in -0.2f64..0.2, psi in -7.0f64..7.0,
                mu in -3e-4f64..3e-4, phi in -0.09f64..0.09,
                t1 in 0.0f64..120.0, t2 in 0.0f64..120.0,
            ) {
                let s = State { x_m: 10.0, y_m: 20.0, z_m: 5000.0, theta_rad: theta, psi_rad: psi };
                let c = Control { mu_rad_s: mu, phi_rad: phi };
                let a = propagate_exact(&propagate_exact(&s, &c, V, t1), &c, V, t2);
                let b = propagate_exact(&s, &c, V, t1 + t2);
                prop_assert!((a.x_m - b.x_m).abs() < 1e-8);
                prop_assert!((a.y_m - b.y_m).abs() < 1e-8);
                prop_assert!((a.z_m - b.z_m).abs() < 1e-8);
                prop_assert!((a.psi_rad - b.psi_rad).abs() < 1e-12);
            }

            /// The phasor stepper lands on the closed form at every sub-step boundary
            /// and gives the attitude of every sub-step's middle instant.
            #[test]
            fn uniform_arc_stepper_matches_closed_form(
                theta in -0.2f64..0.2, psi in -7.0f64..7.0,
                mu in -3e-4f64..3e-4, phi in -0.6f64..0.6,
                steps in 1usize..240, dt in 0.1f64..2.0,
            ) {
                let s = State { x_m: 10.0, y_m: 20.0, z_m: 5000.0, theta_rad: theta, psi_rad: psi };
                let c = Control { mu_rad_s: mu, phi_rad: phi };
                let omega = heading_rate_rad_s(phi, V);
                let mut stepper = UniformArcStepper::new(&s, &c, V, dt);
                for k in 0..steps {
                    let sub = stepper.step();
                    let exact = propagate_exact(&s, &c, V, (k as f64 + 1.0) * dt);
                    prop_assert!((sub.end_m[0] - exact.x_m).abs() < 1e-9);
                    prop_assert!((sub.end_m[1] - exact.y_m).abs() < 1e-9);
                    prop_assert!((sub.end_m[2] - exact.z_m).abs() < 1e-9);
                    let t_mid = (k as f64 + 0.5) * dt;
                    let (st, ct) = (theta + mu * t_mid).sin_cos();
                    let (sp, cp) = (psi + omega * t_mid).sin_cos();
                    prop_assert!((sub.mid_sin_cos_theta.0 - st).abs() < 1e-12);
                    prop_assert!((sub.mid_sin_cos_theta.1 - ct).abs() < 1e-12);
                    prop_assert!((sub.mid_sin_cos_psi.0 - sp).abs() < 1e-12);
                    prop_assert!((sub.mid_sin_cos_psi.1 - cp).abs() < 1e-12);
                    prop_assert!((sub.end_cos_theta - exact.theta_rad.cos()).abs() < 1e-12);
                }
            }
        }
    }
}
