//! `fastest` on small seeded scenarios: every tour replays feasibly, enters
//! every goal in order, passes the independent validator, stays inside the
//! control bounds, and is never slower than Algorithm 3 on the same
//! scenario.

mod fastest_common;

use fastest_common::{scenario, Options};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::planner::{FeasibleTour, Outcome};
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::{replay_tour, sample_tour, ReplayWorld};
use solar_uav_plan::validate::validate_tour;

fn own() -> FastestSettings {
    FastestSettings {
        fallback_to_trees: false,
        ..FastestSettings::default()
    }
}

/// Checks a tour of scenario `sc` by replay, bounds and the validator.
fn check(sc: &fastest_common::Scenario, t: &FeasibleTour, what: &str) {
    let p = sc.problem();
    let r = replay_tour(
        &ReplayWorld {
            model: &sc.model,
            env: &sc.world,
            goals: &p.goals,
            energy_floor_wh: p.settings.energy_floor_wh,
        },
        0,
        &sc.initial,
        &t.segments,
        &mut |_, _| {},
    );
    assert!(
        r.violation.is_none(),
        "{what}: replay violation {:?}",
        r.violation
    );
    assert_eq!(
        r.completion_s,
        Some(t.completion_s()),
        "{what}: replay completion"
    );
    assert_eq!(
        r.goal_entries_s.len(),
        p.goals.len(),
        "{what}: goals entered"
    );
    let (u, f) = (sc.model.physics.mu_max_rad_s, 5f64.to_radians());
    for s in &t.segments {
        assert!(
            s.control.mu_rad_s.abs() <= u * (1.0 + 1e-12),
            "{what}: μ {}",
            s.control.mu_rad_s
        );
        assert!(
            s.control.phi_rad.abs() <= f * (1.0 + 1e-12),
            "{what}: φ {}",
            s.control.phi_rad
        );
        assert!(s.duration_s > 0.0 && s.duration_s.is_finite());
    }
    let rows = sample_tour(&sc.model, &sc.world, &sc.initial, &t.segments);
    let samples: Vec<_> = rows.iter().map(|(x, _)| *x).collect();
    let report = validate_tour(&sc.validation(), &t.segments, &samples);
    assert!(
        report.violation.is_none(),
        "{what}: validator: {:?}",
        report.violation
    );
    assert_eq!(
        report.goal_entries_s.len(),
        p.goals.len(),
        "{what}: validator entries"
    );
}

#[test]
fn tours_replay_feasibly_and_pass_the_validator_on_seeded_scenarios() {
    for seed in 1..=5u64 {
        // A full battery: the ratio to the bound below is about geometry, not energy.
        let sc = scenario(&Options {
            seed,
            sites: 2 + (seed % 2) as usize,
            peaks: 3 + (seed % 3) as usize,
            e0_wh: 20.0,
            ..Options::default()
        });
        let p = sc.problem();
        let run = plan_fastest_with(&p, &Termination::never(), &own());
        let Outcome::Feasible(t) = &run.outcome else {
            panic!("seed {seed}: no tour: {:?}", run.outcome);
        };
        check(&sc, t, &format!("seed {seed}"));
        let b = sc.connected_bound();
        assert!(
            b.time_s <= t.completion_s(),
            "seed {seed}: bound {} above the tour {}",
            b.time_s,
            t.completion_s()
        );
        // Near the bound: these scenarios leave room for a direct route.
        assert!(
            t.completion_s() <= 1.3 * b.time_s,
            "seed {seed}: {} s against a bound of {} s",
            t.completion_s(),
            b.time_s
        );
    }
}

#[test]
fn never_slower_than_algorithm_3() {
    for seed in [2u64, 3, 4] {
        let sc = scenario(&Options {
            seed,
            sites: 2,
            peaks: 3,
            k: 1500,
            ..Options::default()
        });
        let p = sc.problem();
        let runs = p.run_all(&Termination::never());
        let Outcome::Feasible(three) = &runs.shortened.outcome else {
            panic!("seed {seed}: Algorithm 3 found no tour, so there is nothing to compare");
        };
        let run = plan_fastest_with(&p, &Termination::never(), &own());
        let Outcome::Feasible(t) = &run.outcome else {
            panic!("seed {seed}: fastest found no tour where Algorithm 3 did");
        };
        check(&sc, t, &format!("seed {seed}"));
        assert!(
            t.completion_s() <= three.completion_s(),
            "seed {seed}: fastest {} s, Algorithm 3 {} s",
            t.completion_s(),
            three.completion_s()
        );
    }
}

#[test]
fn the_same_problem_gives_the_same_tour() {
    let sc = scenario(&Options {
        seed: 6,
        ..Options::default()
    });
    let p = sc.problem();
    let a = plan_fastest_with(&p, &Termination::never(), &own());
    let b = plan_fastest_with(&p, &Termination::never(), &own());
    match (&a.outcome, &b.outcome) {
        (Outcome::Feasible(x), Outcome::Feasible(y)) => assert_eq!(x.segments, y.segments),
        other => panic!("expected two tours, got {other:?}"),
    }
}
