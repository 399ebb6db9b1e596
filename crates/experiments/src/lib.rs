#![warn(missing_docs)]
//! Experiments of solar-uav: the sweeps of the paper's section 5.
//!
//! [`sweep`] runs `sweep k` (Figure 12) and `sweep start-time` (Figure 13):
//! cases in parallel (rayon), deterministic CSVs whatever the thread count,
//! a journal so that an interrupted sweep resumes, shards for several
//! machines and their merge. A sweep returns what its figure shows
//! ([`sweep::SweepFigure`]); `solar-uav-report` draws it.
//!
//! ```
//! use solar_uav_experiments::sweep::{hhmm, list_text, parse_hhmm, parse_u64_list};
//!
//! // Grids are given as the flags take them, and printed back the same way.
//! assert_eq!(parse_u64_list("1-3"), Some(vec![1, 2, 3]));
//! assert_eq!(list_text(&[1, 2, 3]), "1-3");
//! assert_eq!(parse_hhmm("13:30").map(hhmm), Some("13:30".to_string()));
//! ```

mod error;
pub mod sweep;

pub use error::ExperimentError;
