//! `fastest` returns an outcome, never a panic, on degenerate problems and
//! settings: no goals, a goal without a bounding box, a goal inside a
//! mountain above the ceiling, a start outside the terrain, settings out of
//! their ranges.

mod fastest_common;

use fastest_common::{scenario, Options};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::GoalRegion;
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};

fn own() -> FastestSettings {
    FastestSettings {
        fallback_to_trees: false,
        ..FastestSettings::default()
    }
}

/// A goal that gives no bounding box.
struct Unbounded;
impl GoalRegion for Unbounded {
    fn contains(&self, _x: f64, _y: f64, _z: f64) -> bool {
        false
    }
    fn distance_m(&self, _x: f64, _y: f64, _z: f64) -> f64 {
        1.0
    }
    fn sample(&self, _u: [f64; 3]) -> [f64; 3] {
        [0.0, 0.0, 0.0]
    }
}

#[test]
fn degenerate_problems_give_an_infeasible_outcome() {
    let sc = scenario(&Options::default());
    let term = Termination::never();
    // No goals.
    let mut p = sc.problem();
    p.goals.clear();
    assert!(matches!(
        plan_fastest_with(&p, &term, &own()).outcome,
        Outcome::Infeasible { .. }
    ));
    // A goal without a bounding box.
    let mut p = sc.problem();
    p.goals.insert(0, &Unbounded);
    assert!(matches!(
        plan_fastest_with(&p, &term, &own()).outcome,
        Outcome::Infeasible { .. }
    ));
    // A goal far outside the terrain.
    let far = solar_uav_plan::planner::NeighbourhoodGoal(Neighbourhood {
        site_m: [1e6, 1e6, 7300.0],
        shape: NeighbourhoodShape::Cylinder {
            radius_m: 1500.0,
            height_m: 500.0,
        },
    });
    let mut p = sc.problem();
    p.goals.insert(0, &far);
    assert!(matches!(
        plan_fastest_with(&p, &term, &own()).outcome,
        Outcome::Infeasible { .. }
    ));
    // A start outside the terrain, and one with NaN in it.
    let mut p = sc.problem();
    p.initial.state.x_m = -5000.0;
    assert!(matches!(
        plan_fastest_with(&p, &term, &own()).outcome,
        Outcome::Infeasible { .. }
    ));
    let mut p = sc.problem();
    p.initial.state.psi_rad = f64::NAN;
    let _ = plan_fastest_with(&p, &term, &own());
    // An exhausted deadline.
    let p = sc.problem();
    let past = Termination::at(std::time::Instant::now());
    assert!(matches!(
        plan_fastest_with(&p, &past, &own()).outcome,
        Outcome::Infeasible { .. }
    ));
}

#[test]
fn settings_out_of_range_are_brought_into_it() {
    let sc = scenario(&Options {
        seed: 5,
        e0_wh: 20.0,
        ..Options::default()
    });
    let p = sc.problem();
    let wild = FastestSettings {
        step_s: f64::NAN,
        turn_radius_factor: 0.1,
        vertical_accel_fraction: 7.0,
        theta_fraction: -1.0,
        cruise_below_ceiling_m: f64::INFINITY,
        goal_margin_m: -3.0,
        goal_altitude_margin_m: f64::NAN,
        route_cell_m: 1e-9,
        obstacle_margin_m: -1.0,
        obstacle_altitude_margin_m: f64::NAN,
        low_legs: true,
        touch_spacing_m: 0.0,
        lateral_length_m: 0.0,
        heading_gain_per_s: f64::NAN,
        vertical_omega_rad_s: 0.0,
        vertical_damping: f64::NAN,
        miss_after_m: 0.0,
        loiter_radius_factor: 0.0,
        loiter_min_net_w: -5.0,
        loiter_max_circles: 0,
        max_repairs: 0,
        max_route_rounds: 0,
        fallback_to_trees: false,
    };
    let c = wild.clamped();
    assert!(c.step_s > 0.0 && c.step_s <= 60.0);
    assert!(
        c.turn_radius_factor >= 1.02 && c.vertical_accel_fraction <= 1.0 && c.theta_fraction > 0.0
    );
    assert!(c.max_repairs >= 1 && c.loiter_max_circles >= 1 && c.max_route_rounds >= 1);
    // Whatever comes out is a value, and a tour only if its replay is feasible.
    if let Outcome::Feasible(t) = plan_fastest_with(&p, &Termination::never(), &wild).outcome {
        assert!(t.replay.violation.is_none() && t.replay.completion_s.is_some());
    }
}
