//! Real digital elevation models (DEMs) and their resampling onto the
//! planner's local metric grid.
//!
//! A reader turns a file into a [`GeoRaster`]: a regular grid of height
//! samples (metres above mean sea level) in the file's own coordinate
//! reference system ([`Crs`]: WGS 84 latitude/longitude or UTM), with voids
//! marked (never read as heights). [`GeoRaster::fill_voids`] fills them by a
//! documented rule or refuses them. The terrain surface a raster stands for
//! is its own bilinear interpolation of its samples ([`GeoRaster::sample`]);
//! [`resample_to_local`] builds the planner's [`HeightField`] on the local
//! tangent-plane frame ([`crate::geodesy::LocalFrame`]) so that the grid's
//! bilinear surface lies on or above the raster's everywhere: each node takes
//! the raster surface's highest point over the grid cells adjacent to it.
//!
//! Readers: [`geotiff`] (GeoTIFF, with the `tiff` crate), [`srtm_hgt`] (SRTM
//! `.hgt` tiles, several side by side with [`mosaic`]), [`esri`] (ESRI ASCII
//! grids in a stated CRS). Each checks the sizes its header claims against
//! the file's size and against [`MAX_DEM_SAMPLES`] before allocating.

pub mod esri;
pub mod geotiff;
pub mod srtm_hgt;

use crate::geodesy::{LocalFrame, UtmZone};
use crate::height_field::HeightField;

/// Largest number of samples a DEM (or a mosaic of tiles) may have: 2²⁶ =
/// 67 108 864, 256 MiB as 32-bit floats (four 1″ SRTM tiles of 3601² fit).
/// Checked before any allocation.
pub const MAX_DEM_SAMPLES: u64 = 1 << 26;

/// Largest local grid [nodes] a DEM is resampled onto (the planner's budget).
pub const MAX_LOCAL_NODES: u64 = 40_000_000;

/// What can go wrong reading or resampling a DEM. Every message names the
/// file and, where there is one, the position in it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The header claims more samples than the budget.
    #[error("{file}: the header claims {ncols} × {nrows} samples, more than the {budget} a DEM may have (refused before reading)")]
    TooLarge {
        /// The file.
        file: String,
        /// Columns claimed.
        ncols: u64,
        /// Rows claimed.
        nrows: u64,
        /// [`MAX_DEM_SAMPLES`].
        budget: u64,
    },
    /// The file is shorter than its header says.
    #[error("{file}: truncated: {what} needs at least {expected} bytes, the file has {actual}")]
    Truncated {
        /// The file.
        file: String,
        /// What needed the bytes.
        what: String,
        /// Bytes needed.
        expected: u64,
        /// Bytes present.
        actual: u64,
    },
    /// A sample type the reader does not take.
    #[error("{file}: sample type {found} is not supported; allowed: {allowed}")]
    SampleType {
        /// The file.
        file: String,
        /// What the file has.
        found: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// No (usable) georeferencing.
    #[error("{file}: no georeferencing: {message}")]
    NoGeoreference {
        /// The file.
        file: String,
        /// What is missing.
        message: String,
    },
    /// Every sample is a void.
    #[error(
        "{file}: every one of its {samples} samples is a void (nodata): there is no terrain to use"
    )]
    AllVoid {
        /// The file.
        file: String,
        /// Number of samples.
        samples: u64,
    },
    /// An interior void (nodata surrounded by data) where voids are refused.
    #[error("{file}: {count} void sample(s) inside the data (nodata surrounded by heights), the first at column {col}, row {row} (0-based, row 0 first in the file) = ({x}, {y}) in {crs}; terrain.voids = \"refuse\" refuses them (nodata reaching the DEM's edge is not refused: it is outside the data, where nothing is flown); allowed: a DEM without interior voids, or terrain.voids = \"fill\" (fills each hole from its rim)")]
    VoidRefused {
        /// The file.
        file: String,
        /// Number of interior voids.
        count: u64,
        /// Column of the first.
        col: usize,
        /// Row of the first.
        row: usize,
        /// Its x (longitude or easting).
        x: f64,
        /// Its y (latitude or northing).
        y: f64,
        /// The raster's CRS.
        crs: String,
    },
    /// Anything else malformed, at a position.
    #[error("{file}: {position}: {message}")]
    Format {
        /// The file.
        file: String,
        /// Where in the file (tag, byte offset, line, file name).
        position: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A local grid node outside the DEM.
    #[error("{file}: the local grid node ({x_m:.1}, {y_m:.1}) m (latitude {lat_deg:.6}°, longitude {lon_deg:.6}°) lies outside the DEM; allowed: terrain bounds inside the DEM's coverage")]
    OutsideDem {
        /// The DEM.
        file: String,
        /// x of the node [m].
        x_m: f64,
        /// y of the node [m].
        y_m: f64,
        /// Its latitude.
        lat_deg: f64,
        /// Its longitude.
        lon_deg: f64,
    },
    /// The local grid asked for is unusable.
    #[error("{file}: local grid: {message}")]
    LocalGrid {
        /// The DEM.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// The coordinate reference system of a raster.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crs {
    /// WGS 84 longitude (x) and latitude (y) in degrees (EPSG:4326).
    Wgs84Geographic,
    /// WGS 84 / UTM easting (x) and northing (y) in metres (EPSG:326zz, 327zz).
    Utm(UtmZone),
}

impl Crs {
    /// The CRS of an EPSG code: 4326 or a WGS 84 / UTM zone.
    pub fn from_epsg(code: u32) -> Option<Crs> {
        if code == 4326 {
            Some(Crs::Wgs84Geographic)
        } else {
            UtmZone::from_epsg(code).map(Crs::Utm)
        }
    }

    /// Parses `"EPSG:4326"` or `"EPSG:32616"` (case-insensitive prefix).
    pub fn parse(text: &str) -> Option<Crs> {
        let t = text.trim();
        let code = t
            .get(..5)
            .filter(|p| p.eq_ignore_ascii_case("epsg:"))
            .and_then(|_| t[5..].parse::<u32>().ok())?;
        Crs::from_epsg(code)
    }

    /// Its EPSG code.
    pub fn epsg(&self) -> u32 {
        match self {
            Crs::Wgs84Geographic => 4326,
            Crs::Utm(z) => z.epsg(),
        }
    }

    /// `(x, y)` in this CRS of a latitude and longitude [deg].
    pub fn from_geographic(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        match self {
            Crs::Wgs84Geographic => (lon_deg, lat_deg),
            Crs::Utm(z) => z.forward(lat_deg, lon_deg),
        }
    }

    /// Latitude and longitude [deg] of `(x, y)` in this CRS.
    pub fn to_geographic(&self, x: f64, y: f64) -> (f64, f64) {
        match self {
            Crs::Wgs84Geographic => (y, x),
            Crs::Utm(z) => z.inverse(x, y),
        }
    }
}

impl std::fmt::Display for Crs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "EPSG:{}", self.epsg())
    }
}

/// Checks a raster's claimed dimensions against [`MAX_DEM_SAMPLES`] before
/// anything is allocated.
pub fn check_budget(file: &str, ncols: u64, nrows: u64) -> Result<usize, DemError> {
    if ncols < 2 || nrows < 2 {
        return Err(DemError::Format {
            file: file.to_string(),
            position: "header".into(),
            message: format!("{ncols} × {nrows} samples; allowed: at least 2 × 2"),
        });
    }
    match ncols.checked_mul(nrows) {
        Some(n) if n <= MAX_DEM_SAMPLES => Ok(n as usize),
        _ => Err(DemError::TooLarge {
            file: file.to_string(),
            ncols,
            nrows,
            budget: MAX_DEM_SAMPLES,
        }),
    }
}

/// A georeferenced grid of height samples. Sample `(col, row)` (row 0 is the
/// first row of the file) sits at `(x0 + col·dx, y0 + row·dy)` in [`Crs`]
/// coordinates: the georeferencing is of sample points (pixel centres). Voids
/// are NaN until [`Self::fill_voids`].
#[derive(Debug, Clone, PartialEq)]
pub struct GeoRaster {
    /// The file it came from (for messages).
    pub source: String,
    /// Coordinate reference system.
    pub crs: Crs,
    /// x of sample (0, 0).
    pub x0: f64,
    /// y of sample (0, 0).
    pub y0: f64,
    /// x step per column (> 0).
    pub dx: f64,
    /// y step per row (usually < 0: the first row is the northernmost).
    pub dy: f64,
    /// Columns.
    pub ncols: usize,
    /// Rows.
    pub nrows: usize,
    /// Heights [m above sea level], row-major, NaN for voids.
    pub values: Vec<f32>,
}

