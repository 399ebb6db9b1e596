//! The ground-station exports as a ground station reads them, on a quick
//! tour over the synthetic range whose site names are hostile text (markup,
//! quotes, ampersands, `]]>`, tabs, newlines, carriage returns, leading
//! spreadsheet-formula characters): the mission items (takeoff, speed,
//! waypoints, end) read back by pymavlink and from the `.plan` JSON, the
//! metadata read by fastkml and geojson, the synthetic-terrain notice,
//! `--end rtl`, `--max-waypoints` (honoured with every visit kept, and
//! refused below the mandatory items), and every CSV the run writes read
//! back by Python's csv module (no text cell that a spreadsheet would take
//! for a formula). The client script is `clients/check_exports.py`; the
//! real-terrain tour without the notice is checked in `real_terrain.rs`. A tour
//! planned in a constant wind names the wind (model, speed, direction) and
//! the cloud source in the KML, GeoJSON and `.plan` metadata; a still-air
//! tour under the flat layer names no weather (the checker checks both).

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{bin, read, read_summary, stderr, text, venv_python};

/// Site names that are hostile to every format the exports and CSVs use.
const HOSTILE_NAMES: [&str; 5] = [
    "=cmd|' /C calc'!A0 <script>alert(1)</script>",
    "+\"quotes\" & ampersands ]]> and a\ttab",
    "-line one\nline two\r\nline three",
    "@SUM(1+1) 'single' </name></Placemark><!--",
    "\tleading tab, trailing CR\r",
];

