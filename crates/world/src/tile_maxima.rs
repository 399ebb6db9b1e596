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
        let tiles_i = ni.div_ceil(TILE_NODES).max(1);
        let tiles_j = nj.div_ceil(TILE_NODES).max(1);
        let mut max_m = vec![f32::NEG_INFINITY; tiles_i * tiles_j];
        for j in 0..nj {
            // A node on a tile border belongs to both tiles (the overlap).
            let tj_hi = j / TILE_NODES;
            let tj_lo = if j % TILE_NODES == 0 && j > 0 {
                tj_hi - 1
            } else {
                tj_hi
            };
            for i in 0..ni {
                let v = values[j * ni + i];
                let ti_hi = i / TILE_NODES;
                let ti_lo = if i % TILE_NODES == 0 && i > 0 {
                    ti_hi - 1
                } else {
                    ti_hi
                };
                for tj in tj_lo..=tj_hi.min(tiles_j - 1) {
                    for ti in ti_lo..=ti_hi.min(tiles_i - 1) {
                        let m = &mut max_m[tj * tiles_i + ti];
                        // NaN never becomes the maximum, so a NaN node makes the tile
                        // answer "look closer" only if it is the only value: see `is_at_or_above`.
                        if v > *m || v.is_nan() {
                            *m = if v.is_nan() { f32::INFINITY } else { v };
                        }
                    }
                }
            }
        }
        TileMaxima {
            tiles_i,
            tiles_j,
            max_m,
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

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
