//! Plane geometry used by the route and the bound: points are `[x, y]` [m]
//! in the ENU frame, headings ψ [rad] from east toward north.

/// A point or vector of the plane `[x, y]` [m].
pub type P2 = [f64; 2];

/// `a − b` [m].
#[inline]
pub fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// `a + b` [m].
#[inline]
pub fn add(a: P2, b: P2) -> P2 {
    [a[0] + b[0], a[1] + b[1]]
}

/// `k a` [m].
#[inline]
pub fn scale(a: P2, k: f64) -> P2 {
    [a[0] * k, a[1] * k]
}

/// Dot product [m²].
#[inline]
pub fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// z-component of the cross product `a × b` [m²] (positive: b is to the left of a).
#[inline]
pub fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Euclidean norm [m].
#[inline]
pub fn norm(a: P2) -> f64 {
    a[0].hypot(a[1])
}

/// Euclidean distance [m].
#[inline]
pub fn dist(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Unit vector of heading ψ [rad]: `(cos ψ, sin ψ)`.
#[inline]
pub fn unit(psi_rad: f64) -> P2 {
    let (s, c) = psi_rad.sin_cos();
    [c, s]
}

/// Heading [rad] of the vector `a` (`atan2(a_y, a_x)`).
#[inline]
pub fn heading(a: P2) -> f64 {
    a[1].atan2(a[0])
}

/// An angle [rad] reduced to (−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    if !a.is_finite() {
        return 0.0;
    }
    let t = std::f64::consts::TAU;
    let mut r = a % t;
    if r <= -std::f64::consts::PI {
        r += t;
    } else if r > std::f64::consts::PI {
        r -= t;
    }
    r
}

/// An angle [rad] reduced to [0, 2π).
#[inline]
pub fn wrap_2pi(a: f64) -> f64 {
    if !a.is_finite() {
        return 0.0;
    }
    let t = std::f64::consts::TAU;
    let r = a % t;
    if r < 0.0 {
        r + t
    } else {
        r
    }
}

/// Length [m] of the polyline through `points`.
pub fn polyline_length_m(points: &[P2]) -> f64 {
    points.windows(2).map(|w| dist(w[0], w[1])).sum()
}

/// True when all coordinates are finite.
#[inline]
pub fn finite(a: P2) -> bool {
    a[0].is_finite() && a[1].is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_lands_in_range() {
        for a in [-10.0, -3.2, -0.1, 0.0, 3.1, 3.2, 7.0, 100.0] {
            let w = wrap_pi(a);
            assert!(w > -std::f64::consts::PI - 1e-12 && w <= std::f64::consts::PI + 1e-12);
            assert!(
                ((a - w) / std::f64::consts::TAU).fract().abs() < 1e-9
                    || ((a - w) / std::f64::consts::TAU).fract().abs() > 1.0 - 1e-9
            );
            let v = wrap_2pi(a);
            assert!((0.0..std::f64::consts::TAU).contains(&v));
        }
        assert_eq!(wrap_pi(f64::NAN), 0.0);
    }
}
