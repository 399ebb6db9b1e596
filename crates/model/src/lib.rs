#![warn(missing_docs)]
//! Layer 1 of solar-uav: the physics of a solar-powered fixed-wing UAV, as
//! small pure functions, one per equation of the paper
//! ("Path Planning for a Solar-Powered UAV Inspecting Mountain Sites for Safety
//! and Rescue", `../shared/seed/000_5d643313291b1702.txt`).
//!
//! | module | equations |
//! |---|---|
//! | [`kinematics`] | (1) point-mass kinematics with flight-path-angle rate and bank |
//! | [`sun`] | sun position (NREL SPA), sunrise and sunset |
//! | [`harvest`] | (4) solar harvest: cloud factor, incidence from body attitude |
//! | [`power`] | (5)–(8) motor power |
//! | [`battery`] | (9) battery energy with the clamp at `E_max` |
//!
//! Conventions (ENU frame, angle signs, azimuth origin, rotation order) are
//! written once, in `docs/MODEL.md`; every function's doc repeats the units of
//! its arguments. SI units unless a name says otherwise (`_deg`, `_wh`).

pub mod battery;
pub mod harvest;
pub mod kinematics;
pub mod power;
pub mod sun;

/// Standard gravity g [m/s²] used in the turn rate of eq. (1).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// Seconds per hour [s/h], to convert joules to watt-hours.
pub const SECONDS_PER_HOUR: f64 = 3600.0;
