//! The planar reference path the steering law tracks: Dubins paths
//! ([`super::dubins`]) through a sequence of configurations (position,
//! heading), concatenated into lines and arcs with a running arc length s.

use super::dubins::{advance, shortest, Piece};
use super::geom::{add, cross, dist, dot, scale, sub, unit, wrap_2pi, P2};

/// One primitive of the path, starting at arc length `s0_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Primitive {
    /// Arc length at its start [m].
    pub s0_m: f64,
    /// Start position [m].
    pub p0: P2,
    /// Start heading [rad].
    pub psi0: f64,
    /// Signed curvature [1/m] (positive left).
    pub curvature_per_m: f64,
    /// Length [m].
    pub length_m: f64,
}

/// Where a point of the plane projects onto the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Arc length of the nearest path point [m].
    pub s_m: f64,
    /// Signed lateral offset of the point from the path [m] (positive: to the left).
    pub lateral_m: f64,
    /// Path heading there [rad].
    pub psi_rad: f64,
}

/// A configuration the path passes through: position [m] and heading [rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Position [m].
    pub p: P2,
    /// Heading [rad].
    pub psi: f64,
}

/// Lines and arcs with a running arc length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReferencePath {
    /// The primitives in order.
    pub primitives: Vec<Primitive>,
    /// Arc length at each waypoint it was built through [m].
    pub waypoint_s_m: Vec<f64>,
}

impl ReferencePath {
    /// The Dubins paths of radius `radius_m` [m] through `waypoints` in order.
    /// `None` if a connection cannot be computed (non-finite input).
    pub fn through(waypoints: &[Waypoint], radius_m: f64) -> Option<ReferencePath> {
        let mut path = ReferencePath::default();
        let mut s = 0.0;
        if waypoints.is_empty() {
            return Some(path);
        }
        path.waypoint_s_m.push(0.0);
        for w in waypoints.windows(2) {
            let d = shortest(w[0].p, w[0].psi, w[1].p, w[1].psi, radius_m)?;
            let (mut p, mut psi) = (w[0].p, w[0].psi);
            for piece in &d.pieces {
                path.push(&mut s, &mut p, &mut psi, piece);
            }
            path.waypoint_s_m.push(s);
        }
        Some(path)
    }

    fn push(&mut self, s: &mut f64, p: &mut P2, psi: &mut f64, piece: &Piece) {
        self.primitives.push(Primitive {
            s0_m: *s,
            p0: *p,
            psi0: *psi,
            curvature_per_m: piece.curvature_per_m,
            length_m: piece.length_m,
        });
        let (p1, psi1) = advance(*p, *psi, piece.curvature_per_m, piece.length_m);
        *p = p1;
        *psi = psi1;
        *s += piece.length_m;
    }

    /// Total length [m].
    pub fn length_m(&self) -> f64 {
        self.primitives.last().map_or(0.0, |p| p.s0_m + p.length_m)
    }

    /// Index of the primitive holding arc length `s_m` (clamped to the path).
    fn index_at(&self, s_m: f64) -> usize {
        if self.primitives.is_empty() {
            return 0;
        }
        let i = self.primitives.partition_point(|p| p.s0_m <= s_m);
        i.saturating_sub(1).min(self.primitives.len() - 1)
    }

    /// Position [m], heading [rad] and curvature [1/m] at arc length `s_m`
    /// (clamped to `[0, length]`); beyond the end the path continues straight.
    pub fn at(&self, s_m: f64) -> (P2, f64, f64) {
        if self.primitives.is_empty() {
            return ([0.0, 0.0], 0.0, 0.0);
        }
        let total = self.length_m();
        if s_m > total {
            let last = self.primitives[self.primitives.len() - 1];
            let (p, psi) = advance(last.p0, last.psi0, last.curvature_per_m, last.length_m);
            let (q, _) = advance(p, psi, 0.0, s_m - total);
            return (q, psi, 0.0);
        }
        let prim = self.primitives[self.index_at(s_m)];
        let ds = (s_m - prim.s0_m).clamp(0.0, prim.length_m);
        let (p, psi) = advance(prim.p0, prim.psi0, prim.curvature_per_m, ds);
        (p, psi, prim.curvature_per_m)
    }

