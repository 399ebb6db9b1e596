//! Weather fields: the wind the UAV flies in and the clouds over it.
//!
//! A [`WindField`] answers one question, the wind vector at a point of the
//! local frame and a time of the mission, and bounds its speed (the planner
//! inflates its clearance proof and its lower bound by that bound). Vectors
//! are east-north-up [m/s] and point where the air goes; directions given
//! by a user are meteorological (blowing **from**, clockwise from true
//! north), converted by `solar_uav_model::wind`. The models:
//!
//! * [`ConstantWind`]: one vector everywhere and always;
//! * [`LayeredWind`]: a profile in altitude, the east and north components
//!   interpolated linearly between layers (not the speed and the angle) and
//!   held beyond the lowest and the highest;
//! * [`Grib2Wind`]: a weather model's forecast read from GRIB2 files
//!   ([`grib2`]), interpolated in space, altitude and time; [`Grib2Clouds`]
//!   the cloud base, top and cover of the same files.

pub mod grib2;
mod layered;

pub use grib2::{
    Grib2CloudField, Grib2Clouds, Grib2Coverage, Grib2Error, Grib2Wind, Grib2WindField, LatLonBox,
};
pub use layered::{ConstantWind, LayeredWind, WindLayer};

/// A wind field over the mission: local frame, time from the mission's start.
pub trait WindField: Send + Sync + std::fmt::Debug {
    /// The wind `[east, north, up]` [m/s] at `(x_m, y_m, z_m)` [m, local
    /// east-north-up] and `t_s` [s after the mission's start].
    fn wind_enu_m_s(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> [f64; 3];
    /// An upper bound on the wind's speed |w| anywhere, at any time [m/s].
    fn max_speed_m_s(&self) -> f64;
    /// True when the field is the same everywhere and always (its effect on a
    /// flight is then the drift `w t`, exactly).
    fn is_uniform(&self) -> bool {
        false
    }
    /// An upper bound on the wind's up component anywhere, at any time [m/s]
    /// (0 for a horizontal field).
    fn max_up_speed_m_s(&self) -> f64 {
        self.max_speed_m_s()
    }
}

/// A cloud field over the mission: where the cloud of eq. (4) is, as a base
/// and a top that vary with the position and the time.
pub trait CloudField: Send + Sync + std::fmt::Debug {
    /// The cloud's `(base, top)` [m above sea level] over `(x_m, y_m)` [m,
    /// local frame] at `t_s` [s after the mission's start], or `None` for a
    /// clear sky there.
    fn cloud_base_and_top_m(&self, x_m: f64, y_m: f64, t_s: f64) -> Option<(f64, f64)>;
}

impl CloudField for Grib2CloudField {
    fn cloud_base_and_top_m(&self, x_m: f64, y_m: f64, t_s: f64) -> Option<(f64, f64)> {
        self.cloud_at(x_m, y_m, t_s)
    }
}
