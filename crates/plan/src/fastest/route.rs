//! The geometric route: the shortest connected path in the plane from the
//! start through every goal's touch region in order ([`super::connected`]),
//! around the columns the planner's world blocks at each leg's altitude
//! (inflated by a margin), turned into a flyable reference path by Dubins
//! paths of the planned turn radius through its bends.

use std::collections::HashSet;

use crate::planner::MissionProblem;

use super::connected::{shortest_connected_path, ConnectedPath, Layer};
use super::geom::{add, dist, heading, norm, scale, sub, unit, P2};
use super::goals::{disk_of, touch_candidates, touch_point_at, Disk, TouchPoint, TouchRules};
use super::path::{ReferencePath, Waypoint};
use super::raster::{CellOracle, ClearanceOracle, Grid, Obstacles};
use super::reference::Touch;

/// What the route is asked to respect.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteRequest {
    /// Raster cell [m].
    pub cell_m: f64,
    /// Obstacle inflation [m].
    pub obstacle_margin_m: f64,
    /// Per goal: how deep inside its disk, and below its band's top, to touch [m].
    pub goal_margins_m: Vec<(f64, f64)>,
    /// Spacing of the touch candidates [m].
    pub touch_spacing_m: f64,
    /// Cruise altitude [m].
    pub z_cruise_m: f64,
    /// Altitude below the legs' altitude the obstacles are taken at [m].
    pub obstacle_altitude_margin_m: f64,
    /// Take each leg's obstacles at the lower of its ends' entry altitudes
    /// instead of the cruise altitude.
    pub low_legs: bool,
    /// Disks the repair blocked: (centre, radius) [m].
    pub forced_blocks: Vec<(P2, f64)>,
    /// Turn radius of the reference path [m].
    pub turn_radius_m: f64,
    /// Rounds of constraint generation.
    pub max_rounds: usize,
}

/// A route: the polyline, its reference path and where it touches each goal.
#[derive(Debug, Clone)]
pub struct Route {
    /// The connected path.
    pub connected: ConnectedPath,
    /// The flyable path.
    pub path: ReferencePath,
    /// Per goal: arc length, highest and lowest altitude there.
    pub touches: Vec<Touch>,
    /// Per goal: the touching point [m].
    pub touch_points: Vec<P2>,
}

/// Why no route.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RouteError {
    /// A goal has no bounding box (its disk is unknown).
    UnknownGoal(usize),
    /// No touch point of this goal is reachable.
    NoTouch(usize),
    /// No connected path exists.
    NoPath,
}

/// The horizontal disks of the goals.
pub fn goal_disks(problem: &MissionProblem<'_>) -> Result<Vec<Disk>, RouteError> {
    problem
        .goals
        .iter()
        .enumerate()
        .map(|(i, g)| disk_of(*g).ok_or(RouteError::UnknownGoal(i)))
        .collect()
}

/// The raster the route uses: the trees' sample box (the terrain in a
/// mission) joined with the start and the goals' disks.
pub fn route_grid(problem: &MissionProblem<'_>, disks: &[Disk], cell_m: f64) -> Grid {
    let b = &problem.settings.sample_box;
    let s = problem.initial.state;
    let (mut x0, mut x1, mut y0, mut y1) = (b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m);
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite() && x1 > x0 && y1 > y0)
    {
        (x0, x1, y0, y1) = (s.x_m, s.x_m, s.y_m, s.y_m);
    }
    x0 = x0.min(s.x_m);
    x1 = x1.max(s.x_m);
    y0 = y0.min(s.y_m);
    y1 = y1.max(s.y_m);
    for d in disks {
        x0 = x0.min(d.centre[0] - d.radius_m);
        x1 = x1.max(d.centre[0] + d.radius_m);
        y0 = y0.min(d.centre[1] - d.radius_m);
        y1 = y1.max(d.centre[1] + d.radius_m);
    }
    Grid::covering(x0, x1, y0, y1, cell_m)
}

