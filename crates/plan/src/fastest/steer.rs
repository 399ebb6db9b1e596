//! The steering law: from the state and the reference (path and altitude
//! profile), a control `(μ, φ)` inside `|μ| ≤ U_max`, `|φ| ≤ Φ_max`, that
//! keeps `|θ| ≤ θ_max` and the ceiling's braking condition.
//!
//! Lateral (eq. (1), fifth line, ψ̇ = g tan φ / V): the commanded turn rate is
//! the path's curvature times the horizontal speed (feedforward) plus a
//! proportional correction toward the heading `ψ_path − atan(e / L)` (e the
//! lateral offset, positive to the left, L a length that sets how fast the
//! offset is closed); `φ = atan(V ψ̇_cmd / g)`.
//!
//! Vertical (ż = V sin θ, θ̇ = μ): a second-order tracking of the planned
//! altitude, `z̈_cmd = z̈_ref + 2ζω (ż_ref − ż) + ω² (z_ref − z)`,
//! `μ = z̈_cmd / (V cos θ)`, clamped so that θ stays within its limit and
//! pitched down at U_max whenever the end of the step could not otherwise
//! stay under the ceiling (the braking rise `V(1 − cos θ)/U_max` of
//! [`crate::flight::FlightModel::can_stay_below_ceiling`]).

use solar_uav_model::kinematics::{Control, State};
use solar_uav_model::STANDARD_GRAVITY_M_S2;

use super::geom::wrap_pi;
use super::path::Projection;

/// Gains of the steering law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// L of the lateral law [m].
    pub lateral_length_m: f64,
    /// Heading gain k_ψ [1/s].
    pub heading_gain_per_s: f64,
    /// Natural frequency ω of the altitude tracking [rad/s].
    pub vertical_omega_rad_s: f64,
    /// Damping ζ of the altitude tracking [1].
    pub vertical_damping: f64,
}

/// The limits the law keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// V [m/s].
    pub speed_m_s: f64,
    /// Φ_max [rad].
    pub phi_max_rad: f64,
    /// U_max [rad/s].
    pub mu_max_rad_s: f64,
    /// |θ| limit the law keeps [rad] (at most θ_max).
    pub theta_limit_rad: f64,
    /// Highest altitude a sub-step boundary may have [m] (the model's ceiling, less a guard).
    pub ceiling_m: f64,
}

/// Bank angle [rad] that flies the heading rate `omega_rad_s` [rad/s] at
/// speed `v` [m/s]: `φ = atan(V ψ̇ / g)`.
pub fn bank_for_turn_rate(omega_rad_s: f64, v_m_s: f64) -> f64 {
    (v_m_s * omega_rad_s / STANDARD_GRAVITY_M_S2).atan()
}

/// Lateral law: φ [rad] from the state's heading ψ and θ, and the path's
/// heading and the lateral offset e at the state's projection on it, with
/// the path's curvature κ [1/m], in the horizontal wind `wind_m_s` [m/s,
/// east and north] at the state.
///
/// In a wind the law steers the ground track: the heading is offset into the
/// wind by the crab angle `−asin(w_n / (V cos θ))` (w_n the wind's component to
/// the left of the path; its ratio held below 0.95, past which no heading
/// keeps the track), and the feedforward turn rate is κ times the ground
/// speed along the path, `V cos θ cos(crab) + w_t`. In still air both are
/// the plain law's.
pub fn bank(
    state: &State,
    at: &Projection,
    curvature_per_m: f64,
    wind_m_s: [f64; 2],
    g: &Gains,
    lim: &Limits,
) -> f64 {
    let v = lim.speed_m_s;
    let mut desired = at.psi_rad - (at.lateral_m / g.lateral_length_m).atan();
    let mut feedforward = curvature_per_m * v * state.theta_rad.cos();
    if wind_m_s != [0.0; 2] {
        let horizontal = v * state.theta_rad.cos();
        let (sp, cp) = at.psi_rad.sin_cos();
        let along = wind_m_s[0] * cp + wind_m_s[1] * sp;
        let to_the_left = -wind_m_s[0] * sp + wind_m_s[1] * cp;
        let crab = -(to_the_left / horizontal).clamp(-0.95, 0.95).asin();
        desired += crab;
        feedforward = curvature_per_m * (horizontal * crab.cos() + along);
    }
    let omega = feedforward + g.heading_gain_per_s * wrap_pi(desired - state.psi_rad);
    let phi = bank_for_turn_rate(omega, v);
    if phi.is_finite() {
        phi.clamp(-lim.phi_max_rad, lim.phi_max_rad)
    } else {
        0.0
    }
}

/// Vertical law: μ [rad/s] for a step of `dt_s` [s] from `state`, tracking
/// the reference altitude, rate and acceleration `(z, ż, z̈)` [m, m/s, m/s²].
pub fn pitch_rate(
    state: &State,
    reference: (f64, f64, f64),
    dt_s: f64,
    g: &Gains,
    lim: &Limits,
) -> f64 {
    let v = lim.speed_m_s;
    let (z_ref, zd_ref, zdd_ref) = reference;
    let zd = v * state.theta_rad.sin();
    let w = g.vertical_omega_rad_s;
    let zdd = zdd_ref + 2.0 * g.vertical_damping * w * (zd_ref - zd) + w * w * (z_ref - state.z_m);
    let mut mu = zdd / (v * state.theta_rad.cos().max(0.1));
    if !mu.is_finite() {
        mu = 0.0;
    }
    let u = lim.mu_max_rad_s;
    mu = mu.clamp(-u, u);
    // θ at the end of the step within the limit.
    let th_lim = lim.theta_limit_rad;
    let th1 = state.theta_rad + mu * dt_s;
    if th1 > th_lim {
        mu = ((th_lim - state.theta_rad) / dt_s).clamp(-u, u);
    } else if th1 < -th_lim {
        mu = ((-th_lim - state.theta_rad) / dt_s).clamp(-u, u);
    }
    // Ceiling: the end of the step and its braking rise below the ceiling.
    if lim.ceiling_m.is_finite() && !stays_below(state, mu, dt_s, lim) {
        mu = -u;
    }
    mu
}

/// True when flying μ for `dt_s` keeps every point of the step, and the
/// braking rise after it, under the ceiling.
fn stays_below(state: &State, mu: f64, dt_s: f64, lim: &Limits) -> bool {
    let v = lim.speed_m_s;
    let th0 = state.theta_rad;
    let th1 = th0 + mu * dt_s;
    // Highest point during the step: at most the end of the step plus the rise while θ > 0.
    let top_during = state.z_m + v * dt_s * th0.max(th1).max(0.0).sin();
    let braking = if th1 > 0.0 {
        v * (1.0 - th1.cos()) / lim.mu_max_rad_s
    } else {
        0.0
    };
    top_during + braking <= lim.ceiling_m
}

/// The control of one step.
pub fn control(phi_rad: f64, mu_rad_s: f64) -> Control {
    Control { mu_rad_s, phi_rad }
}
