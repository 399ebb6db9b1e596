//! The GRIB2 reader on real files: forecasts written by ecCodes
//! (`scripts/make_grib2_forecast.py`, run with the Python of the venv
//! `.ci/run` makes, `.ci/venv`, or `SOLAR_UAV_PYTHON`). Without the venv or
//! ecCodes these tests print why and return, except under CI (`CI=true`),
//! where they fail.
//!
//! Precision: the files use simple packing with 16 bits per value and no
//! decimal scaling, so a value is stored as R + k·2^E and read back within
//! half a step, 2^E / 2, of the value written (E, the binary scale factor,
//! is in the script's JSON for each message); the reader keeps 32-bit floats,
//! so it agrees with ecCodes' own decoding to 1e-6 relative. Expected
//! interpolated values come from the script, computed with numpy from the
//! values ecCodes decodes (not from this reader).

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use solar_uav_world::weather::grib2::CLOUD_COVER_THRESHOLD;
use solar_uav_world::{Grib2Clouds, Grib2Wind, LatLonBox, LocalFrame, WindField};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The venv's Python with ecCodes, or `None` (skip, with a message) outside CI.
fn python() -> Option<PathBuf> {
    let p = std::env::var("SOLAR_UAV_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|_| workspace().join(".ci/venv/bin/python"));
    let ok = p.exists()
        && Command::new(&p)
            .args(["-c", "import eccodes, numpy"])
            .output()
            .is_ok_and(|o| o.status.success());
    if ok {
        return Some(p);
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "CI=true but {} cannot import eccodes and numpy (bash .ci/run installs .ci/requirements.txt): the GRIB2 tests cannot be skipped under CI",
            p.display()
        );
    }
    eprintln!(
        "skipped: no Python with eccodes at {} (run bash .ci/run, or set SOLAR_UAV_PYTHON)",
        p.display()
    );
    None
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("solar-uav-grib2-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the script: writes `dir/name` (and its JSON) with `args`.
fn make(py: &Path, dir: &Path, name: &str, args: &[&str]) -> (PathBuf, Value) {
    let out = dir.join(name);
    let json = dir.join(format!("{name}.json"));
    let o = Command::new(py)
        .arg(workspace().join("scripts/make_grib2_forecast.py"))
        .arg(&out)
        .arg("--json")
        .arg(&json)
        .args(args)
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "make_grib2_forecast.py {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let doc = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (out, doc)
}

/// Writes a file the reader is to refuse (no JSON needed, but the script writes it).
fn make_file(py: &Path, dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    make(py, dir, name, args).0
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn messages(doc: &Value) -> &Vec<Value> {
    doc["messages"].as_array().unwrap()
}

fn is(m: &Value, cat: i64, num: i64, level_type: i64) -> bool {
    m["parameterCategory"] == cat
        && m["parameterNumber"] == num
        && m["typeOfFirstFixedSurface"] == level_type
}

/// 2026-07-01 09:00 UTC, the script's default reference time.
const REF: i64 = 1_782_896_400;

/// Half a packing step of a message: the precision of its stored values.
fn half_step(m: &Value) -> f64 {
    2f64.powi(m["binaryScaleFactor"].as_i64().unwrap() as i32)
        / 2.0
        / 10f64.powi(m["decimalScaleFactor"].as_i64().unwrap() as i32)
}

/// Checks every grid point of every u/v/gh message of `doc` against `wind`.
fn check_grid_points(wind: &Grib2Wind, doc: &Value) -> usize {
    let msgs = messages(doc);
    let mut checked = 0;
    for mu in msgs.iter().filter(|m| is(m, 2, 2, 100)) {
        let same = |m: &&Value, c, n| {
            is(m, c, n, 100) && m["level"] == mu["level"] && m["valid_unix_s"] == mu["valid_unix_s"]
        };
        let mv = msgs.iter().find(|m| same(m, 2, 3)).unwrap();
        let mh = msgs.iter().find(|m| same(m, 3, 5)).unwrap();
        let t = wind
            .times_unix_s()
            .iter()
            .position(|&t| t == mu["valid_unix_s"].as_i64().unwrap())
            .unwrap();
        let lats = mu["latitudes"].as_array().unwrap();
        let lons = mu["longitudes"].as_array().unwrap();
        for p in 0..lats.len() {
            let (lat, lon) = (f(&lats[p]), f(&lons[p]));
            let h_ec = f(&mh["values"][p]);
            // The level of this height in the profile there.
            let prof = wind.profile_at(lat, lon, t);
            let level = prof
                .iter()
                .find(|l| (l[0] - h_ec).abs() < 1e-3 * h_ec.abs().max(1.0))
                .unwrap_or_else(|| panic!("no level at {h_ec} m at ({lat}, {lon}): {prof:?}"));
            for (got, m) in [(level[0], mh), (level[1], mu), (level[2], mv)] {
                let ec = f(&m["values"][p]);
                let written = f(&m["written"][p]);
                assert!(
                    (got - ec).abs() <= 1e-6 * ec.abs().max(1.0),
                    "{got} vs ecCodes {ec}"
                );
                assert!(
                    (got - written).abs() <= half_step(m) * 1.0001 + 1e-6 * written.abs(),
                    "{got} vs written {written}, half step {}",
                    half_step(m)
                );
            }
            // And the interpolated wind at that altitude, there and then, is the level's.
            let [e, n] =
                wind.east_north_at_m_s(lat, lon, level[0], mu["valid_unix_s"].as_f64().unwrap());
            assert!((e - level[1]).abs() < 1e-9 && (n - level[2]).abs() < 1e-9);
            checked += 1;
        }
    }
    checked
}

fn check_queries(wind: &Grib2Wind, doc: &Value, tol: f64) {
    let qs = doc["queries"].as_array().unwrap();
    assert!(!qs.is_empty());
    for q in qs {
        let [e, n] =
            wind.east_north_at_m_s(f(&q["lat"]), f(&q["lon"]), f(&q["alt_m"]), f(&q["unix_s"]));
        let (xe, xn) = (f(&q["east_north_m_s"][0]), f(&q["east_north_m_s"][1]));
        assert!(
            (e - xe).abs() < tol && (n - xn).abs() < tol,
            "at {q}: reader ({e}, {n}), numpy ({xe}, {xn})"
        );
    }
}

/// Query points: off the grid points, between levels, below the lowest and
/// above the highest, between forecast steps and at them.
fn queries() -> Vec<String> {
    let mut q = Vec::new();
    for (lat, lon) in [(45.1, 6.7), (44.23, 7.91), (45.77, 6.02), (44.5, 7.5)] {
        for alt in [50.0, 1457.0, 2000.0, 4321.0, 9000.0] {
            for dt in [0, 3600, 3 * 3600, 5 * 3600 + 600, 6 * 3600] {
                q.push(format!("{lat},{lon},{alt},{}", REF + dt));
            }
        }
    }
    q
}

fn with_queries<'a>(args: &[&'a str], q: &'a [String]) -> Vec<&'a str> {
    let mut v = args.to_vec();
    for s in q {
        v.push("--query");
        v.push(s);
    }
    v
}

#[test]
fn isobaric_winds_and_heights_at_the_grid_points_are_the_values_written() {
    let Some(py) = python() else { return };
    let dir = temp_dir("points");
    let (path, doc) = make(&py, &dir, "forecast.grib2", &[]);
    let wind = Grib2Wind::read(&[path]).unwrap();
    assert_eq!(wind.times_unix_s(), &[REF, REF + 3 * 3600, REF + 6 * 3600]);
    // 5 × 5 points, 3 levels, 3 steps.
    assert_eq!(check_grid_points(&wind, &doc), 25 * 3 * 3);
    // The speed bound is the largest stored speed.
    let msgs = messages(&doc);
    let mut max = 0f64;
    for mu in msgs.iter().filter(|m| is(m, 2, 2, 100)) {
        let mv = msgs
            .iter()
            .find(|m| {
                is(m, 2, 3, 100)
                    && m["level"] == mu["level"]
                    && m["valid_unix_s"] == mu["valid_unix_s"]
            })
            .unwrap();
        for p in 0..25 {
            max = max.max(f(&mu["values"][p]).hypot(f(&mv["values"][p])));
        }
    }
    assert!(
        (wind.max_speed_m_s() - max).abs() < 1e-5 * max,
        "{} vs {max}",
        wind.max_speed_m_s()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn interpolation_in_space_altitude_and_time_matches_numpy() {
    let Some(py) = python() else { return };
    let dir = temp_dir("interp");
    let q = queries();
    let (path, doc) = make(&py, &dir, "forecast.grib2", &with_queries(&[], &q));
    let wind = Grib2Wind::read(&[path]).unwrap();
    check_queries(&wind, &doc, 1e-4);
    // Heights above ground (the surface's HGT added) and above sea level.
    let (path, doc) = make(
        &py,
        &dir,
        "agl.grib2",
        &with_queries(
            &["--level-type", "above-ground", "--levels", "10,300,1500"],
            &q,
        ),
    );
    check_queries(&Grib2Wind::read(&[path]).unwrap(), &doc, 1e-4);
    let (path, doc) = make(
        &py,
        &dir,
        "asl.grib2",
        &with_queries(
            &["--level-type", "above-sea", "--levels", "1000,2000,3500"],
            &q,
        ),
    );
    check_queries(&Grib2Wind::read(&[path]).unwrap(), &doc, 1e-4);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_field_in_the_local_frame_is_the_latitude_longitude_interpolation() {
    let Some(py) = python() else { return };
    let dir = temp_dir("frame");
    let (path, _) = make(&py, &dir, "forecast.grib2", &[]);
    let wind = Grib2Wind::read(&[path]).unwrap();
    let frame = LocalFrame::new(45.0, 7.0).unwrap();
    let field = wind.field(&frame, REF + 1800);
    for (x, y, z, t) in [
        (0.0, 0.0, 2000.0, 0.0),
        (12_345.0, -20_000.0, 3000.0, 7200.0),
        (-30_000.0, 40_000.0, 800.0, 4.5 * 3600.0),
    ] {
        let (lat, lon) = frame.to_geographic(x, y).unwrap();
        let [e, n] = wind.east_north_at_m_s(lat, lon, z, (REF + 1800) as f64 + t);
        let w = field.wind_enu_m_s(x, y, z, t);
        assert_eq!(w, [e, n, 0.0]);
        assert!(e.hypot(n) <= field.max_speed_m_s());
    }
    assert!(!field.is_uniform());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scanning_order_longitude_convention_and_packing_do_not_change_the_wind() {
    let Some(py) = python() else { return };
    let dir = temp_dir("forms");
    let west = [
        "--west",
        "-3",
        "--east",
        "-1",
        "--u",
        "3 + 2*(lat-45) - 1.5*(lon+2) + 0.8*(lat-45)*(lon+2)",
    ];
    let (base, _) = make(&py, &dir, "base.grib2", &west);
    let base = Grib2Wind::read(&[base]).unwrap();
    let variants: Vec<Vec<&str>> = vec![
        vec!["--scan", "south-to-north"],
        vec!["--lon-0-360"],
        vec!["--packing", "grid_complex"],
        vec!["--packing", "grid_complex_spatial_differencing"],
        vec!["--packing", "grid_ccsds"],
    ];
    for (k, extra) in variants.iter().enumerate() {
        let mut args = west.to_vec();
        args.extend(extra);
        let (path, doc) = make(&py, &dir, &format!("v{k}.grib2"), &args);
        let w = Grib2Wind::read(&[path]).unwrap();
        assert_eq!(w.coverage().area, base.coverage().area, "{extra:?}");
        // The precision of the coarsest message.
        let tol = messages(&doc).iter().map(half_step).fold(0.0, f64::max) * 2.0 + 1e-5;
        for (lat, lon) in [(44.0, -3.0), (45.3, -2.2), (46.0, -1.0), (44.9, -1.37)] {
            for z in [500.0, 2500.0, 6000.0] {
                let a = base.east_north_at_m_s(lat, lon, z, (REF + 3600) as f64);
                let b = w.east_north_at_m_s(lat, lon, z, (REF + 3600) as f64);
                assert!(
                    (a[0] - b[0]).abs() < tol && (a[1] - b[1]).abs() < tol,
                    "{extra:?} at ({lat}, {lon}, {z}): {a:?} vs {b:?}"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn steps_in_several_files_read_as_one_forecast() {
    let Some(py) = python() else { return };
    let dir = temp_dir("files");
    let (one, _) = make(&py, &dir, "all.grib2", &[]);
    let (a, _) = make(&py, &dir, "step0.grib2", &["--steps", "0"]);
    let (b, _) = make(&py, &dir, "step3_6.grib2", &["--steps", "3,6"]);
    let one = Grib2Wind::read(&[one]).unwrap();
    let two = Grib2Wind::read(&[b.clone(), a.clone()]).unwrap();
    assert_eq!(one.times_unix_s(), two.times_unix_s());
    for t in [REF, REF + 5000, REF + 6 * 3600] {
        assert_eq!(
            one.east_north_at_m_s(45.2, 6.8, 2222.0, t as f64),
            two.east_north_at_m_s(45.2, 6.8, 2222.0, t as f64)
        );
    }
    assert_eq!(
        two.coverage().files,
        vec![b.display().to_string(), a.display().to_string()]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn coverage_and_the_one_line_coverage_error() {
    let Some(py) = python() else { return };
    let dir = temp_dir("coverage");
    let (path, _) = make(&py, &dir, "forecast.grib2", &[]);
    let wind = Grib2Wind::read(std::slice::from_ref(&path)).unwrap();
    let c = wind.coverage();
    assert_eq!(
        (
            c.area.south_deg,
            c.area.north_deg,
            c.area.west_deg,
            c.area.east_deg
        ),
        (44.0, 46.0, 6.0, 8.0)
    );
    assert!(!c.global);
    assert_eq!((c.first_unix_s, c.last_unix_s), (REF, REF + 6 * 3600));
    let (lo, hi) = c.altitude_m.unwrap();
    // 850 hPa ≈ 1457 m ± 30 m over the grid, 500 hPa ≈ 5574 m.
    assert!(
        (1400.0..1460.0).contains(&lo) && (5500.0..5580.0).contains(&hi),
        "{lo} {hi}"
    );
    let inside = LatLonBox {
        south_deg: 44.5,
        north_deg: 45.1,
        west_deg: 6.5,
        east_deg: 7.2,
    };
    wind.check_covers(&inside, (1500.0, 3000.0), (REF + 600, REF + 4 * 3600))
        .unwrap();
    let e = wind
        .check_covers(
            &LatLonBox {
                south_deg: 43.8,
                ..inside
            },
            (1500.0, 3000.0),
            (REF - 1800, REF + 3 * 3600 + 1800),
        )
        .unwrap_err()
        .to_string();
    let lo_hi = format!("{lo:.0}–{hi:.0} m");
    assert_eq!(
        e,
        format!(
            "{} covers 44.0–46.0°N, 6.0–8.0°E, {lo_hi}, 09:00–15:00 UTC on 2026-07-01; the mission needs 43.8–45.1°N, 6.5–7.2°E, 1500–3000 m, 08:30–12:30 UTC on 2026-07-01: it goes beyond the forecast's south edge, it starts before the first forecast time",
            path.display()
        )
    );
    // Ending after the last step, on the next day.
    let e = wind
        .check_covers(&inside, (1500.0, 3000.0), (REF, REF + 20 * 3600))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("2026-07-01 09:00 – 2026-07-02 05:00 UTC")
            && e.ends_with("it ends after the last forecast time"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn clouds_base_top_and_cover() {
    let Some(py) = python() else { return };
    let dir = temp_dir("clouds");
    let (path, doc) = make(&py, &dir, "clouds.grib2", &["--kind", "clouds"]);
    let clouds = Grib2Clouds::read(&[path]).unwrap();
    assert!(clouds.has_cover());
    let msgs = messages(&doc);
    let mut seen = (0, 0, 0);
    for mb in msgs.iter().filter(|m| is(m, 3, 5, 2)) {
        let t = mb["valid_unix_s"].as_f64().unwrap();
        let mt = msgs
            .iter()
            .find(|m| is(m, 3, 5, 3) && m["valid_unix_s"] == mb["valid_unix_s"])
            .unwrap();
        let mc = msgs
            .iter()
            .find(|m| is(m, 6, 1, 1) && m["valid_unix_s"] == mb["valid_unix_s"])
            .unwrap();
        for p in 0..25 {
            let (lat, lon) = (f(&mb["latitudes"][p]), f(&mb["longitudes"][p]));
            let got = clouds.cloud_at_lat_lon(lat, lon, t);
            let cover = f(&mc["values"][p]) / 100.0;
            match (mb["values"][p].as_f64(), mt["values"][p].as_f64()) {
                (Some(b), Some(tp)) if cover >= CLOUD_COVER_THRESHOLD => {
                    let (gb, gt) = got.unwrap_or_else(|| panic!("no cloud at ({lat}, {lon})"));
                    assert!(
                        (gb - b).abs() <= half_step(mb) + 1e-3
                            && (gt - tp).abs() <= half_step(mt) + 1e-3
                    );
                    assert!((gb - f(&mb["written"][p])).abs() <= half_step(mb) * 1.0001 + 1e-3);
                    seen.0 += 1;
                }
                (Some(_), Some(_)) => {
                    assert_eq!(got, None, "cover {cover} below the threshold");
                    seen.1 += 1;
                }
                _ => {
                    assert_eq!(got, None, "no cloud written at ({lat}, {lon})");
                    seen.2 += 1;
                }
            }
        }
    }
    // Cloud, thin cover, clear sky: each case met.
    assert!(seen.0 > 0 && seen.1 > 0 && seen.2 > 0, "{seen:?}");
    // Halfway between two cloudy grid points in longitude, and halfway in time:
    // the means of the four values (reference computed here from ecCodes' values).
    let at = |m: &Value, lat: f64, lon: f64| {
        let p = (0..25)
            .find(|&p| f(&m["latitudes"][p]) == lat && f(&m["longitudes"][p]) == lon)
            .unwrap();
        f(&m["values"][p])
    };
    let by = |c, t: i64| {
        msgs.iter()
            .find(|m| is(m, 3, 5, c) && m["valid_unix_s"] == t)
            .unwrap()
    };
    let (b0, b3) = (by(2, REF), by(2, REF + 3 * 3600));
    let want =
        (at(b0, 45.0, 7.5) + at(b0, 45.0, 8.0) + at(b3, 45.0, 7.5) + at(b3, 45.0, 8.0)) / 4.0;
    let (base, _) = clouds
        .cloud_at_lat_lon(45.0, 7.75, (REF + 5400) as f64)
        .unwrap();
    assert!((base - want).abs() < 1e-3, "{base} vs {want}");
    // Through the local frame.
    let frame = LocalFrame::new(45.0, 7.75).unwrap();
    let field = clouds.field(&frame, REF);
    let (b, _) = field.cloud_at(0.0, 0.0, 5400.0).unwrap();
    assert!((b - base).abs() < 1e-6);
    // Coverage: no altitudes; the times.
    let e = clouds
        .check_covers(
            &LatLonBox {
                south_deg: 44.5,
                north_deg: 45.0,
                west_deg: 6.5,
                east_deg: 7.0,
            },
            (REF, REF + 7 * 3600),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("clouds.grib2 covers 44.0–46.0°N, 6.0–8.0°E, 09:00–15:00 UTC on 2026-07-01; the mission needs 44.5–45.0°N, 6.5–7.0°E, 09:00–16:00 UTC"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `error` is one line naming `path` and containing each of `words`.
fn assert_one_line(error: &str, path: &Path, words: &[&str]) {
    assert!(!error.contains('\n'), "{error}");
    assert!(error.starts_with(&path.display().to_string()), "{error}");
    for w in words {
        assert!(error.contains(w), "{w:?} not in: {error}");
    }
}

#[test]
fn malformed_forecasts_are_refused_in_one_line() {
    let Some(py) = python() else { return };
    let dir = temp_dir("malformed");
    let (good, _) = make(&py, &dir, "good.grib2", &[]);
    let bytes = std::fs::read(&good).unwrap();
    // Cut inside a message (not between two, which leaves a shorter valid
    // forecast): refused.
    let cut = dir.join("cut.grib2");
    for n in [
        0,
        3,
        10,
        17,
        bytes.len() / 3 + 7,
        bytes.len() / 2,
        bytes.len() - 5,
        bytes.len() - 1,
    ] {
        std::fs::write(&cut, &bytes[..n]).unwrap();
        let e = Grib2Wind::read(std::slice::from_ref(&cut))
            .unwrap_err()
            .to_string();
        let words: &[&str] = if n < 4 {
            &["not a GRIB2 file"]
        } else {
            &["truncated"]
        };
        assert_one_line(&e, &cut, words);
    }
    let text = dir.join("notes.grib2");
    std::fs::write(&text, "wind 10 kt from the west\n").unwrap();
    assert_one_line(
        &Grib2Wind::read(std::slice::from_ref(&text))
            .unwrap_err()
            .to_string(),
        &text,
        &["not a GRIB2 file", "77 69 6e 64", "allowed"],
    );
    let cases: Vec<(&str, Vec<&str>, Vec<&str>)> = vec![
        (
            "temperature.grib2",
            vec!["--only", "t"],
            vec!["no wind", "UGRD", "allowed"],
        ),
        (
            "no_v.grib2",
            vec!["--omit", "v@700@3"],
            vec![
                "UGRD (u wind, 0/2/2) at 700 hPa valid 2026-07-01 12:00 UTC",
                "has no VGRD",
                "allowed",
            ],
        ),
        (
            "no_hgt.grib2",
            vec!["--only", "u,v"],
            vec!["at 850 hPa", "has no HGT", "allowed"],
        ),
        (
            "no_ground.grib2",
            vec![
                "--level-type",
                "above-ground",
                "--levels",
                "10",
                "--only",
                "u,v",
            ],
            vec!["10 m above ground", "surface", "allowed"],
        ),
        (
            "polar.grib2",
            vec!["--sample", "polar_stereographic_pl_grib2"],
            vec![
                "grid template 3.20 (polar stereographic) is not supported",
                "allowed: 3.0",
            ],
        ),
        (
            "gaussian.grib2",
            vec!["--sample", "reduced_gg_pl_32_grib2", "--only", "u"],
            vec!["grid template 3.40 (Gaussian latitude/longitude) is not supported"],
        ),
        (
            "ieee.grib2",
            vec!["--packing", "grid_ieee"],
            vec![
                "data representation 5.4 (IEEE floating point) is not supported",
                "allowed: 5.0",
            ],
        ),
        (
            "missing.grib2",
            vec!["--missing", "(lat > 45.7) & (lon > 7.7)"],
            vec![
                "missing or not finite",
                "latitude 46.0000°, longitude 8.0000°",
            ],
        ),
    ];
    for (name, args, words) in cases {
        let path = make_file(&py, &dir, name, &args);
        let e = Grib2Wind::read(std::slice::from_ref(&path))
            .unwrap_err()
            .to_string();
        assert_one_line(&e, &path, &words);
    }
    // Two files on different grids.
    let other = make_file(
        &py,
        &dir,
        "finer.grib2",
        &["--step-deg", "0.25", "--steps", "9"],
    );
    let e = Grib2Wind::read(&[good.clone(), other.clone()])
        .unwrap_err()
        .to_string();
    assert_one_line(
        &e,
        &other,
        &[
            "on the grid 9 × 9 points",
            "has 5 × 5 points",
            "allowed: every field of a forecast on one grid",
        ],
    );
    // The same step twice.
    let e = Grib2Wind::read(&[good.clone(), good.clone()])
        .unwrap_err()
        .to_string();
    assert_one_line(&e, &good, &["is given twice"]);
    // Clouds from a wind file.
    let e = Grib2Clouds::read(std::slice::from_ref(&good))
        .unwrap_err()
        .to_string();
    assert_one_line(&e, &good, &["no clouds", "cloud base"]);
    let _ = std::fs::remove_dir_all(&dir);
}
