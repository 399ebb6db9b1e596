#![warn(missing_docs)]
//! Layer 4 of solar-uav: mission I/O.
//!
//! The scenario file ([`scenario`]), the built-in paper scenario
//! ([`Scenario::paper`]), and building the world of a scenario ([`world`]):
//! terrain, clearance, sites and their neighbourhoods, with every
//! terrain-dependent check. Errors name the file, the field and the value
//! ([`error::ScenarioError`]).

mod annotate;
pub mod atomic;
pub mod budget;
pub mod error;
pub mod export;
pub mod fixtures;
pub mod geography;
pub mod limits;
pub mod outputs;
mod paper;
pub mod planning;
pub mod robustness;
pub mod scenario;
pub mod summary_reader;
pub mod world;

pub use error::ScenarioError;
pub use scenario::Scenario;