/// Plans the route: each goal's touch candidates that are free in the
/// rasters of the legs to and from it, the shortest connected path through
/// them around each leg's obstacles, and the reference path through its
/// points with the touches on it.
pub fn plan_route(
    problem: &MissionProblem<'_>,
    disks: &[Disk],
    req: &RouteRequest,
    stop: &dyn Fn() -> bool,
) -> Result<Route, RouteError> {
    let plan = RoutePlan {
        problem,
        disks,
        req,
        start: [problem.initial.state.x_m, problem.initial.state.y_m],
        grid: route_grid(problem, disks, req.cell_m),
        rules: touch_rules(req, problem.goals.len()),
    };
    let candidates = plan.candidates()?;
    let mut legs = plan.leg_obstacles(&candidates);
    let kept = plan.free_candidates(&candidates, &mut legs)?;
    let layers = plan.layers(&kept, &legs);
    let connected =
        shortest_connected_path(plan.start, &layers, &mut legs.sets, req.max_rounds, stop)
            .ok_or(RouteError::NoPath)?;
    let touch_points: Vec<P2> = connected
        .touch
        .iter()
        .map(|&k| connected.points[k])
        .collect();
    let touch_z = plan.touch_altitudes(&connected, &kept);
    let (path, waypoint_of_point) = plan.flyable(&connected, &mut legs)?;
    let touches = touch_z
        .iter()
        .zip(&connected.touch)
        .map(|(&(z_max_m, z_min_m), &k)| Touch {
            s_m: path
                .waypoint_s_m
                .get(waypoint_of_point[k])
                .copied()
                .unwrap_or(0.0),
            z_max_m,
            z_min_m,
        })
        .collect();
    Ok(Route {
        connected,
        path,
        touches,
        touch_points,
    })
}

/// Per goal: how its touch points are chosen.
fn touch_rules(req: &RouteRequest, n: usize) -> Vec<TouchRules> {
    (0..n)
        .map(|i| {
            let (h, v) = req.goal_margins_m.get(i).copied().unwrap_or((60.0, 8.0));
            TouchRules {
                horizontal_margin_m: h,
                vertical_margin_m: v,
                z_cruise_m: req.z_cruise_m,
                clearance_below_m: 25.0,
                clearance_around_m: 100.0,
            }
        })
        .collect()
}

/// What the steps of [`plan_route`] share.
struct RoutePlan<'p, 'a> {
    problem: &'p MissionProblem<'a>,
    disks: &'p [Disk],
    req: &'p RouteRequest,
    /// The start in the plane [m].
    start: P2,
    grid: Grid,
    /// Per goal.
    rules: Vec<TouchRules>,
}

/// The obstacle sets of the legs: one per distinct leg altitude.
struct LegObstacles<'a> {
    sets: Vec<Obstacles<'a>>,
    /// Per leg: the index of its set.
    of_leg: Vec<usize>,
}

impl<'a> LegObstacles<'a> {
    /// The obstacles of leg `i`.
    fn of(&mut self, i: usize) -> &mut Obstacles<'a> {
        &mut self.sets[self.of_leg[i]]
    }
}

