#![warn(missing_docs)]
//! The reports of solar-uav: drawing only, on the results of the layers below.
//!
//! * [`plots`]: the figures as PNG and SVG with the bundled DejaVu Sans,
//!   every one a [`plots::Figure`] drawn the same way on any backend: the
//!   mission map, altitude profile and power/energy of a plan (the paper's
//!   Figures 10 and 11) and the sweeps' Figures 12 and 13
//!   ([`plots::sweep_figure`]);
//! * [`mission_report`]: the plots of a plan and `report.html`
//!   ([`report_html`]), one self-contained page that works offline;
//! * [`MissionData`]: what the mission figures show, apart from how.
//!
//! ```
//! use solar_uav_report::encode::base64;
//!
//! // Images and the font are embedded in the page and the SVGs as base64.
//! assert_eq!(base64(b"solar"), "c29sYXI=");
//! ```

pub mod encode;
mod error;
mod font;
mod html;
pub mod launch_window_figure;
mod mission_data;
pub mod mission_report;
pub mod plots;

pub use error::ReportError;
pub use html::{report_html, ReportPage, TourVerdict, PLOTLY_VERSION};
pub use mission_data::{MissionData, Trace};
