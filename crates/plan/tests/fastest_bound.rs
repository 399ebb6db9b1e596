//! The connected lower bound (`bound`): against brute force on small seeded
//! terrains (an exhaustive search of the touching points without obstacles,
//! a fine lattice search around a ridge that reaches the ceiling), and as a
//! property never above a planned tour's completion time.

mod fastest_common;

use proptest::prelude::*;
use solar_uav_plan::bound::{
    connected_lower_bound, straight_gap_lower_bound_s, BoundInput, ConnectedBound,
};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::Algorithm;
use solar_uav_world::height_field::HeightField;
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};
use solar_uav_world::synthetic::{Ridge, SyntheticRange};

const CEILING: f64 = 8000.0;
const D_S: f64 = 100.0;

fn cylinder(x: f64, y: f64, z: f64, r: f64) -> Neighbourhood {
    Neighbourhood {
        site_m: [x, y, z],
        shape: NeighbourhoodShape::Cylinder {
            radius_m: r,
            height_m: 500.0,
        },
    }
}

fn terrain(ridges: Vec<Ridge>, seed: u64) -> HeightField {
    SyntheticRange {
        x_min_m: 0.0,
        y_min_m: 0.0,
        width_m: 12_000.0,
        depth_m: 12_000.0,
        cell_size_m: 50.0,
        base_height_m: 6000.0,
        peaks: vec![],
        ridges,
        noise_amplitude_m: 40.0,
        noise_wavelength_m: 2000.0,
        seed,
    }
    .generate_height_field()
    .expect("terrain")
}

fn bound(start: [f64; 3], goals: &[Neighbourhood], t: &HeightField, eps: f64) -> ConnectedBound {
    connected_lower_bound(&BoundInput {
        start_m: start,
        goals,
        terrain: t,
        safety_distance_m: D_S,
        ceiling_m: CEILING,
        speed_m_s: 15.0,
        epsilon_m: eps,
        max_rounds: 64,
    })
}

fn uniform(seed: u64, i: u64) -> f64 {
    fastest_common::uniform(seed, i)
}

/// Exhaustive: the best touching point on each circle, 1500 angles each,
/// then the distance into the last disk.
fn brute_force_free(start: [f64; 2], goals: &[Neighbourhood]) -> f64 {
    let n = 1500;
    let circle = |g: &Neighbourhood| -> Vec<[f64; 2]> {
        let NeighbourhoodShape::Cylinder { radius_m, .. } = g.shape else {
            unreachable!()
        };
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                [
                    g.site_m[0] + radius_m * a.cos(),
                    g.site_m[1] + radius_m * a.sin(),
                ]
            })
            .collect()
    };
    let d = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let last = goals.last().unwrap();
    let NeighbourhoodShape::Cylinder {
        radius_m: r_last, ..
    } = last.shape
    else {
        unreachable!()
    };
    let into_last = |p: [f64; 2]| (d(p, [last.site_m[0], last.site_m[1]]) - r_last).max(0.0);
    match goals.len() {
        2 => circle(&goals[0])
            .into_iter()
            .map(|q| d(start, q) + into_last(q))
            .fold(f64::INFINITY, f64::min),
        3 => {
            let (c1, c2) = (circle(&goals[0]), circle(&goals[1]));
            let mut best = f64::INFINITY;
            for &q1 in &c1 {
                let a = d(start, q1);
                for &q2 in &c2 {
                    best = best.min(a + d(q1, q2) + into_last(q2));
                }
            }
            best
        }
        _ => unreachable!(),
    }
}

