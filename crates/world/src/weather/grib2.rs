//! Weather forecasts in GRIB2 files: the wind ([`Grib2Wind`]) and the clouds
//! ([`Grib2Clouds`]) of a numerical weather model, read into fields of the
//! local frame.
//!
//! # What is read
//!
//! One or more GRIB edition 2 files (one per forecast step, or all steps in
//! one, as ECMWF and NOAA distribute them). Each message's fields are keyed
//! by parameter, level and valid time (reference time + forecast time);
//! fields of other parameters, other levels, and statistically processed
//! products (averages and accumulations over an interval, product templates
//! other than 4.0 and 4.1) are skipped unread.
//!
//! * Wind: UGRD and VGRD (discipline 0, category 2, numbers 2 and 3, m/s,
//!   east and north) on isobaric levels (level type 100, Pa), heights above
//!   mean sea level (102, m) or above ground (103, m). Each level has an
//!   altitude at each grid point: for an isobaric level the geopotential
//!   height HGT (0/3/5) of that level and time, for a height above sea level
//!   its value, for a height above ground its value plus the ground's
//!   altitude, the HGT (or the geopotential 0/3/4 divided by g₀ =
//!   9.80665 m/s²) of the surface (level type 1). A level without its HGT is
//!   refused, as is a u without its v.
//! * Clouds: the cloud base and the cloud top, HGT at level types 2 and 3
//!   [gpm], and the total cloud cover TCDC (0/6/1, %, at the surface, level
//!   type 1, or the entire atmosphere, 10 or 200) where present. A missing
//!   value (the message's bitmap) of the base or the top is a grid point
//!   without cloud.
//!
//! Grids: regular latitude/longitude (grid template 3.0) only, every field
//! of a forecast on the same grid, in any scanning order (ECMWF and GFS
//! write rows north to south) and with longitudes given in 0…360 or
//! −180…180 (a grid may straddle the antimeridian or go round the globe).
//! Values: simple packing (5.0), complex packing (5.2, 5.3), PNG (5.41) and
//! CCSDS (5.42), unpacked by the pure-Rust `grib` crate; at most
//! [`MAX_GRIB2_VALUES`] values in all.
//!
//! # Approximations
//!
//! * Geopotential height [gpm] is taken as altitude above mean sea level
//!   [m]: they differ by the ratio of the local gravity to g₀, under 0.3 %
//!   below 10 km in mid-latitudes (about 5 m at 2000 m), less than the
//!   forecast's own error.
//! * The forecast's latitudes and longitudes are taken as WGS 84 (the
//!   models' spheres differ from the ellipsoid by less than a grid cell).
//!
//! # Interpolation
//!
//! At a point `(x, y, z)` of the local frame and a time `t` of the mission,
//! the wind is: (1) `(x, y)` converted to latitude and longitude by the
//! [`LocalFrame`]; (2) at each of the two forecast times around `t`, each
//! level's u, v and altitude interpolated bilinearly in latitude and
//! longitude between the four grid points around the point; (3) u and v
//! interpolated linearly in altitude between the two levels whose altitudes
//! there bracket `z`, and held below the lowest and above the highest; (4)
//! the two times' winds interpolated linearly in time. The vertical wind is
//! 0. Every step is a convex combination of stored values, so the largest
//! stored speed bounds the field's speed ([`WindField::max_speed_m_s`]).
//! Outside the grid or the forecast times the nearest edge is held;
//! [`Grib2Wind::check_covers`] refuses a mission that would need it, in one
//! line that names the files and says what they cover and what the mission
//! needs.
//!
//! Clouds are interpolated the same way in space and time (no altitude); a
//! point has a cloud where the majority rule of [`Grib2CloudField::cloud_at`]
//! says so.

mod decode;

use std::path::PathBuf;
use std::sync::Arc;

use crate::geodesy::LocalFrame;
use crate::weather::WindField;

use decode::{read_fields, Grid, Param, RawField};
pub use decode::{MAX_GRIB2_VALUES, SUPPORTED_PACKINGS};

/// Standard gravity g₀ [m/s²]: geopotential / g₀ = geopotential height.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// Interpolated cloud cover [fraction] from which a point has a cloud
/// ([`Grib2CloudField::cloud_at`]).
pub const CLOUD_COVER_THRESHOLD: f64 = 0.5;

/// Largest number of wind levels at one forecast time.
pub const MAX_WIND_LEVELS: usize = 128;

/// What can go wrong reading a GRIB2 forecast or checking its coverage. Every
/// message is one line that names the file, what is wrong and what is allowed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Grib2Error {
    /// No file given.
    #[error("no GRIB2 file given; allowed: one or more GRIB2 forecast files")]
    NoFiles,
    /// The file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Not a GRIB edition 2 file.
    #[error("{file}: not a GRIB2 file: {message}; allowed: GRIB edition 2 messages, each starting with \"GRIB\"")]
    NotGrib2 {
        /// The file.
        file: String,
        /// What it is instead.
        message: String,
    },
    /// The file ends inside a message.
    #[error("{file}: truncated: {what} needs {expected} bytes, {actual} remain in the file")]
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
    /// A malformed message.
    #[error("{file}: {position}: {message}")]
    Format {
        /// The file.
        file: String,
        /// The message (number and byte offset).
        position: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A grid that is not regular latitude/longitude.
    #[error("{file}: {what}: grid template {template} is not supported; allowed: 3.0 (regular latitude/longitude)")]
    UnsupportedGrid {
        /// The file.
        file: String,
        /// The field.
        what: String,
        /// The template found.
        template: String,
    },
    /// Values packed in a way the reader does not unpack.
    #[error(
        "{file}: {what}: data representation {template} is not supported; allowed: {}",
        SUPPORTED_PACKINGS
    )]
    UnsupportedPacking {
        /// The file.
        file: String,
        /// The field.
        what: String,
        /// The template found.
        template: String,
    },
    /// More values than [`MAX_GRIB2_VALUES`].
    #[error("{file}: {what}: more values than the {budget} a forecast may have (refused before unpacking); allowed: a smaller grid or fewer fields (cut the files to the mission's area and times)")]
    TooLarge {
        /// The file.
        file: String,
        /// What went over.
        what: String,
        /// [`MAX_GRIB2_VALUES`].
        budget: u64,
    },
    /// The files have none of the fields needed.
    #[error("{files}: no {what}; allowed: {allowed}")]
    Missing {
        /// The files.
        files: String,
        /// What is missing.
        what: String,
        /// What is needed.
        allowed: &'static str,
    },
    /// A field without its partner (u without v, a level without its height, a base without its top).
    #[error("{file}: {have} has no {missing} at the same level and time; allowed: {allowed}")]
    Unpaired {
        /// The file of the field found.
        file: String,
        /// The field found.
        have: String,
        /// What is missing.
        missing: String,
        /// What is needed.
        allowed: &'static str,
    },
    /// Two fields for the same parameter, level and time.
    #[error("{file}: {what} is given twice (also in {other}); allowed: each parameter once per level and valid time")]
    Duplicate {
        /// The file of the second one.
        file: String,
        /// The field.
        what: String,
        /// The file and message of the first one.
        other: String,
    },
    /// Fields on different grids.
    #[error("{file}: {what} is on the grid {grid}, {first_file} has {first_grid}; allowed: every field of a forecast on one grid")]
    InconsistentGrid {
        /// The file of the field.
        file: String,
        /// The field.
        what: String,
        /// Its grid.
        grid: String,
        /// The file of the first field.
        first_file: String,
        /// The first field's grid.
        first_grid: String,
    },
    /// A value that cannot be used.
    #[error("{file}: {what}: {message}")]
    Value {
        /// The file.
        file: String,
        /// The field.
        what: String,
        /// The value, where, and what is allowed.
        message: String,
    },
    /// The forecast does not cover the mission.
    #[error("{0}")]
    NotCovered(String),
}

