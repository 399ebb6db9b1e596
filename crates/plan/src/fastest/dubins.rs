//! Dubins paths: the shortest planar curve of curvature at most `1/R` from
//! one position and heading to another (Dubins 1957), one of the six words
//! LSL, RSR, LSR, RSL, RLR, LRL of arcs (L left, R right, radius R) and a
//! straight piece S. The closed forms are those of Shkel & Lumelsky (2001)
//! in the normalised frame: `d = D/R`, `α = ψ₀ − θ`, `β = ψ₁ − θ` with θ
//! the direction from start to end.

use super::geom::{heading, norm, sub, wrap_2pi, P2};

/// One piece of a planar path: a straight line or a circular arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Signed curvature κ [1/m]: positive turns left (ψ grows), 0 is straight.
    pub curvature_per_m: f64,
    /// Length along the path [m].
    pub length_m: f64,
}

/// A Dubins path: up to three pieces and their total length [m].
#[derive(Debug, Clone, PartialEq)]
pub struct DubinsPath {
    /// The pieces in order.
    pub pieces: Vec<Piece>,
    /// Total length [m].
    pub length_m: f64,
}

#[derive(Clone, Copy)]
enum Turn {
    L,
    S,
    R,
}

/// The start and end configurations in the normalised frame, with the
/// terms the words' closed forms share.
struct Frame {
    /// `d = D/R`.
    d: f64,
    /// `d²`.
    d2: f64,
    /// `α`.
    alpha: f64,
    /// `β`.
    beta: f64,
    /// `sin α`.
    sa: f64,
    /// `cos α`.
    ca: f64,
    /// `sin β`.
    sb: f64,
    /// `cos β`.
    cb: f64,
    /// `cos(α − β)`.
    c_ab: f64,
}

/// The normalised lengths `(t, p, q)` of a word's three pieces, `None`
/// where the word does not exist.
type Word = fn(&Frame) -> Option<[f64; 3]>;

/// The six words, in the order they are compared (of equal lengths the
/// first is kept).
const WORDS: [([Turn; 3], Word); 6] = [
    ([Turn::L, Turn::S, Turn::L], lsl),
    ([Turn::R, Turn::S, Turn::R], rsr),
    ([Turn::L, Turn::S, Turn::R], lsr),
    ([Turn::R, Turn::S, Turn::L], rsl),
    ([Turn::R, Turn::L, Turn::R], rlr),
    ([Turn::L, Turn::R, Turn::L], lrl),
];

fn lsl(f: &Frame) -> Option<[f64; 3]> {
    let p2 = 2.0 + f.d2 - 2.0 * f.c_ab + 2.0 * f.d * (f.sa - f.sb);
    if p2 < 0.0 {
        return None;
    }
    let tmp = (f.cb - f.ca).atan2(f.d + f.sa - f.sb);
    Some([wrap_2pi(tmp - f.alpha), p2.sqrt(), wrap_2pi(f.beta - tmp)])
}

fn rsr(f: &Frame) -> Option<[f64; 3]> {
    let p2 = 2.0 + f.d2 - 2.0 * f.c_ab + 2.0 * f.d * (f.sb - f.sa);
    if p2 < 0.0 {
        return None;
    }
    let tmp = (f.ca - f.cb).atan2(f.d - f.sa + f.sb);
    Some([wrap_2pi(f.alpha - tmp), p2.sqrt(), wrap_2pi(tmp - f.beta)])
}

fn lsr(f: &Frame) -> Option<[f64; 3]> {
    let p2 = -2.0 + f.d2 + 2.0 * f.c_ab + 2.0 * f.d * (f.sa + f.sb);
    if p2 < 0.0 {
        return None;
    }
    let p = p2.sqrt();
    let tmp = (-f.ca - f.cb).atan2(f.d + f.sa + f.sb) - (-2.0f64).atan2(p);
    Some([wrap_2pi(tmp - f.alpha), p, wrap_2pi(tmp - f.beta)])
}

fn rsl(f: &Frame) -> Option<[f64; 3]> {
    let p2 = -2.0 + f.d2 + 2.0 * f.c_ab - 2.0 * f.d * (f.sa + f.sb);
    if p2 < 0.0 {
        return None;
    }
    let p = p2.sqrt();
    let tmp = (f.ca + f.cb).atan2(f.d - f.sa - f.sb) - 2.0f64.atan2(p);
    Some([wrap_2pi(f.alpha - tmp), p, wrap_2pi(f.beta - tmp)])
}

fn rlr(f: &Frame) -> Option<[f64; 3]> {
    let tmp = (6.0 - f.d2 + 2.0 * f.c_ab + 2.0 * f.d * (f.sa - f.sb)) / 8.0;
    if tmp.abs() > 1.0 {
        return None;
    }
    let phi = (f.ca - f.cb).atan2(f.d - f.sa + f.sb);
    let p = wrap_2pi(std::f64::consts::TAU - tmp.acos());
    let t = wrap_2pi(f.alpha - phi + wrap_2pi(p / 2.0));
    let q = wrap_2pi(f.alpha - f.beta - t + wrap_2pi(p));
    Some([t, p, q])
}

fn lrl(f: &Frame) -> Option<[f64; 3]> {
    let tmp = (6.0 - f.d2 + 2.0 * f.c_ab + 2.0 * f.d * (f.sb - f.sa)) / 8.0;
    if tmp.abs() > 1.0 {
        return None;
    }
    let phi = (f.ca - f.cb).atan2(f.d + f.sa - f.sb);
    let p = wrap_2pi(std::f64::consts::TAU - tmp.acos());
    let t = wrap_2pi(-f.alpha - phi + p / 2.0);
    let q = wrap_2pi(wrap_2pi(f.beta) - f.alpha - t + wrap_2pi(p));
    Some([t, p, q])
}