/// What to do with interior voids (nodata samples surrounded by data, see
/// [`GeoRaster::outside_data`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VoidPolicy {
    /// Fill every interior void by the neighbour rule of [`GeoRaster::fill_voids`].
    Fill,
    /// Refuse a DEM with any interior void.
    Refuse,
}

impl GeoRaster {
    /// Number of voids.
    pub fn void_count(&self) -> u64 {
        self.values.iter().filter(|v| v.is_nan()).count() as u64
    }

    /// Which samples lie outside the DEM's data: the voids connected to the
    /// raster's edge through voids (8-neighbour steps), as the nodata corners
    /// of a reprojected file or the sea beyond a coast's data. The other
    /// voids are interior holes, surrounded by data. Row-major, `true` outside.
    pub fn outside_data(&self) -> Vec<bool> {
        let (nc, nr) = (self.ncols, self.nrows);
        let mut outside = vec![false; self.values.len()];
        let mut stack = Vec::new();
        for r in 0..nr {
            for c in 0..nc {
                let i = r * nc + c;
                if (r == 0 || c == 0 || r == nr - 1 || c == nc - 1) && self.values[i].is_nan() {
                    outside[i] = true;
                    stack.push(i);
                }
            }
        }
        while let Some(i) = stack.pop() {
            let (c, r) = ((i % nc) as i64, (i / nc) as i64);
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (cc, rr) = (c + dc, r + dr);
                    if cc < 0 || rr < 0 || cc >= nc as i64 || rr >= nr as i64 {
                        continue;
                    }
                    let k = rr as usize * nc + cc as usize;
                    if !outside[k] && self.values[k].is_nan() {
                        outside[k] = true;
                        stack.push(k);
                    }
                }
            }
        }
        outside
    }

    /// Fills or refuses the interior voids (see [`Self::outside_data`]) and
    /// returns how many were filled; voids outside the data stay voids (NaN:
    /// no terrain data, outside the flight space).
    ///
    /// The fill rule: in passes, every interior void with at least one
    /// non-void sample among its 8 neighbours takes the mean of those
    /// neighbours (as they were at the start of the pass), until no interior
    /// void is left. So a void is interpolated from the nearest surrounding
    /// heights, a hole is closed from its rim inward, and the result does not
    /// depend on the order of the samples. A DEM whose samples are all voids
    /// is refused whatever the policy.
    pub fn fill_voids(&mut self, policy: VoidPolicy) -> Result<u64, DemError> {
        let count = self.void_count();
        if count == 0 {
            return Ok(0);
        }
        if count == self.values.len() as u64 {
            return Err(DemError::AllVoid {
                file: self.source.clone(),
                samples: count,
            });
        }
        let outside = self.outside_data();
        let voids: Vec<usize> = (0..self.values.len())
            .filter(|&i| self.values[i].is_nan() && !outside[i])
            .collect();
        if voids.is_empty() {
            return Ok(0);
        }
        if policy == VoidPolicy::Refuse {
            let i = voids[0];
            let (col, row) = (i % self.ncols, i / self.ncols);
            return Err(DemError::VoidRefused {
                file: self.source.clone(),
                count: voids.len() as u64,
                col,
                row,
                x: self.x0 + col as f64 * self.dx,
                y: self.y0 + row as f64 * self.dy,
                crs: self.crs.to_string(),
            });
        }
        let filled = voids.len() as u64;
        fill_by_neighbour_means(&mut self.values, self.ncols, self.nrows, voids);
        Ok(filled)
    }

    /// Bilinear interpolation at `(x, y)` in the raster's CRS; `None` outside
    /// the sample extent or where a corner is a void.
    pub fn sample(&self, x: f64, y: f64) -> Option<f64> {
        let gx = (x - self.x0) / self.dx;
        let gy = (y - self.y0) / self.dy;
        let (maxc, maxr) = ((self.ncols - 1) as f64, (self.nrows - 1) as f64);
        // A hair of slack for points on the boundary up to rounding.
        const EPS: f64 = 1e-9;
        if !(gx >= -EPS && gy >= -EPS && gx <= maxc + EPS && gy <= maxr + EPS) {
            return None;
        }
        let gx = gx.clamp(0.0, maxc);
        let gy = gy.clamp(0.0, maxr);
        let c = (gx as usize).min(self.ncols - 2);
        let r = (gy as usize).min(self.nrows - 2);
        let (tx, ty) = (gx - c as f64, gy - r as f64);
        let i = r * self.ncols + c;
        let v = |k: usize| self.values[k] as f64;
        let (a, b, cc, d) = (v(i), v(i + 1), v(i + self.ncols), v(i + self.ncols + 1));
        let h = crate::height_field::bilinear(a, b, cc, d, tx, ty);
        h.is_finite().then_some(h)
    }

    /// Bilinear height at a latitude and longitude [deg].
    pub fn sample_geographic(&self, lat_deg: f64, lon_deg: f64) -> Option<f64> {
        let (x, y) = self.crs.from_geographic(lat_deg, lon_deg);
        self.sample(x, y)
    }

    /// The CRS coordinates of the outline of the sample extent: `n` points
    /// along each of the four edges (first row, last row, first column, last
    /// column).
    fn edges(&self, n: usize) -> [Vec<(f64, f64)>; 4] {
        let xa = self.x0;
        let xb = self.x0 + (self.ncols - 1) as f64 * self.dx;
        let ya = self.y0;
        let yb = self.y0 + (self.nrows - 1) as f64 * self.dy;
        let lerp = |a: f64, b: f64, k: usize| a + (b - a) * k as f64 / (n - 1) as f64;
        [
            (0..n).map(|k| (lerp(xa, xb, k), ya)).collect(),
            (0..n).map(|k| (lerp(xa, xb, k), yb)).collect(),
            (0..n).map(|k| (xa, lerp(ya, yb, k))).collect(),
            (0..n).map(|k| (xb, lerp(ya, yb, k))).collect(),
        ]
    }

    /// Native spacing [m]: the smaller of the east–west and north–south
    /// sample spacings at the raster's centre.
    pub fn native_spacing_m(&self) -> f64 {
        let lat = self.y0 + 0.5 * (self.nrows - 1) as f64 * self.dy;
        let lon = self.x0 + 0.5 * (self.ncols - 1) as f64 * self.dx;
        match self.crs {
            Crs::Utm(_) => self.dx.abs().min(self.dy.abs()),
            Crs::Wgs84Geographic => self.native_spacing_at_m(lat, lon),
        }
    }

    /// Native spacing [m] at a latitude and longitude [deg]: the smaller of
    /// the east–west and north–south sample spacings there (a UTM raster's
    /// steps, wherever).
    pub fn native_spacing_at_m(&self, lat: f64, lon: f64) -> f64 {
        match self.crs {
            Crs::Utm(_) => self.dx.abs().min(self.dy.abs()),
            Crs::Wgs84Geographic => {
                let f = LocalFrame::new(lat.clamp(-89.0, 89.0), lon).expect("a valid latitude");
                let (ex, _) = f.to_local_xy(lat, lon + self.dx.abs());
                let (_, ny) = f.to_local_xy(lat + self.dy.abs(), lon);
                ex.abs().min(ny.abs())
            }
        }
    }
}

