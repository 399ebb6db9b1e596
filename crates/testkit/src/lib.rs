#![warn(missing_docs)]
//! Test and fuzz support for solar-uav (not published): small scenarios
//! that plan in seconds and DEM files of a given surface ([`fixtures`]),
//! scratch folders and output files as text ([`files`]), and the entry
//! points of the fuzz targets, also run as regression tests ([`robustness`]).
//!
//! ```
//! use solar_uav_testkit::fixtures::small_plateau;
//!
//! let s = small_plateau();
//! s.validate("<test>").unwrap();
//! assert_eq!(s.sites.len(), 2);
//! ```

pub mod files;
pub mod fixtures;
pub mod robustness;
