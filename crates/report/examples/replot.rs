//! Redraws the plots and report.html of a `solar-uav plan` output folder
//! from its summary.json and trajectory.csv files, without planning again
//! (for working on the figures): `cargo run --release -p solar-uav-report --example replot DIR`.

use solar_uav_io::outputs::read_trajectory_csv;
use solar_uav_plan::flight::SubstepPowers;
use solar_uav_plan::Method;
use solar_uav_report::mission_report::{write_plan_report, TourInput};
use solar_uav_scenario::Scenario;

fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).expect("usage: replot DIR"));
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("DIR/summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let scenario: Scenario =
        serde_json::from_value(summary["scenario"].clone()).expect("a scenario");
    let prepared = solar_uav_setup::Prepared::new(scenario, "summary.json").expect("planning");
    let mut rows = Vec::new();
    for method in Method::ALL {
        let path = dir.join(method.name()).join("trajectory.csv");
        let r = std::fs::read_to_string(&path).ok().map(|t| {
            let samples = read_trajectory_csv(&t, &path.display().to_string()).expect("CSV");
            let powers = t.lines().skip(1).map(|l| {
                let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap_or(0.0)).collect();
                SubstepPowers {
                    solar_w: f[9],
                    motor_w: f[10],
                    lit: f[11] > 0.5,
                }
            });
            samples.into_iter().zip(powers).collect::<Vec<_>>()
        });
        rows.push((method, r));
    }
    let tours: Vec<TourInput> = rows
        .iter()
        .map(|(m, r)| TourInput {
            method: *m,
            rows: r.as_deref(),
            verdict: r.as_ref().map(|_| true),
        })
        .collect();
    let t0 = std::time::Instant::now();
    let files = write_plan_report(&dir, &prepared, &summary, &tours).expect("report");
    eprintln!(
        "{} files in {:.2} s",
        files.len(),
        t0.elapsed().as_secs_f64()
    );
}
