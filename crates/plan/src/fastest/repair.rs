//! Attempts and repairs: plan the route and the profile, fly them, and where
//! the flight fails, repair and fly again — a collision blocks the place and
//! re-routes, a missed goal is touched deeper, a ceiling overshoot lowers the
//! cruise, an energy shortfall inserts a loiter where circling charges, a
//! profile that cannot descend in time gets a circle of extra travel. A
//! flight that completes is then shortened by trimming each loiter to the
//! fewest circles that still complete. Several variants of the settings are
//! tried and the tour that completes first is kept.

use solar_uav_model::kinematics::heading_rate_rad_s;

use crate::flight::EdgeViolation;
use crate::planner::{MissionProblem, Outcome};
use crate::termination::Termination;
use crate::tour::Segment;

use super::energy::{circling_net_power_w, loiter_bank_rad, loiter_for, LoiterRules};
use super::fly::{fly, Failure, Flight, FlyOptions};
use super::goals::Disk;
use super::profile::{ProfileError, VerticalLimits};
use super::reference::{Loiter, Reference, Vertical};
use super::route::{goal_disks, plan_route, route_grid, Route, RouteRequest};
use super::settings::FastestSettings;
use super::steer::{Gains, Limits};

/// A completed flight.
#[derive(Debug, Clone)]
pub struct Tour {
    /// Its segments.
    pub segments: Vec<Segment>,
    /// Completion time [s].
    pub completion_s: f64,
    /// Loiters flown.
    pub loiters: Vec<Loiter>,
    /// The route's polyline length [m].
    pub route_length_m: f64,
}

/// The constants of a problem the attempts share.
struct Setup {
    disks: Vec<Disk>,
    speed: f64,
    phi_max: f64,
    mu_max: f64,
    r_min: f64,
}

fn setup(problem: &MissionProblem<'_>) -> Option<Setup> {
    let disks = goal_disks(problem).ok()?;
    let m = problem.model;
    let speed = m.physics.airframe.speed_m_s;
    let phi_max = m
        .controls
        .iter()
        .map(|c| c.phi_rad.abs())
        .fold(0.0, f64::max);
    let mu_max = m.physics.mu_max_rad_s.abs();
    let omega = heading_rate_rad_s(phi_max, speed);
    if !(speed > 0.0 && phi_max > 0.0 && mu_max > 0.0 && omega > 0.0 && speed.is_finite()) {
        return None;
    }
    Some(Setup {
        disks,
        speed,
        phi_max,
        mu_max,
        r_min: speed / omega,
    })
}

/// Variants of the settings tried in turn: as given, with gentler turns,
/// deeper touches and each leg's obstacles taken at its low end, with a
/// faster altitude profile, with tighter turns and shallower touches.
fn variants(s: &FastestSettings) -> Vec<FastestSettings> {
    let mut out = vec![s.clone()];
    out.push(FastestSettings {
        turn_radius_factor: (s.turn_radius_factor * 1.15).max(1.3),
        goal_margin_m: s.goal_margin_m + 60.0,
        obstacle_margin_m: s.obstacle_margin_m + 100.0,
        low_legs: true,
        ..s.clone()
    });
    out.push(FastestSettings {
        vertical_accel_fraction: 0.95f64.max(s.vertical_accel_fraction),
        ..s.clone()
    });
    out.push(FastestSettings {
        turn_radius_factor: (s.turn_radius_factor * 0.94).max(1.05),
        goal_margin_m: (s.goal_margin_m * 0.6).max(25.0),
        ..s.clone()
    });
    out
}

/// How far the attempts got, for the outcome when none completes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Progress {
    /// Most goals entered by one flight.
    pub entered: usize,
    /// Energy at the end of that flight [Wh].
    pub energy_wh: f64,
}

