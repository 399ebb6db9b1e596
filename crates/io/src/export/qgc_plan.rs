//! QGroundControl `.plan` files (JSON): `fileType` "Plan", `version` 1,
//! `groundStation`, a `mission` of version 2 with `plannedHomePosition`
//! `[lat, lon, alt AMSL]`, `firmwareType` 12 (MAV_AUTOPILOT_PX4),
//! `vehicleType` 1 (MAV_TYPE_FIXED_WING), `cruiseSpeed` [m/s] and `items`:
//! one SimpleItem per waypoint, command 16 (MAV_CMD_NAV_WAYPOINT) in frame 0
//! (MAV_FRAME_GLOBAL: altitude above mean sea level), `AltitudeMode` 2
//! (QGroundControl's absolute mode), 7 params `[hold 0, acceptance radius 0,
//! pass radius 0, yaw null (unchanged), lat, lon, alt]`; an empty `geoFence`
//! `{"circles":[],"polygons":[],"version":2}` and `rallyPoints`
//! `{"points":[],"version":2}`. These are the keys and types
//! QGroundControl's loader (PlanMasterController, MissionController v2,
//! SimpleMissionItem) checks.

use serde_json::{json, Value};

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

/// The `.plan` document.
pub fn qgc_plan_json(tour: &TourExport) -> Value {
    let items: Vec<Value> = tour
        .waypoints
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let (lat, lon, alt) = (
                round_to(w.lat_deg, 8),
                round_to(w.lon_deg, 8),
                round_to(w.alt_amsl_m, 3),
            );
            json!({
                "AMSLAltAboveTerrain": null,
                "Altitude": alt,
                "AltitudeMode": QGC_ALTITUDE_MODE_ABSOLUTE,
                "autoContinue": true,
                "command": MAV_CMD_NAV_WAYPOINT,
                "doJumpId": k + 1,
                "frame": MAV_FRAME_GLOBAL,
                "params": [0, 0, 0, null, lat, lon, alt],
                "type": "SimpleItem",
            })
        })
        .collect();
    let h = &tour.home;
    json!({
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
    })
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
        assert_eq!(items.len(), t.waypoints.len());
        for (k, it) in items.iter().enumerate() {
            assert_eq!(it["type"], "SimpleItem");
            assert_eq!(it["command"], 16);
            assert_eq!(it["frame"], 0);
            assert_eq!(it["doJumpId"], k + 1);
            let p = it["params"].as_array().unwrap();
            assert_eq!(p.len(), 7);
            assert_eq!(p[6], it["Altitude"]);
        }
        assert_eq!(
            v["geoFence"],
            json!({"circles": [], "polygons": [], "version": 2})
        );
        assert_eq!(v["rallyPoints"], json!({"points": [], "version": 2}));
    }
}