/// Joins rasters that lie side by side on one grid (SRTM tiles): same CRS
/// and steps, origins on the same lattice. Shared edges (adjacent SRTM tiles
/// repeat their border row or column) must agree to 0.5 m where both have a
/// height; the union must be a full rectangle (a missing tile is refused, not
/// filled).
pub fn mosaic(mut rasters: Vec<GeoRaster>) -> Result<GeoRaster, DemError> {
    if rasters.len() == 1 {
        return Ok(rasters.pop().expect("one raster"));
    }
    let Some(first) = rasters.first() else {
        return Err(DemError::Format {
            file: "(no tiles)".into(),
            position: "terrain.paths".into(),
            message: "no DEM tile given".into(),
        });
    };
    let (crs, dx, dy) = (first.crs, first.dx, first.dy);
    let names = rasters
        .iter()
        .map(|r| r.source.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    let fail = |message: String| DemError::Format {
        file: names.clone(),
        position: "tiles".into(),
        message,
    };
    // Grid offsets of each raster's sample (0, 0) relative to the first.
    let mut offsets = Vec::with_capacity(rasters.len());
    for r in &rasters {
        if r.crs != crs
            || (r.dx - dx).abs() > 1e-9 * dx.abs()
            || (r.dy - dy).abs() > 1e-9 * dy.abs()
        {
            return Err(fail(format!(
                "{} has CRS {} and steps ({}, {}), {} has {} and ({dx}, {dy}); allowed: tiles of one grid",
                r.source, r.crs, r.dx, r.dy, first.source, crs
            )));
        }
        let oc = (r.x0 - first.x0) / dx;
        let or = (r.y0 - first.y0) / dy;
        if (oc - oc.round()).abs() > 1e-3 || (or - or.round()).abs() > 1e-3 {
            return Err(fail(format!(
                "{} is not aligned with {}'s sample lattice",
                r.source, first.source
            )));
        }
        offsets.push((oc.round() as i64, or.round() as i64));
    }
    let c0 = offsets.iter().map(|o| o.0).min().unwrap_or(0);
    let r0 = offsets.iter().map(|o| o.1).min().unwrap_or(0);
    let c1 = rasters
        .iter()
        .zip(&offsets)
        .map(|(r, o)| o.0 + r.ncols as i64)
        .max()
        .unwrap_or(0);
    let r1 = rasters
        .iter()
        .zip(&offsets)
        .map(|(r, o)| o.1 + r.nrows as i64)
        .max()
        .unwrap_or(0);
    let (nc, nr) = ((c1 - c0) as u64, (r1 - r0) as u64);
    let n = check_budget(&names, nc, nr)?;
    let (nc, nr) = (nc as usize, nr as usize);
    let mut values = vec![f32::NAN; n];
    let mut covered = vec![false; n];
    for (r, &(oc, or)) in rasters.iter().zip(&offsets) {
        let (bc, br) = ((oc - c0) as usize, (or - r0) as usize);
        for row in 0..r.nrows {
            for col in 0..r.ncols {
                let k = (br + row) * nc + bc + col;
                let v = r.values[row * r.ncols + col];
                if covered[k] {
                    let old = values[k];
                    if !old.is_nan() && !v.is_nan() && (old - v).abs() > 0.5 {
                        return Err(fail(format!(
                            "{} and an earlier tile disagree on a shared sample: {old} m against {v} m",
                            r.source
                        )));
                    }
                    if old.is_nan() {
                        values[k] = v;
                    }
                } else {
                    covered[k] = true;
                    values[k] = v;
                }
            }
        }
    }
    if let Some(k) = covered.iter().position(|c| !c) {
        return Err(fail(format!(
            "the tiles do not cover a full rectangle: sample ({}, {}) of the union has no tile; allowed: tiles forming a rectangle",
            k % nc,
            k / nc
        )));
    }
    Ok(GeoRaster {
        source: names,
        crs,
        x0: first.x0 + c0 as f64 * dx,
        y0: first.y0 + r0 as f64 * dy,
        dx,
        dy,
        ncols: nc,
        nrows: nr,
        values,
    })
}

/// The local grid a DEM is resampled onto. Any field left `None` takes its
/// default: the cell size the DEM's native spacing (rounded to a whole metre,
/// at least 1 m), and the bounds the largest rectangle of the local frame
/// whose nodes all fall inside the DEM.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LocalGridSpec {
    /// Node spacing [m].
    pub cell_size_m: Option<f64>,
    /// West edge [m].
    pub x_min_m: Option<f64>,
    /// East edge [m].
    pub x_max_m: Option<f64>,
    /// South edge [m].
    pub y_min_m: Option<f64>,
    /// North edge [m].
    pub y_max_m: Option<f64>,
}

/// The largest local-frame rectangle inside the DEM's sample extent
/// `(x_min, x_max, y_min, y_max)` [m], from its outline mapped into the frame.
pub fn local_bounds_inside(raster: &GeoRaster, frame: &LocalFrame) -> (f64, f64, f64, f64) {
    let edges = raster.edges(64);
    let to_local = |pts: &Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        pts.iter()
            .map(|&(x, y)| {
                let (lat, lon) = raster.crs.to_geographic(x, y);
                frame.to_local_xy(lat, lon)
            })
            .collect()
    };
    let [first_row, last_row, first_col, last_col] = edges.map(|e| to_local(&e));
    let mean_y = |v: &Vec<(f64, f64)>| v.iter().map(|p| p.1).sum::<f64>() / v.len() as f64;
    let mean_x = |v: &Vec<(f64, f64)>| v.iter().map(|p| p.0).sum::<f64>() / v.len() as f64;
    let (south, north) = if mean_y(&first_row) < mean_y(&last_row) {
        (first_row, last_row)
    } else {
        (last_row, first_row)
    };
    let (west, east) = if mean_x(&first_col) < mean_x(&last_col) {
        (first_col, last_col)
    } else {
        (last_col, first_col)
    };
    let x_min = west.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let x_max = east.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let y_min = south.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let y_max = north.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    (x_min, x_max, y_min, y_max)
}

/// Largest error [m] of a node position that [`geographic_row`] interpolates
/// instead of converting: 1 cm, far below any DEM's own geolocation and
/// below the raster rectangles' slack ([`NODE_RECTANGLE_SLACK`]: 2 % of a
/// cell, at least 2 cm at the 1 m cells the grid allows).
pub const GEOGRAPHIC_ROW_TOLERANCE_M: f64 = 0.01;

/// Most nodes between two exact conversions in [`geographic_row`]: past it
/// the conversions saved no longer matter.
pub const GEOGRAPHIC_ROW_MAX_STRIDE: usize = 64;

/// Smallest radius of curvature of the WGS 84 ellipsoid, a (1 − e²) [m] (the
/// meridian's at the equator): the sphere radius of
/// [`row_position_second_derivative_bound_per_m`]'s bound.
const MIN_RADIUS_OF_CURVATURE_M: f64 = 6_335_439.327;

/// Factor on the sphere's bound for the ellipsoid: its radii of curvature lie
/// within (1 − e²)^(−3/2) = 1.0101 of each other, so its curvature terms
/// differ from the sphere's by about 1–3 %; 1.25 leaves room (and the tests
/// compare the bound with the exact conversion at 0°, 33.5° S, 36.6° N and 69° N).
const ELLIPSOID_FACTOR: f64 = 1.25;

/// Bound [1/m] on the second derivative, along a grid row (`y` fixed), of
/// the map from the local plane to the ellipsoid, measured as ground
/// displacement: `|d²P/dx²|` in metres per metre², where `P(x)` is the
/// ellipsoid point `(lat(x), lon(x))` and a change of latitude or longitude
/// counts as the ground distance it spans (R·Δφ north, R cos φ·Δλ east).
/// Linear interpolation of `P` between two exact points `S` metres apart is
/// then off by at most `S² K / 8` metres (the chord error of a curve of
/// second derivative ≤ K).
///
/// Arguments: `x_abs_max_m` the largest |x| [m] on the row segment,
/// `y_m` the row, `sin_lat0_abs` |sin φ₀| of the frame's origin, and
/// `cos_lat_min` the smallest cos φ [1] on the segment. `None` where the
/// bound does not hold (the segment reaches the ellipsoid's horizon or the
/// poles: cos φ or w below 0.01).
///
/// Derivation, on a sphere of radius R (the ellipsoid's smallest radius of
/// curvature, times [`ELLIPSOID_FACTOR`] at the end): with u = x/R, v = y/R,
/// w = √(1 − u² − v²), the plane point (x, y) is the sphere point
/// u·E + v·N + w·U of the origin's east, north and up axes. Its latitude has
/// sin φ = v cos φ₀ + w sin φ₀ and its longitude λ − λ₀ = atan2(u, b) with
/// b = −v sin φ₀ + w cos φ₀ (u² + b² = cos² φ). Along the row,
/// w′ = −u/(R w) and w″ = −(1 − v²)/(R² w³), so
///
/// * R |φ″| = R |s″/cos φ + s′² sin φ / cos³ φ| ≤
///   [ |sin φ₀| (1 − v²) / (w³ cos φ) + u² sin² φ₀ / (w² cos³ φ) ] / R
///   (s = sin φ, s′ = w′ sin φ₀, s″ = w″ sin φ₀, |sin φ| ≤ 1);
/// * R cos φ |λ″| with λ″ = −u b″/ρ² − 2 (b/R − u b′)(u/R + b b′)/ρ⁴, ρ = cos φ,
///   |b| ≤ ρ, |b′| ≤ |u|/(R w), |b″| ≤ (1 − v²)/(R² w³):
///   ≤ [ |u| / (w³ ρ) + 2 |u| (ρ + u²/w)(1 + 1/w) / ρ³ ] / R;
///
/// and |P″| ≤ R|φ″| + R cos φ|λ″|. At 69° N, 100 km east and north of the
/// origin, this gives 6.5e-7 /m (`row_bound_by_hand`): 1 cm over 11 cells of
/// 30 m, where the interpolation is off by up to 6.3 mm (measured against
/// the exact conversion in `geographic_row_is_within_a_centimetre_of_the_exact_conversion`).
pub fn row_position_second_derivative_bound_per_m(
    x_abs_max_m: f64,
    y_m: f64,
    sin_lat0_abs: f64,
    cos_lat_min: f64,
) -> Option<f64> {
    let r = MIN_RADIUS_OF_CURVATURE_M;
    let (u, v) = (x_abs_max_m.abs() / r, y_m / r);
    let w2 = 1.0 - u * u - v * v;
    let rho = cos_lat_min;
    if !(w2 >= 1e-4 && rho >= 0.01 && u.is_finite()) {
        return None;
    }
    let w = w2.sqrt();
    let s0 = sin_lat0_abs.min(1.0);
    let lat = s0 * (1.0 - v * v) / (w2 * w * rho) + u * u * s0 * s0 / (w2 * rho.powi(3));
    let lon = u / (w2 * w * rho) + 2.0 * u * (rho + u * u / w) * (1.0 + 1.0 / w) / rho.powi(3);
    Some(ELLIPSOID_FACTOR * (lat + lon) / r)
}

