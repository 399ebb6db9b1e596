//! Real terrain, geographic coordinates and ground-station exports, checked
//! end to end and by real clients: the example on a real DEM plans,
//! validates and exports; pymavlink, fastkml and geojson (and the
//! QGroundControl loader's rules) accept the exports; GeoTIFFs written by
//! rasterio agree with an SRTM tile and an ESRI grid of the same surface.
//!
//! The Python clients run from the venv `.ci/run` makes (`.ci/venv`, or
//! `SOLAR_UAV_PYTHON`). Without it the client checks are skipped with a
//! message, except under CI (`CI=true`), where a missing venv fails.

use std::path::PathBuf;
use std::process::Output;

use solar_uav_testkit::fixtures::{geographic_esri_grid, EsriOrigin};
use solar_uav_world::dem::{self, Crs, GeoRaster};
use solar_uav_world::geodesy::LocalFrame;

mod common;
use common::{bin, python, read_summary, text, venv_python, workspace};

fn scratch(name: &str) -> PathBuf {
    common::scratch("real", name)
}

const ALGORITHMS: [&str; 3] = ["rrt", "rrt_star", "shortened"];
const EXPORTS: [(&str, &str); 4] = [
    ("plan", "tour.plan"),
    ("waypoints", "tour.waypoints"),
    ("kml", "tour.kml"),
    ("geojson", "tour.geojson"),
];