impl<'a> RoutePlan<'_, 'a> {
    /// Per goal, its touch candidates; none for a goal is an error.
    fn candidates(&self) -> Result<Vec<Vec<TouchPoint>>, RouteError> {
        let goals = &self.problem.goals;
        let candidates: Vec<Vec<TouchPoint>> = (0..goals.len())
            .map(|i| {
                touch_candidates(
                    goals[i],
                    &self.disks[i],
                    self.problem.env,
                    &self.rules[i],
                    self.req.touch_spacing_m,
                )
            })
            .collect();
        match candidates.iter().position(|c| c.is_empty()) {
            Some(i) => Err(RouteError::NoTouch(i)),
            None => Ok(candidates),
        }
    }

    /// Per leg, the altitude its obstacles are taken at: under the cruise
    /// (where the profile flies between the dips), or with `low_legs` under
    /// the lower of the leg's two ends' highest entry altitudes. Where the
    /// profile is lower than the cruise near a dip, the caller checks the
    /// path at the profile's altitude and blocks what it hits.
    fn leg_altitudes(&self, candidates: &[Vec<TouchPoint>]) -> Vec<f64> {
        let req = self.req;
        let top = |c: &[TouchPoint]| {
            c.iter()
                .map(|t| t.z_entry_m)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let mut leg_z = Vec::with_capacity(candidates.len());
        let mut prev = self.problem.initial.state.z_m.min(req.z_cruise_m);
        for c in candidates {
            let here = top(c);
            let z = if req.low_legs {
                prev.min(here)
            } else {
                req.z_cruise_m
            };
            leg_z.push(z - req.obstacle_altitude_margin_m);
            prev = here;
        }
        leg_z
    }

    /// One obstacle set per distinct leg altitude.
    fn leg_obstacles(&self, candidates: &[Vec<TouchPoint>]) -> LegObstacles<'a> {
        let mut altitudes: Vec<f64> = Vec::new();
        let mut of_leg = Vec::with_capacity(candidates.len());
        for z in self.leg_altitudes(candidates) {
            let k = altitudes
                .iter()
                .position(|&a| (a - z).abs() < 0.5)
                .unwrap_or_else(|| {
                    altitudes.push(z);
                    altitudes.len() - 1
                });
            of_leg.push(k);
        }
        LegObstacles {
            sets: altitudes.iter().map(|&z| self.obstacles_at(z)).collect(),
            of_leg,
        }
    }

    /// The obstacles at altitude `z` [m], inflated, with the repair's
    /// blocks; where the start lies in them, a disk around it is freed.
    fn obstacles_at(&self, z: f64) -> Obstacles<'a> {
        let (env, grid, req) = (self.problem.env, self.grid, self.req);
        let oracle = |free: Vec<(P2, f64)>| {
            ClearanceOracle::new(
                env,
                grid,
                z,
                req.obstacle_margin_m,
                req.forced_blocks.clone(),
                free,
            )
        };
        let mut probe = oracle(vec![]);
        let start_blocked = grid
            .cell_of(self.start)
            .is_some_and(|(i, j)| CellOracle::blocked(&mut probe, i, j));
        let free = if start_blocked {
            vec![(self.start, req.obstacle_margin_m + 2.0 * grid.cell_m)]
        } else {
            vec![]
        };
        Obstacles::new(Box::new(oracle(free)))
    }

    /// Per goal, its candidates free in the raster of the leg to it and of
    /// the leg after it; none for a goal is an error.
    fn free_candidates(
        &self,
        candidates: &[Vec<TouchPoint>],
        legs: &mut LegObstacles<'_>,
    ) -> Result<Vec<Vec<TouchPoint>>, RouteError> {
        let n = candidates.len();
        let mut kept: Vec<Vec<TouchPoint>> = Vec::with_capacity(n);
        for (i, c) in candidates.iter().enumerate() {
            let mut keep = Vec::new();
            for t in c {
                let Some((ci, cj)) = self.grid.cell_of(t.p) else {
                    continue;
                };
                let here = legs.of(i).blocked(ci as i64, cj as i64);
                let next = i + 1 < n && legs.of(i + 1).blocked(ci as i64, cj as i64);
                if !here && !next {
                    keep.push(*t);
                }
            }
            if keep.is_empty() {
                return Err(RouteError::NoTouch(i));
            }
            kept.push(keep);
        }
        Ok(kept)
    }

    /// The goals as the connected path sees them: the kept candidates, and
    /// inside wherever a touch point exists.
    fn layers(&self, kept: &[Vec<TouchPoint>], legs: &LegObstacles<'_>) -> Vec<Layer<'a>> {
        let env = self.problem.env;
        kept.iter()
            .enumerate()
            .map(|(i, keep)| {
                let goal = self.problem.goals[i];
                let disk = self.disks[i];
                let rule = self.rules[i];
                Layer {
                    samples: keep.iter().map(|t| t.p).collect(),
                    inside: Box::new(move |p: P2| {
                        touch_point_at(goal, &disk, env, p, &rule).is_some()
                    }),
                    obstacles: legs.of_leg[i],
                }
            })
            .collect()
    }

    /// Per goal, the highest and lowest altitude at its touching point.
    fn touch_altitudes(
        &self,
        connected: &ConnectedPath,
        kept: &[Vec<TouchPoint>],
    ) -> Vec<(f64, f64)> {
        (0..kept.len())
            .map(|i| {
                let p = connected.points[connected.touch[i]];
                let t = match connected.sample[i] {
                    Some(k) => kept[i][k],
                    None => touch_point_at(
                        self.problem.goals[i],
                        &self.disks[i],
                        self.problem.env,
                        p,
                        &self.rules[i],
                    )
                    .unwrap_or(TouchPoint {
                        p,
                        z_entry_m: self.req.z_cruise_m,
                        z_floor_m: f64::NEG_INFINITY,
                    }),
                };
                (t.z_entry_m, t.z_floor_m)
            })
            .collect()
    }

    /// The reference path through the connected path's points, its curves
    /// clear of the uninflated obstacles of their legs, and for each point
    /// the index of its waypoint.
    fn flyable(
        &self,
        connected: &ConnectedPath,
        legs: &mut LegObstacles<'_>,
    ) -> Result<(ReferencePath, Vec<usize>), RouteError> {
        let points = &connected.points;
        let n = connected.touch.len();
        let leg_of_point = leg_of_point(connected);
        let first_point_of_wp = first_point_of_waypoint(points);
        let mut curve_blocked = |k: usize, samples: &[P2]| -> bool {
            let point = first_point_of_wp
                .get(k + 1)
                .copied()
                .unwrap_or(points.len() - 1);
            let obs = legs.of(leg_of_point[point].min(n - 1));
            samples.iter().any(|&q| obs.core_blocked_at(q))
        };
        reference_path(
            points,
            self.problem.initial.state.psi_rad,
            self.req.turn_radius_m,
            &mut curve_blocked,
        )
        .ok_or(RouteError::NoPath)
    }
}

