//! Maxima of a node grid over square tiles: a one-level max pyramid that lets
//! a query "is z at or above the interpolated value here?" answer yes from a
//! small, cache-resident table when z clears the whole tile, without reading
//! the large grid. Used by the clearance and shadow maps; both answers are
//! exactly those of the full query (a bilinear or linear interpolation never
//! exceeds the largest of its nodes).

/// Tile edge in nodes.
pub const TILE_NODES: usize = 32;

/// How far inside its tiles' edges [nodes] a ball of
/// [`TileMaxima::ball_radius_at_or_above_m`] stays: far above the rounding
/// of grid coordinates (about 10⁻¹¹ nodes on the largest grids).
pub const BALL_SLACK_NODES: f64 = 1e-6;

/// How far above its tiles' maxima [m] a ball of
/// [`TileMaxima::ball_radius_at_or_above_m`] stays.
pub const BALL_SLACK_M: f64 = 1e-6;

/// Tile edge in nodes of the finer level, which only the certificates
/// ([`TileMaxima::ball_radius_at_or_above_m`]) read: a ball must clear the
/// tiles it lies in, and tiles a quarter as wide let it reach much nearer
/// to the terrain.
pub const FINE_TILE_NODES: usize = 8;

/// The largest value over each tile of a row-major `ni × nj` node grid, at
/// two tile sizes ([`TILE_NODES`] for the queries, [`FINE_TILE_NODES`] for the
/// certificates). A tile `(ti, tj)` of edge `T` covers nodes `ti·T ..= ti·T + T`
/// and `tj·T ..= tj·T + T` (one node of overlap, so that every cell `(i, j)`,
/// whose nodes are `i ..= i + 1` and `j ..= j + 1`, lies inside tile
/// `(i / T, j / T)`). The fine tiles also keep their least value, for
/// certificates that a point lies below a grid everywhere around it.
#[derive(Debug, Clone, PartialEq)]
pub struct TileMaxima {
    coarse: TileLevel,
    fine: TileLevel,
    /// The least value over each fine tile (−∞ when it holds a NaN), laid
    /// out as `fine.max_m`.
    fine_min_m: Vec<f32>,
}

/// One tile size's maxima.
#[derive(Debug, Clone, PartialEq)]
struct TileLevel {
    tile_nodes: usize,
    /// log₂ of `tile_nodes`: tile indices by shifts, not divisions.
    shift: u32,
    tiles_i: usize,
    tiles_j: usize,
    max_m: Vec<f32>,
}

impl TileLevel {
    fn new(ni: usize, nj: usize, tile_nodes: usize) -> Self {
        let tiles_i = ni.div_ceil(tile_nodes).max(1);
        let tiles_j = nj.div_ceil(tile_nodes).max(1);
        debug_assert!(tile_nodes.is_power_of_two());
        Self {
            tile_nodes,
            shift: tile_nodes.trailing_zeros(),
            tiles_i,
            tiles_j,
            max_m: vec![f32::NEG_INFINITY; tiles_i * tiles_j],
        }
    }

    /// The tile rows that hold node row `j`: one, or two where the row lies
    /// on a tile border (the overlap).
    fn tile_rows_holding(&self, j: usize) -> std::ops::RangeInclusive<usize> {
        let t = self.tile_nodes;
        let tj_hi = j / t;
        let tj_lo = if j.is_multiple_of(t) && j > 0 {
            tj_hi - 1
        } else {
            tj_hi
        };
        tj_lo..=tj_hi.min(self.tiles_j - 1)
    }

    /// The largest value [m] over the tiles holding cells `i_lo ..= i_hi` ×
    /// `j_lo ..= j_hi` (clipped to the table; +∞ when a tile holds a NaN).
    fn max_over_cells_m(&self, (i_lo, i_hi): (usize, usize), (j_lo, j_hi): (usize, usize)) -> f64 {
        let sh = self.shift;
        let ti_hi = (i_hi >> sh).min(self.tiles_i - 1);
        let ti_lo = (i_lo >> sh).min(ti_hi);
        let mut top = f32::NEG_INFINITY;
        for tj in j_lo >> sh..=(j_hi >> sh).min(self.tiles_j - 1) {
            for &m in &self.max_m[tj * self.tiles_i + ti_lo..=tj * self.tiles_i + ti_hi] {
                top = top.max(m);
            }
        }
        top as f64
    }

