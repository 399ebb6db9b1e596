//! Reading and writing height fields as ESRI ASCII grids (`.asc`).
//!
//! The format: a header of `key value` lines (`ncols`, `nrows`,
//! `xllcorner` or `xllcenter`, `yllcorner` or `yllcenter`, `cellsize`,
//! optionally `NODATA_value`), then `nrows` rows of `ncols` numbers, the
//! **northernmost row first**.
//!
//! Our node heights are treated as **cell centres**: a grid whose
//! south-west node is `(x0, y0)` has `xllcorner = x0 − c/2`,
//! `yllcorner = y0 − c/2` (or `xllcenter = x0`, `yllcenter = y0`).
//! The writer always writes the corner form and `NODATA_value -9999`.
//!
//! The reader accepts keys in any letter case and any order, refuses grids
//! of more than [`crate::MAX_GRID_NODES`] nodes before allocating,
//! refuses NODATA cells (naming the cell), truncated data, non-square
//! cells (`dx`/`dy`), and anything after the last row.

use std::io::{BufRead, BufReader, Read, Write};

use crate::error::{WorldError, MAX_GRID_NODES};
use crate::height_field::{validate_grid_dimensions, HeightField};

/// The NODATA value the writer declares.
pub const ESRI_NODATA_VALUE: f64 = -9999.0;

/// Writes `field` as an ESRI ASCII grid to `out` (rows north first, node
/// heights as cell centres; heights printed in the shortest form that reads
/// back to the same `f32`).
///
/// Fails with [`std::io::ErrorKind::InvalidData`] if a node height equals
/// the NODATA value −9999 m (it could not be read back), else only on I/O
/// errors.
pub fn write_esri_ascii(field: &HeightField, out: impl Write) -> std::io::Result<()> {
    write_esri_ascii_with_no_data(field, None, out)
}

