#![warn(missing_docs)]
//! Test and fuzz support for solar-uav (not published): small scenarios
//! that plan in seconds ([`fixtures`]) and the entry points of the fuzz
//! targets, also run as regression tests ([`robustness`]).

pub mod fixtures;
pub mod robustness;
