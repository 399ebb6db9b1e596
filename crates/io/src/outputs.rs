//! The files `solar-uav plan` writes and `solar-uav validate` reads:
//! `controls.csv`, `trajectory.csv` and `summary.json`.
//!
//! Numbers are printed with Rust's shortest round-trip formatting (controls)
//! or fixed decimals (trajectory), both deterministic, so that the same
//! scenario and seed give byte-identical files.

use std::io::Write;

use serde_json::{json, Value};
use solar_uav_model::kinematics::{Control, State};
use solar_uav_plan::flight::SubstepPowers;
use solar_uav_plan::planner::{AlgorithmRun, Outcome};
use solar_uav_plan::tour::{Sample, Segment};
use solar_uav_plan::Method;

use solar_uav_scenario::{Scenario, ShapeKind};
use solar_uav_setup::{Planning, Prepared};

/// Header of `controls.csv`.
pub const CONTROLS_HEADER: &str = "start_s,duration_s,mu_rad_s,phi_rad";
/// Header of `trajectory.csv`.
pub const TRAJECTORY_HEADER: &str = "t_s,x_m,y_m,z_m,theta_rad,psi_rad,mu_rad_s,phi_rad,energy_wh,p_solar_w,p_motor_w,lit,clearance_m,lat_deg,lon_deg,alt_amsl_m";
/// Header of `trajectory.csv` before the geographic columns were appended (still read).
/// The columns `trajectory.csv` appends in a wind: the wind at the row [m/s,
/// east-north-up], the airspeed V and the ground speed |air velocity + wind|.
pub const TRAJECTORY_WIND_COLUMNS: &str =
    "wind_east_m_s,wind_north_m_s,wind_up_m_s,airspeed_m_s,ground_speed_m_s";
/// The header of an older `trajectory.csv` without the geographic columns.
pub const TRAJECTORY_HEADER_WITHOUT_GEOGRAPHY: &str = "t_s,x_m,y_m,z_m,theta_rad,psi_rad,mu_rad_s,phi_rad,energy_wh,p_solar_w,p_motor_w,lit,clearance_m";

/// Writes `controls.csv`: one row per segment, its start time and duration
/// [s], μ [rad/s] and φ [rad].
pub fn write_controls_csv(w: &mut dyn Write, segments: &[Segment]) -> std::io::Result<()> {
    writeln!(w, "{CONTROLS_HEADER}")?;
    let mut t = 0.0;
    for s in segments {
        writeln!(
            w,
            "{},{},{},{}",
            t, s.duration_s, s.control.mu_rad_s, s.control.phi_rad
        )?;
        t += s.duration_s;
    }
    Ok(())
}

fn parse_rows(text: &str, file: &str, header: &str) -> Result<Vec<Vec<f64>>, String> {
    let mut lines = text.lines().enumerate();
    let Some((_, first)) = lines.next() else {
        return Err(format!("{file}: empty file; expected the header {header}"));
    };
    if first.trim() != header {
        return Err(format!(
            "{file}:1: header {:?}; expected {header}",
            first.trim()
        ));
    }
    let names: Vec<&str> = header.split(',').collect();
    let mut rows = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != names.len() {
            return Err(format!(
                "{file}:{}: {} fields; expected {} ({header})",
                i + 1,
                fields.len(),
                names.len()
            ));
        }
        let mut row = Vec::with_capacity(fields.len());
        for (k, f) in fields.iter().enumerate() {
            let v: f64 = f.trim().parse().map_err(|_| {
                format!(
                    "{file}:{}: column {} = {:?}: expected a number",
                    i + 1,
                    names[k],
                    f.trim()
                )
            })?;
            if !v.is_finite() {
                return Err(format!(
                    "{file}:{}: column {} = {v}: expected a finite number",
                    i + 1,
                    names[k]
                ));
            }
            row.push(v);
        }
        rows.push(row);
    }
    Ok(rows)
}

