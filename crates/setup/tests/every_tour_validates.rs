//! Property: every tour the planner returns passes the independent validator,
//! for random small scenarios (random terrain seed and roughness, site
//! positions, start time and planner seed), every one of its replayed samples
//! keeps d_s (brute-force distance) and its energy within (reserve, E_max],
//! and a tour with one control altered so that it breaks a constraint is
//! rejected.

use proptest::prelude::*;
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::validate::validate_tour;
use solar_uav_scenario::*;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;

/// A 12 km × 12 km version of the built-in scenario with two sites on a
/// random rough plateau, clouds off, K = 250.
fn small_scenario(
    terrain_seed: u64,
    roughness_m: f64,
    sites: [(f64, f64); 2],
    start_hour: u32,
    seed: u64,
) -> Scenario {
    let mut s = solar_uav_testkit::fixtures::plateau(roughness_m, terrain_seed, &sites);
    s.time.start_local = format!("2021-01-01T{start_hour:02}:00:00");
    s.planner.k = 250;
    s.planner.seed = seed;
    s
}

proptest! {
    // A fixed seed: the same cases on every run and machine.
    #![proptest_config(ProptestConfig {
        cases: 6,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2021),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_returned_tour_passes_the_independent_check(
        terrain_seed in 0u64..1000,
        roughness in 0.0f64..300.0,
        x1 in 1500.0f64..10_500.0, y1 in 1500.0f64..10_500.0,
        x2 in 1500.0f64..10_500.0, y2 in 1500.0f64..10_500.0,
        start_hour in 9u32..16,
        seed in 0u64..1000,
    ) {
        let s = small_scenario(terrain_seed, roughness, [(x1, y1), (x2, y2)], start_hour, seed);
        s.validate("<test>").unwrap();
        let Ok(world) = build_world(&s, "<test>") else { return Ok(()) };
        let p = prepare(&s, &world, "<test>").unwrap();
        let problem = p.problem();
        let runs = problem.run_all(&Termination::never());
        let setup = p.validation_setup(&s, &world);
        for run in [&runs.rrt, &runs.rrt_star, &runs.shortened] {
            if let Outcome::Feasible(t) = &run.outcome {
                let rows = solar_uav_plan::tour::sample_tour(&p.model, &p.env, &p.initial, &t.segments);
                let samples: Vec<_> = rows.iter().map(|(s, _)| *s).collect();
                let report = validate_tour(&setup, &t.segments, &samples);
                prop_assert!(report.violation.is_none(), "{:?}", report.violation);
                // Every replayed sample, directly: energy within (reserve, E_max] and at
                // least d_s from the terrain by the brute-force distance.
                let d_s = s.mission.safety_distance_m;
                for q in &samples {
                    prop_assert!(q.energy_wh <= s.energy.e_max_wh + 1e-12 && q.energy_wh > s.energy.reserve_wh,
                        "E = {} at t = {}", q.energy_wh, q.t_s);
                    let st = &q.state;
                    let d = solar_uav_plan::validate::terrain_distance_m(&world.terrain, st.x_m, st.y_m, st.z_m, d_s);
                    prop_assert!(d >= d_s, "clearance {d} m < d_s at t = {}", q.t_s);
                }
                prop_assert!(report.max_position_difference_m < 0.05, "replay differs by {} m", report.max_position_difference_m);
                prop_assert!(report.max_energy_difference_wh < 0.1, "energy differs by {} Wh", report.max_energy_difference_wh);
                if t.segments.is_empty() {
                    // The depot already lies in every neighbourhood: the empty tour is right.
                    prop_assert_eq!(report.goal_entries_s.len(), setup.goals.len());
                    continue;
                }
                // One control altered: bank beyond Φ_max breaks the control bound.
                let mut bad = t.segments.clone();
                bad[0].control.phi_rad = 0.5;
                prop_assert!(validate_tour(&setup, &bad, &[]).violation.is_some());
                // A dive from the start breaks the pitch bound (or the clearance).
                let mut dive = t.segments.clone();
                dive[0].control.mu_rad_s = -setup.physics.mu_max_rad_s;
                dive[0].duration_s = 1200.0;
                prop_assert!(validate_tour(&setup, &dive, &[]).violation.is_some());
            }
        }
    }
}

/// Regression: on steep terrain the independent check's nearest-surface search
/// may overstate a distance by `brute_force_overestimate_m` (9.2 m at slope 6),
/// more than the half sub-step (7.5 m) the planner's map was inflated by, so a
/// tour grazing the map's bound was proven safe and then rejected. The map is
/// now inflated by both.
#[test]
fn planner_clearance_covers_the_checks_search_error_on_steep_terrain() {
    let mut s = small_scenario(7, 100.0, [(3000.0, 3000.0), (9000.0, 9000.0)], 13, 1);
    if let Some(t) = s.terrain.synthetic.as_mut() {
        // A needle: slope up to 3000 m / 150 m · e^(-1/2) ≈ 12.
        t.peaks.push(Peak {
            x_m: 9000.0,
            y_m: 3000.0,
            height_m: 3000.0,
            radius_m: 150.0,
        });
    }
    let world = build_world(&s, "<test>").unwrap();
    let p = prepare(&s, &world, "<test>").unwrap();
    let search_error = solar_uav_plan::validate::brute_force_overestimate_m(&world.terrain);
    assert!(
        search_error > 7.5,
        "the needle should make the search error exceed 7.5 m: {search_error}"
    );
    let half_substep = 0.5 * s.aircraft.speed_m_s * solar_uav_setup::planning::SUBSTEP_S;
    assert!(
        p.env.clearance.safety_distance_m()
            >= s.mission.safety_distance_m + half_substep + search_error - 1e-9,
        "map for {} m",
        p.env.clearance.safety_distance_m()
    );
}

/// A tour the independent check rejected is not reported: `summary.json`
/// marks it infeasible and carries none of its metrics.
#[test]
fn a_rejected_tour_has_no_metrics_in_the_summary() {
    let s = small_scenario(3, 50.0, [(3000.0, 4000.0), (8000.0, 8000.0)], 12, 2);
    let world = build_world(&s, "<test>").unwrap();
    let p = prepare(&s, &world, "<test>").unwrap();
    let runs = p.problem().run_all(&Termination::never());
    assert!(
        matches!(runs.rrt.outcome, Outcome::Feasible(_)),
        "the test needs a tour"
    );
    let accepted = solar_uav_io::outputs::algorithm_json(&runs.rrt, 1.0, Some(true));
    assert_eq!(accepted["feasible"], true);
    assert!(accepted["completion_time_h"].is_number());
    let rejected = solar_uav_io::outputs::algorithm_json(&runs.rrt, 1.0, Some(false));
    assert_eq!(rejected["feasible"], false);
    assert_eq!(rejected["validated"], false);
    for key in [
        "completion_time_h",
        "residual_energy_wh",
        "energy_consumed_wh",
        "energy_harvested_wh",
        "energy_wasted_wh",
        "in_shadow_ratio",
    ] {
        assert!(rejected[key].is_null(), "{key} = {}", rejected[key]);
    }
    assert_eq!(rejected["site_entry_times_s"], serde_json::json!([]));
}
