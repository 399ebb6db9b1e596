//! Scenarios on real DEMs with geographic positions: the example round-trips
//! and resolves; SRTM tiles side by side and an ESRI grid in EPSG:4326 give
//! the same terrain in the local frame; DEM errors name the file and field.

use std::path::{Path, PathBuf};

use solar_uav_scenario::Scenario;
use solar_uav_scenario::{
    Altitude, GeoPosition, Point, Site, Terrain, TerrainSource, VoidHandling,
};
use solar_uav_setup::world::build_world_resolving;
use solar_uav_testkit::fixtures::{geographic_esri_grid, EsriOrigin};
use solar_uav_world::dem::srtm_hgt::write_srtm_hgt;
use solar_uav_world::geodesy::LocalFrame;

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/jacksboro/scenario.toml")
}

fn scratch(name: &str) -> PathBuf {
    solar_uav_testkit::files::scratch_dir("geo", name)
}

#[test]
fn the_example_round_trips_and_resolves_its_positions() {
    let path = example();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(&path).unwrap();
    let s = Scenario::from_toml_str_validated(&text, &file).unwrap();
    assert!(s.mission.depot.geo.is_some() && s.mission.depot.x_m.is_nan());
    let back = Scenario::from_toml_str_validated(&s.to_toml_string(), "printed").unwrap();
    assert_eq!(back, s);
    let mut r = s.clone();
    let world = build_world_resolving(&mut r, &file).unwrap();
    let frame = LocalFrame::new(36.5896, -84.2458).unwrap();
    let (x, y) = frame.to_local_xy(36.5925, -84.21333);
    assert!((r.mission.depot.x_m - x).abs() < 1e-9 && (r.mission.depot.y_m - y).abs() < 1e-9);
    assert_eq!(r.mission.depot.z_m, 1300.0);
    // Sites on the ground: their altitude is the terrain's there; the file's comments
    // give the DEM sample at each (1040, 956, 760, 535 m), the 75 m local grid smooths it.
    for (site, dem_m) in world.sites.iter().zip([1040.0, 956.0, 760.0, 535.0]) {
        let ground = world
            .terrain
            .height_at_m(site.position_m[0], site.position_m[1])
            .unwrap();
        assert_eq!(site.position_m[2], ground);
        assert!(
            (ground - dem_m).abs() < 40.0,
            "{}: {ground} against {dem_m}",
            site.name
        );
    }
    // The resolved scenario (as summary.json records it) resolves to itself again.
    let mut again = r.clone();
    build_world_resolving(&mut again, &file).unwrap();
    assert_eq!(again, r);
    let json = serde_json::to_value(&r).unwrap();
    let from_json: Scenario = serde_json::from_value(json).unwrap();
    assert_eq!(from_json, r);
}

/// The error building the world of `s` gives, as one line.
fn world_error(s: &Scenario, file: &str) -> String {
    match build_world_resolving(&mut s.clone(), file) {
        Ok(_) => panic!("the world of the scenario was built; expected an error"),
        Err(e) => e.to_string(),
    }
}

fn surface(lat: f64, lon: f64) -> f64 {
    2000.0 + 300.0 * ((lon - 12.0) * 9.0).sin() + 500.0 * (lat - 47.5)
}

