//! The GRIB2 byte layer: messages and their sections walked and checked here
//! (every length against the bytes present before anything is sliced), the
//! identification (section 1), the regular latitude/longitude grid (section
//! 3, template 3.0), the product (section 4, templates 4.0 and 4.1) parsed
//! here, and the values of sections 5–7 unpacked by the `grib` crate after
//! the checks that bound what it allocates. Values come out in one order
//! whatever the file's scanning mode: row 0 southernmost, west to east.

use super::Grib2Error;

/// Largest number of values [grid points × fields] read from all the files of
/// one forecast together: 2²⁶ = 67 108 864, 256 MiB as 32-bit floats (64
/// fields of a global 0.25° grid). Checked before each field is unpacked.
pub const MAX_GRIB2_VALUES: u64 = 1 << 26;

/// The data representation templates (code table 5.0) whose values are read.
pub const SUPPORTED_PACKINGS: &str = "5.0 (simple packing), 5.2 (complex packing), 5.3 (complex packing with spatial differencing), 5.41 (PNG), 5.42 (CCSDS)";

/// The parameters read (discipline 0, meteorological products).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Param {
    /// u-component of wind [m/s], 0/2/2.
    Ugrd,
    /// v-component of wind [m/s], 0/2/3.
    Vgrd,
    /// Geopotential height [gpm], 0/3/5.
    Hgt,
    /// Geopotential [m² s⁻²], 0/3/4 (at the surface: the orography).
    Gp,
    /// Total cloud cover [%], 0/6/1.
    Tcdc,
}

impl Param {
    fn from_codes(discipline: u8, category: u8, number: u8) -> Option<Param> {
        match (discipline, category, number) {
            (0, 2, 2) => Some(Param::Ugrd),
            (0, 2, 3) => Some(Param::Vgrd),
            (0, 3, 5) => Some(Param::Hgt),
            (0, 3, 4) => Some(Param::Gp),
            (0, 6, 1) => Some(Param::Tcdc),
            _ => None,
        }
    }

    /// Its usual abbreviation.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Param::Ugrd => "UGRD (u wind, 0/2/2)",
            Param::Vgrd => "VGRD (v wind, 0/2/3)",
            Param::Hgt => "HGT (geopotential height, 0/3/5)",
            Param::Gp => "GP (geopotential, 0/3/4)",
            Param::Tcdc => "TCDC (total cloud cover, 0/6/1)",
        }
    }
}

/// A fixed surface (code table 4.5) and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Level {
    /// Type of the first fixed surface.
    pub kind: u8,
    /// Its value in the table's unit (Pa, m); 0 when missing.
    pub value: f64,
}

impl Level {
    /// A key for grouping (the value to 1e-6 of its unit).
    pub(crate) fn key(&self) -> (u8, i64) {
        (self.kind, (self.value * 1e6).round() as i64)
    }
}

impl std::fmt::Display for Level {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            1 => write!(f, "the surface"),
            2 => write!(f, "the cloud base"),
            3 => write!(f, "the cloud top"),
            10 | 200 => write!(f, "the entire atmosphere"),
            100 => write!(f, "{} hPa", fmt_num(self.value / 100.0)),
            102 => write!(f, "{} m above sea level", fmt_num(self.value)),
            103 => write!(f, "{} m above ground", fmt_num(self.value)),
            k => write!(f, "level type {k} value {}", fmt_num(self.value)),
        }
    }
}

fn fmt_num(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round())
    } else {
        format!("{v}")
    }
}

/// A regular latitude/longitude grid, in the reader's order: `ni` columns
/// west to east from `lon_w_deg` by `dlon_deg`, `nj` rows south to north
/// from `lat_s_deg` by `dlat_deg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    pub ni: usize,
    pub nj: usize,
    /// Latitude of row 0 [deg].
    pub lat_s_deg: f64,
    /// Row spacing [deg] (> 0).
    pub dlat_deg: f64,
    /// Longitude of column 0 [deg, in [−180, 180)].
    pub lon_w_deg: f64,
    /// Column spacing [deg] (> 0).
    pub dlon_deg: f64,
    /// True when the columns go round the whole parallel (the last column's
    /// east neighbour is the first).
    pub global: bool,
}

impl Grid {
    /// Latitude of the northernmost row [deg].
    pub(crate) fn lat_n_deg(&self) -> f64 {
        self.lat_s_deg + (self.nj - 1) as f64 * self.dlat_deg
    }

    /// Longitude of the easternmost column [deg, possibly beyond 180].
    pub(crate) fn lon_e_deg(&self) -> f64 {
        self.lon_w_deg + (self.ni - 1) as f64 * self.dlon_deg
    }

