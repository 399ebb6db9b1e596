//! Table 3 of the paper as `solar-uav plan` prints it and `report.html`
//! shows it: its rows, read from `summary.json`, and their formatting.

use solar_uav_plan::Method;

/// Table 3's rows: label, key of `summary.json`, scale, decimals (as
/// `solar-uav plan` prints them); the paper's rows and, after the completion
/// time, its ratio to the proven lower bound (the optimality gap); after the
/// energies, the battery margin: the least energy along the tour and when.
pub const TABLE3_ROWS: [(&str, &str, f64, usize); 9] = [
    ("Completion time [h]", "completion_time_h", 1.0, 2),
    ("Completion / bound [×]", "completion_over_bound", 1.0, 2),
    ("Residual energy [Wh]", "residual_energy_wh", 1.0, 1),
    ("Energy consumption [Wh]", "energy_consumed_wh", 1.0, 1),
    ("Energy harvesting [Wh]", "energy_harvested_wh", 1.0, 1),
    ("Least energy [Wh]", "least_energy_wh", 1.0, 1),
    (
        "Least energy at [min]",
        "least_energy_time_s",
        1.0 / 60.0,
        0,
    ),
    ("In-shadow ratio [%]", "in_shadow_ratio", 100.0, 1),
    ("Planning time [s]", "planning_time_s", 1.0, 2),
];

/// A cell of Table 3, formatted as on screen (`—` without a value).
pub fn table3_cell(
    summary: &serde_json::Value,
    method: Method,
    key: &str,
    scale: f64,
    decimals: usize,
) -> String {
    let a = &summary["algorithms"][method.name()];
    match a[key].as_f64() {
        Some(v) if a["feasible"].as_bool() == Some(true) || key == "planning_time_s" => {
            format!("{:.*}", decimals, v * scale)
        }
        _ => "—".to_string(),
    }
}

/// The methods `summary.json` has an entry for, in the order of [`Method::ALL`].
pub fn table3_methods(summary: &serde_json::Value) -> Vec<Method> {
    Method::ALL
        .into_iter()
        .filter(|m| summary["algorithms"].get(m.name()).is_some())
        .collect()
}

/// The proven lower bound on the completion time of `summary.json` [h], as
/// method `m`'s entry gives it (the same for every method; NaN if absent).
pub fn table3_lower_bound_h(summary: &serde_json::Value, m: Method) -> f64 {
    summary["algorithms"][m.name()]["lower_bound_h"]
        .as_f64()
        .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_cells_follow_the_feasibility() {
        let s = serde_json::json!({"algorithms": {
            "rrt": {"feasible": true, "completion_time_h": 2.346, "planning_time_s": 1.0},
            "rrt_star": {"feasible": false, "completion_time_h": null, "planning_time_s": 1.234},
        }});
        assert_eq!(
            table3_cell(&s, Method::Rrt, "completion_time_h", 1.0, 2),
            "2.35"
        );
        assert_eq!(
            table3_cell(&s, Method::RrtStar, "completion_time_h", 1.0, 2),
            "—"
        );
        assert_eq!(
            table3_cell(&s, Method::RrtStar, "planning_time_s", 1.0, 2),
            "1.23"
        );
    }
}
