//! Issue 6's DEM target, first half: load a scenario's terrain and build
//! the shadow structures for the first HOURS of its mission (one
//! lowest-lit-altitude map per 3-minute slice, on this one thread), printing
//! the time of each phase as one line of `key=value` pairs for
//! `scripts/bench_targets.py`.
//!
//! `cargo run --release -p solar-uav-mission --example dem_load_and_shadow -- SCENARIO [HOURS]`

use std::sync::Arc;
use std::time::Instant;

use solar_uav_mission::planning::SHADOW_SLICE_S;
use solar_uav_mission::world::build_world;
use solar_uav_mission::Scenario;
use solar_uav_model::sun::SunTrack;
use solar_uav_world::shadow::ShadowCache;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .expect("usage: dem_load_and_shadow SCENARIO [HOURS]");
    let hours: f64 = args
        .get(2)
        .map(|h| h.parse().expect("hours"))
        .unwrap_or(3.0);
    let t0 = Instant::now();
    let text = std::fs::read_to_string(path).expect("scenario file");
    let s = Scenario::from_toml_str_validated(&text, path).expect("valid scenario");
    let w = build_world(&s, path).expect("terrain");
    let load_s = t0.elapsed().as_secs_f64();
    let start = s.start_time().expect("start time").fixed_offset();
    let horizon_s = hours * 3600.0;
    let sun = SunTrack::compute(
        s.place.latitude_deg,
        s.place.longitude_deg,
        &start,
        horizon_s + SHADOW_SLICE_S,
        60.0,
    )
    .expect("sun");
    let t1 = Instant::now();
    let cache = ShadowCache::new(
        Arc::clone(&w.terrain),
        Box::new(move |t| sun.azimuth_elevation_rad_at(t)),
        SHADOW_SLICE_S,
        horizon_s,
    )
    .expect("cache");
    let mut bytes = 0usize;
    for i in 0..cache.slice_count() {
        bytes += cache.map_for_slice(i).memory_bytes();
    }
    let shadow_s = t1.elapsed().as_secs_f64();
    println!(
        "nodes={}x{} load_s={load_s:.3} slices={} shadow_s={shadow_s:.3} total_s={:.3} shadow_mib={:.0}",
        w.terrain.ncols(),
        w.terrain.nrows(),
        cache.slice_count(),
        load_s + shadow_s,
        bytes as f64 / (1024.0 * 1024.0)
    );
}