    /// A ball of this level (see [`TileMaxima::ball_radius_at_or_above_m`])
    /// and whether its radius is limited by the height above a tile block
    /// rather than by the block's edges, which ends the search.
    fn ball_radius_m(
        &self,
        (fx, fy): (f64, f64),
        z_m: f64,
        cell_size_m: f64,
        (ni, nj): (usize, usize),
    ) -> (f64, bool) {
        let (t, sh) = (self.tile_nodes, self.shift);
        let i = (fx as usize).min(ni - 2);
        let j = (fy as usize).min(nj - 2);
        let (ti, tj) = (i >> sh, j >> sh);
        let mut best = f64::NEG_INFINITY;
        for around in [0, 1] {
            let (ti_lo, ti_hi) = (ti.saturating_sub(around), ti + around);
            let (tj_lo, tj_hi) = (tj.saturating_sub(around), tj + around);
            // The cells `lo .. hi` (node coordinates) are those of the tiles.
            let (x_lo, x_hi) = (ti_lo * t, ((ti_hi + 1) * t).min(ni - 1));
            let (y_lo, y_hi) = (tj_lo * t, ((tj_hi + 1) * t).min(nj - 1));
            let top = self.max_over_cells_m((x_lo, x_hi - 1), (y_lo, y_hi - 1));
            if z_m < top {
                // The smaller block's maximum is at most the larger's.
                return (best, true);
            }
            let edge_nodes = (fx - x_lo as f64)
                .min(x_hi as f64 - fx)
                .min(fy - y_lo as f64)
                .min(y_hi as f64 - fy)
                - BALL_SLACK_NODES;
            let height_m = (z_m - top) * (1.0 - 1e-9) - BALL_SLACK_M;
            let edge_m = edge_nodes * cell_size_m * (1.0 - 1e-9);
            best = best.max(height_m.min(edge_m));
            if height_m <= edge_m {
                // Limited by the height: a larger block, whose maximum is at
                // least as high, seldom does better.
                return (best, true);
            }
        }
        (best, false)
    }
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
        let c = &self.coarse;
        let (ti, tj) = (i / TILE_NODES, j / TILE_NODES);
        ti < c.tiles_i && tj < c.tiles_j && z_m >= c.max_m[tj * c.tiles_i + ti] as f64
    }

    /// [`Self::is_at_or_above`] with the fine tile holding cell `(i, j)`,
    /// which lies inside the coarse one (its nodes `8t ..= 8t + 8` inside
    /// `32u ..= 32u + 32` for `u = ⌊t / 4⌋`), so that its maximum is at most
    /// the coarse tile's: true at least wherever the coarse test is, and
    /// more often where the grid varies within a coarse tile.
    #[inline]
    pub fn is_at_or_above_in_fine_tile(&self, i: usize, j: usize, z_m: f64) -> bool {
        let f = &self.fine;
        let (ti, tj) = (i >> f.shift, j >> f.shift);
        ti < f.tiles_i && tj < f.tiles_j && z_m >= f.max_m[tj * f.tiles_i + ti] as f64
    }

    /// The largest value [m] over the fine tiles holding cells `i_lo ..= i_hi`
    /// × `j_lo ..= j_hi` (clipped to the grid; +∞ when a tile holds a NaN):
    /// at least every node of those cells.
    pub fn max_over_cells_m(&self, i: (usize, usize), j: (usize, usize)) -> f64 {
        self.fine.max_over_cells_m(i, j)
    }

    /// The least value [m] over the fine tiles holding cells `i_lo ..= i_hi`
    /// × `j_lo ..= j_hi` (clipped to the grid; −∞ when a tile holds a NaN):
    /// at most every node of those cells.
    pub fn min_over_cells_m(
        &self,
        (i_lo, i_hi): (usize, usize),
        (j_lo, j_hi): (usize, usize),
    ) -> f64 {
        let f = &self.fine;
        let sh = f.shift;
        let ti_hi = (i_hi >> sh).min(f.tiles_i - 1);
        let ti_lo = (i_lo >> sh).min(ti_hi);
        let mut bottom = f32::INFINITY;
        for tj in j_lo >> sh..=(j_hi >> sh).min(f.tiles_j - 1) {
            for &m in &self.fine_min_m[tj * f.tiles_i + ti_lo..=tj * f.tiles_i + ti_hi] {
                bottom = bottom.min(m);
            }
        }
        bottom as f64
    }

    /// The radius r [m] of a ball around a point, at grid coordinates
    /// `(fx, fy)` [nodes] of this `ni × nj` grid whose nodes are
    /// `cell_size_m` [m] apart and at altitude `z_m` [m], such that every
    /// point of the ball is at or above every node of its cell (`(⌊fx⌋, ⌊fy⌋)`
    /// clamped to `ni − 2`, `nj − 2`, as the maps compute it), so that any
    /// interpolation there is at most the point's altitude. Negative when
    /// there is no such ball (NaN never gives one).
    ///
    /// Up to four candidates, in turn: the point's own tile and the 3 × 3
    /// tiles around it, fine tiles first; each gives the smaller of the
    /// height above its maximum and the distance to its edges, and the
    /// largest is returned. The search ends at the first candidate limited by
    /// its height (a larger block is seldom lower).
    /// All are shortened by a slack ([`BALL_SLACK_NODES`] in the plane,
    /// [`BALL_SLACK_M`] in height, and a relative 10⁻⁹) far above the
    /// rounding of the grid coordinates a caller computes for the ball's
    /// points.
    pub fn ball_radius_at_or_above_m(
        &self,
        at: (f64, f64),
        z_m: f64,
        cell_size_m: f64,
        grid: (usize, usize),
    ) -> f64 {
        let (fx, fy) = at;
        if !(fx >= 0.0 && fy >= 0.0 && z_m.is_finite()) || grid.0 < 2 || grid.1 < 2 {
            return f64::NEG_INFINITY;
        }
        let (fine, done) = self.fine.ball_radius_m(at, z_m, cell_size_m, grid);
        if done || fine.is_nan() || fine < 0.0 {
            return fine;
        }
        fine.max(self.coarse.ball_radius_m(at, z_m, cell_size_m, grid).0)
    }
}