/// [`write_esri_ascii`] with the nodes where `no_data` (row-major, one per
/// node, `true` without terrain data) holds written as the NODATA value
/// instead of their heights.
///
/// Fails with [`std::io::ErrorKind::InvalidInput`] if `no_data` has not one
/// entry per node, and as [`write_esri_ascii`] for a node with data at −9999 m.
pub fn write_esri_ascii_with_no_data(
    field: &HeightField,
    no_data: Option<&[bool]>,
    mut out: impl Write,
) -> std::io::Result<()> {
    let c = field.cell_size_m();
    let ncols = field.ncols();
    let heights = field.heights_m();
    if no_data.is_some_and(|m| m.len() != heights.len()) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!(
                "a no-data mask of {} entries for a grid of {} nodes",
                no_data.map_or(0, |m| m.len()),
                heights.len()
            ),
        ));
    }
    let has_data = |i: usize| no_data.is_none_or(|m| !m[i]);
    if let Some(i) =
        (0..heights.len()).find(|&i| has_data(i) && heights[i] as f64 == ESRI_NODATA_VALUE)
    {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "node (col {}, row {} from the south) has height {} m, the NODATA value of the ESRI ASCII format",
                i % ncols,
                i / ncols,
                ESRI_NODATA_VALUE
            ),
        ));
    }
    writeln!(out, "ncols {}", ncols)?;
    writeln!(out, "nrows {}", field.nrows())?;
    writeln!(out, "xllcorner {}", field.x0_m() - 0.5 * c)?;
    writeln!(out, "yllcorner {}", field.y0_m() - 0.5 * c)?;
    writeln!(out, "cellsize {}", c)?;
    writeln!(out, "NODATA_value {}", ESRI_NODATA_VALUE)?;
    let mut line = String::with_capacity(ncols * 8);
    for row in (0..field.nrows()).rev() {
        line.clear();
        for (col, h) in heights[row * ncols..(row + 1) * ncols].iter().enumerate() {
            if col > 0 {
                line.push(' ');
            }
            use std::fmt::Write as _;
            if has_data(row * ncols + col) {
                let _ = write!(line, "{}", h);
            } else {
                let _ = write!(line, "{}", ESRI_NODATA_VALUE);
            }
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

/// Splits a byte stream into whitespace-separated tokens without holding
/// the whole input in memory.
struct Tokens<R: BufRead> {
    reader: R,
    token: Vec<u8>,
}

impl<R: BufRead> Tokens<R> {
    /// The next token, `None` at the end of the input.
    fn next_token(&mut self) -> Result<Option<&str>, WorldError> {
        self.token.clear();
        loop {
            let buf = self.reader.fill_buf()?;
            if buf.is_empty() {
                break;
            }
            let mut used = 0;
            let mut done = false;
            for &b in buf {
                if b.is_ascii_whitespace() {
                    used += 1;
                    if !self.token.is_empty() {
                        done = true;
                        break;
                    }
                } else {
                    self.token.push(b);
                    used += 1;
                    if self.token.len() > 256 {
                        return Err(WorldError::EsriFormat(
                            "a token longer than 256 characters: this is not an ESRI ASCII grid"
                                .into(),
                        ));
                    }
                }
            }
            self.reader.consume(used);
            if done {
                break;
            }
        }
        if self.token.is_empty() {
            return Ok(None);
        }
        std::str::from_utf8(&self.token).map(Some).map_err(|_| {
            WorldError::EsriFormat(
                "a token that is not valid UTF-8: this is not an ESRI ASCII grid".into(),
            )
        })
    }
}

fn parse_header_count(key: &str, value: &str) -> Result<u64, WorldError> {
    value.parse::<u64>().map_err(|_| {
        WorldError::EsriFormat(format!(
            "header `{key}` must be a whole number of nodes (2 or more), got {value:?}"
        ))
    })
}

fn parse_header_real(key: &str, value: &str) -> Result<f64, WorldError> {
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(WorldError::EsriFormat(format!(
            "header `{key}` must be a finite number, got {value:?}"
        ))),
    }
}

/// Smallest cell size accepted [m].
pub const MIN_CELL_SIZE_M: f64 = 1e-3;
/// Largest cell size accepted [m].
pub const MAX_CELL_SIZE_M: f64 = 1e5;
/// Largest |coordinate| of any node [m] (10 000 km, which holds UTM northings).
pub const MAX_ABS_COORDINATE_M: f64 = 1e7;
/// Largest |height| of any node [m] (100 km).
pub const MAX_ABS_HEIGHT_M: f64 = 1e5;

/// A number for a message: scientific notation when very large or very small.
fn shown(x: f64) -> String {
    if x.is_finite() && x != 0.0 && !(1e-6..1e15).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The header of an ESRI ASCII grid, in node terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsriHeader {
    /// Node columns.
    pub ncols: usize,
    /// Node rows.
    pub nrows: usize,
    /// x of the south-west node (a cell centre) [m].
    pub x0_m: f64,
    /// y of the south-west node [m].
    pub y0_m: f64,
    /// Cell size [m].
    pub cell_size_m: f64,
    /// The NODATA value, if declared.
    pub nodata: Option<f64>,
}

/// Reads and checks the header only (nothing is allocated for the heights), so
/// that a caller can refuse a grid too large for its memory budget before
/// reading it.
pub fn read_esri_ascii_header(input: impl Read) -> Result<EsriHeader, WorldError> {
    let mut tokens = Tokens {
        reader: BufReader::new(input),
        token: Vec::new(),
    };
    let (h, _) = read_header(&mut tokens)?;
    check_metric_grid(h.x0_m, h.y0_m, h.cell_size_m, h.ncols, h.nrows)?;
    Ok(h)
}

/// The checks of a grid in metres: cell size within
/// [`MIN_CELL_SIZE_M`]..=[`MAX_CELL_SIZE_M`], every node within
/// ±[`MAX_ABS_COORDINATE_M`].
fn check_metric_grid(x0: f64, y0: f64, c: f64, nc: usize, nr: usize) -> Result<(), WorldError> {
    if !(MIN_CELL_SIZE_M..=MAX_CELL_SIZE_M).contains(&c) {
        return Err(WorldError::EsriFormat(format!(
            "header `cellsize` = {}: allowed: from {MIN_CELL_SIZE_M} to {MAX_CELL_SIZE_M} m",
            shown(c)
        )));
    }
    let x1 = x0 + (nc - 1) as f64 * c;
    let y1 = y0 + (nr - 1) as f64 * c;
    let lim = MAX_ABS_COORDINATE_M;
    if [x0, x1, y0, y1].iter().any(|v| v.is_nan() || v.abs() > lim) {
        return Err(WorldError::EsriFormat(format!(
            "the grid spans x from {} to {} m and y from {} to {} m: allowed: node coordinates within ±{lim} m",
            shown(x0),
            shown(x1),
            shown(y0),
            shown(y1)
        )));
    }
    Ok(())
}

/// The header, and the first height token.
fn read_header<R: BufRead>(tokens: &mut Tokens<R>) -> Result<(EsriHeader, String), WorldError> {
    let mut ncols: Option<u64> = None;
    let mut nrows: Option<u64> = None;
    let mut x_ll: Option<(f64, bool)> = None; // (value, is_corner)
    let mut y_ll: Option<(f64, bool)> = None;
    let mut cellsize: Option<f64> = None;
    let mut nodata: Option<f64> = None;
    // Header: `key value` pairs while the token starts with a letter.
    let first_value: String = loop {
        let key = match tokens.next_token()? {
            None => {
                return Err(WorldError::EsriFormat(
                    "the input ends inside the header (no height values)".into(),
                ))
            }
            Some(t) => t.to_owned(),
        };
        if !key.as_bytes()[0].is_ascii_alphabetic() {
            break key;
        }
        let lower = key.to_ascii_lowercase();
        let value = match tokens.next_token()? {
            None => {
                return Err(WorldError::EsriFormat(format!(
                    "header `{key}` has no value"
                )))
            }
            Some(v) => v.to_owned(),
        };
        let duplicate = || WorldError::EsriFormat(format!("header `{key}` appears more than once"));
        match lower.as_str() {
            "ncols" => {
                if ncols.replace(parse_header_count(&key, &value)?).is_some() {
                    return Err(duplicate());
                }
            }
            "nrows" => {
                if nrows.replace(parse_header_count(&key, &value)?).is_some() {
                    return Err(duplicate());
                }
            }
            "xllcorner" | "xllcenter" | "xllcentre" => {
                if x_ll.replace((parse_header_real(&key, &value)?, lower == "xllcorner")).is_some() {
                    return Err(WorldError::EsriFormat("more than one of xllcorner / xllcenter".into()));
                }
            }
            "yllcorner" | "yllcenter" | "yllcentre" => {
                if y_ll.replace((parse_header_real(&key, &value)?, lower == "yllcorner")).is_some() {
                    return Err(WorldError::EsriFormat("more than one of yllcorner / yllcenter".into()));
                }
            }
            "cellsize" => {
                let c = parse_header_real(&key, &value)?;
                if c <= 0.0 {
                    return Err(WorldError::EsriFormat(format!("header `cellsize` must be greater than 0, got {value}")));
                }
                if cellsize.replace(c).is_some() {
                    return Err(duplicate());
                }
            }
            "nodata_value" => {
                if nodata.replace(parse_header_real(&key, &value)?).is_some() {
                    return Err(duplicate());
                }
            }
            "dx" | "dy" | "xdim" | "ydim" => {
                return Err(WorldError::EsriFormat(format!(
                    "header `{key}`: non-square cells are not supported, only `cellsize`"
                )))
            }
            _ => {
                return Err(WorldError::EsriFormat(format!(
                    "unknown header key `{key}`; allowed: ncols, nrows, xllcorner/xllcenter, yllcorner/yllcenter, cellsize, NODATA_value"
                )))
            }
        }
    };
    let missing = |k: &str| WorldError::EsriFormat(format!("header `{k}` is missing"));
    let ncols = ncols.ok_or_else(|| missing("ncols"))?;
    let nrows = nrows.ok_or_else(|| missing("nrows"))?;
    let (x_ll, x_is_corner) = x_ll.ok_or_else(|| missing("xllcorner (or xllcenter)"))?;
    let (y_ll, y_is_corner) = y_ll.ok_or_else(|| missing("yllcorner (or yllcenter)"))?;
    let c = cellsize.ok_or_else(|| missing("cellsize"))?;
    // Refuse absurd sizes before allocating anything.
    validate_grid_dimensions(ncols, nrows)?;
    debug_assert!(ncols * nrows <= MAX_GRID_NODES);
    let (nc, nr) = (ncols as usize, nrows as usize);
    let x0 = if x_is_corner { x_ll + 0.5 * c } else { x_ll };
    let y0 = if y_is_corner { y_ll + 0.5 * c } else { y_ll };
    Ok((
        EsriHeader {
            ncols: nc,
            nrows: nr,
            x0_m: x0,
            y0_m: y0,
            cell_size_m: c,
            nodata,
        },
        first_value,
    ))
}

/// Reads an ESRI ASCII grid (see the module documentation for what is
/// accepted) into a [`HeightField`] whose nodes are the cell centres, in
/// metres: the header is checked as [`read_esri_ascii_header`] checks it
/// (cell size, coordinates); every height, in any grid, must lie within
/// ±[`MAX_ABS_HEIGHT_M`].
pub fn read_esri_ascii(input: impl Read) -> Result<HeightField, WorldError> {
    let g = read_esri_ascii_grid(
        input,
        &EsriReadOptions {
            allow_nodata: false,
            max_nodes: MAX_GRID_NODES,
            byte_len: None,
        },
    )?;
    check_metric_grid(g.x0, g.y0, g.cell_size, g.ncols, g.nrows)?;
    HeightField::new(g.x0, g.y0, g.cell_size, g.ncols, g.nrows, g.heights)
}

/// How [`read_esri_ascii_grid`] reads.
#[derive(Debug, Clone, Copy)]
pub struct EsriReadOptions {
    /// NODATA cells become NaN instead of an error.
    pub allow_nodata: bool,
    /// Largest ncols × nrows accepted (checked before allocating).
    pub max_nodes: u64,
    /// The input's length in bytes, when known: a header promising more
    /// values than could fit (each takes at least two bytes) is refused
    /// before allocating.
    pub byte_len: Option<u64>,
}

/// An ESRI ASCII grid as read: node `(col, row)` (row 0 southernmost) at
/// `(x0 + col·c, y0 + row·c)` in the grid's own units.
#[derive(Debug, Clone, PartialEq)]
pub struct EsriGrid {
    /// Centre of the south-west cell, x.
    pub x0: f64,
    /// Centre of the south-west cell, y.
    pub y0: f64,
    /// Cell size.
    pub cell_size: f64,
    /// Columns.
    pub ncols: usize,
    /// Rows.
    pub nrows: usize,
    /// Heights, row-major, row 0 southernmost; NaN for NODATA when allowed.
    pub heights: Vec<f32>,
}

/// Reads an ESRI ASCII grid with the given options.
pub fn read_esri_ascii_grid(
    input: impl Read,
    options: &EsriReadOptions,
) -> Result<EsriGrid, WorldError> {
    let mut tokens = Tokens {
        reader: BufReader::new(input),
        token: Vec::new(),
    };
    let (header, first_value) = read_header(&mut tokens)?;
    let (nc, nr, nodata) = (header.ncols, header.nrows, header.nodata);
    let (ncols, nrows) = (nc as u64, nr as u64);
    let (x0, y0, c) = (header.x0_m, header.y0_m, header.cell_size_m);
    if ncols * nrows > options.max_nodes {
        return Err(WorldError::GridTooLarge {
            ncols,
            nrows,
            max_nodes: options.max_nodes,
        });
    }
    if let Some(len) = options.byte_len {
        if ncols * nrows * 2 > len + 1 {
            return Err(WorldError::EsriFormat(format!(
                "truncated: the header promises {ncols} × {nrows} values, which need at least {} bytes, the file has {len}",
                ncols * nrows * 2 - 1
            )));
        }
    }
    let expected = nc * nr;
    let mut heights = vec![0f32; expected];
    let mut value = Some(first_value);
    for k in 0..expected {
        let token = match value.take() {
            Some(t) => t,
            None => match tokens.next_token()? {
                Some(t) => t.to_owned(),
                None => {
                    return Err(WorldError::EsriTruncated {
                        expected: expected as u64,
                        found: k as u64,
                    })
                }
            },
        };
        let (row_from_north, col) = (k / nc, k % nc);
        let v: f64 = token.parse().map_err(|_| {
            WorldError::EsriFormat(format!(
                "value {token:?} at data row {row_from_north} (0-based, from the north), column {col} is not a number"
            ))
        })?;
        let row_from_south = nr - 1 - row_from_north;
        if let Some(nd) = nodata {
            if v == nd && options.allow_nodata {
                heights[row_from_south * nc + col] = f32::NAN;
                continue;
            }
            if v == nd {
                return Err(WorldError::EsriNodataCell {
                    row_from_north,
                    col,
                    nodata: nd,
                });
            }
        }
        if !v.is_finite() {
            return Err(WorldError::EsriFormat(format!(
                "value {token:?} at data row {row_from_north} (0-based, from the north), column {col} is not finite"
            )));
        }
        if v.abs() > MAX_ABS_HEIGHT_M {
            return Err(WorldError::EsriFormat(format!(
                "value {token:?} at data row {row_from_north} (0-based, from the north), column {col}: allowed: a height within ±{MAX_ABS_HEIGHT_M} m"
            )));
        }
        heights[row_from_south * nc + col] = v as f32;
    }
    if let Some(extra) = tokens.next_token()? {
        return Err(WorldError::EsriFormat(format!(
            "unexpected {extra:?} after the {expected} height values the header promises"
        )));
    }
    Ok(EsriGrid {
        x0,
        y0,
        cell_size: c,
        ncols: nc,
        nrows: nr,
        heights,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_field() -> HeightField {
        HeightField::from_fn(1000.0, 2000.0, 50.0, 4, 3, |x, y| {
            (x - 1000.0) * 0.37 + (y - 2000.0) * 1.13 + 0.123_456
        })
        .unwrap()
    }

    #[test]
    fn round_trip_is_exact() {
        let field = sample_field();
        let mut bytes = Vec::new();
        write_esri_ascii(&field, &mut bytes).unwrap();
        let back = read_esri_ascii(bytes.as_slice()).unwrap();
        assert_eq!(back.ncols(), 4);
        assert_eq!(back.nrows(), 3);
        assert_eq!(back.cell_size_m(), 50.0);
        assert!((back.x0_m() - 1000.0).abs() < 1e-9 && (back.y0_m() - 2000.0).abs() < 1e-9);
        assert_eq!(back.heights_m(), field.heights_m());
    }

    #[test]
    fn header_and_row_order_follow_the_format() {
        let field = sample_field();
        let mut bytes = Vec::new();
        write_esri_ascii(&field, &mut bytes).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "ncols 4");
        assert_eq!(lines[1], "nrows 3");
        assert_eq!(lines[2], "xllcorner 975");
        assert_eq!(lines[3], "yllcorner 1975");
        assert_eq!(lines[4], "cellsize 50");
        assert_eq!(lines[5], "NODATA_value -9999");
        // First data row is the north row (row 2).
        let first: f32 = lines[6].split_whitespace().next().unwrap().parse().unwrap();
        assert_eq!(first, field.node_height_m(0, 2) as f32);
        assert_eq!(lines.len(), 6 + 3);
    }

    #[test]
    fn reads_center_variant_and_mixed_case_keys() {
        let text = "NCOLS 2\nNRows 2\nXLLCENTER 10\nyllCenter 20.5\nCellSize 5\n1 2\n3 4\n";
        let f = read_esri_ascii(text.as_bytes()).unwrap();
        assert_eq!((f.x0_m(), f.y0_m(), f.cell_size_m()), (10.0, 20.5, 5.0));
        // North row first: "1 2" is row 1.
        assert_eq!(f.node_height_m(0, 1), 1.0);
        assert_eq!(f.node_height_m(1, 0), 4.0);
    }

    /// Asserts that reading `text` fails with a message containing `needle`.
    #[track_caller]
    fn assert_refused_with(text: &str, needle: &str) {
        let e = read_esri_ascii(text.as_bytes()).unwrap_err().to_string();
        assert!(e.contains(needle), "{e:?} lacks {needle:?}");
    }

    #[test]
    fn refuses_nodata_cells_naming_the_position() {
        let text = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n1 2 3\n4 -9999 6\n";
        let e = read_esri_ascii(text.as_bytes()).unwrap_err();
        assert!(
            matches!(
                e,
                WorldError::EsriNodataCell {
                    row_from_north: 1,
                    col: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string().contains("data row 1") && e.to_string().contains("column 1"),
            "{e}"
        );
    }

    #[test]
    fn refuses_absurd_sizes_before_allocating() {
        let text = "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n";
        let e = read_esri_ascii(text.as_bytes()).unwrap_err();
        assert!(matches!(e, WorldError::GridTooLarge { .. }), "{e}");
        let text = "ncols 18446744073709551615\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n";
        assert!(matches!(
            read_esri_ascii(text.as_bytes()).unwrap_err(),
            WorldError::GridTooLarge { .. }
        ));
    }

    #[test]
    fn refuses_truncated_and_trailing_data() {
        let text = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3\n";
        let e = read_esri_ascii(text.as_bytes()).unwrap_err();
        assert!(
            matches!(
                e,
                WorldError::EsriTruncated {
                    expected: 4,
                    found: 3
                }
            ),
            "{e}"
        );
        let text = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4 5\n";
        assert_refused_with(text, "after the 4");
        let text = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n";
        assert!(matches!(
            read_esri_ascii(text.as_bytes()).unwrap_err(),
            WorldError::EsriFormat(_)
        ));
    }

    #[test]
    fn refuses_bad_headers() {
        let missing = "ncols 2\nnrows 2\nxllcorner 0\ncellsize 1\n1 2 3 4\n";
        assert_refused_with(missing, "yllcorner");
        let bad = "ncols 2.5\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4\n";
        assert_refused_with(bad, "whole number");
        let neg = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2 3 4\n";
        assert_refused_with(neg, "greater than 0");
        let dx = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ndx 1\n1 2 3 4\n";
        assert_refused_with(dx, "non-square");
        let small = "ncols 1\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n";
        assert!(matches!(
            read_esri_ascii(small.as_bytes()).unwrap_err(),
            WorldError::GridTooSmall { .. }
        ));
        let word = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 x 4\n";
        assert_refused_with(word, "not a number");
    }

    #[test]
    fn writer_refuses_a_height_equal_to_nodata() {
        let f = HeightField::new(0.0, 0.0, 1.0, 2, 2, vec![0.0, -9999.0, 0.0, 0.0]).unwrap();
        let e = write_esri_ascii(&f, Vec::new()).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidData);
    }

    /// Nodes without data are written as NODATA and read back as voids; the
    /// others keep their heights; a mask of the wrong size is refused.
    #[test]
    fn nodes_without_data_are_written_as_nodata() {
        let field = sample_field();
        // Row-major from the south: the south-west node and the north-east one.
        let mut mask = vec![false; 12];
        mask[0] = true;
        mask[11] = true;
        let mut bytes = Vec::new();
        write_esri_ascii_with_no_data(&field, Some(&mask), &mut bytes).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let rows: Vec<&str> = text.lines().skip(6).collect();
        // North first: the north-east node ends the first row, the south-west one starts the last.
        assert!(rows[0].ends_with(" -9999"), "{}", rows[0]);
        assert!(rows[2].starts_with("-9999 "), "{}", rows[2]);
        assert_eq!(rows.join("\n").matches("-9999").count(), 2, "{text}");
        let heights: Vec<&str> = rows[1].split(' ').collect();
        assert_eq!(heights[1], format!("{}", field.heights_m()[5]));
        let e = write_esri_ascii_with_no_data(&field, Some(&mask[..11]), Vec::new()).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        // A node without data may hold −9999 m: it is not written as a height.
        let f = HeightField::new(0.0, 0.0, 1.0, 2, 2, vec![0.0, -9999.0, 0.0, 0.0]).unwrap();
        write_esri_ascii_with_no_data(&f, Some(&[false, true, false, false]), Vec::new()).unwrap();
    }
}
