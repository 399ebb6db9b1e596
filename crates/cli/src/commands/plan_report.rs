//! The mission report (plots and report.html) after `solar-uav plan`.

use std::path::Path;
use std::time::Instant;

use solar_uav_report::mission_report::{write_plan_report as write_report, TourInput};
use solar_uav_setup::Prepared;

use crate::Failure;

/// Writes the plots and `report.html` of a plan into `out`.
pub(crate) fn write_plan_report(
    out: &Path,
    prepared: &Prepared,
    summary: &serde_json::Value,
    tours: &[TourInput],
) -> Result<(), Failure> {
    let t0 = Instant::now();
    let files = write_report(out, prepared, summary, tours).map_err(Failure::io)?;
    eprintln!(
        "wrote {} plots and {} in {:.2} s",
        files.len() - 1,
        out.join("report.html").display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
