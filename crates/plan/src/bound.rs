//! A lower bound on the completion time that sees the terrain.
//!
//! # Why it is a bound
//!
//! Take any tour that the independent check accepts, with completion time
//! T. Its position is continuous, it starts at p₀, it is inside N_1, …,
//! N_{n+1} at times t_1 ≤ … ≤ t_{n+1} = T, it never is closer than d_s to
//! the terrain, never above the ceiling, never outside the terrain, and it
//! moves at speed V (eq. (1)), so its horizontal speed `V cos θ` is at most V
//! and its vertical speed `V |sin θ|` too, with `√(ẋ² + ẏ² + ż²) = V`.
//!
//! * **The plane.** Its horizontal projection γ is a curve from p₀ that meets
//!   each goal's horizontal disk D_i in order. γ never enters a column where
//!   no altitude is allowed: a point (x, y) with terrain height
//!   `h(x, y) > ceiling − d_s` is such a column, since every z under the
//!   ceiling is either below the ground or at most `ceiling − h < d_s` above
//!   the surface point beneath it. The bilinear surface over a terrain cell
//!   is at least the least of its corners, so a raster cell whose terrain
//!   nodes all exceed `ceiling − d_s` is *certainly blocked*; only those are
//!   obstacles here (as open squares), and not those that meet a band of
//!   width ε around a disk's boundary or hold the start. Leaving any
//!   obstacle out, and taking the plane outside the terrain as free (no tour
//!   may leave the terrain, but the bound does not use that), only shortens
//!   the shortest path, so the bound stays a bound.
//! * **Discrete touching points.** Each circle ∂D_i carries samples no
//!   farther than ε from any of its points. With every disk enlarged by ε
//!   for touches that happen inside it, γ maps to a path through samples in
//!   order that is at most `2ε` longer per goal: where γ first enters D_i
//!   from outside it crosses ∂D_i at q, and the detour q → nearest sample →
//!   q lies in the band, free of obstacles; where γ is already inside D_i
//!   when it touches D_{i−1}, the sample standing for that touch lies within
//!   ε of it, so inside the enlarged disk, and touches D_i at no cost.
//! * **The shortest such path** through the samples, around the obstacles,
//!   is computed exactly by [`crate::fastest::connected`] (touching points
//!   jointly over all legs, bends only at obstacle corners, the obstacles a
//!   subset of the certainly blocked cells, which can only shorten it). So
//!   `L_h = L_discrete − 2 ε (n+1)` is at most the length of γ.
//! * **Altitude.** The altitude must pass through each goal's band in order
//!   (for a cylinder `[z_s, z_s + h]` cut at the ceiling, for a sphere its
//!   vertical extent), so its total variation is at least `L_v`, the least
//!   total variation of a sequence from z₀ through the bands (a greedy
//!   walk to the nearest end is exact).
//! * **Speed.** By Minkowski's inequality the path length
//!   `∫ √(|ṗ_xy|² + ż²) dt ≥ √(L_h² + L_v²)`, and it equals V T. So
//!   `T ≥ √(L_h² + L_v²) / V`.
//!
//! The straight-gap bound (the least 3-D distance from the start to N_1 plus
//! the least distances between consecutive neighbourhoods, over V) is also a
//! bound; the larger of the two is returned, so the result is never below
//! it. Nothing is added for the turn-rate limit: the bound leaves it out.

use solar_uav_world::height_field::HeightField;
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};

use crate::fastest::connected::{shortest_connected_path, Layer};
use crate::fastest::geom::{dist, P2};
use crate::fastest::raster::{DenseCells, Grid, Obstacles};

/// What the bound needs.
#[derive(Debug, Clone, Copy)]
pub struct BoundInput<'a> {
    /// The start p₀ [m].
    pub start_m: [f64; 3],
    /// The neighbourhoods in visiting order, the depot's last.
    pub goals: &'a [Neighbourhood],
    /// The terrain.
    pub terrain: &'a HeightField,
    /// d_s [m].
    pub safety_distance_m: f64,
    /// Top of the flight space [m] (`f64::INFINITY` for none).
    pub ceiling_m: f64,
    /// The largest ground speed [m/s]: V, plus the wind's bound in a wind.
    pub speed_m_s: f64,
    /// ε, the largest distance from a point of a disk's boundary to its
    /// nearest sample [m]; > 0, default 10.
    pub epsilon_m: f64,
    /// Most rounds of constraint generation (each adds the obstacles the
    /// path crosses; fewer rounds only weaken the bound); default 64.
    pub max_rounds: usize,
}

