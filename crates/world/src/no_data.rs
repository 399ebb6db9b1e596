//! Where the terrain grid has no terrain data (a DEM's nodata outside its
//! data region), as the part of the plane the flight space excludes.

use crate::height_field::HeightField;

/// The cells of a terrain grid over which nothing may be flown because the
/// terrain within `margin_m` of them is unknown: cell `(i, j)` (between nodes
/// `i, i + 1` and `j, j + 1`) is excluded when any node within
/// `⌈margin_m / c⌉` nodes of its corners, along each axis, has no data.
///
/// Why that keeps `margin_m` from unknown terrain: a point within
/// `margin_m` (horizontally) of a point of cell Q lies in a cell at most
/// `⌈margin_m / c⌉` cells from Q along each axis, whose corners are among
/// the nodes looked at. So a point of an allowed cell has known terrain
/// (the grid's surface over cells whose corners all have data, which bounds
/// the DEM's from above there) everywhere within `margin_m` of it, and
/// unknown terrain, whatever its height, at least `margin_m` away.
pub struct NoDataMask {
    x0_m: f64,
    y0_m: f64,
    cell_size_m: f64,
    ncols_cells: usize,
    nrows_cells: usize,
    excluded: Vec<bool>,
    /// Cells with a no-data corner (the area itself, without the margin).
    no_data_cells: Vec<bool>,
}

summary_debug!(NoDataMask, |this| {
    ncols_cells: this.ncols_cells,
    nrows_cells: this.nrows_cells,
    cell_size_m: this.cell_size_m,
    excluded_cells: this.excluded.iter().filter(|&&e| e).count(),
});

impl NoDataMask {
    /// The mask of `field` whose nodes `no_data_nodes` (row-major, `true`
    /// without data) have no data, keeping `margin_m` [m] from them.
    pub fn new(field: &HeightField, no_data_nodes: &[bool], margin_m: f64) -> NoDataMask {
        let (nc, nr) = (field.ncols(), field.nrows());
        assert_eq!(no_data_nodes.len(), nc * nr, "one flag per node");
        let c = field.cell_size_m();
        let r = if margin_m > 0.0 {
            (margin_m / c).ceil() as usize
        } else {
            0
        };
        // Prefix sums of no-data nodes: p[(j)(nc + 1) + i] counts nodes < i, < j.
        let w = nc + 1;
        let mut p = vec![0u32; w * (nr + 1)];
        for j in 0..nr {
            for i in 0..nc {
                p[(j + 1) * w + i + 1] = p[j * w + i + 1] + p[(j + 1) * w + i] - p[j * w + i]
                    + no_data_nodes[j * nc + i] as u32;
            }
        }
        // No-data nodes among columns i0..=i1, rows j0..=j1 (clipped to the grid).
        let count = |i0: usize, i1: usize, j0: usize, j1: usize| -> u32 {
            let (i1, j1) = (i1.min(nc - 1), j1.min(nr - 1));
            p[(j1 + 1) * w + i1 + 1] + p[j0 * w + i0] - p[j0 * w + i1 + 1] - p[(j1 + 1) * w + i0]
        };
        let (ncc, nrc) = (nc - 1, nr - 1);
        let mut excluded = Vec::with_capacity(ncc * nrc);
        let mut no_data_cells = Vec::with_capacity(ncc * nrc);
        for j in 0..nrc {
            for i in 0..ncc {
                excluded.push(
                    count(
                        i.saturating_sub(r),
                        i + 1 + r,
                        j.saturating_sub(r),
                        j + 1 + r,
                    ) > 0,
                );
                no_data_cells.push(count(i, i + 1, j, j + 1) > 0);
            }
        }
        NoDataMask {
            x0_m: field.x0_m(),
            y0_m: field.y0_m(),
            cell_size_m: c,
            ncols_cells: ncc,
            nrows_cells: nrc,
            excluded,
            no_data_cells,
        }
    }

    /// The cell holding `(x, y)` [m] (the last cell for points on the far
    /// edges), or `None` outside the grid.
    fn cell(&self, x_m: f64, y_m: f64) -> Option<usize> {
        let gx = (x_m - self.x0_m) / self.cell_size_m;
        let gy = (y_m - self.y0_m) / self.cell_size_m;
        let (mc, mr) = (self.ncols_cells as f64, self.nrows_cells as f64);
        if !(gx >= 0.0 && gy >= 0.0 && gx <= mc && gy <= mr) {
            return None;
        }
        let i = (gx as usize).min(self.ncols_cells - 1);
        let j = (gy as usize).min(self.nrows_cells - 1);
        Some(j * self.ncols_cells + i)
    }

    /// True where flight is allowed as far as terrain data goes: `(x, y)`
    /// [m] in a cell not excluded (points outside the grid are left to the
    /// flight space's other bounds).
    pub fn allows(&self, x_m: f64, y_m: f64) -> bool {
        self.cell(x_m, y_m).is_none_or(|k| !self.excluded[k])
    }

    /// True where `(x, y)` [m] lies in a cell with a corner without data
    /// (over the no-data area itself, the margin aside).
    pub fn over_no_data(&self, x_m: f64, y_m: f64) -> bool {
        self.cell(x_m, y_m).is_some_and(|k| self.no_data_cells[k])
    }

    /// Number of cells excluded (the no-data area and its margin).
    pub fn excluded_cells(&self) -> usize {
        self.excluded.iter().filter(|&&e| e).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6 × 5-node grid of 10 m cells with node (0, 0) without data: with no
    /// margin only cell (0, 0) is excluded; with a 15 m margin (⌈1.5⌉ = 2
    /// nodes) cell (i, j) looks at columns i − 2 … i + 3 and rows j − 2 … j + 3,
    /// which hold node (0, 0) for i ≤ 2 and j ≤ 2: 9 cells.
    #[test]
    fn margin_in_whole_nodes() {
        let f = HeightField::new(0.0, 0.0, 10.0, 6, 5, vec![0.0; 30]).unwrap();
        let mut m = vec![false; 30];
        m[0] = true;
        let a = NoDataMask::new(&f, &m, 0.0);
        assert!(!a.allows(5.0, 5.0) && a.allows(15.0, 5.0) && a.allows(5.0, 15.0));
        assert!(a.over_no_data(5.0, 5.0) && !a.over_no_data(15.0, 5.0));
        assert_eq!(a.excluded_cells(), 1);
        let b = NoDataMask::new(&f, &m, 15.0);
        assert!(!b.allows(25.0, 25.0), "cell (2, 2)");
        assert!(b.allows(35.0, 5.0), "cell (3, 0)");
        assert!(b.allows(5.0, 35.0), "cell (0, 3)");
        assert_eq!(b.excluded_cells(), 9);
        // Outside the grid: left to the other bounds.
        assert!(b.allows(-5.0, -5.0));
    }
}