/// Nodes between two exact conversions [1] on a row of cells `c_m` [m]
/// whose position map has second derivative at most `k_per_m` [1/m]: the
/// most `s` (up to [`GEOGRAPHIC_ROW_MAX_STRIDE`]) with
/// `(s c)² k / 8 ≤ tolerance_m`, and 1 (every node exact) where no bound
/// is known.
pub fn row_stride(c_m: f64, k_per_m: Option<f64>, tolerance_m: f64) -> usize {
    match k_per_m {
        Some(k) if k > 0.0 && c_m > 0.0 => {
            let span = (8.0 * tolerance_m / k).sqrt();
            ((span / c_m).floor() as usize).clamp(1, GEOGRAPHIC_ROW_MAX_STRIDE)
        }
        Some(_) => GEOGRAPHIC_ROW_MAX_STRIDE,
        None => 1,
    }
}

/// The geographic positions `(lat, lon)` [deg] of the `n` nodes
/// `(x0 + i c, y)` [m] of one local grid row, into `out`; returns the stride
/// used. Every `stride`-th node and the last are converted exactly
/// ([`LocalFrame::to_geographic`]), the nodes between linearly interpolated,
/// with the stride the largest whose interpolation error is proven below
/// [`GEOGRAPHIC_ROW_TOLERANCE_M`] ([`row_stride`] from
/// [`row_position_second_derivative_bound_per_m`] over the row, with the
/// row's least cos φ from its exact latitudes at both ends and at x = 0 —
/// the frame is symmetric about its meridian and latitude along a row is
/// monotone in |x|, so its extremes are there). So a grid of 30 m cells
/// converts one node in 11 (69° N) to 64 (the equator), and one of 2.4 km
/// every node (tested). `None` where a node
/// has no geographic position (off the ellipsoid); a segment with such an
/// end is converted node by node.
pub fn geographic_row(
    frame: &LocalFrame,
    x0_m: f64,
    c_m: f64,
    n: usize,
    y_m: f64,
    out: &mut Vec<Option<(f64, f64)>>,
) -> usize {
    out.clear();
    out.resize(n, None);
    if n == 0 {
        return 1;
    }
    let exact = |i: usize| frame.to_geographic(x0_m + i as f64 * c_m, y_m);
    let x_last = x0_m + (n - 1) as f64 * c_m;
    let mut lats = vec![exact(0), exact(n - 1)];
    if x0_m < 0.0 && x_last > 0.0 {
        lats.push(frame.to_geographic(0.0, y_m));
    }
    let k = if lats.iter().all(Option::is_some) {
        let lat_max = lats
            .iter()
            .flatten()
            .map(|g| g.0.abs())
            .fold(0.0f64, f64::max);
        row_position_second_derivative_bound_per_m(
            x0_m.abs().max(x_last.abs()),
            y_m,
            frame.origin_lat_deg().to_radians().sin().abs(),
            lat_max.to_radians().cos(),
        )
    } else {
        None
    };
    let stride = row_stride(c_m, k, GEOGRAPHIC_ROW_TOLERANCE_M);
    let mut a = 0usize;
    let mut ga = lats[0];
    out[0] = ga;
    while a + 1 < n {
        let b = (a + stride).min(n - 1);
        let gb = if b == n - 1 { lats[1] } else { exact(b) };
        out[b] = gb;
        if let (Some((lat_a, lon_a)), Some((lat_b, lon_b))) = (ga, gb) {
            for (k, slot) in out.iter_mut().enumerate().take(b).skip(a + 1) {
                let f = (k - a) as f64 / (b - a) as f64;
                *slot = Some((lat_a + (lat_b - lat_a) * f, lon_a + (lon_b - lon_a) * f));
            }
        } else {
            for (k, slot) in out.iter_mut().enumerate().take(b).skip(a + 1) {
                *slot = exact(k);
            }
        }
        a = b;
        ga = gb;
    }
    stride
}

/// Relative slack [1] by which [`node_bound_rectangle`] widens the raster
/// rectangle spanned by a node's neighbours, on each side, as a fraction of
/// its extent along that axis: at least 1 % of a cell (0.3 m at 30 m cells).
/// It covers the curvature of the local grid lines in the raster's
/// coordinates (tested: the sides of cells of 30 m to 2.4 km, exactly
/// converted, stay inside the widened rectangle up to 100 km from the
/// frame's origin at 33.5° S, 47° N and 69° N, in geographic and UTM
/// rasters) and the error of [`geographic_row`]'s interpolated positions
/// (proven below [`GEOGRAPHIC_ROW_TOLERANCE_M`]).
pub const NODE_RECTANGLE_SLACK: f64 = 0.01;

/// The raster's bilinear surface at fractional index coordinates
/// `(gx, gy)` (column, row; sample `(col, row)` at `(col, row)`), which must
/// lie in `[0, ncols − 1] × [0, nrows − 1]`. `None` where a corner of the
/// cell is a void.
fn sample_index(raster: &GeoRaster, gx: f64, gy: f64) -> Option<f64> {
    let c = (gx.max(0.0) as usize).min(raster.ncols - 2);
    let r = (gy.max(0.0) as usize).min(raster.nrows - 2);
    let (tx, ty) = (
        (gx - c as f64).clamp(0.0, 1.0),
        (gy - r as f64).clamp(0.0, 1.0),
    );
    let i = r * raster.ncols + c;
    let v = |k: usize| raster.values[k] as f64;
    let (a, b, cc, d) = (v(i), v(i + 1), v(i + raster.ncols), v(i + raster.ncols + 1));
    let h = crate::height_field::bilinear(a, b, cc, d, tx, ty);
    h.is_finite().then_some(h)
}

/// The abscissae where the maximum of a bilinear surface over `[lo, hi]`
/// (index units along one axis) can lie, in increasing order: both ends and
/// every whole index strictly between them. An iterator, so that the
/// search of every grid node allocates nothing.
fn candidate_abscissae(lo: f64, hi: f64) -> impl Iterator<Item = f64> + Clone {
    let first_whole = crate::rounding::floor_by_cast(lo) + 1.0;
    std::iter::once(lo)
        .chain(
            std::iter::successors(Some(first_whole), |k| Some(k + 1.0))
                .take_while(move |&k| k < hi),
        )
        .chain((hi > lo).then_some(hi))
}