/// A latitude/longitude box [deg]. `west_deg` may be greater than
/// `east_deg` for a box across the antimeridian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatLonBox {
    /// Southern edge [deg].
    pub south_deg: f64,
    /// Northern edge [deg].
    pub north_deg: f64,
    /// Western edge [deg].
    pub west_deg: f64,
    /// Eastern edge [deg].
    pub east_deg: f64,
}

/// What a forecast covers: the grid's box, the altitudes of its levels (wind
/// only) and its valid times.
#[derive(Debug, Clone, PartialEq)]
pub struct Grib2Coverage {
    /// The files, as given.
    pub files: Vec<String>,
    /// The grid's extent; for a grid round the globe, west −180 and east 180.
    pub area: LatLonBox,
    /// True when the grid goes round the globe in longitude.
    pub global: bool,
    /// Wind: `(lowest, highest)` [m above sea level]: the lowest altitude any
    /// level reaches, and the highest altitude every column reaches (the
    /// smallest top level's altitude over the grid and the times). `None`
    /// for clouds.
    pub altitude_m: Option<(f64, f64)>,
    /// First valid time [Unix s, UTC].
    pub first_unix_s: i64,
    /// Last valid time [Unix s, UTC].
    pub last_unix_s: i64,
}

/// The date and time of a Unix time, `2026-07-01 12:00 UTC` (seconds shown
/// when not 0).
pub(crate) fn fmt_unix_utc(t: i64) -> String {
    let (date, hms) = date_and_time(t, t % 60 != 0);
    format!("{date} {hms} UTC")
}

fn date_and_time(t: i64, seconds: bool) -> (String, String) {
    let (days, s) = (t.div_euclid(86_400), t.rem_euclid(86_400));
    let (y, m, d) = decode::civil_from_days(days);
    let hms = if seconds {
        format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    } else {
        format!("{:02}:{:02}", s / 3600, s / 60 % 60)
    };
    (format!("{y:04}-{m:02}-{d:02}"), hms)
}

fn fmt_time_range(a: i64, b: i64, seconds: bool) -> String {
    let (da, ta) = date_and_time(a, seconds);
    let (db, tb) = date_and_time(b, seconds);
    if da == db {
        format!("{ta}–{tb} UTC on {da}")
    } else {
        format!("{da} {ta} – {db} {tb} UTC")
    }
}

fn fmt_lat(v: f64, dec: usize) -> String {
    format!("{:.*}°{}", dec, v.abs(), if v < 0.0 { 'S' } else { 'N' })
}

fn fmt_lon(v: f64, dec: usize) -> String {
    let v = (v + 180.0).rem_euclid(360.0) - 180.0;
    format!("{:.*}°{}", dec, v.abs(), if v < 0.0 { 'W' } else { 'E' })
}

fn fmt_range(a: f64, b: f64, dec: usize, f: fn(f64, usize) -> String) -> String {
    let (fa, fb) = (f(a, dec), f(b, dec));
    // "44.0–46.0°N" when both carry the same hemisphere letter.
    if fa.chars().last() == fb.chars().last() {
        format!(
            "{}–{}",
            &fa[..fa.len() - fa.chars().last().map_or(0, char::len_utf8) - 2],
            fb
        )
    } else {
        format!("{fa}–{fb}")
    }
}

/// `a ≥ b`, false when either is NaN (so a NaN is never covered).
fn ge(a: f64, b: f64) -> bool {
    a >= b
}

/// `a > b`, false when either is NaN.
fn gt(a: f64, b: f64) -> bool {
    a > b
}

/// The fewest decimals (1 to 4) at which `a` and `b` print differently.
fn decimals_to_tell(a: f64, b: f64) -> usize {
    (1..=4)
        .find(|&d| format!("{a:.d$}") != format!("{b:.d$}"))
        .unwrap_or(4)
}

impl Grib2Coverage {
    fn describe(&self, dec: usize, seconds: bool) -> String {
        let mut s = fmt_range(self.area.south_deg, self.area.north_deg, dec, fmt_lat);
        if self.global {
            s.push_str(", all longitudes");
        } else {
            s.push_str(", ");
            s.push_str(&fmt_range(
                self.area.west_deg,
                self.area.east_deg,
                dec,
                fmt_lon,
            ));
        }
        if let Some((lo, hi)) = self.altitude_m {
            s.push_str(&format!(", {lo:.0}–{hi:.0} m"));
        }
        s.push_str(", ");
        s.push_str(&fmt_time_range(
            self.first_unix_s,
            self.last_unix_s,
            seconds,
        ));
        s
    }

