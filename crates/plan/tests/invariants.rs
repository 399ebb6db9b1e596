//! Property tests of the canonical dynamics (`flight::fly_edge`), the
//! whole state — position, attitude, energy, time, totals — not only the
//! kinematics (whose composition `model::kinematics` tests on its own):
//!
//! * flying a control for t1 then t2 equals flying it for t1 + t2;
//! * energy stays within [lower bound, E_max] at every sub-step boundary,
//!   the lower bound being E_0 minus the most the motor and avionics can draw
//!   in that time with no harvest at all;
//! * a tree's sun memo (`flight::SunAlongEdges`) changes no edge.
//!
//! The clearance of replayed samples and "every returned tour validates" are
//! checked on real scenarios in `crates/setup/tests/every_tour_validates.rs`.

mod common;

use proptest::prelude::*;
use solar_uav_model::kinematics::State;
use solar_uav_model::power::motor_power_w;
use solar_uav_plan::flight::{
    fly_edge, fly_tree_edge, EdgeStart, Environment, FlightModel, SunAlongEdges,
};

/// Clear everywhere; lit east of x = 0 (so that random flights cross the edge
/// of a shadow), the sun's own elevation deciding the rest.
struct HalfLit;

impl Environment for HalfLit {
    fn is_clear(&self, _x: f64, _y: f64, _z: f64) -> bool {
        true
    }
    fn is_lit(&self, x: f64, _y: f64, _z: f64, _t: f64) -> bool {
        x >= 0.0
    }
}

fn model(start_hour: u32) -> FlightModel {
    common::flight_model(&format!("2021-01-01T{start_hour:02}:00:00+11:00"), 8.0)
}