/// Highest value [m] of the raster's bilinear surface over the rectangle
/// `[gx0, gx1] × [gy0, gy1]` of fractional index coordinates (column, row),
/// clipped to the raster; `None` when the rectangle misses the raster or
/// touches a void.
///
/// Exact, not sampled: the rectangle is cut by the raster's grid lines into
/// rectangles, each inside one raster cell, where the surface is bilinear;
/// a bilinear function is linear along every axis-parallel line, so its
/// maximum over an axis-parallel rectangle is at one of the rectangle's
/// corners. Those corners are the points `(x, y)` with `x` one of `gx0`,
/// `gx1` or a whole column between them, `y` likewise, and the surface is
/// evaluated at each.
pub fn max_bilinear_over_index_rect(
    raster: &GeoRaster,
    gx0: f64,
    gx1: f64,
    gy0: f64,
    gy1: f64,
) -> Option<f64> {
    let (maxc, maxr) = ((raster.ncols - 1) as f64, (raster.nrows - 1) as f64);
    let (x0, x1) = (gx0.max(0.0), gx1.min(maxc));
    let (y0, y1) = (gy0.max(0.0), gy1.min(maxr));
    if !(x0 <= x1 && y0 <= y1) {
        return None;
    }
    let xs = candidate_abscissae(x0, x1);
    let mut top = f64::NEG_INFINITY;
    for y in candidate_abscissae(y0, y1) {
        for x in xs.clone() {
            top = top.max(sample_index(raster, x, y)?);
        }
    }
    Some(top)
}

/// The rectangle `(gx0, gx1, gy0, gy1)` of raster index coordinates that
/// holds the union of the local grid cells adjacent to a node, from the
/// index coordinates of the node and of its existing neighbours (the up to
/// 3 × 3 nodes `(i ± 1, j ± 1)`): their bounding box, widened on each side by
/// [`NODE_RECTANGLE_SLACK`] of its extent along that axis. `None` if any of
/// them has no position.
pub fn node_bound_rectangle(
    neighbours: impl IntoIterator<Item = Option<(f64, f64)>>,
) -> Option<(f64, f64, f64, f64)> {
    let (mut gx0, mut gx1, mut gy0, mut gy1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in neighbours {
        let (gx, gy) = p?;
        if !(gx.is_finite() && gy.is_finite()) {
            return None;
        }
        gx0 = gx0.min(gx);
        gx1 = gx1.max(gx);
        gy0 = gy0.min(gy);
        gy1 = gy1.max(gy);
    }
    if !(gx0 <= gx1 && gy0 <= gy1) {
        return None;
    }
    let (px, py) = (
        NODE_RECTANGLE_SLACK * (gx1 - gx0) + 1e-9,
        NODE_RECTANGLE_SLACK * (gy1 - gy0) + 1e-9,
    );
    Some((gx0 - px, gx1 + px, gy0 - py, gy1 + py))
}

/// Resamples `raster` (voids filled) onto a regular grid of the local frame
/// whose bilinear surface lies on or above the raster's own bilinear surface
/// everywhere in the grid's extent: node `(i, j)` at `(x_min + i·c, y_min +
/// j·c)` gets the highest value of the raster's surface over the union of
/// the (up to four) grid cells adjacent to it
/// ([`max_bilinear_over_index_rect`] over [`node_bound_rectangle`]).
///
/// Why the grid's surface bounds the DEM's from above: at a point p of a
/// grid cell Q, the grid surface is a convex combination (bilinear weights,
/// each in [0, 1], summing to 1) of Q's four corner heights; each corner is
/// adjacent to Q, so its height is at least the DEM surface's maximum over
/// Q, which is at least the DEM surface at p. So the grid surface at p is at
/// least the DEM surface at p. A clearance proven against the grid surface
/// (every surface point at least `d_s` away) therefore holds against the
/// DEM's surface too: every DEM surface point lies on or below a grid
/// surface point with the same horizontal position, and a point above the
/// grid surface is at least as far from the lower point.
///
/// The price: on a slope G the grid stands up to about `G·c` above the DEM
/// (a node takes the highest point within a cell around it), and a summit
/// between nodes is kept at its height instead of cut.
///
/// Default bounds are shrunk inward by a thousandth of a cell so that
/// rounding never puts a node outside; a node outside the DEM is an error
/// naming it. Node positions come from [`geographic_row`] (within
/// [`GEOGRAPHIC_ROW_TOLERANCE_M`] of the exact conversion at any cell size).
/// A node whose cells touch a void is refused as outside the DEM;
/// [`resample_to_local_marking_no_data`] marks such nodes instead.
pub fn resample_to_local(
    raster: &GeoRaster,
    frame: &LocalFrame,
    spec: &LocalGridSpec,
) -> Result<HeightField, DemError> {
    let r = resample_to_local_marking_no_data(raster, frame, spec)?;
    match r
        .no_data_nodes
        .as_ref()
        .and_then(|m| m.iter().position(|&v| v))
    {
        None => Ok(r.field),
        Some(k) => {
            let (i, j) = (k % r.field.ncols(), k / r.field.ncols());
            let (x_m, y_m) = (r.field.node_x_m(i), r.field.node_y_m(j));
            let (lat_deg, lon_deg) = frame
                .to_geographic(x_m, y_m)
                .unwrap_or((f64::NAN, f64::NAN));
            Err(DemError::OutsideDem {
                file: raster.source.clone(),
                x_m,
                y_m,
                lat_deg,
                lon_deg,
            })
        }
    }
}

/// A DEM resampled onto the local grid, with the nodes that have no terrain data.
#[derive(Debug, Clone)]
pub struct ResampledDem {
    /// The grid. Its heights at no-data nodes are placeholders (the
    /// neighbour-mean fill of [`GeoRaster::fill_voids`] from the data nodes
    /// around them), not terrain: they only keep the grid's slopes those of the
    /// data, for the bounds that use them.
    pub field: HeightField,
    /// Row-major over the grid's nodes, `true` where the node's adjacent
    /// cells touch a DEM sample without data (a void left by
    /// [`GeoRaster::fill_voids`]: outside the DEM's data); `None` when every
    /// node has data.
    pub no_data_nodes: Option<Vec<bool>>,
}

/// [`resample_to_local`], marking instead of refusing the nodes whose
/// adjacent cells touch a void (see [`ResampledDem`]); refused when every
/// node is such.
pub fn resample_to_local_marking_no_data(
    raster: &GeoRaster,
    frame: &LocalFrame,
    spec: &LocalGridSpec,
) -> Result<ResampledDem, DemError> {
    let file = raster.source.clone();
    let c = match spec.cell_size_m {
        Some(c) => c,
        None => raster.native_spacing_m().round().max(1.0),
    };
    if !(c.is_finite() && c > 0.0) {
        return Err(DemError::LocalGrid {
            file,
            message: format!("cell size {c} m; allowed: a positive number of metres"),
        });
    }
    let (bx0, bx1, by0, by1) = local_bounds_inside(raster, frame);
    let shrink = 1e-3 * c;
    let x0 = spec.x_min_m.unwrap_or(bx0 + shrink);
    let x1 = spec.x_max_m.unwrap_or(bx1 - shrink);
    let y0 = spec.y_min_m.unwrap_or(by0 + shrink);
    let y1 = spec.y_max_m.unwrap_or(by1 - shrink);
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite())
        || x1 - x0 < c
        || y1 - y0 < c
    {
        return Err(DemError::LocalGrid {
            file,
            message: format!(
                "bounds x {x0:.1}..{x1:.1} m, y {y0:.1}..{y1:.1} m hold fewer than 2 × 2 nodes at {c} m; \
                 the DEM covers x {bx0:.1}..{bx1:.1} m, y {by0:.1}..{by1:.1} m of the frame at ({:.6}°, {:.6}°)",
                frame.origin_lat_deg(),
                frame.origin_lon_deg()
            ),
        });
    }
    let ncols = ((x1 - x0) / c).floor() as u64 + 1;
    let nrows = ((y1 - y0) / c).floor() as u64 + 1;
    if ncols.saturating_mul(nrows) > MAX_LOCAL_NODES {
        return Err(DemError::LocalGrid {
            file,
            message: format!(
                "{ncols} × {nrows} nodes at {c} m is more than {MAX_LOCAL_NODES}; allowed: a larger terrain.cell_size_m or smaller bounds"
            ),
        });
    }
    let (nc, nr) = (ncols as usize, nrows as usize);
    // Geographic position and raster index coordinates of every node of row j.
    let row_positions = |j: usize| -> Vec<NodePosition> {
        let y = y0 + j as f64 * c;
        let mut geo = Vec::with_capacity(nc);
        geographic_row(frame, x0, c, nc, y, &mut geo);
        geo.into_iter()
            .map(|g| {
                let index = g.map(|(lat, lon)| {
                    let (x, y) = raster.crs.from_geographic(lat, lon);
                    ((x - raster.x0) / raster.dx, (y - raster.y0) / raster.dy)
                });
                (g, index)
            })
            .collect()
    };
    let mut heights = Vec::with_capacity(nc * nr);
    let mut no_data = Vec::new();
    let mut prev: Option<Vec<_>> = None;
    let mut cur = row_positions(0);
    for j in 0..nr {
        let next = (j + 1 < nr).then(|| row_positions(j + 1));
        let y = y0 + j as f64 * c;
        for i in 0..nc {
            let x = x0 + i as f64 * c;
            let outside = |g: Option<(f64, f64)>| {
                let (lat_deg, lon_deg) = g.unwrap_or((f64::NAN, f64::NAN));
                DemError::OutsideDem {
                    file: file.clone(),
                    x_m: x,
                    y_m: y,
                    lat_deg,
                    lon_deg,
                }
            };
            let (geo, index) = cur[i];
            // The node itself must be inside the DEM's sample extent.
            let (gx, gy) = index.ok_or_else(|| outside(geo))?;
            let (maxc, maxr) = ((raster.ncols - 1) as f64, (raster.nrows - 1) as f64);
            const EPS: f64 = 1e-9;
            if !(gx >= -EPS && gy >= -EPS && gx <= maxc + EPS && gy <= maxr + EPS) {
                return Err(outside(geo));
            }
            let (i_lo, i_hi) = (i.saturating_sub(1), (i + 1).min(nc - 1));
            let rows = [prev.as_ref(), Some(&cur), next.as_ref()];
            let neighbours = rows
                .into_iter()
                .flatten()
                .flat_map(|row| row[i_lo..=i_hi].iter().map(|&(_, index)| index));
            let (a, b, cc, d) = node_bound_rectangle(neighbours).ok_or_else(|| outside(geo))?;
            // The node is inside the raster, so its rectangle meets it: `None` is a void.
            match max_bilinear_over_index_rect(raster, a, b, cc, d) {
                Some(h) => heights.push(round_up_f32(h)),
                None => {
                    no_data.push(heights.len());
                    heights.push(f32::NAN);
                }
            }
        }
        prev = Some(std::mem::replace(&mut cur, next.unwrap_or_default()));
    }
    if no_data.len() == heights.len() {
        return Err(DemError::LocalGrid {
            file,
            message: format!(
                "every one of the {nc} × {nr} nodes touches a sample without data (nodata)"
            ),
        });
    }
    let mask = (!no_data.is_empty()).then(|| {
        let mut m = vec![false; heights.len()];
        for &k in &no_data {
            m[k] = true;
        }
        m
    });
    fill_by_neighbour_means(&mut heights, nc, nr, no_data);
    let field = HeightField::new(x0, y0, c, nc, nr, heights).map_err(|e| DemError::LocalGrid {
        file,
        message: e.to_string(),
    })?;
    Ok(ResampledDem {
        field,
        no_data_nodes: mask,
    })
}

