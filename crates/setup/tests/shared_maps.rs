//! `prepare_sharing_maps`, which a sweep over start times uses: plans
//! prepared on one world share one clearance map when it would be the same
//! map and one shadow map per sun direction, build another when it would
//! differ, and plan exactly as `prepare`.

use std::sync::Arc;

use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::Algorithm;
use solar_uav_scenario::Scenario;
use solar_uav_setup::world::build_world;
use solar_uav_setup::{prepare, prepare_sharing_maps, SharedMaps};

fn at_start(s: &Scenario, start_local: &str) -> Scenario {
    let mut c = s.clone();
    c.time.start_local = start_local.to_string();
    c
}

#[test]
fn plans_on_one_world_share_their_maps_and_plan_as_prepare_does() {
    let mut s = Scenario::paper();
    s.planner.k = 150;
    let world = build_world(&s, "<built-in>").unwrap();
    let shared = SharedMaps::default();
    let morning = at_start(&s, "2021-01-01T09:00:00");
    let noon = at_start(&s, "2021-01-01T12:30:00");
    let a = prepare_sharing_maps(&morning, &world, "<built-in>", &shared).unwrap();
    let b = prepare_sharing_maps(&noon, &world, "<built-in>", &shared).unwrap();
    assert!(
        Arc::ptr_eq(&a.env.clearance, &b.env.clearance),
        "another start time builds the clearance map again"
    );

    // The noon plan's slice i sees the sun of the morning plan's slice i + 70 (3.5 h of
    // 180 s slices later): one map for both.
    assert_eq!(a.env.shadow.slice_duration_s(), 180.0);
    for i in [0, 3, 40] {
        assert!(std::ptr::eq(
            a.env.shadow.map_for_slice(i + 70),
            b.env.shadow.map_for_slice(i)
        ));
    }
    assert!(!std::ptr::eq(
        a.env.shadow.map_for_slice(3),
        b.env.shadow.map_for_slice(3)
    ));

    // A larger safety distance is another map.
    let mut wider = noon.clone();
    wider.mission.safety_distance_m += 20.0;
    let c = prepare_sharing_maps(&wider, &world, "<built-in>", &shared).unwrap();
    assert!(!Arc::ptr_eq(&b.env.clearance, &c.env.clearance));
    assert!(c.env.clearance.safety_distance_m() > b.env.clearance.safety_distance_m());

    // The shared map answers as the one `prepare` builds, and the plan is the same.
    let alone = prepare(&noon, &world, "<built-in>").unwrap();
    let (x0, x1, y0, y1) = world.terrain.extent_m();
    for i in 0..=40 {
        for j in 0..=40 {
            let x = x0 + (x1 - x0) * i as f64 / 40.0;
            let y = y0 + (y1 - y0) * j as f64 / 40.0;
            assert_eq!(
                b.env
                    .clearance
                    .minimum_safe_altitude_m(x, y)
                    .map(f64::to_bits),
                alone
                    .env
                    .clearance
                    .minimum_safe_altitude_m(x, y)
                    .map(f64::to_bits),
                "at ({x}, {y})"
            );
        }
    }
    let tour = |p: &solar_uav_setup::Planning| {
        let (run, _) = p.problem().run_trees(Algorithm::Rrt, &Termination::never());
        format!("{:?}", run.outcome)
    };
    assert_eq!(tour(&b), tour(&alone));
}
