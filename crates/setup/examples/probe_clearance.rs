//! Development aid: the clearance map against the brute-force distance at one point.
//! `cargo run --release -p solar-uav-setup --example probe_clearance X Y Z`
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let s = solar_uav_scenario::Scenario::paper();
    let w = solar_uav_setup::world::build_world(&s, "<built-in>").unwrap();
    let m = solar_uav_world::clearance::ClearanceMap::build(&w.terrain, 107.5).unwrap();
    println!(
        "map 107.5: H = {:?}, clear {} margin {}",
        m.minimum_safe_altitude_m(a[0], a[1]),
        m.is_clear(a[0], a[1], a[2]),
        m.discretisation_margin_m()
    );
    for step in [2.0, 1.0, 0.5, 0.25] {
        println!(
            "brute step {step}: {}",
            solar_uav_world::clearance::distance_to_surface_brute_force_m(
                &w.terrain, a[0], a[1], a[2], 130.0, step
            )
        );
    }
    println!(
        "exact H brute (0.25): {:?}",
        solar_uav_world::clearance::minimum_safe_altitude_brute_force_m(
            &w.terrain, a[0], a[1], 107.5, 0.25
        )
    );
}
