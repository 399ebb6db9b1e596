//! QGroundControl `.plan` files (JSON): `fileType` "Plan", `version` 1,
//! `groundStation`, a `mission` of version 2 with `plannedHomePosition`
//! `[lat, lon, alt AMSL]` (the depot), `firmwareType` 12 (MAV_AUTOPILOT_PX4),
//! `vehicleType` 1 (MAV_TYPE_FIXED_WING), `cruiseSpeed` [m/s] and `items`:
//! one SimpleItem per mission item of [`mission::mission_items`] (takeoff,
//! speed, waypoints, end), `doJumpId` its number from 1, 7 params (NaN,
//! "unchanged", as `null`). Items with a position are in frame 0
//! (MAV_FRAME_GLOBAL: altitude above mean sea level) with `AltitudeMode` 2
//! (QGroundControl's absolute mode), `Altitude` and `AMSLAltAboveTerrain`
//! `null`; the others are in frame 2 (MAV_FRAME_MISSION) without those
//! keys. An empty `geoFence` `{"circles":[],"polygons":[],"version":2}` and
//! `rallyPoints` `{"points":[],"version":2}`. These are the keys and types
//! QGroundControl's loader (PlanMasterController, MissionController v2,
//! SimpleMissionItem) checks.
//!
//! A mission item cannot hold text, and QGroundControl ignores top-level
//! keys it does not know, so two more hold the rest: `solarUav`, an object
//! with the method, the start time, the airspeed and bank limit, the
//! thinning tolerance, the end and the site visits (`visits`: the name, the
//! mission item and the time of each), and for a tour planned in a wind or
//! under a cloud forecast `weather` ([`crate::weather::Weather::json`]);
//! and, for a tour over the synthetic range, `notice`,
//! [`super::TourMeta::synthetic_notice`].

use serde_json::{json, Value};

use super::mission::{self, mission_items, MissionItem};
use super::{round_to, TourExport};

/// MAV_CMD_NAV_WAYPOINT.
pub const MAV_CMD_NAV_WAYPOINT: u32 = 16;
/// MAV_FRAME_GLOBAL (altitude above mean sea level).
pub const MAV_FRAME_GLOBAL: u32 = 0;
/// MAV_AUTOPILOT_PX4.
pub const MAV_AUTOPILOT_PX4: u32 = 12;
/// MAV_TYPE_FIXED_WING.
pub const MAV_TYPE_FIXED_WING: u32 = 1;
/// QGroundControl's AltitudeMode "absolute" (AMSL).
pub const QGC_ALTITUDE_MODE_ABSOLUTE: u32 = 2;

/// A param: whole numbers as JSON integers (as QGroundControl writes them), NaN as `null`.
fn param(p: Option<f64>) -> Value {
    match p {
        Some(x) if x.is_finite() && x.fract() == 0.0 && x.abs() < 9e15 => json!(x as i64),
        Some(x) if x.is_finite() => json!(x),
        _ => Value::Null,
    }
}

fn item_json(k: usize, it: &MissionItem) -> Value {
    let mut params: Vec<Value> = it.params.iter().map(|p| param(*p)).collect();
    match it.position {
        Some([lat, lon, alt]) => {
            let (lat, lon, alt) = (round_to(lat, 8), round_to(lon, 8), round_to(alt, 3));
            params.extend([json!(lat), json!(lon), json!(alt)]);
            json!({
                "AMSLAltAboveTerrain": null,
                "Altitude": alt,
                "AltitudeMode": QGC_ALTITUDE_MODE_ABSOLUTE,
                "autoContinue": true,
                "command": it.command,
                "doJumpId": k + 1,
                "frame": it.frame,
                "params": params,
                "type": "SimpleItem",
            })
        }
        None => {
            params.extend([json!(0), json!(0), json!(0)]);
            json!({
                "autoContinue": true,
                "command": it.command,
                "doJumpId": k + 1,
                "frame": it.frame,
                "params": params,
                "type": "SimpleItem",
            })
        }
    }
}

/// The `solarUav` object: what the mission items cannot say.
pub fn solar_uav_json(tour: &TourExport) -> Value {
    let visits: Vec<Value> = tour
        .waypoints
        .iter()
        .enumerate()
        .filter_map(|(k, w)| {
            w.visit.as_ref().map(|n| {
                json!({
                    "name": n,
                    "mission_item": mission::waypoint_item_number(k),
                    "t_s": w.t_s,
                })
            })
        })
        .collect();
    let m = &tour.meta;
    let mut s = json!({
        "method": tour.algorithm,
        "method_label": m.method_label,
        "start_time": m.start_time(),
        "airspeed_m_s": tour.cruise_speed_m_s,
        "bank_max_deg": m.bank_max_deg,
        "thinning_tolerance_m": tour.tolerance_m,
        "max_deviation_m": round_to(tour.max_deviation_m, 3),
        "end": tour.end.name(),
        "loiter_radius_m": (tour.end == super::TourEnd::Loiter).then(|| tour.loiter_radius_m()),
        "altitude_reference": super::geojson::ALTITUDE_REFERENCE,
        "synthetic_terrain": m.synthetic_notice.is_some(),
        "visits": visits,
    });
    if let Some(w) = &m.weather {
        s["weather"] = w.json();
    }
    s
}