/// A local grid node's geographic position `(lat, lon)` [deg] and its raster
/// index coordinates `(column, row)`, each `None` where it has none.
type NodePosition = (Option<(f64, f64)>, Option<(f64, f64)>);

/// The smallest `f32` not below `v` (finite `v`).
fn round_up_f32(v: f64) -> f32 {
    let f = v as f32;
    if f as f64 >= v || !f.is_finite() {
        f
    } else if f == 0.0 {
        f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(f.to_bits() + 1)
    } else {
        f32::from_bits(f.to_bits() - 1)
    }
}

/// Fills the samples `voids` of a row-major `ncols × nrows` grid in passes:
/// each void with at least one non-NaN value among its 8 neighbours takes
/// their mean (as they were at the start of the pass), until every void is
/// filled or none can be (those stay NaN). Order-free.
fn fill_by_neighbour_means(values: &mut [f32], nc: usize, nr: usize, mut voids: Vec<usize>) {
    let mut updates = Vec::new();
    while !voids.is_empty() {
        updates.clear();
        let mut remaining = Vec::new();
        for &i in &voids {
            let (c, r) = ((i % nc) as i64, (i / nc) as i64);
            let (mut sum, mut n) = (0.0f64, 0u32);
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (cc, rr) = (c + dc, r + dr);
                    if (dr, dc) == (0, 0) || cc < 0 || rr < 0 || cc >= nc as i64 || rr >= nr as i64
                    {
                        continue;
                    }
                    let v = values[rr as usize * nc + cc as usize];
                    if !v.is_nan() {
                        sum += v as f64;
                        n += 1;
                    }
                }
            }
            if n > 0 {
                updates.push((i, (sum / n as f64) as f32));
            } else {
                remaining.push(i);
            }
        }
        if updates.is_empty() {
            return;
        }
        for &(i, v) in &updates {
            values[i] = v;
        }
        voids = remaining;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The candidates of the bilinear maximum are both ends and every whole
    /// index strictly between, in order, as a loop that pushes them gives
    /// them: random intervals of every length, ends on and next to whole
    /// indices, and an empty one (lo = hi).
    #[test]
    fn candidate_abscissae_are_the_ends_and_the_whole_indices_between() {
        use rand::{Rng, SeedableRng};
        fn pushed(lo: f64, hi: f64) -> Vec<f64> {
            let mut out = vec![lo];
            let mut k = lo.floor() + 1.0;
            while k < hi {
                out.push(k);
                k += 1.0;
            }
            if hi > lo {
                out.push(hi);
            }
            out
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let mut cases = vec![(0.0, 0.0), (-0.0, 3.0), (2.0, 2.0), (2.0, 5.0), (1.5, 2.0)];
        for _ in 0..20_000 {
            let lo: f64 = rng.random_range(0.0..5000.0);
            let lo = if rng.random_bool(0.2) { lo.round() } else { lo };
            let hi = lo + rng.random_range(0.0..12.0);
            let hi = if rng.random_bool(0.2) {
                hi.round().max(lo)
            } else {
                hi
            };
            cases.extend([(lo, hi), (lo.next_down().max(0.0), hi.next_up())]);
        }
        for (lo, hi) in cases {
            let got: Vec<u64> = candidate_abscissae(lo, hi).map(f64::to_bits).collect();
            let want: Vec<u64> = pushed(lo, hi).into_iter().map(f64::to_bits).collect();
            assert_eq!(got, want, "[{lo}, {hi}]");
        }
    }

    /// The row positions are within [`GEOGRAPHIC_ROW_TOLERANCE_M`] (1 cm) of
    /// the exact conversion out to (±100 km, ±100 km) from the origin, at
    /// low, mid and high latitudes, for cells of 1 m to 2.4 km, and within
    /// the bound `(s c)² K / 8` the stride was chosen by; nodes on the
    /// stride are exact. The error is measured in the plane: the local
    /// position of the interpolated latitude and longitude against the node.
    /// At 30 m cells the stride saves most conversions (≥ 8 nodes a
    /// conversion everywhere here); at 2.4 km every node is converted.
    #[test]
    fn geographic_row_is_within_a_centimetre_of_the_exact_conversion() {
        let mut report = Vec::new();
        for (lat0, lon0) in [(-33.5, 151.5), (36.59, -84.25), (69.0, 18.9), (0.1, 10.0)] {
            let frame = LocalFrame::new(lat0, lon0).unwrap();
            let mut row = Vec::new();
            for c in [1.0, 30.0, 90.0, 240.0, 2400.0] {
                let n = (200_000.0 / c) as usize + 1;
                let n = n.min(20_001);
                let x0 = -100_000.0;
                let mut worst: f64 = 0.0;
                let mut strides = Vec::new();
                for y in [-100_000.0, -3_000.0, 0.0, 55_555.5, 100_000.0] {
                    let stride = geographic_row(&frame, x0, c, n, y, &mut row);
                    strides.push(stride);
                    let x_last = x0 + (n - 1) as f64 * c;
                    let lat_max = [x0, 0.0, x_last]
                        .iter()
                        .map(|&x| frame.to_geographic(x, y).unwrap().0.abs())
                        .fold(0.0f64, f64::max);
                    let k = row_position_second_derivative_bound_per_m(
                        100_000.0,
                        y,
                        lat0.to_radians().sin().abs(),
                        lat_max.to_radians().cos(),
                    )
                    .unwrap();
                    // Stride 1 interpolates nothing: its nodes are exact.
                    let bound = if stride > 1 {
                        (stride as f64 * c).powi(2) * k / 8.0
                    } else {
                        0.0
                    };
                    assert!(bound <= GEOGRAPHIC_ROW_TOLERANCE_M, "{bound}");
                    let mut row_worst: f64 = 0.0;
                    for (i, g) in row.iter().enumerate() {
                        let x = x0 + i as f64 * c;
                        let (lat, lon) = g.unwrap();
                        if i % stride == 0 || i == row.len() - 1 {
                            assert_eq!((lat, lon), frame.to_geographic(x, y).unwrap());
                        }
                        let (px, py) = frame.to_local_xy(lat, lon);
                        row_worst = row_worst.max((px - x).hypot(py - y));
                    }
                    assert!(
                        row_worst <= bound + 1e-6,
                        "({lat0}, {lon0}) c {c} y {y}: {row_worst} m above the bound {bound} m"
                    );
                    worst = worst.max(row_worst);
                }
                assert!(
                    worst < GEOGRAPHIC_ROW_TOLERANCE_M,
                    "({lat0}, {lon0}) c {c}: {worst} m"
                );
                if c == 30.0 {
                    assert!(strides.iter().all(|&s| s >= 8), "{strides:?}");
                }
                if c == 2400.0 {
                    assert!(strides.iter().all(|&s| s == 1), "{strides:?}");
                }
                report.push(format!(
                    "({lat0}, {lon0}) c {c} m: strides {strides:?}, worst {:.2} mm",
                    worst * 1e3
                ));
            }
        }
        eprintln!("{}", report.join("\n"));
    }

    /// The bound at 69° N, 100 km east and north of the origin, by hand:
    /// u = v = 1e5 / 6 335 439 = 0.015784, w = 0.999751, cos φ = cos 69.89° =
    /// 0.34385, sin φ₀ = 0.93358: latitude term 0.93358 · 0.999751 /
    /// (0.999253 · 0.34385) + 2.2e-4 · 0.87157 / 0.040655 = 2.7167 + 0.0047;
    /// longitude term 0.015784 / 0.34359 + 2 · 0.015784 · 0.34410 · 2.000249
    /// / 0.040655 = 0.0459 + 0.5345; sum 3.3018, times 1.25 / 6 335 439 m =
    /// 6.515e-7 /m.
    #[test]
    fn row_bound_by_hand() {
        let cos_lat = 69.89f64.to_radians().cos();
        let k = row_position_second_derivative_bound_per_m(
            100_000.0,
            100_000.0,
            69f64.to_radians().sin(),
            cos_lat,
        )
        .unwrap();
        assert!((k - 6.515e-7).abs() < 0.005e-7, "{k}");
        // Stride at 30 m cells: (8 · 0.01 / 6.515e-7)^½ = 350.4 m, 11 cells.
        assert_eq!(row_stride(30.0, Some(k), 0.01), 11);
        assert_eq!(row_stride(2400.0, Some(k), 0.01), 1);
        assert_eq!(row_stride(30.0, None, 0.01), 1);
        assert_eq!(
            row_position_second_derivative_bound_per_m(1e5, 0.0, 1.0, 0.001),
            None
        );
    }

    fn geo(values: Vec<f32>, ncols: usize, nrows: usize) -> GeoRaster {
        GeoRaster {
            source: "t".into(),
            crs: Crs::Wgs84Geographic,
            x0: 10.0,
            y0: 47.0,
            dx: 0.01,
            dy: -0.01,
            ncols,
            nrows,
            values,
        }
    }

    #[test]
    fn fill_rule_is_the_neighbour_mean_and_order_free() {
        let n = f32::NAN;
        // 3 × 3, centre void: mean of the 8 neighbours 1..8 = 4.5.
        let mut r = geo(vec![1., 2., 3., 4., n, 5., 6., 7., 8.], 3, 3);
        assert_eq!(r.fill_voids(VoidPolicy::Fill).unwrap(), 1);
        assert_eq!(r.values[4], 4.5);
        // An interior hole of 2 × 2 voids inside a rim of 10s: the first pass
        // fills each from its rim neighbours (10), whatever the order.
        let mut v = vec![10.0f32; 16];
        for k in [5, 6, 9, 10] {
            v[k] = n;
        }
        let mut r = geo(v, 4, 4);
        assert_eq!(r.fill_voids(VoidPolicy::Fill).unwrap(), 4);
        assert!(r.values.iter().all(|&v| v == 10.0), "{:?}", r.values);
        // Voids reaching the edge (a strip along the east side, and a void
        // diagonally next to it) are outside the data: never filled.
        let mut r = geo(vec![10., 10., n, 10., n, n, 10., 10., n], 3, 3);
        assert_eq!(
            r.outside_data(),
            vec![false, false, true, false, true, true, false, false, true]
        );
        assert_eq!(r.fill_voids(VoidPolicy::Fill).unwrap(), 0);
        assert_eq!(r.void_count(), 4);
    }

    #[test]
    fn all_void_and_refuse() {
        let n = f32::NAN;
        let mut r = geo(vec![n; 4], 2, 2);
        assert!(matches!(
            r.fill_voids(VoidPolicy::Fill),
            Err(DemError::AllVoid { samples: 4, .. })
        ));
        // An interior void is refused, naming its place.
        let mut r = geo(vec![1., 2., 3., 4., n, 5., 6., 7., 8.], 3, 3);
        let e = r.fill_voids(VoidPolicy::Refuse).unwrap_err();
        assert!(
            e.to_string().contains("1 void sample(s) inside the data"),
            "{e}"
        );
        assert!(e.to_string().contains("column 1, row 1"), "{e}");
        assert!(e.to_string().contains("(10.01, 46.99)"), "{e}");
        assert!(!e.to_string().contains('\n'), "{e}");
        // A void on the edge is outside the data: not refused, left a void.
        let mut r = geo(vec![1., 2., n, 4.], 2, 2);
        assert_eq!(r.fill_voids(VoidPolicy::Refuse).unwrap(), 0);
        assert!(r.values[2].is_nan());
    }

    #[test]
    fn bilinear_sample_and_void_corner() {
        let r = geo(vec![0., 10., 20., 30.], 2, 2);
        // Row 0 at lat 47, row 1 at 46.99; (10.005, 46.995) is the centre: 15.
        assert!((r.sample(10.005, 46.995).unwrap() - 15.0).abs() < 1e-9);
        assert_eq!(r.sample(9.99, 47.0), None);
        let r = geo(vec![0., f32::NAN, 20., 30.], 2, 2);
        assert_eq!(r.sample(10.005, 46.995), None);
    }

    #[test]
    fn mosaic_joins_shared_edges_and_refuses_gaps() {
        // Two 2 × 2 tiles sharing a column: x0 = 10 and 10.01.
        let a = geo(vec![1., 2., 3., 4.], 2, 2);
        let mut b = geo(vec![2., 5., 4., 6.], 2, 2);
        b.x0 = 10.01;
        b.source = "b".into();
        let m = mosaic(vec![a.clone(), b.clone()]).unwrap();
        assert_eq!((m.ncols, m.nrows), (3, 2));
        assert_eq!(m.values, vec![1., 2., 5., 3., 4., 6.]);
        // Disagreeing shared column.
        let mut bad = b.clone();
        bad.values[0] = 9.0;
        assert!(mosaic(vec![a.clone(), bad]).is_err());
        // A diagonal neighbour leaves a hole in the rectangle.
        let mut d = b;
        d.y0 = 46.99;
        d.values[0] = 4.0;
        let e = mosaic(vec![a, d]).unwrap_err();
        assert!(e.to_string().contains("full rectangle"), "{e}");
    }

    #[test]
    fn budget_is_checked_without_overflow() {
        assert!(matches!(
            check_budget("f", 1_000_000_000, 1_000_000_000),
            Err(DemError::TooLarge { .. })
        ));
        assert!(matches!(
            check_budget("f", u64::MAX, 3),
            Err(DemError::TooLarge { .. })
        ));
        assert_eq!(check_budget("f", 3601, 3601).unwrap(), 3601 * 3601);
    }

    #[test]
    fn resampling_a_plane_in_latitude_bounds_it_from_above_by_at_most_a_cell_of_slope() {
        // h = 1000 (lat − 46.9) over a 0.2° × 0.2° raster: linear in latitude.
        let n = 21;
        let mut r = geo(vec![0.0; n * n], n, n);
        for row in 0..n {
            for col in 0..n {
                r.values[row * n + col] = (1000.0 * (47.0 - 0.01 * row as f64 - 46.9)) as f32;
            }
        }
        r.y0 = 47.0;
        let frame = LocalFrame::new(46.9, 10.1).unwrap();
        let f = resample_to_local(&r, &frame, &LocalGridSpec::default()).unwrap();
        // Native spacing: 0.01° of longitude at 46.9° ≈ 762 m (< 0.01° of latitude ≈ 1112 m).
        let c = f.cell_size_m();
        assert!((c - 762.0).abs() < 2.0, "{c}");
        // The slope: 1000 m per degree of latitude, 1000 / 111 km.
        let slope = 1000.0 / 111_000.0;
        for &(x, y) in &[(0.0, 0.0), (5000.0, -3000.0), (-7000.0, 9000.0)] {
            let (lat, _) = frame.to_geographic(x, y).unwrap();
            let h = f.height_at_m(x, y).unwrap();
            let exact = 1000.0 * (lat - 46.9);
            // On or above the plane, by at most the rise over one cell (plus the slack).
            assert!(h >= exact - 1e-3, "{h} {exact}");
            assert!(h - exact <= slope * c * 1.05 + 0.1, "{h} {exact}");
        }
        // Bounds outside the DEM are refused, naming the node.
        let spec = LocalGridSpec {
            x_min_m: Some(-20_000.0),
            ..Default::default()
        };
        let e = resample_to_local(&r, &frame, &spec).unwrap_err();
        assert!(matches!(e, DemError::OutsideDem { .. }), "{e}");
    }

    /// The exact maximum over a rectangle equals a dense sampling's maximum
    /// (which can only be lower) to rounding, on random rasters and rectangles.
    #[test]
    fn max_over_a_rectangle_is_the_dense_maximum() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let (nc, nr) = (rng.random_range(2..7), rng.random_range(2..7));
            let values = (0..nc * nr)
                .map(|_| rng.random_range(-100.0f32..3000.0))
                .collect();
            let r = geo(values, nc, nr);
            let a = rng.random_range(-1.0..nc as f64);
            let b = a + rng.random_range(0.0..3.0);
            let c = rng.random_range(-1.0..nr as f64);
            let d = c + rng.random_range(0.0..3.0);
            let Some(top) = max_bilinear_over_index_rect(&r, a, b, c, d) else {
                assert!(b < 0.0 || a > (nc - 1) as f64 || d < 0.0 || c > (nr - 1) as f64);
                continue;
            };
            let mut dense = f64::NEG_INFINITY;
            let k = 60;
            for p in 0..=k {
                for q in 0..=k {
                    let x = (a + (b - a) * p as f64 / k as f64).clamp(0.0, (nc - 1) as f64);
                    let y = (c + (d - c) * q as f64 / k as f64).clamp(0.0, (nr - 1) as f64);
                    dense = dense.max(sample_index(&r, x, y).unwrap());
                }
            }
            assert!(top >= dense - 1e-9, "{top} < {dense}");
            // Every candidate is a surface point of the rectangle: not above the true maximum,
            // which a dense sampling approaches within the surface's rise over one step.
            let rise = 3100.0 * 2.0 * 3.0 / k as f64;
            assert!(top <= dense + rise, "{top} > {dense} + {rise}");
        }
    }

    /// The sides of a local grid cell, mapped into a raster's coordinates,
    /// stay inside the rectangle [`node_bound_rectangle`] draws around the
    /// mapped nodes, for cells of 30 m to 2.4 km up to 100 km from the
    /// frame's origin, in geographic and UTM rasters.
    #[test]
    fn node_rectangles_hold_the_exact_cells() {
        let zone = crate::geodesy::UtmZone::from_epsg(32632).unwrap();
        for (lat0, lon0) in [(-33.5, 151.5), (47.0, 9.0), (69.0, 18.9)] {
            let frame = LocalFrame::new(lat0, lon0).unwrap();
            for crs in [Crs::Wgs84Geographic, Crs::Utm(zone)] {
                for c in [30.0, 240.0, 2400.0] {
                    for (x, y) in [(0.0, 0.0), (100_000.0, -100_000.0), (-70_000.0, 90_000.0)] {
                        let at = |u: f64, v: f64| {
                            let (lat, lon) = frame.to_geographic(u, v).unwrap();
                            crs.from_geographic(lat, lon)
                        };
                        let nodes = (-1..=1).flat_map(|dj| {
                            (-1..=1).map(move |di| (x + di as f64 * c, y + dj as f64 * c))
                        });
                        let nodes: Vec<_> = nodes.map(|(u, v)| Some(at(u, v))).collect();
                        let (a, b, cc, d) = node_bound_rectangle(nodes).unwrap();
                        for k in 0..=64 {
                            let t = -c + 2.0 * c * k as f64 / 64.0;
                            for (u, v) in [
                                (x + t, y - c),
                                (x + t, y + c),
                                (x - c, y + t),
                                (x + c, y + t),
                            ] {
                                let (px, py) = at(u, v);
                                assert!(
                                    px >= a && px <= b && py >= cc && py <= d,
                                    "({lat0}, {lon0}) {crs} c = {c} at ({u}, {v})"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 48,
            rng_seed: proptest::test_runner::RngSeed::Fixed(15),
            failure_persistence: None,
            ..proptest::prelude::ProptestConfig::default()
        })]
        /// On random DEMs (rough, with one spike) and grid spacings from a
        /// third of the DEM's spacing to three times it, the planning grid's
        /// surface is on or above the DEM's bilinear surface at every DEM
        /// sample and at random points inside the grid.
        #[test]
        fn the_planning_grid_bounds_the_dem_surface_from_above(
            seed in 0u64..10_000,
            ncols in 4usize..24,
            nrows in 4usize..24,
            spacing_ratio in 0.33f64..3.0,
            utm in proptest::bool::ANY,
            spike_m in 0.0f32..2000.0,
        ) {
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut values: Vec<f32> = (0..ncols * nrows).map(|_| rng.random_range(500.0f32..900.0)).collect();
            let spike = rng.random_range(0..values.len());
            values[spike] += spike_m;
            let (lat0, lon0) = (47.0, 9.0);
            let r = if utm {
                let zone = crate::geodesy::UtmZone::from_epsg(32632).unwrap();
                let (e, n) = zone.forward(lat0, lon0);
                GeoRaster { source: "t".into(), crs: Crs::Utm(zone), x0: e - 500.0, y0: n + 500.0,
                    dx: 90.0, dy: -90.0, ncols, nrows, values }
            } else {
                GeoRaster { source: "t".into(), crs: Crs::Wgs84Geographic, x0: lon0 - 0.005, y0: lat0 + 0.005,
                    dx: 0.001, dy: -0.001, ncols, nrows, values }
            };
            let frame = LocalFrame::new(lat0, lon0).unwrap();
            let spec = LocalGridSpec { cell_size_m: Some((r.native_spacing_m() * spacing_ratio).max(5.0)), ..Default::default() };
            let f = match resample_to_local(&r, &frame, &spec) {
                Ok(f) => f,
                // Too few nodes for a grid this coarse over this DEM.
                Err(DemError::LocalGrid { .. }) => return Ok(()),
                Err(e) => panic!("{e}"),
            };
            let local = |x: f64, y: f64| {
                let (lat, lon) = r.crs.to_geographic(x, y);
                frame.to_local_xy(lat, lon)
            };
            for row in 0..nrows {
                for col in 0..ncols {
                    let (x, y) = local(r.x0 + col as f64 * r.dx, r.y0 + row as f64 * r.dy);
                    if let Some(h) = f.height_at_m(x, y) {
                        let v = r.values[row * ncols + col] as f64;
                        proptest::prop_assert!(h >= v - 1e-6, "sample ({col}, {row}) = {v} above the grid's {h}");
                    }
                }
            }
            let (x0, x1, y0, y1) = f.extent_m();
            for _ in 0..200 {
                let (x, y) = (rng.random_range(x0..=x1), rng.random_range(y0..=y1));
                let (lat, lon) = frame.to_geographic(x, y).unwrap();
                let dem = r.sample_geographic(lat, lon).unwrap();
                let h = f.height_at_m(x, y).unwrap();
                proptest::prop_assert!(h >= dem - 1e-6, "at ({x}, {y}) the DEM's {dem} is above the grid's {h}");
            }
        }
    }
}
