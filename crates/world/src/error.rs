//! Errors of the world layer.
//!
//! Every message names the offending value and what would have been allowed,
//! so that a caller can pass it on to a user unchanged.

use thiserror::Error;

/// Largest number of nodes a grid may have (200 million). Checked before any
/// allocation, so that a corrupt header or a typo in a cell size fails fast
/// instead of exhausting memory.
pub const MAX_GRID_NODES: u64 = 200_000_000;

/// What can go wrong when building or reading the world.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum WorldError {
    /// Fewer than two node columns or rows: bilinear interpolation needs a cell.
    #[error("a height field needs at least 2 columns and 2 rows of nodes, got ncols = {ncols}, nrows = {nrows}")]
    GridTooSmall {
        /// Node columns asked for.
        ncols: u64,
        /// Node rows asked for.
        nrows: u64,
    },
    /// More nodes than [`MAX_GRID_NODES`].
    #[error(
        "a grid of {ncols} × {nrows} nodes is too large: at most {max_nodes} nodes are allowed"
    )]
    GridTooLarge {
        /// Node columns asked for.
        ncols: u64,
        /// Node rows asked for.
        nrows: u64,
        /// The limit.
        max_nodes: u64,
    },
    /// Cell size not finite or not positive.
    #[error("cell size must be finite and greater than 0 m, got {cell_size_m} m")]
    InvalidCellSize {
        /// The cell size given [m].
        cell_size_m: f64,
    },
    /// Origin not finite.
    #[error("the south-west node must have finite coordinates, got x0 = {x0_m} m, y0 = {y0_m} m")]
    InvalidOrigin {
        /// x of the south-west node [m].
        x0_m: f64,
        /// y of the south-west node [m].
        y0_m: f64,
    },
    /// Number of heights differs from ncols × nrows.
    #[error("expected ncols × nrows = {expected} heights, got {actual}")]
    HeightCountMismatch {
        /// ncols × nrows.
        expected: u64,
        /// Length of the vector given.
        actual: u64,
    },
    /// A node height is NaN or infinite.
    #[error(
        "the height at node (col {col}, row {row} from the south) must be finite, got {value} m"
    )]
    NonFiniteHeight {
        /// Column of the node (0 = west).
        col: usize,
        /// Row of the node (0 = south).
        row: usize,
        /// The value found [m].
        value: f64,
    },
    /// A numeric parameter outside its allowed range.
    #[error("`{name}` = {value} is not allowed: {allowed}")]
    InvalidParameter {
        /// Name of the parameter (with its unit suffix).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What would have been allowed.
        allowed: &'static str,
    },
    /// A malformed ESRI ASCII grid header or value.
    #[error("ESRI ASCII grid: {0}")]
    EsriFormat(String),
    /// A NODATA cell in an ESRI ASCII grid: the terrain must be complete.
    #[error(
        "ESRI ASCII grid: cell at data row {row_from_north} (0-based, counted from the north), column {col} (0-based, from the west) \
         holds the NODATA value {nodata}; gaps in the terrain are not supported, fill them before use"
    )]
    EsriNodataCell {
        /// Data row, counted from the north (the first row of the file) [0-based].
        row_from_north: usize,
        /// Column, counted from the west [0-based].
        col: usize,
        /// The NODATA value of the header.
        nodata: f64,
    },
    /// Fewer values than ncols × nrows.
    #[error("ESRI ASCII grid is truncated: the header promises {expected} height values, found only {found}")]
    EsriTruncated {
        /// ncols × nrows.
        expected: u64,
        /// Values found.
        found: u64,
    },
    /// Reading failed.
    #[error("I/O error while reading the grid: {0}")]
    Io(#[from] std::io::Error),
}
