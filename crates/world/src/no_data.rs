//! Where the terrain grid has no terrain data (a DEM's nodata outside its
//! data region), as the part of the plane the flight space excludes.

use crate::height_field::HeightField;
use crate::tile_maxima::TileMaxima;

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
    /// Maxima over tiles of a node grid one node larger than the cells, a
    /// node +∞ where a cell around it is excluded and 0 elsewhere: a disc
    /// clear of every +∞ tile lies in cells that are allowed.
    excluded_tiles: TileMaxima,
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
        // Node (i, j) is a corner of cells (i − 1 ..= i, j − 1 ..= j).
        let mut corners = vec![0f32; nc * nr];
        for j in 0..nrc {
            for i in 0..ncc {
                if excluded[j * ncc + i] {
                    for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        corners[(j + dj) * nc + i + di] = f32::INFINITY;
                    }
                }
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
            excluded_tiles: TileMaxima::of_grid(&corners, nc, nr),
        }
    }

    /// The grid coordinates of `(x, y)` [m] in cells (the one computation
    /// that [`Self::allows`] and [`Self::allowed_radius_m`] share).
    fn grid_coordinates(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        (
            (x_m - self.x0_m) / self.cell_size_m,
            (y_m - self.y0_m) / self.cell_size_m,
        )
    }

    /// The cell holding `(x, y)` [m] (the last cell for points on the far
    /// edges), or `None` outside the grid.
    fn cell(&self, x_m: f64, y_m: f64) -> Option<usize> {
        let (gx, gy) = self.grid_coordinates(x_m, y_m);
        self.cell_at_grid(gx, gy)
    }

    /// The cell at grid coordinates `(gx, gy)` [cells]; `None` outside the grid.
    fn cell_at_grid(&self, gx: f64, gy: f64) -> Option<usize> {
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

    /// [`Self::allows`] with a certificate: `Some(r)` when `(x, y)` [m] is
    /// allowed, every point within `r` [m] of it (horizontally, so within a
    /// ball of that radius too) being allowed as well, by `allows`'s own
    /// answer; `r` is 0 outside the mask's cells, where nothing is known.
    /// `None` when it is not allowed. The disc lies in tiles of the mask's
    /// node grid with no corner of an excluded cell
    /// ([`TileMaxima::ball_radius_at_or_above_m`] over nodes that are +∞ at
    /// such corners and 0 elsewhere).
    pub fn allowed_radius_m(&self, x_m: f64, y_m: f64) -> Option<f64> {
        let (gx, gy) = self.grid_coordinates(x_m, y_m);
        let Some(k) = self.cell_at_grid(gx, gy) else {
            return Some(0.0);
        };
        if self.excluded[k] {
            return None;
        }
        let (nc, nr) = (self.ncols_cells + 1, self.nrows_cells + 1);
        // Any finite height clears a tile of zeros by far and no tile holding +∞.
        let r = self.excluded_tiles.ball_radius_at_or_above_m(
            (gx, gy),
            f64::MAX,
            self.cell_size_m,
            (nc, nr),
        );
        Some(r.max(0.0))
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

    /// The certificate: on seeded random masks (voids of a few nodes, with
    /// and without a margin), every point of a disc `allowed_radius_m`
    /// gives is allowed, the answer is `None` exactly where `allows` says
    /// no, and discs do reach across several cells.
    #[test]
    fn every_point_of_a_certified_allowed_disc_is_allowed() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
        let mut wide = 0;
        for case in 0..12 {
            let (nc, nr) = (40 + 7 * case, 30 + 5 * case);
            let c = 25.0;
            let f = HeightField::new(-300.0, 125.0, c, nc, nr, vec![0.0; nc * nr]).unwrap();
            let mut voids = vec![false; nc * nr];
            for _ in 0..(case % 4 + 1) {
                let (i, j) = (rng.random_range(0..nc), rng.random_range(0..nr));
                for dj in 0..rng.random_range(1..4) {
                    for di in 0..rng.random_range(1..4) {
                        if i + di < nc && j + dj < nr {
                            voids[(j + dj) * nc + i + di] = true;
                        }
                    }
                }
            }
            let mask = NoDataMask::new(&f, &voids, [0.0, 30.0, 80.0][case % 3]);
            let (x0, x1, y0, y1) = f.extent_m();
            for _ in 0..2000 {
                let (x, y) = (rng.random_range(x0..=x1), rng.random_range(y0..=y1));
                let certified = mask.allowed_radius_m(x, y);
                assert_eq!(certified.is_some(), mask.allows(x, y), "({x}, {y})");
                let Some(r) = certified else { continue };
                wide += usize::from(r > 3.0 * c);
                for _ in 0..20 {
                    let q = crate::tile_maxima::tests::point_in_ball(&mut rng, [x, y, 0.0], r);
                    assert!(
                        mask.allows(q[0], q[1]),
                        "({}, {}) in the disc of radius {r} m around ({x}, {y}), case {case}",
                        q[0],
                        q[1]
                    );
                }
            }
        }
        assert!(wide > 5000, "{wide} discs wider than three cells");
    }
}
