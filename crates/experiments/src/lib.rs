#![warn(missing_docs)]
//! Experiments of solar-uav: the sweeps of the paper's section 5.
//!
//! [`sweep`] runs `sweep k` (Figure 12) and `sweep start-time` (Figure 13):
//! cases in parallel (rayon), deterministic CSVs whatever the thread count,
//! a journal so that an interrupted sweep resumes, shards for several
//! machines and their merge.

pub mod error;
pub mod sweep;

pub use error::ExperimentError;
