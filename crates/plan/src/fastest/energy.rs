//! Trading time for energy: where a flight runs out of energy, a loiter of
//! whole circles is inserted earlier, where circling harvests the most
//! (high, in the sun), so the battery holds what the rest of the tour needs.
//!
//! The net power of circling at a point is estimated from the model's own
//! powers (eq. (4) harvest at the bank of the circle, eq. (8) at θ = 0, P_0)
//! averaged over eight headings of the circle at the time it would start.

use solar_uav_model::kinematics::State;
use solar_uav_model::power::motor_power_w;

use crate::flight::{EdgeViolation, Environment, FlightModel};
use crate::planner::MissionProblem;

use super::fly::{Failure, Flight};
use super::reference::{Loiter, Reference};
use super::steer::bank_for_turn_rate;

/// How loiters are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoiterRules {
    /// Bank of a loiter [rad] (positive).
    pub bank_rad: f64,
    /// Least net power for a place to charge [W].
    pub min_net_w: f64,
    /// Most circles in one loiter.
    pub max_circles: u32,
    /// Clearance is checked this far below the circle [m].
    pub clearance_below_m: f64,
}

/// Net power [W] of circling at bank `phi` from `state` at `t_s`, and
/// whether the circle is clear of the terrain: (P_s − P_m − P_0, clear).
pub fn circling_net_power_w(
    model: &FlightModel,
    env: &dyn Environment,
    state: &State,
    phi_rad: f64,
    t_s: f64,
    clearance_below_m: f64,
) -> (f64, bool) {
    let v = model.physics.airframe.speed_m_s;
    let omega = solar_uav_model::kinematics::heading_rate_rad_s(phi_rad, v);
    let radius = v / omega.abs();
    let side = phi_rad.signum();
    let centre = [
        state.x_m - side * radius * state.psi_rad.sin(),
        state.y_m + side * radius * state.psi_rad.cos(),
    ];
    let mut harvest = 0.0;
    let mut clear = true;
    let n = 8;
    for k in 0..n {
        let turned = std::f64::consts::TAU * k as f64 / n as f64;
        let psi = state.psi_rad + side * turned;
        let a = psi - side * std::f64::consts::FRAC_PI_2;
        let p = [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()];
        let s = State {
            x_m: p[0],
            y_m: p[1],
            z_m: state.z_m,
            theta_rad: 0.0,
            psi_rad: psi,
        };
        let (p_s, _, _) = model.powers_at(env, &s, phi_rad, t_s + turned / omega.abs());
        harvest += p_s / n as f64;
        clear &= env.is_clear(p[0], p[1], state.z_m - clearance_below_m);
    }
    let p_m = motor_power_w(&model.physics.airframe, 0.0, model.physics.negative_thrust);
    (harvest - p_m - model.physics.static_power_w, clear)
}

/// A loiter that should let a flight which ran out of energy go on: whole
/// circles at the point of the path before the failure where circling at
/// the cruise altitude harvests the most (the latest of equals) among those
/// where the battery had at least 1 Wh of room, on a side where the circle
/// is clear down to `clearance_below_m` under the cruise; as many circles as
/// fill the battery from the energy flown there (the caller trims them).
/// The loiter leaves the altitude to the profile, which spends the extra
/// travel at the cruise altitude between the dips. `None` if the flight did
/// not fail for energy or no such point charges.
pub fn loiter_for(
    problem: &MissionProblem<'_>,
    reference: &Reference,
    flight: &Flight,
    z_cruise_m: f64,
    rules: &LoiterRules,
) -> Option<Loiter> {
    let Some(Failure::Violation {
        violation: EdgeViolation::Energy { .. },
        s_m: s_fail,
        ..
    }) = flight.failure
    else {
        return None;
    };
    let (model, env) = (problem.model, problem.env);
    let v = model.physics.airframe.speed_m_s;
    let s_lo = 0.0;
    // Time and energy the flight had at a progress.
    let at_progress = |s: f64| {
        let k = flight.trace.partition_point(|tp| tp.s_m < s);
        flight
            .trace
            .get(k.min(flight.trace.len().saturating_sub(1)))
            .map_or((0.0, model.physics.e_max_wh), |tp| (tp.t_s, tp.energy_wh))
    };
    let mut best: Option<(f64, Loiter, f64)> = None; // (net, loiter, energy there)
    let n = (((s_fail - s_lo) / 200.0).ceil() as usize).clamp(1, 2000);
    for k in 0..=n {
        let s = s_lo + (s_fail - s_lo) * k as f64 / n as f64;
        if reference.loiters.iter().any(|l| (l.s_m - s).abs() < 50.0) {
            continue;
        }
        let (p, psi, _) = reference.path.at(s);
        let (t, e) = at_progress(s);
        if model.physics.e_max_wh - e < 1.0 {
            continue;
        }
        let state = State {
            x_m: p[0],
            y_m: p[1],
            z_m: z_cruise_m,
            theta_rad: 0.0,
            psi_rad: psi,
        };
        for side in [1.0, -1.0] {
            let phi = side * rules.bank_rad;
            let (net, clear) =
                circling_net_power_w(model, env, &state, phi, t, rules.clearance_below_m);
            if !clear || net < rules.min_net_w {
                continue;
            }
            if best.as_ref().is_none_or(|(b, _, _)| net >= *b) {
                let l = Loiter {
                    s_m: s,
                    circles: 1,
                    phi_rad: phi,
                };
                best = Some((net, l, e));
            }
        }
    }
    let (net, mut l, e_there) = best?;
    let circle_wh = net * l.circle_s(v) / 3600.0;
    let room = (model.physics.e_max_wh - e_there).max(circle_wh);
    l.circles = ((room / circle_wh).ceil() as u32 + 1).clamp(1, rules.max_circles);
    Some(l)
}

/// The bank [rad] of a circle of radius `factor` times the least turn radius.
pub fn loiter_bank_rad(phi_max_rad: f64, speed_m_s: f64, factor: f64) -> f64 {
    let omega_max = solar_uav_model::kinematics::heading_rate_rad_s(phi_max_rad, speed_m_s);
    bank_for_turn_rate(omega_max / factor.max(1.0), speed_m_s)
}
