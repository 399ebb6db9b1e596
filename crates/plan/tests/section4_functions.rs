//! The functions of section 4 (SuitableInput, Steer, Gain, CollisionFree,
//! Near, Reachable, Update) and Algorithms 1–3 end to end, on a small
//! analytic world: flat ground, a wall of terrain where stated, a fixed sun.

mod common;

use solar_uav_model::kinematics::{propagate_exact, Control, State};
use solar_uav_model::power::{motor_power_w, NegativeThrustPolicy};
use solar_uav_plan::flight::{
    fly_tree_edge, Edge, EdgeStart, EdgeViolation, Environment, FlightModel,
};
use solar_uav_plan::planner::{MissionProblem, NeighbourhoodGoal, Outcome};
use solar_uav_plan::shorten::ShortenSettings;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::{replay_tour, ReplayWorld};
use solar_uav_plan::trees::{
    near_radius_m, reachable, suitable_inputs, GoalRegion, LegProblem, SampleBox, TreeSettings,
};
use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};

/// Flat ground at 0 m (clear above 107.5 m); a wall x ∈ [5000, 5200], |y| ≤ 1000, clear only
/// above 2000 m; shadow everywhere x < 0.
struct TestWorld;

impl Environment for TestWorld {
    fn is_clear(&self, x: f64, y: f64, z: f64) -> bool {
        if (5000.0..=5200.0).contains(&x) && y.abs() <= 1000.0 {
            z >= 2000.0
        } else {
            z >= 107.5
        }
    }
    fn is_lit(&self, x: f64, _y: f64, _z: f64, _t: f64) -> bool {
        x >= 0.0
    }
}

fn model() -> FlightModel {
    common::flight_model("2021-01-01T13:00:00+11:00", 6.0)
}

fn settings(k: u64) -> TreeSettings {
    TreeSettings {
        delta_s: 120.0,
        k,
        seed: 3,
        goal_bias: 0.15,
        energy_floor_wh: 0.2,
        sample_box: SampleBox {
            x_min_m: -2000.0,
            x_max_m: 12_000.0,
            y_min_m: -6000.0,
            y_max_m: 6000.0,
            z_min_m: 300.0,
            z_max_m: 1500.0,
        },
        leg_sample_margin_m: None,
        horizon_s: 5.0 * 3600.0,
        suitable_tolerance_m: 10.0,
        suitable_candidates: 3,
        connect_position_tolerance_m: 100.0,
        connect_heading_tolerance_rad: 3f64.to_radians(),
        connect_theta_tolerance_rad: 0.01f64.to_radians(),
        near_gamma_m: 3000.0,
        near_radius_max_m: 800.0,
        rewire_subtree_limit: 256,
        min_improvement_wh: 1e-6,
    }
}

fn level(x: f64, y: f64, z: f64, psi: f64) -> State {
    State {
        x_m: x,
        y_m: y,
        z_m: z,
        theta_rad: 0.0,
        psi_rad: psi,
    }
}

const LEVEL: Control = Control {
    mu_rad_s: 0.0,
    phi_rad: 0.0,
};

/// `state` at t = 0 with `energy_wh` in the battery.
fn at_start(state: State, energy_wh: f64) -> EdgeStart {
    EdgeStart {
        state,
        energy_wh,
        t_s: 0.0,
    }
}

/// `control` flown for 120 s through the test world from `start`, above an
/// energy floor of `floor_wh`.
fn fly_120_s(start: &EdgeStart, control: &Control, floor_wh: f64) -> Edge {
    fly_tree_edge(
        &model(),
        &TestWorld,
        start,
        control,
        120.0,
        floor_wh,
        None,
        None,
    )
}

/// Level flight due east for 120 s from (`x`, 0, 1000 m) with `energy_wh`,
/// above an energy floor of `floor_wh`.
fn fly_level_east(x: f64, energy_wh: f64, floor_wh: f64) -> Edge {
    fly_120_s(
        &at_start(level(x, 0.0, 1000.0, 0.0), energy_wh),
        &LEVEL,
        floor_wh,
    )
}