    /// Checks that the forecast covers a mission over `area`, at altitudes
    /// `altitude_m` (`(lowest, highest)` [m above sea level]; ignored for
    /// clouds) and at times `time_unix_s` (`(start, end)` [Unix s, UTC]).
    /// The error is one line: the files, what they cover, what the mission
    /// needs and which edges it crosses (numbers rounded for people, with
    /// more decimals where needed to show the difference). A caller may
    /// prefix the setting that named the files (`wind.paths: …`).
    pub fn check_covers(
        &self,
        area: &LatLonBox,
        altitude_m: (f64, f64),
        time_unix_s: (i64, i64),
    ) -> Result<(), Grib2Error> {
        let a = &self.area;
        let mut short = Vec::new();
        let mut dec = 1;
        let mut note = |what: &'static str, x: f64, y: f64, short: &mut Vec<&'static str>| {
            short.push(what);
            dec = dec.max(decimals_to_tell(x, y));
        };
        if !ge(area.south_deg, a.south_deg) {
            note("south", area.south_deg, a.south_deg, &mut short);
        }
        if !ge(a.north_deg, area.north_deg) {
            note("north", area.north_deg, a.north_deg, &mut short);
        }
        if !self.global {
            // Longitudes measured eastward from the grid's west edge, the box's
            // west edge within ±180° of it.
            let span = a.east_deg - a.west_deg;
            let ws = (area.west_deg - a.west_deg + 180.0).rem_euclid(360.0) - 180.0;
            let es = ws + (area.east_deg - area.west_deg).rem_euclid(360.0);
            if !ge(ws, 0.0) {
                note("west", area.west_deg, a.west_deg, &mut short);
            }
            if !ge(span, es) {
                note("east", area.east_deg, a.east_deg, &mut short);
            }
        }
        let mut alt_short = Vec::new();
        if let Some((lo, hi)) = self.altitude_m {
            if !ge(altitude_m.0, lo.floor()) {
                alt_short.push("below the lowest level");
            }
            if !ge(hi.ceil(), altitude_m.1) {
                alt_short.push("above the highest level");
            }
        }
        let mut time_short = Vec::new();
        if time_unix_s.0 < self.first_unix_s {
            time_short.push("starts before the first forecast time");
        }
        if time_unix_s.1 > self.last_unix_s {
            time_short.push("ends after the last forecast time");
        }
        if short.is_empty() && alt_short.is_empty() && time_short.is_empty() {
            return Ok(());
        }
        let seconds = [
            time_unix_s.0,
            time_unix_s.1,
            self.first_unix_s,
            self.last_unix_s,
        ]
        .iter()
        .any(|t| t % 60 != 0);
        let mut need = fmt_range(area.south_deg, area.north_deg, dec, fmt_lat);
        if !self.global {
            need.push_str(", ");
            need.push_str(&fmt_range(area.west_deg, area.east_deg, dec, fmt_lon));
        }
        if self.altitude_m.is_some() {
            need.push_str(&format!(", {:.0}–{:.0} m", altitude_m.0, altitude_m.1));
        }
        need.push_str(", ");
        need.push_str(&fmt_time_range(time_unix_s.0, time_unix_s.1, seconds));
        let mut why: Vec<String> = Vec::new();
        if !short.is_empty() {
            why.push(format!(
                "it goes beyond the forecast's {} edge{}",
                short.join(" and "),
                if short.len() > 1 { "s" } else { "" }
            ));
        }
        why.extend(alt_short.iter().map(|s| format!("it flies {s}")));
        why.extend(time_short.iter().map(|s| format!("it {s}")));
        Err(Grib2Error::NotCovered(format!(
            "{} cover{} {}; the mission needs {}: {}",
            self.files.join(", "),
            if self.files.len() == 1 { "s" } else { "" },
            self.describe(dec, seconds),
            need,
            why.join(", ")
        )))
    }
}

impl std::fmt::Display for Grib2Coverage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.files.join(", "), self.describe(1, false))
    }
}

/// A field read from a file: the file's index and the field.
type Located = (usize, RawField);

/// Reads every file's fields kept by `wanted`, in order.
fn read_all(
    names: &[String],
    contents: &[Vec<u8>],
    wanted: &dyn Fn(Param, u8) -> bool,
) -> Result<Vec<Located>, Grib2Error> {
    if names.is_empty() {
        return Err(Grib2Error::NoFiles);
    }
    let mut budget = MAX_GRIB2_VALUES;
    let mut out = Vec::new();
    for (k, (name, bytes)) in names.iter().zip(contents).enumerate() {
        out.extend(
            read_fields(name, bytes, wanted, &mut budget)?
                .into_iter()
                .map(|f| (k, f)),
        );
    }
    Ok(out)
}

fn read_paths(paths: &[PathBuf]) -> Result<(Vec<String>, Vec<Vec<u8>>), Grib2Error> {
    let mut names = Vec::new();
    let mut contents = Vec::new();
    for p in paths {
        let file = p.display().to_string();
        let bytes = std::fs::read(p).map_err(|source| Grib2Error::Io {
            file: file.clone(),
            source,
        })?;
        names.push(file);
        contents.push(bytes);
    }
    Ok((names, contents))
}

/// Checks that every field is on the first one's grid and returns it.
fn common_grid(names: &[String], fields: &[Located]) -> Result<Grid, Grib2Error> {
    let Some((k0, f0)) = fields.first() else {
        return Err(Grib2Error::NoFiles);
    };
    for (k, f) in fields {
        if !f.grid.same_as(&f0.grid) {
            return Err(Grib2Error::InconsistentGrid {
                file: names[*k].clone(),
                what: f.describe(),
                grid: f.grid.to_string(),
                first_file: format!("{} ({})", names[*k0], f0.describe()),
                first_grid: f0.grid.to_string(),
            });
        }
    }
    Ok(f0.grid)
}

/// Key of a field: parameter, level, valid time.
type Key = (Param, (u8, i64), i64);

/// Indexes the fields by key, refusing duplicates.
fn index(
    names: &[String],
    fields: &[Located],
) -> Result<std::collections::BTreeMap<Key, usize>, Grib2Error> {
    let mut map = std::collections::BTreeMap::new();
    for (n, (k, f)) in fields.iter().enumerate() {
        let key = (f.param, f.level.key(), f.valid_unix_s);
        if let Some(&first) = map.get(&key) {
            let (k0, f0): &Located = &fields[first];
            return Err(Grib2Error::Duplicate {
                file: names[*k].clone(),
                what: f.describe(),
                other: format!("{}, message {}", names[*k0], f0.message),
            });
        }
        map.insert(key, n);
    }
    Ok(map)
}