impl Progress {
    fn note(&mut self, flight: &Flight) {
        let e = flight.trace.last().map_or(f64::NAN, |t| t.energy_wh);
        if flight.entered > self.entered
            || (flight.entered == self.entered && self.energy_wh.is_nan())
        {
            self.entered = flight.entered;
            self.energy_wh = e;
        }
    }
}

/// The fastest tour over the variants, or `None`; `progress` records how
/// far the flights got.
pub fn best_tour(
    problem: &MissionProblem<'_>,
    settings: &FastestSettings,
    term: &Termination,
    progress: &mut Progress,
) -> Option<Tour> {
    let su = setup(problem)?;
    let mut best: Option<Tour> = None;
    for v in variants(settings) {
        if term.reached() {
            break;
        }
        if let Some(t) = attempt(problem, &su, &v, term, progress) {
            if best
                .as_ref()
                .is_none_or(|b| t.completion_s < b.completion_s)
            {
                best = Some(t);
            }
        }
    }
    best
}

/// The outcome when no tour was found: the leg to the first goal no flight
/// entered, and the energy at the end of the flight that got furthest.
pub fn infeasible(problem: &MissionProblem<'_>, progress: &Progress) -> Outcome {
    Outcome::Infeasible {
        failed_leg: progress.entered.min(problem.goals.len().saturating_sub(1)),
        best_energy_wh: if progress.energy_wh.is_nan() {
            problem.initial.energy_wh
        } else {
            progress.energy_wh
        },
        closest_approach_m: f64::NAN,
        leg_start: None,
    }
}

fn fly_options(problem: &MissionProblem<'_>, su: &Setup, s: &FastestSettings) -> FlyOptions {
    let m = problem.model;
    FlyOptions {
        step_s: s.step_s,
        gains: Gains {
            lateral_length_m: s.lateral_length_m,
            heading_gain_per_s: s.heading_gain_per_s,
            vertical_omega_rad_s: s.vertical_omega_rad_s,
            vertical_damping: s.vertical_damping,
        },
        limits: Limits {
            speed_m_s: su.speed,
            phi_max_rad: su.phi_max,
            mu_max_rad_s: su.mu_max,
            theta_limit_rad: 0.97 * m.physics.theta_max_rad,
            ceiling_m: m.ceiling_m - 0.3,
        },
        miss_after_m: s.miss_after_m,
        horizon_s: problem.settings.horizon_s,
    }
}

fn vertical_limits(
    problem: &MissionProblem<'_>,
    su: &Setup,
    s: &FastestSettings,
) -> VerticalLimits {
    VerticalLimits {
        accel_m_s2: s.vertical_accel_fraction * su.speed * su.mu_max,
        rate_m_s: su.speed * (s.theta_fraction * problem.model.physics.theta_max_rad).sin(),
        speed_m_s: su.speed,
    }
}

/// The cruise altitude: under the ceiling, or without one the highest of the
/// start, the cloud top and the goals' centres.
fn cruise_altitude(problem: &MissionProblem<'_>, s: &FastestSettings) -> f64 {
    let m = problem.model;
    if m.ceiling_m.is_finite() {
        return m.ceiling_m - s.cruise_below_ceiling_m;
    }
    let mut z = problem.initial.state.z_m;
    if let Some(c) = &m.physics.clouds {
        z = z.max(c.z_up_m + 20.0);
    }
    z
}

/// What the repairs of one attempt have changed so far.
struct Repairs {
    /// Per goal: how deep inside its disk, and below its band's top, to touch [m].
    margins: Vec<(f64, f64)>,
    /// Disks blocked: (centre, radius) [m].
    forced: Vec<([f64; 2], f64)>,
    loiters: Vec<Loiter>,
    /// Cruise altitude [m].
    z_cruise: f64,
    /// The route, `None` once a repair asks for a new one.
    route: Option<Route>,
}