/// [`TileMaxima`] of a grid given row by row, in any order (each row once):
/// the maxima of a grid that is never held whole, such as a shadow map's
/// lattice, whose columns a sweep produces one at a time.
#[derive(Debug, Clone)]
pub struct TileMaximaBuilder {
    ni: usize,
    maxima: TileMaxima,
    /// The maximum of each tile's span of the row being added, per level.
    row_max: [Vec<f32>; 2],
    /// The minimum of each fine tile's span of the row being added.
    row_min: Vec<f32>,
}

impl TileMaximaBuilder {
    /// A builder for a row-major grid of `ni` columns and `nj` rows, no row added yet.
    pub fn new(ni: usize, nj: usize) -> Self {
        let coarse = TileLevel::new(ni, nj, TILE_NODES);
        let fine = TileLevel::new(ni, nj, FINE_TILE_NODES);
        let fine_min_m = vec![f32::INFINITY; fine.max_m.len()];
        let row_max = [
            vec![f32::NEG_INFINITY; coarse.tiles_i],
            vec![f32::NEG_INFINITY; fine.tiles_i],
        ];
        let row_min = vec![f32::INFINITY; fine.tiles_i];
        Self {
            ni,
            maxima: TileMaxima {
                coarse,
                fine,
                fine_min_m,
            },
            row_max,
            row_min,
        }
    }

    /// Adds row `j` (its `ni` values [m]): the maximum of each fine tile's
    /// span of the row (`FINE_TILE_NODES + 1` nodes, NaN noted apart since
    /// `f32::max` skips it), each coarse span's as the maximum of the fine
    /// spans that make it up (a coarse span `32t ..= 32t + 32` is the union
    /// of the fine spans `32t + 8u ..= 32t + 8u + 8`, u = 0 … 3), then into
    /// the one or two tile rows of each level the row belongs to.
    pub fn add_row(&mut self, j: usize, row: &[f32]) {
        assert_eq!(row.len(), self.ni, "row of {} nodes", self.ni);
        let ni = self.ni;
        let [coarse_max, fine_max] = &mut self.row_max;
        // Eight nodes at a time (a loop the compiler vectorises), then the
        // node of overlap with the next span.
        let span_extremes = |span: &[f32]| {
            let mut top = f32::NEG_INFINITY;
            let mut bottom = f32::INFINITY;
            let mut nan = false;
            for &v in span {
                top = if v > top { v } else { top };
                bottom = if v < bottom { v } else { bottom };
                nan |= v.is_nan();
            }
            (top, bottom, nan)
        };
        for (ti, (m, least)) in fine_max.iter_mut().zip(&mut self.row_min).enumerate() {
            let lo = ti * FINE_TILE_NODES;
            let hi = (lo + FINE_TILE_NODES).min(ni - 1);
            let (top, bottom, nan) = match row.get(lo..lo + FINE_TILE_NODES + 1) {
                // A whole span: a fixed length the compiler unrolls.
                Some(span) => {
                    let span: &[f32; FINE_TILE_NODES + 1] = span.try_into().expect("length");
                    span_extremes(span)
                }
                None => span_extremes(&row[lo..=hi]),
            };
            // A NaN node makes its tile +∞ (and its least −∞): the tile then
            // always says "look closer".
            *m = if nan { f32::INFINITY } else { top };
            *least = if nan { f32::NEG_INFINITY } else { bottom };
        }
        const PER_COARSE: usize = TILE_NODES / FINE_TILE_NODES;
        for (ti, m) in coarse_max.iter_mut().enumerate() {
            let spans = &fine_max[ti * PER_COARSE..((ti + 1) * PER_COARSE).min(fine_max.len())];
            *m = spans.iter().fold(f32::NEG_INFINITY, |a, &v| a.max(v));
        }
        for (level, row_max) in [&mut self.maxima.coarse, &mut self.maxima.fine]
            .into_iter()
            .zip([&*coarse_max, &*fine_max])
        {
            let tiles_i = level.tiles_i;
            for tj in level.tile_rows_holding(j) {
                for (m, &r) in level.max_m[tj * tiles_i..(tj + 1) * tiles_i]
                    .iter_mut()
                    .zip(row_max.iter())
                {
                    *m = m.max(r);
                }
            }
        }
        let fine = &self.maxima.fine;
        let tiles_i = fine.tiles_i;
        for tj in fine.tile_rows_holding(j) {
            for (m, &r) in self.maxima.fine_min_m[tj * tiles_i..(tj + 1) * tiles_i]
                .iter_mut()
                .zip(self.row_min.iter())
            {
                // −∞ (a NaN's) stays: `f32::min` keeps the non-NaN operand.
                *m = m.min(r);
            }
        }
    }

