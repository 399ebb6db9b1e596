//! The DEM target's first half (`scripts/bench_targets.py`): load a scenario's terrain and build
//! the shadow structures for the first HOURS of its mission (one
//! lowest-lit-altitude map per 3-minute slice, on this one thread), printing
//! the time of each phase as one line of `key=value` pairs for
//! `scripts/bench_targets.py`.
//!
//! `cargo run --release -p solar-uav-setup --example dem_load_and_shadow -- SCENARIO [HOURS]`

use std::sync::Arc;
use std::time::Instant;

use solar_uav_model::sun::SunTrack;
use solar_uav_scenario::Scenario;
use solar_uav_setup::planning::SHADOW_SLICE_S;
use solar_uav_setup::world::build_world;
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
    // A fingerprint of the maps' answers (FNV-1a over the bits of L at a lattice of points
    // and every slice), to check that a faster build gives the same maps.
    let (x0, x1, y0, y1) = w.terrain.extent_m();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for i in 0..cache.slice_count() {
        let t = cache.slice_mid_time_s(i);
        for a in 0..97 {
            for b in 0..89 {
                let x = x0 + (x1 - x0) * (a as f64 + 0.37) / 97.0;
                let y = y0 + (y1 - y0) * (b as f64 + 0.61) / 89.0;
                let l = cache.lowest_lit_altitude_m(x, y, t);
                for byte in l.to_bits().to_le_bytes() {
                    h = (h ^ byte as u64).wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
    }
    println!(
        "nodes={}x{} load_s={load_s:.3} slices={} shadow_s={shadow_s:.3} total_s={:.3} shadow_mib={:.0} answers_fnv={h:016x}",
        w.terrain.ncols(),
        w.terrain.nrows(),
        cache.slice_count(),
        load_s + shadow_s,
        bytes as f64 / (1024.0 * 1024.0)
    );
}