/// The constants of one attempt with settings `s`.
struct Attempt<'p, 'a> {
    problem: &'p MissionProblem<'a>,
    s: &'p FastestSettings,
    term: &'p Termination,
    opts: FlyOptions,
    vlim: VerticalLimits,
    /// Raster cell of the route [m].
    cell: f64,
    loiter_rules: LoiterRules,
    /// Initial altitude [m].
    z0: f64,
    /// Initial vertical speed [m/s].
    zdot0: f64,
    /// Turn radius of the route [m].
    turn_radius_m: f64,
}

/// One attempt with settings `s`: repairs until a flight completes.
fn attempt(
    problem: &MissionProblem<'_>,
    su: &Setup,
    s: &FastestSettings,
    term: &Termination,
    progress: &mut Progress,
) -> Option<Tour> {
    let n = problem.goals.len();
    if n == 0 {
        return None;
    }
    let at = Attempt::new(problem, su, s, term);
    let mut st = Repairs {
        margins: vec![(s.goal_margin_m, s.goal_altitude_margin_m); n],
        forced: Vec::new(),
        loiters: Vec::new(),
        z_cruise: cruise_altitude(problem, s),
        route: None,
    };
    let stop = || term.reached();
    let mut last_failure: Option<(u8, [f64; 2])> = None;
    for _ in 0..s.max_repairs {
        if term.reached() {
            return None;
        }
        if st.route.is_none() {
            let req = at.route_request(&st);
            st.route = Some(plan_route(problem, &su.disks, &req, &stop).ok()?);
        }
        let route = st.route.as_ref()?;
        let reference = match at.reference(route, st.loiters.clone(), st.z_cruise) {
            Ok(r) => r,
            Err(e) => {
                at.extra_circle(route, &mut st.loiters, st.z_cruise, e)?;
                continue;
            }
        };
        if at.block_uncleared(&mut st, &reference)? {
            continue;
        }
        let flight = fly(problem, &reference, &at.opts, term);
        progress.note(&flight);
        if let Some(t) = flight.completion_s {
            let route = st.route.as_ref()?;
            let mut tour = Tour {
                segments: flight.segments,
                completion_s: t,
                loiters: st.loiters.clone(),
                route_length_m: route.connected.length_m,
            };
            at.trim_loiters(&mut tour, route, st.z_cruise);
            return Some(tour);
        }
        // The same failure at the same place twice: the repair did not help.
        let signature = signature(&flight.failure);
        if let (Some((k0, p0)), Some((k1, p1))) = (last_failure, signature) {
            if k0 == k1 && k1 != 0 && super::geom::dist(p0, p1) < 30.0 {
                return None;
            }
        }
        last_failure = signature;
        at.repair(&mut st, &reference, &flight)?;
    }
    None
}

/// What failed and where, to tell a repeated failure.
fn signature(failure: &Option<Failure>) -> Option<(u8, [f64; 2])> {
    match failure {
        Some(Failure::Violation {
            violation, state, ..
        }) => {
            let kind = match violation {
                EdgeViolation::Energy { .. } => 0u8,
                EdgeViolation::Collision { .. } => 1,
                EdgeViolation::Ceiling { .. } => 2,
                EdgeViolation::PitchBound => 3,
            };
            Some((kind, [state.x_m, state.y_m]))
        }
        Some(Failure::Missed { goal, state }) => Some((
            10u8.saturating_add((*goal).min(200) as u8),
            [state.x_m, state.y_m],
        )),
        _ => None,
    }
}

impl<'p, 'a> Attempt<'p, 'a> {
    fn new(
        problem: &'p MissionProblem<'a>,
        su: &Setup,
        s: &'p FastestSettings,
        term: &'p Termination,
    ) -> Self {
        let cell = if s.route_cell_m > 0.0 {
            s.route_cell_m
        } else {
            let g = route_grid(problem, &su.disks, 1.0);
            ((g.ni.max(g.nj) as f64) / 500.0).clamp(40.0, 250.0)
        };
        Attempt {
            problem,
            s,
            term,
            opts: fly_options(problem, su, s),
            vlim: vertical_limits(problem, su, s),
            cell,
            loiter_rules: LoiterRules {
                bank_rad: loiter_bank_rad(su.phi_max, su.speed, s.loiter_radius_factor),
                min_net_w: s.loiter_min_net_w,
                max_circles: s.loiter_max_circles,
                clearance_below_m: 20.0,
            },
            z0: problem.initial.state.z_m,
            zdot0: su.speed * problem.initial.state.theta_rad.sin(),
            turn_radius_m: s.turn_radius_factor * su.r_min,
        }
    }