#[test]
fn steer_level_flight_in_the_sun_golden() {
    // Level, due east, sun at 13:00 (elevation 79.12°): cos λ = sin 79.12° ≈ 0.982, so
    // P_s ≈ 122.005 · 0.982 = 119.8 W against 48.59 W consumed: over 120 s the battery gains
    // about (119.8 − 48.59) · 120 / 3600 = 2.37 Wh (the sun moves a little: 2 % tolerance).
    let e = fly_level_east(0.0, 10.0, 0.0);
    assert!(e.violation.is_none());
    assert!((e.end.x_m - 1800.0).abs() < 1e-9);
    assert!(
        (e.totals.consumed_wh - 48.5945 * 120.0 / 3600.0).abs() < 1e-6,
        "{:?}",
        e.totals
    );
    let gain = e.energy_wh - 10.0;
    assert!((gain - 2.37).abs() < 0.05, "Gain = {gain}");
    assert_eq!(e.totals.shadow_s, 0.0);
}

#[test]
fn gain_in_shadow_is_pure_consumption() {
    // West of x = 0 the test world is in shadow: Gain = −48.5945 W · 120 s = −1.61982 Wh.
    let e = fly_level_east(-5000.0, 10.0, 0.0);
    assert!((e.energy_wh - (10.0 - 1.619_82)).abs() < 1e-5);
    assert_eq!(e.totals.shadow_s, 120.0);
    assert_eq!(e.totals.harvested_wh, 0.0);
}

#[test]
fn collision_free_checks_the_whole_arc_not_only_its_ends() {
    // From x = 4000 east at 1000 m: both ends (x = 4000 and 5800) are clear, the wall at
    // x ∈ [5000, 5200] is crossed in between.
    let e = fly_level_east(4000.0, 10.0, 0.0);
    let arc_end = propagate_exact(&level(4000.0, 0.0, 1000.0, 0.0), &LEVEL, 15.0, 120.0);
    assert!(TestWorld.is_clear(arc_end.x_m, 0.0, 1000.0) && (arc_end.x_m - 5800.0).abs() < 1e-9);
    match e.violation {
        Some(EdgeViolation::Collision { t_s }) => assert!((t_s - 67.0).abs() <= 1.0, "{t_s}"),
        other => panic!("expected a collision, got {other:?}"),
    }
}

#[test]
fn energy_floor_is_enforced_inside_the_edge() {
    let e = fly_level_east(-5000.0, 0.5, 0.2);
    assert!(
        matches!(e.violation, Some(EdgeViolation::Energy { .. })),
        "{:?}",
        e.violation
    );
}

#[test]
fn pitch_bound_refuses_controls_that_leave_it() {
    let m = model();
    let mut s = level(0.0, 0.0, 1000.0, 0.0);
    s.theta_rad = 9.5f64.to_radians();
    let up = Control {
        mu_rad_s: 1f64.to_radians() / 60.0,
        phi_rad: 0.0,
    };
    let e = fly_120_s(&at_start(s, 10.0), &up, 0.0);
    assert_eq!(e.violation, Some(EdgeViolation::PitchBound));
    assert!(
        suitable_inputs(&m, &settings(10), &s, [5000.0, 0.0, 5000.0])
            .iter()
            .all(|c| c.mu_rad_s <= 0.5f64.to_radians() / 60.0 + 1e-15)
    );
}

#[test]
fn suitable_input_moves_toward_the_sample() {
    let m = model();
    let s = level(0.0, 0.0, 1000.0, 0.0);
    // A sample straight ahead and level: flying straight is the closest.
    let c = suitable_inputs(&m, &settings(10), &s, [1800.0, 0.0, 1000.0]);
    assert_eq!(c[0], LEVEL);
    // A sample ahead and higher: the pitch-up controls come first.
    let c = suitable_inputs(&m, &settings(10), &s, [1800.0, 0.0, 1100.0]);
    assert!(c[0].mu_rad_s > 0.0 && c[0].phi_rad == 0.0, "{c:?}");
    // Every returned control ends no farther than the best + tolerance.
    let d = |c: &Control| {
        let e = propagate_exact(&s, c, 15.0, 120.0);
        ((e.x_m - 1800.0).powi(2) + e.y_m.powi(2) + (e.z_m - 1100.0).powi(2)).sqrt()
    };
    assert!(c.iter().all(|x| d(x) <= d(&c[0]) + 100.0));
}