    /// Same grid to within 1e-6° (the files' resolution).
    pub(crate) fn same_as(&self, o: &Grid) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6;
        self.ni == o.ni
            && self.nj == o.nj
            && close(self.lat_s_deg, o.lat_s_deg)
            && close(self.dlat_deg, o.dlat_deg)
            && close(self.lon_w_deg, o.lon_w_deg)
            && close(self.dlon_deg, o.dlon_deg)
    }
}

impl std::fmt::Display for Grid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} × {} points, {:.4}° to {:.4}° N by {:.4}°, {:.4}° to {:.4}° E by {:.4}°",
            self.ni,
            self.nj,
            self.lat_s_deg,
            self.lat_n_deg(),
            self.dlat_deg,
            self.lon_w_deg,
            self.lon_e_deg(),
            self.dlon_deg
        )
    }
}

/// One field of one message, decoded.
#[derive(Debug, Clone)]
pub(crate) struct RawField {
    /// Which message of the file (1-based) and where it starts.
    pub message: usize,
    /// Byte offset of the message.
    pub offset: usize,
    pub param: Param,
    pub level: Level,
    /// Valid time [Unix s, UTC]: reference time plus forecast time.
    pub valid_unix_s: i64,
    pub grid: Grid,
    /// Values, row 0 southernmost, west to east (NaN where the bitmap says missing).
    pub values: Vec<f32>,
}

impl RawField {
    /// "UGRD at 850 hPa valid 2026-07-01 12:00 UTC (message 3)".
    pub(crate) fn describe(&self) -> String {
        format!(
            "{} at {} valid {} (message {} at byte {})",
            self.param.name(),
            self.level,
            super::fmt_unix_utc(self.valid_unix_s),
            self.message,
            self.offset
        )
    }
}

fn be_u16(b: &[u8], at: usize) -> u16 {
    u16::from_be_bytes([b[at], b[at + 1]])
}

fn be_u32(b: &[u8], at: usize) -> u32 {
    u32::from_be_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

/// A GRIB2 sign-and-magnitude 32-bit integer.
fn sm_i32(b: &[u8], at: usize) -> i64 {
    let v = be_u32(b, at);
    let m = (v & 0x7fff_ffff) as i64;
    if v & 0x8000_0000 != 0 {
        -m
    } else {
        m
    }
}

/// A GRIB2 sign-and-magnitude 8-bit integer.
fn sm_i8(v: u8) -> i32 {
    let m = (v & 0x7f) as i32;
    if v & 0x80 != 0 {
        -m
    } else {
        m
    }
}

/// Days from 1970-01-01 to the proleptic Gregorian date (H. Hinnant's algorithm).
pub(crate) fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The date of a day count from 1970-01-01.
pub(crate) fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (if m <= 2 { y + 1 } else { y }, m, d)
}

/// The sections of the field being assembled (the latest of each number).
#[derive(Default, Clone, Copy)]
struct Current<'a> {
    s3: Option<&'a [u8]>,
    s4: Option<&'a [u8]>,
    s5: Option<&'a [u8]>,
    s6: Option<&'a [u8]>,
}

/// What a message is, for its errors.
struct Msg<'a> {
    file: &'a str,
    number: usize,
    offset: usize,
    discipline: u8,
    ref_unix_s: i64,
}

impl Msg<'_> {
    /// `PARAM (message N at byte B)`, naming a field of this message in refusals.
    fn label(&self, param: Param) -> String {
        format!(
            "{} (message {} at byte {})",
            param.name(),
            self.number,
            self.offset
        )
    }

    fn format(&self, message: String) -> Grib2Error {
        Grib2Error::Format {
            file: self.file.to_string(),
            position: format!("message {} at byte {}", self.number, self.offset),
            message,
        }
    }
}

