//! The limits a scenario must respect beyond "finite and positive", and the
//! check of the sun model's time range. `docs/RELIABILITY.md` lists every
//! refusal and its message.

use crate::error::ScenarioError;
use crate::scenario::Scenario;

/// Largest |x| or |y| of any horizontal coordinate of the local frame [m]
/// (10 000 km: beyond it a flat local frame is meaningless and sums overflow
/// no float, but nothing useful is left).
pub const MAX_COORDINATE_M: f64 = 1e7;
/// Largest |z| of any altitude or height [m] (100 km, the edge of space).
pub const MAX_ALTITUDE_M: f64 = 1e5;
/// Smallest size of a neighbourhood, peak or ridge [m].
pub const MIN_LENGTH_M: f64 = 0.01;
/// Slowest airspeed accepted [m/s] (the turn rate g tan φ / V grows without bound as V → 0).
pub const MIN_SPEED_M_S: f64 = 1.0;
/// Fastest airspeed accepted [m/s].
pub const MAX_SPEED_M_S: f64 = 100.0;
/// Largest safety distance d_s accepted [m]: the clearance map's work grows
/// with (d_s / spacing)², and the depot's brute-force check with d_s².
pub const MAX_SAFETY_DISTANCE_M: f64 = 1000.0;

/// The sun model (NREL SPA with the ΔT estimate) must cover the whole
/// mission: from the start to the planning horizon plus the hour the sun
/// table adds.
pub fn check_sun_range(s: &Scenario, file: &str) -> Result<(), ScenarioError> {
    let start = s.start_time().map_err(|e| e.in_file(file))?;
    let end_s = (s.planner.horizon_h.clamp(0.0, 48.0) + 1.0) * 3600.0;
    let end = start + chrono::Duration::seconds(end_s as i64);
    for t in [start, end] {
        if let Err(e) = solar_uav_model::sun::sun_position(
            s.place.latitude_deg.clamp(-90.0, 90.0),
            s.place.longitude_deg.clamp(-180.0, 180.0),
            0.0,
            &t,
        ) {
            return Err(ScenarioError::value(
                file,
                "time.start_local",
                format!("{:?}", s.time.start_local),
                format!(
                    "a start whose mission, to planner.horizon_h + 1 h, lies where the sun model is defined (years -500 to 3000; here: {})",
                    e.0
                ),
            ));
        }
    }
    Ok(())
}

/// Largest K accepted (samples per tree).
pub const MAX_SAMPLES_PER_TREE: u64 = 10_000_000;
/// Largest number of sites accepted.
pub const MAX_SITES: usize = 1000;
/// Largest synthetic grid accepted [nodes].
pub const MAX_GRID_NODES: u64 = 50_000_000;
/// How far a given `x_m`/`y_m`/`z_m` may differ from the value its
/// geographic position gives [m] (both may be present, e.g. in summary.json).
pub const GEO_AGREEMENT_TOLERANCE_M: f64 = 0.01;
