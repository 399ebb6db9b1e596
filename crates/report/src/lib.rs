#![warn(missing_docs)]
//! Layer 5 of solar-uav: experiments and reports, on the public APIs of the
//! layers below.
//!
//! * [`sweep`]: `solar-uav sweep k` and `sweep start-time` (the paper's
//!   Figures 12 and 13): cases in parallel (rayon), deterministic CSVs, a
//!   journal so that an interrupted sweep resumes;
//! * [`plots`]: the figures as PNG and SVG with the bundled font ([`font`]);
//! * [`mission_report`] and [`html`]: the plots of a plan and `report.html`.

pub mod error;
pub mod font;
pub mod html;
pub mod mission_report;
pub mod plots;
pub mod sweep;

pub use error::ReportError;