/// Every field of `bytes` (the contents of `file`) that `wanted` keeps
/// (by parameter and level type), decoded, in file order. `budget` is the
/// number of values still allowed ([`MAX_GRIB2_VALUES`] over all files).
pub(crate) fn read_fields(
    file: &str,
    bytes: &[u8],
    wanted: &dyn Fn(Param, u8) -> bool,
    budget: &mut u64,
) -> Result<Vec<RawField>, Grib2Error> {
    if bytes.len() < 4 || &bytes[..4] != b"GRIB" {
        let shown: String = bytes
            .iter()
            .take(8)
            .map(|b| format!("{b:02x}"))
            .collect::<Vec<_>>()
            .join(" ");
        return Err(Grib2Error::NotGrib2 {
            file: file.to_string(),
            message: if bytes.is_empty() {
                "the file is empty".into()
            } else {
                format!("it starts with the bytes {shown}, not \"GRIB\"")
            },
        });
    }
    let mut fields = Vec::new();
    let mut pos = 0usize;
    let mut number = 0usize;
    while pos < bytes.len() {
        // Padding between or after messages.
        if matches!(bytes[pos], 0 | b'\n' | b'\r' | b' ') {
            pos += 1;
            continue;
        }
        number += 1;
        let start = pos;
        let rest = &bytes[start..];
        if rest.len() < 16 {
            return Err(Grib2Error::Truncated {
                file: file.to_string(),
                what: format!("message {number} at byte {start}: its 16-byte indicator section"),
                expected: 16,
                actual: rest.len() as u64,
            });
        }
        if &rest[..4] != b"GRIB" {
            return Err(Grib2Error::Format {
                file: file.to_string(),
                position: format!("byte {start}"),
                message: format!(
                    "after message {} comes {:?}, not the \"GRIB\" of another message; allowed: GRIB2 messages one after the other",
                    number - 1,
                    String::from_utf8_lossy(&rest[..4])
                ),
            });
        }
        let edition = rest[7];
        if edition != 2 {
            return Err(Grib2Error::NotGrib2 {
                file: file.to_string(),
                message: format!(
                    "message {number} at byte {start} is GRIB edition {edition}; allowed: GRIB edition 2"
                ),
            });
        }
        let total = u64::from_be_bytes(rest[8..16].try_into().unwrap_or([0; 8]));
        if total > rest.len() as u64 {
            return Err(Grib2Error::Truncated {
                file: file.to_string(),
                what: format!("message {number} at byte {start}"),
                expected: total,
                actual: rest.len() as u64,
            });
        }
        if total < 16 + 4 {
            return Err(Grib2Error::Format {
                file: file.to_string(),
                position: format!("message {number} at byte {start}"),
                message: format!("a total length of {total} bytes; allowed: at least 20 (the indicator and the end section)"),
            });
        }
        let msg_bytes = &rest[..total as usize];
        let mut msg = Msg {
            file,
            number,
            offset: start,
            discipline: rest[6],
            ref_unix_s: 0,
        };
        read_message(&mut msg, msg_bytes, wanted, budget, &mut fields)?;
        pos = start + total as usize;
    }
    Ok(fields)
}

fn read_message(
    msg: &mut Msg<'_>,
    m: &[u8],
    wanted: &dyn Fn(Param, u8) -> bool,
    budget: &mut u64,
    out: &mut Vec<RawField>,
) -> Result<(), Grib2Error> {
    let mut p = 16usize;
    let mut cur = Current::default();
    let mut seen1 = false;
    let mut last = 0u8;
    loop {
        let rest = &m[p..];
        if rest.len() >= 4 && &rest[..4] == b"7777" {
            if last != 7 {
                return Err(msg.format(format!(
                    "the end section \"7777\" at byte {} follows section {last}; allowed: a message ending with its data section 7",
                    msg.offset + p
                )));
            }
            return Ok(());
        }
        if rest.len() < 5 {
            return Err(msg.format(format!(
                "no end section \"7777\" within the message's {} bytes",
                m.len()
            )));
        }
        let len = be_u32(rest, 0) as usize;
        let num = rest[4];
        if len < 5 || len > rest.len() {
            return Err(msg.format(format!(
                "section {num} at byte {} claims {len} bytes, {} remain in the message; allowed: 5 to {} bytes",
                msg.offset + p,
                rest.len(),
                rest.len()
            )));
        }
        let s = &rest[..len];
        let order_ok = match num {
            1 => last == 0,
            2 => last == 1 || last == 7,
            3 => matches!(last, 1 | 2 | 7),
            4 => last == 3 || last == 7,
            5 => last == 4,
            6 => last == 5,
            7 => last == 6,
            _ => false,
        };
        if !order_ok {
            return Err(msg.format(format!(
                "section {num} at byte {} follows section {last}; allowed: sections 1, 2 (optional), 3, 4, 5, 6, 7, with 2–7, 3–7 or 4–7 repeated",
                msg.offset + p
            )));
        }
        match num {
            1 => {
                msg.ref_unix_s = reference_time(msg, s)?;
                seen1 = true;
            }
            2 => {}
            3 => cur.s3 = Some(s),
            4 => cur.s4 = Some(s),
            5 => cur.s5 = Some(s),
            6 => cur.s6 = Some(s),
            _ => {
                debug_assert!(seen1);
                if let Some(f) = read_field(msg, cur, s, wanted, budget)? {
                    out.push(f);
                }
            }
        }
        last = num;
        p += len;
    }
}

