//! `solar-uav scenario`: the built-in scenario, or a file after validation, as commented TOML.

use std::path::PathBuf;

use clap::Args;

use crate::input::load_scenario;
use crate::Failure;

/// Arguments of `solar-uav scenario`.
#[derive(Args, Debug)]
pub struct ScenarioArgs {
    /// A scenario file to validate and print (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
}

/// `solar-uav scenario`: prints the scenario as annotated TOML.
pub fn scenario(args: ScenarioArgs) -> Result<(), Failure> {
    let (s, file) = load_scenario(args.scenario.as_ref())?;
    let world = solar_uav_setup::world::build_world(&s, &file)?;
    if args.scenario.is_some() {
        // Also what needs the planner's world: every neighbourhood can be entered.
        solar_uav_setup::prepare(&s, &world, &file)?;
    }
    crate::stdout::write_stdout(&s.to_toml_string());
    Ok(())
}
