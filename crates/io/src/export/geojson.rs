//! GeoJSON (RFC 7946): a FeatureCollection of the tour as a LineString of
//! `[lon, lat, alt]` positions (WGS 84, the only CRS RFC 7946 allows, so no
//! `crs` member) and a Point feature per site and for the depot. Every
//! feature's properties say that `altitude_reference` is metres above mean
//! sea level.

use serde_json::{json, Value};

use super::{round_to, TourExport};

/// The `altitude_reference` property of every feature.
pub const ALTITUDE_REFERENCE: &str = "metres above mean sea level";

fn position(lat: f64, lon: f64, alt: f64) -> Value {
    json!([round_to(lon, 8), round_to(lat, 8), round_to(alt, 3)])
}

/// The GeoJSON document.
pub fn geojson_value(tour: &TourExport) -> Value {
    let line: Vec<Value> = tour
        .waypoints
        .iter()
        .map(|p| position(p.lat_deg, p.lon_deg, p.alt_amsl_m))
        .collect();
    let visits: Vec<Value> = tour
        .waypoints
        .iter()
        .enumerate()
        .filter_map(|(i, w)| {
            w.visit
                .as_ref()
                .map(|n| json!({"waypoint": i, "name": n, "t_s": w.t_s}))
        })
        .collect();
    let mut features = vec![json!({
        "type": "Feature",
        "geometry": {"type": "LineString", "coordinates": line},
        "properties": {
            "name": "tour",
            "algorithm": tour.algorithm,
            "altitude_reference": ALTITUDE_REFERENCE,
            "max_deviation_m": super::THINNING_TOLERANCE_M,
            "trajectory_samples": tour.samples,
            "visits": visits,
            "cruise_speed_m_s": tour.cruise_speed_m_s,
        },
    })];
    for m in std::iter::once(&tour.home).chain(&tour.sites) {
        features.push(json!({
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": position(m.lat_deg, m.lon_deg, m.alt_amsl_m)},
            "properties": {"name": m.name, "kind": m.kind, "altitude_reference": ALTITUDE_REFERENCE},
        }));
    }
    json!({"type": "FeatureCollection", "features": features})
}

/// Writes the GeoJSON file (pretty, one trailing newline).
pub fn write_geojson(w: &mut dyn std::io::Write, tour: &TourExport) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(&geojson_value(tour)).map_err(std::io::Error::other)?;
    w.write_all(text.as_bytes())?;
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_lon_lat_alt_and_altitudes_are_labelled() {
        let t = crate::export::tests::sample_tour();
        let v = geojson_value(&t);
        assert_eq!(v["type"], "FeatureCollection");
        let f = v["features"].as_array().unwrap();
        assert_eq!(f.len(), 3);
        assert_eq!(
            f[0]["geometry"]["coordinates"][0],
            json!([-84.25, 36.6, 1200.0])
        );
        for x in f {
            assert_eq!(x["properties"]["altitude_reference"], ALTITUDE_REFERENCE);
        }
        assert_eq!(f[0]["properties"]["visits"].as_array().unwrap().len(), 2);
    }
}