/// The reference time of section 1 [Unix s, UTC].
fn reference_time(msg: &Msg<'_>, s: &[u8]) -> Result<i64, Grib2Error> {
    if s.len() < 21 {
        return Err(msg.format(format!(
            "section 1 has {} bytes; allowed: at least 21",
            s.len()
        )));
    }
    let (y, mo, d, h, mi, se) = (
        be_u16(s, 12) as i64,
        s[14] as i64,
        s[15] as i64,
        s[16] as i64,
        s[17] as i64,
        s[18] as i64,
    );
    if !(1..=12).contains(&mo) || !(1..=31).contains(&d) || h > 23 || mi > 59 || se > 60 {
        return Err(msg.format(format!(
            "the reference time {y:04}-{mo:02}-{d:02} {h:02}:{mi:02}:{se:02} is not a date and time"
        )));
    }
    Ok(days_from_civil(y, mo, d) * 86_400 + h * 3600 + mi * 60 + se)
}

/// Seconds per unit of code table 4.4.
fn time_unit_s(code: u8) -> Option<i64> {
    Some(match code {
        0 => 60,
        1 => 3600,
        2 => 86_400,
        10 => 3 * 3600,
        11 => 6 * 3600,
        12 => 12 * 3600,
        13 => 1,
        _ => return None,
    })
}

fn read_field(
    msg: &Msg<'_>,
    cur: Current<'_>,
    s7: &[u8],
    wanted: &dyn Fn(Param, u8) -> bool,
    budget: &mut u64,
) -> Result<Option<RawField>, Grib2Error> {
    let (Some(s3), Some(s4), Some(s5), Some(s6)) = (cur.s3, cur.s4, cur.s5, cur.s6) else {
        return Err(msg.format("a data section without sections 3–6 before it".into()));
    };
    // Section 4: the product.
    if s4.len() < 11 {
        return Err(msg.format(format!(
            "section 4 has {} bytes; allowed: at least 34 for templates 4.0 and 4.1",
            s4.len()
        )));
    }
    let Some(param) = Param::from_codes(msg.discipline, s4[9], s4[10]) else {
        return Ok(None);
    };
    let template4 = be_u16(s4, 7);
    // Instantaneous products only: statistically processed ones (4.8, …) are
    // averages or accumulations over an interval, not a state at one time.
    if !matches!(template4, 0 | 1) {
        return Ok(None);
    }
    if s4.len() < 34 {
        return Err(msg.format(format!(
            "section 4 (template 4.{template4}) has {} bytes; allowed: at least 34",
            s4.len()
        )));
    }
    let level_kind = s4[22];
    if !wanted(param, level_kind) {
        return Ok(None);
    }
    let level = {
        let (scale, raw) = (s4[23], be_u32(s4, 24));
        if scale == 0xff || raw == 0xffff_ffff {
            Level {
                kind: level_kind,
                value: 0.0,
            }
        } else {
            Level {
                kind: level_kind,
                value: sm_i32(s4, 24) as f64 * 10f64.powi(-sm_i8(scale)),
            }
        }
    };
    let Some(unit_s) = time_unit_s(s4[17]) else {
        return Err(msg.format(format!(
            "{}: forecast time unit {} (code table 4.4); allowed: 0 (minute), 1 (hour), 2 (day), 10, 11, 12 (3, 6, 12 hours), 13 (second)",
            param.name(),
            s4[17]
        )));
    };
    let valid_unix_s = msg.ref_unix_s + sm_i32(s4, 18) * unit_s;
    let grid = read_grid(msg, param, s3)?;
    let n = grid.ni * grid.nj;
    if n as u64 > *budget {
        return Err(Grib2Error::TooLarge {
            file: msg.file.to_string(),
            what: format!(
                "{} at {} (message {} at byte {}), {} points",
                param.name(),
                level,
                msg.number,
                msg.offset,
                n
            ),
            budget: MAX_GRIB2_VALUES,
        });
    }
    *budget -= n as u64;
    let values = unpack(msg, param, n, s5, s6, s7)?;
    let values = reorder(&grid, scanning_mode(s3), values);
    Ok(Some(RawField {
        message: msg.number,
        offset: msg.offset,
        param,
        level,
        valid_unix_s,
        grid,
        values,
    }))
}

fn scanning_mode(s3: &[u8]) -> u8 {
    s3[71]
}

