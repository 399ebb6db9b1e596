//! What the route needs to know about a goal, found by querying the
//! [`GoalRegion`] itself: its horizontal disk (from its bounding box) and,
//! at a point of the plane, the altitude band the goal covers there (by a
//! golden-section search of `distance_m` along the vertical, which is convex
//! for a convex goal, then bisection of `contains`). Works for the cylinders
//! and spheres of eq. (2) and any other convex goal with a bounding box.

use crate::flight::Environment;
use crate::trees::GoalRegion;

use super::geom::P2;

/// The horizontal disk of a goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disk {
    /// Centre [m].
    pub centre: P2,
    /// Radius [m].
    pub radius_m: f64,
}

/// Lowest and highest altitudes [m] the searches consider.
const Z_SEARCH_M: (f64, f64) = (-12_000.0, 40_000.0);

/// The disk inscribed in the goal's bounding box, if it has one.
pub fn disk_of(goal: &dyn GoalRegion) -> Option<Disk> {
    let [x0, x1, y0, y1] = goal.bounding_box_xy_m()?;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let r = 0.5 * (x1 - x0).min(y1 - y0);
    (cx.is_finite() && cy.is_finite() && r.is_finite() && r >= 0.0).then_some(Disk {
        centre: [cx, cy],
        radius_m: r,
    })
}

/// The altitude band `[z_low, z_high]` [m] of the goal on the vertical
/// through `(x, y)`, or `None` if that vertical misses it.
pub fn band_at(goal: &dyn GoalRegion, x_m: f64, y_m: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = Z_SEARCH_M;
    let f = |z: f64| goal.distance_m(x_m, y_m, z);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..80 {
        if fa == 0.0 || fb == 0.0 {
            break;
        }
        if fa < fb {
            hi = b;
            b = a;
            fb = fa;
            a = hi - g * (hi - lo);
            fa = f(a);
        } else {
            lo = a;
            a = b;
            fa = fb;
            b = lo + g * (hi - lo);
            fb = f(b);
        }
    }
    let inside = if goal.contains(x_m, y_m, a) {
        a
    } else if goal.contains(x_m, y_m, b) {
        b
    } else {
        return None;
    };
    let edge = |mut inner: f64, mut outer: f64| {
        for _ in 0..64 {
            let m = 0.5 * (inner + outer);
            if goal.contains(x_m, y_m, m) {
                inner = m;
            } else {
                outer = m;
            }
        }
        inner
    };
    Some((edge(inside, Z_SEARCH_M.0), edge(inside, Z_SEARCH_M.1)))
}

/// A point where the route may touch a goal, with the altitude to be at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchPoint {
    /// Position [m].
    pub p: P2,
    /// Altitude to enter at [m]: the band's top less the margin, at most the cruise.
    pub z_entry_m: f64,
    /// Lowest altitude allowed there [m] (the band's bottom plus the margin).
    pub z_floor_m: f64,
}

/// What makes a point a touch point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchRules {
    /// Depth inside the goal's disk [m].
    pub horizontal_margin_m: f64,
    /// Depth below the band's top and above its bottom [m].
    pub vertical_margin_m: f64,
    /// Highest entry altitude [m] (the cruise).
    pub z_cruise_m: f64,
    /// Clearance must hold this far below the entry altitude [m].
    pub clearance_below_m: f64,
    /// ... and this far around the point horizontally [m].
    pub clearance_around_m: f64,
}

/// The touch point at `p`, if `p` is one under `rules`.
pub fn touch_point_at(
    goal: &dyn GoalRegion,
    disk: &Disk,
    env: &dyn Environment,
    p: P2,
    rules: &TouchRules,
) -> Option<TouchPoint> {
    let r = super::geom::dist(p, disk.centre);
    if r > disk.radius_m - rules.horizontal_margin_m {
        return None;
    }
    let (lo, hi) = band_at(goal, p[0], p[1])?;
    // The band must hold around the point too (the flight passes within the margin of it).
    let m = rules.clearance_around_m;
    let z_e = (hi - rules.vertical_margin_m).min(rules.z_cruise_m);
    if z_e < lo + rules.vertical_margin_m {
        return None;
    }
    let z_check = z_e - rules.clearance_below_m;
    let around = [[0.0, 0.0], [m, 0.0], [-m, 0.0], [0.0, m], [0.0, -m]];
    if around
        .iter()
        .all(|d| env.is_clear(p[0] + d[0], p[1] + d[1], z_check))
    {
        Some(TouchPoint {
            p,
            z_entry_m: z_e,
            z_floor_m: lo + rules.vertical_margin_m,
        })
    } else {
        None
    }
}

/// Candidate touch points of a goal: one per direction from its centre,
/// about `spacing_m` [m] apart along the circle `horizontal_margin_m`
/// inside its disk — the outermost touch point on that radius, searched
/// inward in steps of `spacing_m` — and the centre.
pub fn touch_candidates(
    goal: &dyn GoalRegion,
    disk: &Disk,
    env: &dyn Environment,
    rules: &TouchRules,
    spacing_m: f64,
) -> Vec<TouchPoint> {
    let r_out = disk.radius_m - rules.horizontal_margin_m;
    let mut out = Vec::new();
    let centre_rules = TouchRules {
        horizontal_margin_m: rules.horizontal_margin_m.min(disk.radius_m),
        ..*rules
    };
    if r_out > 0.0 {
        // At most 2000 directions and 200 steps inward.
        let spacing = spacing_m
            .max(1.0)
            .max(std::f64::consts::TAU * r_out / 2000.0)
            .max(r_out / 200.0);
        let n = ((std::f64::consts::TAU * r_out / spacing).ceil() as usize).clamp(8, 20_000);
        let steps = ((r_out / spacing).floor() as usize).min(10_000);
        for k in 0..n {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let (sn, cs) = a.sin_cos();
            for step in 0..=steps {
                let r = r_out - step as f64 * spacing;
                if r <= 0.0 {
                    break;
                }
                let p = [disk.centre[0] + r * cs, disk.centre[1] + r * sn];
                if let Some(t) = touch_point_at(goal, disk, env, p, rules) {
                    out.push(t);
                    break;
                }
            }
        }
    }
    if let Some(t) = touch_point_at(goal, disk, env, disk.centre, &centre_rules) {
        out.push(t);
    }
    out
}
