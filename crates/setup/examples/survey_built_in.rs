//! Measures what the built-in scenario's terrain implies: site heights, the
//! share of each site's neighbourhood in terrain shadow over the afternoon,
//! and the cloud factor at visiting altitudes. Used to design the synthetic
//! range (docs/MODEL.md, "The built-in scenario").
//!
//! `cargo run --release -p solar-uav-setup --example survey_built_in [SCENARIO]`
//! (default: the built-in scenario).

use solar_uav_model::harvest::cloud_attenuation_factor;
use solar_uav_plan::flight::Environment;
use solar_uav_scenario::Scenario;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;

fn main() {
    let (s, file) = match std::env::args().nth(1) {
        Some(path) => {
            let text = std::fs::read_to_string(&path).expect("readable scenario file");
            (
                Scenario::from_toml_str_validated(&text, &path).expect("valid scenario"),
                path,
            )
        }
        None => (Scenario::paper(), "<built-in>".to_string()),
    };
    let w = build_world(&s, &file).expect("world");
    let p = prepare(&s, &w, &file).expect("planning");
    println!(
        "planner's clearance map: {} m spacing for {} m",
        p.env.clearance.map_cell_size_m(),
        p.env.clearance.safety_distance_m()
    );
    let (x0, x1, y0, y1) = w.terrain.extent_m();
    println!(
        "terrain {x0}..{x1} × {y0}..{y1} m, heights {:.0}..{:.0} m",
        w.terrain.min_height_m(),
        w.terrain.max_height_m()
    );
    let d = s.mission.depot;
    println!(
        "depot ({}, {}, {}) ground {:.0} m",
        d.x_m,
        d.y_m,
        d.z_m,
        w.terrain.height_at_m(d.x_m, d.y_m).unwrap()
    );
    println!(
        "visiting order: {:?}",
        p.ordered_sites
            .iter()
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>()
    );
    let hours = [0.0, 1.0, 1.5, 2.0, 2.5, 3.0];
    for site in &p.ordered_sites {
        let [sx, sy, sz] = site.position_m;
        let mut line = format!(
            "{:<18} ground {:>5.0} m, c(z+300) = {:.3}; shadow in N_i (clear part):",
            site.name,
            sz,
            cloud_attenuation_factor(sz + 300.0, p.model.physics.clouds.as_ref())
        );
        for h in hours {
            let t = h * 3600.0;
            let (mut n, mut dark) = (0, 0);
            for i in 0..40 {
                for j in 0..40 {
                    for k in 0..5 {
                        let x = sx - 2000.0 + 100.0 * i as f64;
                        let y = sy - 2000.0 + 100.0 * j as f64;
                        let z = sz + 100.0 * (k as f64 + 1.0);
                        if (x - sx).hypot(y - sy) > 2000.0 || !p.env.is_clear(x, y, z) {
                            continue;
                        }
                        n += 1;
                        if !p.env.is_lit(x, y, z, t) {
                            dark += 1;
                        }
                    }
                }
            }
            line += &format!(" {h}h {:.1}%", 100.0 * dark as f64 / n.max(1) as f64);
        }
        println!("{line}");
    }
    // Share of the flight band 7.5–8.0 km (clear points) in shadow, over the whole range,
    // and of the cloud-top layer 7.9–8.0 km where the tours spend most of their time.
    for h in hours {
        let t = h * 3600.0;
        let (mut n, mut dark) = (0, 0);
        let (mut n_top, mut dark_top) = (0, 0);
        let mut x = x0;
        while x <= x1 {
            let mut y = y0;
            while y <= y1 {
                for z in [7500.0, 7750.0, 8000.0] {
                    if p.env.is_clear(x, y, z) {
                        n += 1;
                        if !p.env.is_lit(x, y, z, t) {
                            dark += 1;
                        }
                    }
                }
                if p.env.is_clear(x, y, 7950.0) {
                    n_top += 1;
                    if !p.env.is_lit(x, y, 7950.0, t) {
                        dark_top += 1;
                    }
                }
                y += 200.0;
            }
            x += 200.0;
        }
        let (az, el) = p.model.sun.azimuth_elevation_rad_at(t);
        println!(
            "t = +{h} h: sun az {:.1}°, el {:.1}°; shadow in the 7.5–8 km band: {:.2}%, at 7.95 km: {:.2}%",
            az.to_degrees(),
            el.to_degrees(),
            100.0 * dark as f64 / n.max(1) as f64,
            100.0 * dark_top as f64 / n_top.max(1) as f64
        );
    }
}
