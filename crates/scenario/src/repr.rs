//! The TOML and JSON forms of a position: local coordinates (`x_m`, `y_m`,
//! `z_m`) or a geographic position (`lat_deg`, `lon_deg` with `alt_amsl_m`
//! above sea level or `alt_agl_m` above the terrain there). The planner works
//! in a local east-north-up frame, the tangent plane at `place.latitude_deg`,
//! `place.longitude_deg` (docs/MODEL.md, "Real terrain and geographic
//! coordinates"); `solar-uav-setup` turns geographic positions into that
//! frame's coordinates once the terrain is loaded.

use serde::{Deserialize, Serialize};

use crate::limits::GEO_AGREEMENT_TOLERANCE_M;
use crate::scenario::{Altitude, GeoPosition, Point, Site};

/// A representation struct: the fields before the position (`$field: $ty`),
/// then the optional local coordinates and geographic position every
/// position shares, each left out of the output when absent.
macro_rules! position_repr {
    ($(#[$doc:meta])* $name:ident { $($field:ident: $ty:ty,)* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($field: $ty,)*
            #[serde(default, skip_serializing_if = "Option::is_none")]
            x_m: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            y_m: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            z_m: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            lat_deg: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            lon_deg: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            alt_amsl_m: Option<f64>,
            #[serde(default, skip_serializing_if = "Option::is_none")]
            alt_agl_m: Option<f64>,
        }
    };
}

position_repr! {
    /// The TOML/JSON form of a [`Point`]: local coordinates or a geographic position.
    PointRepr {}
}

position_repr! {
    /// The TOML/JSON form of a [`Site`].
    SiteRepr { name: String, }
}

/// The geographic part of a representation, checked for consistency.
fn geo_of(
    lat: Option<f64>,
    lon: Option<f64>,
    amsl: Option<f64>,
    agl: Option<f64>,
    z_m: Option<f64>,
) -> Result<Option<GeoPosition>, String> {
    let altitude = match (amsl, agl) {
        (Some(_), Some(_)) => {
            return Err("both alt_amsl_m and alt_agl_m are given; allowed: one of them".into())
        }
        (Some(a), None) => Some(Altitude::AmslM(a)),
        (None, Some(g)) => Some(Altitude::AglM(g)),
        (None, None) => None,
    };
    match (lat, lon) {
        (Some(lat_deg), Some(lon_deg)) => {
            if let (Some(Altitude::AmslM(a)), Some(z)) = (altitude, z_m) {
                if (a - z).abs() > GEO_AGREEMENT_TOLERANCE_M {
                    return Err(format!(
                        "z_m = {z} and alt_amsl_m = {a} disagree; allowed: one of them, or equal values"
                    ));
                }
            }
            Ok(Some(GeoPosition {
                lat_deg,
                lon_deg,
                altitude,
            }))
        }
        (None, None) if altitude.is_some() => Err(
            "alt_amsl_m / alt_agl_m need lat_deg and lon_deg; allowed: z_m with x_m, y_m".into(),
        ),
        (None, None) => Ok(None),
        _ => Err("lat_deg and lon_deg must be given together".into()),
    }
}

