//! Where energy binds, `fastest` trades time for energy rather than give up:
//! with little energy at the start (or a high reserve) the tour it plans
//! differs from the unconstrained one — which would run the battery out —
//! and is still feasible and valid.

mod fastest_common;

use fastest_common::{scenario, Options};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::{replay_tour, sample_tour, ReplayWorld};
use solar_uav_plan::validate::validate_tour;

fn own() -> FastestSettings {
    FastestSettings {
        fallback_to_trees: false,
        ..FastestSettings::default()
    }
}

fn energy_bound_case(low: Options) {
    let rich = scenario(&Options {
        e0_wh: 10.0,
        reserve_wh: 0.0,
        ..low
    });
    let rp = rich.problem();
    let Outcome::Feasible(unconstrained) =
        plan_fastest_with(&rp, &Termination::never(), &own()).outcome
    else {
        panic!("no tour with a full budget");
    };
    let poor = scenario(&low);
    let p = poor.problem();
    // The unconstrained tour runs out of energy here: energy binds.
    let r = replay_tour(
        &ReplayWorld {
            model: &poor.model,
            env: &poor.world,
            goals: &p.goals,
            energy_floor_wh: p.settings.energy_floor_wh,
        },
        0,
        &poor.initial,
        &unconstrained.segments,
        &mut |_, _| {},
    );
    assert!(
        matches!(
            r.violation,
            Some((_, solar_uav_plan::flight::EdgeViolation::Energy { .. }))
        ),
        "the scenario does not bind: {:?}",
        r.violation
    );
    let run = plan_fastest_with(&p, &Termination::never(), &own());
    let Outcome::Feasible(t) = &run.outcome else {
        panic!("fastest gave up where energy binds: {:?}", run.outcome);
    };
    assert!(t.replay.min_energy_wh > p.settings.energy_floor_wh);
    assert!(t.completion_s() >= unconstrained.completion_s());
    let rows = sample_tour(&poor.model, &poor.world, &poor.initial, &t.segments);
    let samples: Vec<_> = rows.iter().map(|(x, _)| *x).collect();
    let report = validate_tour(&poor.validation(), &t.segments, &samples);
    assert!(
        report.violation.is_none(),
        "validator: {:?}",
        report.violation
    );
}

#[test]
fn a_low_initial_energy_is_met_by_climbing_and_loitering() {
    energy_bound_case(Options {
        seed: 3,
        e0_wh: 2.0,
        ..Options::default()
    });
}

#[test]
fn a_high_reserve_is_met_by_climbing_and_loitering() {
    energy_bound_case(Options {
        seed: 4,
        e0_wh: 10.0,
        reserve_wh: 8.0,
        ..Options::default()
    });
}