#[test]
fn reachable_finds_the_control_that_was_flown_and_refuses_far_targets() {
    let m = model();
    let st = settings(10);
    let s = level(0.0, 0.0, 1000.0, 0.3);
    for &c in &m.controls {
        let target = propagate_exact(&s, &c, 15.0, 120.0);
        let (found, reached) =
            reachable(&m, &st, &s, 0.0, &target).expect("a flown edge is reachable");
        assert!(
            (reached.x_m - target.x_m).abs() < 1e-6 && (reached.y_m - target.y_m).abs() < 1e-6,
            "{c:?} → {found:?}"
        );
    }
    let far = level(5000.0, 0.0, 1000.0, 0.3);
    assert!(reachable(&m, &st, &s, 0.0, &far).is_none());
}

#[test]
fn near_radius_shrinks_with_the_tree() {
    let st = settings(10);
    let r: Vec<f64> = [10usize, 100, 1000, 10_000, 100_000]
        .iter()
        .map(|&n| near_radius_m(&st, n))
        .collect();
    assert!(
        r.windows(2)
            .all(|w| w[1] < w[0] || w[0] == st.near_radius_max_m),
        "{r:?}"
    );
    // γ (ln n / n)^(1/3) at n = 10 000: 3000 · (9.2103 / 10 000)^(1/3) = 3000 · 0.09730 = 291.9 m.
    assert!((r[3] - 291.9).abs() < 0.5, "{}", r[3]);
}

fn cylinder(x: f64, y: f64, z: f64) -> NeighbourhoodGoal {
    NeighbourhoodGoal(Neighbourhood {
        site_m: [x, y, z],
        shape: NeighbourhoodShape::Cylinder {
            radius_m: 1000.0,
            height_m: 500.0,
        },
    })
}

/// Goals around sites at (9, 3) km and (3, −4) km, then the depot at the origin.
fn three_goals() -> [NeighbourhoodGoal; 3] {
    [
        cylinder(9000.0, 3000.0, 600.0),
        cylinder(3000.0, -4000.0, 500.0),
        cylinder(0.0, 0.0, 800.0),
    ]
}

fn problem<'a>(m: &'a FlightModel, goals: &'a [NeighbourhoodGoal], k: u64) -> MissionProblem<'a> {
    MissionProblem {
        model: m,
        env: &TestWorld,
        goals: goals.iter().map(|g| g as &dyn GoalRegion).collect(),
        settings: settings(k),
        shortening: ShortenSettings {
            position_tolerance_m: 400.0,
            heading_tolerance_rad: 10f64.to_radians(),
        },
        initial: at_start(level(0.0, 0.0, 800.0, 0.0), 10.0),
    }
}

#[test]
fn three_algorithms_find_tours_that_replay_exactly() {
    let m = model();
    let goals = three_goals();
    let p = problem(&m, &goals, 1500);
    let runs = p.run_all(&Termination::never());
    let mut completions = Vec::new();
    for run in [&runs.rrt, &runs.rrt_star, &runs.shortened] {
        let Outcome::Feasible(t) = &run.outcome else {
            panic!("infeasible: {:?}", run.outcome)
        };
        // Update / replay: the control sequence flown again gives the same figures.
        let again = replay_tour(
            &ReplayWorld {
                model: &m,
                env: &TestWorld,
                goals: &p.goals,
                energy_floor_wh: p.settings.energy_floor_wh,
            },
            0,
            &p.initial,
            &t.segments,
            &mut |_, _| {},
        );
        assert_eq!(again.completion_s, t.replay.completion_s);
        assert_eq!(again.end, t.replay.end);
        assert!(again.violation.is_none());
        assert_eq!(again.goal_entries_s.len(), 3);
        assert!(again.goal_entries_s.windows(2).all(|w| w[0] <= w[1]));
        assert!(again.min_energy_wh > p.settings.energy_floor_wh);
        completions.push(t.completion_s());
    }
    assert!(
        completions[2] <= completions[1],
        "Algorithm 3 never lengthens: {completions:?}"
    );
}

#[test]
fn same_seed_gives_identical_tours() {
    let m = model();
    let goals = [cylinder(6000.0, 2000.0, 600.0), cylinder(0.0, 0.0, 800.0)];
    let a = problem(&m, &goals, 600).run_all(&Termination::never());
    let b = problem(&m, &goals, 600).run_all(&Termination::never());
    for (x, y) in [
        (&a.rrt, &b.rrt),
        (&a.rrt_star, &b.rrt_star),
        (&a.shortened, &b.shortened),
    ] {
        match (&x.outcome, &y.outcome) {
            (Outcome::Feasible(p), Outcome::Feasible(q)) => assert_eq!(p.segments, q.segments),
            (
                Outcome::Infeasible { failed_leg: i, .. },
                Outcome::Infeasible { failed_leg: j, .. },
            ) => assert_eq!(i, j),
            _ => panic!("outcomes differ"),
        }
    }
}

