//! Geographic positions into the local frame: the depot and the sites given
//! as `lat_deg`, `lon_deg` with `alt_amsl_m` (above sea level) or
//! `alt_agl_m` (above the terrain there) get their frame's `x_m`, `y_m`,
//! `z_m` once the terrain is loaded (`solar_uav_world::geodesy`).

use solar_uav_scenario::limits::GEO_AGREEMENT_TOLERANCE_M;
use solar_uav_scenario::{Altitude, GeoPosition, Scenario, ScenarioError};
use solar_uav_world::geodesy::LocalFrame;
use solar_uav_world::height_field::HeightField;

/// The local `(x, y)` [m] of the geographic position `g` of `field`, which
/// must agree with the `given` `x_m`, `y_m` where they are finite.
fn resolve_xy(
    frame: &LocalFrame,
    file: &str,
    field: &str,
    g: &GeoPosition,
    given: (f64, f64),
) -> Result<(f64, f64), ScenarioError> {
    let (px, py) = frame.to_local_xy(g.lat_deg, g.lon_deg);
    for (name, given, value) in [("x_m", given.0, px), ("y_m", given.1, py)] {
        if given.is_finite() && (given - value).abs() > GEO_AGREEMENT_TOLERANCE_M {
            return Err(ScenarioError::value(
                file,
                &format!("{field}.{name}"),
                given,
                format!(
                    "the value that lat_deg = {}, lon_deg = {} give ({value:.3} m), or leave it out",
                    g.lat_deg, g.lon_deg
                ),
            ));
        }
    }
    Ok((px, py))
}

fn ground_at(
    terrain: &HeightField,
    file: &str,
    field: &str,
    x: f64,
    y: f64,
) -> Result<f64, ScenarioError> {
    terrain.height_at_m(x, y).ok_or_else(|| {
        let (x0, x1, y0, y1) = terrain.extent_m();
        ScenarioError::value(
            file,
            field,
            format!("({x:.1}, {y:.1}) m"),
            format!(
                "a position inside the terrain: x from {x0} to {x1} m and y from {y0} to {y1} m"
            ),
        )
    })
}

fn agreeing(file: &str, field: &str, given: Option<f64>, value: f64) -> Result<f64, ScenarioError> {
    match given {
        Some(z) if z.is_finite() && (z - value).abs() > GEO_AGREEMENT_TOLERANCE_M => {
            Err(ScenarioError::value(
                file,
                &format!("{field}.z_m"),
                z,
                format!(
                    "the altitude alt_agl_m gives ({value:.3} m above sea level), or leave it out"
                ),
            ))
        }
        _ => Ok(value),
    }
}

/// Computes `x_m`, `y_m` and `z_m` of every geographic position of `s` in its
/// local frame (altitudes above ground from `terrain`), and checks the depot
/// against the ceiling. Positions given in the frame are left unchanged.
pub fn resolve_positions(
    s: &mut Scenario,
    terrain: &HeightField,
    file: &str,
) -> Result<(), ScenarioError> {
    if !s.has_geographic_positions() {
        return Ok(());
    }
    let frame = s.local_frame(file)?;
    let d = &mut s.mission.depot;
    if let Some(g) = d.geo {
        (d.x_m, d.y_m) = resolve_xy(&frame, file, "mission.depot", &g, (d.x_m, d.y_m))?;
        match g.altitude {
            Some(Altitude::AglM(h)) => {
                let ground = ground_at(terrain, file, "mission.depot", d.x_m, d.y_m)?;
                d.z_m = agreeing(
                    file,
                    "mission.depot",
                    d.z_m.is_finite().then_some(d.z_m),
                    ground + h,
                )?;
            }
            Some(Altitude::AmslM(a)) => d.z_m = a,
            None => {}
        }
        if d.z_m > s.mission.ceiling_m {
            return Err(ScenarioError::value(
                file,
                "mission.depot.z_m",
                d.z_m,
                format!("at most mission.ceiling_m = {}", s.mission.ceiling_m),
            ));
        }
    }
    for (i, site) in s.sites.iter_mut().enumerate() {
        let Some(g) = site.geo else { continue };
        let field = format!("sites[{i}]");
        (site.x_m, site.y_m) = resolve_xy(&frame, file, &field, &g, (site.x_m, site.y_m))?;
        match g.altitude {
            Some(Altitude::AglM(h)) => {
                let ground = ground_at(terrain, file, &field, site.x_m, site.y_m)?;
                site.z_m = Some(agreeing(file, &field, site.z_m, ground + h)?);
            }
            Some(Altitude::AmslM(a)) => site.z_m = Some(a),
            None => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use solar_uav_scenario::Point;

    fn flat() -> HeightField {
        HeightField::from_fn(-5000.0, -5000.0, 100.0, 101, 101, |_, _| 250.0).unwrap()
    }

    #[test]
    fn geographic_depot_and_sites_resolve_in_the_frame() {
        let mut s = Scenario::paper();
        s.mission.depot = Point {
            x_m: f64::NAN,
            y_m: f64::NAN,
            z_m: f64::NAN,
            geo: Some(GeoPosition {
                lat_deg: s.place.latitude_deg,
                lon_deg: s.place.longitude_deg + 0.01,
                altitude: Some(Altitude::AglM(300.0)),
            }),
        };
        s.sites[0].geo = Some(GeoPosition {
            lat_deg: s.place.latitude_deg - 0.01,
            lon_deg: s.place.longitude_deg,
            altitude: None,
        });
        (s.sites[0].x_m, s.sites[0].y_m) = (f64::NAN, f64::NAN);
        s.mission.ceiling_m = 9000.0;
        resolve_positions(&mut s, &flat(), "f.toml").unwrap();
        // 0.01° of longitude at 33.87° S is N cos φ · 0.01° with N = a / sqrt(1 − e² sin² φ):
        // 6378137 / sqrt(0.997921) · 0.830304 · 1.745329e-4 = 925.25 m east (the tangent
        // plane shortens that by N cos φ (Δλ − sin Δλ), under a micrometre).
        assert!(
            (s.mission.depot.x_m - 925.25).abs() < 0.01,
            "{}",
            s.mission.depot.x_m
        );
        assert!(s.mission.depot.y_m.abs() < 0.1);
        assert_eq!(s.mission.depot.z_m, 550.0);
        // 0.01° of latitude is about M · 0.01° with M = a(1 − e²)/(1 − e² sin² φ)^1.5
        // = 6355250 m: 1109.20 m south (to the curvature's change over 1 km, < 0.05 m).
        assert!(
            (s.sites[0].y_m + 1109.20).abs() < 0.05,
            "{}",
            s.sites[0].y_m
        );
        // Resolving again (summary.json round trip) agrees with itself.
        let again = s.clone();
        resolve_positions(&mut s, &flat(), "f.toml").unwrap();
        assert_eq!(s, again);
        // A contradicting x_m is refused.
        s.mission.depot.x_m += 5.0;
        let e = resolve_positions(&mut s, &flat(), "f.toml").unwrap_err();
        assert!(e.to_string().contains("mission.depot.x_m"), "{e}");
    }
}
