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

/// The least time [s] in which a flight at airspeed `airspeed_m_s` in the
/// uniform wind `wind_enu_m_s` can go from some point of a set to some point
/// of another, given `gap(t)`: a lower bound on the distance between the
/// first set shifted by the wind's drift `w t` and the second.
///
/// Why: a flight of duration τ moves through the air by a vector of length
/// exactly V τ (eq. (1): its speed is V) and is carried by the drift `w τ`,
/// so its ground displacement Δ satisfies |Δ − w τ| ≤ V τ; with P in the
/// first set and P + Δ in the second, the first set shifted by `w τ` comes
/// within V τ of the second: `gap(τ) ≤ V τ`. Every `t` with
/// `gap(t) > V t` is therefore below τ. The bisection keeps such a `t` as its
/// lower end and returns it, so the result is below every possible τ whether
/// or not the gap is exact. For a point to a point (gap `|Δ − w t|`) the
/// least τ is `|Δ| / g`, `g = w·d + √(V² − |w × d|²)` the fastest ground
/// speed along the direction d of Δ, which the bisection reaches to within
/// 2⁻⁶⁰ of its bracket.
fn least_time_in_uniform_wind_s(
    gap: impl Fn(f64) -> f64,
    airspeed_m_s: f64,
    wind_enu_m_s: [f64; 3],
) -> f64 {
    let v = airspeed_m_s;
    let w = (wind_enu_m_s[0].powi(2) + wind_enu_m_s[1].powi(2) + wind_enu_m_s[2].powi(2)).sqrt();
    let d0 = gap(0.0);
    if d0.is_nan() || d0 <= 0.0 {
        return 0.0;
    }
    if w.is_nan() || w >= v || !v.is_finite() {
        // A wind as fast as the airspeed: only the speed bound V + |w| is left.
        return d0 / (v + w);
    }
    // At hi the drift has moved the first set by |w| hi, so the gap is at
    // most d0 + |w| hi = V hi: hi is reachable.
    let (mut lo, mut hi) = (0.0, d0 / (v - w));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > v * mid {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The straight-gap bound in a uniform wind [s]: over the legs (the start to
/// N_1, then each neighbourhood to the next) the sum of the least time of
/// each leg, found with the direction of the leg and the wind together
/// ([`least_time_in_uniform_wind_s`]) instead of the ground speed V + |w|
/// in every direction. It is a bound because the legs are flown one after
/// another: the tour is in N_i at t_i and in N_{i+1} at t_{i+1} ≥ t_i, and
/// each difference is at least its leg's least time. It is never below
/// [`straight_gap_lower_bound_s`] at V + |w| (for a wind slower than V, up to
/// the bisection's rounding), and equals it when the wind is calm.
pub fn straight_gap_lower_bound_in_uniform_wind_s(
    start_m: [f64; 3],
    goals: &[Neighbourhood],
    airspeed_m_s: f64,
    wind_enu_m_s: [f64; 3],
) -> f64 {
    let Some(first) = goals.first() else {
        return 0.0;
    };
    let w = wind_enu_m_s;
    let shifted = |p: [f64; 3], t: f64| [p[0] + w[0] * t, p[1] + w[1] * t, p[2] + w[2] * t];
    let mut total = least_time_in_uniform_wind_s(
        |t| {
            let p = shifted(start_m, t);
            first.distance_to_point_m(p[0], p[1], p[2])
        },
        airspeed_m_s,
        w,
    );
    for pair in goals.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        total += least_time_in_uniform_wind_s(
            |t| {
                let moved = Neighbourhood {
                    site_m: shifted(a.site_m, t),
                    ..*a
                };
                moved.least_distance_to_m(b)
            },
            airspeed_m_s,
            w,
        );
    }
    total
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

#[cfg(test)]
mod uniform_wind_tests {
    use super::*;

    /// The least time [s] of a straight flight by `d` [m] at airspeed `v` in the
    /// wind `w`: the positive root of |d − w τ| = V τ.
    fn straight_flight_s(d: [f64; 3], v: f64, w: [f64; 3]) -> f64 {
        let dot = d[0] * w[0] + d[1] * w[1] + d[2] * w[2];
        let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        (-dot + (dot * dot + (v * v - ww) * dd).sqrt()) / (v * v - ww)
    }

    fn point(p: [f64; 3]) -> Neighbourhood {
        Neighbourhood {
            site_m: p,
            shape: NeighbourhoodShape::Sphere { radius_m: 0.0 },
        }
    }

    #[test]
    fn between_points_it_is_the_distance_over_the_fastest_ground_speed_along_the_leg() {
        let v = 15.0;
        let goals = [
            point([3000.0, 4000.0, 100.0]),
            point([3000.0, -2000.0, 0.0]),
        ];
        for w in [
            [0.0, 0.0, 0.0],
            [6.0, 0.0, 0.0],
            [-4.0, 9.0, 0.0],
            [0.0, -14.0, 0.0],
        ] {
            let got = straight_gap_lower_bound_in_uniform_wind_s([0.0; 3], &goals, v, w);
            let want = straight_flight_s([3000.0, 4000.0, 100.0], v, w)
                + straight_flight_s([0.0, -6000.0, -100.0], v, w);
            assert!(
                (got - want).abs() <= 1e-6 * want,
                "wind {w:?}: {got} vs {want}"
            );
            let speed = (w[0] * w[0] + w[1] * w[1]).sqrt();
            let loose = straight_gap_lower_bound_s([0.0; 3], &goals, v + speed);
            assert!(got >= loose * (1.0 - 1e-9), "wind {w:?}: {got} < {loose}");
            if speed > 0.0 {
                assert!(got > loose * 1.01, "wind {w:?}: {got} not above {loose}");
            }
        }
        // A wind as fast as the airspeed leaves the bound at V + |w|.
        let w = [20.0, 0.0, 0.0];
        let got = straight_gap_lower_bound_in_uniform_wind_s([0.0; 3], &goals, v, w);
        let loose = straight_gap_lower_bound_s([0.0; 3], &goals, v + 20.0);
        assert!((got - loose).abs() <= 1e-9 * loose, "{got} vs {loose}");
    }

    #[test]
    fn between_cylinders_it_is_below_every_straight_flight_from_one_to_the_other() {
        let v = 15.0;
        let a = Neighbourhood {
            site_m: [0.0, 0.0, 1000.0],
            shape: NeighbourhoodShape::Cylinder {
                radius_m: 300.0,
                height_m: 200.0,
            },
        };
        let b = Neighbourhood {
            site_m: [2500.0, 1500.0, 1500.0],
            shape: NeighbourhoodShape::Cylinder {
                radius_m: 400.0,
                height_m: 100.0,
            },
        };
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut unit = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let inside = |n: &Neighbourhood, u: &mut dyn FnMut() -> f64| {
            let NeighbourhoodShape::Cylinder { radius_m, height_m } = n.shape else {
                unreachable!()
            };
            let (r, a) = (radius_m * u().sqrt(), std::f64::consts::TAU * u());
            [
                n.site_m[0] + r * a.cos(),
                n.site_m[1] + r * a.sin(),
                n.site_m[2] + height_m * u(),
            ]
        };
        for k in 0..16 {
            let from = std::f64::consts::TAU * k as f64 / 16.0;
            let w = [10.0 * from.sin(), 10.0 * from.cos(), 0.0];
            let bound =
                straight_gap_lower_bound_in_uniform_wind_s([0.0, 0.0, 1100.0], &[a, b], v, w);
            let loose = straight_gap_lower_bound_s([0.0, 0.0, 1100.0], &[a, b], v + 10.0);
            assert!(bound >= loose * (1.0 - 1e-9), "{bound} < {loose}");
            let mut best = f64::INFINITY;
            for _ in 0..4000 {
                let p = inside(&a, &mut unit);
                let q = inside(&b, &mut unit);
                let t = straight_flight_s([q[0] - p[0], q[1] - p[1], q[2] - p[2]], v, w);
                assert!(
                    bound <= t * (1.0 + 1e-9),
                    "wind {w:?}: bound {bound} above a flight of {t}"
                );
                best = best.min(t);
            }
            // And not far below the quickest of them (random points inside miss the
            // nearest ones, on the boundaries, by a few hundred metres).
            assert!(
                bound >= 0.75 * best,
                "wind {w:?}: bound {bound}, quickest sampled {best}"
            );
        }
    }
}
