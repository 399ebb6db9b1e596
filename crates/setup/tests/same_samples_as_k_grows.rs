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

/// Everything a leg's result holds, as text (NaN compares equal to itself here).
fn leg_text(r: &LegResult) -> String {
    format!(
        "{:?} {:?} {:?} {:?} {:?} {} {} {} {}",
        r.tree.vertices,
        r.tree.children,
        r.tree.dead,
        r.tree.past_goal,
        r.goal_vertex,
        r.samples,
        r.parent_improvements,
        r.rewires,
        r.rewires_refused
    )
}

#[test]
fn trees_grown_once_for_every_k_give_each_k_the_trees_and_tour_of_its_own_run() {
    use solar_uav_plan::each_k::grow_chained_trees_at_each_k;
    use solar_uav_plan::trees::{grow_chained_trees, ChainProblem};
    // The built-in scenario, where these K fail, share the first legs' goal vertices and
    // part at later legs (seed 1: K = 300 and 400 hand over different vertices after the
    // second leg, K = 400 and 600 after the third).
    let mut s = Scenario::paper();
    s.planner.k = 600;
    let world = build_world(&s, "<built-in>").unwrap();
    let p = prepare(&s, &world, "<built-in>").unwrap();
    let ks = [200, 300, 400, 600];
    let (mut shared, mut parted) = (0, 0);
    for algorithm in [Algorithm::Rrt, Algorithm::EnergyRrtStar] {
        let problem = p.problem();
        let at_each = grow_chained_trees_at_each_k(
            &problem.chain(),
            Vertex::root(&p.initial),
            algorithm,
            &ks,
        );
        assert_eq!(at_each.len(), ks.len());
        for (&k, (trees, seconds)) in ks.iter().zip(&at_each) {
            let mut alone = problem.settings.clone();
            alone.k = k;
            let chain = ChainProblem {
                settings: &alone,
                ..problem.chain()
            };
            let own = grow_chained_trees(
                &chain,
                Vertex::root(&p.initial),
                algorithm,
                &Termination::never(),
            );
            assert_eq!(trees.failed_leg, own.failed_leg, "{algorithm:?}, K = {k}");
            assert_eq!(trees.legs.len(), own.legs.len(), "{algorithm:?}, K = {k}");
            for (leg, (a, b)) in trees.legs.iter().zip(&own.legs).enumerate() {
                assert!(
                    leg_text(a) == leg_text(b),
                    "{algorithm:?}, K = {k}: leg {leg} differs from its own run"
                );
            }
            assert!(seconds.is_finite() && *seconds >= 0.0);
        }
        // Both ways are exercised: later legs grown from one root for two K, and from two.
        for pair in at_each.windows(2) {
            for (a, b) in pair[0].0.legs.iter().zip(&pair[1].0.legs).skip(1) {
                if format!("{:?}", a.tree.vertices[0]) == format!("{:?}", b.tree.vertices[0]) {
                    shared += 1;
                } else {
                    parted += 1;
                }
            }
        }
        // The runs of the sweep: the same outcomes as one run per K, in the order asked, in
        // more than one growth (more distinct K than MAX_K_PER_GROWTH).
        let asked = [400, 200, 400, 600, 300, 20, 50, 100, 150, 250, 350];
        assert!(asked.len() - 1 > solar_uav_plan::planner::MAX_K_PER_GROWTH);
        let runs = problem.run_trees_at_each_k(algorithm, &asked);
        for (&k, run) in asked.iter().zip(&runs) {
            let mut alone = p.problem();
            alone.settings.k = k;
            let (own, _) = alone.run_trees(algorithm, &Termination::never());
            assert_eq!(run.vertices, own.vertices, "{algorithm:?}, K = {k}");
            assert_eq!(
                format!("{:?}", run.outcome),
                format!("{:?}", own.outcome),
                "{algorithm:?}, K = {k}"
            );
        }
    }
    assert!(shared > 0 && parted > 0, "shared {shared}, parted {parted}");
}
