//! The scenario file: round trip of the built-in scenario, and a clear one-line
//! error for every kind of malformed file: syntax, types, unknown fields, values out of range.

use solar_uav_scenario::Scenario;
use solar_uav_setup::world::build_world;

fn paper_toml() -> String {
    Scenario::paper().to_toml_string()
}

/// Replaces the first line starting with `key =` (after `[section]`) by `key = value`.
fn with_value(text: &str, section: &str, key: &str, value: &str) -> String {
    let mut out = Vec::new();
    let mut in_section = false;
    let mut done = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            in_section = t == format!("[{section}]") || t == format!("[[{section}]]");
        }
        if in_section && !done && t.split('=').next().map(str::trim) == Some(key) {
            out.push(format!("{key} = {value}"));
            done = true;
        } else {
            out.push(line.to_string());
        }
    }
    assert!(done, "no {section}.{key} in the printed scenario");
    out.join("\n")
}

fn without_key(text: &str, section: &str, key: &str) -> String {
    let mut out = Vec::new();
    let mut in_section = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            in_section = t == format!("[{section}]");
        }
        if in_section && t.split('=').next().map(str::trim) == Some(key) {
            continue;
        }
        out.push(line.to_string());
    }
    out.join("\n")
}

fn error_of(text: &str) -> String {
    let e = Scenario::from_toml_str_validated(text, "bad.toml")
        .and_then(|s| build_world(&s, "bad.toml").map(|_| s))
        .expect_err("the scenario must be refused");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert!(msg.starts_with("bad.toml"), "names the file: {msg}");
    msg
}

#[test]
fn printed_scenario_parses_back_equal() {
    let s = Scenario::paper();
    let back = Scenario::from_toml_str_validated(&s.to_toml_string(), "printed").unwrap();
    assert_eq!(back, s);
}

#[test]
fn printed_scenario_carries_unit_comments() {
    let t = paper_toml();
    assert!(t.contains("weight_n = 25.0  # W, N"), "{t}");
    assert!(t.contains("beta_c_per_m = 0.01  # β_c, 1/m"));
}

#[test]
fn built_in_scenario_builds_its_world() {
    let w = build_world(&Scenario::paper(), "<built-in>").unwrap();
    assert_eq!(w.sites.len(), 4);
    for s in &w.sites {
        let ground = w
            .terrain
            .height_at_m(s.position_m[0], s.position_m[1])
            .unwrap();
        assert_eq!(
            ground, s.position_m[2],
            "sites sit on the surface by default"
        );
    }
}

#[test]
fn missing_field_is_named() {
    let m = error_of(&without_key(&paper_toml(), "aircraft", "weight_n"));
    assert!(m.contains("weight_n") && m.contains("missing"), "{m}");
}

#[test]
fn unknown_field_is_refused() {
    let t = paper_toml().replace("weight_n = 25.0", "weight_n = 25.0\nwieght_n = 2.0");
    let m = error_of(&t);
    assert!(m.contains("wieght_n"), "{m}");
}

#[test]
fn wrong_type_is_named_with_position() {
    let m = error_of(&with_value(
        &paper_toml(),
        "aircraft",
        "weight_n",
        "\"heavy\"",
    ));
    assert!(
        m.contains("aircraft.weight_n") && m.contains("bad.toml:"),
        "{m}"
    );
}

#[test]
fn nan_and_infinity_are_refused() {
    let m = error_of(&with_value(&paper_toml(), "aircraft", "speed_m_s", "nan"));
    assert!(
        m.contains("aircraft.speed_m_s = NaN") && m.contains("an airspeed from 1 to 100 m/s"),
        "{m}"
    );
    let m = error_of(&with_value(&paper_toml(), "clouds", "z_up_m", "inf"));
    assert!(m.contains("clouds.z_up_m = inf"), "{m}");
}

#[test]
fn negative_mass_is_refused() {
    let m = error_of(&with_value(&paper_toml(), "aircraft", "weight_n", "-25.0"));
    assert!(
        m.contains("aircraft.weight_n = -25") && m.contains("positive"),
        "{m}"
    );
}

#[test]
fn latitude_95_is_refused() {
    let m = error_of(&with_value(&paper_toml(), "place", "latitude_deg", "95.0"));
    assert!(
        m.contains("place.latitude_deg = 95") && m.contains("-90 to 90"),
        "{m}"
    );
}

#[test]
fn efficiency_above_one_is_refused() {
    let m = error_of(&with_value(
        &paper_toml(),
        "aircraft",
        "panel_efficiency",
        "1.2",
    ));
    assert!(m.contains("aircraft.panel_efficiency = 1.2"), "{m}");
}

#[test]
fn initial_energy_above_capacity_is_refused() {
    let m = error_of(&with_value(&paper_toml(), "energy", "e0_wh", "25.0"));
    assert!(
        m.contains("energy.e0_wh = 25") && m.contains("e_max_wh"),
        "{m}"
    );
}

#[test]
fn zero_samples_and_bad_delta_are_refused() {
    assert!(error_of(&with_value(&paper_toml(), "planner", "k", "0")).contains("planner.k = 0"));
    assert!(
        error_of(&with_value(&paper_toml(), "planner", "delta_s", "0.0"))
            .contains("planner.delta_s = 0")
    );
    assert!(
        error_of(&with_value(&paper_toml(), "aircraft", "n_mu", "0")).contains("aircraft.n_mu = 0")
    );
}

#[test]
fn invalid_start_time_and_offset_are_refused() {
    let m = error_of(&with_value(
        &paper_toml(),
        "time",
        "start_local",
        "\"2021-13-01T13:00:00\"",
    ));
    assert!(m.contains("time.start_local"), "{m}");
    let m = error_of(&with_value(&paper_toml(), "place", "utc_offset_h", "11.1"));
    assert!(m.contains("place.utc_offset_h = 11.1"), "{m}");
}

#[test]
fn duplicate_site_names_are_refused() {
    let t = paper_toml().replace("name = \"north-east flank\"", "name = \"north-west flank\"");
    let m = error_of(&t);
    assert!(
        m.contains("sites[3].name") && m.contains("north-west flank"),
        "{m}"
    );
}

#[test]
fn site_outside_the_terrain_is_refused() {
    let m = error_of(&with_value(&paper_toml(), "sites", "x_m", "90000.0"));
    assert!(
        m.contains("sites[0]") && m.contains("inside the terrain"),
        "{m}"
    );
}

#[test]
fn site_inside_a_mountain_is_refused() {
    let t = paper_toml().replace(
        "[[sites]]\nname = \"north-west flank\"",
        "[[sites]]\nname = \"north-west flank\"\nz_m = 5000.0",
    );
    let m = error_of(&t);
    assert!(
        m.contains("sites[0].z_m") && m.contains("inside a mountain"),
        "{m}"
    );
}

#[test]
fn depot_too_close_to_the_terrain_is_refused() {
    let m = error_of(&with_value(&paper_toml(), "mission.depot", "z_m", "6000.0"));
    assert!(
        m.contains("mission.depot.z_m = 6000") && m.contains("d_s"),
        "{m}"
    );
}

#[test]
fn empty_site_list_is_refused() {
    let t = paper_toml();
    let cut = t.find("[[sites]]").unwrap();
    let m = error_of(&format!("sites = []\n{}", &t[..cut]));
    assert!(m.contains("sites"), "{m}");
}

#[test]
fn syntax_error_has_a_line_number() {
    let m = error_of("[place]\nlatitude_deg = = 3\n");
    assert!(m.starts_with("bad.toml:2:"), "{m}");
}