/// The leg of each point of the connected path (a point belongs to the
/// leg that ends at or after it).
fn leg_of_point(connected: &ConnectedPath) -> Vec<usize> {
    let n = connected.touch.len();
    let mut leg_of_point = vec![0usize; connected.points.len()];
    let mut leg = 0usize;
    for (k, slot) in leg_of_point.iter_mut().enumerate() {
        while leg + 1 < n && connected.touch[leg] < k {
            leg += 1;
        }
        *slot = leg;
    }
    leg_of_point
}

/// For each waypoint (repeated points share one), the index of its first point.
fn first_point_of_waypoint(points: &[P2]) -> Vec<usize> {
    let mut first: Vec<usize> = Vec::new();
    for (k, p) in points.iter().enumerate() {
        if first.last().is_none_or(|&q| dist(points[q], *p) >= 1e-6) {
            first.push(k);
        }
    }
    first
}

/// Heading [rad] of the bisector of the turn from direction `a` to `b`
/// (the tangent of a curve turning through the corner).
fn bisector(a: P2, b: P2) -> f64 {
    let (na, nb) = (norm(a), norm(b));
    if na == 0.0 {
        return heading(b);
    }
    if nb == 0.0 {
        return heading(a);
    }
    let s = add(scale(a, 1.0 / na), scale(b, 1.0 / nb));
    if norm(s) < 1e-9 {
        // A reversal: the tangent is across the incoming direction.
        return heading(a) + std::f64::consts::FRAC_PI_2;
    }
    heading(s)
}

/// Offsets [rad] from the bisector tried for a waypoint's heading.
const HEADING_OFFSETS_DEG: [f64; 15] = [
    0.0, 10.0, -10.0, 20.0, -20.0, 35.0, -35.0, 50.0, -50.0, 70.0, -70.0, 90.0, -90.0, 120.0,
    -120.0,
];

/// The reference path through the polyline `points` (the first is the
/// start, flown from heading `psi0`), and for each point the index of its
/// waypoint (repeated points share one).
///
/// The heading at each waypoint is chosen by dynamic programming over a few
/// offsets from the bisector of its corner, minimising the total length of
/// the Dubins paths of radius `radius_m` [m] between consecutive waypoints;
/// a connection whose curve `blocked(k, points)` rejects (k the index of
/// its first waypoint) is left out and the choice made again, until the
/// chosen curves are all clear or no choice is (then the shortest is kept).
pub fn reference_path(
    points: &[P2],
    psi0: f64,
    radius_m: f64,
    blocked: &mut dyn FnMut(usize, &[P2]) -> bool,
) -> Option<(ReferencePath, Vec<usize>)> {
    let (wp, index) = distinct_points(points);
    if wp.is_empty() {
        return None;
    }
    let headings = Headings {
        cands: candidate_headings(&wp, psi0),
        wp,
        radius_m,
    };
    let mut banned: HashSet<(usize, usize, usize)> = HashSet::new();
    let mut fallback: Option<Vec<usize>> = None;
    for _round in 0..200 {
        let Some(choice) = headings.cheapest(&banned) else {
            break;
        };
        if fallback.is_none() {
            fallback = Some(choice.clone());
        }
        if headings.ban_blocked(&choice, &mut banned, blocked) == 0 {
            fallback = Some(choice);
            break;
        }
    }
    let choice = fallback?;
    let path = ReferencePath::through(&headings.waypoints(&choice), radius_m)?;
    Some((path, index))
}

/// The points without repeats, and for each point the index of its
/// distinct point.
fn distinct_points(points: &[P2]) -> (Vec<P2>, Vec<usize>) {
    let mut wp: Vec<P2> = Vec::with_capacity(points.len());
    let mut index = Vec::with_capacity(points.len());
    for &p in points {
        if wp.last().is_some_and(|&q| dist(p, q) < 1e-6) {
            index.push(wp.len() - 1);
        } else {
            wp.push(p);
            index.push(wp.len() - 1);
        }
    }
    (wp, index)
}

