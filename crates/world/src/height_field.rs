//! A regular grid of terrain heights and its bilinear surface S.
//!
//! Nodes sit at `(x0 + col·c, y0 + row·c)`, `col < ncols`, `row < nrows`, with
//! `(x0, y0)` the **south-west** node, `c` the cell size, and heights stored
//! row-major with row 0 the southernmost. Heights are metres above sea level;
//! coordinates are the local ENU frame (x east, y north), metres.
//!
//! The surface S of the paper's eq. (3) is the bilinear interpolant of the
//! nodes over the node extent `[x0, x0 + (ncols−1)c] × [y0, y0 + (nrows−1)c]`;
//! outside that rectangle there is no terrain. Inside one cell, with local
//! coordinates `tx, ty ∈ [0, 1]`,
//!
//! ```text
//! h = h00 (1−tx)(1−ty) + h10 tx (1−ty) + h01 (1−tx) ty + h11 tx ty
//! ```
//!
//! which is linear along every grid line, so the maximum of S over a cell is
//! the largest of its four corners ([`HeightField::max_height_in_cell`]).

use crate::error::{WorldError, MAX_GRID_NODES};

/// A regular grid of node heights; its bilinear interpolant is the terrain
/// surface S.
#[derive(Clone, PartialEq)]
pub struct HeightField {
    x0_m: f64,
    y0_m: f64,
    cell_size_m: f64,
    ncols: usize,
    nrows: usize,
    heights_m: Vec<f32>,
    min_height_m: f64,
    max_height_m: f64,
}

// Debug shows dimensions, extent and height range (not the heights themselves).
summary_debug!(HeightField, |this| {
    ncols: this.ncols,
    nrows: this.nrows,
    cell_size_m: this.cell_size_m,
    extent_m: this.extent_m(),
    min_height_m: this.min_height_m,
    max_height_m: this.max_height_m,
});

/// Checks grid dimensions before anything is allocated.
pub(crate) fn validate_grid_dimensions(ncols: u64, nrows: u64) -> Result<(), WorldError> {
    if ncols < 2 || nrows < 2 {
        return Err(WorldError::GridTooSmall { ncols, nrows });
    }
    match ncols.checked_mul(nrows) {
        Some(n) if n <= MAX_GRID_NODES => Ok(()),
        _ => Err(WorldError::GridTooLarge {
            ncols,
            nrows,
            max_nodes: MAX_GRID_NODES,
        }),
    }
}

fn validate_geometry(x0_m: f64, y0_m: f64, cell_size_m: f64) -> Result<(), WorldError> {
    if !(cell_size_m.is_finite() && cell_size_m > 0.0) {
        return Err(WorldError::InvalidCellSize { cell_size_m });
    }
    if !(x0_m.is_finite() && y0_m.is_finite()) {
        return Err(WorldError::InvalidOrigin { x0_m, y0_m });
    }
    Ok(())
}

impl HeightField {
    /// A height field from its south-west node `(x0_m, y0_m)` [m], its cell
    /// size [m] and `ncols × nrows` node heights [m above sea level],
    /// row-major, row 0 southernmost.
    ///
    /// Errors: fewer than 2 columns or rows, more than
    /// [`MAX_GRID_NODES`] nodes, a cell size that is not finite and positive,
    /// a non-finite origin or height, or a length other than `ncols·nrows`.
    pub fn new(
        x0_m: f64,
        y0_m: f64,
        cell_size_m: f64,
        ncols: usize,
        nrows: usize,
        heights_m: Vec<f32>,
    ) -> Result<Self, WorldError> {
        validate_grid_dimensions(ncols as u64, nrows as u64)?;
        validate_geometry(x0_m, y0_m, cell_size_m)?;
        let expected = ncols * nrows;
        if heights_m.len() != expected {
            return Err(WorldError::HeightCountMismatch {
                expected: expected as u64,
                actual: heights_m.len() as u64,
            });
        }
        let mut min_height_m = f64::INFINITY;
        let mut max_height_m = f64::NEG_INFINITY;
        for (index, &h) in heights_m.iter().enumerate() {
            if !h.is_finite() {
                return Err(WorldError::NonFiniteHeight {
                    col: index % ncols,
                    row: index / ncols,
                    value: h as f64,
                });
            }
            min_height_m = min_height_m.min(h as f64);
            max_height_m = max_height_m.max(h as f64);
        }
        Ok(Self {
            x0_m,
            y0_m,
            cell_size_m,
            ncols,
            nrows,
            heights_m,
            min_height_m,
            max_height_m,
        })
    }