/// Section 3 with template 3.0, checked.
fn read_grid(msg: &Msg<'_>, param: Param, s3: &[u8]) -> Result<Grid, Grib2Error> {
    if s3.len() < 14 {
        return Err(msg.format(format!(
            "section 3 has {} bytes; allowed: 72 for template 3.0",
            s3.len()
        )));
    }
    let template = be_u16(s3, 12);
    if template != 0 {
        let name = match template {
            1 => " (rotated latitude/longitude)",
            10 => " (Mercator)",
            20 => " (polar stereographic)",
            30 => " (Lambert conformal)",
            40 => " (Gaussian latitude/longitude)",
            50 => " (spherical harmonics)",
            _ => "",
        };
        return Err(Grib2Error::UnsupportedGrid {
            file: msg.file.to_string(),
            what: msg.label(param),
            template: format!("3.{template}{name}"),
        });
    }
    if s3[5] != 0 {
        return Err(Grib2Error::UnsupportedGrid {
            file: msg.file.to_string(),
            what: msg.label(param),
            template: "3.0 with a list of the number of points per row (a quasi-regular grid)"
                .into(),
        });
    }
    if s3.len() < 72 {
        return Err(msg.format(format!(
            "section 3 (template 3.0) has {} bytes; allowed: 72",
            s3.len()
        )));
    }
    let num_points = be_u32(s3, 6) as u64;
    let (ni, nj) = (be_u32(s3, 30) as u64, be_u32(s3, 34) as u64);
    let bad = |m: String| msg.format(format!("{}: grid (template 3.0): {m}", param.name()));
    if ni < 2 || nj < 2 {
        return Err(bad(format!("{ni} × {nj} points; allowed: at least 2 × 2")));
    }
    if ni * nj != num_points {
        return Err(bad(format!(
            "{ni} × {nj} points but {num_points} data points declared"
        )));
    }
    if ni * nj > MAX_GRIB2_VALUES {
        return Err(Grib2Error::TooLarge {
            file: msg.file.to_string(),
            what: format!(
                "{} (message {} at byte {}): a grid of {ni} × {nj} points",
                param.name(),
                msg.number,
                msg.offset
            ),
            budget: MAX_GRIB2_VALUES,
        });
    }
    let (basic, subdiv) = (be_u32(s3, 38), be_u32(s3, 42));
    let unit = if basic == 0 || basic == 0xffff_ffff {
        1e-6
    } else if subdiv == 0 || subdiv == 0xffff_ffff {
        return Err(bad(format!(
            "basic angle {basic} with {subdiv} subdivisions; allowed: a basic angle of 0 (micro-degrees) or subdivisions > 0"
        )));
    } else {
        basic as f64 / subdiv as f64
    };
    let la1 = sm_i32(s3, 46) as f64 * unit;
    let lo1 = sm_i32(s3, 50) as f64 * unit;
    let la2 = sm_i32(s3, 55) as f64 * unit;
    let lo2 = sm_i32(s3, 59) as f64 * unit;
    let mode = scanning_mode(s3);
    if mode & 0x0f != 0 {
        return Err(bad(format!(
            "scanning mode 0b{mode:08b}; allowed: bits 5–8 zero (no staggered or offset rows)"
        )));
    }
    let (i_neg, j_pos) = (mode & 0x80 != 0, mode & 0x40 != 0);
    if !(-90.0..=90.0).contains(&la1) || !(-90.0..=90.0).contains(&la2) {
        return Err(bad(format!(
            "latitudes {la1}° and {la2}°; allowed: within ±90°"
        )));
    }
    let (lat_s, lat_n) = if j_pos { (la1, la2) } else { (la2, la1) };
    if lat_n <= lat_s {
        return Err(bad(format!(
            "first latitude {la1}°, last {la2}°, scanning {}; allowed: latitudes increasing in the scanning direction",
            if j_pos { "south to north" } else { "north to south" }
        )));
    }
    let (lon_w, span) = if i_neg {
        (lo2, (lo1 - lo2).rem_euclid(360.0))
    } else {
        (lo1, (lo2 - lo1).rem_euclid(360.0))
    };
    if !lon_w.is_finite() || span <= 0.0 {
        return Err(bad(format!(
            "first longitude {lo1}°, last {lo2}°: no extent in longitude; allowed: distinct first and last longitudes"
        )));
    }
    let dlon = span / (ni - 1) as f64;
    let dlat = (lat_n - lat_s) / (nj - 1) as f64;
    let global = ni as f64 * dlon >= 360.0 - 1e-6 * ni as f64;
    if ni as f64 * dlon > 360.0 + 1e-6 * ni as f64 {
        return Err(bad(format!(
            "{ni} columns {dlon}° apart overlap round the parallel; allowed: at most 360° of longitude"
        )));
    }
    let lon_w = (lon_w + 180.0).rem_euclid(360.0) - 180.0;
    Ok(Grid {
        ni: ni as usize,
        nj: nj as usize,
        lat_s_deg: lat_s,
        dlat_deg: dlat,
        lon_w_deg: lon_w,
        dlon_deg: dlon,
        global,
    })
}

