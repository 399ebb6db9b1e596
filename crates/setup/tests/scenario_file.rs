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

/// The refusal of `text`, which must be one line naming the file; `case`
/// names the case in a failure.
fn error_of(case: &str, text: &str) -> String {
    let e = Scenario::from_toml_str_validated(text, "bad.toml")
        .and_then(|s| build_world(&s, "bad.toml").map(|_| s))
        .expect_err(&format!("{case}: the scenario must be refused"));
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "{case}: one line: {msg}");
    assert!(msg.starts_with("bad.toml"), "{case}: names the file: {msg}");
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

/// A malformed file: what it is, its text, and what its refusal must name.
type Case = (&'static str, String, Vec<&'static str>);

/// The built-in scenario spoiled in one way each.
fn malformed_files() -> Vec<Case> {
    let t = paper_toml();
    let set = |section: &str, key: &str, value: &str| with_value(&t, section, key, value);
    let cut = t.find("[[sites]]").unwrap();
    vec![
        (
            "missing field",
            without_key(&t, "aircraft", "weight_n"),
            vec!["weight_n", "missing"],
        ),
        (
            "unknown field",
            t.replace("weight_n = 25.0", "weight_n = 25.0\nwieght_n = 2.0"),
            vec!["wieght_n"],
        ),
        (
            "wrong type, with its position",
            set("aircraft", "weight_n", "\"heavy\""),
            vec!["aircraft.weight_n", "bad.toml:"],
        ),
        (
            "NaN",
            set("aircraft", "speed_m_s", "nan"),
            vec!["aircraft.speed_m_s = NaN", "an airspeed from 1 to 100 m/s"],
        ),
        (
            "infinity",
            set("clouds", "z_up_m", "inf"),
            vec!["clouds.z_up_m = inf"],
        ),
        (
            "negative mass",
            set("aircraft", "weight_n", "-25.0"),
            vec!["aircraft.weight_n = -25", "positive"],
        ),
        (
            "latitude 95",
            set("place", "latitude_deg", "95.0"),
            vec!["place.latitude_deg = 95", "-90 to 90"],
        ),
        (
            "efficiency above one",
            set("aircraft", "panel_efficiency", "1.2"),
            vec!["aircraft.panel_efficiency = 1.2"],
        ),
        (
            "initial energy above capacity",
            set("energy", "e0_wh", "25.0"),
            vec!["energy.e0_wh = 25", "e_max_wh"],
        ),
        (
            "zero samples",
            set("planner", "k", "0"),
            vec!["planner.k = 0"],
        ),
        (
            "zero delta",
            set("planner", "delta_s", "0.0"),
            vec!["planner.delta_s = 0"],
        ),
        (
            "zero n_mu",
            set("aircraft", "n_mu", "0"),
            vec!["aircraft.n_mu = 0"],
        ),
        (
            "invalid start time",
            set("time", "start_local", "\"2021-13-01T13:00:00\""),
            vec!["time.start_local"],
        ),
        (
            "invalid offset",
            set("place", "utc_offset_h", "11.1"),
            vec!["place.utc_offset_h = 11.1"],
        ),
        (
            "duplicate site names",
            t.replace("name = \"north-east flank\"", "name = \"north-west flank\""),
            vec!["sites[3].name", "north-west flank"],
        ),
        (
            "site outside the terrain",
            set("sites", "x_m", "90000.0"),
            vec!["sites[0]", "inside the terrain"],
        ),
        (
            "site inside a mountain",
            t.replace(
                "[[sites]]\nname = \"north-west flank\"",
                "[[sites]]\nname = \"north-west flank\"\nz_m = 5000.0",
            ),
            vec!["sites[0].z_m", "inside a mountain"],
        ),
        (
            "depot too close to the terrain",
            set("mission.depot", "z_m", "6000.0"),
            vec!["mission.depot.z_m = 6000", "d_s"],
        ),
        (
            "empty site list",
            format!("sites = []\n{}", &t[..cut]),
            vec!["sites"],
        ),
    ]
}

#[test]
fn every_kind_of_malformed_file_is_refused_in_one_line_naming_the_field() {
    for (case, text, needles) in malformed_files() {
        let m = error_of(case, &text);
        for n in needles {
            assert!(m.contains(n), "{case}: {n:?} not in: {m}");
        }
    }
}

#[test]
fn syntax_error_has_a_line_number() {
    let m = error_of("syntax error", "[place]\nlatitude_deg = = 3\n");
    assert!(m.starts_with("bad.toml:2:"), "{m}");
}
