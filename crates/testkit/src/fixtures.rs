//! Small scenarios for tests, examples and benchmarks: quick to plan, built
//! from the built-in scenario's aircraft and place.

use solar_uav_scenario::{Peak, Point, Scenario, Site, SyntheticTerrain};

/// A 12 km × 12 km plateau at 6 km with one 1.2 km peak and two sites (A at
/// (3, 3) km, B at (9, 9) km, 6.7 km high), the depot at (6, 6, 7) km, clouds
/// off, ceiling 9 km, 4 h horizon; everything else as [`Scenario::paper`].
pub fn small_plateau() -> Scenario {
    let mut s = Scenario::paper();
    s.clouds.enabled = false;
    s.mission.ceiling_m = 9000.0;
    s.mission.depot = Point::xyz(6000.0, 6000.0, 7000.0);
    s.planner.horizon_h = 4.0;
    s.terrain.synthetic = Some(SyntheticTerrain {
        x_min_m: 0.0,
        y_min_m: 0.0,
        width_m: 12_000.0,
        depth_m: 12_000.0,
        cell_size_m: 100.0,
        base_height_m: 6000.0,
        noise_amplitude_m: 100.0,
        noise_wavelength_m: 2000.0,
        seed: 7,
        peaks: vec![Peak {
            x_m: 3000.0,
            y_m: 9000.0,
            height_m: 1200.0,
            radius_m: 900.0,
        }],
        ridges: vec![],
    });
    s.sites = [("A", 3000.0, 3000.0), ("B", 9000.0, 9000.0)]
        .iter()
        .map(|&(n, x, y)| Site {
            name: n.to_string(),
            x_m: x,
            y_m: y,
            z_m: Some(6700.0),
            geo: None,
        })
        .collect();
    s
}