/// Sections 5–7 unpacked into `n` values (NaN where missing), after the
/// checks that keep the decoder within the bytes present.
fn unpack(
    msg: &Msg<'_>,
    param: Param,
    n: usize,
    s5: &[u8],
    s6: &[u8],
    s7: &[u8],
) -> Result<Vec<f32>, Grib2Error> {
    let unsupported = |template: String| Grib2Error::UnsupportedPacking {
        file: msg.file.to_string(),
        what: msg.label(param),
        template,
    };
    if s5.len() < 11 {
        return Err(msg.format(format!(
            "{}: section 5 has {} bytes; allowed: at least 11",
            param.name(),
            s5.len()
        )));
    }
    let encoded = be_u32(s5, 5) as usize;
    let template = be_u16(s5, 9);
    if !matches!(template, 0 | 2 | 3 | 41 | 42) {
        let name = match template {
            1 => " (matrix values)",
            4 => " (IEEE floating point)",
            40 => " (JPEG 2000)",
            50 | 51 => " (spectral)",
            61 => " (simple packing with logarithm pre-processing)",
            200 => " (run length)",
            _ => "",
        };
        return Err(unsupported(format!("5.{template}{name}")));
    }
    if s5.len() < 21 {
        return Err(msg.format(format!(
            "{}: section 5 has {} bytes; allowed: at least 21 for template 5.{template}",
            param.name(),
            s5.len()
        )));
    }
    let bits = s5[19] as usize;
    if bits > 32 {
        return Err(msg.format(format!(
            "{}: {bits} bits per value; allowed: at most 32",
            param.name()
        )));
    }
    if s6.len() < 6 {
        return Err(msg.format(format!(
            "{}: section 6 has {} bytes; allowed: at least 6",
            param.name(),
            s6.len()
        )));
    }
    match s6[5] {
        255 => {
            if encoded != n {
                return Err(msg.format(format!(
                    "{}: {encoded} values encoded for a grid of {n} points without a bitmap",
                    param.name()
                )));
            }
        }
        0 => {
            let need = 6 + n.div_ceil(8);
            if s6.len() < need {
                return Err(Grib2Error::Truncated {
                    file: msg.file.to_string(),
                    what: format!(
                        "the bitmap of {} (message {} at byte {})",
                        param.name(),
                        msg.number,
                        msg.offset
                    ),
                    expected: need as u64,
                    actual: s6.len() as u64,
                });
            }
            if encoded > n {
                return Err(msg.format(format!(
                    "{}: {encoded} values encoded for a grid of {n} points",
                    param.name()
                )));
            }
        }
        k => {
            return Err(unsupported(format!(
                "bitmap indicator {k} (code table 6.0; {}); allowed: 0 (a bitmap follows) or 255 (none)",
                if k == 254 {
                    "a bitmap defined earlier"
                } else {
                    "a predefined bitmap"
                }
            )))
        }
    }
    if template == 0 {
        let need = 5 + (encoded as u64 * bits as u64).div_ceil(8);
        if (s7.len() as u64) < need {
            return Err(Grib2Error::Truncated {
                file: msg.file.to_string(),
                what: format!(
                    "the data section of {} (message {} at byte {}), {encoded} values of {bits} bits",
                    param.name(),
                    msg.number,
                    msg.offset
                ),
                expected: need,
                actual: s7.len() as u64,
            });
        }
    }
    if matches!(template, 2 | 3) {
        check_complex(s5, &s7[5..], template, encoded, bits).map_err(|m| {
            msg.format(format!(
                "{}: complex packing (template 5.{template}): {m}",
                param.name()
            ))
        })?;
    }
    let decode_err = |e: grib::GribError| {
        let text = e
            .to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        msg.format(format!(
            "{}: the values cannot be unpacked (template 5.{template}): {text}",
            param.name()
        ))
    };
    let mut s5 = s5.to_vec();
    if template == 41 && bits == 0 {
        // A PNG field of 0 bits per value holds no image: every value is the
        // reference value, as in simple packing, whose octets 12–21 5.41
        // shares. The `grib` crate's PNG decoder gives the same values but
        // prints a warning of its own on standard error for this case, so the
        // field is handed to it as simple packing (template 5.0).
        s5[9] = 0;
        s5[10] = 0;
    }
    let decoder =
        grib::Grib2SubmessageDecoder::new(n, s5, s6.to_vec(), s7.to_vec()).map_err(decode_err)?;
    let values: Vec<f32> = decoder
        .dispatch()
        .map_err(decode_err)?
        .take(n + 1)
        .collect();
    if values.len() != n {
        return Err(msg.format(format!(
            "{}: {} values unpacked for a grid of {n} points",
            param.name(),
            values.len()
        )));
    }
    Ok(values)
}

/// `n` bits at bit `at` of `data` (big-endian), or `None` past its end.
fn bits_at(data: &[u8], at: u64, n: u32) -> Option<u64> {
    let mut v = 0u64;
    for k in 0..n as u64 {
        let bit = at + k;
        let byte = *data.get(usize::try_from(bit / 8).ok()?)?;
        v = (v << 1) | ((byte >> (7 - bit % 8)) & 1) as u64;
    }
    Some(v)
}

