//! The mission items of the `.plan` and `.waypoints` exports, in the order
//! an autopilot flies them (numbered from 1: the `.plan`'s `doJumpId`, the
//! `.waypoints` row; the home position, row 0 of `.waypoints` and the
//! `.plan`'s `plannedHomePosition`, is not an item):
//!
//! 1. MAV_CMD_NAV_TAKEOFF (22) at the depot, climbing to the tour's start
//!    altitude, pitch θ_max (the scenario's bound on the flight path angle;
//!    10° when unknown). The planned tour starts in flight at the depot: an
//!    aircraft launched from the ground climbs here (that climb is not part
//!    of the planned, checked tour); one already flying there completes it
//!    at once.
//! 2. MAV_CMD_DO_CHANGE_SPEED (178): speed type 0 (airspeed), the
//!    scenario's airspeed V [m/s], throttle −1 (unchanged).
//! 3. One MAV_CMD_NAV_WAYPOINT (16) per thinned waypoint, hold 0, acceptance
//!    and pass radius 0 (the autopilot's own), yaw unchanged. The first is
//!    the start at the depot. A **site visit** is the waypoint at the first
//!    sample inside the site's neighbourhood: a NAV_WAYPOINT like the others
//!    (a loiter item there would make a fixed wing circle, or turn away
//!    short of the point by its loiter radius, and so leave the planned
//!    path), identified by its item number in the `.plan`'s `solarUav.visits`
//!    and in the KML and GeoJSON visit placemarks, which carry the site's name.
//!    The last waypoint is the return into the depot's neighbourhood.
//! 4. The end ([`TourEnd`]): MAV_CMD_NAV_LOITER_UNLIM (17) over the depot at
//!    the tour's final altitude, radius the turn radius at the bank limit
//!    ([`TourExport::loiter_radius_m`]), or MAV_CMD_NAV_RETURN_TO_LAUNCH (20).
//!
//! Items with a position are in MAV_FRAME_GLOBAL (0, altitude above mean
//! sea level); the speed setting and the return to launch, which have none,
//! in MAV_FRAME_MISSION (2) with zeros for the position.

use super::{TourEnd, TourExport};

/// MAV_CMD_NAV_WAYPOINT.
pub const MAV_CMD_NAV_WAYPOINT: u32 = 16;
/// MAV_CMD_NAV_LOITER_UNLIM.
pub const MAV_CMD_NAV_LOITER_UNLIM: u32 = 17;
/// MAV_CMD_NAV_RETURN_TO_LAUNCH.
pub const MAV_CMD_NAV_RETURN_TO_LAUNCH: u32 = 20;
/// MAV_CMD_NAV_TAKEOFF.
pub const MAV_CMD_NAV_TAKEOFF: u32 = 22;
/// MAV_CMD_DO_CHANGE_SPEED.
pub const MAV_CMD_DO_CHANGE_SPEED: u32 = 178;
/// MAV_FRAME_GLOBAL (altitude above mean sea level).
pub const MAV_FRAME_GLOBAL: u32 = 0;
/// MAV_FRAME_MISSION (an item without a position).
pub const MAV_FRAME_MISSION: u32 = 2;
/// DO_CHANGE_SPEED's speed type "airspeed" (SPEED_TYPE_AIRSPEED).
pub const SPEED_TYPE_AIRSPEED: f64 = 0.0;
/// DO_CHANGE_SPEED's throttle "no change".
pub const THROTTLE_UNCHANGED: f64 = -1.0;
/// The takeoff pitch [deg] when the scenario's θ_max is unknown (its default).
pub const DEFAULT_TAKEOFF_PITCH_DEG: f64 = solar_uav_scenario::defaults::THETA_MAX_DEG;
/// The number of the first waypoint's item (after the takeoff and the speed setting).
pub const FIRST_WAYPOINT_ITEM: usize = 3;

/// What an item is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ItemRole {
    /// The takeoff.
    Takeoff,
    /// The speed setting.
    Speed,
    /// A waypoint of the thinned path.
    Waypoint,
    /// A waypoint where the tour enters a goal's neighbourhood.
    Visit,
    /// The loiter or the return to launch.
    End,
}

/// One mission item.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionItem {
    /// MAV_CMD.
    pub command: u32,
    /// MAV_FRAME.
    pub frame: u32,
    /// Params 1–4; `None` is NaN, "unchanged" (`null` in `.plan`, 0 in `.waypoints`).
    pub params: [Option<f64>; 4],
    /// Latitude [deg], longitude [deg] and altitude above mean sea level [m]
    /// (params 5–7), for items with a position.
    pub position: Option<[f64; 3]>,
    /// What it is for.
    pub role: ItemRole,
    /// The goal(s) entered here, for a visit.
    pub visit: Option<String>,
    /// Time after the start [s], for a waypoint.
    pub t_s: Option<f64>,
}