    /// The nearest point of the path to `q` among arc lengths in
    /// `[s_lo_m, s_hi_m]` (the window keeps the progress monotone where the
    /// path loops back on itself).
    pub fn project(&self, q: P2, s_lo_m: f64, s_hi_m: f64) -> Projection {
        let total = self.length_m();
        let lo = s_lo_m.clamp(0.0, total);
        let hi = s_hi_m.clamp(lo, total.max(lo));
        let mut best: Option<(f64, f64)> = None; // (distance², s)
        let consider = |s: f64, best: &mut Option<(f64, f64)>| {
            let (p, _, _) = self.at(s);
            let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
            if best.is_none_or(|(b, _)| d2 < b) {
                *best = Some((d2, s));
            }
        };
        consider(lo, &mut best);
        consider(hi, &mut best);
        let (i0, i1) = (self.index_at(lo), self.index_at(hi));
        for prim in self.primitives.get(i0..=i1).unwrap_or(&[]) {
            let a = lo.max(prim.s0_m);
            let b = hi.min(prim.s0_m + prim.length_m);
            if b < a {
                continue;
            }
            let local = nearest_on_primitive(prim, q);
            let s = (prim.s0_m + local).clamp(a, b);
            consider(s, &mut best);
        }
        let s = best.map_or(lo, |(_, s)| s);
        let (p, psi, _) = self.at(s);
        Projection {
            s_m: s,
            lateral_m: cross(unit(psi), sub(q, p)),
            psi_rad: psi,
        }
    }
}

/// Arc length [m] along `prim` (not clamped to it) of the point nearest to `q`
/// on its line or circle, the arc's own range preferred.
fn nearest_on_primitive(prim: &Primitive, q: P2) -> f64 {
    let k = prim.curvature_per_m;
    if k.abs() < 1e-12 {
        return dot(sub(q, prim.p0), unit(prim.psi0));
    }
    let r = 1.0 / k; // signed
                     // Centre: left of the heading for k > 0.
    let centre = add(
        prim.p0,
        scale(unit(prim.psi0 + std::f64::consts::FRAC_PI_2), r),
    );
    let v = sub(q, centre);
    if v[0] == 0.0 && v[1] == 0.0 {
        return 0.0;
    }
    // The angle of p(s) − centre is ψ0 − sign(k)·π/2 + k s.
    let start_angle = prim.psi0 - k.signum() * std::f64::consts::FRAC_PI_2;
    let angle = v[1].atan2(v[0]);
    let turned = if k > 0.0 {
        wrap_2pi(angle - start_angle)
    } else {
        wrap_2pi(start_angle - angle)
    };
    let s = turned * r.abs();
    // The range continues past the arc's end toward its start across the gap: pick the nearer end.
    let circumference = std::f64::consts::TAU * r.abs();
    if s > prim.length_m {
        let past_end = s - prim.length_m;
        let before_start = circumference - s;
        if before_start < past_end {
            return -before_start;
        }
    }
    s
}

/// Length [m] of the path between consecutive waypoints, `(i, i+1)`.
pub fn leg_length_m(path: &ReferencePath, i: usize) -> f64 {
    match (path.waypoint_s_m.get(i), path.waypoint_s_m.get(i + 1)) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    }
}

/// Points of the path at most `step_m` [m] apart, both ends included.
pub fn sample_points(path: &ReferencePath, step_m: f64) -> Vec<P2> {
    let total = path.length_m();
    let n = ((total / step_m.max(1.0)).ceil() as usize).clamp(1, 10_000_000);
    (0..=n)
        .map(|k| path.at(total * k as f64 / n as f64).0)
        .collect()
}

/// The distance [m] from `q` to the segment `a`–`b`.
pub fn distance_to_segment_m(q: P2, a: P2, b: P2) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    if l2 == 0.0 {
        return dist(q, a);
    }
    let t = (dot(sub(q, a), ab) / l2).clamp(0.0, 1.0);
    dist(q, add(a, scale(ab, t)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_recovers_arc_length_and_offset() {
        let wps = [
            Waypoint {
                p: [0.0, 0.0],
                psi: 0.0,
            },
            Waypoint {
                p: [3000.0, 1000.0],
                psi: 1.2,
            },
            Waypoint {
                p: [1000.0, 3000.0],
                psi: 3.0,
            },
        ];
        let path = ReferencePath::through(&wps, 300.0).unwrap();
        let total = path.length_m();
        for k in 1..50 {
            let s = total * k as f64 / 50.0;
            let (p, psi, _) = path.at(s);
            let q = add(p, scale(unit(psi + std::f64::consts::FRAC_PI_2), 20.0));
            let pr = path.project(q, s - 100.0, s + 100.0);
            assert!((pr.s_m - s).abs() < 1e-6, "{} vs {s}", pr.s_m);
            assert!((pr.lateral_m - 20.0).abs() < 1e-6, "{}", pr.lateral_m);
        }
        // The waypoints are on the path.
        for (w, &s) in wps.iter().zip(&path.waypoint_s_m) {
            assert!(dist(path.at(s).0, w.p) < 1e-6);
        }
    }
}
