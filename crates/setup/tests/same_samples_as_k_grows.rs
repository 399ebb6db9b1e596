//! "Reusing the same samples as K grows" (section 5, Figure 12): a tree's
//! random draws for a leg come from the leg's own stream, four numbers per
//! iteration whatever is done with them, so the samples of K = 250 are the
//! first 250 of K = 500, for Algorithm 1 and Algorithm 2 alike, and every leg's
//! samples are the same whatever the other legs drew.

use rand::RngCore;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::{
    draw_sample, grow_tree, sample_stream, Algorithm, LegProblem, LegResult, TreeSettings, Vertex,
};
use solar_uav_scenario::Scenario;
use solar_uav_setup::world::build_world;
use solar_uav_setup::{prepare, Planning};

/// A 12 km × 12 km plateau with one peak and two sites, clouds off.
fn small() -> Scenario {
    solar_uav_testkit::fixtures::small_plateau()
}

#[test]
fn the_sample_stream_of_a_leg_is_a_prefix_for_any_k_and_any_goal_bias() {
    let s = small();
    let world = build_world(&s, "<test>").unwrap();
    let p = prepare(&s, &world, "<test>").unwrap();
    let b = p.settings.sample_box;
    let goal = &p.goals[0];
    let draws = |k: usize, bias: f64| {
        let mut rng = sample_stream(3, 1);
        let v: Vec<[f64; 3]> = (0..k)
            .map(|_| draw_sample(&mut rng, &b, goal, bias))
            .collect();
        (v, rng.next_u64())
    };
    let (short, _) = draws(500, 0.15);
    let (long, _) = draws(1000, 0.15);
    assert_eq!(short[..], long[..500]);
    // The stream stays aligned whatever the samples become: after 500 draws with
    // another goal bias the next raw number is the same.
    let (_, next_a) = draws(500, 0.15);
    let (other, next_b) = draws(500, 0.9);
    assert_eq!(next_a, next_b);
    assert_ne!(short, other, "the goal bias does change the samples");
    // Legs have their own streams.
    let mut l0 = sample_stream(3, 0);
    let mut l1 = sample_stream(3, 1);
    assert_ne!(l0.next_u64(), l1.next_u64());
}

/// The first leg's tree grown by `algorithm` with `settings` from the initial state.
fn grow_first_leg(p: &Planning, settings: &TreeSettings, algorithm: Algorithm) -> LegResult {
    let sun = solar_uav_plan::flight::SunAlongEdges::default();
    let leg = LegProblem {
        model: &p.model,
        env: &p.env,
        goal: &p.goals[0],
        settings,
        leg: 0,
        sun: &sun,
        arcs: &solar_uav_plan::trees::arcs_of_controls(&p.model, settings.delta_s),
    };
    grow_tree(
        &leg,
        Vertex::root(&p.initial),
        algorithm,
        false,
        &Termination::never(),
    )
}

#[test]
fn algorithm_1_with_k_250_grows_the_first_vertices_of_k_500() {
    let s = small();
    let world = build_world(&s, "<test>").unwrap();
    let p = prepare(&s, &world, "<test>").unwrap();
    let grow = |k: u64, algorithm: Algorithm| {
        let mut settings = p.settings.clone();
        settings.k = k;
        grow_first_leg(&p, &settings, algorithm)
    };
    let (a, b) = (grow(250, Algorithm::Rrt), grow(500, Algorithm::Rrt));
    assert!(
        a.tree.vertices.len() > 100,
        "{} vertices",
        a.tree.vertices.len()
    );
    assert!(b.tree.vertices.len() > a.tree.vertices.len());
    // Algorithm 1 never changes a vertex once made: K = 250's tree is K = 500's first part.
    // (Compared as text: a vertex outside the goal holds NaN, which is not equal to itself.)
    let text = |v: &[Vertex]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>();
    let n = a.tree.vertices.len();
    assert!(
        text(&a.tree.vertices) == text(&b.tree.vertices[..n]),
        "K = 250's tree is not the start of K = 500's"
    );
    // The test can fail: another seed grows another tree.
    let mut other = p.settings.clone();
    other.k = 250;
    other.seed += 1;
    let e = grow_first_leg(&p, &other, Algorithm::Rrt);
    assert!(text(&e.tree.vertices) != text(&a.tree.vertices));
    assert_eq!((a.samples, b.samples), (250, 500));
    // Algorithm 2 draws the same samples too (it may rewire earlier vertices, so its
    // trees are compared by the samples above, not vertex by vertex); the same K gives
    // the same tree.
    let (c, d) = (
        grow(250, Algorithm::EnergyRrtStar),
        grow(250, Algorithm::EnergyRrtStar),
    );
    assert!(text(&c.tree.vertices) == text(&d.tree.vertices));
}
