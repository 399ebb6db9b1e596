#![warn(missing_docs)]
//! Setting up a solar-uav run from a scenario.
//!
//! * [`terrain`]: the terrain of a scenario, generated or read from DEM files;
//! * [`positions`]: geographic positions into the local frame;
//! * [`world`]: the [`World`] of a scenario (terrain, sites and their
//!   neighbourhoods) with every terrain-dependent check;
//! * [`weather`]: the scenario's wind, for the planner and for the check;
//! * [`budget`]: the memory a run will need, refused before allocating;
//! * [`planning`]: the [`Planning`] problem (flight model, the planner's
//!   world, goals in visiting order, tunables, initial state) and the
//!   independent validator's setup;
//! * every neighbourhood can be entered at all ([`check_goals_enterable`],
//!   part of [`prepare`]).
//!
//! [`Prepared`] holds the three together (the scenario with its positions
//! resolved, its world, its planning problem), as every step after setup
//! needs them; [`Prepared::sample_and_check`] is the one place a tour is
//! sampled and checked by the independent validator.
//!
//! ```
//! use solar_uav_plan::planner::Outcome;
//! use solar_uav_plan::termination::Termination;
//! use solar_uav_setup::Prepared;
//!
//! // A small scenario: its world, its planning problem, Algorithms 1–3, the check.
//! let mut scenario = solar_uav_testkit::fixtures::small_plateau();
//! scenario.planner.k = 300;
//! let prepared = Prepared::new(scenario, "small.toml").unwrap();
//! let runs = prepared.planning.problem().run_all(&Termination::never());
//! let Outcome::Feasible(tour) = &runs.shortened.outcome else {
//!     panic!("the small scenario has a tour at K = 300")
//! };
//! assert!(prepared.sample_and_check(&tour.segments).is_valid());
//! ```

pub mod budget;
mod enterable;
pub mod planning;
pub mod positions;
pub mod region;
mod sun_table;
mod synthetic;
pub mod terrain;
mod tunables;
pub mod weather;
pub mod world;

pub use enterable::{check_goals_enterable, enterable_shortfall_m, Goals};
pub use planning::{
    prepare, prepare_from, prepare_sharing_maps, AirStart, CheckedTour, Planning, Prepared,
    SharedMaps,
};
pub use world::World;