/// The mission item number (1-based, as `doJumpId` and the `.waypoints` row)
/// of waypoint `k` (0-based) of [`TourExport::waypoints`].
pub fn waypoint_item_number(k: usize) -> usize {
    FIRST_WAYPOINT_ITEM + k
}

/// The mission items of `tour`, in order.
pub fn mission_items(tour: &TourExport) -> Vec<MissionItem> {
    let h = &tour.home;
    let start_alt = tour
        .waypoints
        .first()
        .map(|w| w.alt_amsl_m)
        .unwrap_or(h.alt_amsl_m);
    let mut items = Vec::with_capacity(tour.mission_item_count());
    items.push(MissionItem {
        command: MAV_CMD_NAV_TAKEOFF,
        frame: MAV_FRAME_GLOBAL,
        params: [
            Some(tour.meta.theta_max_deg.unwrap_or(DEFAULT_TAKEOFF_PITCH_DEG)),
            Some(0.0),
            Some(0.0),
            None,
        ],
        position: Some([h.lat_deg, h.lon_deg, start_alt]),
        role: ItemRole::Takeoff,
        visit: None,
        t_s: None,
    });
    items.push(MissionItem {
        command: MAV_CMD_DO_CHANGE_SPEED,
        frame: MAV_FRAME_MISSION,
        params: [
            Some(SPEED_TYPE_AIRSPEED),
            Some(tour.cruise_speed_m_s),
            Some(THROTTLE_UNCHANGED),
            Some(0.0),
        ],
        position: None,
        role: ItemRole::Speed,
        visit: None,
        t_s: None,
    });
    for w in &tour.waypoints {
        items.push(MissionItem {
            command: MAV_CMD_NAV_WAYPOINT,
            frame: MAV_FRAME_GLOBAL,
            params: [Some(0.0), Some(0.0), Some(0.0), None],
            position: Some([w.lat_deg, w.lon_deg, w.alt_amsl_m]),
            role: if w.visit.is_some() {
                ItemRole::Visit
            } else {
                ItemRole::Waypoint
            },
            visit: w.visit.clone(),
            t_s: Some(w.t_s),
        });
    }
    items.push(match tour.end {
        TourEnd::Loiter => MissionItem {
            command: MAV_CMD_NAV_LOITER_UNLIM,
            frame: MAV_FRAME_GLOBAL,
            params: [Some(0.0), Some(0.0), Some(tour.loiter_radius_m()), None],
            position: Some([h.lat_deg, h.lon_deg, tour.final_alt_amsl_m()]),
            role: ItemRole::End,
            visit: None,
            t_s: None,
        },
        TourEnd::Rtl => MissionItem {
            command: MAV_CMD_NAV_RETURN_TO_LAUNCH,
            frame: MAV_FRAME_MISSION,
            params: [Some(0.0); 4],
            position: None,
            role: ItemRole::End,
            visit: None,
            t_s: None,
        },
    });
    items
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::tests::{sample_tour, sample_tour_with};
    use crate::export::ExportOptions;

    #[test]
    fn takeoff_speed_waypoints_and_the_end_in_order() {
        let t = sample_tour();
        let items = mission_items(&t);
        assert_eq!(items.len(), t.mission_item_count());
        assert_eq!(items[0].command, MAV_CMD_NAV_TAKEOFF);
        assert_eq!(items[0].params[0], Some(10.0));
        assert_eq!(items[0].position.unwrap()[2], t.waypoints[0].alt_amsl_m);
        assert_eq!(
            items[1].params,
            [Some(0.0), Some(15.0), Some(-1.0), Some(0.0)]
        );
        assert_eq!(items[1].frame, MAV_FRAME_MISSION);
        assert_eq!(items[1].position, None);
        for (k, w) in t.waypoints.iter().enumerate() {
            let it = &items[waypoint_item_number(k) - 1];
            assert_eq!(it.command, MAV_CMD_NAV_WAYPOINT);
            assert_eq!(it.visit, w.visit);
            assert_eq!(it.role == ItemRole::Visit, w.visit.is_some());
        }
        let end = items.last().unwrap();
        assert_eq!(end.command, MAV_CMD_NAV_LOITER_UNLIM);
        assert_eq!(end.params[2], Some(263.0));
        let p = end.position.unwrap();
        assert_eq!([p[0], p[1]], [t.home.lat_deg, t.home.lon_deg]);
        assert_eq!(p[2], t.waypoints.last().unwrap().alt_amsl_m);
        let rtl = sample_tour_with(&ExportOptions {
            end: TourEnd::Rtl,
            ..ExportOptions::default()
        })
        .unwrap();
        let end = mission_items(&rtl).pop().unwrap();
        assert_eq!(end.command, MAV_CMD_NAV_RETURN_TO_LAUNCH);
        assert_eq!((end.frame, end.position), (MAV_FRAME_MISSION, None));
    }
}