/// Reads `controls.csv`; rows must be contiguous in time.
pub fn read_controls_csv(text: &str, file: &str) -> Result<Vec<Segment>, String> {
    let rows = parse_rows(text, file, CONTROLS_HEADER)?;
    let mut t = 0.0;
    let mut out = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        if (r[0] - t).abs() > 1e-6 * t.abs().max(1.0) {
            return Err(format!(
                "{file}:{}: start_s = {}: expected {t} (the end of the previous row)",
                i + 2,
                r[0]
            ));
        }
        if r[1] <= 0.0 || r[1] > 86_400.0 {
            return Err(format!(
                "{file}:{}: duration_s = {}: expected a duration above 0 and at most 86400 s",
                i + 2,
                r[1]
            ));
        }
        out.push(Segment {
            control: Control {
                mu_rad_s: r[2],
                phi_rad: r[3],
            },
            duration_s: r[1],
        });
        t = r[0] + r[1];
        if t > crate::summary_reader::MAX_TOUR_DURATION_S {
            return Err(format!(
                "{file}:{}: the tour lasts {t} s up to this row; allowed: at most {} s (48 h, the longest planning horizon)",
                i + 2,
                crate::summary_reader::MAX_TOUR_DURATION_S
            ));
        }
    }
    if out.is_empty() {
        return Err(format!("{file}: no control rows"));
    }
    Ok(out)
}

