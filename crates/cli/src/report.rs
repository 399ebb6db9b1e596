//! Wiring of the mission report (plots and report.html) after `solar-uav plan`.

use std::time::Instant;

use solar_uav_mission::planning::Planning;
use solar_uav_mission::world::World;
use solar_uav_mission::Scenario;
use solar_uav_plan::flight::SubstepPowers;
use solar_uav_plan::tour::Sample;
use solar_uav_report::mission_report::TourInput;

use crate::commands::ALGORITHMS;
use crate::Failure;

/// Writes the plots and `report.html` of a plan into `out`.
pub fn write_plan_report(
    out: &std::path::Path,
    scenario: &Scenario,
    world: &World,
    planning: &Planning,
    summary: &serde_json::Value,
    tour_rows: &[(&str, Vec<(Sample, SubstepPowers)>)],
    verdicts: &[Option<bool>],
) -> Result<(), Failure> {
    let t0 = Instant::now();
    let tours: Vec<TourInput> = ALGORITHMS
        .iter()
        .zip(verdicts)
        .map(|(name, verdict)| TourInput {
            name,
            rows: tour_rows
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, r)| r.as_slice()),
            verdict: *verdict,
        })
        .collect();
    let files = solar_uav_report::mission_report::write_plan_report(
        out, scenario, world, planning, summary, &tours,
    )
    .map_err(Failure::io)?;
    eprintln!(
        "wrote {} plots and {} in {:.2} s",
        files.len() - 1,
        out.join("report.html").display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