    /// A height field whose node `(col, row)` has the height
    /// `height_m(x, y)` at its coordinates (rounded to `f32`). Dimensions are
    /// checked before the heights are allocated.
    pub fn from_fn(
        x0_m: f64,
        y0_m: f64,
        cell_size_m: f64,
        ncols: usize,
        nrows: usize,
        mut height_m: impl FnMut(f64, f64) -> f64,
    ) -> Result<Self, WorldError> {
        validate_grid_dimensions(ncols as u64, nrows as u64)?;
        validate_geometry(x0_m, y0_m, cell_size_m)?;
        let mut heights = Vec::with_capacity(ncols * nrows);
        for row in 0..nrows {
            let y = y0_m + row as f64 * cell_size_m;
            for col in 0..ncols {
                heights.push(height_m(x0_m + col as f64 * cell_size_m, y) as f32);
            }
        }
        Self::new(x0_m, y0_m, cell_size_m, ncols, nrows, heights)
    }

    /// [`Self::from_fn`] on `threads` threads, each computing a band of whole
    /// rows with its own height function (made by `make`, so that each may
    /// keep what it learnt of its rows): the same heights, bit for bit,
    /// whatever the number of threads, as long as a node's height depends on
    /// its coordinates alone.
    pub fn from_fn_on_threads<F: FnMut(f64, f64) -> f64>(
        (x0_m, y0_m, cell_size_m): (f64, f64, f64),
        (ncols, nrows): (usize, usize),
        threads: usize,
        make: impl Fn() -> F + Sync,
    ) -> Result<Self, WorldError> {
        validate_grid_dimensions(ncols as u64, nrows as u64)?;
        validate_geometry(x0_m, y0_m, cell_size_m)?;
        let mut heights = vec![0.0f32; ncols * nrows];
        let rows_per_band = nrows.div_ceil(threads.max(1)).max(1);
        let fill = |first_row: usize, band: &mut [f32]| {
            let mut height_m = make();
            for (r, row_heights) in band.chunks_mut(ncols).enumerate() {
                let y = y0_m + (first_row + r) as f64 * cell_size_m;
                for (col, h) in row_heights.iter_mut().enumerate() {
                    *h = height_m(x0_m + col as f64 * cell_size_m, y) as f32;
                }
            }
        };
        std::thread::scope(|scope| {
            let mut bands = heights.chunks_mut(rows_per_band * ncols).enumerate();
            // The first band on this thread, the others each on its own.
            let first = bands.next();
            for (b, band) in bands {
                let fill = &fill;
                scope.spawn(move || fill(b * rows_per_band, band));
            }
            if let Some((_, band)) = first {
                fill(0, band);
            }
        });
        Self::new(x0_m, y0_m, cell_size_m, ncols, nrows, heights)
    }

    /// x of the south-west node (column 0) [m].
    pub fn x0_m(&self) -> f64 {
        self.x0_m
    }

    /// y of the south-west node (row 0) [m].
    pub fn y0_m(&self) -> f64 {
        self.y0_m
    }

    /// Distance between neighbouring nodes [m].
    pub fn cell_size_m(&self) -> f64 {
        self.cell_size_m
    }

    /// Number of node columns (west to east).
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Number of node rows (south to north).
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// All node heights [m], row-major, row 0 southernmost.
    pub fn heights_m(&self) -> &[f32] {
        &self.heights_m
    }

    /// x of node column `col` [m] (not bounds-checked: any `col` gives the
    /// coordinate of that grid line).
    pub fn node_x_m(&self, col: usize) -> f64 {
        self.x0_m + col as f64 * self.cell_size_m
    }

