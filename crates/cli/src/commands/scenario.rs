//! `solar-uav scenario`: the built-in scenario, or a file after validation, as
//! commented TOML; or, with `--schema`, the scenario file's JSON Schema.

use std::path::PathBuf;

use clap::Args;
use solar_uav_scenario::Scenario;
use solar_uav_setup::terrain::absolutize_file_paths;
use solar_uav_setup::world::build_world;
use solar_uav_setup::Prepared;

use crate::input::load_scenario;
use crate::Failure;

/// Arguments of `solar-uav scenario`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  solar-uav scenario > my.toml                          the built-in scenario, every field commented
  solar-uav scenario my.toml                            check my.toml and print it with its defaults
  solar-uav scenario --schema > scenario.schema.json    for an editor that checks TOML (taplo, Even
                                                        Better TOML): `#:schema ./scenario.schema.json`
                                                        atop my.toml

Exit status: 0 printed; 2 on bad input (the line names the file, the field, the value and what
is allowed).")]
pub struct ScenarioArgs {
    /// A scenario file to validate and print (default: the built-in paper scenario).
    pub scenario: Option<PathBuf>,
    /// Print the JSON Schema (draft 2020-12) of the scenario file instead, for editors.
    #[arg(long, conflicts_with = "scenario")]
    pub schema: bool,
}

/// `solar-uav scenario`: prints the scenario as annotated TOML, as the file
/// gave it (geographic positions stay geographic) but for its terrain files,
/// which are printed as absolute paths so that the printed file plans from
/// any folder. A file is first checked as `plan` would: its world built with
/// every position resolved, and every neighbourhood enterable.
pub fn scenario(args: ScenarioArgs) -> Result<(), Failure> {
    if args.schema {
        let schema = serde_json::to_string_pretty(&Scenario::file_schema())
            .expect("a JSON value always serialises");
        crate::stdout::write_stdout(&format!("{schema}\n"));
        return Ok(());
    }
    let (mut s, file) = load_scenario(args.scenario.as_ref())?;
    if args.scenario.is_some() {
        absolutize_file_paths(&mut s, args.scenario.as_deref());
        Prepared::new(s.clone(), &file)?;
    } else {
        build_world(&s, &file)?;
    }
    crate::stdout::write_stdout(&s.to_toml_string());
    Ok(())
}
