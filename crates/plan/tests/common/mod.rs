//! Helpers shared by the plan crate's tests (`invariants.rs`,
//! `section4_functions.rs`): the built-in aircraft's flight model over a
//! fixed sun. (The testkit crate depends on this one, so these tests cannot
//! use it.)
#![allow(dead_code)] // each test file uses its own subset

use solar_uav_model::harvest::peak_solar_power_w;
use solar_uav_model::power::{Airframe, NegativeThrustPolicy};
use solar_uav_model::sun::SunTrack;
use solar_uav_plan::flight::{FlightModel, UavPhysics};

/// The airframe of the paper's Table 2.
pub fn table2_airframe() -> Airframe {
    Airframe {
        motor_efficiency: 0.65,
        wing_area_m2: 0.787,
        weight_n: 25.0,
        speed_m_s: 15.0,
        parasitic_drag_coefficient: 0.011,
        aspect_ratio: 3.2,
        oswald_efficiency: 0.8,
        air_density_kg_m3: 1.29,
    }
}

/// The built-in aircraft (Table 2, U with n_μ = n_φ = 2, 1 s sub-steps,
/// no clouds, no ceiling) in Sydney's sun from `start` (RFC 3339) for
/// `sun_hours` hours.
pub fn flight_model(start: &str, sun_hours: f64) -> FlightModel {
    let start = chrono::DateTime::parse_from_rfc3339(start).unwrap();
    FlightModel {
        physics: UavPhysics {
            airframe: table2_airframe(),
            negative_thrust: NegativeThrustPolicy::FloorAtZero,
            static_power_w: 3.9,
            peak_solar_power_w: peak_solar_power_w(0.17, 0.525, 1367.0),
            clouds: None,
            e_max_wh: 20.0,
            theta_max_rad: 10f64.to_radians(),
            mu_max_rad_s: 1f64.to_radians() / 60.0,
        },
        controls: FlightModel::control_set(1f64.to_radians() / 60.0, 5f64.to_radians(), 2, 2),
        sun: SunTrack::compute(-33.87, 151.21, &start, sun_hours * 3600.0, 60.0).unwrap(),
        max_substep_s: 1.0,
        ceiling_m: f64::INFINITY,
        wind: None,
        cloud_field: None,
    }
}
