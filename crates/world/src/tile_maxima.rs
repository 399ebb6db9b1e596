//! Maxima of a node grid over square tiles: a one-level max pyramid that lets
//! a query "is z at or above the interpolated value here?" answer yes from a
//! small, cache-resident table when z clears the whole tile, without reading
//! the large grid. Used by the clearance and shadow maps; both answers are
//! exactly those of the full query (a bilinear or linear interpolation never
//! exceeds the largest of its nodes).

/// Tile edge in nodes.
pub const TILE_NODES: usize = 32;

/// The largest value over each tile of a row-major `ni × nj` node grid, the
/// tile `(ti, tj)` covering nodes `ti·T ..= ti·T + T` and `tj·T ..= tj·T + T`
/// (one node of overlap, so that every cell `(i, j)`, whose nodes are
/// `i ..= i + 1` and `j ..= j + 1`, lies inside tile `(i / T, j / T)`).
#[derive(Debug, Clone, PartialEq)]
pub struct TileMaxima {
    tiles_i: usize,
    tiles_j: usize,
    max_m: Vec<f32>,
}

impl TileMaxima {
    /// Tile maxima of `values` [m], a row-major grid of `ni` columns and `nj` rows.
    pub fn of_grid(values: &[f32], ni: usize, nj: usize) -> TileMaxima {
        assert_eq!(values.len(), ni * nj, "grid of {ni} × {nj} nodes");
        let mut builder = TileMaximaBuilder::new(ni, nj);
        for j in 0..nj {
            builder.add_row(j, &values[j * ni..(j + 1) * ni]);
        }
        builder.finish()
    }

    /// True when `z_m` [m] is at or above every node of the tile holding cell
    /// `(i, j)`: then any interpolation inside that cell is at most `z_m`.
    /// False means only "look at the nodes".
    #[inline]
    pub fn is_at_or_above(&self, i: usize, j: usize, z_m: f64) -> bool {
        let (ti, tj) = (i / TILE_NODES, j / TILE_NODES);
        ti < self.tiles_i && tj < self.tiles_j && z_m >= self.max_m[tj * self.tiles_i + ti] as f64
    }
}

/// [`TileMaxima`] of a grid given row by row, in any order (each row once):
/// the maxima of a grid that is never held whole, such as a shadow map's
/// lattice, whose columns a sweep produces one at a time.
#[derive(Debug, Clone)]
pub struct TileMaximaBuilder {
    ni: usize,
    maxima: TileMaxima,
    /// The maximum of each tile's span of the row being added.
    row_max: Vec<f32>,
}

impl TileMaximaBuilder {
    /// A builder for a row-major grid of `ni` columns and `nj` rows, no row added yet.
    pub fn new(ni: usize, nj: usize) -> Self {
        let tiles_i = ni.div_ceil(TILE_NODES).max(1);
        let tiles_j = nj.div_ceil(TILE_NODES).max(1);
        Self {
            ni,
            maxima: TileMaxima {
                tiles_i,
                tiles_j,
                max_m: vec![f32::NEG_INFINITY; tiles_i * tiles_j],
            },
            row_max: vec![f32::NEG_INFINITY; tiles_i],
        }
    }

    /// Adds row `j` (its `ni` values [m]): the maximum of each tile's span of
    /// the row (NaN noted apart, since `f32::max` skips it), then into the one
    /// or two tile rows the row belongs to.
    pub fn add_row(&mut self, j: usize, row: &[f32]) {
        assert_eq!(row.len(), self.ni, "row of {} nodes", self.ni);
        let (tiles_i, tiles_j) = (self.maxima.tiles_i, self.maxima.tiles_j);
        for (ti, m) in self.row_max.iter_mut().enumerate() {
            let lo = ti * TILE_NODES;
            let hi = (lo + TILE_NODES).min(self.ni - 1);
            let span = &row[lo..=hi];
            let top = span.iter().fold(f32::NEG_INFINITY, |a, &v| a.max(v));
            // A NaN node makes its tile +∞: the tile then always says "look closer".
            *m = if span.iter().any(|v| v.is_nan()) {
                f32::INFINITY
            } else {
                top
            };
        }
        // A node on a tile border belongs to both tiles (the overlap).
        let tj_hi = j / TILE_NODES;
        let tj_lo = if j.is_multiple_of(TILE_NODES) && j > 0 {
            tj_hi - 1
        } else {
            tj_hi
        };
        for tj in tj_lo..=tj_hi.min(tiles_j - 1) {
            for (m, &r) in self.maxima.max_m[tj * tiles_i..(tj + 1) * tiles_i]
                .iter_mut()
                .zip(&self.row_max)
            {
                *m = m.max(r);
            }
        }
    }

