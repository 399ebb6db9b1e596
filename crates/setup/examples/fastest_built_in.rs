//! Plans the built-in scenario (or a scenario file) with `fastest`, checks
//! the tour by replay and by the independent validator, and prints the
//! completion time against the connected lower bound and today's
//! straight-gap bound.
//!
//! `cargo run --release -p solar-uav-setup --example fastest_built_in -- [OPTIONS]`
//!
//! Options: `--scenario FILE`, `--e0 WH` (E_0), `--start HH:MM` (local start
//! time), `--reserve WH` (energy reserve), `--sphere R` (spherical
//! neighbourhoods of radius R [m]), `--trees` (also run Algorithms 1–3
//! and print Algorithm 3's completion time), `--no-fallback` (no trees when
//! `fastest` finds nothing), `--csv FILE` (the tour's trajectory samples),
//! `--sun-budget` (the net power of circling over the depot 5 m under the
//! ceiling every 15 minutes for 3 hours from the start).

use std::time::Instant;

use solar_uav_plan::bound::{connected_lower_bound, BoundInput};
use solar_uav_plan::fastest::{plan_fastest_with, FastestSettings};
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::sample_tour;
use solar_uav_plan::validate::validate_tour;
use solar_uav_scenario::Scenario;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;
use solar_uav_world::neighbourhood::Neighbourhood;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let (mut s, file) = match value("--scenario") {
        Some(path) => {
            let text = std::fs::read_to_string(&path).expect("readable scenario file");
            (
                Scenario::from_toml_str_validated(&text, &path).expect("valid scenario"),
                path,
            )
        }
        None => (Scenario::paper(), "<built-in>".to_string()),
    };
    if let Some(e0) = value("--e0") {
        s.energy.e0_wh = e0.parse().expect("--e0 WH");
    }
    if let Some(r) = value("--reserve") {
        s.energy.reserve_wh = r.parse().expect("--reserve WH");
    }
    if let Some(r) = value("--sphere") {
        s.neighbourhood.shape = solar_uav_scenario::ShapeKind::Sphere;
        s.neighbourhood.radius_m = r.parse().expect("--sphere R");
    }
    if let Some(t) = value("--start") {
        let date = s
            .time
            .start_local
            .split('T')
            .next()
            .unwrap_or("2021-01-01")
            .to_string();
        s.time.start_local = format!("{date}T{t}:00");
    }
    s.validate(&file)
        .expect("valid scenario after the overrides");
    let t_world = Instant::now();
    let world = build_world(&s, &file).expect("world");
    let planning = prepare(&s, &world, &file).expect("planning");
    eprintln!(
        "world and planner's maps built in {:.2} s (not part of the planning time)",
        t_world.elapsed().as_secs_f64()
    );
    let problem = planning.problem();
    let settings = FastestSettings {
        fallback_to_trees: !args.iter().any(|a| a == "--no-fallback"),
        ..FastestSettings::default()
    };
    let run = plan_fastest_with(&problem, &Termination::never(), &settings);
    let setup = planning.validation_setup(&s, &world);
    // The bound over the validator's neighbourhoods (the scenario's, not cut at the ceiling).
    let goals: Vec<Neighbourhood> = setup.goals.clone();
    let t_bound = Instant::now();
    let bound = connected_lower_bound(&BoundInput {
        start_m: [
            planning.initial.state.x_m,
            planning.initial.state.y_m,
            planning.initial.state.z_m,
        ],
        goals: &goals,
        terrain: &world.terrain,
        safety_distance_m: s.mission.safety_distance_m,
        ceiling_m: s.mission.ceiling_m,
        speed_m_s: s.aircraft.speed_m_s,
        epsilon_m: 10.0,
        max_rounds: 64,
    });
    let bound_time = t_bound.elapsed().as_secs_f64();
    let today_h = solar_uav_plan::bound::straight_gap_lower_bound_s(
        [
            planning.initial.state.x_m,
            planning.initial.state.y_m,
            planning.initial.state.z_m,
        ],
        &goals,
        s.aircraft.speed_m_s,
    ) / 3600.0;
    println!(
        "scenario {file}: E0 {} Wh, start {}, reserve {} Wh",
        s.energy.e0_wh, s.time.start_local, s.energy.reserve_wh
    );
    println!(
        "connected lower bound: {:.4} h (L_h {:.1} m, L_v {:.1} m, avoids all blocked: {}, {} obstacle components; {:.3} s); straight-gap bound {:.4} h",
        bound.time_s / 3600.0,
        bound.horizontal_m,
        bound.vertical_m,
        bound.avoids_all_blocked,
        bound.obstacle_components,
        bound_time,
        today_h
    );
    match &run.outcome {
        Outcome::Feasible(t) => {
            let rows = sample_tour(
                &planning.model,
                &planning.env,
                &planning.initial,
                &t.segments,
            );
            let samples: Vec<_> = rows.iter().map(|(x, _)| *x).collect();
            let report = validate_tour(&setup, &t.segments, &samples);
            let c = t.completion_s();
            let zmin = samples
                .iter()
                .map(|x| x.state.z_m)
                .fold(f64::INFINITY, f64::min);
            let zmax = samples
                .iter()
                .map(|x| x.state.z_m)
                .fold(f64::NEG_INFINITY, f64::max);
            println!(
                "fastest: completion {:.4} h ({:.0} s), {:.3}x the bound, residual {:.2} Wh, min energy {:.2} Wh, harvested {:.1} Wh, consumed {:.1} Wh, in shadow {:.1} %, altitude {:.0}..{:.0} m, {} segments, planning {:.3} s",
                c / 3600.0,
                c,
                c / bound.time_s,
                t.residual_energy_wh(),
                t.replay.min_energy_wh,
                t.totals().harvested_wh,
                t.totals().consumed_wh,
                100.0 * t.totals().shadow_s / c.max(1e-9),
                zmin,
                zmax,
                t.segments.len(),
                run.planning_time_s
            );
            println!(
                "entries [s]: {:?}",
                t.replay
                    .goal_entries_s
                    .iter()
                    .map(|x| x.round())
                    .collect::<Vec<_>>()
            );
            match &report.violation {
                None => println!(
                    "independent check: valid (min clearance {:.1} m, max position difference {:.3} m, max energy difference {:.4} Wh)",
                    report.min_clearance_m, report.max_position_difference_m, report.max_energy_difference_wh
                ),
                Some(v) => println!("independent check: REJECTED: {v}"),
            }
            if let Some(path) = value("--csv") {
                let mut out =
                    String::from("t_s,x_m,y_m,z_m,theta_rad,psi_rad,mu_rad_s,phi_rad,energy_wh\n");
                for x in &samples {
                    out.push_str(&format!(
                        "{},{:.2},{:.2},{:.2},{:.6},{:.6},{:.3e},{:.5},{:.4}\n",
                        x.t_s,
                        x.state.x_m,
                        x.state.y_m,
                        x.state.z_m,
                        x.state.theta_rad,
                        x.state.psi_rad,
                        x.control.mu_rad_s,
                        x.control.phi_rad,
                        x.energy_wh
                    ));
                }
                std::fs::write(&path, out).expect("writable --csv file");
            }
        }
        Outcome::Infeasible { failed_leg, .. } => {
            println!(
                "fastest: no tour (leg {failed_leg}), planning {:.3} s",
                run.planning_time_s
            );
        }
    }
    if args.iter().any(|a| a == "--sun-budget") {
        let bank = solar_uav_plan::fastest::energy::loiter_bank_rad(
            s.aircraft.bank_max_deg.to_radians(),
            s.aircraft.speed_m_s,
            1.2,
        );
        let mut state = planning.initial.state;
        state.z_m = s.mission.ceiling_m - 5.0;
        for k in 0..=12 {
            let t = k as f64 * 900.0;
            let (net, _) = solar_uav_plan::fastest::energy::circling_net_power_w(
                &planning.model,
                &planning.env,
                &state,
                bank,
                t,
                20.0,
            );
            println!(
                "circling over the depot at {:.0} m, start + {:>3} min: net {net:+.1} W",
                state.z_m,
                k * 15
            );
        }
    }
    if args.iter().any(|a| a == "--trees") {
        let t0 = Instant::now();
        let runs = problem.run_all(&Termination::never());
        match &runs.shortened.outcome {
            Outcome::Feasible(t) => println!(
                "Algorithm 3: completion {:.4} h ({:.1} s to plan)",
                t.completion_s() / 3600.0,
                t0.elapsed().as_secs_f64()
            ),
            Outcome::Infeasible { .. } => println!("Algorithm 3: no tour"),
        }
    }
}
