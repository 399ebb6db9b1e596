//! A DEM holding a one-sample spike on a summit, finer than the planning grid
//! and with the spike midway between planning nodes: the planning surface
//! keeps the spike's height, no planned tour passes within d_s of it, and the
//! independent validator rejects a tour that does.

use solar_uav_model::kinematics::Control;
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::tour::Segment;
use solar_uav_plan::validate::{terrain_distance_m, validate_tour};
use solar_uav_scenario::{Point, Scenario, Site, Terrain, TerrainSource};
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;
use solar_uav_testkit::fixtures::{geographic_esri_grid, EsriOrigin};

const LAT0: f64 = 47.5;
const LON0: f64 = 12.0;
/// The spike's height [m]: 600 m above the smooth summit under it.
const SPIKE_M: f64 = 7200.0;

/// A smooth 600 m summit on a 6000 m plateau centred on (LAT0, LON0), and
/// the one sample at (LAT0, LON0) raised to [`SPIKE_M`].
fn dem_height(lat: f64, lon: f64) -> f64 {
    if (lat - LAT0).abs() < 1e-9 && (lon - LON0).abs() < 1e-9 {
        return SPIKE_M;
    }
    let (dy, dx) = ((lat - LAT0) * 111_200.0, (lon - LON0) * 75_100.0);
    6000.0 + 600.0 * (-(dx * dx + dy * dy) / (1500.0f64 * 1500.0)).exp()
}

/// A scenario over a 0.001° EPSG:4326 ESRI grid (111 m × 75 m cells) planned
/// on a 250 m grid whose nodes stand 125 m east, west, north and south of
/// the spike; depot 4 km west of it at `depot_z_m`, one site 4 km east,
/// flight below `ceiling_m`.
fn spike_scenario(dir: &std::path::Path, depot_z_m: f64, ceiling_m: f64) -> (Scenario, String) {
    let asc = dir.join("spike.asc");
    let text = geographic_esri_grid(
        161,
        121,
        LAT0 - 0.06,
        LON0 - 0.08,
        0.001,
        EsriOrigin::Center,
        1,
        dem_height,
    );
    std::fs::write(&asc, text).unwrap();
    let mut s = Scenario::paper();
    s.clouds.enabled = false;
    s.place.latitude_deg = LAT0;
    s.place.longitude_deg = LON0;
    s.place.utc_offset_h = 1.0;
    s.time.start_local = "2021-06-21T12:00:00".into();
    s.mission.ceiling_m = ceiling_m;
    s.planner.horizon_h = 4.0;
    s.planner.k = 250;
    let mut t = Terrain::basic(TerrainSource::EsriAscii, None, None);
    t.path = Some("spike.asc".into());
    t.crs = Some("EPSG:4326".into());
    t.cell_size_m = Some(250.0);
    t.x_min_m = Some(-5625.0);
    t.x_max_m = Some(5625.0);
    t.y_min_m = Some(-5625.0);
    t.y_max_m = Some(5625.0);
    // The whole grid is the flight space (the spike, not the region, is under test).
    t.region = Some(solar_uav_scenario::TerrainRegion::Dem);
    s.terrain = t;
    s.mission.depot = Point::xyz(-4000.0, 0.0, depot_z_m);
    s.sites = vec![Site {
        name: "east".into(),
        x_m: 4000.0,
        y_m: 0.0,
        z_m: Some(6700.0),
        geo: None,
    }];
    let file = dir.join("s.toml").display().to_string();
    (s, file)
}

