//! `solar-uav validate DIR/METHOD`: the independent re-simulation of a planned tour.

use std::path::PathBuf;

use clap::Args;

use crate::outln;
use crate::Failure;

/// Arguments of `solar-uav validate`.
#[derive(Args, Debug)]
#[command(
    after_help = "The check flies the tour's controls again with its own integrator (RK4, the sun at every step,
ray-marched shadow, exact distance to the terrain) and tests the paper's constraints (10a)-(10e):
every site's neighbourhood entered in order and the depot's last, never closer to the terrain than
the safety distance, the battery never empty (or below the reserve), the pitch within its limit
and the altitude under the ceiling; and that trajectory.csv is the replay of controls.csv.

Examples:
  solar-uav validate out/fastest
  solar-uav validate my-plan/shortened

Exit status: 0 valid; 1 invalid (the line names the first violation and its time); 2 bad input
(not a tour folder DIR/METHOD, or a file that cannot be read)."
)]
pub struct ValidateArgs {
    /// A tour folder written by `solar-uav plan`, e.g. out/rrt_star (its parent holds summary.json).
    pub tour: PathBuf,
}

/// `solar-uav validate DIR/ALG`: re-simulates the tour independently and checks (10a)–(10e).
pub fn validate(args: ValidateArgs) -> Result<(), Failure> {
    let dir = &args.tour;
    let summary_path = solar_uav_io::summary_reader::tour_folder(dir)
        .map_err(Failure::input)?
        .summary_path;
    let read = |p: &std::path::Path| {
        solar_uav_io::summary_reader::read_input_file(p).map_err(Failure::input)
    };
    let summary_text = read(&summary_path)?;
    let name = summary_path.display().to_string();
    let scenario = solar_uav_io::summary_reader::read_summary_scenario(&summary_text, &name)
        .map_err(Failure::input)?;
    // A re-planned tour starts where summary.json's initial_state says, not at the depot.
    let air_start = solar_uav_io::summary_reader::read_summary_air_start(&summary_text, &name)
        .map_err(Failure::input)?;
    let controls_path = dir.join("controls.csv");
    let segments = solar_uav_io::outputs::read_controls_csv(
        &read(&controls_path)?,
        &controls_path.display().to_string(),
    )
    .map_err(Failure::input)?;
    let traj_path = dir.join("trajectory.csv");
    let samples = match traj_path.exists().then(|| read(&traj_path)).transpose()? {
        Some(t) => solar_uav_io::outputs::read_trajectory_csv(&t, &traj_path.display().to_string())
            .map_err(Failure::input)?,
        None => Vec::new(),
    };
    // The world (clearance map) only once every input file has been read and checked.
    let prepared = solar_uav_setup::Prepared::new_from(scenario, &name, air_start.as_ref())?;
    let report = solar_uav_plan::validate::validate_tour_measuring_clearance(
        &prepared.validation_setup(),
        &segments,
        &samples,
    );
    if let Some(v) = &report.violation {
        outln!("INVALID {}: {v}", dir.display());
        return Err(Failure {
            code: 1,
            message: format!("{}: {v}", dir.display()),
        });
    }
    // The replay must reproduce the trajectory the planner wrote.
    if !samples.is_empty()
        && (report.max_position_difference_m > 1.0 || report.max_energy_difference_wh > 0.1)
    {
        let msg = format!(
            "{}: trajectory.csv is not the replay of controls.csv (position differs by up to {:.3} m, energy by {:.4} Wh)",
            dir.display(),
            report.max_position_difference_m,
            report.max_energy_difference_wh
        );
        outln!("INVALID {msg}");
        return Err(Failure {
            code: 1,
            message: msg,
        });
    }
    outln!(
        "valid {}: {} steps of ≤ 1 s; sites entered at {:?} s; least energy {:.3} Wh; least clearance {:.1} m (measured; the check proved at least {} m, d_s, at every step); final energy {:.3} Wh; replay matches trajectory.csv to {:.3} m and {:.4} Wh",
        dir.display(),
        report.steps,
        report.goal_entries_s.iter().map(|t| t.round() as i64).collect::<Vec<_>>(),
        report.min_energy_wh,
        report.measured_min_clearance_m,
        prepared.scenario.mission.safety_distance_m,
        report.final_energy_wh,
        report.max_position_difference_m,
        report.max_energy_difference_wh
    );
    Ok(())
}
