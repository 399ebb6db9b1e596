//! Every default, declared once: the values a scenario file may leave out,
//! the paper's planner settings, and the planner's fixed tunables that the
//! file does not expose. The optional fields of [`crate::Planner`] and
//! [`crate::Aircraft`] take their defaults from here (serde's `default`), and
//! the scenario file's JSON Schema ([`crate::Scenario::file_schema`]) states
//! them from the same functions.

/// Default bound on the flight path angle |θ| [deg] (`aircraft.theta_max_deg`).
pub const THETA_MAX_DEG: f64 = 10.0;
/// Default planning horizon [h] (`planner.horizon_h`).
pub const HORIZON_H: f64 = 10.0;
/// Default energy margin above the reserve [Wh] (`planner.energy_margin_wh`).
pub const ENERGY_MARGIN_WH: f64 = 0.2;
/// Default SuitableInput tolerance [m] (`planner.suitable_tolerance_m`): well
/// under the ±31 m a pitch-rate step moves the end of a two-minute edge.
pub const SUITABLE_TOLERANCE_M: f64 = 10.0;
/// Default Reachable position tolerance [m] (`planner.connect_position_tolerance_m`).
pub const CONNECT_POSITION_TOLERANCE_M: f64 = 100.0;
/// Default Reachable heading tolerance [deg] (`planner.connect_heading_tolerance_deg`).
pub const CONNECT_HEADING_TOLERANCE_DEG: f64 = 3.0;
/// Default near-radius factor γ [m] (`planner.near_gamma_m`).
pub const NEAR_GAMMA_M: f64 = 3000.0;
/// Default near-radius cap r_max [m] (`planner.near_radius_max_m`).
pub const NEAR_RADIUS_MAX_M: f64 = 800.0;
/// Default largest subtree one rewire may re-propagate (`planner.rewire_subtree_limit`).
pub const REWIRE_SUBTREE_LIMIT: u64 = 256;

/// Default margin of the mission's region around the depot's and the sites'
/// bounding box [m] (`terrain.region_margin_m`): docs/MODEL.md gives the
/// measurement it rests on.
pub const REGION_MARGIN_M: f64 = 3000.0;

/// The paper's edge duration δ [s] (two minutes).
pub const PAPER_DELTA_S: f64 = 120.0;
/// The paper's samples per tree K.
pub const PAPER_K: u64 = 5000;
/// The goal bias of the built-in scenario (probability of a sample inside the leg's goal).
pub const PAPER_GOAL_BIAS: f64 = 0.15;

/// Controls SuitableInput flies per sample (the best by distance, then compared by energy).
pub const SUITABLE_CANDIDATES: usize = 3;
/// Reachable: tolerance on the flight path angle θ [deg].
pub const CONNECT_THETA_TOLERANCE_DEG: f64 = 0.01;
/// Least energy gain [Wh] for which Algorithm 2 rewires.
pub const MIN_IMPROVEMENT_WH: f64 = 1e-6;
/// Algorithm 3: position tolerance of a shortcut's end [m].
pub const SHORTEN_POSITION_TOLERANCE_M: f64 = 800.0;
/// Algorithm 3: heading tolerance of a shortcut's end [deg].
pub const SHORTEN_HEADING_TOLERANCE_DEG: f64 = 20.0;

pub(crate) fn theta_max_deg() -> f64 {
    THETA_MAX_DEG
}
pub(crate) fn horizon_h() -> f64 {
    HORIZON_H
}
pub(crate) fn energy_margin_wh() -> f64 {
    ENERGY_MARGIN_WH
}
pub(crate) fn suitable_tolerance_m() -> f64 {
    SUITABLE_TOLERANCE_M
}
pub(crate) fn connect_position_tolerance_m() -> f64 {
    CONNECT_POSITION_TOLERANCE_M
}
pub(crate) fn connect_heading_tolerance_deg() -> f64 {
    CONNECT_HEADING_TOLERANCE_DEG
}
pub(crate) fn near_gamma_m() -> f64 {
    NEAR_GAMMA_M
}
pub(crate) fn near_radius_max_m() -> f64 {
    NEAR_RADIUS_MAX_M
}
pub(crate) fn rewire_subtree_limit() -> u64 {
    REWIRE_SUBTREE_LIMIT
}