fn tiles_scenario(dir: &Path) -> Scenario {
    let mut s = Scenario::paper();
    s.place.latitude_deg = 47.5;
    s.place.longitude_deg = 12.0;
    let mut t = Terrain::basic(TerrainSource::SrtmHgt, None, None);
    t.paths = Some(vec!["N47E011.hgt".into(), "N47E012.hgt".into()]);
    t.cell_size_m = Some(250.0);
    t.x_min_m = Some(-20_000.0);
    t.x_max_m = Some(20_000.0);
    t.y_min_m = Some(-20_000.0);
    t.y_max_m = Some(20_000.0);
    // The grid is these bounds, all of it flown.
    t.region = Some(solar_uav_scenario::TerrainRegion::Dem);
    s.terrain = t;
    s.mission.depot = Point {
        x_m: f64::NAN,
        y_m: f64::NAN,
        z_m: f64::NAN,
        geo: Some(GeoPosition {
            lat_deg: 47.5,
            lon_deg: 12.0,
            altitude: Some(Altitude::AglM(600.0)),
        }),
    };
    s.sites = vec![
        Site {
            name: "west tile".into(),
            x_m: f64::NAN,
            y_m: f64::NAN,
            z_m: None,
            geo: Some(GeoPosition {
                lat_deg: 47.55,
                lon_deg: 11.85,
                altitude: Some(Altitude::AglM(0.0)),
            }),
        },
        Site {
            name: "east tile".into(),
            x_m: f64::NAN,
            y_m: f64::NAN,
            z_m: None,
            geo: Some(GeoPosition {
                lat_deg: 47.45,
                lon_deg: 12.15,
                altitude: Some(Altitude::AmslM(2500.0)),
            }),
        },
    ];
    let _ = dir;
    s
}