fn start(theta: f64, psi: f64, energy_wh: f64, t_s: f64) -> EdgeStart {
    EdgeStart {
        state: State {
            x_m: -300.0,
            y_m: 0.0,
            z_m: 5000.0,
            theta_rad: theta,
            psi_rad: psi,
        },
        energy_wh,
        t_s,
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Whole seconds, so that the sub-steps of the two flights and of the one
    /// coincide (the dynamics are defined on 1 s sub-steps).
    #[test]
    fn flying_t1_then_t2_equals_flying_t1_plus_t2(
        control in 0usize..25,
        theta in -0.1f64..0.1, psi in -7.0f64..7.0,
        e0 in 0.5f64..20.0, t0 in 0.0f64..3600.0,
        t1 in 1u32..400, t2 in 1u32..400,
        start_hour in 5u32..21,
    ) {
        let m = model(start_hour);
        let c = m.controls[control];
        let s = start(theta, psi, e0, t0.floor());
        let floor = f64::NEG_INFINITY;
        let mut none = |_: &_| false;
        let a = fly_edge(&m, &HalfLit, &s, &c, t1 as f64, floor, &mut none);
        let mid = EdgeStart { state: a.end, energy_wh: a.energy_wh, t_s: a.t_end_s };
        let b = fly_edge(&m, &HalfLit, &mid, &c, t2 as f64, floor, &mut none);
        let whole = fly_edge(&m, &HalfLit, &s, &c, (t1 + t2) as f64, floor, &mut none);
        // A violation would make the comparison meaningless: the pitch bound is the only one here.
        prop_assume!(a.violation.is_none() && b.violation.is_none() && whole.violation.is_none());
        prop_assert!((b.t_end_s - whole.t_end_s).abs() < 1e-9);
        for (u, v) in [
            (b.end.x_m, whole.end.x_m), (b.end.y_m, whole.end.y_m), (b.end.z_m, whole.end.z_m),
        ] {
            prop_assert!((u - v).abs() < 1e-6, "position {u} vs {v}");
        }
        prop_assert!((b.end.theta_rad - whole.end.theta_rad).abs() < 1e-12);
        prop_assert!((b.end.psi_rad - whole.end.psi_rad).abs() < 1e-9);
        prop_assert!((b.energy_wh - whole.energy_wh).abs() < 1e-6, "{} vs {}", b.energy_wh, whole.energy_wh);
        let sum = a.totals.plus(&b.totals);
        prop_assert!((sum.consumed_wh - whole.totals.consumed_wh).abs() < 1e-9);
        prop_assert!((sum.harvested_wh - whole.totals.harvested_wh).abs() < 1e-6);
        prop_assert!((sum.shadow_s - whole.totals.shadow_s).abs() < 1e-6);
    }

    /// A random sequence of controls of U with random durations: at every
    /// boundary E ≤ E_max and E ≥ E_0 − (P_m,max + P_0)·t, P_m,max the motor
    /// power at the steepest climb allowed (eq. (8) grows with θ over ±θ_max).
    #[test]
    fn energy_stays_between_the_no_harvest_bound_and_e_max(
        controls in proptest::collection::vec((0usize..25, 1.0f64..400.0), 1..12),
        e0 in 0.5f64..20.0,
        start_hour in 4u32..22,
    ) {
        let m = model(start_hour);
        let p_max = (0..=2000)
            .map(|i| -m.physics.theta_max_rad + 2.0 * m.physics.theta_max_rad * i as f64 / 2000.0)
            .map(|th| motor_power_w(&m.physics.airframe, th, m.physics.negative_thrust))
            .fold(f64::NEG_INFINITY, f64::max);
        prop_assert!((p_max - motor_power_w(&m.physics.airframe, m.physics.theta_max_rad, m.physics.negative_thrust)).abs() < 1e-9);
        let drain_w = p_max + m.physics.static_power_w;
        let mut s = start(0.0, 0.3, e0, 0.0);
        for (ci, duration) in controls {
            let c = m.controls[ci];
            let mut worst: Option<String> = None;
            let mut observe = |b: &solar_uav_plan::flight::Boundary| {
                let lower = e0 - drain_w * b.t_s / 3600.0;
                if b.energy_wh > m.physics.e_max_wh + 1e-12 || b.energy_wh < lower - 1e-9 {
                    worst.get_or_insert(format!("E = {} at t = {} (bounds {lower}, {})", b.energy_wh, b.t_s, m.physics.e_max_wh));
                }
                false
            };
            let e = fly_edge(&m, &HalfLit, &s, &c, duration, f64::NEG_INFINITY, &mut observe);
            prop_assert!(worst.is_none(), "{}", worst.unwrap());
            if e.violation.is_some() {
                break; // the pitch bound: the sequence ends here
            }
            s = EdgeStart { state: e.end, energy_wh: e.energy_wh, t_s: e.t_end_s };
        }
    }
}

/// Edges flown with one shared sun memo are, bit for bit, the edges flown
/// without: 4000 random edges from a few start instants (as a tree's
/// candidates and depths share them), with durations that give several
/// sub-step lengths for one instant, energy floors that stop some edges
/// early (so that a slot holds fewer sub-steps than the next edge needs) and
/// more instants than the memo has slots (so that slots are replaced).
#[test]
fn the_sun_memo_leaves_every_edge_unchanged() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let m = model(15);
    let memo = SunAlongEdges::default();
    let instants: Vec<f64> = (0..150)
        .map(|i| 60.0 * i as f64 + 0.25 * (i % 7) as f64)
        .collect();
    let goal = |x: f64, _y: f64, _z: f64| x > 1500.0;
    for case in 0..4000 {
        let t0 = instants[rng.random_range(0..if case % 2 == 0 { 6 } else { instants.len() })];
        let s = start(
            rng.random_range(-0.1..0.1),
            rng.random_range(-7.0..7.0),
            rng.random_range(0.5..20.0),
            t0,
        );
        let c = m.controls[rng.random_range(0..m.controls.len())];
        let duration = [120.0, 120.0, 60.5, 200.0][rng.random_range(0..4)];
        let floor = if rng.random_bool(0.3) {
            rng.random_range(0.0..15.0)
        } else {
            f64::NEG_INFINITY
        };
        let with = fly_tree_edge(
            &m,
            &HalfLit,
            &s,
            &c,
            duration,
            floor,
            Some(&goal),
            Some(&memo),
        );
        let without = fly_tree_edge(&m, &HalfLit, &s, &c, duration, floor, Some(&goal), None);
        // Debug prints each f64 so that it reads back to the same bits.
        assert_eq!(format!("{with:?}"), format!("{without:?}"), "case {case}");
    }
}