    /// y of node row `row` [m] (not bounds-checked, as [`Self::node_x_m`]).
    pub fn node_y_m(&self, row: usize) -> f64 {
        self.y0_m + row as f64 * self.cell_size_m
    }

    /// Height of node `(col, row)` [m]. Panics when the node does not exist.
    #[inline]
    pub fn node_height_m(&self, col: usize, row: usize) -> f64 {
        assert!(
            col < self.ncols && row < self.nrows,
            "node ({col}, {row}) outside a {}×{} grid",
            self.ncols,
            self.nrows
        );
        self.heights_m[row * self.ncols + col] as f64
    }

    /// Height of node `(col, row)` [m], `None` when it does not exist.
    pub fn node_height_checked_m(&self, col: usize, row: usize) -> Option<f64> {
        (col < self.ncols && row < self.nrows)
            .then(|| self.heights_m[row * self.ncols + col] as f64)
    }

    /// The node extent `(x_min, x_max, y_min, y_max)` [m]: where S exists.
    pub fn extent_m(&self) -> (f64, f64, f64, f64) {
        (
            self.x0_m,
            self.x0_m + (self.ncols - 1) as f64 * self.cell_size_m,
            self.y0_m,
            self.y0_m + (self.nrows - 1) as f64 * self.cell_size_m,
        )
    }

    /// True when `(x, y)` [m] lies in the node extent (boundary included;
    /// false for NaN).
    #[inline]
    pub fn contains_xy(&self, x_m: f64, y_m: f64) -> bool {
        let (x_min, x_max, y_min, y_max) = self.extent_m();
        x_m >= x_min && x_m <= x_max && y_m >= y_min && y_m <= y_max
    }

    /// Lowest node height [m].
    pub fn min_height_m(&self) -> f64 {
        self.min_height_m
    }

    /// Highest node height [m]; also the highest point of S.
    pub fn max_height_m(&self) -> f64 {
        self.max_height_m
    }

    /// The cell `(col, row)` (its south-west node) holding `(x, y)` [m] and
    /// the local coordinates `(tx, ty) ∈ [0, 1]²` inside it; points on the
    /// east or north edge of the extent belong to the last cell. `None`
    /// outside the node extent.
    #[inline]
    pub fn cell_and_local_coordinates(
        &self,
        x_m: f64,
        y_m: f64,
    ) -> Option<(usize, usize, f64, f64)> {
        if !self.contains_xy(x_m, y_m) {
            return None;
        }
        let fx = (x_m - self.x0_m) / self.cell_size_m;
        let fy = (y_m - self.y0_m) / self.cell_size_m;
        // `as` truncates toward zero and saturates below at 0 (and maps NaN to 0): for
        // every fx, the floor clamped at 0, without a call to `floor`.
        let col = (fx as usize).min(self.ncols - 2);
        let row = (fy as usize).min(self.nrows - 2);
        let tx = (fx - col as f64).clamp(0.0, 1.0);
        let ty = (fy - row as f64).clamp(0.0, 1.0);
        Some((col, row, tx, ty))
    }

    /// The four corner heights `[h00, h10, h01, h11]` [m] of cell `(col, row)`
    /// (south-west, south-east, north-west, north-east). Panics when the cell
    /// does not exist.
    #[inline]
    pub fn cell_corner_heights_m(&self, col: usize, row: usize) -> [f64; 4] {
        assert!(
            col + 1 < self.ncols && row + 1 < self.nrows,
            "cell ({col}, {row}) outside the grid"
        );
        let i = row * self.ncols + col;
        let n = self.ncols;
        [
            self.heights_m[i] as f64,
            self.heights_m[i + 1] as f64,
            self.heights_m[i + n] as f64,
            self.heights_m[i + n + 1] as f64,
        ]
    }

    /// Height of S [m] at `(x, y)` [m] by bilinear interpolation of the four
    /// nodes around it; `None` outside the node extent.
    #[inline]
    pub fn height_at_m(&self, x_m: f64, y_m: f64) -> Option<f64> {
        let (col, row, tx, ty) = self.cell_and_local_coordinates(x_m, y_m)?;
        let [h00, h10, h01, h11] = self.cell_corner_heights_m(col, row);
        Some(bilinear(h00, h10, h01, h11, tx, ty))
    }

