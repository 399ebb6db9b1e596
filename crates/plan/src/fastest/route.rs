//! The geometric route: the shortest connected path in the plane from the
//! start through every goal's touch region in order ([`super::connected`]),
//! around the columns the planner's world blocks at each leg's altitude
//! (inflated by a margin), turned into a flyable reference path by Dubins
//! paths of the planned turn radius through its bends.

use crate::planner::MissionProblem;

use super::connected::{shortest_connected_path, ConnectedPath, Layer};
use super::geom::{add, dist, heading, norm, scale, sub, unit, P2};
use super::goals::{disk_of, touch_candidates, touch_point_at, Disk, TouchPoint, TouchRules};
use super::path::{ReferencePath, Waypoint};
use super::raster::{ClearanceOracle, Grid, Obstacles};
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
    /// Altitude below the legs' lower end the obstacles are taken at [m].
    pub obstacle_altitude_margin_m: f64,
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

/// Plans the route.
pub fn plan_route(
    problem: &MissionProblem<'_>,
    disks: &[Disk],
    req: &RouteRequest,
    stop: &dyn Fn() -> bool,
) -> Result<Route, RouteError> {
    let env = problem.env;
    let start = [problem.initial.state.x_m, problem.initial.state.y_m];
    let grid = route_grid(problem, disks, req.cell_m);
    let n = problem.goals.len();
    let rules: Vec<TouchRules> = (0..n)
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
        .collect();
    let candidates: Vec<Vec<TouchPoint>> = (0..n)
        .map(|i| {
            touch_candidates(
                problem.goals[i],
                &disks[i],
                env,
                &rules[i],
                req.touch_spacing_m,
            )
        })
        .collect();
    for (i, c) in candidates.iter().enumerate() {
        if c.is_empty() {
            return Err(RouteError::NoTouch(i));
        }
    }
    // Leg altitudes: the lower of its two ends' highest entry altitudes.
    let top = |c: &[TouchPoint]| {
        c.iter()
            .map(|t| t.z_entry_m)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut leg_z = Vec::with_capacity(n);
    let mut prev = problem.initial.state.z_m.min(req.z_cruise_m);
    for c in &candidates {
        let here = top(c);
        leg_z.push(prev.min(here) - req.obstacle_altitude_margin_m);
        prev = here;
    }
    // One obstacle set per distinct leg altitude.
    let mut altitudes: Vec<f64> = Vec::new();
    let mut leg_obs = Vec::with_capacity(n);
    for &z in &leg_z {
        let k = altitudes
            .iter()
            .position(|&a| (a - z).abs() < 0.5)
            .unwrap_or_else(|| {
                altitudes.push(z);
                altitudes.len() - 1
            });
        leg_obs.push(k);
    }
    let free_start = vec![(start, req.obstacle_margin_m + 2.0 * grid.cell_m)];
    let mut obstacles: Vec<Obstacles<'_>> = altitudes
        .iter()
        .map(|&z| {
            let mut probe = ClearanceOracle::new(
                env,
                grid,
                z,
                req.obstacle_margin_m,
                req.forced_blocks.clone(),
                vec![],
            );
            let start_blocked = grid
                .cell_of(start)
                .is_some_and(|(i, j)| super::raster::CellOracle::blocked(&mut probe, i, j));
            let free = if start_blocked {
                free_start.clone()
            } else {
                vec![]
            };
            Obstacles::new(Box::new(ClearanceOracle::new(
                env,
                grid,
                z,
                req.obstacle_margin_m,
                req.forced_blocks.clone(),
                free,
            )))
        })
        .collect();
    // Samples: free in the raster of the leg to the goal and of the leg after it.
    let mut kept: Vec<Vec<TouchPoint>> = Vec::with_capacity(n);
    for i in 0..n {
        let mut keep = Vec::new();
        for t in &candidates[i] {
            let Some((ci, cj)) = grid.cell_of(t.p) else {
                continue;
            };
            let here = obstacles[leg_obs[i]].blocked(ci as i64, cj as i64);
            let next = i + 1 < n && obstacles[leg_obs[i + 1]].blocked(ci as i64, cj as i64);
            if !here && !next {
                keep.push(*t);
            }
        }
        if keep.is_empty() {
            return Err(RouteError::NoTouch(i));
        }
        kept.push(keep);
    }
    let layers: Vec<Layer<'_>> = (0..n)
        .map(|i| {
            let goal = problem.goals[i];
            let disk = disks[i];
            let rule = rules[i];
            Layer {
                samples: kept[i].iter().map(|t| t.p).collect(),
                inside: Box::new(move |p: P2| touch_point_at(goal, &disk, env, p, &rule).is_some()),
                obstacles: leg_obs[i],
            }
        })
        .collect();
    let connected = shortest_connected_path(start, &layers, &mut obstacles, req.max_rounds, stop)
        .ok_or(RouteError::NoPath)?;
    // Touch points and their altitudes.
    let mut touch_points = Vec::with_capacity(n);
    let mut touch_z = Vec::with_capacity(n);
    for i in 0..n {
        let p = connected.points[connected.touch[i]];
        let t = match connected.sample[i] {
            Some(k) => kept[i][k],
            None => touch_point_at(problem.goals[i], &disks[i], env, p, &rules[i]).unwrap_or(
                TouchPoint {
                    p,
                    z_entry_m: req.z_cruise_m,
                    z_floor_m: f64::NEG_INFINITY,
                },
            ),
        };
        touch_points.push(p);
        touch_z.push((t.z_entry_m, t.z_floor_m));
    }
    let (path, waypoint_of_point) = reference_path(
        &connected.points,
        problem.initial.state.psi_rad,
        req.turn_radius_m,
    )
    .ok_or(RouteError::NoPath)?;
    let touches = (0..n)
        .map(|i| {
            let w = waypoint_of_point[connected.touch[i]];
            Touch {
                s_m: path.waypoint_s_m.get(w).copied().unwrap_or(0.0),
                z_max_m: touch_z[i].0,
                z_min_m: touch_z[i].1,
            }
        })
        .collect();
    Ok(Route {
        connected,
        path,
        touches,
        touch_points,
    })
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

/// The reference path through the polyline `points` (the first is the start,
/// flown from heading `psi0`), and for each point the index of its waypoint
/// (repeated points share one).
pub fn reference_path(
    points: &[P2],
    psi0: f64,
    radius_m: f64,
) -> Option<(ReferencePath, Vec<usize>)> {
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
    let m = wp.len();
    let mut waypoints = Vec::with_capacity(m);
    for k in 0..m {
        let psi = if k == 0 {
            psi0
        } else if k + 1 == m {
            heading(sub(wp[k], wp[k - 1]))
        } else {
            bisector(sub(wp[k], wp[k - 1]), sub(wp[k + 1], wp[k]))
        };
        waypoints.push(Waypoint { p: wp[k], psi });
    }
    let path = ReferencePath::through(&waypoints, radius_m)?;
    Some((path, index))
}

/// A point `d_m` [m] along heading `psi` from `p`.
pub fn ahead(p: P2, psi: f64, d_m: f64) -> P2 {
    add(p, scale(unit(psi), d_m))
}