#[test]
fn without_obstacles_the_bound_is_the_exhaustive_optimum_less_its_stated_error() {
    let t = terrain(vec![], 1);
    for seed in 1..=6u64 {
        let u = |i| uniform(seed, i);
        let start = [6000.0, 6000.0, 7850.0];
        let mut goals = vec![cylinder(
            1000.0 + 10_000.0 * u(0),
            1000.0 + 10_000.0 * u(1),
            7300.0,
            1500.0,
        )];
        if seed % 2 == 0 {
            goals.push(cylinder(
                1000.0 + 10_000.0 * u(2),
                1000.0 + 10_000.0 * u(3),
                7400.0,
                1200.0,
            ));
        }
        goals.push(cylinder(6000.0, 6000.0, 7850.0, 1500.0));
        let b = bound(start, &goals, &t, 5.0);
        let bf = brute_force_free([start[0], start[1]], &goals);
        // The brute force's own error: 1500 angles on a 1.5 km circle, 3.2 m per touch.
        let slack = 2.0 * 3.2 * goals.len() as f64;
        assert!(
            b.horizontal_m <= bf + 1e-6,
            "seed {seed}: {} > {bf}",
            b.horizontal_m
        );
        assert!(
            b.horizontal_m >= bf - 2.0 * 5.0 * goals.len() as f64 - slack,
            "seed {seed}: {} far below {bf}",
            b.horizontal_m
        );
        assert!(b.avoids_all_blocked);
        assert!(b.time_s >= straight_gap_lower_bound_s(start, &goals, 15.0));
    }
}

/// A shortest path over a 16-connected lattice of `h` [m] whose nodes and
/// edges (sampled every 5 m) keep to columns with terrain at most
/// `CEILING − D_S`, from `start` through each disk in order: a real path of
/// the plane that avoids every certainly blocked column, so an upper bound on
/// the shortest one.
fn brute_force_lattice(t: &HeightField, start: [f64; 2], disks: &[([f64; 2], f64)], h: f64) -> f64 {
    let (x0, x1, y0, y1) = t.extent_m();
    let ni = ((x1 - x0) / h) as usize + 1;
    let nj = ((y1 - y0) / h) as usize + 1;
    let threshold = CEILING - D_S;
    let free_at = |x: f64, y: f64| t.height_at_m(x, y).is_some_and(|z| z <= threshold);
    let node = |i: usize, j: usize| [x0 + i as f64 * h, y0 + j as f64 * h];
    let free: Vec<bool> = (0..ni * nj)
        .map(|k| {
            let p = node(k % ni, k / ni);
            free_at(p[0], p[1])
        })
        .collect();
    let moves: [(i64, i64); 16] = [
        (1, 0),
        (-1, 0),
        (0, 1),
        (0, -1),
        (1, 1),
        (1, -1),
        (-1, 1),
        (-1, -1),
        (1, 2),
        (2, 1),
        (-1, 2),
        (-2, 1),
        (1, -2),
        (2, -1),
        (-1, -2),
        (-2, -1),
    ];
    let layers = disks.len() + 1;
    let n = ni * nj;
    let mut dist = vec![f64::INFINITY; n * layers];
    let mut heap = std::collections::BinaryHeap::new();
    // Start: the nearest lattice node, reached straight.
    let (si, sj) = (
        ((start[0] - x0) / h).round() as usize,
        ((start[1] - y0) / h).round() as usize,
    );
    let s0 = sj * ni + si;
    let d0 = (node(si, sj)[0] - start[0]).hypot(node(si, sj)[1] - start[1]);
    dist[s0] = d0;
    heap.push((std::cmp::Reverse(ordered(d0)), s0));
    let inside = |k: usize, l: usize| {
        let p = node(k % ni, k / ni);
        let (c, r) = disks[l];
        (p[0] - c[0]).hypot(p[1] - c[1]) <= r
    };
    while let Some((std::cmp::Reverse(bits), key)) = heap.pop() {
        let d = f64::from_bits(bits);
        if d > dist[key] {
            continue;
        }
        let (layer, k) = (key / n, key % n);
        if layer == disks.len() {
            return d;
        }
        if inside(k, layer) {
            let nk = (layer + 1) * n + k;
            if d < dist[nk] {
                dist[nk] = d;
                heap.push((std::cmp::Reverse(ordered(d)), nk));
            }
            continue;
        }
        let (i, j) = ((k % ni) as i64, (k / ni) as i64);
        for (di, dj) in moves {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= ni as i64 || b >= nj as i64 {
                continue;
            }
            let m = b as usize * ni + a as usize;
            if !free[m] {
                continue;
            }
            let (p, q) = (node(i as usize, j as usize), node(a as usize, b as usize));
            let len = (p[0] - q[0]).hypot(p[1] - q[1]);
            let steps = (len / 5.0).ceil() as usize;
            if !(1..steps).all(|s| {
                let f = s as f64 / steps as f64;
                free_at(p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1]))
            }) {
                continue;
            }
            let nk = layer * n + m;
            if d + len < dist[nk] {
                dist[nk] = d + len;
                heap.push((std::cmp::Reverse(ordered(d + len)), nk));
            }
        }
    }
    f64::INFINITY
}

