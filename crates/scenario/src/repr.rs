//! The TOML and JSON forms of a position: local coordinates (`x_m`, `y_m`,
//! `z_m`) or a geographic position (`lat_deg`, `lon_deg` with `alt_amsl_m`
//! above sea level or `alt_agl_m` above the terrain there). The planner works
//! in a local east-north-up frame, the tangent plane at `place.latitude_deg`,
//! `place.longitude_deg` (docs/MODEL.md, "Real terrain and geographic
//! coordinates"); `solar-uav-setup` turns geographic positions into that
//! frame's coordinates once the terrain is loaded.

use std::borrow::Cow;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::limits::{GEO_AGREEMENT_TOLERANCE_M, MAX_ALTITUDE_M, MAX_COORDINATE_M};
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

/// The JSON Schema of a position: the fields of [`position_repr`] (with
/// `extra`, a site's name, first), and the two forms [`TryFrom`] accepts, as
/// `oneOf`: `local`, the coordinates `local_required` without any geographic
/// field, and `geographic`, `lat_deg` and `lon_deg` with at most one of
/// `alt_amsl_m`, `alt_agl_m` (and, for a [`Point`], an altitude:
/// `alt_amsl_m`, `alt_agl_m` or `z_m`). The ranges are [`Scenario::validate`]'s;
/// `x_m`, `y_m` (and `z_m`) given beside a geographic position are not bounded
/// here: they must agree with it, which only the terrain's frame can tell.
///
/// [`Scenario::validate`]: crate::Scenario::validate
fn position_schema(
    description: &str,
    extra: Option<(&str, Value)>,
    z_doc: &str,
    local_required: &[&str],
    geographic_needs_altitude: bool,
    amsl_bounded: bool,
) -> Schema {
    let coordinate = json!({"minimum": -MAX_COORDINATE_M, "maximum": MAX_COORDINATE_M});
    let altitude = json!({"minimum": -MAX_ALTITUDE_M, "maximum": MAX_ALTITUDE_M});
    let mut amsl = json!({
        "description": "Altitude above mean sea level [m], with lat_deg and lon_deg.",
        "type": "number"
    });
    if amsl_bounded {
        amsl["minimum"] = json!(-MAX_ALTITUDE_M);
        amsl["maximum"] = json!(MAX_ALTITUDE_M);
    }
    let mut properties = serde_json::Map::new();
    let mut required = Vec::new();
    if let Some((name, schema)) = extra {
        properties.insert(name.to_string(), schema);
        required.push(name);
    }
    for (name, schema) in [
        (
            "x_m",
            json!({"description": "East of the local frame's origin [m].", "type": "number"}),
        ),
        (
            "y_m",
            json!({"description": "North of the local frame's origin [m].", "type": "number"}),
        ),
        ("z_m", json!({"description": z_doc, "type": "number"})),
        (
            "lat_deg",
            json!({
                "description": "Latitude (WGS 84) [deg], north positive, −89.9 to 89.9.",
                "type": "number", "minimum": -89.9, "maximum": 89.9
            }),
        ),
        (
            "lon_deg",
            json!({
                "description": "Longitude (WGS 84) [deg], east positive, −180 to 180.",
                "type": "number", "minimum": -180.0, "maximum": 180.0
            }),
        ),
        ("alt_amsl_m", amsl),
        (
            "alt_agl_m",
            json!({
                "description": "Height above the terrain there [m], ≥ 0, with lat_deg and lon_deg.",
                "type": "number", "minimum": 0.0
            }),
        ),
    ] {
        properties.insert(name.to_string(), schema);
    }
    let mut local_bounds = serde_json::Map::new();
    for name in local_required {
        let bound = if *name == "z_m" {
            &altitude
        } else {
            &coordinate
        };
        local_bounds.insert(name.to_string(), bound.clone());
    }
    if !local_required.contains(&"z_m") {
        local_bounds.insert("z_m".to_string(), altitude.clone());
    }
    let mut geographic = json!({
        "title": "geographic",
        "required": ["lat_deg", "lon_deg"],
        "not": {"required": ["alt_amsl_m", "alt_agl_m"]}
    });
    if geographic_needs_altitude {
        geographic["anyOf"] = json!([
            {"required": ["alt_amsl_m"]},
            {"required": ["alt_agl_m"]},
            {"required": ["z_m"]}
        ]);
    }
    let mut schema = json_schema!({
        "description": description,
        "type": "object",
        "properties": properties,
        "additionalProperties": false,
        "oneOf": [
            {
                "title": "local",
                "required": local_required,
                "properties": local_bounds,
                "not": {"anyOf": [
                    {"required": ["lat_deg"]},
                    {"required": ["lon_deg"]},
                    {"required": ["alt_amsl_m"]},
                    {"required": ["alt_agl_m"]}
                ]}
            },
            geographic
        ]
    });
    if !required.is_empty() {
        schema.insert("required".into(), json!(required));
    }
    schema
}

impl JsonSchema for Point {
    fn schema_name() -> Cow<'static, str> {
        "Point".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        position_schema(
            "A point: x_m, y_m, z_m in the local east-north-up frame [m], or lat_deg, lon_deg \
             (WGS 84) with an altitude, alt_amsl_m or alt_agl_m.",
            None,
            "Altitude above sea level [m].",
            &["x_m", "y_m", "z_m"],
            true,
            false,
        )
    }
}

impl JsonSchema for Site {
    fn schema_name() -> Cow<'static, str> {
        "Site".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        position_schema(
            "A site to survey: x_m, y_m in the local east-north-up frame [m], or lat_deg, \
             lon_deg (WGS 84), optionally with alt_amsl_m or alt_agl_m.",
            Some((
                "name",
                json!({
                    "description": "Unique, non-empty name.",
                    "type": "string",
                    "pattern": "\\S"
                }),
            )),
            "Optional altitude [m above sea level]; the terrain height there if omitted.",
            &["x_m", "y_m"],
            false,
            true,
        )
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
