//! One module per subcommand: its arguments and the wiring of library calls.

pub mod export;
pub mod launch_window;
pub mod merge;
pub mod plan;
mod plan_report;
pub mod replan;
mod replan_state;
pub mod scenario;
pub mod sun;
pub mod sweep;
pub mod terrain;
pub mod validate;