/// The shortest Dubins path from `(p0, ψ0)` to `(p1, ψ1)` with turn radius
/// `radius_m` [m] (> 0). `None` for non-finite inputs or a non-positive radius.
pub fn shortest(p0: P2, psi0: f64, p1: P2, psi1: f64, radius_m: f64) -> Option<DubinsPath> {
    if !(radius_m > 0.0 && radius_m.is_finite()) {
        return None;
    }
    let v = sub(p1, p0);
    let big_d = norm(v);
    if !(big_d.is_finite() && psi0.is_finite() && psi1.is_finite()) {
        return None;
    }
    let d = big_d / radius_m;
    let theta = if big_d > 0.0 { heading(v) } else { 0.0 };
    let alpha = wrap_2pi(psi0 - theta);
    let beta = wrap_2pi(psi1 - theta);
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let frame = Frame {
        d,
        d2: d * d,
        alpha,
        beta,
        sa,
        ca,
        sb,
        cb,
        c_ab: (alpha - beta).cos(),
    };
    let mut best: Option<([f64; 3], [Turn; 3])> = None;
    for (word, lengths) in WORDS.iter().map(|&(word, f)| (word, f(&frame))) {
        let Some([t, p, q]) = lengths else {
            continue;
        };
        if !(t.is_finite() && p.is_finite() && q.is_finite()) {
            continue;
        }
        let total = t + p + q;
        if best
            .as_ref()
            .is_none_or(|(b, _)| total < b[0] + b[1] + b[2])
        {
            best = Some(([t, p, q], word));
        }
    }
    let (lengths, word) = best?;
    Some(path_of(lengths, word, radius_m))
}

/// The path of a word with normalised piece lengths `lengths`, scaled by
/// `radius_m` [m]; pieces of no length are left out.
fn path_of(lengths: [f64; 3], word: [Turn; 3], radius_m: f64) -> DubinsPath {
    let mut pieces = Vec::with_capacity(3);
    for (len, turn) in lengths.iter().zip(word) {
        let length_m = len * radius_m;
        if length_m <= 1e-9 {
            continue;
        }
        let curvature_per_m = match turn {
            Turn::L => 1.0 / radius_m,
            Turn::S => 0.0,
            Turn::R => -1.0 / radius_m,
        };
        pieces.push(Piece {
            curvature_per_m,
            length_m,
        });
    }
    let length_m = pieces.iter().map(|p| p.length_m).sum();
    DubinsPath { pieces, length_m }
}

/// Position and heading after flying `piece` for `s_m` [m] from `(p, ψ)`:
/// `ψ(s) = ψ + κ s`, `p(s) = p + [sin ψ(s) − sin ψ, cos ψ − cos ψ(s)] / κ`
/// (a straight line for κ = 0).
pub fn advance(p: P2, psi: f64, curvature_per_m: f64, s_m: f64) -> (P2, f64) {
    let k = curvature_per_m;
    if k.abs() < 1e-12 {
        let (sn, cs) = psi.sin_cos();
        return ([p[0] + s_m * cs, p[1] + s_m * sn], psi);
    }
    let psi1 = psi + k * s_m;
    let (s0, c0) = psi.sin_cos();
    let (s1, c1) = psi1.sin_cos();
    ([p[0] + (s1 - s0) / k, p[1] + (c0 - c1) / k], psi1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fastest::geom::{dist, wrap_pi};

    fn end_of(p0: P2, psi0: f64, path: &DubinsPath) -> (P2, f64) {
        let (mut p, mut psi) = (p0, psi0);
        for piece in &path.pieces {
            (p, psi) = advance(p, psi, piece.curvature_per_m, piece.length_m);
        }
        (p, psi)
    }

    #[test]
    fn every_path_ends_at_the_goal_configuration() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let p0 = [next() * 2000.0 - 1000.0, next() * 2000.0 - 1000.0];
            let p1 = [next() * 2000.0 - 1000.0, next() * 2000.0 - 1000.0];
            let (a, b) = (next() * 7.0 - 3.5, next() * 7.0 - 3.5);
            let r = 50.0 + next() * 400.0;
            let path = shortest(p0, a, p1, b, r).expect("a Dubins path always exists");
            let (p, psi) = end_of(p0, a, &path);
            assert!(
                dist(p, p1) < 1e-6 * (1.0 + path.length_m),
                "{p:?} vs {p1:?}"
            );
            assert!(wrap_pi(psi - b).abs() < 1e-9);
            // Never shorter than the straight distance, and the straight case is straight.
            assert!(path.length_m >= dist(p0, p1) - 1e-9);
        }
        let straight = shortest(
            [0.0, 0.0],
            0.3,
            [1000.0 * 0.3f64.cos(), 1000.0 * 0.3f64.sin()],
            0.3,
            262.0,
        )
        .unwrap();
        assert!(
            (straight.length_m - 1000.0).abs() < 1e-6,
            "{}",
            straight.length_m
        );
    }

    #[test]
    fn a_u_turn_in_place_is_a_half_circle_and_a_bit() {
        // From the origin heading east to 2R north heading west: a half circle (LSL with p = 0).
        let r = 262.0;
        let path = shortest([0.0, 0.0], 0.0, [0.0, 2.0 * r], std::f64::consts::PI, r).unwrap();
        assert!(
            (path.length_m - std::f64::consts::PI * r).abs() < 1e-6,
            "{}",
            path.length_m
        );
    }
}
