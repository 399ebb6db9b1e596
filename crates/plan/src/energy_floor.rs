//! A proof, before an edge is flown, that its battery reaches the energy
//! floor: then the edge is refused whatever the flight would find, and the
//! trees skip it as they skip every invalid edge.
//!
//! # The bound
//!
//! An edge of `m` sub-steps of `Δt` from energy `E_v` steps the battery by
//! eq. (9), `E_{k+1} = min(E_max, E_k + (P_s − P_m − P_0) Δt / 3600)`; the clamp
//! only lowers, so at its last boundary `E_m ≤ E_v + Σ_k (P_s,k − P_m,k − P_0) Δt / 3600`.
//! The sub-steps are cut into a few stretches, and on each:
//!
//! * **P_m from below.** Eq. (8) is `A + B cos²θ + C sin θ` with `B ≥ 0`, a
//!   concave function of `sin θ`, which is increasing in θ on `|θ| < π/2`; θ
//!   is linear in time along an edge, so over a stretch it lies between its
//!   values at the stretch's ends, and P_m is at least the smaller of P_m
//!   there (the zero floor of
//!   [`solar_uav_model::power::NegativeThrustPolicy::FloorAtZero`] is
//!   non-decreasing, so this holds under both policies).
//! * **P_s from above.** `P_s = η_s A_s G cos λ c(z)` or 0 (shade, sun down,
//!   sun behind the panel). The panel's normal is `φ` and `θ` away from the
//!   vertical (its up component is `cos φ cos θ`, `harvest.rs`), at most
//!   `α = acos(cos φ cos |θ|_max)`; the sun is at least `ζ` from the zenith, so
//!   `λ ≥ ζ − α` and `cos λ ≤ cos(max(0, ζ − α))`. The sun of the flight is
//!   the table's, linearly interpolated and renormalised between entries: it
//!   moves along the great circle between two entries `a`, `b`, on which the
//!   up component is at most `max(a_z, b_z) / cos(γ/2)` (`γ` their angle).
//!   The cloud factor `c(z)` of a flat layer is non-decreasing in z; the
//!   altitude never rises faster than `V sin θ` plus the wind's largest up
//!   component `w_up` (0 for every wind the scenarios give), so over the first
//!   `t` seconds it stays below `z_v + t (V max(0, sin θ_hi) + w_up)`. Under a
//!   cloud forecast `c ≤ 1`. Terrain shade is not counted (the bound
//!   takes the panels as lit): a shade certificate asked of the world at the
//!   start, with the sub-steps inside it harvesting nothing, changed the trees'
//!   instructions by under 1 % from the built-in's 07:00 and 19:00 starts
//!   (`plan --k 1000 --methods rrt_star`, callgrind), and is not kept.
//!
//! If the sum of the stretches' bounds, with 10⁻⁹ relative margins on every
//! power and 10⁻⁹ Wh on the sum (the flight's own rounding over a few hundred
//! sub-steps is below 10⁻¹² Wh), is at or below the floor, the flight would
//! find `E ≤ floor` at its last boundary if nothing refused it earlier: the
//! edge is invalid. Tested against flying the edges:
//! `an_edge_proven_to_run_out_of_energy_is_refused_when_flown`.

use crate::flight::{substep_count, EdgeStart, FlightModel};
use solar_uav_model::harvest::cloud_attenuation_factor;
use solar_uav_model::kinematics::Control;
use solar_uav_model::power::MotorPowerTerms;

/// Stretches an edge is cut into for the bound (more: tighter and dearer).
const STRETCHES: usize = 4;

/// Relative margin on each bounded power [1].
const POWER_MARGIN: f64 = 1e-9;

/// Margin on the bounded energy [Wh].
const ENERGY_MARGIN_WH: f64 = 1e-9;

/// Margin on the highest altitude of an edge [m] (the stepper's rounding).
const ALTITUDE_MARGIN_M: f64 = 1e-3;