/// Writes `trajectory.csv`: the tour sampled at every sub-step boundary
/// (every second). Powers and control are those of the second that starts
/// at the row; `p_motor_w` is P_m of eq. (8) without P_0; `lit` is 1 or 0;
/// `clearance_m` the distance to the terrain (brute-force search, capped at
/// 500 m, which means "at least 500"); `lat_deg`, `lon_deg` the WGS 84
/// position of `(x_m, y_m)` in the scenario's local `frame` (8 decimals, about
/// a millimetre) and `alt_amsl_m` = `z_m`, the altitude above sea level.
/// In a wind (`wind`: the field and the airspeed V [m/s]) the
/// [`TRAJECTORY_WIND_COLUMNS`] follow; in still air the file has none.
pub fn write_trajectory_csv(
    w: &mut dyn Write,
    rows: &[(Sample, SubstepPowers)],
    clearance_m: &dyn Fn(&State) -> f64,
    frame: &solar_uav_world::geodesy::LocalFrame,
    wind: Option<(&dyn solar_uav_world::weather::WindField, f64)>,
) -> std::io::Result<()> {
    match wind {
        None => writeln!(w, "{TRAJECTORY_HEADER}")?,
        Some(_) => writeln!(w, "{TRAJECTORY_HEADER},{TRAJECTORY_WIND_COLUMNS}")?,
    }
    for (s, p) in rows {
        let st = &s.state;
        let (lat, lon) = frame
            .to_geographic(st.x_m, st.y_m)
            .unwrap_or((f64::NAN, f64::NAN));
        write!(
            w,
            "{:.3},{:.3},{:.3},{:.3},{:.9},{:.9},{:.9},{:.9},{:.6},{:.4},{:.4},{},{:.2},{:.8},{:.8},{:.3}",
            s.t_s,
            st.x_m,
            st.y_m,
            st.z_m,
            st.theta_rad,
            st.psi_rad,
            s.control.mu_rad_s,
            s.control.phi_rad,
            s.energy_wh,
            p.solar_w,
            p.motor_w,
            u8::from(p.lit),
            clearance_m(st),
            lat,
            lon,
            st.z_m
        )?;
        if let Some((field, airspeed_m_s)) = wind {
            let v = field.wind_enu_m_s(st.x_m, st.y_m, st.z_m, s.t_s);
            let ground = solar_uav_model::wind::ground_velocity_m_s(
                airspeed_m_s,
                st.theta_rad,
                st.psi_rad,
                v,
            );
            let ground_speed = (ground[0].powi(2) + ground[1].powi(2) + ground[2].powi(2)).sqrt();
            write!(
                w,
                ",{:.3},{:.3},{:.3},{:.3},{:.3}",
                v[0], v[1], v[2], airspeed_m_s, ground_speed
            )?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// Reads `trajectory.csv` back into samples (for the validator's comparison).
pub fn read_trajectory_csv(text: &str, file: &str) -> Result<Vec<Sample>, String> {
    let first = text.lines().next().map(str::trim);
    let with_wind = format!("{TRAJECTORY_HEADER},{TRAJECTORY_WIND_COLUMNS}");
    let header = if first == Some(TRAJECTORY_HEADER_WITHOUT_GEOGRAPHY) {
        TRAJECTORY_HEADER_WITHOUT_GEOGRAPHY
    } else if first == Some(with_wind.as_str()) {
        with_wind.as_str()
    } else {
        TRAJECTORY_HEADER
    };
    let rows = parse_rows(text, file, header)?;
    Ok(rows
        .iter()
        .map(|r| Sample {
            t_s: r[0],
            state: State {
                x_m: r[1],
                y_m: r[2],
                z_m: r[3],
                theta_rad: r[4],
                psi_rad: r[5],
            },
            control: Control {
                mu_rad_s: r[6],
                phi_rad: r[7],
            },
            energy_wh: r[8],
        })
        .collect())
}

/// The `algorithms.<name>` object of `summary.json`.
pub fn algorithm_json(run: &AlgorithmRun, lower_bound_h: f64, validated: Option<bool>) -> Value {
    match &run.outcome {
        // A tour the independent check rejected, or did not check, is not reported: no metrics.
        Outcome::Feasible(_) if validated != Some(true) => no_tour_json(
            run,
            lower_bound_h,
            validated,
            [Value::Null, Value::Null, Value::Null],
        ),
        Outcome::Feasible(t) => {
            let tot = t.totals();
            let flight_s = t.completion_s();
            json!({
                "feasible": true,
                "completion_time_h": t.completion_s() / 3600.0,
                "completion_over_bound": t.completion_s() / 3600.0 / lower_bound_h,
                "residual_energy_wh": t.residual_energy_wh(),
                "energy_consumed_wh": tot.consumed_wh,
                "energy_harvested_wh": tot.harvested_wh,
                "energy_wasted_wh": tot.wasted_wh,
                "in_shadow_ratio": if flight_s > 0.0 { tot.shadow_s / flight_s } else { 0.0 },
                "least_energy_wh": t.replay.min_energy_wh,
                "least_energy_time_s": t.replay.min_energy_time_s,
                "site_entry_times_s": t.replay.goal_entries_s,
                "planning_time_s": run.planning_time_s,
                "vertices": run.vertices,
                "lower_bound_h": lower_bound_h,
                "validated": validated,
            })
        }
        Outcome::Infeasible {
            failed_leg,
            best_energy_wh,
            closest_approach_m,
            ..
        } => no_tour_json(
            run,
            lower_bound_h,
            validated,
            [
                json!(failed_leg),
                finite_or_null(*best_energy_wh),
                finite_or_null(*closest_approach_m),
            ],
        ),
    }
}

/// The entry of an algorithm without a reported tour: every metric null;
/// `[failed_leg, best_energy_wh, closest_approach_m]` say how far the planner got.
fn no_tour_json(
    run: &AlgorithmRun,
    lower_bound_h: f64,
    validated: Option<bool>,
    [failed_leg, best_energy_wh, closest_approach_m]: [Value; 3],
) -> Value {
    json!({
        "feasible": false,
        "failed_leg": failed_leg,
        "best_energy_wh": best_energy_wh,
        "closest_approach_m": closest_approach_m,
        "completion_time_h": null,
        "completion_over_bound": null,
        "residual_energy_wh": null,
        "energy_consumed_wh": null,
        "energy_harvested_wh": null,
        "energy_wasted_wh": null,
        "in_shadow_ratio": null,
        "least_energy_wh": null,
        "least_energy_time_s": null,
        "site_entry_times_s": [],
        "planning_time_s": run.planning_time_s,
        "vertices": run.vertices,
        "lower_bound_h": lower_bound_h,
        "validated": validated,
    })
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// The scenario with every default resolved: sample altitudes and site
/// heights filled in.
pub fn resolved_scenario(s: &Scenario, p: &Planning) -> Scenario {
    let mut r = s.clone();
    r.planner.sample_z_min_m = Some(p.settings.sample_box.z_min_m);
    r.planner.sample_z_max_m = Some(p.settings.sample_box.z_max_m);
    for site in r.sites.iter_mut() {
        if let Some(o) = p.ordered_sites.iter().find(|o| o.name == site.name) {
            site.z_m = Some(o.position_m[2]);
        }
    }
    r
}

/// The whole `summary.json`.
pub fn summary_json(prepared: &Prepared, runs: &[(Method, &AlgorithmRun, Option<bool>)]) -> Value {
    let (s, p) = (&prepared.scenario, &prepared.planning);
    let lb = prepared.lower_bound_s() / 3600.0;
    let mut algorithms = serde_json::Map::new();
    for (method, run, validated) in runs {
        algorithms.insert(
            method.name().to_string(),
            algorithm_json(run, lb, *validated),
        );
    }
    let i = p.initial;
    json!({
        "scenario": serde_json::to_value(resolved_scenario(s, p)).expect("a scenario serialises to JSON"),
        "place": {
            "latitude_deg": s.place.latitude_deg,
            "longitude_deg": s.place.longitude_deg,
            "utc_offset_h": s.place.utc_offset_h,
        },
        "initial_state": {
            "x_m": i.state.x_m,
            "y_m": i.state.y_m,
            "z_m": i.state.z_m,
            "theta_rad": i.state.theta_rad,
            "psi_rad": i.state.psi_rad,
            "energy_wh": i.energy_wh,
            "start_time": p.start.to_rfc3339_opts(chrono::SecondsFormat::AutoSi, true),
        },
        "neighbourhood": {
            "shape": match s.neighbourhood.shape { ShapeKind::Cylinder => "cylinder", ShapeKind::Sphere => "sphere" },
            "radius_m": s.neighbourhood.radius_m,
            "height_m": s.neighbourhood.height_m,
        },
        "safety_distance_m": s.mission.safety_distance_m,
        "energy_reserve_wh": s.energy.reserve_wh,
        "sites": p.ordered_sites.iter().map(|o| json!({
            "name": o.name, "x_m": o.position_m[0], "y_m": o.position_m[1], "z_m": o.position_m[2],
        })).collect::<Vec<_>>(),
        "algorithms": Value::Object(algorithms),
    })
}

/// The `program` object of `summary.json`: which build of `solar-uav` wrote
/// it (`version`) and how it was called (`command_line`, the arguments as one
/// line that a POSIX shell splits back into exactly those arguments).
pub fn program_json(version: &str, arguments: &[String]) -> Value {
    json!({
        "version": version,
        "command_line": shell_command_line(arguments),
    })
}

/// `arguments` joined by spaces, each quoted for a POSIX shell where it needs
/// it: words of letters, digits and `-_./:=,@%+` stay bare; any other word is
/// put in single quotes, a single quote inside it written as `'\''`.
pub fn shell_command_line(arguments: &[String]) -> String {
    arguments
        .iter()
        .map(|a| shell_word(a))
        .collect::<Vec<_>>()
        .join(" ")
}

fn shell_word(a: &str) -> String {
    let bare = !a.is_empty()
        && a.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./:=,@%+".contains(c));
    if bare {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', r"'\''"))
    }
}

#[cfg(test)]
mod program_tests {
    use super::*;

    #[test]
    fn shell_command_line_quotes_only_what_a_shell_would_split_or_expand() {
        let args: Vec<String> = [
            "solar-uav",
            "plan",
            "my scenario.toml",
            "--out",
            "it's",
            "",
            "$HOME",
            "a=b,c",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(
            shell_command_line(&args),
            r#"solar-uav plan 'my scenario.toml' --out 'it'\''s' '' '$HOME' a=b,c"#
        );
    }

    #[test]
    fn program_json_holds_the_version_and_the_command_line() {
        let v = program_json("1.2.3", &["solar-uav".into(), "plan".into()]);
        assert_eq!(v["version"], "1.2.3");
        assert_eq!(v["command_line"], "solar-uav plan");
    }
}
