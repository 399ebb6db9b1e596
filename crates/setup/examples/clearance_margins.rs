//! Measures, on the built-in terrain, how much higher the planner's clearance
//! map demands the UAV fly than the exact Euclidean clearance does (the map is
//! conservative; this is its price), at seeded random points.
//!
//! `cargo run --release -p solar-uav-setup --example clearance_margins [SUBDIVISION]`

use rand::{Rng, SeedableRng};
use solar_uav_world::clearance::{minimum_safe_altitude_brute_force_m, ClearanceMap};

fn main() {
    let k: Option<usize> = std::env::args().nth(1).map(|a| a.parse().unwrap());
    let s = solar_uav_scenario::Scenario::paper();
    let w = solar_uav_setup::world::build_world(&s, "<built-in>").unwrap();
    let d = 107.5;
    let t0 = std::time::Instant::now();
    let map = match k {
        Some(k) => ClearanceMap::build_with_subdivision(&w.terrain, d, k).unwrap(),
        None => ClearanceMap::build(&w.terrain, d).unwrap(),
    };
    println!(
        "map spacing {} m (subdivision {}), built in {:.2} s",
        map.map_cell_size_m(),
        map.subdivision(),
        t0.elapsed().as_secs_f64()
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let (mut all, mut steep) = (Vec::new(), Vec::new());
    let (x0, x1, y0, y1) = w.terrain.extent_m();
    while all.len() < 3000 {
        let (x, y) = (
            rng.random_range(x0 + 200.0..x1 - 200.0),
            rng.random_range(y0 + 200.0..y1 - 200.0),
        );
        // Half of the points within 1 km of the ridges, where the slopes are steep.
        if all.len() % 2 == 0 && ((x - 12_500.0).abs() > 1000.0 && (x - 27_500.0).abs() > 1000.0) {
            continue;
        }
        let exact = minimum_safe_altitude_brute_force_m(&w.terrain, x, y, d, 0.5).unwrap();
        let over = map.minimum_safe_altitude_m(x, y).unwrap() - exact;
        assert!(
            over > -0.5,
            "map below the sampled H by {over} m at ({x}, {y})"
        );
        all.push(over);
        if (x - 12_500.0).abs() < 1000.0 || (x - 27_500.0).abs() < 1000.0 {
            steep.push(over);
        }
    }
    for (name, v) in [
        ("all points", &mut all),
        ("within 1 km of a ridge", &mut steep),
    ] {
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p) as usize];
        println!(
            "{name} ({}): overshoot median {:.1} m, p90 {:.1} m, p99 {:.1} m, max {:.1} m",
            v.len(),
            q(0.5),
            q(0.9),
            q(0.99),
            q(1.0)
        );
    }
}
