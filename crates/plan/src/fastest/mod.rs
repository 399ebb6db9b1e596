//! `fastest`: the least completion time the physics allows, by a geometric
//! route, an altitude profile planned ahead, a steering law within the
//! control bounds, and repairs where the replay finds a violation
//! (`docs/PLANNER.md`, "`fastest`").
//!
//! Deterministic: the same problem and settings give the same tour.

pub mod connected;
pub mod dubins;
pub mod energy;
pub mod fly;
pub mod geom;
pub mod goals;
pub mod path;
pub mod profile;
pub mod raster;
pub mod reference;
pub mod repair;
pub mod route;
pub mod settings;
pub mod steer;

pub use settings::FastestSettings;

use std::time::Instant;

use crate::planner::{AlgorithmRun, MissionProblem, Outcome};
use crate::termination::Termination;

/// Plans the tour with the least completion time found under every
/// constraint of problem (10), with the default [`FastestSettings`].
pub fn plan_fastest(problem: &MissionProblem<'_>, term: &Termination) -> AlgorithmRun {
    plan_fastest_with(problem, term, &FastestSettings::default())
}

/// [`plan_fastest`] with given settings. The outcome is
/// [`Outcome::Feasible`] only if [`MissionProblem::feasible_or_not`] says
/// so of the tour's segments.
pub fn plan_fastest_with(
    problem: &MissionProblem<'_>,
    term: &Termination,
    settings: &FastestSettings,
) -> AlgorithmRun {
    let t0 = Instant::now();
    let settings = settings.clamped();
    let mut progress = repair::Progress {
        entered: 0,
        energy_wh: f64::NAN,
    };
    let found = repair::best_tour(problem, &settings, term, &mut progress);
    let outcome = match &found {
        Some(t) => problem.feasible_or_not(&t.segments, problem.goals.len()),
        None => repair::infeasible(problem, &progress),
    };
    let segments = found.as_ref().map_or(0, |t| t.segments.len());
    let own = AlgorithmRun {
        outcome,
        planning_time_s: t0.elapsed().as_secs_f64(),
        vertices: segments,
    };
    if matches!(own.outcome, Outcome::Feasible(_)) || !settings.fallback_to_trees || term.reached()
    {
        return own;
    }
    let runs = problem.run_all(term);
    crate::planner::no_slower_than(own, &[&runs.rrt, &runs.rrt_star, &runs.shortened])
}
