//! The fixed tunables of the canonical dynamics and the planner's world
//! that every part of setup shares (the sub-step, the shadow slices, the sun
//! table, the clearance map's spacing), declared once here so that the
//! modules that size the world (`budget`, `region`) and the one that builds
//! the planning problem (`planning`, which re-exports them) need not import
//! each other.

/// Longest sub-step of the canonical dynamics [s].
pub const SUBSTEP_S: f64 = 1.0;

/// Length of a shadow-map time slice [s]: the sun moves about 0.25° per
/// minute, so within a 180 s slice (its maps for the sun at the slice's
/// middle) the sun is off by at most ~0.4°.
pub const SHADOW_SLICE_S: f64 = 180.0;

/// Step of the sun table [s].
pub const SUN_TABLE_STEP_S: f64 = 60.0;

/// Spacing the planner's clearance map aims at [m]. The map's conservative
/// interpolation margin grows with the square of its spacing on steep
/// terrain; on the built-in range, 12.5 m instead of the default 25 m cuts
/// the median overshoot within 1 km of the ridges from 62 m to 18 m
/// (`cargo run --release -p solar-uav-setup --example clearance_margins [4]`).
pub const PLANNER_CLEARANCE_SPACING_M: f64 = 12.5;

/// Largest planner clearance map [nodes] before falling back to the default spacing.
pub const PLANNER_CLEARANCE_MAX_NODES: u64 = 20_000_000;
