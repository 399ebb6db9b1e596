//! Extreme but valid scenarios: each plans or fails cleanly — no panic, no
//! hang, a refusal names the field, and every tour returned passes the
//! independent check. Small terrain and K keep each case to seconds.

use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::validate::validate_tour;
use solar_uav_scenario::*;
use solar_uav_setup::prepare;
use solar_uav_setup::world::build_world;

/// A 12 km × 12 km plateau at 6000 m with one peak, the depot in the middle
/// at 7000 m, clouds off, K = 200, a 4 h horizon; `sites` at 6700 m.
fn base(sites: &[(f64, f64)]) -> Scenario {
    let mut s = solar_uav_testkit::fixtures::plateau(80.0, 5, sites);
    s.planner.k = 200;
    s
}

/// What a case came to.
#[derive(Debug)]
enum Answer {
    /// Refused before planning, with this message.
    Refused(String),
    /// Planned: which of Algorithms 1, 2, 3 found a (validated) tour.
    Planned([bool; 3]),
}

/// Validates, builds, plans, and checks every returned tour independently.
fn plan_or_fail(s: &Scenario) -> Answer {
    let file = "extreme.toml";
    if let Err(e) = s.validate(file) {
        return Answer::Refused(e.to_string());
    }
    let world = match build_world(s, file) {
        Ok(w) => w,
        Err(e) => return Answer::Refused(e.to_string()),
    };
    let p = match prepare(s, &world, file) {
        Ok(p) => p,
        Err(e) => return Answer::Refused(e.to_string()),
    };
    let runs = p.problem().run_all(&Termination::never());
    let setup = p.validation_setup(s, &world);
    let mut found = [false; 3];
    for (i, run) in [&runs.rrt, &runs.rrt_star, &runs.shortened]
        .iter()
        .enumerate()
    {
        if let Outcome::Feasible(t) = &run.outcome {
            let rows = solar_uav_plan::tour::sample_tour(&p.model, &p.env, &p.initial, &t.segments);
            let samples: Vec<_> = rows.iter().map(|(s, _)| *s).collect();
            let report = validate_tour(&setup, &t.segments, &samples);
            assert!(
                report.violation.is_none(),
                "algorithm {}: {:?}",
                i + 1,
                report.violation
            );
            found[i] = true;
        }
    }
    eprintln!("{file}: found tours {found:?}");
    Answer::Planned(found)
}

/// Asserts that `s` is not refused: it plans, every returned tour valid.
fn assert_plans(s: &Scenario) {
    let a = plan_or_fail(s);
    assert!(matches!(a, Answer::Planned(_)), "{a:?}");
}

fn at(s: &mut Scenario, lat: f64, lon: f64, offset_h: f64, local: &str) {
    s.place.latitude_deg = lat;
    s.place.longitude_deg = lon;
    s.place.utc_offset_h = offset_h;
    s.time.start_local = local.to_string();
}

const TWO: [(f64, f64); 2] = [(3500.0, 4500.0), (8500.0, 7500.0)];

/// The base scenario with the [`TWO`] sites, starting at `local` time, at
/// `place` (latitude, longitude, UTC offset) or, without one, at the built-in
/// place (Sydney).
fn two_sites_at(place: Option<(f64, f64, f64)>, local: &str) -> Scenario {
    let mut s = base(&TWO);
    match place {
        Some((lat, lon, offset_h)) => at(&mut s, lat, lon, offset_h, local),
        None => s.time.start_local = local.to_string(),
    }
    s
}

#[test]
fn polar_day_plans_or_fails_cleanly() {
    // Longyearbyen (78.2° N) at the June solstice: the sun never sets.
    assert_plans(&two_sites_at(
        Some((78.22, 15.65, 2.0)),
        "2021-06-21T12:00:00",
    ));
}

#[test]
fn polar_night_plans_or_fails_cleanly() {
    // The same place at the December solstice: no sun at all; the battery alone.
    assert_plans(&two_sites_at(
        Some((78.22, 15.65, 1.0)),
        "2021-12-21T12:00:00",
    ));
}