/// The first grid point of `f` where `bad` holds, as an error.
fn check_values(
    names: &[String],
    (k, f): &Located,
    bad: impl Fn(f32) -> bool,
    allowed: &str,
) -> Result<(), Grib2Error> {
    let count = f.values.iter().filter(|v| bad(**v)).count();
    if count == 0 {
        return Ok(());
    }
    let at = f.values.iter().position(|v| bad(*v)).unwrap_or(0);
    let (i, j) = (at % f.grid.ni, at / f.grid.ni);
    let lat = f.grid.lat_s_deg + j as f64 * f.grid.dlat_deg;
    let lon = f.grid.lon_w_deg + i as f64 * f.grid.dlon_deg;
    Err(Grib2Error::Value {
        file: names[*k].clone(),
        what: f.describe(),
        message: format!(
            "{count} value(s) {allowed}, the first {} at latitude {lat:.4}°, longitude {:.4}°",
            f.values[at],
            (lon + 180.0).rem_euclid(360.0) - 180.0
        ),
    })
}

/// Where a latitude and longitude falls in a grid: the four grid points
/// around it and their bilinear weights (held at the edges).
fn locate(g: &Grid, lat_deg: f64, lon_deg: f64) -> ([usize; 4], [f64; 4]) {
    let fy = ((lat_deg - g.lat_s_deg) / g.dlat_deg).clamp(0.0, (g.nj - 1) as f64);
    let fy = if fy.is_nan() { 0.0 } else { fy };
    let j0 = (fy.floor() as usize).min(g.nj - 2);
    let tj = fy - j0 as f64;
    let offset = (lon_deg - g.lon_w_deg).rem_euclid(360.0);
    let fx = offset / g.dlon_deg;
    let fx = if fx.is_nan() { 0.0 } else { fx };
    let (i0, i1, ti) = if g.global {
        let i0 = (fx.floor() as usize) % g.ni;
        (i0, (i0 + 1) % g.ni, (fx - fx.floor()).clamp(0.0, 1.0))
    } else {
        let last = (g.ni - 1) as f64;
        let fx = if fx <= last {
            fx
        } else if (offset - last * g.dlon_deg) > (360.0 - last * g.dlon_deg) / 2.0 {
            0.0 // west of the grid
        } else {
            last
        };
        let i0 = (fx.floor() as usize).min(g.ni - 2);
        (i0, i0 + 1, fx - i0 as f64)
    };
    let (r0, r1) = (j0 * g.ni, (j0 + 1) * g.ni);
    (
        [r0 + i0, r0 + i1, r1 + i0, r1 + i1],
        [
            (1.0 - ti) * (1.0 - tj),
            ti * (1.0 - tj),
            (1.0 - ti) * tj,
            ti * tj,
        ],
    )
}

fn bilinear(values: &[f32], (idx, w): &([usize; 4], [f64; 4])) -> f64 {
    (0..4).map(|k| w[k] * values[idx[k]] as f64).sum()
}

/// The forecast times around `t` and the weight of the later one.
fn bracket(times: &[i64], t: f64) -> (usize, usize, f64) {
    let n = times.len();
    if n == 1 || !gt(t, times[0] as f64) {
        return (0, 0, 0.0);
    }
    if t >= times[n - 1] as f64 {
        return (n - 1, n - 1, 0.0);
    }
    let k = times.partition_point(|&s| (s as f64) <= t) - 1;
    let f = (t - times[k] as f64) / (times[k + 1] - times[k]) as f64;
    (k, k + 1, f)
}

/// One wind level at one time: u, v and the level's altitude at each grid point.
#[derive(Clone)]
struct WindLevel {
    u: Vec<f32>,
    v: Vec<f32>,
    altitude_m: Vec<f32>,
}

#[derive(Clone)]
struct WindData {
    grid: Grid,
    /// Valid times [Unix s], increasing.
    times: Vec<i64>,
    /// The levels at each time.
    levels: Vec<Vec<WindLevel>>,
    max_speed_m_s: f64,
    coverage: Grib2Coverage,
}

/// The wind of a GRIB2 forecast (see the module docs): u and v on levels
/// with an altitude per grid point, at the forecast's valid times.
#[derive(Clone)]
pub struct Grib2Wind {
    data: Arc<WindData>,
}

summary_debug!(Grib2Wind, |w| {
    coverage: w.data.coverage,
    levels_per_time: w.data.levels.iter().map(Vec::len).collect::<Vec<_>>(),
    max_speed_m_s: w.data.max_speed_m_s,
});

impl Grib2Wind {
    /// Reads the wind from one or more GRIB2 files (see the module docs).
    pub fn read(paths: &[PathBuf]) -> Result<Grib2Wind, Grib2Error> {
        let (names, contents) = read_paths(paths)?;
        Self::from_files(&names, &contents)
    }

    /// Reads the wind from one file's contents already in memory, `file`
    /// naming it in messages.
    pub fn from_bytes(file: &str, bytes: &[u8]) -> Result<Grib2Wind, Grib2Error> {
        Self::from_files(&[file.to_string()], &[bytes.to_vec()])
    }

