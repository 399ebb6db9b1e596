//! Prints the trees the planner grows on the built-in scenario, leg by leg
//! (a development aid): vertex count, energy and altitude distributions.
//!
//! `cargo run --release -p solar-uav-setup --example diagnose_trees [SEED] [K] [SCENARIO]`

use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::{grow_chained_trees, Algorithm, ChainProblem, GoalRegion, Vertex};
use solar_uav_scenario::Scenario;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(3)
        .cloned()
        .unwrap_or_else(|| "<built-in>".to_string());
    let mut s = match args.get(3) {
        Some(path) => {
            Scenario::from_toml_str_validated(&std::fs::read_to_string(path).unwrap(), path)
                .unwrap()
        }
        None => Scenario::paper(),
    };
    if let Some(seed) = args.get(1) {
        s.planner.seed = seed.parse().unwrap();
    }
    if let Some(k) = args.get(2) {
        s.planner.k = k.parse().unwrap();
    }
    let w = build_world(&s, &file).unwrap();
    let p = prepare(&s, &w, &file).unwrap();
    let goals: Vec<&dyn GoalRegion> = p.goals.iter().map(|g| g as &dyn GoalRegion).collect();
    let root = Vertex::root(&p.initial);
    {
        use solar_uav_plan::flight::Environment;
        let st = solar_uav_model::kinematics::State {
            x_m: 20_000.0,
            y_m: 15_000.0,
            z_m: 7976.0,
            theta_rad: 0.0,
            psi_rad: 0.0,
        };
        let (ps, pm, lit) = p.model.powers_at(&p.env, &st, 0.0, 60.0);
        println!(
            "probe: P_s {ps:.1} W, P_m {pm:.1} W, lit {lit}, clear {}",
            p.env.is_clear(st.x_m, st.y_m, st.z_m)
        );
    }
    for alg in [Algorithm::Rrt, Algorithm::EnergyRrtStar] {
        let t0 = std::time::Instant::now();
        let chain = ChainProblem {
            model: &p.model,
            env: &p.env,
            goals: &goals,
            settings: &p.settings,
        };
        let c = grow_chained_trees(&chain, root, alg, &Termination::never());
        println!(
            "{alg:?}: {:.2} s, failed leg {:?}",
            t0.elapsed().as_secs_f64(),
            c.failed_leg
        );
        if c.failed_leg.is_none() {
            let t1 = std::time::Instant::now();
            let sh = solar_uav_plan::shorten::shorten_tour(
                &chain,
                &solar_uav_setup::planning::shorten_settings(),
                &c,
                &p.initial,
                &Termination::never(),
            );
            println!(
                "  Algorithm 3: {:?} in {:.2} s",
                sh.map(|x| (
                    x.completion_before_s,
                    x.completion_after_s,
                    x.replacements,
                    x.replays
                )),
                t1.elapsed().as_secs_f64()
            );
        }
        for (i, leg) in c.legs.iter().enumerate() {
            let v = &leg.tree.vertices;
            let mut e: Vec<f64> = v.iter().map(|x| x.energy_wh).collect();
            e.sort_by(f64::total_cmp);
            let mut z: Vec<f64> = v.iter().map(|x| x.state.z_m).collect();
            z.sort_by(f64::total_cmp);
            let q = |a: &[f64], f: f64| a[((a.len() - 1) as f64 * f) as usize];
            let entered = v.iter().filter(|x| x.goal_entry_s.is_some()).count();
            let tmax = v.iter().map(|x| x.t_s).fold(0.0, f64::max);
            let first = v
                .iter()
                .filter_map(|x| x.goal_entry_s.map(|t| (t, x.energy_wh)))
                .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
            println!(
                "  earliest entry t {:.0} s with E {:.2} Wh",
                first.0, first.1
            );
            let dead = leg.tree.dead.iter().filter(|d| **d).count();
            let span = |f: &dyn Fn(&Vertex) -> f64| {
                v.iter()
                    .map(f)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, b| {
                        (a.0.min(b), a.1.max(b))
                    })
            };
            println!(
                "  t max {tmax:.0} s, dead {dead}, vertices {}, x {:.0?}, y {:.0?}, z {:.0?}",
                v.len(),
                span(&|x| x.state.x_m),
                span(&|x| x.state.y_m),
                span(&|x| x.state.z_m)
            );
            let mut kinds = std::collections::BTreeMap::new();
            for (k, vx) in v
                .iter()
                .enumerate()
                .filter(|(k, _)| leg.tree.dead[*k])
                .take(200)
            {
                let _ = k;
                for c in &p.model.controls {
                    let e = solar_uav_plan::flight::fly_tree_edge(
                        &p.model,
                        &p.env,
                        &solar_uav_plan::flight::EdgeStart {
                            state: vx.state,
                            energy_wh: vx.energy_wh,
                            t_s: vx.t_s,
                        },
                        c,
                        120.0,
                        p.settings.energy_floor_wh,
                        None,
                        None,
                    );
                    let key = match e.violation {
                        None => "ok".to_string(),
                        Some(solar_uav_plan::flight::EdgeViolation::Collision { .. }) => {
                            format!("collision z{:.0}", (vx.state.z_m / 10.0).round() * 10.0)
                        }
                        Some(x) => format!("{x:?}").chars().take(12).collect(),
                    };
                    *kinds.entry(key).or_insert(0) += 1;
                }
            }
            println!("  dead-vertex control outcomes: {kinds:?}");
            if let Some(vx) = v
                .iter()
                .enumerate()
                .find(|(k, _)| leg.tree.dead[*k])
                .map(|(_, x)| x)
            {
                println!("  a dead vertex: {:?}", vx);
            }
            let root = v[0];
            println!(
                "  leg {i} → {}: {} vertices, root E {:.2} Wh z {:.0} t {:.0}; E q10/50/90 {:.1}/{:.1}/{:.1}; z q10/50/90 {:.0}/{:.0}/{:.0}; {entered} entered; goal {:?}; improvements {} rewires {} refused {}",
                p.goal_names[i], v.len(), root.energy_wh, root.state.z_m, root.t_s,
                q(&e, 0.1), q(&e, 0.5), q(&e, 0.9), q(&z, 0.1), q(&z, 0.5), q(&z, 0.9),
                leg.goal_vertex.map(|g| (v[g as usize].energy_wh, v[g as usize].t_s)),
                leg.parent_improvements, leg.rewires, leg.rewires_refused
            );
        }
    }
}
