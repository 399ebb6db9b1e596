//! Benchmarks of the planner's hot paths on the built-in scenario (seeded,
//! fixed inputs): `cargo bench -p solar-uav-setup --bench hot_paths`.
//! Numbers go to docs/PERFORMANCE.md with the machine and the date.

use solar_uav_plan::termination::Termination;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use solar_uav_model::kinematics::{propagate_exact, Control, State, UniformArcStepper};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::flight::{fly_tree_edge, EdgeStart, Environment, SunAlongEdges};
use solar_uav_plan::grid_index::GridIndex;
use solar_uav_plan::trees::{grow_tree, Algorithm, LegProblem, Vertex};
use solar_uav_scenario::Scenario;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;
use solar_uav_world::shadow::{is_lit_brute_force, LowestLitAltitudeMap};

fn hot_paths(c: &mut Criterion) {
    let s = Scenario::paper();
    let w = build_world(&s, "<built-in>").unwrap();
    let p = prepare(&s, &w, "<built-in>").unwrap();
    let start = State {
        x_m: 20_000.0,
        y_m: 15_000.0,
        z_m: 7_900.0,
        theta_rad: 0.0,
        psi_rad: 0.5,
    };
    let turn = Control {
        mu_rad_s: 1f64.to_radians() / 120.0,
        phi_rad: 2.5f64.to_radians(),
    };

    c.bench_function("propagate_exact one control over δ", |b| {
        b.iter(|| propagate_exact(black_box(&start), black_box(&turn), 15.0, 120.0))
    });
    // One edge in still air, then the same edge in a wind: what the drift costs per sub-step
    // (a uniform wind: three additions; a layered one: its interpolation in altitude as well).
    for (name, wind) in [
        (
            "fly_edge: one 120 s edge (energy, shadow, clearance at 1 s)",
            None,
        ),
        (
            "fly_edge: the same edge in a constant 8 m/s wind",
            Some(std::sync::Arc::new(solar_uav_world::ConstantWind {
                east_m_s: 8.0,
                north_m_s: 0.0,
            })
                as std::sync::Arc<dyn solar_uav_world::WindField>),
        ),
        (
            "fly_edge: the same edge in a two-layer wind",
            Some(std::sync::Arc::new(
                solar_uav_world::LayeredWind::new(vec![
                    solar_uav_world::WindLayer {
                        altitude_m: 6000.0,
                        east_m_s: 4.0,
                        north_m_s: 0.0,
                    },
                    solar_uav_world::WindLayer {
                        altitude_m: 9000.0,
                        east_m_s: 6.0,
                        north_m_s: 6.0,
                    },
                ])
                .unwrap(),
            )),
        ),
    ] {
        let mut model = p.model.clone();
        model.wind = wind;
        let from = EdgeStart {
            state: start,
            energy_wh: 10.0,
            t_s: 600.0,
        };
        c.bench_function(name, |b| {
            b.iter(|| {
                fly_tree_edge(
                    &model,
                    &p.env,
                    black_box(&from),
                    &turn,
                    120.0,
                    0.2,
                    None,
                    None,
                )
            })
        });
    }
    // CollisionFree alone, as fly_tree_edge does it: the arc stepped at 1 s by the phasor stepper,
    // the inflated clearance map asked at each of the 120 sub-step boundaries.
    c.bench_function(
        "collision check: one 120 s edge (120 clearance queries on its arc)",
        |b| {
            b.iter(|| {
                let mut arc = UniformArcStepper::new(black_box(&start), &turn, 15.0, 1.0);
                (0..120).all(|_| {
                    let q = arc.step().end_m;
                    p.env.is_clear(q[0], q[1], q[2])
                })
            })
        },
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let points: Vec<[f64; 3]> = (0..1024)
        .map(|_| {
            [
                rng.random_range(0.0..40_000.0),
                rng.random_range(0.0..30_000.0),
                rng.random_range(7_500.0..8_000.0),
            ]
        })
        .collect();
    let _ = p.env.is_lit(0.0, 0.0, 8000.0, 600.0); // build that slice's map first
    c.bench_function("line of sight: one query (map built)", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            let q = points[i];
            p.env.is_lit(q[0], q[1], q[2], 600.0)
        })
    });
    // The reference the map is tested against (crates/world/src/shadow.rs): a ray march at a
    // quarter cell toward the sun, on the same 1024 points and the same slice's sun direction.
    let (az_slice, el_slice) = p.model.sun.azimuth_elevation_rad_at(
        p.env
            .shadow
            .slice_mid_time_s(p.env.shadow.slice_index(600.0)),
    );
    c.bench_function("line of sight: brute-force ray march, one query", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            let q = points[i];
            is_lit_brute_force(&w.terrain, q[0], q[1], q[2], az_slice, el_slice, 0.0)
        })
    });
    // Points near the ground (0–1000 m above it), where shadows are: the ray march goes
    // further before it can stop.
    let low: Vec<[f64; 3]> = points
        .iter()
        .map(|q| {
            let g = w.terrain.height_at_m(q[0], q[1]).unwrap_or(6000.0);
            [q[0], q[1], g + (q[2] - 7500.0) * 2.0]
        })
        .collect();
    let _ = p.env.is_lit(low[0][0], low[0][1], low[0][2], 600.0);
    c.bench_function(
        "line of sight: one query near the ground (map built)",
        |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & 1023;
                let q = low[i];
                p.env.is_lit(q[0], q[1], q[2], 600.0)
            })
        },
    );
    c.bench_function(
        "line of sight: brute-force ray march, near the ground",
        |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & 1023;
                let q = low[i];
                is_lit_brute_force(&w.terrain, q[0], q[1], q[2], az_slice, el_slice, 0.0)
            })
        },
    );
    let agree_low = low
        .iter()
        .filter(|q| {
            p.env.is_lit(q[0], q[1], q[2], 600.0)
                == is_lit_brute_force(&w.terrain, q[0], q[1], q[2], az_slice, el_slice, 0.0)
        })
        .count();
    println!("line of sight near the ground: map and ray march agree on {agree_low} of 1024");
    let agree = points
        .iter()
        .filter(|q| {
            p.env.is_lit(q[0], q[1], q[2], 600.0)
                == is_lit_brute_force(&w.terrain, q[0], q[1], q[2], az_slice, el_slice, 0.0)
        })
        .count();
    println!("line of sight: map and ray march agree on {agree} of 1024 bench points");
    // The shadow test's own comparison (crates/world/src/shadow.rs,
    // agrees_with_brute_force_on_100k_random_points): the rough range, the test's day of sun
    // (elevation 5° → 80° → 5° over 12 h, 5-minute slices), half the points in the lowest 300 m.
    {
        use solar_uav_world::shadow::ShadowCache;
        use solar_uav_world::synthetic::SyntheticRange;
        use std::sync::Arc;
        let field = Arc::new(
            SyntheticRange::rough_shadow_test_range()
                .generate_height_field()
                .unwrap(),
        );
        let test_sun = |t_s: f64| {
            let f = (t_s / 43_200.0).clamp(0.0, 1.0);
            let elevation = (5.0 + 75.0 * (std::f64::consts::PI * f).sin()).to_radians();
            ((100.0 - 200.0 * f).to_radians(), elevation)
        };
        let cache = ShadowCache::new(field.clone(), Box::new(test_sun), 300.0, 43_200.0).unwrap();
        let top = field.max_height_m() + 100.0;
        let mut trng = rand_chacha::ChaCha8Rng::seed_from_u64(4242);
        let queries: Vec<[f64; 4]> = (0..4096)
            .map(|_| {
                let t = trng.random_range(0.0..43_200.0);
                let x = trng.random_range(0.0..=10_000.0);
                let y = trng.random_range(0.0..=8_000.0);
                let g = field.height_at_m(x, y).unwrap();
                let z = if trng.random_bool(0.5) {
                    trng.random_range(g..g + 300.0)
                } else {
                    trng.random_range(g..top)
                };
                [x, y, z, t]
            })
            .collect();
        for q in &queries {
            let _ = cache.is_lit(q[0], q[1], q[2], q[3]); // build every map first
        }
        let dirs: Vec<(f64, f64)> = queries
            .iter()
            .map(|q| {
                let m = cache.map_at_time(q[3]);
                (m.azimuth_rad(), m.elevation_rad())
            })
            .collect();
        let c50 = field.cell_size_m() / 4.0;
        let agree = queries
            .iter()
            .zip(&dirs)
            .filter(|(q, d)| {
                cache.is_lit(q[0], q[1], q[2], q[3])
                    == is_lit_brute_force(&field, q[0], q[1], q[2], d.0, d.1, c50)
            })
            .count();
        println!("line of sight, shadow test's points: map and ray march agree on {agree} of 4096");
        c.bench_function("line of sight: shadow test's points, map", |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & 4095;
                let q = queries[i];
                cache.is_lit(q[0], q[1], q[2], q[3])
            })
        });
        c.bench_function(
            "line of sight: shadow test's points, brute-force ray march",
            |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) & 4095;
                    let q = queries[i];
                    is_lit_brute_force(&field, q[0], q[1], q[2], dirs[i].0, dirs[i].1, c50)
                })
            },
        );
    }
    c.bench_function("clearance: one query", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            let q = points[i];
            p.env.is_clear(q[0], q[1], q[2])
        })
    });
    c.bench_function("shadow map: one time slice, 801 x 601", |b| {
        let (az, el) = p.model.sun.azimuth_elevation_rad_at(3600.0);
        b.iter(|| LowestLitAltitudeMap::build(w.terrain.clone(), black_box(az), el).unwrap())
    });
    let mut index = GridIndex::new(0.0, 40_000.0, 0.0, 30_000.0, 1000.0);
    for id in 0..10_000u32 {
        index.insert(
            id,
            [
                rng.random_range(0.0..40_000.0),
                rng.random_range(0.0..30_000.0),
                rng.random_range(7_500.0..8_000.0),
            ],
        );
    }
    c.bench_function("Nearest at |V| = 10^4", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            index.nearest(points[i], |_| true)
        })
    });
    c.bench_function("Near (r = 300 m) at |V| = 10^4", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 1023;
            index.within(points[i], 300.0)
        })
    });
    let mut group = c.benchmark_group("planning");
    group.sample_size(10);
    let mut settings = p.settings.clone();
    settings.k = 1000;
    let root = Vertex::root(&p.initial);
    let arcs = solar_uav_plan::trees::arcs_of_controls(&p.model, settings.delta_s);
    group.bench_function("one Algorithm 2 leg, K = 1000", |b| {
        b.iter(|| {
            // A new tree, with a new sun memo, each time.
            let sun = SunAlongEdges::default();
            let leg = LegProblem {
                model: &p.model,
                env: &p.env,
                goal: &p.goals[0],
                settings: &settings,
                leg: 0,
                sun: &sun,
                arcs: &arcs,
            };
            grow_tree(
                &leg,
                root,
                Algorithm::EnergyRrtStar,
                false,
                &Termination::never(),
            )
        })
    });
    group.bench_function("whole built-in plan (Algorithms 1+2+3, K = 5000)", |b| {
        let problem = p.problem();
        b.iter(|| problem.run_all(&Termination::never()))
    });
    group.bench_function("fastest on the built-in scenario", |b| {
        let problem = p.problem();
        let own = FastestSettings {
            fallback_to_trees: false,
            ..FastestSettings::default()
        };
        b.iter(|| plan_fastest_with(&problem, &Termination::never(), &own))
    });
    group.finish();
}

criterion_group!(benches, hot_paths);
criterion_main!(benches);