/// True when an edge flown from `start` with `control` for `duration_s` [s]
/// certainly ends at or below `energy_floor_wh` [Wh] (see the module's
/// overview), so that flying it would refuse it. False means only that the
/// bound cannot tell.
pub fn edge_certainly_runs_out_of_energy(
    model: &FlightModel,
    start: &EdgeStart,
    control: &Control,
    duration_s: f64,
    energy_floor_wh: f64,
) -> bool {
    let physics = &model.physics;
    let terms = MotorPowerTerms::of(&physics.airframe);
    // More than the battery can lose over the edge (P_m at most its level-lift value
    // plus the climb at sin θ ≤ θ_max): a start higher above the floor cannot reach it.
    let most_motor_w = terms.as_written_w(physics.theta_max_rad.clamp(0.0, 1.0), 1.0);
    let most_loss_wh = duration_s * (most_motor_w + physics.static_power_w) / 3600.0;
    let above_floor_wh = start.energy_wh - energy_floor_wh;
    if above_floor_wh > most_loss_wh || above_floor_wh.is_nan() {
        return false;
    }
    let theta_v = start.state.theta_rad;
    let theta_end = theta_v + control.mu_rad_s * duration_s;
    let half_pi = std::f64::consts::FRAC_PI_2;
    if !(theta_v.abs() < half_pi && theta_end.abs() < half_pi && duration_s > 0.0) {
        return false;
    }
    let m = substep_count(duration_s, model.max_substep_s);
    let dt = duration_s / m as f64;
    // The stretches' sub-steps `k0 .. k1`, θ at their ends, and the least each spends [Wh].
    let mut ends = [0usize; STRETCHES + 1];
    for (j, end) in ends.iter_mut().enumerate() {
        *end = (m * j).div_ceil(STRETCHES);
    }
    let theta_at = |k: usize| theta_v + control.mu_rad_s * (k as f64 * dt);
    let motor_at_ends = ends.map(|k| {
        let (s, c) = theta_at(k).sin_cos();
        terms.motor_power_w(s, c, physics.negative_thrust)
    });
    let mut energy_wh = start.energy_wh + ENERGY_MARGIN_WH;
    for j in 0..STRETCHES {
        let least_motor = motor_at_ends[j].min(motor_at_ends[j + 1]);
        let least_motor_w = least_motor - POWER_MARGIN * (1.0 + least_motor.abs());
        let substeps = (ends[j + 1] - ends[j]) as f64;
        energy_wh -= substeps * dt * (least_motor_w + physics.static_power_w) / 3600.0;
    }
    // Above the floor even without any harvest: nothing to prove.
    if energy_wh > energy_floor_wh {
        return false;
    }
    let cos_incidence =
        most_cos_incidence(model, start.t_s, duration_s, control, (theta_v, theta_end));
    let up_wind_m_s = model.wind.as_ref().map_or(0.0, |w| w.max_up_speed_m_s());
    for j in 0..STRETCHES {
        let cloud = if model.cloud_field.is_none() {
            let t1 = ends[j + 1] as f64 * dt;
            let highest_theta = theta_v.max(theta_at(ends[j + 1]));
            let climb_m_s =
                physics.airframe.speed_m_s * highest_theta.sin().max(0.0) + up_wind_m_s.max(0.0);
            let z_hi = start.state.z_m + t1 * climb_m_s + ALTITUDE_MARGIN_M;
            cloud_attenuation_factor(z_hi, physics.clouds.as_ref())
        } else {
            1.0
        };
        let most_solar_w =
            (physics.peak_solar_power_w * cos_incidence * cloud.min(1.0) * (1.0 + POWER_MARGIN))
                .max(0.0);
        let substeps = (ends[j + 1] - ends[j]) as f64;
        energy_wh += substeps * dt * most_solar_w / 3600.0;
    }
    energy_wh <= energy_floor_wh
}

/// An upper bound of `cos λ` [1] over an edge from `t_s` [s] lasting
/// `duration_s` [s] with `control`, whose θ goes linearly between
/// `thetas_rad` (start, end) [rad] (see the module's overview), margins
/// included.
fn most_cos_incidence(
    model: &FlightModel,
    t_s: f64,
    duration_s: f64,
    control: &Control,
    (theta_start, theta_end): (f64, f64),
) -> f64 {
    let sun = &model.sun;
    let vectors = &sun.unit_vectors_enu;
    let Some(last) = vectors.len().checked_sub(1) else {
        return 1.0;
    };
    if !(sun.step_s > 0.0 && t_s.is_finite()) {
        return 1.0;
    }
    // The table entries whose stretches the edge's instants can read.
    let first = ((t_s / sun.step_s).floor().max(0.0) as usize).min(last);
    let end = (((t_s + duration_s) / sun.step_s).ceil().max(0.0) as usize).clamp(first, last);
    let mut up = f64::NEG_INFINITY;
    for i in first..=end {
        let a = vectors[i];
        let b = vectors[(i + 1).min(last)];
        let cos_gamma = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
        let bulge = 1.0 / ((1.0 + cos_gamma) / 2.0).sqrt().max(1e-300);
        let top = a[2].max(b[2]);
        up = up.max(if top > 0.0 { top * bulge } else { top });
    }
    let zenith_rad = up.clamp(-1.0, 1.0).acos();
    // |θ| is largest at an end of the edge (θ is linear in time).
    let steepest = theta_start.abs().max(theta_end.abs());
    let tilt_rad = (control.phi_rad.cos() * steepest.cos())
        .clamp(-1.0, 1.0)
        .acos();
    let apart = zenith_rad - tilt_rad;
    if apart <= 0.0 {
        1.0
    } else {
        (apart.cos() + POWER_MARGIN).min(1.0)
    }
}
