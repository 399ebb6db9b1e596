//! The altitude profile planned ahead along the route: the highest profile
//! (the sun is best high, under the ceiling) that meets an upper bound on the
//! altitude at each neighbourhood's touching point and respects the pitch
//! limits.
//!
//! Along the reference travel `u = V t` [m] the vertical motion of eq. (1)
//! is `ż = V sin θ`, `z̈ = V cos θ · μ`: a double integrator whose
//! acceleration is bounded by `V·U_max` (cos θ ≈ 1) and whose speed is
//! bounded by `V sin θ_max`. The plan uses a fraction of each
//! ([`VerticalLimits`]) so that the tracking law keeps authority to correct.
//! Every altitude change is a rest-to-rest move (accelerate, optionally
//! cruise, decelerate): of height h it takes
//! `T(h) = 2√(h/a)` if `h ≤ w²/a`, else `h/w + w/a` (a the acceleration,
//! w the vertical speed), and in a time T at most
//! `H(T) = aT²/4` if `T ≤ 2w/a`, else `w(T − w/a)` can be gained.

/// The vertical limits the plan uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalLimits {
    /// Vertical acceleration a [m/s²] (a fraction of V·U_max).
    pub accel_m_s2: f64,
    /// Vertical speed w [m/s] (a fraction of V sin θ_max).
    pub rate_m_s: f64,
    /// Reference speed V [m/s] converting travel u [m] to time.
    pub speed_m_s: f64,
}

impl VerticalLimits {
    /// Duration [s] of a rest-to-rest move of height `h_m` [m] (either sign).
    pub fn move_time_s(&self, h_m: f64) -> f64 {
        let (a, w) = (self.accel_m_s2, self.rate_m_s);
        let h = h_m.abs();
        if h <= w * w / a {
            2.0 * (h / a).sqrt()
        } else {
            h / w + w / a
        }
    }

    /// Largest height [m] a rest-to-rest move gains in `t_s` [s].
    pub fn height_in_s(&self, t_s: f64) -> f64 {
        let (a, w) = (self.accel_m_s2, self.rate_m_s);
        let t = t_s.max(0.0);
        if t <= 2.0 * w / a {
            a * t * t / 4.0
        } else {
            w * (t - w / a)
        }
    }
}

/// A constraint on the altitude over `[u_start_m, u_end_m]` of travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Anchor {
    /// Start of the constraint [m of travel].
    pub u_start_m: f64,
    /// End of the constraint [m of travel] (≥ start; equal for a point).
    pub u_end_m: f64,
    /// The altitude must be at most this there [m].
    pub z_max_m: f64,
    /// The plan may lower the altitude there down to this, no lower [m].
    pub z_min_m: f64,
    /// A point constraint may be met on the way instead of at rest: the
    /// profile's low point may lie up to this long [s] after it (still
    /// descending through it) or before it (already climbing), lowered by
    /// `a δ²/2` so that the altitude at the point stays at most `z_max_m`.
    pub slack_s: f64,
}

/// One piece of the profile: `z(t) = z0 + w0 t + acc t²/2`, t = (u − u0)/V.
#[derive(Debug, Clone, Copy, PartialEq)]
struct VPiece {
    u0_m: f64,
    z0_m: f64,
    w0_m_s: f64,
    acc_m_s2: f64,
}

/// A planned altitude profile over the travel u.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pieces: Vec<VPiece>,
    speed_m_s: f64,
    /// Altitude [m] the plan holds at each anchor (after lowering).
    pub anchor_z_m: Vec<f64>,
}

/// Why no profile meets the anchors: the travel between two consecutive
/// anchors (from the end of one to the start of the next) is too short for
/// the altitude change their limits demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileError {
    /// Start of that travel [m of u].
    pub gap_start_u_m: f64,
    /// Its end [m of u].
    pub gap_end_u_m: f64,
}

impl Profile {
    /// Altitude [m], its rate [m/s] and acceleration [m/s²] at travel `u_m`.
    pub fn at(&self, u_m: f64) -> (f64, f64, f64) {
        let i = self
            .pieces
            .partition_point(|p| p.u0_m <= u_m)
            .saturating_sub(1);
        let Some(p) = self.pieces.get(i) else {
            return (0.0, 0.0, 0.0);
        };
        let t = ((u_m - p.u0_m) / self.speed_m_s).max(0.0);
        (
            p.z0_m + p.w0_m_s * t + 0.5 * p.acc_m_s2 * t * t,
            p.w0_m_s + p.acc_m_s2 * t,
            p.acc_m_s2,
        )
    }

