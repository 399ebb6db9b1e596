#![warn(missing_docs)]
//! The scenario file of solar-uav: one TOML file holding everything a run
//! depends on.
//!
//! [`Scenario`] is the file's content, section by section ([`Place`],
//! [`StartTime`], [`Aircraft`], [`Energy`], [`Clouds`], [`Mission`],
//! [`NeighbourhoodSpec`], [`Terrain`], [`Planner`], [`Site`]). It is parsed
//! with [`Scenario::from_toml_str`], checked with [`Scenario::validate`]
//! (every refusal a [`ScenarioError`] naming the file, the field, the value
//! and what is allowed) and printed back, with a comment on every field, by
//! [`Scenario::to_toml_string`]. [`Scenario::paper`] is the built-in scenario
//! (the paper's Table 2 over a synthetic range). Positions are local
//! coordinates or latitude/longitude ([`Point`], [`GeoPosition`]); turning the
//! latter into the local frame needs the terrain, and is done by
//! `solar-uav-setup`. The limits beyond "finite and positive" are in
//! [`limits`]; every default is declared once, in [`defaults`].
//!
//! ```
//! use solar_uav_scenario::Scenario;
//!
//! let built_in = Scenario::paper();
//! let text = built_in.to_toml_string();
//! let again = Scenario::from_toml_str_validated(&text, "copy.toml").unwrap();
//! assert_eq!(again, built_in);
//!
//! let bad = text.replace("weight_n = 25.0", "weight_n = -1.0");
//! let e = Scenario::from_toml_str_validated(&bad, "bad.toml").unwrap_err();
//! assert_eq!(e.field, "aircraft.weight_n");
//! ```

mod annotate;
mod checks;
pub mod defaults;
mod error;
pub mod limits;
mod paper;
mod repr;
mod scenario;
mod schema;
mod start;

pub use error::{ScenarioError, Shown};
pub use scenario::{
    utc_offset, Aircraft, Altitude, CloudSource, Clouds, Energy, GeoPosition, InitialHeading,
    Mission, NegativeThrust, NeighbourhoodSpec, Peak, Place, Planner, Point, Ridge, Scenario,
    ShapeKind, Site, StartTime, SyntheticTerrain, Terrain, TerrainRegion, TerrainSource,
    VisitingOrder, VoidHandling, Wind, WindLayerSpec, WindModel,
};
pub use start::{apply_date_and_zone, apply_start, parse_date, Start, Zone};