    /// Height of S [m] at fractional grid coordinates `(gx, gy)` (node
    /// `(col, row)` is at `(col, row)`; `gx = (x − x0)/c`): no division, for
    /// inner loops that step in grid units. `None` outside `[0, ncols−1] ×
    /// [0, nrows−1]`.
    #[inline]
    pub fn height_at_grid_coordinates_m(&self, gx: f64, gy: f64) -> Option<f64> {
        if !(gx >= 0.0
            && gy >= 0.0
            && gx <= (self.ncols - 1) as f64
            && gy <= (self.nrows - 1) as f64)
        {
            return None;
        }
        let col = (gx as usize).min(self.ncols - 2);
        let row = (gy as usize).min(self.nrows - 2);
        let (tx, ty) = (gx - col as f64, gy - row as f64);
        let i = row * self.ncols + col;
        let h = &self.heights_m;
        let n = self.ncols;
        Some(bilinear(
            h[i] as f64,
            h[i + 1] as f64,
            h[i + n] as f64,
            h[i + n + 1] as f64,
            tx,
            ty,
        ))
    }

    /// Highest point of S over cell `(col, row)` [m]: the largest of its four
    /// corners (S is linear along the cell edges and has no interior
    /// maximum). Panics when the cell does not exist.
    pub fn max_height_in_cell(&self, col: usize, row: usize) -> f64 {
        let [a, b, c, d] = self.cell_corner_heights_m(col, row);
        a.max(b).max(c).max(d)
    }
}