#[test]
fn too_little_initial_energy_is_reported_infeasible_with_the_failing_leg() {
    let m = model();
    // A goal far west, in the shadow: 0.5 Wh cannot get there.
    let goals = [cylinder(-1900.0, 0.0, 800.0), cylinder(0.0, 0.0, 800.0)];
    let mut p = problem(&m, &goals, 300);
    p.initial = at_start(level(-500.0, 0.0, 800.0, std::f64::consts::PI), 0.5);
    let (run, _) = p.run_trees(solar_uav_plan::trees::Algorithm::Rrt, &Termination::never());
    match run.outcome {
        Outcome::Infeasible {
            failed_leg,
            best_energy_wh,
            ..
        } => {
            assert_eq!(failed_leg, 0);
            assert!(best_energy_wh <= 0.5 + 1e-9);
        }
        Outcome::Feasible(_) => panic!("0.5 Wh in the shadow cannot reach the goal"),
    }
}

#[test]
fn motor_power_is_what_steer_consumes_on_a_climb() {
    // θ constant at 2° (μ = 0): consumption = (P_m(2°) + P_0) · 120 s = (64.8097 + 3.9) · 120 / 3600 Wh.
    let mut s = level(0.0, 0.0, 1000.0, 0.0);
    s.theta_rad = 2f64.to_radians();
    let e = fly_120_s(&at_start(s, 10.0), &LEVEL, 0.0);
    let want = (motor_power_w(
        &common::table2_airframe(),
        2f64.to_radians(),
        NegativeThrustPolicy::FloorAtZero,
    ) + 3.9)
        * 120.0
        / 3600.0;
    assert!((e.totals.consumed_wh - want).abs() < 1e-9);
    assert!((want - 68.7097 * 120.0 / 3600.0).abs() < 1e-4);
}

#[test]
#[ignore = "diagnostic print"]
fn print_runs() {
    let m = model();
    let goals = three_goals();
    for seed in 1..=5 {
        let mut p = problem(&m, &goals, 1500);
        p.settings.seed = seed;
        let (a, _) = p.run_trees(solar_uav_plan::trees::Algorithm::Rrt, &Termination::never());
        let (b, trees) = p.run_trees(
            solar_uav_plan::trees::Algorithm::EnergyRrtStar,
            &Termination::never(),
        );
        let runs = p.run_all(&Termination::never());
        let f = |o: &Outcome| match o {
            Outcome::Feasible(t) => {
                format!("{:.0}s {:.2}Wh", t.completion_s(), t.residual_energy_wh())
            }
            _ => "inf".into(),
        };
        let same = match (&a.outcome, &b.outcome) {
            (Outcome::Feasible(x), Outcome::Feasible(y)) => x.segments == y.segments,
            _ => false,
        };
        println!(
            "same segments: {same}; root energies {:?}",
            trees
                .legs
                .iter()
                .map(|l| (
                    l.tree.vertices[0].energy_wh,
                    l.goal_vertex,
                    l.tree.vertices.len()
                ))
                .collect::<Vec<_>>()
        );
        let stats: Vec<_> = trees
            .legs
            .iter()
            .map(|l| (l.parent_improvements, l.rewires, l.rewires_refused))
            .collect();
        println!(
            "seed {seed}: rrt {} | star {} | short {} | {:?} t {:.2}/{:.2}",
            f(&a.outcome),
            f(&b.outcome),
            f(&runs.shortened.outcome),
            stats,
            a.planning_time_s,
            b.planning_time_s
        );
    }
}

/// A 500 m × 1000 m cylinder around a site 9 km east of the origin, on the ground.
fn goal_9_km_east() -> NeighbourhoodGoal {
    NeighbourhoodGoal(Neighbourhood {
        site_m: [9000.0, 0.0, 0.0],
        shape: NeighbourhoodShape::Cylinder {
            radius_m: 500.0,
            height_m: 1000.0,
        },
    })
}