    /// The maxima of the rows added.
    pub fn finish(self) -> TileMaxima {
        self.maxima
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Each tile's value is exactly the maximum over its nodes (`ti·T ..= ti·T + T`
    /// clipped to the grid, likewise in j), +∞ if one of them is NaN: a brute-force
    /// scan per tile, on random grids with NaNs sprinkled in, including sizes on and
    /// off the tile edge.
    #[test]
    fn tile_values_equal_a_brute_force_scan_of_each_tile() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for &(ni, nj) in &[
            (2, 2),
            (32, 32),
            (33, 33),
            (64, 65),
            (97, 31),
            (1, 5),
            (130, 3),
        ] {
            let values: Vec<f32> = (0..ni * nj)
                .map(|_| {
                    if rng.random_bool(0.002) {
                        f32::NAN
                    } else {
                        rng.random_range(-500.0..9000.0)
                    }
                })
                .collect();
            let t = TileMaxima::of_grid(&values, ni, nj);
            for tj in 0..t.tiles_j {
                for ti in 0..t.tiles_i {
                    let mut want = f32::NEG_INFINITY;
                    for j in tj * TILE_NODES..=(tj * TILE_NODES + TILE_NODES).min(nj - 1) {
                        for i in ti * TILE_NODES..=(ti * TILE_NODES + TILE_NODES).min(ni - 1) {
                            let v = values[j * ni + i];
                            want = if v.is_nan() || want == f32::INFINITY {
                                f32::INFINITY
                            } else {
                                want.max(v)
                            };
                        }
                    }
                    assert_eq!(
                        t.max_m[tj * t.tiles_i + ti],
                        want,
                        "{ni}x{nj} tile ({ti}, {tj})"
                    );
                }
            }
        }
    }

    /// Against a brute-force maximum over each cell's four nodes: whenever the
    /// tile says "at or above", the cell's nodes are all at most z.
    #[test]
    fn tile_answer_implies_every_node_of_the_cell_is_below() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for &(ni, nj) in &[(2, 2), (33, 33), (65, 40), (100, 7)] {
            let values: Vec<f32> = (0..ni * nj)
                .map(|_| rng.random_range(0.0..1000.0))
                .collect();
            let t = TileMaxima::of_grid(&values, ni, nj);
            for j in 0..nj - 1 {
                for i in 0..ni - 1 {
                    let cell_max = [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
                        .iter()
                        .map(|&(a, b)| values[b * ni + a] as f64)
                        .fold(f64::NEG_INFINITY, f64::max);
                    assert!(
                        !t.is_at_or_above(i, j, cell_max - 1e-3),
                        "({i}, {j}) in {ni}×{nj}"
                    );
                    let z = rng.random_range(0.0..1000.0);
                    if t.is_at_or_above(i, j, z) {
                        assert!(z >= cell_max);
                    }
                }
            }
        }
    }

    #[test]
    fn nan_nodes_never_let_a_query_through() {
        let mut values = vec![1.0f32; 40 * 40];
        values[5 * 40 + 5] = f32::NAN;
        let t = TileMaxima::of_grid(&values, 40, 40);
        assert!(!t.is_at_or_above(5, 5, 1e9));
        assert!(t.is_at_or_above(35, 35, 1.0));
    }
}
