#![warn(missing_docs)]
//! Setting up a solar-uav run from a scenario.
//!
//! * [`terrain`]: the terrain of a scenario, generated or read from DEM files;
//! * [`positions`]: geographic positions into the local frame;
//! * [`world`]: the [`World`] of a scenario (terrain, sites and their
//!   neighbourhoods) with every terrain-dependent check;
//! * [`budget`]: the memory a run will need, refused before allocating;
//! * [`planning`]: the [`Planning`] problem (flight model, the planner's
//!   world, goals in visiting order, tunables, initial state) and the
//!   independent validator's setup;
//! * [`enterable`]: every neighbourhood can be entered at all.

pub mod budget;
pub mod enterable;
pub mod planning;
pub mod positions;
pub mod terrain;
pub mod world;

pub use planning::{prepare, CheckedTour, Planning, Prepared};
pub use world::World;
