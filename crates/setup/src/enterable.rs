//! That every neighbourhood (a site's or the depot's) can be entered at all
//! without coming closer than d_s to the terrain or passing the ceiling,
//! checked before planning on the planner's own clearance map.

use solar_uav_scenario::limits::MAX_COORDINATE_M;
use solar_uav_scenario::{Scenario, ScenarioError, Shown};
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};

use solar_uav_plan::planner::NeighbourhoodGoal;
use solar_uav_world::clearance::ClearanceMap;

use crate::world::ResolvedSite;

/// Largest number of grid points examined per neighbourhood by
/// [`check_goals_enterable`] (along each axis).
pub const ENTERABLE_CHECK_POINTS_PER_AXIS: f64 = 512.0;

/// The altitude interval [m] of `n` above the horizontal point at distance
/// `rho` [m] from its site, or `None` if the point is outside its footprint.
fn vertical_extent_m(n: &Neighbourhood, rho: f64) -> Option<(f64, f64)> {
    let z = n.site_m[2];
    match n.shape {
        NeighbourhoodShape::Cylinder { radius_m, height_m } => {
            (rho <= radius_m).then_some((z, z + height_m))
        }
        NeighbourhoodShape::Sphere { radius_m } => {
            let h2 = radius_m * radius_m - rho * rho;
            (h2 >= 0.0).then(|| (z - h2.sqrt(), z + h2.sqrt()))
        }
    }
}

/// How much altitude a neighbourhood lacks to be enterable [m]: at each grid
/// point of its footprint inside the terrain, the lowest altitude the planner
/// may fly at (its clearance map for d_s + V·Δt/2, and the neighbourhood's
/// bottom) minus the highest it may reach there (the neighbourhood's top and
/// the ceiling); the least over the points. ≤ 0 means enterable. `None` if
/// no grid point of the footprint lies inside the terrain.
pub fn enterable_shortfall_m(map: &ClearanceMap, ceiling: f64, n: &Neighbourhood) -> Option<f64> {
    let (ball_centre, ball_radius) = n.bounding_ball();
    let r = ball_radius.min(MAX_COORDINATE_M);
    let step = map
        .map_cell_size_m()
        .max(2.0 * r / ENTERABLE_CHECK_POINTS_PER_AXIS);
    let steps = (r / step).floor() as i64;
    let mut best: Option<f64> = None;
    for j in -steps..=steps {
        for i in -steps..=steps {
            let (dx, dy) = (i as f64 * step, j as f64 * step);
            let (x, y) = (ball_centre[0] + dx, ball_centre[1] + dy);
            let rho = (x - n.site_m[0]).hypot(y - n.site_m[1]);
            let Some((lo, hi)) = vertical_extent_m(n, rho) else {
                continue;
            };
            let Some(safe) = map.minimum_safe_altitude_m(x, y) else {
                continue;
            };
            let shortfall = lo.max(safe) - hi.min(ceiling);
            if shortfall <= 0.0 {
                return Some(shortfall);
            }
            best = Some(best.map_or(shortfall, |b: f64| b.min(shortfall)));
        }
    }
    best
}

/// The goals of a planning problem as the enterable check needs them.
pub struct Goals<'a> {
    /// The planner's clearance map (for d_s + V·Δt/2).
    pub clearance: &'a ClearanceMap,
    /// The planner's ceiling [m].
    pub ceiling_m: f64,
    /// The goals in visiting order, the depot's last.
    pub goals: &'a [NeighbourhoodGoal],
    /// The sites in visiting order (one fewer than the goals).
    pub ordered_sites: &'a [ResolvedSite],
}

/// Refuses a scenario with a neighbourhood (a site's or the depot's) that
/// cannot be entered without coming closer than d_s to the terrain or
/// passing the ceiling, before any tree is grown.
pub fn check_goals_enterable(g: &Goals, s: &Scenario, file: &str) -> Result<(), ScenarioError> {
    let d_s = s.mission.safety_distance_m;
    let inflated = g.clearance.safety_distance_m();
    for (k, goal) in g.goals.iter().enumerate() {
        let n = &goal.0;
        let shortfall = enterable_shortfall_m(g.clearance, g.ceiling_m, n);
        if shortfall.is_some_and(|m| m <= 0.0) {
            continue;
        }
        let field = match g.ordered_sites.get(k) {
            Some(o) => {
                let i = s.sites.iter().position(|site| site.name == o.name);
                format!("sites[{}] ({:?})", i.unwrap_or(k), o.name)
            }
            None => "mission.depot".to_string(),
        };
        // Rounded to the centimetre for the person reading it.
        let value = format!(
            "({:.2}, {:.2}, {:.2})",
            n.site_m[0], n.site_m[1], n.site_m[2]
        );
        let why = match shortfall {
            None => "no point of it lies over the terrain".to_string(),
            Some(m) => format!(
                "everywhere in it the altitude the planner needs to keep d_s (its clearance map proves {inflated:.1} m) is at least {m:.1} m above the neighbourhood's top or the ceiling (mission.ceiling_m = {})",
                Shown(s.mission.ceiling_m)
            ),
        };
        return Err(ScenarioError::value(
            file,
            &field,
            value,
            format!(
                "a neighbourhood that can be entered without coming closer than d_s = {d_s} m to the terrain; {why} (raise the site's z_m, enlarge neighbourhood.radius_m or height_m, or raise the ceiling)"
            ),
        ));
    }
    Ok(())
}