    fn route_request(&self, st: &Repairs) -> RouteRequest {
        let s = self.s;
        RouteRequest {
            cell_m: self.cell,
            obstacle_margin_m: s.obstacle_margin_m,
            goal_margins_m: st.margins.clone(),
            touch_spacing_m: s.touch_spacing_m,
            z_cruise_m: st.z_cruise,
            obstacle_altitude_margin_m: s.obstacle_altitude_margin_m,
            low_legs: s.low_legs,
            forced_blocks: st.forced.clone(),
            turn_radius_m: self.turn_radius_m,
            max_rounds: s.max_route_rounds,
        }
    }

    /// The reference along `route` with `loiters` and the cruise `z_cruise` [m].
    fn reference(
        &self,
        route: &Route,
        loiters: Vec<Loiter>,
        z_cruise: f64,
    ) -> Result<Reference, ProfileError> {
        let vertical = Vertical {
            z0_m: self.z0,
            zdot0_m_s: self.zdot0,
            z_cruise_m: z_cruise,
            limits: self.vlim,
        };
        Reference::new(
            route.path.clone(),
            route.touches.clone(),
            loiters,
            &vertical,
        )
    }

    /// Too little travel to change altitude: a circle of extra travel at the
    /// gap's start, to the side where circling is clear of the terrain
    /// (`None` past 64 loiters).
    fn extra_circle(
        &self,
        route: &Route,
        loiters: &mut Vec<Loiter>,
        z_cruise: f64,
        e: ProfileError,
    ) -> Option<()> {
        let (problem, bank) = (self.problem, self.loiter_rules.bank_rad);
        let s_gap = Reference::s_at_u(loiters, self.vlim.speed_m_s, e.gap_start_u_m) + 20.0;
        let (p, psi, _) = route.path.at(s_gap);
        let z_probe = route
            .touches
            .iter()
            .map(|t| t.z_max_m)
            .fold(z_cruise, f64::min);
        let probe = solar_uav_model::kinematics::State {
            x_m: p[0],
            y_m: p[1],
            z_m: z_probe,
            theta_rad: 0.0,
            psi_rad: psi,
        };
        let left_clear =
            circling_net_power_w(problem.model, problem.env, &probe, bank, 0.0, 20.0).1;
        let phi = if left_clear { bank } else { -bank };
        if loiters.len() > 64 {
            return None;
        }
        loiters.push(Loiter {
            s_m: s_gap,
            circles: 1,
            phi_rad: phi,
        });
        Some(())
    }

    /// The path at the profile's altitude: blocks where it is not clear
    /// (near a dip) and drops the route. `Some(true)` when it blocked
    /// something, `None` past 200 blocks.
    fn block_uncleared(&self, st: &mut Repairs, reference: &Reference) -> Option<bool> {
        let s = self.s;
        let hits = uncleared(
            self.problem,
            reference,
            s.obstacle_altitude_margin_m,
            s.obstacle_margin_m,
        );
        if hits.is_empty() {
            return Some(false);
        }
        if st.forced.len() > 200 {
            return None;
        }
        let r = s.obstacle_margin_m + 2.0 * self.cell;
        for p in hits {
            if !st
                .forced
                .iter()
                .any(|(q, _)| super::geom::dist(*q, p) < 0.5 * r)
            {
                st.forced.push((p, r));
            }
        }
        st.route = None;
        st.loiters.clear();
        Some(true)
    }

