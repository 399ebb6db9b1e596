#![warn(missing_docs)]
//! Layer 3 of solar-uav: planning.

pub mod bound;
pub mod fastest;
pub mod flight;
pub mod grid_index;
pub mod order;
pub mod planner;
pub mod shorten;
pub mod termination;
pub mod tour;
pub mod trees;
pub mod validate;