/// Bilinear interpolation of corner values at local coordinates `(tx, ty)`.
#[inline]
pub(crate) fn bilinear(v00: f64, v10: f64, v01: f64, v11: f64, tx: f64, ty: f64) -> f64 {
    let south = v00 + (v10 - v00) * tx;
    let north = v01 + (v11 - v01) * tx;
    south + (north - south) * ty
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn small_field() -> HeightField {
        // 3 × 2 nodes, 10 m cells, SW node at (100, 200).
        HeightField::new(
            100.0,
            200.0,
            10.0,
            3,
            2,
            vec![0.0, 10.0, 20.0, 30.0, 40.0, 50.0],
        )
        .unwrap()
    }

    #[test]
    fn nodes_extent_and_orientation() {
        let f = small_field();
        assert_eq!(f.extent_m(), (100.0, 120.0, 200.0, 210.0));
        // Row 0 is south: node (col 0, row 1) is north-west.
        assert_eq!(f.node_height_m(0, 1), 30.0);
        assert_eq!(f.node_height_m(2, 0), 20.0);
        assert_eq!(f.height_at_m(100.0, 210.0), Some(30.0));
        assert_eq!(f.height_at_m(120.0, 200.0), Some(20.0));
        assert_eq!(f.min_height_m(), 0.0);
        assert_eq!(f.max_height_m(), 50.0);
        assert_eq!(f.max_height_in_cell(1, 0), 50.0);
        assert_eq!(f.node_height_checked_m(3, 0), None);
    }

    /// Bands of rows on any number of threads, more threads than rows
    /// included, give the heights of `from_fn` bit for bit, with a height
    /// function that keeps state per row (as the synthetic range's does).
    #[test]
    fn heights_on_threads_are_those_of_from_fn() {
        let height =
            |x: f64, y: f64| (x * 0.013).sin() * 900.0 + (y * 0.007).cos() * 450.0 + x * 1e-3;
        let single = HeightField::from_fn(-250.0, 125.5, 30.0, 37, 23, height).unwrap();
        for threads in [1, 2, 3, 7, 23, 64] {
            let banded =
                HeightField::from_fn_on_threads((-250.0, 125.5, 30.0), (37, 23), threads, || {
                    let mut row_y = f64::NAN;
                    move |x: f64, y: f64| {
                        if y.to_bits() != row_y.to_bits() {
                            row_y = y;
                        }
                        height(x, row_y)
                    }
                })
                .unwrap();
            assert_eq!(banded, single, "{threads} threads");
        }
        assert!(
            HeightField::from_fn_on_threads((0.0, 0.0, 0.0), (3, 3), 2, || |_, _| 0.0).is_err()
        );
    }

    #[test]
    fn bilinear_golden() {
        let f = small_field();
        // Cell (0,0): corners 0, 10, 30, 40; at tx = 0.25, ty = 0.5:
        // south 2.5, north 32.5, mean 17.5.
        assert!((f.height_at_m(102.5, 205.0).unwrap() - 17.5).abs() < 1e-12);
        // Cell centre of (1,0): (10 + 20 + 40 + 50) / 4 = 30.
        assert!((f.height_at_m(115.0, 205.0).unwrap() - 30.0).abs() < 1e-12);
    }

    #[test]
    fn outside_the_extent_is_none() {
        let f = small_field();
        assert_eq!(f.height_at_m(99.999, 205.0), None);
        assert_eq!(f.height_at_m(110.0, 210.001), None);
        assert_eq!(f.height_at_m(f64::NAN, 205.0), None);
        assert!(!f.contains_xy(f64::NAN, 205.0));
        assert!(f.contains_xy(120.0, 210.0));
    }

    #[test]
    fn constructor_refuses_bad_input_with_clear_messages() {
        let e = HeightField::new(0.0, 0.0, 10.0, 1, 5, vec![0.0; 5]).unwrap_err();
        assert!(e.to_string().contains("ncols = 1"), "{e}");
        let e = HeightField::new(0.0, 0.0, 0.0, 2, 2, vec![0.0; 4]).unwrap_err();
        assert!(e.to_string().contains("greater than 0"), "{e}");
        let e = HeightField::new(0.0, 0.0, f64::NAN, 2, 2, vec![0.0; 4]).unwrap_err();
        assert!(matches!(e, WorldError::InvalidCellSize { .. }));
        let e = HeightField::new(0.0, 0.0, 1.0, 2, 2, vec![0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("expected ncols × nrows = 4"), "{e}");
        let e = HeightField::new(0.0, 0.0, 1.0, 2, 2, vec![0.0, 0.0, f32::NAN, 0.0]).unwrap_err();
        assert!(e.to_string().contains("col 0, row 1"), "{e}");
        let e = HeightField::new(f64::INFINITY, 0.0, 1.0, 2, 2, vec![0.0; 4]).unwrap_err();
        assert!(matches!(e, WorldError::InvalidOrigin { .. }));
        let e = HeightField::from_fn(0.0, 0.0, 1.0, 100_000, 100_000, |_, _| 0.0).unwrap_err();
        assert!(matches!(e, WorldError::GridTooLarge { .. }), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            rng_seed: proptest::test_runner::RngSeed::Fixed(1),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]
        #[test]
        fn interpolant_matches_nodes_and_stays_within_cell_bounds(
            heights in proptest::collection::vec(-500.0f32..5000.0, 12),
            tx in 0.0f64..=1.0, ty in 0.0f64..=1.0,
        ) {
            let f = HeightField::new(-50.0, 30.0, 25.0, 4, 3, heights).unwrap();
            for row in 0..3 {
                for col in 0..4 {
                    let h = f.height_at_m(f.node_x_m(col), f.node_y_m(row)).unwrap();
                    prop_assert_eq!(h, f.node_height_m(col, row));
                }
            }
            for row in 0..2 {
                for col in 0..3 {
                    let x = f.node_x_m(col) + tx * 25.0;
                    let y = f.node_y_m(row) + ty * 25.0;
                    let h = f.height_at_m(x, y).unwrap();
                    let g = f.height_at_grid_coordinates_m(col as f64 + tx, row as f64 + ty).unwrap();
                    prop_assert!((g - h).abs() < 1e-9);
                    let [a, b, c, d] = f.cell_corner_heights_m(col, row);
                    prop_assert!(h <= f.max_height_in_cell(col, row) + 1e-9);
                    prop_assert!(h >= a.min(b).min(c).min(d) - 1e-9);
                }
            }
        }
    }
}
