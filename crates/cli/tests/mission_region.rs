//! A DEM as users have it, planned in the mission's region: two adjacent SRTM
//! 1″ tiles of real size (3601 × 3601 samples each, 2° × 1° at 46.5° N) with
//! four sites about 35 km apart. With the default `terrain.region =
//! "mission"` the flight space is the sites' bounding box plus
//! `terrain.region_margin_m`, the terrain grid reaches beyond it only for
//! the terrain that can shade it, and `plan` finds validated tours;
//! `terrain.region = "dem"` grids the whole DEM as before (and is refused
//! within the default memory budget, naming the terrain, not the horizon);
//! a site outside the DEM is one clear line.

mod common;

use std::path::{Path, PathBuf};

use common::{plan, read, read_summary, run, scratch, stderr, text};

use solar_uav_testkit::fixtures::alpine_tiles::{self, SITES};

/// Writes N46E010.hgt and N46E011.hgt (1″, 3601 × 3601) into `dir` and
/// returns their folder.
fn tiles(dir: &Path) -> PathBuf {
    alpine_tiles::write(dir, 3601).unwrap();
    for name in alpine_tiles::FILE_NAMES {
        assert_eq!(
            std::fs::metadata(dir.join(name)).unwrap().len(),
            3601 * 3601 * 2
        );
    }
    dir.to_path_buf()
}

/// The scenario over the two tiles: the built-in aircraft, battery, clouds
/// and flight band (depot 7850 m, sites 7400 m, ceiling 8000 m) at 46.5° N on
/// 21 June from 10:00 CEST, a 6 h horizon; `terrain` extra lines.
fn scenario(dir: &Path, terrain: &str, sites: &[(&str, f64, f64)]) -> PathBuf {
    common::geographic_scenario(
        dir,
        (46.5, 11.0),
        (46.51, 11.005),
        &format!("source = \"srtm-hgt\"\npaths = [\"N46E010.hgt\", \"N46E011.hgt\"]\n{terrain}"),
        sites,
    )
}

/// The flight space and sites of a plan: the region is the sites' box plus the
/// margin, smaller than the DEM, and every tour stays inside it.
#[test]
fn two_srtm_1s_tiles_plan_in_the_mission_region_with_validated_tours() {
    let dir = tiles(&scratch("region", "plan"));
    let s = scenario(&dir, "", &SITES);
    let out = dir.join("out");
    let o = plan(
        &s,
        &out,
        &[
            "--methods",
            "rrt,fastest",
            "--k",
            "1500",
            "--no-report",
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let summary = read_summary(&out);
    // The sites' local positions and the region around them.
    let sc = &summary["scenario"];
    let pts: Vec<(f64, f64)> = std::iter::once(&sc["mission"]["depot"])
        .chain(sc["sites"].as_array().unwrap())
        .map(|p| (p["x_m"].as_f64().unwrap(), p["y_m"].as_f64().unwrap()))
        .collect();
    let (x0, x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.0), a.1.max(p.0))
    });
    let (y0, y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    assert!(
        x1 - x0 > 30_000.0 && y1 - y0 > 30_000.0,
        "{x0} {x1} {y0} {y1}"
    );
    let margin = solar_uav_scenario::defaults::REGION_MARGIN_M;
    let mut tours = 0;
    for method in ["rrt", "fastest"] {
        let csv = out.join(method).join("trajectory.csv");
        if !csv.exists() {
            continue;
        }
        tours += 1;
        let v = run(&["validate", out.join(method).to_str().unwrap()]);
        assert!(v.status.success(), "{method}: {}", text(&v));
        // Every sample inside the region (the box plus the margin, and a cell of snapping).
        let body = read(&csv);
        let mut lines = body.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let (ix, iy) = (
            header.iter().position(|h| *h == "x_m").unwrap(),
            header.iter().position(|h| *h == "y_m").unwrap(),
        );
        for l in lines {
            let f: Vec<&str> = l.split(',').collect();
            let (x, y): (f64, f64) = (f[ix].parse().unwrap(), f[iy].parse().unwrap());
            let out_by = (x0 - x).max(x - x1).max(y0 - y).max(y - y1);
            assert!(
                out_by <= margin + 100.0,
                "{method}: ({x}, {y}) is {out_by} m outside the sites' box"
            );
        }
    }
    assert!(tours >= 1, "no tour: {}", text(&o));
    // The terrain grid: more than the region (the casters), far less than the DEM.
    let t = run(&[
        "terrain",
        s.to_str().unwrap(),
        "--out",
        dir.join("grid.asc").to_str().unwrap(),
    ]);
    assert!(t.status.success(), "{}", text(&t));
    let grid = read(&dir.join("grid.asc"));
    let header = |key: &str| -> f64 {
        grid.lines()
            .find(|l| l.to_ascii_lowercase().starts_with(key))
            .and_then(|l| l.split_whitespace().nth(1))
            .unwrap()
            .parse()
            .unwrap()
    };
    let (nc, nr, c) = (header("ncols"), header("nrows"), header("cellsize"));
    let (w, d) = ((nc - 1.0) * c, (nr - 1.0) * c);
    assert!(
        w >= x1 - x0 + 2.0 * margin - 2.0 * c && d >= y1 - y0 + 2.0 * margin - 2.0 * c,
        "{w} x {d}"
    );
    // The DEM is 2° × 1°: about 153 km × 111 km.
    assert!(w < 100_000.0 && d < 80_000.0, "{w} x {d} m");
}

