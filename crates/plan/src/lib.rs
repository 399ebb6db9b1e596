#![warn(missing_docs)]
//! Planning: the paper's methods over a world, every tour a control
//! sequence whose replay is its proof.
//!
//! A [`planner::MissionProblem`] bundles the dynamics ([`flight::FlightModel`]:
//! the kinematics of (1), the power of (4)–(8) and the battery of (9), flown
//! in sub-steps by [`flight::fly_tree_edge`]), the world as the planner sees it
//! (the [`flight::Environment`] seam: clearance and shadow), the goals in
//! visiting order (each a [`trees::GoalRegion`], the neighbourhoods of (2)),
//! the tunables ([`trees::TreeSettings`]) and the initial state. On it run the
//! [`Method`]s: Algorithm 1 and 2 ([`trees`], chained trees, one per leg) and
//! Algorithm 3 ([`shorten`]); each outcome is a value
//! ([`planner::Outcome`]), never a panic, and a [`termination::Termination`]
//! stops the trees at a deadline. A tour is a list of [`tour::Segment`]s that
//! [`tour::replay_tour`] re-flies with the same integrator; [`validate`]
//! checks it independently (RK4 at 1 s, the sun by SPA, ray-marched shadow,
//! brute-force clearance) before anything is reported. [`order`] chooses the
//! visiting order.
//!
//! ```
//! use solar_uav_plan::Method;
//!
//! // Every method has one name in files, flags and JSON keys, and a label for people.
//! let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
//! assert_eq!(names, ["rrt", "rrt_star", "shortened", "fastest"]);
//! assert_eq!(Method::from_name("rrt_star"), Some(Method::RrtStar));
//! assert_eq!(Method::Shortened.label(), "Algorithm 3 (shortened)");
//! ```

mod algorithm;
pub mod bound;
pub mod each_k;
pub mod energy_floor;
pub mod fastest;
pub mod flight;
pub mod grid_index;
mod method;
pub mod order;
pub mod planner;
pub mod progress;
mod run;
pub mod shorten;
pub mod termination;
pub mod tour;
pub mod trees;
pub mod validate;

pub use method::{Method, MethodSet};
