//! Regression: the built-in range is designed so that the tours, which cruise
//! at the cloud top, meet terrain shadow in the afternoon (docs/MODEL.md, "The
//! built-in scenario": the paper's tours spend 6.6–12.9 % of their time in
//! shadow). This guards that design against an accidental change of the
//! terrain: the share of the 7950 m plane (where it is at least d_s above the
//! ground) that the terrain shades, at the start and two and three hours later.

use std::sync::Arc;

use solar_uav_model::sun::SunTrack;
use solar_uav_scenario::Scenario;
use solar_uav_setup::planning::{SHADOW_SLICE_S, SUN_TABLE_STEP_S};
use solar_uav_setup::world::build_world;
use solar_uav_world::shadow::ShadowCache;

#[test]
fn built_in_range_shades_the_cloud_top_in_the_afternoon_only() {
    let s = Scenario::paper();
    let w = build_world(&s, "<built-in>").unwrap();
    let start = s.start_time().unwrap();
    let sun = Arc::new(
        SunTrack::compute(
            s.place.latitude_deg,
            s.place.longitude_deg,
            &start,
            4.0 * 3600.0,
            SUN_TABLE_STEP_S,
        )
        .unwrap(),
    );
    let sun_for_cache = Arc::clone(&sun);
    let cache = ShadowCache::new(
        Arc::clone(&w.terrain),
        Box::new(move |t| sun_for_cache.azimuth_elevation_rad_at(t)),
        SHADOW_SLICE_S,
        4.0 * 3600.0,
    )
    .unwrap();
    let z = 7950.0;
    let share_in_shadow = |t_s: f64| {
        let (mut clear, mut dark) = (0u32, 0u32);
        for i in 0..200 {
            for j in 0..150 {
                let (x, y) = (100.0 + 200.0 * i as f64, 100.0 + 200.0 * j as f64);
                let ground = w.terrain.height_at_m(x, y).unwrap();
                if z - ground < s.mission.safety_distance_m {
                    continue;
                }
                clear += 1;
                dark += u32::from(!cache.is_lit(x, y, z, t_s));
            }
        }
        f64::from(dark) / f64::from(clear)
    };
    // This test measured 0.35 % at 13:00, 4.81 % at 15:00 and 10.66 % at 16:00 (sun 79°, 61°,
    // 49° high); on the previous built-in range (ridges of 8.7 km, no towers) 0 %, 0.61 % and
    // 1.40 %, which fails it.
    let (at_start, at_two_hours, at_three_hours) = (
        share_in_shadow(0.0),
        share_in_shadow(2.0 * 3600.0),
        share_in_shadow(3.0 * 3600.0),
    );
    assert!(at_start < 0.01, "13:00: {at_start}");
    assert!(at_two_hours > 0.03, "15:00: {at_two_hours}");
    assert!(at_three_hours > 0.06, "16:00: {at_three_hours}");
    assert!(
        at_three_hours > at_two_hours,
        "{at_two_hours} then {at_three_hours}"
    );
}
