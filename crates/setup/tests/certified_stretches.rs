//! The integrator skips the clearance and line-of-sight queries that a
//! certificate already answers (`Environment::clear_radius_m`,
//! `Environment::sight_ball`, lit or in shade). The skipping must be invisible: on seeded random
//! edges over the built-in towers, in still air and in a wind, flying with
//! the certificates gives the same edge, bit for bit, and the same sub-step
//! boundaries as asking the world at every sub-step, while asking it far
//! less often.

use std::cell::Cell;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use solar_uav_model::kinematics::State;
use solar_uav_plan::flight::{fly_edge, EdgeStart, Environment, SightBall};
use solar_uav_scenario::{Scenario, Wind, WindModel};
use solar_uav_setup::Prepared;

/// The planner's world with every query counted; with `certify` false it
/// hides the certificates (the trait's defaults: nothing known around a
/// point), so the integrator asks at every sub-step, as the fine reference.
struct Counted<'a> {
    world: &'a dyn Environment,
    certify: bool,
    clear_queries: Cell<usize>,
    lit_queries: Cell<usize>,
    /// Certificates of shade wider than a point.
    shade_balls: Cell<usize>,
}

// The counters are only touched from the test's thread.
unsafe impl Sync for Counted<'_> {}

impl<'a> Counted<'a> {
    fn new(world: &'a dyn Environment, certify: bool) -> Self {
        Self {
            world,
            certify,
            clear_queries: Cell::new(0),
            lit_queries: Cell::new(0),
            shade_balls: Cell::new(0),
        }
    }
}

impl Environment for Counted<'_> {
    fn is_clear(&self, x_m: f64, y_m: f64, z_m: f64) -> bool {
        self.clear_queries.set(self.clear_queries.get() + 1);
        self.world.is_clear(x_m, y_m, z_m)
    }
    fn is_lit(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> bool {
        self.lit_queries.set(self.lit_queries.get() + 1);
        self.world.is_lit(x_m, y_m, z_m, t_s)
    }
    fn clear_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> Option<f64> {
        if !self.certify {
            return self.is_clear(x_m, y_m, z_m).then_some(0.0);
        }
        self.clear_queries.set(self.clear_queries.get() + 1);
        self.world.clear_radius_m(x_m, y_m, z_m)
    }
    fn sight_ball(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> SightBall {
        if !self.certify {
            return SightBall {
                lit: self.is_lit(x_m, y_m, z_m, t_s),
                radius_m: 0.0,
                until_s: t_s,
            };
        }
        self.lit_queries.set(self.lit_queries.get() + 1);
        let ball = self.world.sight_ball(x_m, y_m, z_m, t_s);
        if !ball.lit && ball.radius_m > 0.0 {
            self.shade_balls.set(self.shade_balls.get() + 1);
        }
        ball
    }
}

/// What is compared: the edge and every boundary, as exact bit patterns.
fn flown(
    p: &Prepared,
    env: &dyn Environment,
    start: &EdgeStart,
    control: usize,
    duration_s: f64,
) -> String {
    let model = &p.planning.model;
    let mut boundaries = Vec::new();
    let edge = fly_edge(
        model,
        env,
        start,
        &model.controls[control],
        duration_s,
        0.2 * model.physics.e_max_wh,
        &mut |b| {
            boundaries.push(format!("{b:?}"));
            false
        },
    );
    format!("{edge:?}\n{}", boundaries.join("\n"))
}

/// Counts of what the random edges met: (edges, valid, collisions, shadowed
/// sub-steps seen, queries with certificates, queries without, certificates
/// of shade).
fn compare_on_random_edges(p: &Prepared, seed: u64, edges: usize) -> [usize; 7] {
    let env = &p.planning.env;
    let model = &p.planning.model;
    let (x0, x1, y0, y1) = p.world.terrain.extent_m();
    let horizon_s = env.shadow.slice_count() as f64 * env.shadow.slice_duration_s();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let certified = Counted::new(env, true);
    let fine = Counted::new(env, false);
    let mut counts = [0usize; 7];
    for _ in 0..edges {
        let x = rng.random_range(x0..=x1);
        let y = rng.random_range(y0..=y1);
        let floor = env
            .clearance
            .minimum_safe_altitude_m(x, y)
            .unwrap_or(p.world.terrain.max_height_m());
        let z = (floor + rng.random_range(-30.0..400.0)).min(model.ceiling_m - 1.0);
        let theta_max = model.physics.theta_max_rad;
        let start = EdgeStart {
            state: State {
                x_m: x,
                y_m: y,
                z_m: z,
                theta_rad: rng.random_range(-theta_max..=theta_max),
                psi_rad: rng.random_range(-3.2..3.2),
            },
            energy_wh: rng.random_range(0.21..1.0) * model.physics.e_max_wh,
            t_s: rng.random_range(0.0..horizon_s),
        };
        let control = rng.random_range(0..model.controls.len());
        let duration_s = rng.random_range(0.5..150.0);
        let with = flown(p, &certified, &start, control, duration_s);
        let without = flown(p, &fine, &start, control, duration_s);
        assert_eq!(
            with, without,
            "edge from {start:?}, control {control}, {duration_s} s"
        );
        counts[0] += 1;
        counts[1] += usize::from(with.contains("violation: None"));
        counts[2] += usize::from(with.contains("violation: Some(Collision"));
        counts[3] += with.matches("solar_w: 0.0, motor_w").count();
    }
    counts[4] = certified.clear_queries.get() + certified.lit_queries.get();
    counts[5] = fine.clear_queries.get() + fine.lit_queries.get();
    counts[6] = certified.shade_balls.get();
    counts
}

fn built_in(wind: Option<Wind>) -> Prepared {
    let mut s = Scenario::paper();
    if let Some(w) = wind {
        s.wind = w;
    }
    s.validate("<built-in>").expect("a valid scenario");
    Prepared::new(s, "<built-in>").expect("the scenario prepares")
}

/// Asserts that the random edges met valid edges, collisions and shade,
/// certificates of shade among them, and that the certificates saved most
/// queries.
fn assert_exercised(counts: [usize; 7]) {
    let [edges, valid, collisions, shaded, with, without, shade_balls] = counts;
    assert!(shade_balls > 100, "{shade_balls} certificates of shade");
    assert!(valid > edges / 10, "{valid} valid edges of {edges}");
    assert!(
        collisions > edges / 20,
        "{collisions} collisions in {edges} edges"
    );
    assert!(shaded > 100, "{shaded} sub-steps without sun");
    assert!(
        with * 2 < without,
        "{with} queries with certificates against {without} without"
    );
}

#[test]
fn certified_stretches_fly_every_edge_exactly_as_the_fine_queries_in_still_air() {
    let p = built_in(None);
    assert_exercised(compare_on_random_edges(&p, 7, 1500));
}

#[test]
fn certified_stretches_fly_every_edge_exactly_as_the_fine_queries_in_a_wind() {
    let p = built_in(Some(Wind {
        model: WindModel::Constant,
        speed_m_s: Some(6.0),
        from_deg: Some(250.0),
        ..Wind::default()
    }));
    assert!(p.planning.model.wind.is_some());
    assert_exercised(compare_on_random_edges(&p, 8, 1500));
}