/// f64 as a totally ordered integer key (non-negative values).
fn ordered(x: f64) -> u64 {
    x.to_bits()
}

#[test]
fn around_a_ridge_at_the_ceiling_the_bound_sees_the_detour_and_stays_below_the_lattice_path() {
    for seed in 1..=3u64 {
        let u = |i| uniform(seed, i);
        // A ridge (9 km crest) across the line from the start to the site, its
        // ends inside the terrain (the bound takes the outside of the terrain
        // as free, the lattice search keeps to the terrain).
        let ys = 4000.0 + 4000.0 * u(0);
        let ridge = Ridge {
            x0_m: 6000.0 + 600.0 * (u(1) - 0.5),
            y0_m: ys - 3000.0,
            x1_m: 6000.0 + 600.0 * (u(2) - 0.5),
            y1_m: ys + 3000.0,
            height_m: 3000.0,
            half_width_m: 250.0,
        };
        let t = terrain(vec![ridge], seed);
        let start = [3000.0, ys, 7850.0];
        let goals = vec![
            cylinder(9800.0, ys + 1000.0 * (u(3) - 0.5), 7300.0, 1000.0),
            cylinder(3000.0, ys, 7850.0, 1000.0),
        ];
        let b = bound(start, &goals, &t, 5.0);
        let free = bound(start, &goals, &terrain(vec![], seed), 5.0);
        let disks: Vec<([f64; 2], f64)> = goals
            .iter()
            .map(|g| ([g.site_m[0], g.site_m[1]], 1000.0))
            .collect();
        let lattice = brute_force_lattice(&t, [start[0], start[1]], &disks, 50.0);
        assert!(
            b.horizontal_m <= lattice,
            "seed {seed}: bound {} above a real path {lattice}",
            b.horizontal_m
        );
        assert!(
            b.horizontal_m >= 0.95 * lattice,
            "seed {seed}: bound {} far below the lattice path {lattice}",
            b.horizontal_m
        );
        assert!(
            b.horizontal_m > free.horizontal_m + 500.0,
            "seed {seed}: the ridge adds only {} m",
            b.horizontal_m - free.horizontal_m
        );
        assert!(b.obstacle_components >= 1);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 6,
        rng_seed: proptest::test_runner::RngSeed::Fixed(11),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// On random small scenarios (a plain with Gaussian peaks above the
    /// ceiling) the bound is never above the completion time of a tour that
    /// `fastest` or Algorithm 1 finds, and never below the straight-gap bound.
    #[test]
    fn never_above_a_tour(seed in 1u64..10_000, sites in 1usize..4, peaks in 0usize..6) {
        let sc = fastest_common::scenario(&fastest_common::Options {
            seed, sites, peaks, k: 300, e0_wh: 20.0, ..fastest_common::Options::default()
        });
        let b = sc.connected_bound();
        prop_assert!(b.time_s >= b.straight_gap_s);
        let p = sc.problem();
        let settings = FastestSettings { fallback_to_trees: false, ..FastestSettings::default() };
        let mut tours = 0;
        if let Outcome::Feasible(t) = plan_fastest_with(&p, &Termination::never(), &settings).outcome {
            prop_assert!(b.time_s <= t.completion_s(), "fastest {} < bound {}", t.completion_s(), b.time_s);
            tours += 1;
        }
        if let Outcome::Feasible(t) = p.run_trees(Algorithm::Rrt, &Termination::never()).0.outcome {
            prop_assert!(b.time_s <= t.completion_s(), "Algorithm 1 {} < bound {}", t.completion_s(), b.time_s);
            tours += 1;
        }
        prop_assert!(tours >= 1, "no tour to compare with");
    }
}