/// Checks the groups of complex packing (templates 5.2 and 5.3) against the
/// bytes present and the number of values before the decoder reads them:
/// every group width at most 29 bits, the group lengths adding up to the
/// number of values encoded, the groups' bits within the data section, and
/// for spatial differencing a bound on the reconstructed values that keeps
/// 64-bit arithmetic from overflowing.
fn check_complex(
    s5: &[u8],
    data: &[u8],
    template: u16,
    encoded: usize,
    bits: usize,
) -> Result<(), String> {
    let need = if template == 3 { 49 } else { 47 };
    if s5.len() < need {
        return Err(format!(
            "section 5 has {} bytes; allowed: at least {need}",
            s5.len()
        ));
    }
    let ng = be_u32(s5, 31) as u64;
    let (width_ref, width_bits) = (s5[35] as u64, s5[36] as u32);
    let (len_ref, len_inc, len_last, len_bits) = (
        be_u32(s5, 37) as u64,
        s5[41] as u64,
        be_u32(s5, 42) as u64,
        s5[46] as u32,
    );
    if bits > 29 || width_bits > 29 || len_bits > 32 {
        return Err(format!(
            "{bits} bits per group reference, {width_bits} per group width, {len_bits} per group length; allowed: at most 29, 29 and 32"
        ));
    }
    if ng == 0 || ng > encoded.max(1) as u64 {
        return Err(format!(
            "{ng} groups for {encoded} values; allowed: 1 to {encoded}"
        ));
    }
    let mut at = 0u64;
    let mut z_min_bits = 0u32;
    if template == 3 {
        let (order, octets) = (s5[47] as u64, s5[48] as u64);
        if !(1..=2).contains(&order) || !(1..=4).contains(&octets) || (encoded as u64) < order {
            return Err(format!(
                "spatial differencing of order {order} with {octets}-octet descriptors for {encoded} values; allowed: order 1 or 2, 1 to 4 octets"
            ));
        }
        let z = data
            .get(((order * octets) as usize)..((order + 1) * octets) as usize)
            .ok_or("the data section is shorter than its spatial differencing descriptors")?;
        let mag =
            z.iter().fold(0u64, |a, b| (a << 8) | *b as u64) & ((1u64 << (8 * octets - 1)) - 1);
        z_min_bits = 64 - mag.leading_zeros();
        if z_min_bits > 29 {
            return Err(format!(
                "the overall minimum of the differences has {z_min_bits} bits; allowed: at most 29"
            ));
        }
        at = (order + 1) * octets * 8;
    }
    let refs = at;
    let widths = refs + (ng * bits as u64).div_ceil(8) * 8;
    let lengths = widths + (ng * width_bits as u64).div_ceil(8) * 8;
    let values = lengths + (ng * len_bits as u64).div_ceil(8) * 8;
    let have = data.len() as u64 * 8;
    if values > have {
        return Err(format!(
            "the group descriptors of {ng} groups need {} bytes, the data section has {}",
            values.div_ceil(8),
            data.len()
        ));
    }
    let (mut total_len, mut total_bits, mut max_width) = (0u64, 0u64, 0u64);
    for g in 0..ng {
        let w = width_ref
            + bits_at(data, widths + g * width_bits as u64, width_bits).unwrap_or(u64::MAX / 4);
        let l = if g + 1 == ng {
            len_last
        } else {
            len_ref
                + len_inc
                    * bits_at(data, lengths + g * len_bits as u64, len_bits)
                        .unwrap_or(u64::MAX / 4 / 256)
        };
        if w > 29 {
            return Err(format!("group {g} is {w} bits wide; allowed: at most 29"));
        }
        max_width = max_width.max(w);
        total_len += l;
        total_bits += w * l;
        if total_len > encoded as u64 || values + total_bits > have {
            break;
        }
    }
    if total_len != encoded as u64 {
        return Err(format!(
            "the group lengths add up to {total_len}{} values, {encoded} are encoded",
            if total_len > encoded as u64 {
                " or more"
            } else {
                ""
            }
        ));
    }
    if values + total_bits > have {
        return Err(format!(
            "the groups need {} bytes, the data section has {}",
            (values + total_bits).div_ceil(8),
            data.len()
        ));
    }
    if template == 3 {
        // |difference| < 2^(m+1); order 2 sums them twice: |value| < n² 2^(m+1).
        let m = (bits as u32).max(max_width as u32).max(z_min_bits) + 2;
        let log_n = 64 - (encoded as u64).leading_zeros();
        if 2 * log_n + m > 62 {
            return Err(format!(
                "{encoded} values of up to {m} bits could overflow when the differences are summed; allowed: fewer values or narrower groups"
            ));
        }
    }
    Ok(())
}