/// Candidate headings per waypoint: `psi0` at the first, elsewhere the
/// offsets from the bisector of its corner (from the last leg's direction
/// at the last).
fn candidate_headings(wp: &[P2], psi0: f64) -> Vec<Vec<f64>> {
    let m = wp.len();
    (0..m)
        .map(|k| {
            if k == 0 {
                return vec![psi0];
            }
            let base = if k + 1 == m {
                heading(sub(wp[k], wp[k - 1]))
            } else {
                bisector(sub(wp[k], wp[k - 1]), sub(wp[k + 1], wp[k]))
            };
            HEADING_OFFSETS_DEG
                .iter()
                .map(|d| base + d.to_radians())
                .collect()
        })
        .collect()
}

/// The choice of a heading per waypoint among its candidates; a choice is
/// the index of each waypoint's heading.
struct Headings {
    wp: Vec<P2>,
    cands: Vec<Vec<f64>>,
    radius_m: f64,
}

impl Headings {
    /// Length [m] of the Dubins path from waypoint `k` at its heading `a`
    /// to waypoint `k + 1` at its heading `b`.
    fn dubins_len(&self, k: usize, a: usize, b: usize) -> f64 {
        let (wp, cands) = (&self.wp, &self.cands);
        super::dubins::shortest(
            wp[k],
            cands[k][a],
            wp[k + 1],
            cands[k + 1][b],
            self.radius_m,
        )
        .map_or(f64::INFINITY, |d| d.length_m)
    }

    /// The choice of least total length without the `banned` connections
    /// `(k, a, b)` (by dynamic programming over the waypoints), or `None`
    /// when every choice uses one.
    fn cheapest(&self, banned: &HashSet<(usize, usize, usize)>) -> Option<Vec<usize>> {
        let (cands, m) = (&self.cands, self.wp.len());
        // cost[k][h], parent[k][h]
        let mut cost: Vec<Vec<f64>> = cands.iter().map(|c| vec![f64::INFINITY; c.len()]).collect();
        let mut parent: Vec<Vec<usize>> = cands.iter().map(|c| vec![usize::MAX; c.len()]).collect();
        cost[0][0] = 0.0;
        for k in 0..m - 1 {
            for a in 0..cands[k].len() {
                if !cost[k][a].is_finite() {
                    continue;
                }
                for b in 0..cands[k + 1].len() {
                    if banned.contains(&(k, a, b)) {
                        continue;
                    }
                    let c = cost[k][a] + self.dubins_len(k, a, b);
                    if c < cost[k + 1][b] {
                        cost[k + 1][b] = c;
                        parent[k + 1][b] = a;
                    }
                }
            }
        }
        let (best_h, best) = cost[m - 1]
            .iter()
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(y.1))?;
        if !best.is_finite() {
            return None;
        }
        let mut choice = vec![0usize; m];
        choice[m - 1] = best_h;
        for k in (1..m).rev() {
            choice[k - 1] = parent[k][choice[k]];
        }
        Some(choice)
    }

    /// Bans each connection of `choice` whose curve `blocked(k, samples)`
    /// rejects; returns how many it banned.
    fn ban_blocked(
        &self,
        choice: &[usize],
        banned: &mut HashSet<(usize, usize, usize)>,
        blocked: &mut dyn FnMut(usize, &[P2]) -> bool,
    ) -> usize {
        let waypoints = self.waypoints(choice);
        let mut count = 0;
        for (k, w) in waypoints.windows(2).enumerate() {
            let Some(piece) = ReferencePath::through(w, self.radius_m) else {
                continue;
            };
            let samples = super::path::sample_points(&piece, 15.0);
            if blocked(k, &samples) {
                banned.insert((k, choice[k], choice[k + 1]));
                count += 1;
            }
        }
        count
    }

    /// The waypoints at the headings of `choice`.
    fn waypoints(&self, choice: &[usize]) -> Vec<Waypoint> {
        (0..self.wp.len())
            .map(|k| Waypoint {
                p: self.wp[k],
                psi: self.cands[k][choice[k]],
            })
            .collect()
    }
}

/// A point `d_m` [m] along heading `psi` from `p`.
pub fn ahead(p: P2, psi: f64, d_m: f64) -> P2 {
    add(p, scale(unit(psi), d_m))
}