/// The first leg toward `goal` through the test world.
fn first_leg<'a>(
    m: &'a FlightModel,
    goal: &'a NeighbourhoodGoal,
    settings: &'a TreeSettings,
) -> LegProblem<'a> {
    LegProblem {
        model: m,
        env: &TestWorld,
        goal,
        settings,
        leg: 0,
        sun: new_sun_memo(),
        arcs: Box::leak(
            solar_uav_plan::trees::arcs_of_controls(m, settings.delta_s).into_boxed_slice(),
        ),
    }
}

/// A new sun memo for a test's tree (leaked: a test's trees are few).
fn new_sun_memo() -> &'static solar_uav_plan::flight::SunAlongEdges {
    Box::leak(Box::default())
}

/// A vertex diving at −8° 400 m above the flat ground cannot level off: at
/// U_max = 1°/min the least height lost until level is V (1 − cos θ) / U_max
/// = 15 · (1 − cos 8°) / (π / 10 800) ≈ 502 m, more than the 400 − 107.5 m
/// left above the clearance floor; at 1400 m it can (and a level vertex at
/// 1000 m trivially can). Guards the hand-over rule against roots whose
/// every edge crashes (found on the 30-site benchmark scenario).
#[test]
fn can_recover_refuses_a_dive_too_low_to_level_off() {
    use solar_uav_plan::trees::{can_recover, Vertex};
    let m = model();
    let s = settings(10);
    let goal = goal_9_km_east();
    let p = first_leg(&m, &goal, &s);
    let vertex = |z: f64, theta_deg: f64| {
        let mut st = level(-1000.0, 3000.0, z, std::f64::consts::PI);
        st.theta_rad = theta_deg.to_radians();
        Vertex::root(&at_start(st, 15.0))
    };
    assert!(!can_recover(&p, &vertex(400.0, -8.0)));
    assert!(can_recover(&p, &vertex(1400.0, -8.0)));
    assert!(can_recover(&p, &vertex(1000.0, 0.0)));
    // Level toward the wall (x 5000–5200 m, |y| ≤ 1000 m, below its 2000 m top), 1500 m
    // short of it: straight on crashes within 100 s, but a full bank turns at
    // g tan 5° / V ≈ 0.057 rad/s, a radius of 262 m, so the turning recovery stays clear.
    let mut toward_wall = vertex(1000.0, 0.0);
    toward_wall.state.x_m = 3500.0;
    toward_wall.state.y_m = 0.0;
    toward_wall.state.psi_rad = 0.0;
    assert!(can_recover(&p, &toward_wall));
}

/// With a margin, a leg samples the box spanning its root and its goal's
/// bounding box, grown by the margin and clipped to the whole box; without
/// one (or without a goal box), the whole box, as the paper.
#[test]
fn leg_sample_box_spans_root_and_goal_plus_margin() {
    use solar_uav_plan::trees::leg_sample_box;
    let whole = settings(1).sample_box;
    let goal = goal_9_km_east();
    assert_eq!(leg_sample_box(&whole, [0.0, 0.0], &goal, None), whole);
    let b = leg_sample_box(&whole, [1000.0, 2000.0], &goal, Some(1500.0));
    // x: min(1000, 8500) − 1500 = −500; max(1000, 9500) + 1500 = 11 000.
    // y: min(2000, −500) − 1500 = −2000; max(2000, 500) + 1500 = 3500.
    assert_eq!(
        (b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m),
        (-500.0, 11_000.0, -2000.0, 3500.0)
    );
    assert_eq!((b.z_min_m, b.z_max_m), (whole.z_min_m, whole.z_max_m));
    // Clipped to the whole box: x −4000 → −2000, 14 500 → 12 000, y_max 7000 → 6000;
    // y_min = −500 − 5000 = −5500 lies inside it.
    let c = leg_sample_box(&whole, [1000.0, 2000.0], &goal, Some(5000.0));
    assert_eq!(
        (c.x_min_m, c.x_max_m, c.y_min_m, c.y_max_m),
        (-2000.0, 12_000.0, -5500.0, 6000.0)
    );
}

