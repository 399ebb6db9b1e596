//! `mission.visiting_order = "fastest"`: of the five shortest Euclidean
//! orders, the one whose `fastest` tour finishes first.

use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_scenario::{Scenario, VisitingOrder};
use solar_uav_setup::{prepare, world::build_world, Planning};

fn fastest_completion_s(p: &Planning) -> f64 {
    let own = FastestSettings {
        fallback_to_trees: false,
        ..FastestSettings::default()
    };
    match plan_fastest_with(&p.problem(), &Termination::never(), &own).outcome {
        Outcome::Feasible(t) => t.completion_s(),
        Outcome::Infeasible { .. } => f64::INFINITY,
    }
}

fn planning(order: VisitingOrder) -> Planning {
    let mut s = Scenario::paper();
    s.mission.visiting_order = order;
    let world = build_world(&s, "<built-in>").unwrap();
    prepare(&s, &world, "<built-in>").unwrap()
}

#[test]
fn the_fastest_order_finishes_no_later_than_the_tsp_order_and_visits_every_site_once() {
    let tsp = planning(VisitingOrder::Tsp);
    let chosen = planning(VisitingOrder::Fastest);
    let names = |p: &Planning| {
        p.ordered_sites
            .iter()
            .map(|s| s.name.clone())
            .collect::<Vec<_>>()
    };
    let mut a = names(&tsp);
    let mut b = names(&chosen);
    a.sort();
    b.sort();
    assert_eq!(a, b, "the same sites");
    assert_eq!(chosen.goals.len(), tsp.goals.len());
    assert_eq!(chosen.goal_names.last().unwrap(), "the depot");
    let (t_tsp, t_chosen) = (fastest_completion_s(&tsp), fastest_completion_s(&chosen));
    assert!(t_chosen.is_finite(), "a tour in the chosen order");
    assert!(
        t_chosen <= t_tsp + 1e-9,
        "chosen order {:?} takes {t_chosen} s, the TSP order {:?} {t_tsp} s",
        names(&chosen),
        names(&tsp)
    );
    // The initial heading points at the chosen first site (toward-first-site).
    let d = &chosen.initial.state;
    let first = chosen.ordered_sites[0].position_m;
    let toward = (first[1] - d.y_m).atan2(first[0] - d.x_m);
    assert!((d.psi_rad - toward).abs() < 1e-12);
}