    fn push_piece(&mut self, u0_m: f64, z0_m: f64, w0_m_s: f64, acc_m_s2: f64) {
        self.pieces.push(VPiece {
            u0_m,
            z0_m,
            w0_m_s,
            acc_m_s2,
        });
    }

    fn push_level(&mut self, u_m: f64, z_m: f64) {
        self.push_piece(u_m, z_m, 0.0, 0.0);
    }

    /// A rest-to-rest move from `z_a` to `z_b` [m] starting at `u_m`; returns its end [m of travel].
    fn push_move(&mut self, u_m: f64, z_a: f64, z_b: f64, lim: &VerticalLimits) -> f64 {
        let h = z_b - z_a;
        let sign = h.signum();
        let (a, w, v) = (lim.accel_m_s2, lim.rate_m_s, self.speed_m_s);
        if h.abs() < 1e-9 {
            return u_m;
        }
        // Accelerate for t1 to the top vertical speed, hold it for t2 (a
        // short move never reaches w and holds nothing), decelerate for t1.
        let (t1, top, hold) = if h.abs() <= w * w / a {
            let t1 = (h.abs() / a).sqrt();
            (t1, sign * a * t1, None)
        } else {
            (w / a, sign * w, Some((h.abs() - w * w / a) / w))
        };
        let mut u = u_m;
        let mut z = z_a;
        self.push_piece(u, z, 0.0, sign * a);
        z += sign * a * t1 * t1 / 2.0;
        u += v * t1;
        if let Some(t2) = hold {
            self.push_piece(u, z, top, 0.0);
            z += top * t2;
            u += v * t2;
        }
        self.push_piece(u, z, top, -sign * a);
        u + v * t1
    }
}

/// The highest profile from altitude `z0_m` [m] and vertical speed
/// `zdot0_m_s` [m/s] at u = 0 that stays at or below `z_cruise_m` [m] and
/// meets `anchors` (sorted by travel, not overlapping).
///
/// First the vertical speed is brought to zero at full acceleration; then
/// two passes lower the anchors so that consecutive ones can be joined by a
/// rest-to-rest move (backward: far enough above the next to descend to it;
/// forward: close enough above the previous to climb to it); each gap then
/// climbs at once to the highest peak from which the next anchor can still
/// be reached, and descends as late as possible.
pub fn plan_profile(
    z0_m: f64,
    zdot0_m_s: f64,
    anchors: &[Anchor],
    z_cruise_m: f64,
    lim: &VerticalLimits,
) -> Result<Profile, ProfileError> {
    let v = lim.speed_m_s;
    let mut prof = Profile {
        pieces: Vec::new(),
        speed_m_s: v,
        anchor_z_m: Vec::new(),
    };
    // Bring the vertical speed to zero.
    let t0 = zdot0_m_s.abs() / lim.accel_m_s2;
    let z_rest = z0_m + zdot0_m_s * t0 / 2.0;
    let brake = if zdot0_m_s == 0.0 {
        0.0
    } else {
        -zdot0_m_s.signum() * lim.accel_m_s2
    };
    prof.push_piece(0.0, z0_m, zdot0_m_s, brake);
    let u_rest = v * t0;
    // Anchor 0 is the rest state (fixed altitude).
    let mut a: Vec<Anchor> = Vec::with_capacity(anchors.len() + 1);
    a.push(Anchor {
        u_start_m: u_rest,
        u_end_m: u_rest,
        z_max_m: z_rest,
        z_min_m: z_rest,
        slack_s: 0.0,
    });
    for an in anchors {
        let mut an = *an;
        an.u_start_m = an.u_start_m.max(u_rest);
        an.u_end_m = an.u_end_m.max(an.u_start_m);
        an.z_max_m = an.z_max_m.min(z_cruise_m.max(z_rest));
        a.push(an);
    }
    shift_low_points(&mut a, lim);
    let mut z: Vec<f64> = a.iter().map(|x| x.z_max_m).collect();
    let gap = |k: usize| (a[k + 1].u_start_m - a[k].u_end_m).max(0.0) / v;
    let error = |k: usize| ProfileError {
        gap_start_u_m: a[k].u_end_m,
        gap_end_u_m: a[k + 1].u_start_m,
    };
    for k in (0..a.len() - 1).rev() {
        z[k] = z[k].min(z[k + 1] + lim.height_in_s(gap(k)));
        if z[k] < a[k].z_min_m - 1e-6 || !z[k].is_finite() {
            return Err(error(k));
        }
    }
    for k in 0..a.len() - 1 {
        z[k + 1] = z[k + 1].min(z[k] + lim.height_in_s(gap(k)));
        if z[k + 1] < a[k + 1].z_min_m - 1e-6 || !z[k + 1].is_finite() {
            return Err(error(k));
        }
    }
    // Pieces: level at each anchor, a climb to the peak and a late descent in each gap.
    for k in 0..a.len() {
        prof.push_level(a[k].u_start_m, z[k]);
        if k + 1 == a.len() {
            break;
        }
        let (za, zb) = (z[k], z[k + 1]);
        let t_gap = gap(k);
        let lo = za.max(zb);
        let fits = |zp: f64| lim.move_time_s(zp - za) + lim.move_time_s(zp - zb) <= t_gap + 1e-9;
        let hi = z_cruise_m.max(lo);
        let peak = if fits(hi) {
            hi
        } else {
            bisect(lo, hi, 60, fits)
        };
        let u_up_end = prof.push_move(a[k].u_end_m, za, peak, lim);
        let u_down_start = a[k + 1].u_start_m - v * lim.move_time_s(peak - zb);
        prof.push_level(u_up_end.min(u_down_start.max(u_up_end)), peak);
        prof.push_move(u_down_start.max(u_up_end), peak, zb, lim);
    }
    prof.pieces.sort_by(|p, q| p.u0_m.total_cmp(&q.u0_m));
    prof.anchor_z_m = z[1..].to_vec();
    Ok(prof)
}