#[test]
fn srtm_tiles_side_by_side_and_a_geographic_esri_grid_give_the_same_terrain() {
    let d = scratch("tiles");
    for name in ["N47E011.hgt", "N47E012.hgt"] {
        write_srtm_hgt(&d.join(name), 1201, |lat, lon| Some(surface(lat, lon))).unwrap();
    }
    let file = d.join("s.toml").display().to_string();
    let s = tiles_scenario(&d);
    s.validate(&file).unwrap();
    let back = Scenario::from_toml_str_validated(&s.to_toml_string(), &file).unwrap();
    assert_eq!(back.terrain, s.terrain);
    let mut r = s.clone();
    let world = build_world_resolving(&mut r, &file).unwrap();
    let frame = LocalFrame::new(47.5, 12.0).unwrap();
    // Every node of the local grid, across both tiles, bounds the surface from above: it is
    // the DEM's highest point over the node's adjacent cells, so at least the surface at the
    // node (less the SRTM rounding to whole metres, 0.5 m) and at most the surface's rise
    // over the farthest point of those cells: |∇h| ≤ √(0.0359² + 0.0045²) = 0.0362 (300 m ·
    // 9 rad per degree of longitude, 1° = 75.3 km; 500 m per degree of latitude) over
    // 255 m · √2 = 361 m (a cell of 250 m and the 2 % slack) is 13.1 m, plus the rounding.
    let t = &world.terrain;
    assert_eq!((t.ncols(), t.nrows()), (161, 161));
    let (mut below, mut above): (f64, f64) = (0.0, 0.0);
    for row in (0..t.nrows()).step_by(7) {
        for col in (0..t.ncols()).step_by(7) {
            let (x, y) = (t.node_x_m(col), t.node_y_m(row));
            let (lat, lon) = frame.to_geographic(x, y).unwrap();
            let d = t.node_height_m(col, row) - surface(lat, lon);
            below = below.max(-d);
            above = above.max(d);
        }
    }
    assert!(below < 0.6 && above < 13.7, "{below} {above}");
    let ground = t.height_at_m(0.0, 0.0).unwrap();
    assert!((r.mission.depot.z_m - (ground + 600.0)).abs() < 1e-3);
    assert!(ground - surface(47.5, 12.0) > -0.6 && ground - surface(47.5, 12.0) < 13.7);
    assert_eq!(world.sites[1].position_m[2], 2500.0);
    // The same surface as an ESRI ASCII grid in EPSG:4326 (0.005°) gives the same terrain.
    let asc = d.join("g.asc");
    let text = geographic_esri_grid(161, 101, 47.25, 11.6, 0.005, EsriOrigin::Center, 3, surface);
    std::fs::write(&asc, text).unwrap();
    let mut e = s.clone();
    e.terrain.source = TerrainSource::EsriAscii;
    e.terrain.paths = None;
    e.terrain.path = Some("g.asc".into());
    e.terrain.crs = Some("EPSG:4326".into());
    e.validate(&file).unwrap();
    let world_e = build_world_resolving(&mut e, &file).unwrap();
    let diff = world_e
        .terrain
        .heights_m()
        .iter()
        .zip(world.terrain.heights_m())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    // Both grids take the maximum over the same regions of two samplings of one smooth
    // surface: they differ by the SRTM rounding to whole metres (0.5 m) and the two DEMs'
    // interpolation errors (measured: 0.53 m in all).
    assert!(diff < 0.7, "{diff}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn dem_errors_name_the_file_and_the_field() {
    let d = scratch("errors");
    write_srtm_hgt(&d.join("N47E011.hgt"), 1201, |lat, lon| {
        Some(surface(lat, lon))
    })
    .unwrap();
    // A diagonal neighbour: the tiles do not form a rectangle.
    write_srtm_hgt(&d.join("N48E012.hgt"), 1201, |lat, lon| {
        Some(surface(lat, lon))
    })
    .unwrap();
    let file = d.join("s.toml").display().to_string();
    let mut s = tiles_scenario(&d);
    s.terrain.paths = Some(vec!["N47E011.hgt".into(), "N48E012.hgt".into()]);
    let e = world_error(&s, &file);
    assert!(
        e.starts_with(&file) && e.contains("terrain.paths") && e.contains("full rectangle"),
        "{e}"
    );
    // A missing tile names its path.
    s.terrain.paths = Some(vec!["N47E011.hgt".into(), "N47E013.hgt".into()]);
    let e = world_error(&s, &file);
    assert!(
        e.contains("N47E013.hgt") && e.contains("cannot read"),
        "{e}"
    );
    // A hole inside the data refused (nodata reaching the edge would not be: it is outside the data).
    write_srtm_hgt(&d.join("N47E012.hgt"), 1201, |lat, lon| {
        (!((47.3..47.4).contains(&lat) && (12.3..12.4).contains(&lon))).then(|| surface(lat, lon))
    })
    .unwrap();
    s.terrain.paths = Some(vec!["N47E011.hgt".into(), "N47E012.hgt".into()]);
    s.terrain.voids = Some(VoidHandling::Refuse);
    let e = world_error(&s, &file);
    assert!(
        e.contains("terrain.voids = \"refuse\"") && e.contains("void sample(s) inside the data"),
        "{e}"
    );
    // The scenario's words, never Rust debug text.
    assert!(!e.contains("Some(") && !e.contains("Refuse"), "{e}");
    // Filled, the same tiles load, and no height is anywhere near -32768.
    s.terrain.voids = Some(VoidHandling::Fill);
    let w = build_world_resolving(&mut s.clone(), &file).unwrap();
    assert!(
        w.terrain.min_height_m() > 1000.0,
        "{}",
        w.terrain.min_height_m()
    );
    // Bounds outside the DEM name a node.
    s.terrain.x_max_m = Some(200_000.0);
    let e = world_error(&s, &file);
    assert!(e.contains("lies outside the DEM"), "{e}");
    // Scenario-level checks: fields that do not belong to the source.
    let mut bad = tiles_scenario(&d);
    bad.terrain.crs = Some("EPSG:4326".into());
    let e = bad.validate("b.toml").unwrap_err().to_string();
    assert!(e.contains("terrain.crs"), "{e}");
    let mut bad = Scenario::paper();
    bad.terrain.cell_size_m = Some(50.0);
    let e = bad.validate("b.toml").unwrap_err().to_string();
    assert!(e.contains("terrain.cell_size_m"), "{e}");
    let mut bad = tiles_scenario(&d);
    bad.terrain.source = TerrainSource::EsriAscii;
    bad.terrain.paths = None;
    bad.terrain.path = Some("g.asc".into());
    bad.terrain.crs = Some("EPSG:3857".into());
    let e = bad.validate("b.toml").unwrap_err().to_string();
    assert!(e.contains("EPSG:3857") && e.contains("EPSG:4326"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}
