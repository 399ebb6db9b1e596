#![warn(missing_docs)]
//! Layer 3 of solar-uav: planning.

pub mod order;