/// SuitableInput's shortcut is sound: whenever `edge_end_certainly_invalid`
/// says an edge need not be flown, flying it (fly_tree_edge at 1 s sub-steps) is
/// refused too. 4000 seeded random vertices in the test world (flat ground,
/// the wall, a 1200 m ceiling), every control of U; the shortcut must also
/// fire sometimes, or the test would prove nothing.
#[test]
fn skipped_candidates_are_edges_fly_edge_refuses() {
    use rand::{Rng, SeedableRng};
    use solar_uav_plan::trees::{controls_by_distance_with_ends, edge_end_certainly_invalid};
    let mut m = model();
    m.ceiling_m = 1200.0;
    let s = settings(10);
    let goal = goal_9_km_east();
    let p = first_leg(&m, &goal, &s);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
    let (mut skipped, mut flown) = (0, 0);
    for _ in 0..4000 {
        let st = State {
            x_m: rng.random_range(2000.0..7000.0),
            y_m: rng.random_range(-1500.0..1500.0),
            z_m: rng.random_range(110.0..1200.0),
            theta_rad: (rng.random_range(-10i32..=10) as f64).to_radians(),
            psi_rad: rng.random_range(-3.2..3.2),
        };
        let from = at_start(st, 15.0);
        for (_, c, end) in controls_by_distance_with_ends(&m, &s, &st, [9000.0, 0.0, 500.0]) {
            if edge_end_certainly_invalid(&p, &end) {
                skipped += 1;
                let e = fly_tree_edge(
                    &m,
                    &TestWorld,
                    &from,
                    &c,
                    s.delta_s,
                    s.energy_floor_wh,
                    None,
                    None,
                );
                assert!(e.violation.is_some(), "{st:?} {c:?}: skipped but valid");
            } else {
                flown += 1;
            }
        }
    }
    assert!(
        skipped > 1000 && flown > 1000,
        "skipped {skipped}, flown {flown}"
    );
}

/// SuitableInput's choice is that of flying every candidate: its shortcuts (an end or a
/// middle certainly refused; a candidate that could not leave more than the best so far even
/// with a full battery, `most_energy_with_altitude_wh`) change no choice, and an edge whose
/// middle certainly collides is refused when flown; and no edge ends with
/// more than `most_energy_after_edge_wh`, by which choose-parent and rewire skip flights. Against the rule
/// flown in full, at 3000 seeded random vertices of the test world (flat ground, the wall,
/// the shade west of x = 0, a 1200 m ceiling), half of them with a full battery; the
/// bound itself is checked on every valid edge, and every shortcut must fire.
#[test]
fn suitable_input_chooses_as_flying_every_candidate_does() {
    use rand::{Rng, SeedableRng};
    use solar_uav_plan::trees::{
        controls_by_distance_with_ends, edge_end_certainly_invalid, edge_middle_certainly_collides,
        energy_with_altitude_wh, most_energy_after_edge_wh, most_energy_with_altitude_wh,
        suitable_input, Vertex,
    };
    let mut m = model();
    m.ceiling_m = 1200.0;
    let s = settings(10);
    let goal = goal_9_km_east();
    let p = first_leg(&m, &goal, &s);
    let e_max = m.physics.e_max_wh;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut refused_end, mut refused_middle, mut below_bound) = (0, 0, 0);
    for i in 0..3000 {
        let st = State {
            x_m: rng.random_range(-1500.0..7000.0),
            y_m: rng.random_range(-1500.0..1500.0),
            z_m: rng.random_range(110.0..1200.0),
            theta_rad: (rng.random_range(-10i32..=10) as f64).to_radians(),
            psi_rad: rng.random_range(-3.2..3.2),
        };
        let energy = if i % 2 == 0 {
            e_max
        } else {
            rng.random_range(1.0..e_max)
        };
        let from = Vertex::root(&at_start(st, energy));
        let target = [
            rng.random_range(-2000.0..12_000.0),
            rng.random_range(-6000.0..6000.0),
            rng.random_range(300.0..1200.0),
        ];
        // The rule of SuitableInput with every candidate flown.
        let mut best: Option<(Control, Edge, f64)> = None;
        let (mut first_valid_distance, mut flown_after_valid) = (f64::INFINITY, 0);
        for (d, c, end) in controls_by_distance_with_ends(&m, &s, &st, target) {
            if d > first_valid_distance + s.suitable_tolerance_m
                || flown_after_valid >= s.suitable_candidates.max(1)
            {
                break;
            }
            if best.is_some() {
                flown_after_valid += 1;
            }
            let e = fly_tree_edge(
                &m,
                &TestWorld,
                &at_start(st, energy),
                &c,
                s.delta_s,
                s.energy_floor_wh,
                Some(&|x, y, z| goal.contains(x, y, z)),
                None,
            );
            if edge_end_certainly_invalid(&p, &end) {
                refused_end += 1;
            }
            if edge_middle_certainly_collides(&p, &st, &c, [0.0; 3]) {
                refused_middle += 1;
                assert!(
                    e.violation.is_some(),
                    "{st:?} {c:?}: its middle collides, yet flown valid"
                );
            }
            // The bound choose-parent and rewire skip flights by, on every edge.
            assert!(
                e.energy_wh <= most_energy_after_edge_wh(&m, energy),
                "{st:?} {c:?}"
            );
            if e.violation.is_some() {
                continue;
            }
            let worth = energy_with_altitude_wh(&m, &e, st.z_m);
            let most = most_energy_with_altitude_wh(&m, &from, &end);
            assert!(
                worth <= most,
                "{st:?} {c:?}: leaves {worth}, above the bound {most}"
            );
            if best.as_ref().is_some_and(|(_, _, w)| most <= *w) {
                below_bound += 1;
            }
            if best.is_none() {
                first_valid_distance = d;
            }
            if best.as_ref().is_none_or(|(_, _, w)| worth > *w) {
                best = Some((c, e, worth));
            }
        }
        let chosen = suitable_input(&p, &from, target);
        assert_eq!(
            format!("{:?}", chosen),
            format!("{:?}", best.map(|(c, e, _)| (c, e))),
            "{st:?}, {energy} Wh, toward {target:?}"
        );
    }
    assert!(
        refused_end > 100 && refused_middle > 100 && below_bound > 100,
        "ends refused {refused_end}, middles {refused_middle}, below the bound {below_bound}"
    );
}