#[test]
fn a_start_near_sunset_plans_or_fails_cleanly() {
    // Sydney, 1 January 2021: sunset at 20:09:25 local.
    assert_plans(&two_sites_at(None, "2021-01-01T20:00:00"));
}

#[test]
fn a_mission_crossing_local_midnight_plans_or_fails_cleanly() {
    // Midnight sun: 23:30 local at 78.2° N in June; the horizon crosses the date line of the
    // local day, and the sun stays up across it.
    assert_plans(&two_sites_at(
        Some((78.22, 15.65, 2.0)),
        "2021-06-21T23:30:00",
    ));
    // And at night in Sydney: 23:30 on New Year's Eve, into 2021.
    assert_plans(&two_sites_at(None, "2020-12-31T23:30:00"));
}

#[test]
fn a_site_on_a_peak_above_the_clouds_plans_or_fails_cleanly() {
    // Clouds from 6300 m to 7000 m; the peak's summit (7200 m) stands above them, and the
    // site is on it (its altitude taken from the terrain).
    let mut s = base(&[(3000.0, 9000.0)]);
    s.clouds.enabled = true;
    s.clouds.z_low_m = 6300.0;
    s.clouds.z_up_m = 7000.0;
    s.sites[0].z_m = None;
    s.mission.depot.z_m = 7300.0;
    let world = build_world(&s, "peak.toml").unwrap();
    let summit = world.sites[0].position_m[2];
    assert!(summit > s.clouds.z_up_m, "the summit is at {summit} m");
    assert_plans(&s);
}

#[test]
fn a_site_in_a_deep_valley_in_permanent_shadow_plans_or_fails_cleanly() {
    // 60° S in June: the sun stays below 7° and in the north. A 2000 m ridge just north of a
    // valley keeps the valley floor in its shadow all day.
    let mut s = base(&[(6000.0, 3000.0)]);
    at(&mut s, -60.0, 0.0, 0.0, "2021-06-21T10:00:00");
    s.planner.horizon_h = 3.0;
    let t = s.terrain.synthetic.as_mut().unwrap();
    t.peaks.clear();
    t.ridges = vec![Ridge {
        x0_m: 0.0,
        y0_m: 4500.0,
        x1_m: 12_000.0,
        y1_m: 4500.0,
        height_m: 2000.0,
        half_width_m: 500.0,
    }];
    s.sites[0].z_m = None;
    s.mission.depot = Point::xyz(6000.0, 1500.0, 6600.0);
    // The site really is in permanent shadow (the planner's own shadow maps).
    let world = build_world(&s, "valley.toml").unwrap();
    let p = prepare(&s, &world, "valley.toml").unwrap();
    let [x, y, z] = world.sites[0].position_m;
    for k in 0..=(3 * 60) {
        let t = k as f64 * 60.0;
        assert!(!p.env.shadow.is_lit(x, y, z + 1.0, t), "lit at t = {t} s");
    }
    drop(p);
    match plan_or_fail(&s) {
        Answer::Planned(_) => {}
        Answer::Refused(m) => assert!(m.contains("sites[0]"), "{m}"),
    }
}

#[test]
fn zero_sites_are_refused_naming_the_field() {
    let s = base(&[]);
    match plan_or_fail(&s) {
        Answer::Refused(m) => assert!(
            m.contains("sites = []") && m.contains("at least one"),
            "{m}"
        ),
        a => panic!("{a:?}"),
    }
}

#[test]
fn one_site_plans() {
    let s = base(&[(8500.0, 7500.0)]);
    let a = plan_or_fail(&s);
    assert!(
        matches!(a, Answer::Planned(f) if f.iter().any(|&x| x)),
        "{a:?}"
    );
}

#[test]
fn a_hundred_sites_with_a_small_k_plan_or_fail_cleanly() {
    // 10 × 10 sites 900 m apart; K = 20 per tree, 101 legs.
    let sites: Vec<(f64, f64)> = (0..100)
        .map(|i| {
            (
                1500.0 + 900.0 * (i % 10) as f64,
                1500.0 + 900.0 * (i / 10) as f64,
            )
        })
        .collect();
    let mut s = base(&sites);
    s.planner.k = 20;
    for site in &mut s.sites {
        site.z_m = None; // on the terrain
    }
    assert_plans(&s);
}
