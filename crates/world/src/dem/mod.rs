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
    /// A void where voids are refused.
    #[error("{file}: {count} void sample(s), the first at column {col}, row {row} (0-based, row 0 first in the file) = ({x}, {y}) in {crs}; voids are refused (terrain.voids = \"refuse\"); allowed: a DEM without voids, or terrain.voids = \"fill\"")]
    VoidRefused {
        /// The file.
        file: String,
        /// Number of voids.
        count: u64,
        /// Column of the first void.
        col: usize,
        /// Row of the first void.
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

/// What to do with voids (nodata samples).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VoidPolicy {
    /// Fill every void by the neighbour rule of [`GeoRaster::fill_voids`].
    Fill,
    /// Refuse a DEM with any void.
    Refuse,
}

impl GeoRaster {
    /// Number of voids.
    pub fn void_count(&self) -> u64 {
        self.values.iter().filter(|v| v.is_nan()).count() as u64
    }

    /// Fills or refuses voids and returns how many were filled.
    ///
    /// The fill rule: in passes, every void with at least one non-void sample
    /// among its 8 neighbours takes the mean of those neighbours (as they were
    /// at the start of the pass), until no void is left. So a void is
    /// interpolated from the nearest surrounding heights, a hole is closed
    /// from its rim inward, and the result does not depend on the order of
    /// the samples. A DEM whose samples are all voids is refused whatever the
    /// policy.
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
        if policy == VoidPolicy::Refuse {
            let i = self.values.iter().position(|v| v.is_nan()).unwrap_or(0);
            let (col, row) = (i % self.ncols, i / self.ncols);
            return Err(DemError::VoidRefused {
                file: self.source.clone(),
                count,
                col,
                row,
                x: self.x0 + col as f64 * self.dx,
                y: self.y0 + row as f64 * self.dy,
                crs: self.crs.to_string(),
            });
        }
        let (nc, nr) = (self.ncols, self.nrows);
        let mut voids: Vec<usize> = (0..self.values.len())
            .filter(|&i| self.values[i].is_nan())
            .collect();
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
                        if (dr, dc) == (0, 0)
                            || cc < 0
                            || rr < 0
                            || cc >= nc as i64
                            || rr >= nr as i64
                        {
                            continue;
                        }
                        let v = self.values[rr as usize * nc + cc as usize];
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
            for &(i, v) in &updates {
                self.values[i] = v;
            }
            voids = remaining;
        }
        Ok(count)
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

/// Nodes between two exact conversions in [`geographic_row`].
pub const GEOGRAPHIC_ROW_STRIDE: usize = 8;