    fn from_files(names: &[String], contents: &[Vec<u8>]) -> Result<Grib2Wind, Grib2Error> {
        let wanted = |p: Param, level: u8| match p {
            Param::Ugrd | Param::Vgrd => matches!(level, 100 | 102 | 103),
            Param::Hgt => matches!(level, 100 | 1),
            Param::Gp => level == 1,
            Param::Tcdc => false,
        };
        let fields = read_all(names, contents, &wanted)?;
        let files = names.join(", ");
        let winds: Vec<&Located> = fields
            .iter()
            .filter(|(_, f)| matches!(f.param, Param::Ugrd | Param::Vgrd))
            .collect();
        if winds.is_empty() {
            return Err(Grib2Error::Missing {
                files,
                what: "wind: no UGRD or VGRD (0/2/2, 0/2/3) message on an isobaric level (type 100), a height above sea level (102) or above ground (103)".into(),
                allowed: "files with both wind components on such levels",
            });
        }
        // Only the fields used need to share the grid: the winds, their
        // heights, and the ground if a level is above ground.
        let any_agl = winds.iter().any(|(_, f)| f.level.kind == 103);
        let isobaric: std::collections::BTreeSet<((u8, i64), i64)> = winds
            .iter()
            .filter(|(_, f)| f.level.kind == 100)
            .map(|(_, f)| (f.level.key(), f.valid_unix_s))
            .collect();
        let used: Vec<Located> = fields
            .into_iter()
            .filter(|(_, f)| match f.param {
                Param::Ugrd | Param::Vgrd => true,
                Param::Hgt if f.level.kind == 100 => {
                    isobaric.contains(&(f.level.key(), f.valid_unix_s))
                }
                Param::Hgt | Param::Gp => any_agl && f.level.kind == 1,
                Param::Tcdc => false,
            })
            .collect();
        let grid = common_grid(names, &used)?;
        let map = index(names, &used)?;
        for located in &used {
            check_values(
                names,
                located,
                |v| !v.is_finite(),
                "are missing or not finite; allowed: a finite value at every grid point",
            )?;
        }
        // The ground: the earliest surface HGT, else the earliest surface geopotential.
        let ground: Option<Vec<f32>> = if any_agl {
            let hgt = used
                .iter()
                .filter(|(_, f)| f.param == Param::Hgt && f.level.kind == 1)
                .min_by_key(|(_, f)| f.valid_unix_s);
            let gp = used
                .iter()
                .filter(|(_, f)| f.param == Param::Gp)
                .min_by_key(|(_, f)| f.valid_unix_s);
            match (hgt, gp) {
                (Some((_, f)), _) => Some(f.values.clone()),
                (None, Some((_, f))) => Some(
                    f.values
                        .iter()
                        .map(|v| (*v as f64 / STANDARD_GRAVITY_M_S2) as f32)
                        .collect(),
                ),
                (None, None) => None,
            }
        } else {
            None
        };
        let mut by_time: std::collections::BTreeMap<i64, Vec<WindLevel>> = Default::default();
        for (k, f) in &used {
            let other = match f.param {
                Param::Ugrd => Param::Vgrd,
                Param::Vgrd => Param::Ugrd,
                _ => continue,
            };
            let Some(&pair) = map.get(&(other, f.level.key(), f.valid_unix_s)) else {
                return Err(Grib2Error::Unpaired {
                    file: names[*k].clone(),
                    have: f.describe(),
                    missing: other.name().to_string(),
                    allowed: "both wind components at every level and time",
                });
            };
            if f.param == Param::Vgrd {
                continue; // the pair is made from its u
            }
            let v = &used[pair].1;
            let altitude_m: Vec<f32> = match f.level.kind {
                100 => {
                    let Some(&h) = map.get(&(Param::Hgt, f.level.key(), f.valid_unix_s)) else {
                        return Err(Grib2Error::Unpaired {
                            file: names[*k].clone(),
                            have: f.describe(),
                            missing: Param::Hgt.name().to_string(),
                            allowed: "the geopotential height of every isobaric level at every time (it gives the level's altitude)",
                        });
                    };
                    used[h].1.values.clone()
                }
                102 => vec![f.level.value as f32; f.values.len()],
                _ => {
                    let Some(g) = &ground else {
                        return Err(Grib2Error::Unpaired {
                            file: names[*k].clone(),
                            have: f.describe(),
                            missing: "HGT or GP of the surface (level type 1), the ground's altitude,".into(),
                            allowed: "the surface's geopotential height or geopotential with winds at heights above ground",
                        });
                    };
                    g.iter().map(|z| z + f.level.value as f32).collect()
                }
            };
            by_time.entry(f.valid_unix_s).or_default().push(WindLevel {
                u: f.values.clone(),
                v: v.values.clone(),
                altitude_m,
            });
        }
        let times: Vec<i64> = by_time.keys().copied().collect();
        let levels: Vec<Vec<WindLevel>> = by_time.into_values().collect();
        if let Some((t, l)) = times
            .iter()
            .zip(&levels)
            .find(|(_, l)| l.len() > MAX_WIND_LEVELS)
        {
            return Err(Grib2Error::Value {
                file: files,
                what: format!("the wind valid {}", fmt_unix_utc(*t)),
                message: format!("{} levels; allowed: at most {MAX_WIND_LEVELS}", l.len()),
            });
        }
        let mut max_speed_m_s = 0.0f64;
        let (mut lowest, mut highest) = (f64::INFINITY, f64::INFINITY);
        let n = grid.ni * grid.nj;
        for at_time in &levels {
            for l in at_time {
                for p in 0..n {
                    max_speed_m_s = max_speed_m_s.max((l.u[p] as f64).hypot(l.v[p] as f64));
                }
            }
            for p in 0..n {
                let (lo, hi) =
                    at_time
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| {
                            let h = l.altitude_m[p] as f64;
                            (a.min(h), b.max(h))
                        });
                lowest = lowest.min(lo);
                highest = highest.min(hi);
            }
        }
        let coverage = coverage_of(names, &grid, &times, Some((lowest, highest)));
        Ok(Grib2Wind {
            data: Arc::new(WindData {
                grid,
                times,
                levels,
                max_speed_m_s,
                coverage,
            }),
        })
    }

    /// What the forecast covers.
    pub fn coverage(&self) -> &Grib2Coverage {
        &self.data.coverage
    }

    /// Checks that the forecast covers a mission: see [`Grib2Coverage::check_covers`].
    pub fn check_covers(
        &self,
        area: &LatLonBox,
        altitude_m: (f64, f64),
        time_unix_s: (i64, i64),
    ) -> Result<(), Grib2Error> {
        self.data
            .coverage
            .check_covers(area, altitude_m, time_unix_s)
    }

    /// The largest wind speed stored [m/s]: a bound on the field's speed.
    pub fn max_speed_m_s(&self) -> f64 {
        self.data.max_speed_m_s
    }

    /// The wind field of a mission flown in `frame` and starting at
    /// `start_unix_s` [Unix s, UTC]: its time `t_s` is `start_unix_s + t_s`.
    pub fn field(&self, frame: &LocalFrame, start_unix_s: i64) -> Grib2WindField {
        Grib2WindField {
            data: self.data.clone(),
            frame: *frame,
            start_unix_s,
        }
    }

    /// The forecast's valid times [Unix s, UTC], increasing.
    pub fn times_unix_s(&self) -> &[i64] {
        &self.data.times
    }

    /// The levels at latitude, longitude [deg] and the valid time
    /// `times_unix_s()[time]`, lowest first: `[altitude m above sea level,
    /// east m/s, north m/s]` each interpolated bilinearly between the four
    /// grid points around the point. Empty for a time index out of range.
    pub fn profile_at(&self, lat_deg: f64, lon_deg: f64, time: usize) -> Vec<[f64; 3]> {
        let d = &self.data;
        let Some(levels) = d.levels.get(time) else {
            return Vec::new();
        };
        let cell = locate(&d.grid, lat_deg, lon_deg);
        let mut col: Vec<[f64; 3]> = levels
            .iter()
            .map(|l| {
                [
                    bilinear(&l.altitude_m, &cell),
                    bilinear(&l.u, &cell),
                    bilinear(&l.v, &cell),
                ]
            })
            .collect();
        col.sort_by(|a, b| a[0].total_cmp(&b[0]));
        col
    }

    /// The wind `[east, north]` [m/s] at latitude, longitude [deg], altitude
    /// [m above sea level] and time [Unix s, UTC], interpolated as the module
    /// docs say.
    pub fn east_north_at_m_s(&self, lat_deg: f64, lon_deg: f64, z_m: f64, unix_s: f64) -> [f64; 2] {
        let d = &self.data;
        let cell = locate(&d.grid, lat_deg, lon_deg);
        let (k0, k1, f) = bracket(&d.times, unix_s);
        let a = column_at(&d.levels[k0], &cell, z_m);
        if k0 == k1 {
            return a;
        }
        let b = column_at(&d.levels[k1], &cell, z_m);
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }
}

