#![warn(missing_docs)]
//! Layer 2 of solar-uav: the world the UAV flies in.
//!
//! Terrain is a [`HeightField`], a regular grid of node heights whose
//! bilinear interpolant is the surface; it comes from a [`SyntheticRange`],
//! an ESRI ASCII grid ([`esri_ascii`]) or a georeferenced DEM ([`dem`]:
//! GeoTIFF, SRTM `.hgt`, ESRI ASCII with a CRS, resampled into a
//! [`LocalFrame`]). Over it this crate answers the planner's two questions
//! about the world, each in O(1) per query after one build:
//!
//! * [`ClearanceMap`]: the minimum safe altitude of eq. (3), the lowest `z`
//!   at which a point is certainly at least `d_s` from the surface;
//! * [`LowestLitAltitudeMap`]: the terrain shadow, the line-of-sight
//!   indicator `l` of eq. (4), for one sun direction; [`ShadowCache`] keeps
//!   one per time slice of a mission, built on first use.
//!
//! A site's neighbourhood `N_i` of eq. (2) is a [`Neighbourhood`] of a
//! [`NeighbourhoodShape`]. Every fallible constructor returns a
//! [`WorldError`] (or, for DEM files, a [`dem::DemError`]; for GRIB2
//! forecasts, a [`Grib2Error`]) that names the
//! parameter, the value and what is allowed. Frames and conventions (ENU
//! metres, azimuth clockwise from north) are in `docs/MODEL.md`.
//!
//! # Example
//!
//! A 2 km × 2 km field with one 300 m hill, its clearance for a safety
//! distance of 50 m, and its shadow under a low sun in the west:
//!
//! ```
//! use std::sync::Arc;
//! use solar_uav_world::{ClearanceMap, HeightField, LowestLitAltitudeMap};
//!
//! // 41 × 41 nodes 50 m apart, x east and y north from (0, 0).
//! let field = HeightField::from_fn(0.0, 0.0, 50.0, 41, 41, |x, y| {
//!     let r2 = (x - 1000.0).powi(2) + (y - 1000.0).powi(2);
//!     300.0 * (-r2 / 300.0_f64.powi(2)).exp()
//! })?;
//!
//! let clearance = ClearanceMap::build(&field, 50.0)?;
//! assert!(clearance.is_clear(1000.0, 1000.0, 400.0)); // 100 m above the top
//! assert!(!clearance.is_clear(1000.0, 1000.0, 320.0)); // 20 m above it
//!
//! // Sun at azimuth 270° (west), 10° up: the hill shades the ground east of it.
//! let field = Arc::new(field);
//! let shadow = LowestLitAltitudeMap::build(field.clone(), 270f64.to_radians(), 10f64.to_radians())?;
//! let one_metre_up = |x, y| field.height_at_m(x, y).unwrap() + 1.0;
//! assert!(shadow.is_lit(200.0, 1000.0, one_metre_up(200.0, 1000.0))); // west of the hill
//! assert!(!shadow.is_lit(1400.0, 1000.0, one_metre_up(1400.0, 1000.0))); // east of it
//! # Ok::<(), solar_uav_world::WorldError>(())
//! ```
//!
//! # Modules
//!
//! | module | what |
//! |---|---|
//! | [`height_field`] | the terrain grid and its bilinear surface |
//! | [`clearance`] | eq. (3): the clearance map, and brute-force references |
//! | [`shadow`] | eq. (4): lowest-lit-altitude maps, the per-slice cache, a brute-force ray march |
//! | [`neighbourhood`] | eq. (2): site neighbourhoods |
//! | [`synthetic`] | deterministic synthetic mountain ranges |
//! | [`esri_ascii`] | ESRI ASCII grids in the local frame |
//! | [`dem`] | georeferenced DEMs and their resampling into the local frame |
//! | [`no_data`] | where a DEM has no terrain data: the cells the flight space excludes |
//! | [`geodesy`] | WGS 84, the local ENU frame, UTM |
//! | [`weather`] | wind fields: constant, layered in altitude, GRIB2 forecasts (wind and clouds) |

/// Implements `Debug` for a type whose stored values are too many to print,
/// as `Type { name: value, … }` over the summary fields given: `this` names
/// `&self` in the value expressions.
macro_rules! summary_debug {
    ($ty:ident, |$this:ident| { $($name:ident: $value:expr),+ $(,)? }) => {
        impl std::fmt::Debug for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                let $this = self;
                f.debug_struct(stringify!($ty))
                    $(.field(stringify!($name), &$value))+
                    .finish()
            }
        }
    };
}

pub mod clearance;
pub mod dem;
mod error;
pub mod esri_ascii;
pub mod geodesy;
pub mod height_field;
pub mod neighbourhood;
pub mod no_data;
mod rounding;
pub mod shadow;
pub mod synthetic;
mod tile_maxima;
pub mod weather;

pub use clearance::ClearanceMap;
pub use dem::{Crs, DemError, GeoRaster};
pub use error::{WorldError, MAX_GRID_NODES};
pub use geodesy::LocalFrame;
pub use height_field::HeightField;
pub use neighbourhood::{Neighbourhood, NeighbourhoodShape};
pub use shadow::{LitBall, LowestLitAltitudeMap, ShadowCache, SharedShadowMaps, SightBall};
pub use synthetic::{Peak, Ridge, SyntheticRange};
pub use weather::{
    ConstantWind, Grib2CloudField, Grib2Clouds, Grib2Coverage, Grib2Error, Grib2Wind,
    Grib2WindField, LatLonBox, LayeredWind, WindField, WindLayer,
};

/// How many threads the world's builders (the synthetic grid's bands, the
/// clearance map's heights) may use: the size of rayon's pool, which a
/// sweep's `--threads N` sets (else `RAYON_NUM_THREADS`, else every core),
/// so that a run asked to use N threads uses no more. The results do not
/// depend on it.
fn worker_threads() -> usize {
    rayon::current_num_threads().max(1)
}
