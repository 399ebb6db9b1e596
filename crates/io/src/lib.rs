#![warn(missing_docs)]
//! The files of solar-uav.
//!
//! * [`outputs`]: `controls.csv` (a tour's control sequence, the proof its
//!   replay checks), `trajectory.csv` (the 1 s replay with powers, shadow,
//!   clearance and geographic position) and `summary.json` (the scenario
//!   as planned and each method's figures), written and read back;
//! * [`summary_reader`]: reading a run's `summary.json` and input files back
//!   within stated size limits;
//! * [`tlog`]: the vehicle's last position, attitude, battery and clock
//!   in a MAVLink telemetry log (`.tlog`), for a re-plan from the air;
//! * [`export`]: a tour for a ground station (QGroundControl `.plan`, `QGC
//!   WPL 110`, KML, GeoJSON);
//! * [`weather`]: the weather a run was planned in, in the scenario's words
//!   (for the report and the exports);
//! * [`write_atomically`]: every file written to a temporary name and
//!   renamed, so that nothing is ever half-written ([`WriteError`] names the path).
//!
//! ```
//! use solar_uav_io::outputs::{read_controls_csv, write_controls_csv};
//! use solar_uav_model::kinematics::Control;
//! use solar_uav_plan::tour::Segment;
//!
//! let tour = vec![Segment {
//!     control: Control { mu_rad_s: 0.0, phi_rad: 0.05 },
//!     duration_s: 120.0,
//! }];
//! let mut csv = Vec::new();
//! write_controls_csv(&mut csv, &tour).unwrap();
//! let text = String::from_utf8(csv).unwrap();
//! assert_eq!(read_controls_csv(&text, "controls.csv").unwrap(), tour);
//! ```

mod atomic;
pub mod export;
pub mod outputs;
pub mod summary_reader;
pub mod table3;
pub mod tlog;
pub mod weather;

pub use atomic::{write_atomically, WriteError};