    /// The maxima of the rows added.
    pub fn finish(self) -> TileMaxima {
        self.maxima
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Each tile's value is exactly the maximum over its nodes (`ti·T ..= ti·T + T`
    /// clipped to the grid, likewise in j), +∞ if one of them is NaN, and each
    /// fine tile's least value the minimum, −∞ if one is NaN: a brute-force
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
            let maxima = TileMaxima::of_grid(&values, ni, nj);
            for t in [&maxima.coarse, &maxima.fine] {
                let tn = t.tile_nodes;
                for tj in 0..t.tiles_j {
                    for ti in 0..t.tiles_i {
                        let mut want = f32::NEG_INFINITY;
                        for j in tj * tn..=(tj * tn + tn).min(nj - 1) {
                            for i in ti * tn..=(ti * tn + tn).min(ni - 1) {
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
                            "{ni}x{nj} tile ({ti}, {tj}) of {tn} nodes"
                        );
                    }
                }
            }
            let f = &maxima.fine;
            let tn = f.tile_nodes;
            for tj in 0..f.tiles_j {
                for ti in 0..f.tiles_i {
                    let mut want = f32::INFINITY;
                    for j in tj * tn..=(tj * tn + tn).min(nj - 1) {
                        for i in ti * tn..=(ti * tn + tn).min(ni - 1) {
                            let v = values[j * ni + i];
                            want = if v.is_nan() || want == f32::NEG_INFINITY {
                                f32::NEG_INFINITY
                            } else {
                                want.min(v)
                            };
                        }
                    }
                    assert_eq!(
                        maxima.fine_min_m[tj * f.tiles_i + ti],
                        want,
                        "{ni}x{nj} fine tile ({ti}, {tj}), least"
                    );
                    let cells = |t: usize, n: usize| (t * tn, (t * tn + tn - 1).min(n.max(2) - 2));
                    let ((i_lo, i_hi), (j_lo, j_hi)) = (cells(ti, ni), cells(tj, nj));
                    if i_lo > i_hi || j_lo > j_hi {
                        // A last tile of the border node alone holds no cell.
                        continue;
                    }
                    assert_eq!(
                        maxima.min_over_cells_m(cells(ti, ni), cells(tj, nj)),
                        want as f64,
                        "{ni}x{nj} fine tile ({ti}, {tj}) by its cells"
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
                    assert!(
                        !t.is_at_or_above_in_fine_tile(i, j, cell_max - 1e-3),
                        "({i}, {j}) in {ni}×{nj}, fine"
                    );
                    let z = rng.random_range(0.0..1000.0);
                    let coarse = t.is_at_or_above(i, j, z);
                    let fine = t.is_at_or_above_in_fine_tile(i, j, z);
                    if coarse || fine {
                        assert!(z >= cell_max);
                    }
                    assert!(fine || !coarse, "coarse yes, fine no at ({i}, {j})");
                }
            }
        }
    }

    /// A point on the sphere of radius `r` around `centre` (any units),
    /// uniform over its surface.
    pub(crate) fn point_on_sphere(rng: &mut ChaCha8Rng, centre: [f64; 3], r: f64) -> [f64; 3] {
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let c: f64 = rng.random_range(-1.0..=1.0);
        let s = (1.0 - c * c).sqrt();
        [
            centre[0] + r * s * a.cos(),
            centre[1] + r * s * a.sin(),
            centre[2] + r * c,
        ]
    }

    /// A test point of the ball of radius `r` around `centre`: on its
    /// surface ([`point_on_sphere`]) when `on_surface`, where a ball too wide
    /// first reaches the other answer, else inside it ([`point_in_ball`]).
    pub(crate) fn point_of_ball(
        rng: &mut ChaCha8Rng,
        centre: [f64; 3],
        r: f64,
        on_surface: bool,
    ) -> [f64; 3] {
        if on_surface {
            point_on_sphere(rng, centre, r)
        } else {
            point_in_ball(rng, centre, r)
        }
    }

    /// A point of the ball of radius `r` around `centre` (any units): a
    /// random direction, at a random distance or, one time in four, on the
    /// ball's surface.
    pub(crate) fn point_in_ball(rng: &mut ChaCha8Rng, centre: [f64; 3], r: f64) -> [f64; 3] {
        loop {
            let d: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..=1.0));
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if !(1e-3..=1.0).contains(&n) {
                continue;
            }
            let len = if rng.random_bool(0.25) {
                r
            } else {
                r * rng.random_range(0.0..=1.0)
            };
            return std::array::from_fn(|i| centre[i] + d[i] * len / n);
        }
    }

    /// The ball certificate: on seeded random smooth-and-rough grids, every
    /// point of a ball `ball_radius_at_or_above_m` gives is at or above
    /// every node of its cell, and balls do reach beyond one cell.
    #[test]
    fn every_point_of_a_certified_ball_is_above_its_cells_nodes() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let cell_m = 30.0;
        let mut wide = 0;
        for &(ni, nj) in &[(2, 2), (9, 40), (33, 33), (120, 77), (257, 130)] {
            let values: Vec<f32> = (0..ni * nj)
                .map(|n| {
                    let (i, j) = ((n % ni) as f64, (n / ni) as f64);
                    (400.0 * (i / 17.0).sin() * (j / 23.0).cos() + rng.random_range(0.0..30.0))
                        as f32
                })
                .collect();
            let t = TileMaxima::of_grid(&values, ni, nj);
            let cell_top = |i: usize, j: usize| {
                [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)]
                    .iter()
                    .map(|&(a, b)| values[b * ni + a] as f64)
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            for _ in 0..4000 {
                let fx = rng.random_range(0.0..=(ni - 1) as f64);
                let fy = rng.random_range(0.0..=(nj - 1) as f64);
                let z = rng.random_range(-450.0..700.0);
                let r = t.ball_radius_at_or_above_m((fx, fy), z, cell_m, (ni, nj));
                if r < 0.0 {
                    continue;
                }
                wide += usize::from(r > 2.0 * cell_m);
                for _ in 0..20 {
                    // The ball in metres, its plane coordinates in nodes.
                    let q = point_in_ball(&mut rng, [fx * cell_m, fy * cell_m, z], r);
                    let (qx, qy, qz) = (q[0] / cell_m, q[1] / cell_m, q[2]);
                    assert!(qx >= 0.0 && qy >= 0.0, "({qx}, {qy}) outside the grid");
                    let (i, j) = ((qx as usize).min(ni - 2), (qy as usize).min(nj - 2));
                    assert!(
                        qx <= (ni - 1) as f64 && qy <= (nj - 1) as f64 && qz >= cell_top(i, j),
                        "{ni}x{nj}: ({qx}, {qy}, {qz}) in the ball of radius {r} m around ({fx}, {fy}, {z})"
                    );
                }
            }
        }
        assert!(wide > 1000, "{wide} balls wider than two cells");
        // NaN and points below their cell give none.
        let t = TileMaxima::of_grid(&[0.0; 100], 10, 10);
        assert!(t.ball_radius_at_or_above_m((3.0, 3.0), f64::NAN, 1.0, (10, 10)) < 0.0);
        assert!(t.ball_radius_at_or_above_m((3.0, 3.0), -1.0, 1.0, (10, 10)) < 0.0);
        assert!(t.ball_radius_at_or_above_m((f64::NAN, 3.0), 5.0, 1.0, (10, 10)) < 0.0);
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