/// The values in the reader's order (row 0 southernmost, west to east) from
/// the file's scanning order.
fn reorder(grid: &Grid, mode: u8, values: Vec<f32>) -> Vec<f32> {
    let (ni, nj) = (grid.ni, grid.nj);
    let (i_neg, j_pos, j_consecutive, alternate) = (
        mode & 0x80 != 0,
        mode & 0x40 != 0,
        mode & 0x20 != 0,
        mode & 0x10 != 0,
    );
    if !i_neg && j_pos && !j_consecutive && !alternate {
        return values;
    }
    let mut out = vec![f32::NAN; ni * nj];
    for (k, v) in values.into_iter().enumerate() {
        let (mut c, mut r) = if j_consecutive {
            (k / nj, k % nj)
        } else {
            (k % ni, k / ni)
        };
        if alternate {
            if j_consecutive && c % 2 == 1 {
                r = nj - 1 - r;
            } else if !j_consecutive && r % 2 == 1 {
                c = ni - 1 - c;
            }
        }
        let i = if i_neg { ni - 1 - c } else { c };
        let j = if j_pos { r } else { nj - 1 - r };
        out[j * ni + i] = v;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_days_round_trip() {
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2026, 7, 1), 20_635);
        for z in [-1000, 0, 20_635, 60_000] {
            let (y, m, d) = civil_from_days(z);
            assert_eq!(days_from_civil(y, m, d), z);
        }
    }

    /// Sections 5, 6 and 7 of a field of `n` values, all the reference value
    /// `r`, packed with `template` at 0 bits per value, no bitmap.
    fn zero_bit_sections(template: u16, n: u32, r: f32) -> (Vec<u8>, Vec<u8>, Vec<u8>) {
        let mut s5 = vec![0u8; 21];
        s5[..4].copy_from_slice(&21u32.to_be_bytes());
        s5[4] = 5;
        s5[5..9].copy_from_slice(&n.to_be_bytes());
        s5[9..11].copy_from_slice(&template.to_be_bytes());
        s5[11..15].copy_from_slice(&r.to_bits().to_be_bytes());
        // E = D = 0, 0 bits, floating-point values.
        let s6 = vec![0, 0, 0, 6, 6, 255];
        let s7 = vec![0, 0, 0, 5, 7];
        (s5, s6, s7)
    }

    #[test]
    fn a_zero_bit_png_field_is_its_reference_value_everywhere_as_simple_packing() {
        let msg = Msg {
            file: "f.grib2",
            number: 1,
            offset: 0,
            discipline: 0,
            ref_unix_s: 0,
        };
        for template in [0u16, 41] {
            let (s5, s6, s7) = zero_bit_sections(template, 6, 7.25);
            let v = unpack(&msg, Param::Ugrd, 6, &s5, &s6, &s7)
                .unwrap_or_else(|e| panic!("template 5.{template}: {e}"));
            assert_eq!(v, vec![7.25f32; 6], "template 5.{template}");
        }
    }

    #[test]
    fn sign_and_magnitude() {
        assert_eq!(sm_i32(&[0x80, 0, 0, 5], 0), -5);
        assert_eq!(sm_i32(&[0, 0, 0, 5], 0), 5);
        assert_eq!(sm_i8(0x81), -1);
    }

    #[test]
    fn every_scanning_order_comes_out_south_first_west_to_east() {
        let grid = Grid {
            ni: 3,
            nj: 2,
            lat_s_deg: 0.0,
            dlat_deg: 1.0,
            lon_w_deg: 0.0,
            dlon_deg: 1.0,
            global: false,
        };
        // Reader order: value = 10·j + i.
        let want = vec![0.0, 1.0, 2.0, 10.0, 11.0, 12.0];
        // Mode 0 (north to south, west to east, rows consecutive): rows j = 1, 0.
        assert_eq!(
            reorder(&grid, 0, vec![10.0, 11.0, 12.0, 0.0, 1.0, 2.0]),
            want
        );
        // 0x40: south to north.
        assert_eq!(reorder(&grid, 0x40, want.clone()), want);
        // 0x80 | 0x40: east to west, south to north.
        assert_eq!(
            reorder(&grid, 0xc0, vec![2.0, 1.0, 0.0, 12.0, 11.0, 10.0]),
            want
        );
        // 0x60: columns consecutive, south to north.
        assert_eq!(
            reorder(&grid, 0x60, vec![0.0, 10.0, 1.0, 11.0, 2.0, 12.0]),
            want
        );
        // 0x50: boustrophedon rows, south to north.
        assert_eq!(
            reorder(&grid, 0x50, vec![0.0, 1.0, 2.0, 12.0, 11.0, 10.0]),
            want
        );
    }
}
