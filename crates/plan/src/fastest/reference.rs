//! The reference a tour is flown against: the planar path, where on it each
//! goal is touched and at what altitude, the loiters, and the altitude
//! profile over the reference travel `u` (the path's arc length plus `V`
//! times the loiter time before it).

use solar_uav_model::STANDARD_GRAVITY_M_S2;

use super::path::ReferencePath;
use super::profile::{plan_profile, Anchor, Profile, ProfileError, VerticalLimits};

/// How long [s] the profile's low point may lie before or after a touching
/// point ([`Anchor::slack_s`]).
pub const TOUCH_SLACK_S: f64 = 400.0;

/// A loiter: whole circles flown from the point of the path at `s_m`. It
/// only adds travel: the altitude profile decides what altitude the circles
/// are flown at (the cruise, between dips, where the sun is best).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loiter {
    /// Where on the path [m of arc length].
    pub s_m: f64,
    /// Number of circles.
    pub circles: u32,
    /// Bank [rad], signed: positive circles to the left.
    pub phi_rad: f64,
}

impl Loiter {
    /// Duration of one circle [s]: `2π V / (g tan |φ|)`.
    pub fn circle_s(&self, speed_m_s: f64) -> f64 {
        std::f64::consts::TAU * speed_m_s / (STANDARD_GRAVITY_M_S2 * self.phi_rad.abs().tan())
    }
    /// Duration of the loiter [s].
    pub fn duration_s(&self, speed_m_s: f64) -> f64 {
        self.circles as f64 * self.circle_s(speed_m_s)
    }
}

/// Where the reference touches one goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Arc length of the touching point [m].
    pub s_m: f64,
    /// Highest altitude there [m].
    pub z_max_m: f64,
    /// Lowest altitude there [m].
    pub z_min_m: f64,
}

/// Path, touches, loiters and profile.
#[derive(Debug, Clone)]
pub struct Reference {
    /// The planar path.
    pub path: ReferencePath,
    /// One per goal, in order.
    pub touches: Vec<Touch>,
    /// Sorted by `s_m`.
    pub loiters: Vec<Loiter>,
    /// The altitude profile over u.
    pub profile: Profile,
    /// Cruise altitude [m].
    pub z_cruise_m: f64,
    /// V [m/s].
    pub speed_m_s: f64,
}

/// Where the altitude profile starts and what bounds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertical {
    /// Initial altitude [m].
    pub z0_m: f64,
    /// Initial vertical speed [m/s].
    pub zdot0_m_s: f64,
    /// Cruise altitude [m], the highest the profile plans.
    pub z_cruise_m: f64,
    /// The vertical limits the plan uses.
    pub limits: VerticalLimits,
}

impl Reference {
    /// Builds the profile for `path`, `touches` and `loiters` from the
    /// initial altitude and vertical speed of `vertical`, within its limits.
    pub fn new(
        path: ReferencePath,
        touches: Vec<Touch>,
        mut loiters: Vec<Loiter>,
        vertical: &Vertical,
    ) -> Result<Reference, ProfileError> {
        loiters.sort_by(|a, b| a.s_m.total_cmp(&b.s_m));
        let lim = &vertical.limits;
        let z_cruise_m = vertical.z_cruise_m;
        let speed = lim.speed_m_s;
        let u_of = |s: f64| -> f64 {
            s + loiters
                .iter()
                .filter(|l| l.s_m < s)
                .map(|l| speed * l.duration_s(speed))
                .sum::<f64>()
        };
        // One anchor per touching point, at its travel.
        let mut anchors: Vec<Anchor> = touches
            .iter()
            .map(|t| {
                let u = u_of(t.s_m);
                Anchor {
                    u_start_m: u,
                    u_end_m: u,
                    z_max_m: t.z_max_m,
                    z_min_m: t.z_min_m,
                    slack_s: TOUCH_SLACK_S,
                }
            })
            .collect();
        anchors.sort_by(|a, b| a.u_start_m.total_cmp(&b.u_start_m));
        // Goals touched at the same point share one anchor.
        let mut merged: Vec<Anchor> = Vec::new();
        for a in anchors {
            if let Some(last) = merged.last_mut() {
                if a.u_start_m <= last.u_end_m + 1e-6 {
                    last.u_end_m = last.u_end_m.max(a.u_end_m);
                    last.z_max_m = last.z_max_m.min(a.z_max_m);
                    last.z_min_m = last.z_min_m.max(a.z_min_m);
                    last.slack_s = 0.0;
                    continue;
                }
            }
            merged.push(a);
        }
        let profile = plan_profile(vertical.z0_m, vertical.zdot0_m_s, &merged, z_cruise_m, lim)?;
        Ok(Reference {
            path,
            touches,
            loiters,
            profile,
            z_cruise_m,
            speed_m_s: speed,
        })
    }

    /// Arc length [m] where the reference travel is `u_m` (inside a loiter: its point).
    pub fn s_at_u(loiters: &[Loiter], speed_m_s: f64, u_m: f64) -> f64 {
        let mut sorted: Vec<&Loiter> = loiters.iter().collect();
        sorted.sort_by(|a, b| a.s_m.total_cmp(&b.s_m));
        let mut offset = 0.0;
        for l in sorted {
            let d = speed_m_s * l.duration_s(speed_m_s);
            if u_m <= l.s_m + offset {
                break;
            }
            if u_m <= l.s_m + offset + d {
                return l.s_m;
            }
            offset += d;
        }
        u_m - offset
    }

    /// Reference travel u [m] at arc length `s_m` outside a loiter.
    pub fn u_at_s(&self, s_m: f64) -> f64 {
        s_m + self
            .loiters
            .iter()
            .filter(|l| l.s_m < s_m)
            .map(|l| self.speed_m_s * l.duration_s(self.speed_m_s))
            .sum::<f64>()
    }
}