/// The bound and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectedBound {
    /// The bound on the completion time [s].
    pub time_s: f64,
    /// L_h: the horizontal length bound [m].
    pub horizontal_m: f64,
    /// L_v: the vertical travel bound [m].
    pub vertical_m: f64,
    /// The straight-gap bound [s].
    pub straight_gap_s: f64,
    /// The discrete path (start, bends, touching points) [m].
    pub path: Vec<P2>,
    /// True when the discrete path avoids every certainly blocked cell.
    pub avoids_all_blocked: bool,
    /// Obstacle components taken.
    pub obstacle_components: usize,
}

/// The connected lower bound on the completion time [s] (see the module
/// documentation), with ε = 10 m.
pub fn connected_lower_bound_s(
    start_m: [f64; 3],
    goals: &[Neighbourhood],
    terrain: &HeightField,
    safety_distance_m: f64,
    ceiling_m: f64,
    speed_m_s: f64,
) -> f64 {
    connected_lower_bound(&BoundInput {
        start_m,
        goals,
        terrain,
        safety_distance_m,
        ceiling_m,
        speed_m_s,
        epsilon_m: 10.0,
        max_rounds: 64,
    })
    .time_s
}

/// Horizontal disk of a neighbourhood: centre [m] and radius [m].
fn disk(n: &Neighbourhood) -> (P2, f64) {
    let r = match n.shape {
        NeighbourhoodShape::Cylinder { radius_m, .. } => radius_m,
        NeighbourhoodShape::Sphere { radius_m } => radius_m,
    };
    ([n.site_m[0], n.site_m[1]], r.max(0.0))
}

/// Vertical extent of a neighbourhood [m].
fn band(n: &Neighbourhood) -> (f64, f64) {
    match n.shape {
        NeighbourhoodShape::Cylinder { height_m, .. } => (n.site_m[2], n.site_m[2] + height_m),
        NeighbourhoodShape::Sphere { radius_m } => (n.site_m[2] - radius_m, n.site_m[2] + radius_m),
    }
}

/// The straight-gap bound [s]: the least distance from the start to N_1 plus
/// the least distances between consecutive neighbourhoods, over V.
pub fn straight_gap_lower_bound_s(
    start_m: [f64; 3],
    goals: &[Neighbourhood],
    speed_m_s: f64,
) -> f64 {
    let Some(first) = goals.first() else {
        return 0.0;
    };
    let mut d = first.distance_to_point_m(start_m[0], start_m[1], start_m[2]);
    for w in goals.windows(2) {
        d += w[0].least_distance_to_m(&w[1]);
    }
    d / speed_m_s
}

/// L_v: the least total variation [m] of an altitude that starts at `z0_m`
/// and then lies in each band in order (bands cut at the ceiling).
pub fn least_vertical_travel_m(z0_m: f64, goals: &[Neighbourhood], ceiling_m: f64) -> f64 {
    let (mut a, mut b) = (z0_m, z0_m);
    let mut total = 0.0;
    for g in goals {
        let (lo, hi0) = band(g);
        let hi = hi0.min(ceiling_m).max(lo);
        if b < lo {
            total += lo - b;
            (a, b) = (lo, lo);
        } else if a > hi {
            total += a - hi;
            (a, b) = (hi, hi);
        } else {
            (a, b) = (a.max(lo), b.min(hi));
        }
    }
    total
}

/// Does the closed rectangle meet the annulus `r − ε ≤ |p − c| ≤ r + ε`?
fn meets_annulus((x0, x1, y0, y1): (f64, f64, f64, f64), c: P2, r: f64, eps: f64) -> bool {
    let dx = (x0 - c[0]).max(0.0).max(c[0] - x1);
    let dy = (y0 - c[1]).max(0.0).max(c[1] - y1);
    let near = dx.hypot(dy);
    let fx = (x0 - c[0]).abs().max((x1 - c[0]).abs());
    let fy = (y0 - c[1]).abs().max((y1 - c[1]).abs());
    let far = fx.hypot(fy);
    near <= r + eps && far >= r - eps
}