/// The geographic positions `(lat, lon)` [deg] of the `n` nodes
/// `(x0 + i c, y)` [m] of one local grid row, into `out`: exact
/// ([`LocalFrame::to_geographic`]) at every [`GEOGRAPHIC_ROW_STRIDE`]-th node
/// and at the last, linear in between. The map from the tangent plane to
/// latitude and longitude is smooth: over 8 cells of 30 m the linear
/// interpolation is off by millimetres 100 km from the frame's origin
/// (tested: under 5 mm at (±100 km, ±100 km); a DEM cell is 30–90 m), while it saves 7 in 8 of
/// the conversions, which would otherwise take ~90 % of the time to load a DEM. `None` where a node has no
/// geographic position (off the ellipsoid), and for its interpolated
/// neighbours.
pub fn geographic_row(
    frame: &LocalFrame,
    x0_m: f64,
    c_m: f64,
    n: usize,
    y_m: f64,
    out: &mut Vec<Option<(f64, f64)>>,
) {
    out.clear();
    out.resize(n, None);
    if n == 0 {
        return;
    }
    let exact = |i: usize| frame.to_geographic(x0_m + i as f64 * c_m, y_m);
    let mut a = 0usize;
    let mut ga = exact(0);
    out[0] = ga;
    while a + 1 < n {
        let b = (a + GEOGRAPHIC_ROW_STRIDE).min(n - 1);
        let gb = exact(b);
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
}

/// Above this cell size [m] every node's position is converted exactly
/// instead of by [`geographic_row`]'s interpolation (whose error grows with
/// the square of the cell size); coarser grids have few nodes, so the exact
/// conversion costs little there.
pub const EXACT_POSITIONS_ABOVE_CELL_M: f64 = 240.0;

/// Relative slack [1] by which [`node_bound_rectangle`] widens the raster
/// rectangle spanned by a node's neighbours, on each side, as a fraction of
/// its extent along that axis: at least 1 % of a cell (0.3 m at 30 m cells).
/// It covers the curvature of the local grid lines in the raster's
/// coordinates (tested: the sides of cells of 30 m to 2.4 km, exactly
/// converted, stay inside the widened rectangle up to 100 km from the
/// frame's origin at 33.5° S, 47° N and 69° N, in geographic and UTM
/// rasters) and the error of [`geographic_row`]'s interpolated positions
/// (within 5 mm of exact at 30 m cells, tested; positions are exact above
/// [`EXACT_POSITIONS_ABOVE_CELL_M`]).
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
/// (index units along one axis) can lie: both ends and every whole index
/// strictly between them.
fn candidate_abscissae(lo: f64, hi: f64, out: &mut Vec<f64>) {
    out.clear();
    out.push(lo);
    let mut k = lo.floor() + 1.0;
    while k < hi {
        out.push(k);
        k += 1.0;
    }
    if hi > lo {
        out.push(hi);
    }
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
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    candidate_abscissae(x0, x1, &mut xs);
    candidate_abscissae(y0, y1, &mut ys);
    let mut top = f64::NEG_INFINITY;
    for &y in &ys {
        for &x in &xs {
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
/// naming it. Node positions come from [`geographic_row`] for cells up to
/// [`EXACT_POSITIONS_ABOVE_CELL_M`], exact conversions beyond.
pub fn resample_to_local(
    raster: &GeoRaster,
    frame: &LocalFrame,
    spec: &LocalGridSpec,
) -> Result<HeightField, DemError> {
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
    let exact = c > EXACT_POSITIONS_ABOVE_CELL_M;
    // Geographic position and raster index coordinates of every node of row j.
    let row_positions = |j: usize| -> Vec<NodePosition> {
        let y = y0 + j as f64 * c;
        let mut geo = Vec::with_capacity(nc);
        if exact {
            geo.extend((0..nc).map(|i| frame.to_geographic(x0 + i as f64 * c, y)));
        } else {
            geographic_row(frame, x0, c, nc, y, &mut geo);
        }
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
            let h = node_bound_rectangle(neighbours)
                .and_then(|(a, b, cc, d)| max_bilinear_over_index_rect(raster, a, b, cc, d))
                .ok_or_else(|| outside(geo))?;
            heights.push(round_up_f32(h));
        }
        prev = Some(std::mem::replace(&mut cur, next.unwrap_or_default()));
    }
    HeightField::new(x0, y0, c, nc, nr, heights).map_err(|e| DemError::LocalGrid {
        file,
        message: e.to_string(),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The interpolated row positions are within 5 mm of the exact conversion
    /// out to (±100 km, ±100 km) from the origin, at low, mid and high
    /// latitudes (a stride of 16 would give 3.0 mm at 33.5° S and 11 mm at 69° N); nodes on the
    /// stride are exact.
    #[test]
    fn geographic_row_is_within_five_millimetres_of_the_exact_conversion() {
        for (lat0, lon0) in [(-33.5, 151.5), (36.59, -84.25), (69.0, 18.9), (0.1, 10.0)] {
            let frame = LocalFrame::new(lat0, lon0).unwrap();
            let mut row = Vec::new();
            for y in [-100_000.0, -3_000.0, 0.0, 55_555.5, 100_000.0] {
                geographic_row(&frame, -100_000.0, 30.0, 6667, y, &mut row);
                let mut worst: f64 = 0.0;
                for (i, g) in row.iter().enumerate() {
                    let x = -100_000.0 + i as f64 * 30.0;
                    let (lat, lon) = g.unwrap();
                    let (elat, elon) = frame.to_geographic(x, y).unwrap();
                    if i % GEOGRAPHIC_ROW_STRIDE == 0 || i == row.len() - 1 {
                        assert_eq!((lat, lon), (elat, elon));
                    }
                    let dn = (lat - elat).to_radians() * 6_371_000.0;
                    let de = (lon - elon).to_radians() * 6_371_000.0 * elat.to_radians().cos();
                    worst = worst.max(dn.hypot(de));
                }
                assert!(worst < 5e-3, "({lat0}, {lon0}) y {y}: {worst} m");
            }
        }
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
        // A 1 × 3 strip of voids beside a wall of 10s: the first pass fills
        // column 1 from column 0 only (10), the second column 2 from column 1.
        let mut r = geo(vec![10., n, n, 10., n, n, 10., n, n], 3, 3);
        r.fill_voids(VoidPolicy::Fill).unwrap();
        assert!(r.values.iter().all(|&v| v == 10.0), "{:?}", r.values);
    }

    #[test]
    fn all_void_and_refuse() {
        let n = f32::NAN;
        let mut r = geo(vec![n; 4], 2, 2);
        assert!(matches!(
            r.fill_voids(VoidPolicy::Fill),
            Err(DemError::AllVoid { samples: 4, .. })
        ));
        let mut r = geo(vec![1., 2., n, 4.], 2, 2);
        let e = r.fill_voids(VoidPolicy::Refuse).unwrap_err();
        assert!(e.to_string().contains("column 0, row 1"), "{e}");
        assert!(e.to_string().contains("(10, 46.99)"), "{e}");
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