/// u, v at altitude `z_m` of one time's levels at one point.
fn column_at(levels: &[WindLevel], cell: &([usize; 4], [f64; 4]), z_m: f64) -> [f64; 2] {
    let mut col = [(0.0f64, 0.0f64, 0.0f64); MAX_WIND_LEVELS];
    let n = levels.len().min(MAX_WIND_LEVELS);
    for (slot, l) in col.iter_mut().zip(levels) {
        *slot = (
            bilinear(&l.altitude_m, cell),
            bilinear(&l.u, cell),
            bilinear(&l.v, cell),
        );
    }
    let col = &mut col[..n];
    col.sort_by(|a, b| a.0.total_cmp(&b.0));
    let i = col.partition_point(|c| c.0 <= z_m);
    if i == 0 {
        return [col[0].1, col[0].2];
    }
    if i == n {
        return [col[n - 1].1, col[n - 1].2];
    }
    let (a, b) = (col[i - 1], col[i]);
    let f = (z_m - a.0) / (b.0 - a.0);
    [a.1 + f * (b.1 - a.1), a.2 + f * (b.2 - a.2)]
}

fn coverage_of(
    names: &[String],
    grid: &Grid,
    times: &[i64],
    altitude_m: Option<(f64, f64)>,
) -> Grib2Coverage {
    let (west, east) = if grid.global {
        (-180.0, 180.0)
    } else {
        (grid.lon_w_deg, grid.lon_e_deg())
    };
    Grib2Coverage {
        files: names.to_vec(),
        area: LatLonBox {
            south_deg: grid.lat_s_deg,
            north_deg: grid.lat_n_deg(),
            west_deg: west,
            east_deg: east,
        },
        global: grid.global,
        altitude_m,
        first_unix_s: times.first().copied().unwrap_or(0),
        last_unix_s: times.last().copied().unwrap_or(0),
    }
}

/// The [`WindField`] of a [`Grib2Wind`] for one mission ([`Grib2Wind::field`]).
#[derive(Clone)]
pub struct Grib2WindField {
    data: Arc<WindData>,
    frame: LocalFrame,
    start_unix_s: i64,
}

summary_debug!(Grib2WindField, |w| {
    coverage: w.data.coverage,
    frame: w.frame,
    start_unix_s: w.start_unix_s,
});

impl WindField for Grib2WindField {
    fn wind_enu_m_s(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> [f64; 3] {
        let (lat, lon) = self
            .frame
            .to_geographic(x_m, y_m)
            .unwrap_or((self.frame.origin_lat_deg(), self.frame.origin_lon_deg()));
        let w = Grib2Wind {
            data: self.data.clone(),
        };
        let [e, n] = w.east_north_at_m_s(lat, lon, z_m, self.start_unix_s as f64 + t_s);
        [e, n, 0.0]
    }
    fn max_speed_m_s(&self) -> f64 {
        self.data.max_speed_m_s
    }
    /// Horizontal: the forecast's east and north components only.
    fn max_up_speed_m_s(&self) -> f64 {
        0.0
    }
}

/// One forecast time's clouds at each grid point.
#[derive(Clone)]
struct CloudTime {
    /// Cloud base [m above sea level], NaN where no cloud.
    base_m: Vec<f32>,
    /// Cloud top [m above sea level], NaN where no cloud.
    top_m: Vec<f32>,
    /// Total cover [fraction, 0–1], when the files have it.
    cover: Option<Vec<f32>>,
}

#[derive(Clone)]
struct CloudData {
    grid: Grid,
    times: Vec<i64>,
    at: Vec<CloudTime>,
    coverage: Grib2Coverage,
}

/// The clouds of a GRIB2 forecast (see the module docs): cloud base, cloud
/// top and (where present) total cover at each grid point and forecast time.
#[derive(Clone)]
pub struct Grib2Clouds {
    data: Arc<CloudData>,
}

summary_debug!(Grib2Clouds, |c| {
    coverage: c.data.coverage,
    has_cover: c.data.at.first().is_some_and(|t| t.cover.is_some()),
});

impl Grib2Clouds {
    /// Reads the clouds from one or more GRIB2 files (see the module docs).
    pub fn read(paths: &[PathBuf]) -> Result<Grib2Clouds, Grib2Error> {
        let (names, contents) = read_paths(paths)?;
        Self::from_files(&names, &contents)
    }

    /// Reads the clouds from one file's contents already in memory, `file`
    /// naming it in messages.
    pub fn from_bytes(file: &str, bytes: &[u8]) -> Result<Grib2Clouds, Grib2Error> {
        Self::from_files(&[file.to_string()], &[bytes.to_vec()])
    }

