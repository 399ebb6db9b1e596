//! GeoJSON (RFC 7946): a FeatureCollection of the tour as a LineString of
//! `[lon, lat, alt]` positions (WGS 84, the only CRS RFC 7946 allows, so no
//! `crs` member), a Point feature per site and for the depot (`kind`
//! `"site"`, `"depot"`), one per visit (`kind` `"visit"`, at the waypoint
//! where the tour enters the goal's neighbourhood, with its mission item
//! number) and one for the end loiter (`kind` `"end"`). Every feature's
//! properties say that `altitude_reference` is metres above mean sea level
//! and whether the terrain is synthetic (`synthetic_terrain`, with the
//! `notice` when it is). The tour's properties hold the method, the start
//! and end times, the airspeed and bank limit, the thinning tolerance
//! (`max_deviation_m` and `thinning_tolerance_m`, the stated bound), the
//! end and the visits, and for a tour planned in a wind or under a cloud
//! forecast `weather` ([`crate::weather::Weather::json`]: the wind model
//! and its parameters, the cloud source, and the sentence).

use serde_json::{json, Map, Value};

use super::mission::waypoint_item_number;
use super::{round_to, TourEnd, TourExport};

/// The `altitude_reference` property of every feature.
pub const ALTITUDE_REFERENCE: &str = "metres above mean sea level";

fn position(lat: f64, lon: f64, alt: f64) -> Value {
    json!([round_to(lon, 8), round_to(lat, 8), round_to(alt, 3)])
}

/// The properties every feature has, with `own` added.
fn properties(tour: &TourExport, own: Value) -> Value {
    let mut p = Map::new();
    p.insert("altitude_reference".into(), json!(ALTITUDE_REFERENCE));
    p.insert(
        "synthetic_terrain".into(),
        json!(tour.meta.synthetic_notice.is_some()),
    );
    if let Some(n) = &tour.meta.synthetic_notice {
        p.insert("notice".into(), json!(n));
    }
    if let Value::Object(own) = own {
        p.extend(own);
    }
    Value::Object(p)
}

/// The GeoJSON document.
pub fn geojson_value(tour: &TourExport) -> Value {
    let line: Vec<Value> = tour
        .waypoints
        .iter()
        .map(|p| position(p.lat_deg, p.lon_deg, p.alt_amsl_m))
        .collect();
    let visits: Vec<(usize, &super::Waypoint, &String)> = tour
        .waypoints
        .iter()
        .enumerate()
        .filter_map(|(k, w)| w.visit.as_ref().map(|n| (k, w, n)))
        .collect();
    let visits_json: Vec<Value> = visits
        .iter()
        .map(|(k, w, n)| {
            json!({"waypoint": k, "name": n, "t_s": w.t_s, "mission_item": waypoint_item_number(*k)})
        })
        .collect();
    let m = &tour.meta;
    let last_t = tour.waypoints.last().map(|p| p.t_s).unwrap_or(0.0);
    let mut tour_properties = properties(
        tour,
        json!({
                "name": "tour",
                "algorithm": tour.algorithm,
                "method_label": m.method_label,
                "start_time": m.start_time(),
                "end_time": m.time_after_start(last_t),
                "airspeed_m_s": tour.cruise_speed_m_s,
                "bank_max_deg": m.bank_max_deg,
                "max_deviation_m": tour.tolerance_m,
                "thinning_tolerance_m": tour.tolerance_m,
                "trajectory_samples": tour.samples,
                "visits": visits_json,
                "cruise_speed_m_s": tour.cruise_speed_m_s,
                "end": tour.end.name(),
                "mission_items": tour.mission_item_count(),
        }),
    );
    if let Some(w) = &m.weather {
        tour_properties["weather"] = w.json();
    }
    let mut features = vec![json!({
        "type": "Feature",
        "geometry": {"type": "LineString", "coordinates": line},
        "properties": tour_properties,
    })];
    for mk in std::iter::once(&tour.home).chain(&tour.sites) {
        features.push(json!({
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": position(mk.lat_deg, mk.lon_deg, mk.alt_amsl_m)},
            "properties": properties(tour, json!({"name": mk.name, "kind": mk.kind})),
        }));
    }
    for (i, (k, w, n)) in visits.iter().enumerate() {
        features.push(json!({
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": position(w.lat_deg, w.lon_deg, w.alt_amsl_m)},
            "properties": properties(tour, json!({
                "name": n,
                "kind": "visit",
                "visit": i + 1,
                "mission_item": waypoint_item_number(*k),
                "t_s": w.t_s,
                "time": m.time_after_start(w.t_s),
            })),
        }));
    }
    if tour.end == TourEnd::Loiter {
        let h = &tour.home;
        features.push(json!({
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": position(h.lat_deg, h.lon_deg, tour.final_alt_amsl_m())},
            "properties": properties(tour, json!({
                "name": "end: loiter over the depot",
                "kind": "end",
                "mission_item": tour.mission_item_count(),
                "loiter_radius_m": tour.loiter_radius_m(),
            })),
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
        // The tour, the depot, the site, two visits, the end.
        assert_eq!(f.len(), 6);
        assert_eq!(
            f[0]["geometry"]["coordinates"][0],
            json!([-84.25, 36.6, 1200.0])
        );
        for x in f {
            assert_eq!(x["properties"]["altitude_reference"], ALTITUDE_REFERENCE);
            assert_eq!(x["properties"]["synthetic_terrain"], true);
            assert!(x["properties"]["notice"].is_string());
        }
        assert_eq!(f[0]["properties"]["visits"].as_array().unwrap().len(), 2);
        let p = &f[0]["properties"];
        assert_eq!(p["start_time"], "2021-01-01T13:00:00+11:00");
        assert_eq!(p["airspeed_m_s"], 15.0);
        assert_eq!(p["bank_max_deg"], 5.0);
        assert_eq!(p["algorithm"], "shortened");
        assert_eq!(f[3]["properties"]["kind"], "visit");
        assert_eq!(f[3]["properties"]["name"], "north <ridge> & co");
        assert_eq!(f[5]["properties"]["kind"], "end");
        let mut real = t.clone();
        real.meta.synthetic_notice = None;
        for x in geojson_value(&real)["features"].as_array().unwrap() {
            assert_eq!(x["properties"]["synthetic_terrain"], false);
            assert!(x["properties"].get("notice").is_none());
        }
    }
}
