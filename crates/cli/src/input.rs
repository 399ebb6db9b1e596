//! Reading the scenario a command names (or the built-in one).

use std::path::PathBuf;

use solar_uav_scenario::Scenario;

use crate::Failure;

/// Name used in messages for the built-in scenario.
pub const BUILT_IN: &str = "<built-in>";

/// Loads and validates the scenario at `path`, or the built-in one.
pub(crate) fn load_scenario(path: Option<&PathBuf>) -> Result<(Scenario, String), Failure> {
    match path {
        None => Ok((Scenario::paper(), BUILT_IN.to_string())),
        Some(p) => {
            let name = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| Failure::input(format!("{name}: cannot read the scenario: {e}")))?;
            Ok((Scenario::from_toml_str_validated(&text, &name)?, name))
        }
    }
}
