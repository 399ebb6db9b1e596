//! Planning in the weather through the binary: in a wind the outputs show it
//! (the appended `trajectory.csv` columns, `summary.json`'s `weather`),
//! `validate` checks in it, and a bad `[wind]` is refused in one line; a
//! GRIB2 forecast gives the wind or the clouds.

use std::path::PathBuf;

mod common;
use common::{plan, read_summary, run, stderr, stdout, two_site_toml};

fn scratch(name: &str) -> PathBuf {
    common::scratch("wind", name)
}

/// The quick two-site scenario with `wind` (TOML lines) as its `[wind]`.
fn with_wind(name: &str, wind: &str) -> PathBuf {
    let d = scratch(name);
    let text = two_site_toml();
    let cut = text.find("[mission]").expect("a [mission] section");
    let f = d.join("s.toml");
    std::fs::write(
        &f,
        format!("{}[wind]\n{wind}\n\n{}", &text[..cut], &text[cut..]),
    )
    .unwrap();
    f
}

#[test]
fn a_plan_in_a_constant_wind_writes_the_wind_columns_and_the_weather_and_validates() {
    let f = with_wind(
        "constant",
        "model = \"constant\"\nspeed_m_s = 6.0\nfrom_deg = 270.0",
    );
    let out = f.parent().unwrap().join("out");
    let o = plan(&f, &out, &["--methods", "fastest", "--no-report"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("fastest").join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    // The still-air columns first, unchanged; the wind's appended.
    assert_eq!(header[..3], ["t_s", "x_m", "y_m"]);
    assert_eq!(
        header[header.len() - 5..],
        [
            "wind_east_m_s",
            "wind_north_m_s",
            "wind_up_m_s",
            "airspeed_m_s",
            "ground_speed_m_s"
        ]
    );
    // A wind from the west blows east at 6 m/s: (6, 0, 0) on every row; the ground speed
    // lies between V − 6 and V + 6.
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v[col("wind_east_m_s")], 6.0);
        assert_eq!(v[col("wind_north_m_s")], 0.0);
        assert_eq!(v[col("airspeed_m_s")], 15.0);
        let g = v[col("ground_speed_m_s")];
        assert!((9.0 - 1e-3..=21.0 + 1e-3).contains(&g), "{line}");
    }
    let summary = read_summary(&out);
    let weather = &summary["weather"];
    assert_eq!(weather["wind"]["model"], "constant");
    assert_eq!(weather["wind"]["max_speed_m_s"], 6.0);
    let tour = &weather["tours"]["fastest"];
    for key in [
        "mean_headwind_m_s",
        "max_headwind_m_s",
        "mean_crosswind_m_s",
        "max_crosswind_m_s",
    ] {
        let v = tour[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key}: {tour}"));
        assert!(v.abs() <= 6.0 + 1e-9, "{key} = {v}");
    }
    // The proven bound (in a uniform wind it takes each leg's direction
    // against the wind) stays below the validated tour.
    let fastest = &summary["algorithms"]["fastest"];
    let t = fastest["completion_time_h"].as_f64().unwrap();
    let bound = fastest["lower_bound_h"].as_f64().unwrap();
    assert!(bound > 0.0 && t >= bound, "tour {t} h, bound {bound} h");
    // `validate` re-simulates in the same wind and accepts the tour.
    let v = run(&["validate", out.join("fastest").to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(0), "{}{}", stdout(&v), stderr(&v));
}

#[test]
fn a_still_air_summary_has_no_weather_and_its_trajectory_no_wind_columns() {
    let f = with_wind("none", "model = \"none\"");
    let out = f.parent().unwrap().join("out");
    let o = plan(&f, &out, &["--methods", "fastest", "--no-report"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(read_summary(&out).get("weather").is_none());
    let csv = std::fs::read_to_string(out.join("fastest").join("trajectory.csv")).unwrap();
    assert!(!csv.lines().next().unwrap().contains("wind"));
}

#[test]
fn a_bad_wind_is_refused_in_one_line_naming_the_field() {
    for (case, wind, needles) in [
        (
            "speed",
            "model = \"constant\"\nspeed_m_s = -3.0\nfrom_deg = 90.0",
            vec!["wind.speed_m_s", "-3", "0 to 100"],
        ),
        (
            "from",
            "model = \"constant\"\nspeed_m_s = 3.0\nfrom_deg = 400.0",
            vec!["wind.from_deg", "400", "blows from"],
        ),
        (
            "missing",
            "model = \"constant\"\nspeed_m_s = 3.0",
            vec!["wind.model", "wind.from_deg"],
        ),
        (
            "stray",
            "model = \"none\"\nspeed_m_s = 3.0",
            vec!["wind.speed_m_s", "only with wind.model"],
        ),
        (
            "layers",
            "model = \"layers\"\nlayers = [{ altitude_m = 7000.0, speed_m_s = 3.0, from_deg = 0.0 }, { altitude_m = 7000.0, speed_m_s = 5.0, from_deg = 10.0 }]",
            vec!["wind.layers[1].altitude_m", "7000", "wind.layers[0]"],
        ),
        (
            "model",
            "model = \"hurricane\"",
            vec!["wind.model", "hurricane"],
        ),
    ] {
        let f = with_wind(&format!("bad-{case}"), wind);
        let out = f.parent().unwrap().join("out");
        let o = plan(&f, &out, &["--methods", "fastest", "--no-report"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{case}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "{case}: {e}");
        for n in needles {
            assert!(e.contains(n), "{case}: {n:?} not in {e}");
        }
        assert!(!out.join("summary.json").exists(), "{case}");
    }
}

/// Writes a GRIB2 forecast over the built-in place with ecCodes
/// (`scripts/make_grib2_forecast.py`): 6 m/s east and 1 m/s north on the
/// 500, 400 and 300 hPa levels (about 5.6, 7.2 and 9.2 km), at `steps` hours
/// after 2021-01-01 00:00 UTC. `None` (skipped) without the venv.
fn forecast(dir: &std::path::Path, name: &str, steps: &str) -> Option<PathBuf> {
    let py = common::venv_python()?;
    let out = dir.join(name);
    let o = std::process::Command::new(py)
        .arg(common::workspace().join("scripts/make_grib2_forecast.py"))
        .arg(&out)
        .args([
            "--south", "-34.5", "--north", "-33.0", "--west", "150.8", "--east", "152.0",
        ])
        .args(["--step-deg", "0.25", "--date", "20210101", "--time", "0"])
        .args(["--steps", steps, "--levels", "500,400,300"])
        .args([
            "--u",
            "6 + 0*lat + 0*lev + 0*step",
            "--v",
            "1 + 0*lat + 0*lev + 0*step",
        ])
        .args(["--gh", "44330*(1-(lev/1013.25)**0.1903) + 0*lat + 0*step"])
        .output()
        .expect("python runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Some(out)
}

#[test]
fn a_plan_with_a_grib2_forecast_flies_its_wind_and_one_that_ends_too_early_is_refused() {
    let f = with_wind("grib2", "model = \"grib2\"\npaths = [\"forecast.grib2\"]");
    let d = f.parent().unwrap().to_path_buf();
    // The built-in starts at 02:00 UTC with a 10 h horizon: steps 0, 6, 12 h cover it.
    if forecast(&d, "forecast.grib2", "0,6,12").is_none() {
        return;
    }
    let out = d.join("out");
    let o = plan(&f, &out, &["--methods", "fastest", "--no-report"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("fastest").join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // The forecast's wind, to its 16-bit packing, on every row.
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!((v[col("wind_east_m_s")] - 6.0).abs() < 0.01, "{line}");
        assert!((v[col("wind_north_m_s")] - 1.0).abs() < 0.01, "{line}");
    }
    let summary = read_summary(&out);
    assert_eq!(summary["weather"]["wind"]["model"], "grib2");
    // The exports name the forecast's file, read back by fastkml and from the JSON.
    let t = check_exports(&out.join("fastest"));
    assert!(t.contains("weather grib2 wind"), "{t}");
    // The forecast's path is absolute in the summary, so `validate` finds it from anywhere.
    let v = run(&["validate", out.join("fastest").to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(0), "{}{}", stdout(&v), stderr(&v));
    // Steps 0 and 3 h end at 03:00 UTC, before the mission's hours do.
    forecast(&d, "forecast.grib2", "0,3").unwrap();
    let late = d.join("late");
    let o = plan(&f, &late, &["--methods", "fastest", "--no-report"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    for needle in [
        "wind.paths",
        "forecast.grib2 covers",
        "00:00–03:00 UTC",
        "the mission needs",
        "planner.horizon_h",
    ] {
        assert!(e.contains(needle), "{needle:?} not in {e}");
    }
    assert!(!late.join("summary.json").exists());
}

#[test]
fn a_headwind_beyond_the_airspeed_is_named_as_why_there_is_no_tour() {
    // The first leg runs from the depot (20, 15) km to A (16, 20) km: bearing
    // atan2(−4, 5) = −38.66°, i.e. 321.34°. A 20 m/s wind from there is a 20 m/s headwind
    // along the whole leg, more than the 15 m/s airspeed.
    let f = with_wind(
        "headwind",
        "model = \"constant\"\nspeed_m_s = 20.0\nfrom_deg = 321.34",
    );
    let out = f.parent().unwrap().join("out");
    let o = plan(&f, &out, &["--methods", "fastest", "--no-report"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    for needle in [
        "leg 1 (to \"A\")",
        "the headwind on the way reaches 20.0 m/s, at least the airspeed 15.0 m/s",
        "no feasible tour: leg 1: the headwind",
    ] {
        assert!(e.contains(needle), "{needle:?} not in {e}");
    }
}

/// `check_exports.py` on the exports of `tour` (a method's folder), the
/// weather entries among what it checks. Its output; panics when it fails.
/// Needs the venv: the callers have made a forecast with it, or looked for it.
fn check_exports(tour: &std::path::Path) -> String {
    let py = common::venv_python().expect("the venv");
    common::check_exports(&py, tour, &[])
}

#[test]
fn a_plan_in_a_layered_wind_names_its_layers_in_every_export() {
    // Two layers 2 km apart, 4 m/s from the west below and 8 m/s from the south-west above.
    let f = with_wind(
        "layers",
        "model = \"layers\"\nlayers = [\n  { altitude_m = 6000.0, speed_m_s = 4.0, from_deg = 270.0 },\n  { altitude_m = 8000.0, speed_m_s = 8.0, from_deg = 225.0 },\n]",
    );
    let out = f.parent().unwrap().join("out");
    let o = plan(&f, &out, &["--methods", "fastest", "--no-report"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let wind = &read_summary(&out)["weather"]["wind"];
    assert_eq!(wind["model"], "layers", "{wind}");
    let kml = std::fs::read_to_string(out.join("fastest").join("tour.kml")).unwrap();
    common::assert_kml_data(
        &kml,
        &[
            ("wind_model", "layers"),
            ("wind_layers", "2"),
            ("wind_altitude_min_m", "6000.0"),
            ("wind_altitude_max_m", "8000.0"),
        ],
    );
    let v = run(&["validate", out.join("fastest").to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(0), "{}{}", stdout(&v), stderr(&v));
    if common::venv_python().is_none() {
        return;
    }
    let t = check_exports(&out.join("fastest"));
    assert!(t.contains("weather layers wind"), "{t}");
}

/// The quick two-site scenario with its cloud layer (3.5–8 km, as built in)
/// replaced by the forecast `forecast.grib2`.
fn with_cloud_forecast(name: &str) -> PathBuf {
    let d = scratch(name);
    let text = two_site_toml().replace("enabled = false", "enabled = true");
    let cut = text.find("[mission]").expect("a [mission] section");
    let f = d.join("s.toml");
    let (head, tail) = text[..cut].split_at(text.find("[clouds]").unwrap());
    let clouds_end = tail.find("\n\n").unwrap();
    let clouds = format!(
        "{}\nsource = \"grib2\"\npaths = [\"forecast.grib2\"]",
        &tail[..clouds_end]
    );
    std::fs::write(
        &f,
        format!("{head}{clouds}{}{}", &tail[clouds_end..], &text[cut..]),
    )
    .unwrap();
    f
}

/// Writes a GRIB2 cloud forecast over the built-in place with ecCodes: base
/// and top `base`, `top` [m] and total cover `tcc` [%] (numpy expressions),
/// clear (no base or top) where `clear` holds.
fn cloud_forecast(
    dir: &std::path::Path,
    base: &str,
    top: &str,
    tcc: &str,
    clear: &str,
) -> Option<()> {
    let py = common::venv_python()?;
    let o = std::process::Command::new(py)
        .arg(common::workspace().join("scripts/make_grib2_forecast.py"))
        .arg(dir.join("forecast.grib2"))
        .args(["--kind", "clouds"])
        .args([
            "--south", "-34.5", "--north", "-33.0", "--west", "150.8", "--east", "152.0",
        ])
        .args([
            "--step-deg",
            "0.25",
            "--date",
            "20210101",
            "--time",
            "0",
            "--steps",
            "0,6,12",
        ])
        .args(["--base", base, "--top", top, "--tcc", tcc, "--clear", clear])
        .output()
        .expect("python runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Some(())
}

/// The fastest tour's energy harvested [Wh] with the clouds of `f`'s forecast, validated.
fn harvest_with(f: &std::path::Path, out: &std::path::Path) -> f64 {
    let o = plan(f, out, &["--methods", "fastest", "--no-report"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = run(&["validate", out.join("fastest").to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(0), "{}{}", stdout(&v), stderr(&v));
    read_summary(out)["algorithms"]["fastest"]["energy_harvested_wh"]
        .as_f64()
        .unwrap()
}

#[test]
fn a_cloud_forecast_sets_where_the_cloud_is_in_the_planner_and_the_check() {
    // The same deck as the built-in layer (3.5–8 km, full cover) everywhere: the tour harvests
    // what it harvests under the layer. A clear sky everywhere: no attenuation, more harvest.
    let layer = with_cloud_forecast("clouds-layer");
    let d = layer.parent().unwrap().to_path_buf();
    let same = "0*lat + 0*lon + 0*step";
    if cloud_forecast(
        &d,
        &format!("3500 + {same}"),
        &format!("8000 + {same}"),
        &format!("100 + {same}"),
        "lat < -100",
    )
    .is_none()
    {
        return;
    }
    let under_deck = harvest_with(&layer, &d.join("out"));
    // The exports name the cloud forecast's file (the clouds_… entries and weather.clouds).
    check_exports(&d.join("out").join("fastest"));
    let text = std::fs::read_to_string(&layer).unwrap();
    let flat = d.join("flat.toml");
    std::fs::write(
        &flat,
        text.replace("source = \"grib2\"\npaths = [\"forecast.grib2\"]\n", ""),
    )
    .unwrap();
    let under_layer = harvest_with(&flat, &d.join("out-flat"));
    assert!(
        (under_deck - under_layer).abs() <= 0.01 * under_layer,
        "deck {under_deck} Wh, layer {under_layer} Wh"
    );
    cloud_forecast(
        &d,
        &format!("3500 + {same}"),
        &format!("8000 + {same}"),
        &format!("0 + {same}"),
        "lat > -100",
    )
    .unwrap();
    let clear = harvest_with(&layer, &d.join("out-clear"));
    let summary = read_summary(&d.join("out-clear"));
    let flight_h = summary["algorithms"]["fastest"]["completion_time_h"]
        .as_f64()
        .unwrap();
    let deck_h = read_summary(&d.join("out"))["algorithms"]["fastest"]["completion_time_h"]
        .as_f64()
        .unwrap();
    // Per hour flown, a clear sky harvests more than the deck does.
    assert!(
        clear / flight_h > under_deck / deck_h,
        "clear {clear} Wh in {flight_h} h, deck {under_deck} Wh in {deck_h} h"
    );
}

#[test]
fn the_report_states_the_weather_and_the_map_draws_the_wind() {
    let f = with_wind(
        "report",
        "model = \"constant\"\nspeed_m_s = 6.0\nfrom_deg = 270.0",
    );
    let out = f.parent().unwrap().join("out");
    let o = plan(&f, &out, &["--methods", "fastest"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<p id=\"weather\">Weather: a constant wind of 6.0 m/s from 270°;"),
        "no weather sentence"
    );
    let map = std::fs::read_to_string(out.join("mission_map.svg")).unwrap();
    assert!(map.contains("up to 6.0 m/s"), "no wind legend on the map");
}

#[test]
fn the_forecast_wind_example_plans_and_validates_as_its_readme_says() {
    // examples/forecast-wind/README.md's commands, into a scratch folder.
    let d = scratch("example");
    let out = d.join("out-forecast");
    let scenario = common::workspace().join("examples/forecast-wind/scenario.toml");
    let o = plan(&scenario, &out, &["--methods", "fastest", "--no-report"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = read_summary(&out);
    assert_eq!(summary["weather"]["wind"]["model"], "grib2");
    let h = summary["algorithms"]["fastest"]["completion_time_h"]
        .as_f64()
        .unwrap();
    assert!((h - 1.18).abs() < 0.005, "the README says 1.18 h; {h} h");
    let v = run(&["validate", out.join("fastest").to_str().unwrap()]);
    assert_eq!(v.status.code(), Some(0), "{}{}", stdout(&v), stderr(&v));
}