/// Plans (rrt only, no report) a 12 km plateau on the synthetic range with
/// one site per [`HOSTILE_NAMES`] into a fresh scratch folder `name`; the
/// folder and the tour folder `DIR/rrt`.
fn planned(name: &str) -> (PathBuf, PathBuf) {
    let d = common::scratch("exports", name);
    let mut s = solar_uav_testkit::fixtures::plateau(
        100.0,
        7,
        &[
            (3000.0, 3000.0),
            (9000.0, 3000.0),
            (9000.0, 9000.0),
            (6000.0, 10000.0),
            (2500.0, 6000.0),
        ],
    );
    for (site, n) in s.sites.iter_mut().zip(HOSTILE_NAMES) {
        site.name = n.to_string();
    }
    s.planner.k = 600;
    let scenario = d.join("hostile.toml");
    std::fs::write(&scenario, s.to_toml_string()).unwrap();
    let out = d.join("out");
    let o = bin()
        .arg("plan")
        .arg(&scenario)
        .args(["--methods", "rrt", "--no-report", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    // The checker accepts the names as they are (tabs, newlines and all).
    let summary = read_summary(&out);
    let names: Vec<&str> = summary["sites"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let mut sorted = names.clone();
    sorted.sort_unstable();
    let mut want = HOSTILE_NAMES.to_vec();
    want.sort_unstable();
    assert_eq!(sorted, want);
    assert!(
        stderr(&o).contains("exports: NOT A REAL PLACE"),
        "{}",
        text(&o)
    );
    (d, out.join("rrt"))
}

fn export(tour: &Path, args: &[&str]) -> Output {
    bin().arg("export").arg(tour).args(args).output().unwrap()
}

/// The mission item numbers of a `.plan`'s items, by command.
fn commands(plan: &serde_json::Value) -> Vec<u64> {
    plan["mission"]["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["command"].as_u64().unwrap())
        .collect()
}

#[test]
fn hostile_site_names_give_well_formed_exports_and_no_formula_cells() {
    let (d, tour) = planned("hostile");
    // Every format holds the names escaped for itself (the .waypoints holds none).
    let kml = read(&tour.join("tour.kml"));
    assert!(
        kml.contains("&lt;script&gt;alert(1)&lt;/script&gt;"),
        "{kml}"
    );
    assert!(kml.contains("]]&gt;") && !kml.contains("]]>"), "{kml}");
    assert!(!kml.contains("<script>") && !kml.contains("<!--"), "{kml}");
    let plan: serde_json::Value = serde_json::from_str(&read(&tour.join("tour.plan"))).unwrap();
    let visits: Vec<&str> = plan["solarUav"]["visits"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["name"].as_str().unwrap())
        .collect();
    for n in HOSTILE_NAMES {
        assert!(visits.contains(&n), "{n:?} not in {visits:?}");
    }
    let wpl = read(&tour.join("tour.waypoints"));
    assert!(wpl
        .lines()
        .skip(1)
        .all(|l| l.split('\t').count() == 12 && l.split('\t').all(|f| f.parse::<f64>().is_ok())));
    // A sweep's CSVs too (site names never reach a CSV: their cells are numbers,
    // methods, statuses and times).
    let o = bin()
        .args(["sweep", "k"])
        .arg(d.join("hostile.toml"))
        .args(["--k", "40", "--seeds", "1", "--quiet", "--out"])
        .arg(d.join("out/sweep"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let Some(py) = venv_python() else { return };
    let t = common::check_exports(&py, &tour, &["--csv"]);
    assert_eq!(t.matches("ok ").count(), 5, "{t}");
    assert!(t.contains("0 cells hold site names"), "{t}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn mission_items_metadata_and_the_notice_of_a_synthetic_tour() {
    let (d, tour) = planned("items");
    let plan: serde_json::Value = serde_json::from_str(&read(&tour.join("tour.plan"))).unwrap();
    let c = commands(&plan);
    assert_eq!(c[..3], [22, 178, 16]);
    assert_eq!(*c.last().unwrap(), 17);
    assert!(plan["notice"]
        .as_str()
        .unwrap()
        .starts_with("NOT A REAL PLACE"));
    // `export` writes what `plan` wrote, and says where the visits are and the notice.
    let before = std::fs::read(tour.join("tour.waypoints")).unwrap();
    let o = export(&tour, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read(tour.join("tour.waypoints")).unwrap(), before);
    let e = stderr(&o);
    assert!(
        e.contains("export: visits (in order, the last the return to the depot) at mission items "),
        "{e}"
    );
    assert!(
        e.contains("export: NOT A REAL PLACE")
            && e.contains("the .waypoints format has no room for this notice"),
        "{e}"
    );
    // No scenario text reaches the terminal.
    for n in HOSTILE_NAMES {
        assert!(!e.contains(n.trim()), "{n:?} in {e}");
    }
    let Some(py) = venv_python() else { return };
    let t = common::check_exports(&py, &tour, &[]);
    assert!(t.contains("metadata and notice"), "{t}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn end_rtl_and_a_cap_on_the_mission_items_and_its_refusals() {
    let (d, tour) = planned("cap");
    let items = |t: &Path| -> serde_json::Value {
        serde_json::from_str(&read(&t.join("tour.plan"))).unwrap()
    };
    let full = commands(&items(&tour)).len();
    // takeoff, speed, the start, 5 visits, the return to the depot, the end.
    let mandatory = 10;
    assert!(full > mandatory + 4, "{full} items");
    let cap = (full + mandatory) / 2;
    let o = export(
        &tour,
        &["--end", "rtl", "--max-waypoints", &cap.to_string()],
    );
    assert!(o.status.success(), "{}", text(&o));
    let e = stderr(&o);
    let line = e
        .lines()
        .find(|l| l.contains("mission items within 50 m; capped at"))
        .unwrap_or_else(|| panic!("{e}"));
    assert!(
        line.starts_with(&format!(
            "export: {full} mission items within 50 m; capped at {cap} → tolerance "
        )),
        "{line}"
    );
    let tolerance: f64 = line
        .split("tolerance ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(tolerance > 50.0, "{line}");
    let plan = items(&tour);
    let c = commands(&plan);
    assert!(c.len() <= cap, "{} > {cap}", c.len());
    assert_eq!(*c.last().unwrap(), 20);
    assert_eq!(plan["solarUav"]["thinning_tolerance_m"], tolerance);
    assert_eq!(plan["solarUav"]["visits"].as_array().unwrap().len(), 6);
    let cap_s = cap.to_string();
    if let Some(py) = venv_python() {
        common::check_exports(&py, &tour, &["--end", "rtl", "--max-items", &cap_s]);
    }
    // Exactly the mandatory items: only the start, the visits and the return remain.
    let o = export(&tour, &["--max-waypoints", &mandatory.to_string()]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(commands(&items(&tour)).len(), mandatory);
    if let Some(py) = venv_python() {
        common::check_exports(&py, &tour, &["--max-items", &mandatory.to_string()]);
    }
    // Refusals: exit 2, one line naming the flag, the value and what is allowed; nothing written.
    let before = std::fs::read(tour.join("tour.plan")).unwrap();
    let below = (mandatory - 1).to_string();
    for (args, needles) in [
        (
            vec!["--max-waypoints", below.as_str()],
            vec![
                format!("--max-waypoints {below}: allowed: at least {mandatory} for this tour"),
                "5 site visits".to_string(),
            ],
        ),
        (
            vec!["--max-waypoints", "0"],
            vec!["--max-waypoints \"0\": allowed: a whole number".to_string()],
        ),
        (
            vec!["--max-waypoints", "-3"],
            vec!["--max-waypoints \"-3\": allowed: a whole number".to_string()],
        ),
        (
            vec!["--max-waypoints", "many"],
            vec!["--max-waypoints \"many\": allowed".to_string()],
        ),
        (
            vec!["--end", "land"],
            vec!["--end \"land\": allowed: loiter or rtl".to_string()],
        ),
    ] {
        let o = export(&tour, &args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        assert!(e.starts_with("error: "), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(&n), "{args:?}: {n:?} not in {e}");
        }
    }
    assert_eq!(std::fs::read(tour.join("tour.plan")).unwrap(), before);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_built_in_scenario_says_in_every_export_that_it_is_not_a_place_on_earth() {
    let d = common::scratch("exports", "built-in");
    let out = d.join("out");
    let o = bin()
        .args([
            "plan",
            "--k",
            "400",
            "--methods",
            "rrt",
            "--no-report",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let e = stderr(&o);
    assert!(
        e.contains("exports: NOT A REAL PLACE: this tour flies over a synthetic mountain range")
            && e.contains("tour.waypoints has no room for it"),
        "{e}"
    );
    let tour = out.join("rrt");
    for file in ["tour.plan", "tour.kml", "tour.geojson"] {
        assert!(
            read(&tour.join(file)).contains("NOT A REAL PLACE"),
            "{file} has no notice"
        );
    }
    let Some(py) = venv_python() else { return };
    let t = common::check_exports(&py, &tour, &[]);
    assert!(t.contains("metadata and notice"), "{t}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_tour_planned_in_a_constant_wind_names_the_wind_in_every_export_with_text() {
    let d = common::scratch("exports", "wind");
    let text_in = common::two_site_toml();
    let cut = text_in.find("[mission]").expect("a [mission] section");
    let scenario = d.join("wind.toml");
    std::fs::write(
        &scenario,
        format!(
            "{}[wind]\nmodel = \"constant\"\nspeed_m_s = 7.5\nfrom_deg = 250.0\n\n{}",
            &text_in[..cut],
            &text_in[cut..]
        ),
    )
    .unwrap();
    let out = d.join("out");
    let o = common::plan(&scenario, &out, &["--methods", "fastest", "--no-report"]);
    assert!(o.status.success(), "{}", text(&o));
    let tour = out.join("fastest");
    let kml = read(&tour.join("tour.kml"));
    common::assert_kml_data(
        &kml,
        &[
            ("wind_model", "constant"),
            ("wind_speed_m_s", "7.5"),
            ("wind_from_deg", "250.0"),
            ("clouds_source", "layer"),
            ("clouds_enabled", "false"),
        ],
    );
    assert!(
        kml.contains("Weather: a constant wind of 7.5 m/s from 250°; no clouds."),
        "{kml}"
    );
    // The scenario's words exactly; the planner's bound on the speed is the
    // speed again, up to the rounding of its components.
    let named = |wind: &serde_json::Value| {
        assert_eq!(wind["model"], "constant", "{wind}");
        assert_eq!(wind["speed_m_s"], 7.5, "{wind}");
        assert_eq!(wind["from_deg"], 250.0, "{wind}");
        let bound = wind["max_speed_m_s"].as_f64().unwrap();
        assert!((bound - 7.5).abs() < 1e-9, "{wind}");
    };
    let geojson: serde_json::Value =
        serde_json::from_str(&read(&tour.join("tour.geojson"))).unwrap();
    named(&geojson["features"][0]["properties"]["weather"]["wind"]);
    let plan: serde_json::Value = serde_json::from_str(&read(&tour.join("tour.plan"))).unwrap();
    named(&plan["solarUav"]["weather"]["wind"]);
    assert_eq!(plan["solarUav"]["weather"]["clouds"]["source"], "layer");
    // Only the tour feature carries the weather, not every point.
    assert!(geojson["features"][1]["properties"]
        .get("weather")
        .is_none());
    // `export` reads the weather back from summary.json and writes the same files.
    let before: Vec<Vec<u8>> = ["tour.plan", "tour.kml", "tour.geojson"]
        .iter()
        .map(|f| std::fs::read(tour.join(f)).unwrap())
        .collect();
    let o = export(&tour, &[]);
    assert!(o.status.success(), "{}", text(&o));
    for (f, b) in ["tour.plan", "tour.kml", "tour.geojson"]
        .iter()
        .zip(&before)
    {
        assert_eq!(&std::fs::read(tour.join(f)).unwrap(), b, "{f}");
    }
    let Some(py) = venv_python() else { return };
    let t = common::check_exports(&py, &tour, &[]);
    assert!(t.contains("weather constant wind"), "{t}");
    let _ = std::fs::remove_dir_all(&d);
}