#[test]
fn state_at_is_the_sample_on_a_boundary_and_the_flight_on_between_them() {
    use solar_uav_plan::tour::{sample_tour, state_at, Segment};
    let m = model();
    let start = at_start(level(0.0, 0.0, 1000.0, 0.3), 15.0);
    // Segments of 120 s (1 s sub-steps) and of 37.3 s (38 sub-steps of 0.98 s).
    let segments = [
        Segment {
            control: Control {
                mu_rad_s: 0.0005,
                phi_rad: 0.05,
            },
            duration_s: 120.0,
        },
        Segment {
            control: Control {
                mu_rad_s: -0.001,
                phi_rad: -0.04,
            },
            duration_s: 37.3,
        },
        Segment {
            control: LEVEL,
            duration_s: 60.0,
        },
    ];
    let rows = sample_tour(&m, &TestWorld, &start, &segments);
    for (s, _) in rows.iter().step_by(7) {
        let at = state_at(&m, &TestWorld, &start, &segments, s.t_s).unwrap();
        assert_eq!(at.state, s.state, "t = {}", s.t_s);
        assert_eq!(at.energy_wh, s.energy_wh, "t = {}", s.t_s);
    }
    // Between two boundaries: the one before, flown on under its control.
    for (k, (s, _)) in rows.iter().enumerate().take(rows.len() - 1).step_by(11) {
        let next = rows[k + 1].0;
        let t = s.t_s + 0.4 * (next.t_s - s.t_s);
        let at = state_at(&m, &TestWorld, &start, &segments, t).unwrap();
        let want = propagate_exact(&s.state, &s.control, 15.0, t - s.t_s);
        assert!((at.state.x_m - want.x_m).abs() < 1e-9, "t = {t}");
        assert!((at.state.y_m - want.y_m).abs() < 1e-9, "t = {t}");
        assert!((at.state.z_m - want.z_m).abs() < 1e-9, "t = {t}");
        assert!((at.state.psi_rad - want.psi_rad).abs() < 1e-12, "t = {t}");
        assert_eq!(at.t_s, t);
        let (e0, e1) = (s.energy_wh, next.energy_wh);
        assert!(at.energy_wh >= e0.min(e1) - 1e-9 && at.energy_wh <= e0.max(e1) + 1e-9);
    }
    // Into the wall (clear only above 2000 m at x ∈ [5000, 5200]): a violation before t.
    let into_wall = [Segment {
        control: LEVEL,
        duration_s: 600.0,
    }];
    let east = at_start(level(0.0, 0.0, 1000.0, 0.0), 15.0);
    assert!(state_at(&m, &TestWorld, &east, &into_wall, 500.0).is_err());
    assert!(state_at(&m, &TestWorld, &east, &into_wall, 100.0).is_ok());
}