/// The `.plan` document.
pub fn qgc_plan_json(tour: &TourExport) -> Value {
    let items: Vec<Value> = mission_items(tour)
        .iter()
        .enumerate()
        .map(|(k, it)| item_json(k, it))
        .collect();
    let h = &tour.home;
    let mut doc = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "solar-uav",
        "mission": {
            "version": 2,
            "firmwareType": MAV_AUTOPILOT_PX4,
            "vehicleType": MAV_TYPE_FIXED_WING,
            "cruiseSpeed": tour.cruise_speed_m_s,
            "plannedHomePosition": [round_to(h.lat_deg, 8), round_to(h.lon_deg, 8), round_to(h.alt_amsl_m, 3)],
            "items": items,
        },
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "rallyPoints": {"points": [], "version": 2},
        "solarUav": solar_uav_json(tour),
    });
    if let Some(n) = &tour.meta.synthetic_notice {
        doc["notice"] = json!(n);
    }
    doc
}

/// Writes the `.plan` file (pretty JSON, keys sorted, one trailing newline).
pub fn write_qgc_plan(w: &mut dyn std::io::Write, tour: &TourExport) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(&qgc_plan_json(tour)).map_err(std::io::Error::other)?;
    w.write_all(text.as_bytes())?;
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn has_the_fields_qgroundcontrol_requires() {
        let t = crate::export::tests::sample_tour();
        let v = qgc_plan_json(&t);
        assert_eq!(v["fileType"], "Plan");
        assert_eq!(v["version"], 1);
        assert!(v["groundStation"].is_string());
        let m = &v["mission"];
        assert_eq!(m["version"], 2);
        assert_eq!(m["vehicleType"], 1);
        assert_eq!(m["plannedHomePosition"].as_array().unwrap().len(), 3);
        assert_eq!(m["plannedHomePosition"][2], 1200.0);
        let items = m["items"].as_array().unwrap();
        assert_eq!(items.len(), t.mission_item_count());
        for (k, it) in items.iter().enumerate() {
            assert_eq!(it["type"], "SimpleItem");
            assert_eq!(it["doJumpId"], k + 1);
            let p = it["params"].as_array().unwrap();
            assert_eq!(p.len(), 7);
            if it["frame"] == 0 {
                assert_eq!(p[6], it["Altitude"]);
            } else {
                assert_eq!(it["frame"], 2);
                assert!(it.get("Altitude").is_none());
            }
        }
        let commands: Vec<u64> = items
            .iter()
            .map(|i| i["command"].as_u64().unwrap())
            .collect();
        assert_eq!(commands[..3], [22, 178, 16]);
        assert_eq!(*commands.last().unwrap(), 17);
        assert!(commands[2..commands.len() - 1].iter().all(|&c| c == 16));
        assert_eq!(items[1]["params"], json!([0, 15, -1, 0, 0, 0, 0]));
        assert_eq!(
            v["geoFence"],
            json!({"circles": [], "polygons": [], "version": 2})
        );
        assert_eq!(v["rallyPoints"], json!({"points": [], "version": 2}));
    }

    #[test]
    fn metadata_visits_and_the_notice_at_the_top_level() {
        let t = crate::export::tests::sample_tour();
        let v = qgc_plan_json(&t);
        let s = &v["solarUav"];
        assert_eq!(s["method"], "shortened");
        assert_eq!(s["start_time"], "2021-01-01T13:00:00+11:00");
        assert_eq!(s["airspeed_m_s"], 15.0);
        assert_eq!(s["bank_max_deg"], 5.0);
        assert_eq!(s["end"], "loiter");
        assert_eq!(s["synthetic_terrain"], true);
        let visits = s["visits"].as_array().unwrap();
        assert_eq!(visits.len(), 2);
        assert_eq!(visits[0]["name"], "north <ridge> & co");
        let n = visits[0]["mission_item"].as_u64().unwrap() as usize;
        let item = &v["mission"]["items"][n - 1];
        assert_eq!(item["command"], 16);
        assert_eq!(item["doJumpId"], n);
        assert!(v["notice"]
            .as_str()
            .unwrap()
            .starts_with("NOT A REAL PLACE"));
        let mut real = t.clone();
        real.meta.synthetic_notice = None;
        let v = qgc_plan_json(&real);
        assert!(v.get("notice").is_none());
        assert_eq!(v["solarUav"]["synthetic_terrain"], false);
    }
}