/// Certainly blocked cells: all terrain nodes of the cell above `ceiling − d_s`,
/// except the cells that meet the band of width `eps` around a disk's
/// boundary and the cell holding the start.
fn certainly_blocked(input: &BoundInput<'_>, eps: f64) -> DenseCells {
    let t = input.terrain;
    let (nc, nr) = (t.ncols(), t.nrows());
    let k = (nc.max(nr) as f64 / 1000.0).ceil().max(1.0) as usize;
    let c = t.cell_size_m() * k as f64;
    let ni = (nc - 1).div_ceil(k).max(1);
    let nj = (nr - 1).div_ceil(k).max(1);
    let grid = Grid {
        x0_m: t.x0_m(),
        y0_m: t.y0_m(),
        cell_m: c,
        ni,
        nj,
    };
    let threshold = input.ceiling_m - input.safety_distance_m;
    let mut cells = vec![false; ni * nj];
    if threshold.is_finite() {
        let start: P2 = [input.start_m[0], input.start_m[1]];
        let disks: Vec<(P2, f64)> = input.goals.iter().map(disk).collect();
        for j in 0..nj {
            for i in 0..ni {
                let (c0, c1) = (i * k, ((i + 1) * k).min(nc - 1));
                let (r0, r1) = (j * k, ((j + 1) * k).min(nr - 1));
                let mut low = f64::INFINITY;
                for r in r0..=r1 {
                    for col in c0..=c1 {
                        low = low.min(t.node_height_m(col, r));
                    }
                }
                if low.is_nan() || low <= threshold {
                    continue;
                }
                let (x0, y0) = (grid.x0_m + i as f64 * c, grid.y0_m + j as f64 * c);
                let (x1, y1) = (x0 + c, y0 + c);
                let holds_start =
                    start[0] >= x0 && start[0] <= x1 && start[1] >= y0 && start[1] <= y1;
                let in_band = disks
                    .iter()
                    .any(|&(centre, r)| meets_annulus((x0, x1, y0, y1), centre, r, eps));
                cells[j * ni + i] = !holds_start && !in_band;
            }
        }
    }
    DenseCells { grid, cells }
}

/// The bound and its parts (see the module documentation).
pub fn connected_lower_bound(input: &BoundInput<'_>) -> ConnectedBound {
    let v = input.speed_m_s;
    let straight = straight_gap_lower_bound_s(input.start_m, input.goals, v);
    let vertical = least_vertical_travel_m(input.start_m[2], input.goals, input.ceiling_m);
    let fallback = |horizontal_m: f64| ConnectedBound {
        time_s: straight.max(horizontal_m.hypot(vertical) / v),
        horizontal_m,
        vertical_m: vertical,
        straight_gap_s: straight,
        path: Vec::new(),
        avoids_all_blocked: false,
        obstacle_components: 0,
    };
    if input.goals.is_empty() || v.is_nan() || v <= 0.0 || !v.is_finite() {
        return fallback(0.0);
    }
    let eps_target = if input.epsilon_m > 0.0 && input.epsilon_m.is_finite() {
        input.epsilon_m
    } else {
        10.0
    };
    // Samples on each circle, n of them, no boundary point farther than ε_i = 2r sin(π/2n).
    let mut eps: f64 = 0.0;
    let mut samples: Vec<Vec<P2>> = Vec::new();
    for g in input.goals {
        let (c, r) = disk(g);
        let n = ((std::f64::consts::PI * r / eps_target).ceil() as usize).clamp(4, 100_000);
        eps = eps.max(2.0 * r * (std::f64::consts::PI / (2.0 * n as f64)).sin());
        samples.push(
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    [c[0] + r * a.cos(), c[1] + r * a.sin()]
                })
                .collect(),
        );
    }
    let oracle = certainly_blocked(input, eps * (1.0 + 1e-9) + 1e-6);
    let mut obstacles = vec![Obstacles::new(Box::new(oracle))];
    let start: P2 = [input.start_m[0], input.start_m[1]];
    let layers: Vec<Layer<'_>> = input
        .goals
        .iter()
        .zip(samples)
        .map(|(g, s)| {
            let (c, r) = disk(g);
            let enlarged = r + eps;
            Layer {
                samples: s,
                inside: Box::new(move |p: P2| dist(p, c) <= enlarged),
                obstacles: 0,
            }
        })
        .collect();
    let Some(path) = shortest_connected_path(
        start,
        &layers,
        &mut obstacles,
        input.max_rounds.max(1),
        &|| false,
    ) else {
        return fallback(0.0);
    };
    let n = input.goals.len() as f64;
    let horizontal = (path.length_m * (1.0 - 1e-12) - 2.0 * eps * n).max(0.0);
    ConnectedBound {
        time_s: straight.max(horizontal.hypot(vertical) / v),
        horizontal_m: horizontal,
        vertical_m: vertical,
        straight_gap_s: straight,
        path: path.points,
        avoids_all_blocked: path.complete,
        obstacle_components: obstacles[0].comps.len(),
    }
}