impl TryFrom<PointRepr> for Point {
    type Error = String;
    fn try_from(r: PointRepr) -> Result<Point, String> {
        let geo = geo_of(r.lat_deg, r.lon_deg, r.alt_amsl_m, r.alt_agl_m, r.z_m)?;
        match geo {
            None => {
                let missing = |k: &str| {
                    format!("missing field `{k}` (or give lat_deg, lon_deg and alt_amsl_m or alt_agl_m)")
                };
                Ok(Point {
                    x_m: r.x_m.ok_or_else(|| missing("x_m"))?,
                    y_m: r.y_m.ok_or_else(|| missing("y_m"))?,
                    z_m: r.z_m.ok_or_else(|| missing("z_m"))?,
                    geo: None,
                })
            }
            Some(g) => {
                if g.altitude.is_none() && r.z_m.is_none() {
                    return Err(
                        "a geographic point needs an altitude: alt_amsl_m or alt_agl_m".into(),
                    );
                }
                let z = match g.altitude {
                    Some(Altitude::AmslM(a)) => a,
                    _ => r.z_m.unwrap_or(f64::NAN),
                };
                Ok(Point {
                    x_m: r.x_m.unwrap_or(f64::NAN),
                    y_m: r.y_m.unwrap_or(f64::NAN),
                    z_m: z,
                    geo: Some(g),
                })
            }
        }
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn alt_fields(g: &Option<GeoPosition>) -> (Option<f64>, Option<f64>) {
    match g.and_then(|g| g.altitude) {
        Some(Altitude::AmslM(a)) => (Some(a), None),
        Some(Altitude::AglM(h)) => (None, Some(h)),
        None => (None, None),
    }
}

impl From<Point> for PointRepr {
    fn from(p: Point) -> PointRepr {
        let (amsl, agl) = alt_fields(&p.geo);
        PointRepr {
            x_m: finite(p.x_m),
            y_m: finite(p.y_m),
            // Not repeated when it is the alt_amsl_m given.
            z_m: finite(p.z_m).filter(|z| amsl != Some(*z)),
            lat_deg: p.geo.map(|g| g.lat_deg),
            lon_deg: p.geo.map(|g| g.lon_deg),
            alt_amsl_m: amsl,
            alt_agl_m: agl,
        }
    }
}

impl TryFrom<SiteRepr> for Site {
    type Error = String;
    fn try_from(r: SiteRepr) -> Result<Site, String> {
        let geo = geo_of(r.lat_deg, r.lon_deg, r.alt_amsl_m, r.alt_agl_m, r.z_m)?;
        let z_m = match geo.and_then(|g| g.altitude) {
            Some(Altitude::AmslM(a)) => Some(a),
            _ => r.z_m,
        };
        match geo {
            None => {
                let missing = |k: &str| {
                    format!(
                        "site {:?}: missing field `{k}` (or give lat_deg and lon_deg)",
                        r.name
                    )
                };
                Ok(Site {
                    x_m: r.x_m.ok_or_else(|| missing("x_m"))?,
                    y_m: r.y_m.ok_or_else(|| missing("y_m"))?,
                    name: r.name,
                    z_m,
                    geo: None,
                })
            }
            Some(_) => Ok(Site {
                name: r.name,
                x_m: r.x_m.unwrap_or(f64::NAN),
                y_m: r.y_m.unwrap_or(f64::NAN),
                z_m,
                geo,
            }),
        }
    }
}

impl From<Site> for SiteRepr {
    fn from(s: Site) -> SiteRepr {
        let (amsl, agl) = alt_fields(&s.geo);
        SiteRepr {
            name: s.name,
            x_m: finite(s.x_m),
            y_m: finite(s.y_m),
            z_m: s.z_m.filter(|z| amsl != Some(*z)),
            lat_deg: s.geo.map(|g| g.lat_deg),
            lon_deg: s.geo.map(|g| g.lon_deg),
            alt_amsl_m: amsl,
            alt_agl_m: agl,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn representations_round_trip_and_refuse_mixtures() {
        let text = "lat_deg = 36.6\nlon_deg = -84.2\nalt_agl_m = 400.0\n";
        let p: Point = toml::from_str(text).unwrap();
        assert!(p.x_m.is_nan() && p.z_m.is_nan());
        assert_eq!(toml::to_string(&p).unwrap(), text);
        let p: Point =
            toml::from_str("lat_deg = 36.6\nlon_deg = -84.2\nalt_amsl_m = 900.0\n").unwrap();
        assert_eq!(p.z_m, 900.0);
        for bad in [
            "lat_deg = 36.6\nalt_amsl_m = 1.0\n",
            "lat_deg = 1.0\nlon_deg = 1.0\nalt_amsl_m = 1.0\nalt_agl_m = 1.0\n",
            "lat_deg = 1.0\nlon_deg = 1.0\n",
            "x_m = 1.0\ny_m = 1.0\n",
            "x_m = 1.0\ny_m = 1.0\nz_m = 1.0\nalt_agl_m = 3.0\n",
        ] {
            assert!(toml::from_str::<Point>(bad).is_err(), "{bad}");
        }
        let site: Site = toml::from_str("name = \"a\"\nlat_deg = 36.6\nlon_deg = -84.2\n").unwrap();
        assert!(site.x_m.is_nan() && site.z_m.is_none());
    }
}