/// `terrain.region = "dem"` grids the whole DEM (today's behaviour), and at
/// its own spacing that does not fit the default memory budget: the refusal
/// names the terrain and the knobs that help, not the horizon.
#[test]
fn region_dem_is_the_whole_dem_and_its_refusal_names_the_terrain() {
    let dir = tiles(&scratch("region", "dem"));
    let s = scenario(&dir, "region = \"dem\"\n", &SITES);
    let o = plan(
        &s,
        &dir.join("out"),
        &["--methods", "fastest", "--memory-budget-mb", "1024"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let e = stderr(&o);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains("terrain.region = \"dem\""), "{e}");
    assert!(e.contains("the whole DEM"), "{e}");
    assert!(e.contains("shadow maps"), "{e}");
    assert!(e.contains("--memory-budget-mb"), "{e}");
    assert!(e.contains("terrain.cell_size_m"), "{e}");
    assert!(!e.contains("horizon"), "{e}");
    // The whole DEM's grid, at a coarse spacing to keep the test short: its
    // extent is the DEM's (the largest frame rectangle inside it), as the
    // resampler's default bounds.
    let s = scenario(&dir, "region = \"dem\"\ncell_size_m = 500.0\n", &SITES);
    let t = run(&[
        "terrain",
        s.to_str().unwrap(),
        "--out",
        dir.join("dem.asc").to_str().unwrap(),
    ]);
    assert!(t.status.success(), "{}", text(&t));
    let raster = solar_uav_world::dem::srtm_hgt::read_srtm_tiles(&[
        dir.join("N46E010.hgt").as_path(),
        dir.join("N46E011.hgt").as_path(),
    ])
    .unwrap();
    let frame = solar_uav_world::geodesy::LocalFrame::new(46.5, 11.0).unwrap();
    let old = solar_uav_world::dem::resample_to_local(
        &raster,
        &frame,
        &solar_uav_world::dem::LocalGridSpec {
            cell_size_m: Some(500.0),
            ..Default::default()
        },
    )
    .unwrap();
    let f = std::fs::File::open(dir.join("dem.asc")).unwrap();
    let got = solar_uav_world::esri_ascii::read_esri_ascii(std::io::BufReader::new(f)).unwrap();
    assert_eq!((got.ncols(), got.nrows()), (old.ncols(), old.nrows()));
    assert!((got.x0_m() - old.x0_m()).abs() < 0.01 && (got.y0_m() - old.y0_m()).abs() < 0.01);
    for (a, b) in got.heights_m().iter().zip(old.heights_m()) {
        assert!((a - b).abs() < 0.01, "{a} {b}");
    }
}

/// At a budget too small for even the coarsest grid of the mission's region,
/// the refusal names the region, its spacing, the shadow maps and the knobs.
#[test]
fn a_region_too_large_for_the_budget_is_refused_naming_the_region_and_its_knobs() {
    let dir = tiles(&scratch("region", "refuse"));
    let s = scenario(&dir, "", &SITES);
    let o = plan(
        &s,
        &dir.join("out"),
        &["--methods", "fastest", "--memory-budget-mb", "64"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let e = stderr(&o);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    for needle in [
        "terrain.region_margin_m",
        "a region of",
        "shadow maps",
        "the coarsest tried",
        "--memory-budget-mb",
        "terrain.cell_size_m",
    ] {
        assert!(e.contains(needle), "{needle}: {e}");
    }
    assert!(!e.contains("horizon"), "{e}");
}

/// A site outside the DEM's data: one line naming the site and the DEM's coverage, exit 2.
#[test]
fn a_site_outside_the_dem_is_one_clear_line() {
    let dir = tiles(&scratch("region", "outside"));
    let mut sites = SITES.to_vec();
    sites[2] = ("off the map", 47.2, 11.23);
    let s = scenario(&dir, "", &sites);
    let o = plan(&s, &dir.join("out"), &["--methods", "fastest"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let e = stderr(&o);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains("sites[2] (\"off the map\")"), "{e}");
    assert!(e.contains("inside the DEM's data"), "{e}");
    assert!(e.contains("latitude 46.000000° to 47.000000°"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
}