/// Where a descent into a point anchor (or a climb out of one) does not fit
/// in the travel before (after) it as a rest-to-rest move, moves the anchor's
/// low point later (earlier) by the least δ ≤ its slack that makes it fit,
/// lowering it by `a δ²/2`: the profile then passes the point still
/// descending (already climbing) at most at its altitude bound. δ is kept
/// within half the move, where the move's acceleration is `+a` near its low
/// end, so the bound holds at the point.
fn shift_low_points(a: &mut [Anchor], lim: &VerticalLimits) {
    let v = lim.speed_m_s;
    for k in 1..a.len() {
        let an = a[k];
        if an.slack_s <= 0.0 || an.u_end_m > an.u_start_m {
            continue;
        }
        let prev = a[k - 1];
        let gap_before = (an.u_start_m - prev.u_end_m).max(0.0) / v;
        let drop = prev.z_max_m - an.z_max_m;
        if drop > 0.0 && lim.move_time_s(drop) > gap_before {
            let room_after = a
                .get(k + 1)
                .map_or(f64::INFINITY, |n| (n.u_start_m - an.u_end_m).max(0.0) / v);
            if let Some(d) = least_shift_s(drop, gap_before, room_after, an.slack_s, lim) {
                lower_by_shift(&mut a[k], v * d, d, lim);
            }
        }
        // The climb out of it toward the next anchor.
        let an = a[k];
        let Some(next) = a.get(k + 1).copied() else {
            continue;
        };
        let gap_after = (next.u_start_m - an.u_end_m).max(0.0) / v;
        let rise = next.z_min_m - an.z_max_m;
        if rise > 0.0 && lim.move_time_s(rise) > gap_after {
            let room_before = (an.u_start_m - prev.u_end_m).max(0.0) / v;
            if let Some(d) = least_shift_s(rise, gap_after, room_before, an.slack_s, lim) {
                lower_by_shift(&mut a[k], -(v * d), d, lim);
            }
        }
    }
}

/// For a rest-to-rest move of `height_m` [m] between a point anchor and its
/// neighbour that does not fit in the `gap_s` [s] between them: the least δ
/// [s], at most `room_s` (how far the anchor may move away from that
/// neighbour), `slack_s` and `√(2h/a)` (where `T(h) − δ` stops falling),
/// with which the move of `h + a δ²/2` fits in the gap widened by δ and δ
/// stays within half the move, by bisection; `None` when even the most
/// allowed does not fit.
fn least_shift_s(
    height_m: f64,
    gap_s: f64,
    room_s: f64,
    slack_s: f64,
    lim: &VerticalLimits,
) -> Option<f64> {
    let acc = lim.accel_m_s2;
    let fits = |d: f64| {
        let h = height_m + acc * d * d / 2.0;
        lim.move_time_s(h) <= gap_s + d && d <= lim.move_time_s(h) / 2.0
    };
    let limit = slack_s.min(room_s).min((2.0 * height_m / acc).sqrt());
    if !fits(limit) {
        return None;
    }
    Some(bisect(limit, 0.0, 50, fits))
}

