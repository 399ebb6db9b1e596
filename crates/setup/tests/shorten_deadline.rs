//! Algorithm 3 under a deadline (`plan --time-limit`): past it, the backward
//! pass replays no suffix (the tour keeps Algorithm 2's path but for the last
//! tree's earliest goal entry); without one it tries every vertex, as the
//! paper has it, and is never longer.

use solar_uav_plan::shorten::shorten_tour;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::Algorithm;
use solar_uav_scenario::Scenario;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;

#[test]
fn algorithm_3_past_its_deadline_replays_no_suffix_and_without_one_tries_every_vertex() {
    let mut s = Scenario::paper();
    // The paper's K, at which Algorithm 3 shortens the built-in tour by many replacements.
    s.planner.k = 5000;
    let world = build_world(&s, "<built-in>").unwrap();
    let planning = prepare(&s, &world, "<built-in>").unwrap();
    let p = planning.problem();
    let (_, trees) = p.run_trees(Algorithm::EnergyRrtStar, &Termination::never());
    let shorten = |term: &Termination| {
        shorten_tour(&p.chain(), &p.shortening, &trees, &p.initial, term)
            .expect("Algorithm 2 found a tour to shorten")
    };
    let full = shorten(&Termination::never());
    assert!(full.replays > 0, "no suffix replayed");
    assert!(full.replacements > 1, "{} replacements", full.replacements);
    let past = shorten(&Termination::at(std::time::Instant::now()));
    assert_eq!(past.replays, 0);
    assert!(past.replacements <= 1, "{} replacements", past.replacements);
    assert_eq!(past.completion_before_s, full.completion_before_s);
    assert!(past.completion_after_s <= past.completion_before_s);
    assert!(full.completion_after_s < past.completion_after_s);
}