    fn from_files(names: &[String], contents: &[Vec<u8>]) -> Result<Grib2Clouds, Grib2Error> {
        let wanted = |p: Param, level: u8| match p {
            Param::Hgt => matches!(level, 2 | 3),
            Param::Tcdc => matches!(level, 1 | 10 | 200),
            _ => false,
        };
        let fields = read_all(names, contents, &wanted)?;
        let files = names.join(", ");
        if !fields.iter().any(|(_, f)| f.param == Param::Hgt) {
            return Err(Grib2Error::Missing {
                files,
                what:
                    "clouds: no HGT (0/3/5) at the cloud base (level type 2) or the cloud top (3)"
                        .into(),
                allowed: "files with the cloud base's and the cloud top's heights",
            });
        }
        let grid = common_grid(names, &fields)?;
        let map = index(names, &fields)?;
        let cover_kinds: std::collections::BTreeSet<u8> = fields
            .iter()
            .filter(|(_, f)| f.param == Param::Tcdc)
            .map(|(_, f)| f.level.kind)
            .collect();
        if cover_kinds.len() > 1 {
            return Err(Grib2Error::Value {
                file: files,
                what: "TCDC (total cloud cover, 0/6/1)".into(),
                message: format!(
                    "given at level types {cover_kinds:?}; allowed: one of 1 (surface), 10 or 200 (entire atmosphere)"
                ),
            });
        }
        for located in &fields {
            if located.1.param == Param::Hgt {
                check_values(names, located, f32::is_infinite, "are infinite; allowed: finite heights (a missing value is a point without cloud)")?;
            } else {
                check_values(names, located, |v| !(-1.0..=101.0).contains(&v), "are missing or outside 0–100 %; allowed: a cover in percent at every grid point")?;
            }
        }
        let times: std::collections::BTreeSet<i64> =
            fields.iter().map(|(_, f)| f.valid_unix_s).collect();
        let has_cover = !cover_kinds.is_empty();
        let mut at = Vec::new();
        for &t in &times {
            let find = |p: Param, kind: u8| {
                fields
                    .iter()
                    .position(|(_, f)| f.param == p && f.level.kind == kind && f.valid_unix_s == t)
            };
            let (base, top) = (find(Param::Hgt, 2), find(Param::Hgt, 3));
            let cover = cover_kinds.first().and_then(|&k| find(Param::Tcdc, k));
            let present = [base, top, cover].into_iter().flatten().next();
            let Some(first) = present else { continue };
            let missing = if base.is_none() {
                Some("HGT at the cloud base (level type 2)")
            } else if top.is_none() {
                Some("HGT at the cloud top (level type 3)")
            } else if has_cover && cover.is_none() {
                Some("TCDC (total cloud cover), given at other times,")
            } else {
                None
            };
            if let Some(missing) = missing {
                let (k, f) = &fields[first];
                return Err(Grib2Error::Unpaired {
                    file: names[*k].clone(),
                    have: f.describe(),
                    missing: missing.to_string(),
                    allowed: "the cloud base and top (and the cover, if given) at every time",
                });
            }
            let (Some(base), Some(top)) = (base, top) else {
                continue;
            };
            let (b, tp) = (&fields[base].1.values, &fields[top].1.values);
            if let Some(p) = (0..b.len()).find(|&p| b[p] > tp[p]) {
                let (k, f) = &fields[base];
                return Err(Grib2Error::Value {
                    file: names[*k].clone(),
                    what: f.describe(),
                    message: format!(
                        "the cloud base {} m is above the cloud top {} m at grid point {p}; allowed: base at or below top",
                        b[p], tp[p]
                    ),
                });
            }
            at.push(CloudTime {
                base_m: b.clone(),
                top_m: tp.clone(),
                cover: cover.map(|c| {
                    fields[c]
                        .1
                        .values
                        .iter()
                        .map(|v| (v / 100.0).clamp(0.0, 1.0))
                        .collect()
                }),
            });
        }
        let _ = map;
        let times: Vec<i64> = times.into_iter().collect();
        let coverage = coverage_of(names, &grid, &times, None);
        Ok(Grib2Clouds {
            data: Arc::new(CloudData {
                grid,
                times,
                at,
                coverage,
            }),
        })
    }

    /// What the forecast covers (no altitude range).
    pub fn coverage(&self) -> &Grib2Coverage {
        &self.data.coverage
    }

    /// True when the files give the total cloud cover.
    pub fn has_cover(&self) -> bool {
        self.data.at.first().is_some_and(|t| t.cover.is_some())
    }

    /// Checks that the forecast covers a mission over `area` at times
    /// `time_unix_s`: see [`Grib2Coverage::check_covers`].
    pub fn check_covers(
        &self,
        area: &LatLonBox,
        time_unix_s: (i64, i64),
    ) -> Result<(), Grib2Error> {
        self.data
            .coverage
            .check_covers(area, (f64::NEG_INFINITY, f64::INFINITY), time_unix_s)
    }

    /// The clouds of a mission flown in `frame` and starting at
    /// `start_unix_s` [Unix s, UTC].
    pub fn field(&self, frame: &LocalFrame, start_unix_s: i64) -> Grib2CloudField {
        Grib2CloudField {
            data: self.data.clone(),
            frame: *frame,
            start_unix_s,
        }
    }