/// `rounds` halvings of the interval between `good`, where `fits` holds,
/// and `bad`; the last point where it held.
fn bisect(mut good: f64, mut bad: f64, rounds: usize, fits: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..rounds {
        let m = 0.5 * (good + bad);
        if fits(m) {
            good = m;
        } else {
            bad = m;
        }
    }
    good
}

/// Moves point anchor `an` by `du_m` [m of travel] and lowers it by `a δ²/2`
/// (δ = `delta_s` [s]), unless that takes it below its lowest altitude.
fn lower_by_shift(an: &mut Anchor, du_m: f64, delta_s: f64, lim: &VerticalLimits) {
    let z = an.z_max_m - lim.accel_m_s2 * delta_s * delta_s / 2.0;
    if z >= an.z_min_m {
        an.u_start_m += du_m;
        an.u_end_m += du_m;
        an.z_max_m = z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lim() -> VerticalLimits {
        VerticalLimits {
            accel_m_s2: 0.7 * 15.0 * 1f64.to_radians() / 60.0,
            rate_m_s: 15.0 * 8f64.to_radians().sin(),
            speed_m_s: 15.0,
        }
    }

    /// A point anchor at travel `u_m`.
    fn point(u_m: f64, z_max_m: f64, z_min_m: f64, slack_s: f64) -> Anchor {
        Anchor {
            u_start_m: u_m,
            u_end_m: u_m,
            z_max_m,
            z_min_m,
            slack_s,
        }
    }

    #[test]
    fn move_time_and_height_are_inverse() {
        let l = lim();
        for h in [0.0, 1.0, 50.0, 200.0, 1000.0, 5000.0] {
            let t = l.move_time_s(h);
            assert!((l.height_in_s(t) - h).abs() < 1e-6 * (1.0 + h), "{h}");
        }
    }

    #[test]
    fn a_dip_meets_its_anchor_and_respects_the_limits() {
        let l = lim();
        let anchors = [
            point(20_000.0, 7800.0, 7400.0, 0.0),
            point(40_000.0, 7990.0, 7850.0, 0.0),
        ];
        let p = plan_profile(7850.0, 0.0, &anchors, 7995.0, &l).unwrap();
        assert!((p.at(20_000.0).0 - 7800.0).abs() < 1e-6);
        let mut prev = p.at(0.0);
        let mut top: f64 = 0.0;
        for k in 1..=4000 {
            let u = k as f64 * 10.0;
            let now = p.at(u);
            assert!(now.0 <= 7995.0 + 1e-6, "{u}: {now:?}");
            assert!(now.2.abs() <= l.accel_m_s2 + 1e-12);
            assert!(now.1.abs() <= l.rate_m_s + 1e-9);
            // Continuity of altitude and rate.
            assert!((now.0 - prev.0).abs() <= 10.0 / 15.0 * l.rate_m_s + 1e-6);
            prev = now;
            top = top.max(now.0);
        }
        assert!((top - 7995.0).abs() < 1e-6);
    }

    #[test]
    fn a_point_too_close_for_a_rest_to_rest_descent_is_passed_descending() {
        // 60 m down in 3 km: a rest-to-rest move needs 2√(60/a) = 286 s = 4.3 km.
        let l = lim();
        let anchors = [point(3000.0, 7790.0, 7300.0, 400.0)];
        assert!(l.move_time_s(60.0) * 15.0 > 3000.0);
        let p = plan_profile(7850.0, 0.0, &anchors, 7995.0, &l).unwrap();
        assert!(p.at(3000.0).0 <= 7790.0 + 1e-6, "{:?}", p.at(3000.0));
        assert!(p.at(3000.0).1 < 0.0, "still descending there");
        let without = Anchor {
            slack_s: 0.0,
            ..anchors[0]
        };
        assert!(plan_profile(7850.0, 0.0, &[without], 7995.0, &l).is_err());
    }

    #[test]
    fn anchors_too_deep_for_the_gap_are_reported() {
        let l = lim();
        let anchors = [point(500.0, 7000.0, 6990.0, 0.0)];
        assert!(plan_profile(7850.0, 0.0, &anchors, 7995.0, &l).is_err());
    }
}