#[test]
fn real_terrain_example_plans_validates_and_exports() {
    let scenario = workspace().join("examples/jacksboro/scenario.toml");
    let out = scratch("example");
    // A small K keeps the test fast; the example plans with its own K = 5000 too.
    let o = bin()
        .args(["plan", scenario.to_str().unwrap(), "--k", "1000", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let summary = read_summary(&out);
    let frame = LocalFrame::new(36.5896, -84.2458).unwrap();
    let mut feasible = 0;
    for alg in ALGORITHMS {
        if summary["algorithms"][alg]["feasible"].as_bool() != Some(true) {
            continue;
        }
        feasible += 1;
        let dir = out.join(alg);
        let v = bin().arg("validate").arg(&dir).output().unwrap();
        assert!(v.status.success(), "{alg}: {}", text(&v));
        // trajectory.csv: the geographic columns are the frame's view of x, y, z.
        let traj = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        let mut lines = traj.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            header[header.len() - 3..],
            ["lat_deg", "lon_deg", "alt_amsl_m"]
        );
        for line in lines.step_by(97) {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let n = f.len();
            let (x, y) = frame.to_local_xy(f[n - 3], f[n - 2]);
            assert!((x - f[1]).abs() < 0.01 && (y - f[2]).abs() < 0.01, "{line}");
            assert_eq!(f[n - 1], f[3]);
        }
        // The first row is the depot given by latitude and longitude in the scenario.
        let first: Vec<f64> = traj
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        let n = first.len();
        assert!((first[n - 3] - 36.5925).abs() < 1e-7 && (first[n - 2] + 84.21333).abs() < 1e-7);
        assert_eq!(first[n - 1], 1300.0);
        // Every trajectory sample lies within 50 m of the exported legs (independently of
        // the exporter: the .waypoints file's positions mapped back into the frame).
        let wps: Vec<[f64; 3]> = std::fs::read_to_string(dir.join("tour.waypoints"))
            .unwrap()
            .lines()
            .skip(2) // the header and the home row
            .map(|l| {
                let f: Vec<f64> = l.split('\t').map(|x| x.parse().unwrap()).collect();
                let (x, y) = frame.to_local_xy(f[8], f[9]);
                (f[3], [x, y, f[10]])
            })
            .filter(|(command, _)| *command == 16.0) // the waypoints, not the takeoff, speed and end
            .map(|(_, p)| p)
            .collect();
        let seg = |p: [f64; 3], a: [f64; 3], b: [f64; 3]| {
            let ab: Vec<f64> = (0..3).map(|k| b[k] - a[k]).collect();
            let ap: Vec<f64> = (0..3).map(|k| p[k] - a[k]).collect();
            let l2: f64 = ab.iter().map(|v| v * v).sum();
            let t = if l2 > 0.0 {
                (ap.iter().zip(&ab).map(|(u, v)| u * v).sum::<f64>() / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (0..3)
                .map(|k| (ap[k] - t * ab[k]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        for line in traj.lines().skip(1) {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let p = [f[1], f[2], f[3]];
            let d = wps
                .windows(2)
                .map(|w| seg(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= 50.0,
                "{alg}: sample at t = {} s is {d:.1} m from the legs",
                f[0]
            );
        }
        assert!(
            wps.len() * 10 < traj.lines().count(),
            "{alg}: {} waypoints",
            wps.len()
        );
        // `export` writes the same files as `plan`.
        for (fmt, file) in EXPORTS {
            let planned = std::fs::read(dir.join(file)).unwrap();
            let again = out.join(format!("{alg}-{file}"));
            let e = bin()
                .arg("export")
                .arg(&dir)
                .args(["--format", fmt, "--out"])
                .arg(&again)
                .output()
                .unwrap();
            assert!(e.status.success(), "{}", text(&e));
            assert_eq!(std::fs::read(&again).unwrap(), planned, "{alg} {fmt}");
        }
        // Waypoints keep every site visit: the waypoint at each entry time is inside N_i.
        let gj: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("tour.geojson")).unwrap())
                .unwrap();
        let visits = gj["features"][0]["properties"]["visits"]
            .as_array()
            .unwrap();
        let entries = summary["algorithms"][alg]["site_entry_times_s"]
            .as_array()
            .unwrap();
        assert_eq!(visits.len(), entries.len());
        // Real terrain: no synthetic-terrain notice in any export.
        for (_, file) in EXPORTS {
            let t = std::fs::read_to_string(dir.join(file)).unwrap();
            assert!(!t.contains("NOT A REAL PLACE"), "{alg} {file}");
        }
        assert_eq!(gj["features"][0]["properties"]["synthetic_terrain"], false);
        for (v, t) in visits.iter().zip(entries) {
            assert!(
                (v["t_s"].as_f64().unwrap() - t.as_f64().unwrap()).abs() < 0.5,
                "{v} {t}"
            );
        }
    }
    assert!(feasible >= 1, "no feasible tour at K = 1000: {}", text(&o));
    let Some(py) = venv_python() else { return };
    for alg in ALGORITHMS {
        let dir = out.join(alg);
        if !dir.join("tour.plan").exists() {
            continue;
        }
        let c = python(&py, "check_exports.py", &[&dir]);
        assert!(c.status.success(), "{alg}: {}", text(&c));
        assert_eq!(text(&c).matches("ok ").count(), 4, "{}", text(&c));
    }
    // The checks can fail: a broken copy of each file is refused.
    let alg = ALGORITHMS
        .iter()
        .find(|a| out.join(a).join("tour.plan").exists())
        .unwrap();
    let src = out.join(alg);
    type Breakage = fn(String) -> String;
    let breakages: [(&str, Breakage); 4] = [
        ("tour.waypoints", |t| {
            t.replacen("QGC WPL 110", "QGC WPL 100", 1)
        }),
        ("tour.kml", |t| {
            t.replacen(
                "<altitudeMode>absolute</altitudeMode>",
                "<altitudeMode>sideways</altitudeMode>",
                1,
            )
        }),
        ("tour.geojson", |t| {
            t.replacen("\"LineString\"", "\"Line\"", 1)
        }),
        ("tour.plan", |t| {
            t.replacen("\"fileType\": \"Plan\"", "\"fileType\": \"Mission\"", 1)
        }),
    ];
    for (file, breakage) in breakages {
        let copy = scratch(&format!("broken-{file}"));
        let broken = copy.join(alg);
        std::fs::create_dir_all(&broken).unwrap();
        std::fs::copy(out.join("summary.json"), copy.join("summary.json")).unwrap();
        for (_, f) in EXPORTS {
            std::fs::copy(src.join(f), broken.join(f)).unwrap();
        }
        let t = std::fs::read_to_string(broken.join(file)).unwrap();
        std::fs::write(broken.join(file), breakage(t)).unwrap();
        let c = python(&py, "check_exports.py", &[&broken]);
        assert!(
            !c.status.success(),
            "{file}: the broken copy passed: {}",
            text(&c)
        );
        let _ = std::fs::remove_dir_all(&copy);
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The surface every test DEM samples (as `write_test_geotiffs.py`'s `h`).
fn h(lat: f64, lon: f64) -> f64 {
    use std::f64::consts::PI;
    1000.0
        + 400.0 * (2.0 * PI * (lon - 11.0) / 0.2).sin() * (2.0 * PI * (lat - 47.0) / 0.15).cos()
        + 200.0 * (lat - 47.0)
}

#[test]
fn rasterio_geotiffs_agree_with_srtm_and_esri() {
    let Some(py) = venv_python() else { return };
    let d = scratch("dems");
    let o = python(&py, "write_test_geotiffs.py", &[&d]);
    assert!(o.status.success(), "{}", text(&o));
    // The same surface as an SRTM 3″ tile and as an ESRI grid in EPSG:4326.
    let hgt = d.join("N47E011.hgt");
    dem::srtm_hgt::write_srtm_hgt(&hgt, 1201, |lat, lon| Some(h(lat, lon))).unwrap();
    let asc = d.join("geo.asc");
    let t = geographic_esri_grid(401, 401, 47.3, 11.3, 0.001, EsriOrigin::Corner, 2, h);
    std::fs::write(&asc, t).unwrap();
    let mut rasters: Vec<(&str, GeoRaster)> = vec![
        ("srtm", dem::srtm_hgt::read_srtm_hgt(&hgt).unwrap()),
        (
            "esri",
            dem::esri::read_esri_dem(&asc, Crs::Wgs84Geographic).unwrap(),
        ),
    ];
    for name in ["geo_int16", "geo_float64", "utm_float32", "utm_int32"] {
        let r = dem::geotiff::read_geotiff(&d.join(format!("{name}.tif"))).unwrap();
        let want = if name.starts_with("utm") {
            Crs::from_epsg(32632).unwrap()
        } else {
            Crs::Wgs84Geographic
        };
        assert_eq!(r.crs, want, "{name}");
        assert_eq!(r.void_count(), 0, "{name}");
        rasters.push((name, r));
    }
    // At the same geographic points every raster gives the surface to within
    // interpolation: |h''| ≤ 400 (2π/15.1 km)² = 6.9e-5 /m, so bilinear
    // interpolation over the coarsest cells (SRTM 3″: 93 m × 63 m) is off by
    // at most 6.9e-5 (93² + 63²) / 8 = 0.11 m, plus 0.5 m where heights were
    // rounded to whole metres (SRTM, Int16, Int32): 0.7 m in all.
    let mut worst = [0.0f64; 6];
    for k in 0..400 {
        let lat = 47.35 + 0.3 * ((k * 37 % 400) as f64 / 400.0);
        let lon = 11.35 + 0.3 * ((k * 151 % 400) as f64 / 400.0);
        for (i, (name, r)) in rasters.iter().enumerate() {
            let got = r.sample_geographic(lat, lon).unwrap_or(f64::NAN);
            let err = (got - h(lat, lon)).abs();
            assert!(
                err < 0.7,
                "{name} at ({lat}, {lon}): {got} against {}",
                h(lat, lon)
            );
            worst[i] = worst[i].max(err);
        }
    }
    eprintln!("largest differences from the surface [m]: {worst:?}");
    // Resampled onto one local grid (100 m), they agree with each other to the
    // sum of two such errors plus the local grid's own interpolation
    // (6.9e-5 · 2 · 100² / 8 = 0.17 m).
    let frame = LocalFrame::new(47.5, 11.5).unwrap();
    let spec = dem::LocalGridSpec {
        cell_size_m: Some(100.0),
        x_min_m: Some(-10_000.0),
        x_max_m: Some(10_000.0),
        y_min_m: Some(-10_000.0),
        y_max_m: Some(10_000.0),
    };
    let fields: Vec<_> = rasters
        .iter()
        .map(|(name, r)| (name, dem::resample_to_local(r, &frame, &spec).unwrap()))
        .collect();
    let base = &fields[0].1;
    for (name, f) in &fields[1..] {
        assert_eq!(f.ncols(), base.ncols());
        let worst = f
            .heights_m()
            .iter()
            .zip(base.heights_m())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        // Each grid bounds its own source's surface from above over its cells (docs/MODEL.md,
        // the DEM surface), so the grids' excess over the common surface differs with the
        // source's sampling: up to 1.54 m between the UTM Float32 file and the SRTM tile here,
        // where the sources themselves lie within 0.5 m of the surface.
        assert!(
            worst < 2.0,
            "{name} differs from the SRTM tile by up to {worst} m"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn export_refuses_bad_input_with_exit_code_2() {
    let d = scratch("export-bad");
    let export = |args: &[&str]| -> Output {
        bin()
            .arg("export")
            .arg(d.join("rrt"))
            .args(args)
            .output()
            .unwrap()
    };
    let o = export(&[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("rrt: no such folder") && text(&o).contains("DIR/METHOD"),
        "{}",
        text(&o)
    );
    let o = export(&["--format", "gpx"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("allowed: plan, waypoints, kml, geojson or all"),
        "{}",
        text(&o)
    );
    let o = export(&["--out", "x.kml"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&d);
}

/// Writes `lat,lon` lines, converts them with PROJ (`proj_local_frame.py`)
/// and returns PROJ's local `(x, y)` [m] of each.
fn proj_local_xy(
    py: &std::path::Path,
    dir: &std::path::Path,
    name: &str,
    frame: &LocalFrame,
    points: &[(f64, f64)],
) -> Vec<(f64, f64)> {
    let src = dir.join(format!("{name}.csv"));
    let dst = dir.join(format!("{name}_xy.csv"));
    let lines: String = points
        .iter()
        .map(|(lat, lon)| format!("{lat:.12},{lon:.12}\n"))
        .collect();
    std::fs::write(&src, lines).unwrap();
    let (lat0, lon0) = (
        frame.origin_lat_deg().to_string(),
        frame.origin_lon_deg().to_string(),
    );
    let o = python(
        py,
        "proj_local_frame.py",
        &[
            lat0.as_str(),
            lon0.as_str(),
            src.to_str().unwrap(),
            dst.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let out = std::fs::read_to_string(&dst).unwrap();
    let xy: Vec<(f64, f64)> = out
        .lines()
        .map(|l| {
            let (x, y) = l.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    assert_eq!(xy.len(), points.len());
    xy
}

/// A coarse geographic GeoTIFF (0.02° pixels: 1.5 km × 2.2 km at 47° N, written
/// by rasterio): the planning grid's nodes, at the DEM's own spacing and at
/// 100 m, sit where PROJ puts them within 1 cm up to ~75 km from the frame's
/// origin, and the grid's heights at the DEM's own sample points (placed by
/// PROJ) are the samples where the sample is a summit (the highest within
/// 4 samples: the grid bounds the DEM surface from above, docs/MODEL.md, so
/// elsewhere it is at or above the sample, by up to the rise over a cell).
/// The 100 m rows interpolate between exact nodes (the stride bounded to
/// 1 cm, `dem::geographic_row`); the 1.5 km grid converts every node.
#[test]
fn coarse_geotiff_grid_nodes_agree_with_proj_within_a_centimetre() {
    let Some(py) = venv_python() else { return };
    let d = scratch("coarse");
    let o = python(
        &py,
        "write_test_geotiffs.py",
        &[d.to_str().unwrap(), "coarse"],
    );
    assert!(o.status.success(), "{}", text(&o));
    let r = dem::geotiff::read_geotiff(&d.join("coarse_geo.tif")).unwrap();
    assert_eq!((r.ncols, r.nrows, r.crs), (100, 80, Crs::Wgs84Geographic));
    let frame = LocalFrame::new(47.1, 11.0).unwrap();
    let coarse = dem::resample_to_local(&r, &frame, &dem::LocalGridSpec::default()).unwrap();
    let c = coarse.cell_size_m();
    assert!(c >= 1000.0, "{c}");
    // Every node of the coarse grid, and every 40th row of a 100 m grid over the same DEM.
    let fine_spec = dem::LocalGridSpec {
        cell_size_m: Some(100.0),
        ..Default::default()
    };
    let fine = dem::resample_to_local(&r, &frame, &fine_spec).unwrap();
    let mut nodes = Vec::new();
    let mut positions = Vec::new();
    let mut row = Vec::new();
    for (f, every) in [(&coarse, 1), (&fine, 40)] {
        for j in (0..f.nrows()).step_by(every) {
            let y = f.node_y_m(j);
            dem::geographic_row(&frame, f.x0_m(), f.cell_size_m(), f.ncols(), y, &mut row);
            for (i, g) in row.iter().enumerate() {
                nodes.push((f.node_x_m(i), y));
                positions.push(g.expect("a node on the ellipsoid"));
            }
        }
    }
    let xy = proj_local_xy(&py, &d, "nodes", &frame, &positions);
    let worst = nodes
        .iter()
        .zip(&xy)
        .map(|(a, b)| (a.0 - b.0).hypot(a.1 - b.1))
        .fold(0.0f64, f64::max);
    eprintln!(
        "{} nodes ({} × {} at {c} m, and rows at 100 m): farthest from PROJ's {:.2} mm",
        nodes.len(),
        coarse.ncols(),
        coarse.nrows(),
        worst * 1e3
    );
    assert!(worst < 0.01, "a node is {worst} m from where PROJ puts it");
    // The DEM's sample points, placed by PROJ.
    let samples: Vec<(f64, f64)> = (0..r.nrows)
        .flat_map(|row| (0..r.ncols).map(move |col| (col, row)))
        .map(|(col, row)| {
            let (x, y) = (r.x0 + col as f64 * r.dx, r.y0 + row as f64 * r.dy);
            r.crs.to_geographic(x, y)
        })
        .collect();
    let sxy = proj_local_xy(&py, &d, "samples", &frame, &samples);
    let (mut summits, mut inside) = (0, 0);
    for (k, &(x, y)) in sxy.iter().enumerate() {
        let Some(h) = coarse.height_at_m(x, y) else {
            continue;
        };
        inside += 1;
        let (col, row) = (k % r.ncols, k / r.ncols);
        let v = r.values[k] as f64;
        assert!(
            h >= v - 1e-3,
            "sample ({col}, {row}) {v} m above the grid's {h} m"
        );
        let summit = (row.saturating_sub(4)..(row + 5).min(r.nrows)).all(|rr| {
            (col.saturating_sub(4)..(col + 5).min(r.ncols))
                .all(|cc| (rr, cc) == (row, col) || r.values[rr * r.ncols + cc] < r.values[k])
        });
        if summit {
            summits += 1;
            assert!(
                (h - v).abs() < 1e-3,
                "summit sample ({col}, {row}) {v} m, the grid there {h} m"
            );
        }
    }
    eprintln!("{inside} DEM samples inside the grid, {summits} of them summits");
    assert!(
        summits >= 10 && inside > 4000,
        "{summits} summits, {inside} samples"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A scenario over `dem` (a GeoTIFF in `dir`) at (47.5° N, 11.5° E): the
/// built-in aircraft, battery, clouds and flight band (depot 7850 m, sites
/// 7400 m), 21 June from 10:00 CEST; `terrain` extra lines, `sites` (name,
/// latitude, longitude).
fn geotiff_scenario(
    dir: &std::path::Path,
    dem: &str,
    terrain: &str,
    sites: &[(&str, f64, f64)],
) -> PathBuf {
    common::geographic_scenario(
        dir,
        (47.5, 11.5),
        (47.5, 11.5),
        &format!("source = \"geotiff\"\npath = \"{dem}\"\n{terrain}"),
        sites,
    )
}

/// Two sites near the south-west and north-east of the data, whose region
/// (their box and the depot's plus 3 km) reaches into the nodata strips.
const NODATA_SITES: [(&str, f64, f64); 2] =
    [("south-west", 47.33, 11.33), ("north-east", 47.66, 11.66)];

/// A reprojected UTM GeoTIFF with nodata outside its data (the warp's corners
/// and strips to the west and south, written by rasterio): the grid's nodes
/// with data have the heights of the same file with those pixels filled in
/// (no terrain invented next to the nodata, none under it), the nodes
/// without are marked; planned, no tour point lies over a DEM cell without
/// data and the tours validate. A site in the nodata, and an interior hole
/// with `voids = "refuse"`, are each one clear line, exit 2.
#[test]
fn reprojected_utm_geotiff_with_nodata_corners_is_planned_without_invented_terrain() {
    let Some(py) = venv_python() else { return };
    let d = scratch("nodata");
    let o = python(
        &py,
        "write_test_geotiffs.py",
        &[d.to_str().unwrap(), "nodata"],
    );
    assert!(o.status.success(), "{}", text(&o));
    let mut r = dem::geotiff::read_geotiff(&d.join("utm_nodata.tif")).unwrap();
    let outside = r.outside_data().iter().filter(|&&o| o).count() as u64;
    assert!(
        outside > 10_000 && outside == r.void_count(),
        "{outside} of {}",
        r.void_count()
    );
    assert_eq!(r.fill_voids(dem::VoidPolicy::Refuse).unwrap(), 0);
    let mut full = dem::geotiff::read_geotiff(&d.join("utm_full.tif")).unwrap();
    assert_eq!(full.fill_voids(dem::VoidPolicy::Refuse).unwrap(), 0);
    assert_eq!(full.void_count(), 0);
    // The same grid from both: equal wherever the nodata file has data.
    let frame = LocalFrame::new(47.5, 11.5).unwrap();
    let spec = dem::LocalGridSpec::default();
    let a = dem::resample_to_local_marking_no_data(&r, &frame, &spec).unwrap();
    let b = dem::resample_to_local(&full, &frame, &spec).unwrap();
    let mask = a.no_data_nodes.as_ref().expect("nodes without data");
    let marked = mask.iter().filter(|&&m| m).count();
    assert!(marked > 1000, "{marked} nodes without data");
    for (k, (&ha, &hb)) in a.field.heights_m().iter().zip(b.heights_m()).enumerate() {
        if !mask[k] {
            assert_eq!(ha, hb, "node {k}");
        }
    }
    eprintln!(
        "{marked} of {} grid nodes without data; the others equal the filled file's",
        mask.len()
    );
    // Planned: every trajectory point over DEM cells with data.
    let s = geotiff_scenario(&d, "utm_nodata.tif", "", &NODATA_SITES);
    // `terrain` writes the grid's nodes without data as NODATA, not as their placeholders.
    let t = bin()
        .args([
            "terrain",
            s.to_str().unwrap(),
            "--out",
            d.join("nodata.asc").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(t.status.success(), "{}", text(&t));
    assert!(
        common::stderr(&t).contains("nodes without terrain data written as NODATA"),
        "{}",
        text(&t)
    );
    let asc = std::fs::read_to_string(d.join("nodata.asc")).unwrap();
    let nodata = asc
        .lines()
        .skip(6)
        .flat_map(|l| l.split(' '))
        .filter(|v| *v == "-9999")
        .count();
    assert!(nodata > 100, "{nodata} NODATA nodes in the terrain grid");
    let out = d.join("out");
    let o = bin()
        .args(["plan", s.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args([
            "--methods",
            "rrt,fastest",
            "--k",
            "1500",
            "--no-report",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let mut points = 0;
    for method in ["rrt", "fastest"] {
        let csv = out.join(method).join("trajectory.csv");
        if !csv.exists() {
            continue;
        }
        let v = bin()
            .args(["validate", out.join(method).to_str().unwrap()])
            .output()
            .unwrap();
        assert!(v.status.success(), "{method}: {}", text(&v));
        let body = std::fs::read_to_string(&csv).unwrap();
        let mut lines = body.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
        let (ix, iy) = (col("x_m"), col("y_m"));
        for l in lines {
            let f: Vec<&str> = l.split(',').collect();
            let (x, y): (f64, f64) = (f[ix].parse().unwrap(), f[iy].parse().unwrap());
            let (lat, lon) = frame.to_geographic(x, y).unwrap();
            assert!(
                r.sample_geographic(lat, lon).is_some(),
                "{method}: ({x:.1}, {y:.1}) m lies over a DEM cell without data"
            );
            points += 1;
        }
    }
    assert!(points > 100, "no tour: {}", text(&o));
    // A site in the nodata strip to the west: one line naming it.
    let mut sites = NODATA_SITES.to_vec();
    sites[0] = ("in the nodata", 47.40, 11.29);
    // `plan --methods fastest` of `scenario` into `out`: refused (exit 2) in one line, that line.
    let refusal = |scenario: &std::path::Path, out: &str| -> String {
        let o = bin()
            .args([
                "plan",
                scenario.to_str().unwrap(),
                "--out",
                d.join(out).to_str().unwrap(),
            ])
            .args(["--methods", "fastest", "--quiet"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        let e = common::stderr(&o);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        e
    };
    let s = geotiff_scenario(&d, "utm_nodata.tif", "", &sites);
    let e = refusal(&s, "out2");
    assert!(e.contains("sites[0] (\"in the nodata\")"), "{e}");
    assert!(e.contains("has no data there"), "{e}");
    assert!(!e.contains("Some(") && !e.contains("panicked"), "{e}");
    // An interior hole: filled by default, refused with voids = "refuse" in one line.
    let s = geotiff_scenario(&d, "utm_hole.tif", "", &NODATA_SITES);
    let t = bin()
        .args([
            "terrain",
            s.to_str().unwrap(),
            "--out",
            d.join("hole.asc").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(t.status.success(), "{}", text(&t));
    let s = geotiff_scenario(&d, "utm_hole.tif", "voids = \"refuse\"\n", &NODATA_SITES);
    let e = refusal(&s, "out3");
    for want in [
        "utm_hole.tif",
        "9 void sample(s) inside the data",
        "terrain.voids",
        "\"fill\"",
        "in EPSG:32632",
    ] {
        assert!(e.contains(want), "{want}: {e}");
    }
    assert!(!e.contains("Some(") && !e.contains("panicked"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