    /// The cloud `(base, top)` [m above sea level] at latitude, longitude
    /// [deg] and time [Unix s, UTC]: see [`Grib2CloudField::cloud_at`].
    pub fn cloud_at_lat_lon(&self, lat_deg: f64, lon_deg: f64, unix_s: f64) -> Option<(f64, f64)> {
        let d = &self.data;
        let (idx, w) = locate(&d.grid, lat_deg, lon_deg);
        let (k0, k1, f) = bracket(&d.times, unix_s);
        let (mut present, mut cover, mut base, mut top) = (0.0, 0.0, 0.0, 0.0);
        for (k, wt) in [(k0, 1.0 - f), (k1, f)] {
            if wt == 0.0 {
                continue;
            }
            let c = &d.at[k];
            for q in 0..4 {
                let wq = wt * w[q];
                let p = idx[q];
                if let Some(cv) = &c.cover {
                    cover += wq * cv[p] as f64;
                }
                let (b, t) = (c.base_m[p], c.top_m[p]);
                if b.is_finite() && t.is_finite() {
                    present += wq;
                    base += wq * b as f64;
                    top += wq * t as f64;
                }
            }
        }
        let covered = !self.has_cover() || cover >= CLOUD_COVER_THRESHOLD;
        if present >= 0.5 && covered {
            Some((base / present, top / present))
        } else {
            None
        }
    }
}

/// The clouds of a [`Grib2Clouds`] for one mission ([`Grib2Clouds::field`]).
#[derive(Clone)]
pub struct Grib2CloudField {
    data: Arc<CloudData>,
    frame: LocalFrame,
    start_unix_s: i64,
}

summary_debug!(Grib2CloudField, |c| {
    coverage: c.data.coverage,
    frame: c.frame,
    start_unix_s: c.start_unix_s,
});

impl Grib2CloudField {
    /// The cloud `(base, top)` [m above sea level] at `(x_m, y_m)` [m, local
    /// frame] and `t_s` [s after the mission's start], or `None` for clear
    /// sky. With weights `w` the bilinear (space) times linear (time) weights
    /// of the eight grid values around the point: the point has a cloud when
    /// the weight of the grid values with a cloud (base and top both given)
    /// is at least ½ and, if the files give the total cover, the interpolated
    /// cover is at least [`CLOUD_COVER_THRESHOLD`] (½): a majority rule, a
    /// cloud where most of the surrounding forecast says so. The base and
    /// the top are then the weighted means over the grid values with a
    /// cloud.
    pub fn cloud_at(&self, x_m: f64, y_m: f64, t_s: f64) -> Option<(f64, f64)> {
        let (lat, lon) = self
            .frame
            .to_geographic(x_m, y_m)
            .unwrap_or((self.frame.origin_lat_deg(), self.frame.origin_lon_deg()));
        Grib2Clouds {
            data: self.data.clone(),
        }
        .cloud_at_lat_lon(lat, lon, self.start_unix_s as f64 + t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coverage() -> Grib2Coverage {
        Grib2Coverage {
            files: vec!["forecast.grib2".into()],
            area: LatLonBox {
                south_deg: 44.0,
                north_deg: 46.0,
                west_deg: 6.0,
                east_deg: 8.0,
            },
            global: false,
            altitude_m: Some((110.0, 5600.0)),
            first_unix_s: decode::days_from_civil(2026, 7, 1) * 86_400 + 9 * 3600,
            last_unix_s: decode::days_from_civil(2026, 7, 1) * 86_400 + 15 * 3600,
        }
    }

    #[test]
    fn a_mission_outside_the_forecast_gets_one_line_naming_both() {
        let c = coverage();
        let day = decode::days_from_civil(2026, 7, 1) * 86_400;
        let inside = LatLonBox {
            south_deg: 44.5,
            north_deg: 45.1,
            west_deg: 6.5,
            east_deg: 7.2,
        };
        assert!(c
            .check_covers(&inside, (800.0, 2500.0), (day + 9 * 3600, day + 12 * 3600))
            .is_ok());
        let outside = LatLonBox {
            south_deg: 43.8,
            ..inside
        };
        let e = c
            .check_covers(
                &outside,
                (800.0, 2500.0),
                (day + 8 * 3600 + 1800, day + 12 * 3600 + 1800),
            )
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "forecast.grib2 covers 44.0–46.0°N, 6.0–8.0°E, 110–5600 m, 09:00–15:00 UTC on 2026-07-01; \
             the mission needs 43.8–45.1°N, 6.5–7.2°E, 800–2500 m, 08:30–12:30 UTC on 2026-07-01: \
             it goes beyond the forecast's south edge, it starts before the first forecast time"
        );
        assert!(!e.contains('\n'));
        // A difference below the first decimal shows with more decimals.
        let just = LatLonBox {
            north_deg: 46.04,
            ..inside
        };
        let e = c
            .check_covers(&just, (800.0, 2500.0), (day + 9 * 3600, day + 10 * 3600))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("44.00–46.00°N") && e.contains("44.50–46.04°N"),
            "{e}"
        );
        // East and above.
        let e = c
            .check_covers(
                &LatLonBox {
                    east_deg: 8.5,
                    ..inside
                },
                (800.0, 6000.0),
                (day + 9 * 3600, day + 10 * 3600),
            )
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("east edge") && e.contains("above the highest level"),
            "{e}"
        );
        // West of a grid given in 0…360 (6°E–8°E stays so), the box at 5°E.
        let e = c
            .check_covers(
                &LatLonBox {
                    west_deg: 5.0,
                    ..inside
                },
                (800.0, 2500.0),
                (day + 9 * 3600, day + 10 * 3600),
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("west edge"), "{e}");
    }

    #[test]
    fn locate_wraps_round_a_global_grid_and_holds_at_the_edges() {
        let g = Grid {
            ni: 4,
            nj: 3,
            lat_s_deg: -10.0,
            dlat_deg: 10.0,
            lon_w_deg: 0.0,
            dlon_deg: 90.0,
            global: true,
        };
        // Between the last column (270°) and the first (0° = 360°).
        let (idx, w) = locate(&g, 0.0, -45.0);
        assert_eq!(&idx[..2], &[4 + 3, 4]);
        assert!((w[0] - 0.5).abs() < 1e-12 && (w[1] - 0.5).abs() < 1e-12);
        let regional = Grid {
            global: false,
            dlon_deg: 10.0,
            ..g
        };
        // 355° is nearer the west edge (0°) than the east edge (30°).
        let (idx, w) = locate(&regional, 50.0, -5.0);
        assert_eq!(idx[2], 8);
        assert!((w[2] - 1.0).abs() < 1e-12);
        let (idx, w) = locate(&regional, 50.0, 40.0);
        assert_eq!(idx[3], 8 + 3);
        assert!((w[3] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn brackets_hold_outside_the_times() {
        assert_eq!(bracket(&[10, 20], 5.0), (0, 0, 0.0));
        assert_eq!(bracket(&[10, 20], 25.0), (1, 1, 0.0));
        assert_eq!(bracket(&[10, 20], 15.0), (0, 1, 0.5));
        assert_eq!(bracket(&[10], 15.0), (0, 0, 0.0));
    }
}