    /// The repair of the flight's failure; `None` where there is none.
    fn repair(&self, st: &mut Repairs, reference: &Reference, flight: &Flight) -> Option<()> {
        match flight.failure {
            Some(Failure::Violation {
                violation, state, ..
            }) => match violation {
                EdgeViolation::Energy { .. } => {
                    let l = loiter_for(
                        self.problem,
                        reference,
                        flight,
                        st.z_cruise,
                        &self.loiter_rules,
                    )?;
                    if st.loiters.len() > 64 {
                        return None;
                    }
                    st.loiters.push(l);
                }
                EdgeViolation::Collision { .. } => {
                    if st.forced.len() > 40 {
                        return None;
                    }
                    st.forced.push((
                        [state.x_m, state.y_m],
                        self.s.obstacle_margin_m + 2.0 * self.cell,
                    ));
                    st.route = None;
                    // Loiters are placed on the path by arc length: a new route moves them.
                    st.loiters.clear();
                }
                EdgeViolation::Ceiling { .. } => {
                    st.z_cruise -= 3.0;
                    st.route = None;
                }
                EdgeViolation::PitchBound => return None,
            },
            Some(Failure::Missed { goal, .. }) => {
                let m = &mut st.margins[goal];
                m.0 += 50.0;
                m.1 += 5.0;
                st.route = None;
            }
            Some(Failure::Horizon) | Some(Failure::Stopped) | None => return None,
        }
        Some(())
    }

    /// Trims every loiter to the fewest circles (possibly none) with which
    /// the flight still completes, last loiter first, by bisection on its
    /// number of circles.
    fn trim_loiters(&self, tour: &mut Tour, route: &Route, z_cruise: f64) {
        let term = self.term;
        let try_fly = |loiters: &[Loiter]| -> Option<(Vec<Segment>, f64)> {
            let kept: Vec<Loiter> = loiters.iter().copied().filter(|l| l.circles > 0).collect();
            let r = self.reference(route, kept, z_cruise).ok()?;
            let f = fly(self.problem, &r, &self.opts, term);
            f.completion_s.map(|t| (f.segments, t))
        };
        for k in (0..tour.loiters.len()).rev() {
            if term.reached() {
                break;
            }
            let (mut lo, mut hi) = (0u32, tour.loiters[k].circles);
            // Invariant: `hi` circles complete.
            while lo < hi && !term.reached() {
                let mid = lo + (hi - lo) / 2;
                let mut trial = tour.loiters.clone();
                trial[k].circles = mid;
                match try_fly(&trial) {
                    Some((segs, t)) => {
                        hi = mid;
                        if t < tour.completion_s {
                            tour.segments = segs;
                            tour.completion_s = t;
                        }
                    }
                    None => lo = mid + 1,
                }
            }
            tour.loiters[k].circles = hi;
        }
        tour.loiters.retain(|l| l.circles > 0);
    }
}

/// Points of the reference path (every 25 m, at least `spacing_m` apart)
/// where the world is not clear `margin_m` under the profile's altitude.
fn uncleared(
    problem: &MissionProblem<'_>,
    reference: &Reference,
    margin_m: f64,
    spacing_m: f64,
) -> Vec<[f64; 2]> {
    let total = reference.path.length_m();
    let n = ((total / 25.0).ceil() as usize).clamp(1, 4_000_000);
    let mut out: Vec<[f64; 2]> = Vec::new();
    for k in 0..=n {
        let s = total * k as f64 / n as f64;
        let (p, _, _) = reference.path.at(s);
        let (z, _, _) = reference.profile.at(reference.u_at_s(s));
        if !problem.env.is_clear(p[0], p[1], z - margin_m)
            && out
                .last()
                .is_none_or(|q| super::geom::dist(*q, p) >= spacing_m)
        {
            out.push(p);
        }
    }
    out
}
