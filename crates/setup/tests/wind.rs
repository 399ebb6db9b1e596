//! Wind in the planner and in the independent check, on the small plateau:
//! tours planned in a wind are proven and checked in it; a tour planned in
//! still air fails in a wind as it would really fail; a headwind lengthens a
//! leg and a tailwind shortens it; a calm wind changes nothing.

use solar_uav_plan::fastest::plan_fastest;
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::Segment;
use solar_uav_scenario::{Scenario, Wind, WindLayerSpec, WindModel};
use solar_uav_setup::Prepared;
use solar_uav_testkit::fixtures::plateau;

/// The plateau with one site 5 km east of the depot (6, 6) km, neighbourhoods
/// of 500 m radius (so that both legs are mostly straight flight).
fn one_site_east() -> Scenario {
    let mut s = plateau(100.0, 7, &[(11_000.0, 6_000.0)]);
    s.neighbourhood.radius_m = 500.0;
    s
}

fn constant(speed_m_s: f64, from_deg: f64) -> Wind {
    Wind {
        model: WindModel::Constant,
        speed_m_s: Some(speed_m_s),
        from_deg: Some(from_deg),
        ..Wind::default()
    }
}

fn with_wind(mut s: Scenario, wind: Wind) -> Prepared {
    s.wind = wind;
    s.validate("wind.toml").expect("a valid scenario");
    Prepared::new(s, "wind.toml").expect("the scenario prepares")
}

/// The fastest tour's segments and site entry times [s], checked.
fn fastest_tour(p: &Prepared) -> (Vec<Segment>, Vec<f64>) {
    let run = plan_fastest(&p.planning.problem(), &Termination::never());
    let Outcome::Feasible(tour) = &run.outcome else {
        panic!("no fastest tour: {:?}", run.outcome)
    };
    let checked = p.sample_and_check(&tour.segments);
    assert!(checked.is_valid(), "{:?}", checked.report.violation);
    (tour.segments.clone(), tour.replay.goal_entries_s.clone())
}

#[test]
fn a_headwind_lengthens_the_leg_into_it_and_a_tailwind_shortens_the_leg_with_it() {
    // The site lies east of the depot. A 5 m/s wind from the east (90°) blows west: against
    // the outbound leg, with the return. At 15 m/s the outbound ground speed drops to about
    // 10 m/s and the return's rises to about 20 m/s.
    let (_, calm) = fastest_tour(&with_wind(one_site_east(), Wind::default()));
    let (_, windy) = fastest_tour(&with_wind(one_site_east(), constant(5.0, 90.0)));
    let (out_calm, back_calm) = (calm[0], calm[1] - calm[0]);
    let (out_windy, back_windy) = (windy[0], windy[1] - windy[0]);
    assert!(
        out_windy > out_calm * 1.2,
        "out: {out_calm} s calm, {out_windy} s windy"
    );
    assert!(
        back_windy < back_calm,
        "back: {back_calm} s calm, {back_windy} s windy"
    );
}

#[test]
fn a_tour_planned_in_still_air_fails_the_check_in_a_strong_crosswind_as_its_replay_does() {
    // Still-air controls flown in a 10 m/s wind from the north drift 10 m/s south: the planned
    // ground track is lost, the site's neighbourhood (500 m radius) is missed. The planner's own
    // replay in the wind and the independent check agree that the tour fails.
    let (segments, _) = fastest_tour(&with_wind(one_site_east(), Wind::default()));
    let windy = with_wind(one_site_east(), constant(10.0, 0.0));
    let checked = windy.sample_and_check(&segments);
    let violation = checked
        .report
        .violation
        .expect("the still-air tour fails in the wind");
    let goals = windy.planning.goals.len();
    let replay = windy.planning.problem().feasible_or_not(&segments, goals);
    assert!(
        matches!(replay, Outcome::Infeasible { .. }),
        "the replay in the wind accepts what the check refuses: {violation}"
    );
}

#[test]
fn a_calm_constant_wind_flies_the_still_air_tour_exactly() {
    let (still, _) = fastest_tour(&with_wind(one_site_east(), Wind::default()));
    let (calm, _) = fastest_tour(&with_wind(one_site_east(), constant(0.0, 0.0)));
    assert_eq!(still, calm);
}

#[test]
fn every_tour_planned_in_a_layered_wind_passes_the_check_in_it() {
    // A profile turning with height: 4 m/s from the west at 6 km, 6 m/s from the south-west at
    // 8 km. Every method's tour is proven in it and checked in it.
    let mut s = plateau(100.0, 7, &[(3_000.0, 3_000.0), (9_000.0, 9_000.0)]);
    s.planner.k = 300;
    let layer = |altitude_m, speed_m_s, from_deg| WindLayerSpec {
        altitude_m,
        speed_m_s,
        from_deg,
    };
    let p = with_wind(
        s,
        Wind {
            model: WindModel::Layers,
            layers: vec![layer(6000.0, 4.0, 270.0), layer(8000.0, 6.0, 225.0)],
            ..Wind::default()
        },
    );
    fastest_tour(&p);
    let runs = p.planning.problem().run_all(&Termination::never());
    let mut feasible = 0;
    for (name, run) in [
        ("rrt", &runs.rrt),
        ("rrt_star", &runs.rrt_star),
        ("shortened", &runs.shortened),
    ] {
        if let Outcome::Feasible(tour) = &run.outcome {
            feasible += 1;
            let checked = p.sample_and_check(&tour.segments);
            assert!(checked.is_valid(), "{name}: {:?}", checked.report.violation);
            // The check's own integration (RK4, its own wind) stays within centimetres of the
            // planner's sub-steps.
            assert!(
                checked.report.max_position_difference_m < 0.05,
                "{name}: {} m",
                checked.report.max_position_difference_m
            );
        }
    }
    assert!(feasible > 0, "no tree found a tour in the wind");
}
