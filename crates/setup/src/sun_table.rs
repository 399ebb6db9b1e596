//! The sun table of a mission (the planner's and the region's), from the
//! scenario's place and start.

use chrono::{DateTime, FixedOffset};
use solar_uav_model::sun::SunTrack;
use solar_uav_scenario::{Scenario, ScenarioError};

use crate::tunables::SUN_TABLE_STEP_S;

/// The sun table from the start to the horizon plus an hour.
pub(crate) fn sun_track(
    s: &Scenario,
    start: &DateTime<FixedOffset>,
    horizon_s: f64,
    file: &str,
) -> Result<SunTrack, ScenarioError> {
    SunTrack::compute(
        s.place.latitude_deg,
        s.place.longitude_deg,
        start,
        horizon_s + 3600.0,
        SUN_TABLE_STEP_S,
    )
    .map_err(|e| {
        ScenarioError::value(
            file,
            "place",
            format!("({}, {})", s.place.latitude_deg, s.place.longitude_deg),
            e,
        )
    })
}