#[test]
fn the_planning_surface_keeps_the_spike_and_no_tour_passes_within_d_s_of_it() {
    let dir = solar_uav_testkit::files::scratch_dir("dem-spike", "plan");
    // The ceiling 50 m above the spike: no tour can pass over it keeping d_s.
    let (s, file) = spike_scenario(&dir, 7000.0, SPIKE_M + 50.0);
    s.validate(&file).unwrap();
    let world = build_world(&s, &file).unwrap();
    // The spike sits midway between four nodes; the grid's surface there is at least its height.
    let t = &world.terrain;
    let h = t.height_at_m(0.0, 0.0).unwrap();
    assert!(
        h >= SPIKE_M,
        "the planning surface at the spike: {h} m < {SPIKE_M} m"
    );
    // Interpolating the nodes' DEM heights instead would have cut it: every node is
    // at least 125 m from the spike, more than one DEM cell, so no node sees it.
    let frame = s.local_frame(&file).unwrap();
    let (lat, lon) = frame.to_geographic(125.0, 125.0).unwrap();
    assert!(dem_height(lat, lon) < SPIKE_M - 300.0);
    let p = prepare(&s, &world, &file).unwrap();
    let runs = p.problem().run_all(&Termination::never());
    let setup = p.validation_setup(&s, &world);
    let d_s = s.mission.safety_distance_m;
    let mut feasible = 0;
    for run in [&runs.rrt, &runs.rrt_star, &runs.shortened] {
        if let Outcome::Feasible(tour) = &run.outcome {
            feasible += 1;
            let rows =
                solar_uav_plan::tour::sample_tour(&p.model, &p.env, &p.initial, &tour.segments);
            let samples: Vec<_> = rows.iter().map(|(s, _)| *s).collect();
            let report = validate_tour(&setup, &tour.segments, &samples);
            assert!(report.violation.is_none(), "{:?}", report.violation);
            // The spike's own sample, at (0, 0, SPIKE_M) up to the frame's rounding.
            let closest = samples
                .iter()
                .map(|q| {
                    let st = &q.state;
                    (st.x_m.hypot(st.y_m)).hypot(st.z_m - SPIKE_M)
                })
                .fold(f64::INFINITY, f64::min);
            let near = samples
                .iter()
                .map(|q| q.state.x_m.hypot(q.state.y_m))
                .fold(f64::INFINITY, f64::min);
            // The ceiling (d_s − 50 m above the spike) leaves no way over it: the tour goes
            // round, within a kilometre of it.
            assert!(near < 1000.0, "the tour keeps {near:.0} m from the spike");
            assert!(
                closest >= d_s,
                "a tour passes {closest:.1} m from the spike (d_s = {d_s} m)"
            );
        }
    }
    assert!(
        feasible > 0,
        "no method found a tour: {:?}",
        runs.rrt.outcome
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_validator_rejects_a_tour_passing_within_d_s_of_the_spike() {
    let dir = solar_uav_testkit::files::scratch_dir("dem-spike", "reject");
    // Level flight east from the depot 50 m above the spike.
    let (s, file) = spike_scenario(&dir, SPIKE_M + 50.0, 9000.0);
    let world = build_world(&s, &file).unwrap();
    let d_s = s.mission.safety_distance_m;
    // Over the spike the measured distance is about 50 m.
    let d = terrain_distance_m(&world.terrain, 0.0, 0.0, SPIKE_M + 50.0, d_s);
    assert!(d < 60.0, "{d}");
    let p = prepare(&s, &world, &file).unwrap();
    let setup = p.validation_setup(&s, &world);
    let v = s.aircraft.speed_m_s;
    let level = vec![Segment {
        control: Control {
            mu_rad_s: 0.0,
            phi_rad: 0.0,
        },
        duration_s: 8000.0 / v,
    }];
    let report = validate_tour(&setup, &level, &[]);
    let violation = report
        .violation
        .expect("the tour over the spike is rejected");
    assert_eq!(violation.constraint, "(10d)", "{violation}");
    // Where it is rejected: within d_s + a cell of the spike, horizontally.
    let x = -4000.0 + v * violation.t_s;
    assert!(
        x > -(d_s + 250.0) && x < d_s,
        "rejected at x ≈ {x:.0} m: {violation}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
