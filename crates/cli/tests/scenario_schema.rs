//! `solar-uav scenario --schema`: the scenario file's JSON Schema, checked by
//! an independent validator (the jsonschema package, draft 2020-12): every
//! example scenario and the built-in one pass, and wrong documents, which the
//! reader refuses too, are rejected.
//!
//! The validator runs from the venv `.ci/run` makes (`.ci/venv`, or
//! `SOLAR_UAV_PYTHON`). Without it that check is skipped with a message,
//! except under CI (`CI=true`), where a missing venv fails.

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{built_in_toml, python, run, stderr, stdout, text, venv_python, workspace};

fn scratch(name: &str) -> PathBuf {
    common::scratch("schema", name)
}

fn schema() -> (String, Value) {
    let o = run(&["scenario", "--schema"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let v = serde_json::from_str(&text).expect("the schema is JSON");
    (text, v)
}

fn names(v: &Value) -> Vec<&str> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect()
}

#[test]
fn schema_is_pretty_json_with_every_section_and_the_required_fields() {
    let (text, s) = schema();
    assert!(text.ends_with("}\n") && text.contains("\n  \""), "{text}");
    assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
    assert_eq!(s["title"], "solar-uav scenario file");
    assert_eq!(s["additionalProperties"], false);
    let sections = [
        "place",
        "time",
        "aircraft",
        "energy",
        "clouds",
        "mission",
        "neighbourhood",
        "terrain",
        "planner",
        "sites",
    ];
    let mut properties: Vec<&str> = s["properties"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    properties.sort();
    // The sections, and `[wind]`, which may be left out (still air).
    let mut expected = sections.to_vec();
    expected.push("wind");
    expected.sort();
    assert_eq!(properties, expected);
    assert!(!names(&s["required"]).contains(&"wind"));
    assert_eq!(names(&s["required"]).len(), sections.len());
    let aircraft = &s["$defs"]["Aircraft"];
    assert_eq!(aircraft["additionalProperties"], false);
    let required = names(&aircraft["required"]);
    assert!(required.contains(&"weight_n"), "{required:?}");
    assert!(!required.contains(&"theta_max_deg"), "{required:?}");
    assert_eq!(aircraft["properties"]["theta_max_deg"]["default"], 10.0);
    assert!(aircraft["properties"]["weight_n"]["description"]
        .as_str()
        .unwrap()
        .contains("[N]"));
}

#[test]
fn schema_is_refused_beside_a_scenario_file() {
    let o = run(&["scenario", "--schema", "my.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(stderr(&o).contains("--schema"), "{}", stderr(&o));
}

/// Every `.toml` file under `dir`, at any depth.
fn toml_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            toml_files(&p, found);
        } else if p.extension().is_some_and(|e| e == "toml") {
            found.push(p);
        }
    }
}

/// Wrong documents made from the built-in scenario: (what is wrong, the file's text).
fn wrong_documents(built_in: &str) -> Vec<(&'static str, String)> {
    let once = |from: &str, to: &str| {
        assert_eq!(built_in.matches(from).count(), 1, "{from}");
        built_in.replacen(from, to, 1)
    };
    let without_line = |start: &str| {
        let lines: Vec<&str> = built_in.lines().collect();
        let i = lines.iter().position(|l| l.starts_with(start)).unwrap();
        let mut rest = lines;
        rest.remove(i);
        rest.join("\n") + "\n"
    };
    vec![
        (
            "unknown-field",
            once("[aircraft]\n", "[aircraft]\nwingspan_m = 3.0\n"),
        ),
        (
            "string-for-number",
            once("weight_n = 25.0", "weight_n = \"25.0\""),
        ),
        ("missing-required-field", without_line("e_max_wh = ")),
        ("missing-section", {
            let (a, b) = (
                built_in.find("[clouds]").unwrap(),
                built_in.find("[mission]").unwrap(),
            );
            format!("{}{}", &built_in[..a], &built_in[b..])
        }),
        ("out-of-range", once("\nk = 5000", "\nk = 0")),
        (
            "unknown-enum-value",
            once(
                "negative_thrust = \"floor-at-zero\"",
                "negative_thrust = \"floor\"",
            ),
        ),
        (
            "local-and-geographic-depot",
            once("[mission.depot]\n", "[mission.depot]\nlat_deg = -33.8\n"),
        ),
        ("site-without-x", {
            let cut = built_in.find("[[sites]]").unwrap();
            let (head, sites) = built_in.split_at(cut);
            let x = sites.find("\nx_m = ").unwrap();
            let end = x + 1 + sites[x + 1..].find('\n').unwrap();
            format!("{head}{}{}", &sites[..x], &sites[end..])
        }),
    ]
}

#[test]
fn examples_and_the_built_in_scenario_pass_jsonschema_and_wrong_documents_do_not() {
    let d = scratch("jsonschema");
    let (text_schema, _) = schema();
    let schema_file = d.join("scenario.schema.json");
    std::fs::write(&schema_file, text_schema).unwrap();

    let mut valid = Vec::new();
    toml_files(&workspace().join("examples"), &mut valid);
    assert!(!valid.is_empty());
    // As `solar-uav scenario` prints them: the built-in scenario, and each
    // example after normalisation (absolute terrain paths).
    let built_in = built_in_toml();
    let built_in_file = d.join("built-in.toml");
    std::fs::write(&built_in_file, &built_in).unwrap();
    let mut printed = vec![built_in_file];
    for (i, example) in valid.iter().enumerate() {
        let o = run(&["scenario", example.to_str().unwrap()]);
        assert!(o.status.success(), "{}: {}", example.display(), text(&o));
        let f = d.join(format!("printed-{i}.toml"));
        std::fs::write(&f, stdout(&o)).unwrap();
        printed.push(f);
    }
    valid.extend(printed);

    // The reader refuses every wrong document.
    let mut invalid = Vec::new();
    for (what, doc) in wrong_documents(&built_in) {
        let f = d.join(format!("wrong-{what}.toml"));
        std::fs::write(&f, doc).unwrap();
        let o = run(&["scenario", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{what}: {}", text(&o));
        invalid.push(f);
    }

    let Some(py) = venv_python() else { return };
    let mut args: Vec<&std::ffi::OsStr> = vec![schema_file.as_os_str(), "--valid".as_ref()];
    args.extend(valid.iter().map(|p| p.as_os_str()));
    args.push("--invalid".as_ref());
    args.extend(invalid.iter().map(|p| p.as_os_str()));
    let c = python(&py, "check_scenario_schema.py", &args);
    let out = text(&c);
    assert!(c.status.success(), "{out}");
    assert_eq!(out.matches("ok valid ").count(), valid.len(), "{out}");
    assert_eq!(out.matches("ok invalid ").count(), invalid.len(), "{out}");
    let _ = std::fs::remove_dir_all(&d);
}
