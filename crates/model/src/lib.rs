#![warn(missing_docs)]
//! Layer 1 of solar-uav: the physics of a solar-powered fixed-wing UAV, as
//! small pure functions, one per equation of the paper
//! ("Path Planning for a Solar-Powered UAV Inspecting Mountain Sites for Safety
//! and Rescue", `../shared/seed/000_5d643313291b1702.txt`).
//!
//! The UAV is a point mass with a [`State`] (position, flight-path angle,
//! heading) flown by a constant [`Control`] (flight-path-angle rate, bank)
//! at a fixed airspeed: [`kinematics::propagate_exact`] integrates eq. (1)
//! in closed form. Its [`Airframe`] gives the motor power of eq. (8), with a
//! [`NegativeThrustPolicy`] for steep descents; the sun's position
//! ([`SunPosition`], tabulated over a mission as a [`SunTrack`]), the
//! attitude and a [`CloudLayer`] give the solar power of eq. (4); eq. (9)
//! turns the net power into battery energy ([`BatteryStep`]). Nothing here
//! knows about terrain (that is `solar-uav-world`) or planning.
//!
//! # Example
//!
//! Two minutes of level flight with the airframe of the paper's Table 2:
//! the position moves 15 m/s east, and the battery pays the motor's 44.7 W
//! and a 10 W static load with no sun.
//!
//! ```
//! use solar_uav_model::battery::{battery_net_power_w, battery_step};
//! use solar_uav_model::kinematics::propagate_exact;
//! use solar_uav_model::power::motor_power_w;
//! use solar_uav_model::{Airframe, Control, NegativeThrustPolicy, State};
//!
//! let airframe = Airframe {
//!     motor_efficiency: 0.65,
//!     wing_area_m2: 0.787,
//!     weight_n: 25.0,
//!     speed_m_s: 15.0,
//!     parasitic_drag_coefficient: 0.011,
//!     aspect_ratio: 3.2,
//!     oswald_efficiency: 0.8,
//!     air_density_kg_m3: 1.29,
//! };
//! let start = State { x_m: 0.0, y_m: 0.0, z_m: 1000.0, theta_rad: 0.0, psi_rad: 0.0 };
//! let level = Control { mu_rad_s: 0.0, phi_rad: 0.0 };
//!
//! let end = propagate_exact(&start, &level, airframe.speed_m_s, 120.0);
//! assert!((end.x_m - 1800.0).abs() < 1e-9 && (end.z_m - 1000.0).abs() < 1e-9);
//!
//! let motor_w = motor_power_w(&airframe, start.theta_rad, NegativeThrustPolicy::default());
//! assert!((motor_w - 44.6945).abs() < 1e-4);
//! let net_w = battery_net_power_w(0.0, motor_w, 10.0);
//! let step = battery_step(500.0, net_w, 120.0, 650.0);
//! assert!((step.energy_wh - (500.0 - 54.6945 * 120.0 / 3600.0)).abs() < 1e-4);
//! ```
//!
//! # Modules
//!
//! | module | equations |
//! |---|---|
//! | [`kinematics`] | (1) point-mass kinematics with flight-path-angle rate and bank |
//! | [`sun`] | sun position (NREL SPA), sunrise and sunset |
//! | [`harvest`] | (4) solar harvest: cloud factor, incidence from body attitude |
//! | [`power`] | (5)–(8) motor power |
//! | [`battery`] | (9) battery energy with the clamp at `E_max` |
//! | [`wind`] | eq. (1) over the ground: the air velocity plus the wind; meteorological directions |
//!
//! Conventions (ENU frame, angle signs, azimuth origin, rotation order) are
//! written once, in `docs/MODEL.md`; every function's doc repeats the units of
//! its arguments. SI units unless a name says otherwise (`_deg`, `_wh`).

pub mod battery;
pub mod harvest;
pub mod kinematics;
pub mod power;
pub mod sun;
pub mod wind;

pub use battery::BatteryStep;
pub use harvest::CloudLayer;
pub use kinematics::{Control, State};
pub use power::{Airframe, NegativeThrustPolicy};
pub use sun::{SunError, SunEvents, SunPosition, SunTrack};

/// Standard gravity g [m/s²] used in the turn rate of eq. (1).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// Seconds per hour [s/h], to convert joules to watt-hours.
pub const SECONDS_PER_HOUR: f64 = 3600.0;
