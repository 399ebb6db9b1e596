//! Terrain shadow: the line-of-sight indicator `l` of eq. (4).
//!
//! # Lowest lit altitude
//!
//! For a sun at azimuth A (clockwise from north) and elevation e > 0, with
//! `u = (sin A, cos A)` the horizontal unit vector toward the sun, the ray
//! from `(p, z)` toward the sun is `(p + s u, z + s tan e)`, `s ≥ 0`. It
//! misses the surface iff `z ≥ L(p)`,
//!
//! ```text
//! L(p) = sup over s ≥ 0 of  h(p + s u) − s tan e
//! ```
//!
//! (s = 0 included: a point below the ground is not lit). Terrain exists only
//! over the field's node extent; rays leaving it are lit. A sun at or below
//! the horizon lights nothing. Splitting the ray after one step Δ gives the
//! exact recurrence
//!
//! ```text
//! L(p) = max( max_{0 ≤ s < Δ} h(p + s u) − s tan e ,  L(p + Δu) − Δ tan e ).
//! ```
//!
//! # Scheme: a sheared lattice of rays
//!
//! Let `a` be the grid axis along which u has the larger component (x if
//! `|sin A| ≥ |cos A|`, else y), `b` the other, `q = u_b/u_a` (|q| ≤ 1). The map
//! nodes are `(a0 + j c, b0 + (k + j q) c)` for grid columns j and integer
//! ray indices k: node (j, k) and node (j ± 1, k) lie on the same ray, one
//! column apart, at horizontal distance `Δ = c √(1 + q²)`. One sweep over
//! the columns from the sun's side evaluates the recurrence **exactly along
//! each ray** (no interpolation of upstream values, hence no numerical
//! diffusion however long the shadow): the first term is sampled at
//! `⌈4Δ/c⌉` equal steps (≤ c/4, as the brute force), the second is the stored
//! value of the next node of the same ray. O(cells · Δ/(c/4)) work; the
//! sweep holds a few columns of the lattice at a time and the map keeps
//! only the blocks it needs (see Cost).
//! Padding rows beyond the field edges keep every query's four nodes inside
//! the map; a padding node whose ray never meets the terrain stores the
//! clamped edge height so that interpolation stays tame.
//!
//! A query at p on ray coordinate η (between rays k and k+1) takes the
//! recurrence once more from the column on the sun's side of its lattice
//! cell, at along-ray distance δ ≤ Δ:
//!
//! ```text
//! L(p) ≈ max( h(p),  [(1−w) L(k) + w L(k+1)] − δ tan e )
//! ```
//!
//! with h(p) the bilinear surface (exact) and w the fraction of the way
//! from ray k to ray k+1 (perpendicular spacing ≤ c). Along the ray this is
//! exact both in a shadow and where the terrain itself is L (so shadow tips
//! are not smeared); only the across-ray interpolation and the terrain
//! between p and the sun-side column are approximated. O(1), no allocation.
//!
//! # Error
//!
//! * Sampling the first term at steps ≤ c/4 misses at most the rise of
//!   `h(p+su) − s tan e` inside one step: the node values are at most
//!   `(G + tan e)·c/8` below the true L, G the terrain slope (the brute force
//!   has the same bound).
//! * Across rays: L is G-Lipschitz (shift the ray), so interpolating between
//!   rays ≤ c apart errs by at most `G·c/√2`, only where L has a kink across
//!   the rays (the side edge of a shadow cast by a crest); where L is
//!   smooth the error is second order.
//! * The terrain between p and the sun-side column (< Δ ≤ c√2 away) enters
//!   only through h(p) and the column's value: a bump there that rises above
//!   both is missed (its own slope bounds this by G·Δ/2).
//!
//! All of these matter only near the shadow boundary `z = L`. The tests
//! measure the agreement with a brute-force ray march on 100 000 random
//! points and times (≥ 99.9 %; measured 99.98 %, 21 disagreements, all
//! within 10 m of the map's L) and check that every disagreement lies
//! within `G·c/√2 + (G + tan e)·c/8` of the map's L. Against a bisection of
//! the brute force (1 m steps) on a rough range at 50 m cells, `L_map − L`
//! has median |error| 0.4–0.5 m, p99 4.5–5 m, max 14–17 m, for elevations
//! 5°–45° (`cargo test -p solar-uav-world shadow_error_statistics --
//! --ignored --nocapture`).
//!
//! # Cost
//!
//! One map: O(cells), about 55 ms for 801 × 601 nodes and 2 s for
//! 3601 × 3601 (test profile, one core), plus one pass comparing the lattice
//! with the terrain (31 ms for 3080 × 3694 nodes, release). A query: one
//! bilinear height and two node values.
//!
//! Memory. The dense lattice, `4·(n_a)(n_b + 10)` bytes (2 MB for the
//! built-in range, 52 MB for a 3601² tile), is never held: the sweep hands
//! over one column at a time and the build keeps the 16 columns of the
//! block column being swept. The map keeps the lattice in blocks of 16 columns ×
//! 16 rays, and stores a block (1 KiB) only if some node's value differs,
//! bit for bit, from its *ground value*: the terrain's height at the node,
//! recomputed from the height field with the sweep's own arithmetic. The two
//! differ only where terrain toward the sun rises above the node's ray (in
//! and near shadows); every node of an unstored block is recomputed from
//! the field when read (two or three terrain nodes), so every answer is the
//! dense map's, bit for bit (tested on every lattice node and on random
//! queries). To the stored blocks add 4 B per block, 24 B per column and
//! the value tile table (4 B per 32 × 32 nodes; the terrain's tile table is
//! one per [`ShadowCache`], shared by its maps): a map with every block stored
//! would exceed the dense size by a few per cent, one over gentle terrain
//! under a high sun takes 2.1–2.6 % of it (test
//! `gentle_terrain_under_a_high_sun_stores_no_block`). Measured on the
//! 3080 × 3694-node SRTM-sized tile (`cargo run --release -p
//! solar-uav-setup --example dem_load_and_shadow --
//! out/bench-inputs/srtm_four_sites.toml 3`, its input written by the
//! `make_bench_inputs` example): the 60
//! maps of its 3 h midday mission (sun 79°–52°) store no block and take
//! 20 MiB in all, against 2613 MiB dense; with `8` (8 h, down to 2.5°)
//! 160 maps take 265 MiB, the map at 2.5° keeping 44 % of its blocks and
//! the one at 16° 0.1 %.
//!
//! # Time slices
//!
//! [`ShadowCache`] keeps one map per time slice (sun direction at the slice's
//! mid-time), built on first use behind a `OnceLock`, so planners on several
//! threads share them. The sun moves about 0.25° a minute, and the direction
//! used is that of a time at most half a slice away: for the mission layer's
//! 180 s slices, 90 s, about 0.4°. Caches made [`ShadowCache::sharing`] one
//! [`SharedShadowMaps`] (the plans of a sweep over start times) take each
//! map from it, one per sun direction, so a direction that several plans see
//! is swept once.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use crate::error::WorldError;
use crate::height_field::HeightField;
use crate::rounding::floor_by_cast;
use crate::tile_maxima::{TileMaxima, TileMaximaBuilder, FINE_TILE_NODES, TILE_NODES};

/// Extra ray rows stored beyond each field edge (in cells).
const PADDING_ROWS: i64 = 5;

/// Columns (j) per storage block of the lattice (a power of two).
const BLOCK_COLUMNS: usize = 16;
/// Rays (kk) per storage block of the lattice (a power of two).
const BLOCK_RAYS: usize = 16;
/// Nodes of one stored block, column-major (`(j % BLOCK_COLUMNS) · BLOCK_RAYS + kk % BLOCK_RAYS`).
const BLOCK_NODES: usize = BLOCK_COLUMNS * BLOCK_RAYS;
/// The slot of a block that is not stored: every node's value is its ground value.
const GROUND_LIT_BLOCK: u32 = u32::MAX;

/// One column j of the lattice.
#[derive(Clone, Copy, Debug)]
struct LatticeColumn {
    /// The ray index k of the column's first node (kk = 0).
    k_lo: i64,
    /// The row of the field's line `a = j` at or below that node's b (`k_lo + ⌊j q⌋`), for
    /// the ground value of a node (see `ground_node_value_m`).
    ground_row0: i64,
    /// The fraction `j q − ⌊j q⌋` of the way from that row to the next (the same for all
    /// nodes of the column).
    ground_w: f64,
}

/// The lowest lit altitude L(x, y) for one sun direction.
#[derive(Clone)]
pub struct LowestLitAltitudeMap {
    field: Arc<HeightField>,
    azimuth_rad: f64,
    elevation_rad: f64,
    sun_above_horizon: bool,
    primary_is_x: bool,
    inverse_cell_size: f64,
    na: usize,
    nk: usize,
    shear: f64,
    /// +1 when the sun is toward increasing a, −1 otherwise.
    sun_side: i64,
    /// `Δ tan e`: how much a ray rises over one column [m].
    drop_per_step_m: f64,
    /// Per column j: its lowest ray and where its nodes lie on the field's line `a = j`.
    columns: Vec<LatticeColumn>,
    /// The last row index of the field's lines `a = j` (nodes along b, minus one).
    nb_last: i64,
    /// Index steps in the field's heights from line `a = j` to `j + 1` and from row `r` to `r + 1`.
    stride_j: usize,
    stride_r: usize,
    /// Blocks per block column: `⌈nk / BLOCK_RAYS⌉`.
    blocks_per_column: usize,
    /// Per block (`(j / BLOCK_COLUMNS) · blocks_per_column + kk / BLOCK_RAYS`): the slot of its
    /// values in `block_values_m`, or `GROUND_LIT_BLOCK` when every node equals its ground value.
    block_slots: Vec<u32>,
    /// The stored blocks' node values, `BLOCK_NODES` per slot.
    block_values_m: Vec<f32>,
    /// Maxima of the node values over tiles (rays × columns).
    value_tiles: TileMaxima,
    /// Maxima of the terrain's nodes over tiles (one table shared by the maps of a cache).
    ground_tiles: Arc<TileMaxima>,
}

// Debug shows the sun direction and sizes (not the stored values).
summary_debug!(LowestLitAltitudeMap, |this| {
    azimuth_rad: this.azimuth_rad,
    elevation_rad: this.elevation_rad,
    sun_above_horizon: this.sun_above_horizon,
    memory_bytes: this.memory_bytes(),
});

/// `Ok` for a finite angle, else the error naming the parameter.
fn check_finite_angle(name: &'static str, value: f64) -> Result<(), WorldError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(WorldError::InvalidParameter {
            name,
            value,
            allowed: "a finite angle",
        })
    }
}

/// The sheared lattice of rays for one sun direction above the horizon
/// (module doc, "Scheme").
struct Lattice {
    /// True when a is the x axis.
    primary_is_x: bool,
    /// Grid lines along a (the lattice's columns) and nodes along b.
    na: usize,
    nb: usize,
    /// The last row index along b (`nb − 1`).
    nb_last: i64,
    /// Rays per column: `nb` plus the padding rows on both sides.
    nk: usize,
    /// `q = u_b / u_a`.
    shear: f64,
    /// σ: +1 when the sun is toward increasing a, −1 otherwise.
    sigma: i64,
    /// `Δ tan e`: how much a ray rises over one column [m].
    drop_per_step_m: f64,
    /// Samples of the terrain between two columns (`⌈4Δ/c⌉`, at least 4).
    substeps: usize,
    /// Per column j: the ray index k of its first node.
    k_lo: Vec<i64>,
}

impl Lattice {
    fn new(field: &HeightField, azimuth_rad: f64, elevation_rad: f64) -> Self {
        let (ux, uy) = horizontal_unit_vector_toward_sun(azimuth_rad);
        let primary_is_x = ux.abs() >= uy.abs();
        let (ua, ub) = if primary_is_x { (ux, uy) } else { (uy, ux) };
        let (na, nb) = if primary_is_x {
            (field.ncols(), field.nrows())
        } else {
            (field.nrows(), field.ncols())
        };
        let c = field.cell_size_m();
        let shear = ub / ua;
        let sigma: i64 = if ua > 0.0 { 1 } else { -1 };
        let step_m = c * (1.0 + shear * shear).sqrt();
        let drop_per_step_m = step_m * elevation_rad.tan();
        let substeps = ((4.0 * step_m / c).ceil() as usize).max(4);
        let nk = nb + 2 * PADDING_ROWS as usize;
        let k_lo: Vec<i64> = (0..na)
            .map(|j| (-(j as f64) * shear).floor() as i64 - PADDING_ROWS)
            .collect();
        Self {
            primary_is_x,
            na,
            nb,
            nb_last: (nb - 1) as i64,
            nk,
            shear,
            sigma,
            drop_per_step_m,
            substeps,
            k_lo,
        }
    }

    /// Where column j's own nodes lie on the field's line `a = j`: the phase
    /// `j q`, and its floor (a row offset) and fraction, as the sweep uses them.
    fn column_phase(&self, j: usize) -> (f64, i64, f64) {
        let here_phase = j as f64 * self.shear;
        let here_offset = here_phase.floor();
        (here_phase, here_offset as i64, here_phase - here_offset)
    }

    /// The map's per-column table: each column's first ray and the row and
    /// fraction of its nodes on the field's line `a = j`, as the sweep computes them.
    fn columns(&self) -> Vec<LatticeColumn> {
        (0..self.na)
            .map(|j| {
                let (_, here_offset, here_w) = self.column_phase(j);
                LatticeColumn {
                    k_lo: self.k_lo[j],
                    ground_row0: self.k_lo[j] + here_offset,
                    ground_w: here_w,
                }
            })
            .collect()
    }

    /// H_col(b) at integer row `row` plus fraction `w`, or None outside [0, nb − 1]
    /// (`col` holds one copy of its last node past the end).
    #[inline]
    fn lerp_column(&self, col: &[f64], row: i64, w: f64) -> Option<f64> {
        if row < 0 || row > self.nb_last || (row == self.nb_last && w > 0.0) {
            None
        } else {
            let r = row as usize;
            Some(col[r] + (col[r + 1] - col[r]) * w)
        }
    }

    /// The rays kk of column j whose node lies on the field: those for which
    /// `lerp_column` at the node's row `k_lo[j] + kk + ⌊j q⌋` and fraction is
    /// `Some` (the others are padding nodes).
    fn rays_on_field(&self, j: usize) -> std::ops::Range<usize> {
        let (_, here_off, here_w) = self.column_phase(j);
        let first_row = self.k_lo[j] + here_off;
        let row_max = if here_w > 0.0 {
            self.nb_last - 1
        } else {
            self.nb_last
        };
        let lo = (-first_row).clamp(0, self.nk as i64) as usize;
        let hi = (row_max - first_row + 1).clamp(0, self.nk as i64) as usize;
        lo..hi.max(lo)
    }
}

/// The sweep over the lattice's columns from the sun's side, evaluating the
/// recurrence of the module doc along each ray.
///
/// Every sample of the sweep lies between two grid columns (a = j and a = j ± 1), where
/// the bilinear surface is `(1 − f)·H_j(b) + f·H_{j±1}(b)` with `H_j` the linear
/// interpolation along column j. All nodes of a column share the sample's fractional b
/// position (`b = k + (j + σ f)·q` with k integer), so the weights are computed once per
/// column and sample, and the inner loop over the rays is a few multiply-adds.
struct Sweep<'a> {
    field: &'a HeightField,
    lattice: &'a Lattice,
    /// The terrain at the current column's nodes (s = 0), −∞ off the field:
    /// the node's ground value before it is stored as `f32`.
    ground: Vec<f64>,
    /// L of the previous column's nodes (the next node of each ray toward the sun).
    upstream: Vec<f64>,
    /// L of the current column's nodes, being computed.
    current: Vec<f64>,
    /// `H_j` along the current column and the previous one, each with one
    /// copy of its last node so that b = nb − 1 (w = 0) reads in range.
    col_here: Vec<f64>,
    col_sun: Vec<f64>,
    /// `H_j(r + 1) − H_j(r)` for every row r of `col_here` and `col_sun`, so that each
    /// interpolation is one multiply-add (the same difference the interpolation takes).
    step_here: Vec<f64>,
    step_sun: Vec<f64>,
    /// (f, row offset, w) of each sample between the columns, for the current column.
    samples: Vec<(f64, i64, f64)>,
    /// When the lattice's columns are the field's columns (a = x), which are
    /// strided in its row-major heights: the heights of `COLUMN_BLOCK`
    /// consecutive field columns starting at `block_start`, column-major, so
    /// that the rows are read a cache line at a time, not a node at a time.
    block: Vec<f32>,
    block_start: Option<usize>,
}

/// Field columns read together when the lattice's columns are the field's (a = x).
const COLUMN_BLOCK: usize = 16;

impl<'a> Sweep<'a> {
    fn new(field: &'a HeightField, lattice: &'a Lattice) -> Self {
        let (nb, nk) = (lattice.nb, lattice.nk);
        Self {
            field,
            lattice,
            ground: vec![f64::NEG_INFINITY; nk],
            upstream: vec![f64::NEG_INFINITY; nk],
            current: vec![f64::NEG_INFINITY; nk],
            col_here: Vec::with_capacity(nb + 1),
            col_sun: Vec::with_capacity(nb + 1),
            step_here: Vec::with_capacity(nb),
            step_sun: Vec::with_capacity(nb),
            samples: Vec::with_capacity(lattice.substeps),
            block: Vec::new(),
            block_start: None,
        }
    }

    /// Sweeps the columns from the sun's side, handing each to `take`: its
    /// index j, its `nk` node values as stored and, per node, whether that
    /// value differs bit for bit from the node's ground value
    /// (`LowestLitAltitudeMap::ground_node_value_m`).
    fn run(mut self, mut take: impl FnMut(usize, &[f32], &[bool])) {
        let (na, nk, sigma) = (self.lattice.na, self.lattice.nk, self.lattice.sigma);
        let mut values_m = vec![0f32; nk];
        let mut differs = vec![false; nk];
        for sweep in 0..na {
            let j = if sigma > 0 { na - 1 - sweep } else { sweep };
            std::mem::swap(&mut self.col_here, &mut self.col_sun);
            std::mem::swap(&mut self.step_here, &mut self.step_sun);
            self.load_column(j);
            self.take_terrain_at_nodes(j);
            if sweep > 0 {
                // The column on the sun's side exists (it was the previous sweep's).
                self.take_terrain_between_columns(j);
                self.take_upstream(j);
            }
            self.write_column(j, &mut values_m, &mut differs);
            take(j, &values_m, &differs);
            std::mem::swap(&mut self.upstream, &mut self.current);
        }
    }

    /// The dense node values (`na × nk`, column-major).
    #[cfg(test)]
    fn dense_values(self) -> Vec<f32> {
        let nk = self.lattice.nk;
        let mut dense = vec![0f32; self.lattice.na * nk];
        self.run(|j, values, _| dense[j * nk..(j + 1) * nk].copy_from_slice(values));
        dense
    }

    /// `col_here` = the heights along the field's line `a = j`.
    fn load_column(&mut self, j: usize) {
        let (field, nb) = (self.field, self.lattice.nb);
        let out = &mut self.col_here;
        out.clear();
        if self.lattice.primary_is_x {
            // Field column j: node j of every row, from the block of columns holding it.
            let start = j - j % COLUMN_BLOCK;
            let width = COLUMN_BLOCK.min(field.ncols() - start);
            if self.block_start != Some(start) {
                self.block.resize(width * nb, 0.0);
                for (r, row) in field.heights_m().chunks_exact(field.ncols()).enumerate() {
                    for (c, &h) in row[start..start + width].iter().enumerate() {
                        self.block[c * nb + r] = h;
                    }
                }
                self.block_start = Some(start);
            }
            let column = &self.block[(j - start) * nb..(j - start + 1) * nb];
            out.extend(column.iter().map(|&h| h as f64));
        } else {
            out.extend(
                field.heights_m()[j * nb..(j + 1) * nb]
                    .iter()
                    .map(|&h| h as f64),
            );
        }
        out.push(out[nb - 1]);
        self.step_here.clear();
        self.step_here
            .extend(self.col_here.windows(2).map(|pair| pair[1] - pair[0]));
    }

    /// `ground` and `current` = the terrain at each node of column j (s = 0),
    /// −∞ off the field: `lerp_column` at each node, as one straight loop
    /// over the nodes on the field.
    fn take_terrain_at_nodes(&mut self, j: usize) {
        let lattice = self.lattice;
        let (_, here_off, w) = lattice.column_phase(j);
        let on_field = lattice.rays_on_field(j);
        for values in [&mut self.ground, &mut self.current] {
            values[..on_field.start].fill(f64::NEG_INFINITY);
            values[on_field.end..].fill(f64::NEG_INFINITY);
        }
        if !on_field.is_empty() {
            let r0 = (lattice.k_lo[j] + on_field.start as i64 + here_off) as usize;
            let rows = &self.col_here[r0..r0 + on_field.len()];
            let steps = &self.step_here[r0..r0 + on_field.len()];
            // Both in one pass: the terrain is where the recurrence starts.
            for (((ground, current), &h), &dh) in self.ground[on_field.clone()]
                .iter_mut()
                .zip(&mut self.current[on_field])
                .zip(rows)
                .zip(steps)
            {
                *ground = h + dh * w;
                *current = *ground;
            }
        }
    }

    /// The first term of the recurrence: the terrain sampled between column
    /// j and the one on the sun's side, each sample's height less its rise.
    fn take_terrain_between_columns(&mut self, j: usize) {
        let lattice = self.lattice;
        let (nk, nb_last, substeps) = (lattice.nk, lattice.nb_last, lattice.substeps);
        let sun = lattice.sigma as f64;
        self.samples.clear();
        for i in 1..substeps {
            let f = i as f64 / substeps as f64;
            let phase = (j as f64 + sun * f) * lattice.shear;
            self.samples
                .push((f, phase.floor() as i64, phase - phase.floor()));
        }
        // Sample-major: for one sample (f, offset, w) the rows k + offset of consecutive rays
        // are consecutive, so each pass is a straight loop over slices (vectorisable). The
        // terms are the same as node by node and `max` is exact, so the values are too.
        let kj = lattice.k_lo[j];
        for &(f, offset, w) in &self.samples {
            // Rows where lerp_column is Some: 0 ≤ row < nb − 1, and row = nb − 1 when w = 0.
            let row_max = if w > 0.0 { nb_last - 1 } else { nb_last };
            let kk_lo = (-(kj + offset)).max(0);
            let kk_hi = (row_max - kj - offset).min(nk as i64 - 1);
            if kk_hi < kk_lo {
                continue;
            }
            let n = (kk_hi - kk_lo + 1) as usize;
            let r0 = (kj + kk_lo + offset) as usize;
            let out = &mut self.current[kk_lo as usize..kk_lo as usize + n];
            let fd = f * lattice.drop_per_step_m;
            take_samples(
                out,
                [&self.col_here[r0..r0 + n], &self.step_here[r0..r0 + n]],
                [&self.col_sun[r0..r0 + n], &self.step_sun[r0..r0 + n]],
                w,
                f,
                fd,
            );
        }
    }

    /// The second term of the recurrence: the next node of the same ray, in
    /// the column on the sun's side, less one column's rise.
    fn take_upstream(&mut self, j: usize) {
        let lattice = self.lattice;
        let nk = lattice.nk as i64;
        let shift = lattice.k_lo[j] - lattice.k_lo[(j as i64 + lattice.sigma) as usize];
        let lo = (-shift).max(0).min(nk) as usize;
        let hi = (nk - shift).clamp(0, nk) as usize;
        let from = (lo as i64 + shift) as usize;
        for (slot, &up) in self.current[lo..hi].iter_mut().zip(&self.upstream[from..]) {
            *slot = slot.max(up - lattice.drop_per_step_m);
        }
    }

    /// Column j's stored values: `current`, and for a padding node at least
    /// the clamped edge height, which keeps interpolation tame; and per node
    /// whether that value differs bit for bit from its ground value (the
    /// terrain at a node on the field, the clamped edge height at a padding
    /// node, both as `f32`: the arithmetic of `ground_node_value_m`).
    fn write_column(&self, j: usize, out: &mut [f32], differs: &mut [bool]) {
        let lattice = self.lattice;
        let on_field = lattice.rays_on_field(j);
        for kk in on_field.clone() {
            let v = self.current[kk] as f32;
            out[kk] = v;
            differs[kk] = v.to_bits() != (self.ground[kk] as f32).to_bits();
        }
        let nb_last = lattice.nb_last;
        let here_phase = lattice.column_phase(j).0;
        let kj = lattice.k_lo[j];
        for kk in (0..on_field.start).chain(on_field.end..lattice.nk) {
            let b = ((kj + kk as i64) as f64 + here_phase).clamp(0.0, nb_last as f64);
            let row = (b.floor() as i64).min(nb_last);
            let edge = lattice.lerp_column(&self.col_here, row, b - row as f64);
            let v = self.current[kk].max(edge.unwrap_or(f64::NEG_INFINITY)) as f32;
            out[kk] = v;
            // Without an edge height the ground value is NaN, which no value equals.
            differs[kk] = edge.is_none_or(|e| v.to_bits() != (e as f32).to_bits());
        }
    }
}

/// One sample of the sweep for consecutive rays: `out[i] = max(out[i], a + (b − a) f − fd)`
/// with `a`, `b` the column heights `h + Δh·w` on the node's column and the sun-side one
/// (`here`, `sun`: heights and row steps). The same IEEE operations in the same order on
/// every instruction set, so the AVX2 form (chosen at run time where the CPU has it)
/// gives the same bits as the portable one, only more lanes at once.
#[inline]
fn take_samples(out: &mut [f64], here: [&[f64]; 2], sun: [&[f64]; 2], w: f64, f: f64, fd: f64) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { take_samples_avx2(out, here, sun, w, f, fd) };
        }
    }
    take_samples_portable(out, here, sun, w, f, fd);
}

/// [`take_samples`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn take_samples_avx2(
    out: &mut [f64],
    here: [&[f64]; 2],
    sun: [&[f64]; 2],
    w: f64,
    f: f64,
    fd: f64,
) {
    take_samples_portable(out, here, sun, w, f, fd);
}

/// [`take_samples`] for any CPU.
#[inline(always)]
fn take_samples_portable(
    out: &mut [f64],
    [here_h, here_dh]: [&[f64]; 2],
    [sun_h, sun_dh]: [&[f64]; 2],
    w: f64,
    f: f64,
    fd: f64,
) {
    let n = out.len();
    let (here_h, here_dh, sun_h, sun_dh) = (&here_h[..n], &here_dh[..n], &sun_h[..n], &sun_dh[..n]);
    for i in 0..n {
        let a = here_h[i] + here_dh[i] * w;
        let b = sun_h[i] + sun_dh[i] * w;
        out[i] = out[i].max(a + (b - a) * f - fd);
    }
}

/// The sun's horizontal unit vector `(sin A, cos A)` (east, north).
#[inline]
pub fn horizontal_unit_vector_toward_sun(azimuth_rad: f64) -> (f64, f64) {
    (azimuth_rad.sin(), azimuth_rad.cos())
}

impl LowestLitAltitudeMap {
    /// A map in which nothing is lit (sun at or below the horizon).
    pub fn dark(field: Arc<HeightField>, azimuth_rad: f64, elevation_rad: f64) -> Self {
        Self {
            inverse_cell_size: 1.0 / field.cell_size_m(),
            field,
            azimuth_rad,
            elevation_rad,
            sun_above_horizon: false,
            primary_is_x: true,
            na: 0,
            nk: 0,
            shear: 0.0,
            sun_side: 1,
            drop_per_step_m: 0.0,
            columns: Vec::new(),
            nb_last: 0,
            stride_j: 0,
            stride_r: 0,
            blocks_per_column: 0,
            block_slots: Vec::new(),
            block_values_m: Vec::new(),
            value_tiles: TileMaxima::of_grid(&[], 0, 0),
            ground_tiles: Arc::new(TileMaxima::of_grid(&[], 0, 0)),
        }
    }

    /// Builds the map for the sun at `azimuth_rad` (clockwise from north)
    /// and `elevation_rad` (above the horizon) by one sweep (module doc).
    /// Elevation ≤ 0 gives a map where nothing is lit. Errors on
    /// non-finite angles.
    pub fn build(
        field: Arc<HeightField>,
        azimuth_rad: f64,
        elevation_rad: f64,
    ) -> Result<Self, WorldError> {
        let ground_tiles = terrain_tile_maxima(&field);
        Self::build_with_ground_tiles(field, ground_tiles, azimuth_rad, elevation_rad)
    }

    /// [`Self::build`] with the terrain's tile maxima already made (they are
    /// the same for every sun, so a [`ShadowCache`] shares one table).
    ///
    /// The sweep hands over one column at a time; the map keeps the column's
    /// values until its block column (`BLOCK_COLUMNS` columns) is complete,
    /// then stores the blocks in which some node differs from its ground
    /// value, so the dense lattice is never held.
    fn build_with_ground_tiles(
        field: Arc<HeightField>,
        ground_tiles: Arc<TileMaxima>,
        azimuth_rad: f64,
        elevation_rad: f64,
    ) -> Result<Self, WorldError> {
        check_finite_angle("azimuth_rad", azimuth_rad)?;
        check_finite_angle("elevation_rad", elevation_rad)?;
        if elevation_rad <= 0.0 {
            return Ok(Self::dark(field, azimuth_rad, elevation_rad));
        }
        let lattice = Lattice::new(&field, azimuth_rad, elevation_rad);
        let (na, nk) = (lattice.na, lattice.nk);
        let blocks_per_column = nk.div_ceil(BLOCK_RAYS);
        let mut block_slots =
            vec![GROUND_LIT_BLOCK; na.div_ceil(BLOCK_COLUMNS) * blocks_per_column];
        let mut block_values_m: Vec<f32> = Vec::new();
        let mut value_tiles = TileMaximaBuilder::new(nk, na);
        // The block column being swept: its columns' values and, per block, whether some
        // node differs from its ground value.
        let mut pending_m = vec![0f32; BLOCK_COLUMNS * nk];
        let mut pending_differs = vec![false; blocks_per_column];
        let mut pending_columns = 0;
        Sweep::new(&field, &lattice).run(|j, values, differs| {
            value_tiles.add_row(j, values);
            pending_m[(j % BLOCK_COLUMNS) * nk..][..nk].copy_from_slice(values);
            for (bk, d) in pending_differs.iter_mut().enumerate() {
                let rays = bk * BLOCK_RAYS..((bk + 1) * BLOCK_RAYS).min(nk);
                *d |= differs[rays].contains(&true);
            }
            pending_columns += 1;
            // The sweep takes a block column's columns one after another.
            let bj = j / BLOCK_COLUMNS;
            let width = BLOCK_COLUMNS.min(na - bj * BLOCK_COLUMNS);
            if pending_columns == width {
                for (bk, d) in pending_differs.iter_mut().enumerate() {
                    if std::mem::take(d) {
                        // At most na·nk / BLOCK_NODES blocks (MAX_GRID_NODES bounds the
                        // field), far below u32::MAX, the marker of a block not stored.
                        block_slots[bj * blocks_per_column + bk] =
                            (block_values_m.len() / BLOCK_NODES) as u32;
                        let rays = bk * BLOCK_RAYS..((bk + 1) * BLOCK_RAYS).min(nk);
                        let at = block_values_m.len();
                        block_values_m.resize(at + BLOCK_NODES, 0.0);
                        for jj in 0..width {
                            block_values_m[at + jj * BLOCK_RAYS..][..rays.len()].copy_from_slice(
                                &pending_m[jj * nk + rays.start..jj * nk + rays.end],
                            );
                        }
                    }
                }
                pending_columns = 0;
            }
        });
        block_values_m.shrink_to_fit();
        let columns = lattice.columns();
        let (stride_j, stride_r) = if lattice.primary_is_x {
            (1, field.ncols())
        } else {
            (field.ncols(), 1)
        };
        let inverse_cell_size = 1.0 / field.cell_size_m();
        Ok(Self {
            field,
            azimuth_rad,
            elevation_rad,
            sun_above_horizon: true,
            primary_is_x: lattice.primary_is_x,
            inverse_cell_size,
            na,
            nk,
            shear: lattice.shear,
            sun_side: lattice.sigma,
            drop_per_step_m: lattice.drop_per_step_m,
            columns,
            nb_last: lattice.nb_last,
            stride_j,
            stride_r,
            blocks_per_column,
            block_slots,
            block_values_m,
            value_tiles: value_tiles.finish(),
            ground_tiles,
        })
    }

    /// [`Self::build`], also returning the dense node values of the sweep
    /// (`na × nk`, column-major; empty for a dark map), from a second sweep.
    #[cfg(test)]
    fn build_with_dense_values(
        field: Arc<HeightField>,
        azimuth_rad: f64,
        elevation_rad: f64,
    ) -> Result<(Self, Vec<f32>), WorldError> {
        let map = Self::build(field.clone(), azimuth_rad, elevation_rad)?;
        if !map.sun_above_horizon {
            return Ok((map, Vec::new()));
        }
        let lattice = Lattice::new(&field, azimuth_rad, elevation_rad);
        let dense = Sweep::new(&field, &lattice).dense_values();
        Ok((map, dense))
    }

    /// Keeps the blocks of `dense` (`na × nk` node values, column-major) in
    /// which some node's value differs, bit for bit, from its ground value
    /// (`ground_node_value_m`); the others are not stored. Reading a node
    /// through `node_value_m` then gives exactly `dense`'s value. The
    /// reference that the build's streaming choice of blocks is tested against.
    #[cfg(test)]
    fn store_blocks(&mut self, dense: &[f32]) {
        let (na, nk) = (self.na, self.nk);
        let blocks_j = na.div_ceil(BLOCK_COLUMNS);
        let blocks_k = self.blocks_per_column;
        let mut slots = vec![GROUND_LIT_BLOCK; blocks_j * blocks_k];
        let mut kept = 0u32;
        for bj in 0..blocks_j {
            let columns = bj * BLOCK_COLUMNS..(bj * BLOCK_COLUMNS + BLOCK_COLUMNS).min(na);
            for bk in 0..blocks_k {
                let rays = bk * BLOCK_RAYS..(bk * BLOCK_RAYS + BLOCK_RAYS).min(nk);
                let reproducible = columns.clone().all(|j| {
                    self.ground_run_matches(
                        j,
                        rays.clone(),
                        &dense[j * nk + rays.start..j * nk + rays.end],
                    )
                });
                if !reproducible {
                    // At most na·nk / BLOCK_NODES blocks (MAX_GRID_NODES bounds the field), far
                    // below u32::MAX, the marker of a block that is not stored.
                    slots[bj * blocks_k + bk] = kept;
                    kept += 1;
                }
            }
        }
        let mut values = vec![0f32; kept as usize * BLOCK_NODES];
        for bj in 0..blocks_j {
            let columns = bj * BLOCK_COLUMNS..(bj * BLOCK_COLUMNS + BLOCK_COLUMNS).min(na);
            for bk in 0..blocks_k {
                let slot = slots[bj * blocks_k + bk];
                if slot == GROUND_LIT_BLOCK {
                    continue;
                }
                let rays = bk * BLOCK_RAYS..(bk * BLOCK_RAYS + BLOCK_RAYS).min(nk);
                for j in columns.clone() {
                    let to = slot as usize * BLOCK_NODES + (j % BLOCK_COLUMNS) * BLOCK_RAYS;
                    values[to..to + rays.len()]
                        .copy_from_slice(&dense[j * nk + rays.start..j * nk + rays.end]);
                }
            }
        }
        self.block_slots = slots;
        self.block_values_m = values;
    }

    /// True when `ground_node_value_m(j, kk)` is bit-equal to `values[kk − rays.start]`
    /// for every kk in `rays`. Away from the field's edges it walks the
    /// field's line `a = j` once (each row read once) with `ground_lerp_m`,
    /// the arithmetic of `ground_node_value_m`.
    #[cfg(test)]
    fn ground_run_matches(&self, j: usize, rays: std::ops::Range<usize>, values: &[f32]) -> bool {
        let column = self.columns[j];
        let first = column.ground_row0 + rays.start as i64;
        let last = column.ground_row0 + rays.end as i64 - 1;
        if first >= 0 && last < self.nb_last {
            // Every node inside the field, and its next row too.
            let heights = self.field.heights_m();
            let start = j * self.stride_j + first as usize * self.stride_r;
            let mut rows = heights[start..]
                .iter()
                .step_by(self.stride_r)
                .map(|&h| h as f64);
            let Some(mut h0) = rows.next() else {
                return false;
            };
            let mut compared = 0;
            for (&v, h1) in values.iter().zip(rows) {
                if ground_lerp_m(h0, h1, column.ground_w).to_bits() != v.to_bits() {
                    return false;
                }
                h0 = h1;
                compared += 1;
            }
            // Every value compared (the rows exist: `last < nb_last`).
            compared == values.len()
        } else {
            rays.zip(values)
                .all(|(kk, &v)| self.ground_node_value_m(j, kk).to_bits() == v.to_bits())
        }
    }

    /// The value of lattice node (j, kk) that the sweep stores where no
    /// terrain rises above the node's ray: the terrain's own height at the
    /// node, `(col[r] + (col[r+1] − col[r])·w) as f32` on the field's line
    /// `a = j` (the sweep's `here`), or for a padding node the height at the
    /// clamped edge. Same arithmetic as the sweep, so usually bit-equal to
    /// the sweep's value there; `store_blocks` checks it bit for bit.
    #[inline]
    fn ground_node_value_m(&self, j: usize, kk: usize) -> f32 {
        let nb_last = self.nb_last;
        let column = &self.columns[j];
        let row = column.ground_row0 + kk as i64;
        let w = column.ground_w;
        if row < 0 || row > nb_last || (row == nb_last && w > 0.0) {
            return self.padding_node_value_m(j, kk);
        }
        let heights = self.field.heights_m();
        let r = row as usize;
        let i = j * self.stride_j + r * self.stride_r;
        let h0 = heights[i] as f64;
        // The sweep's column repeats its last node past the end.
        let h1 = if row < nb_last {
            heights[i + self.stride_r] as f64
        } else {
            h0
        };
        ground_lerp_m(h0, h1, w)
    }

    /// `ground_node_value_m` of a padding node (its ray coordinate outside
    /// the field): the height at the clamped edge, as the sweep stores it
    /// when the ray meets no terrain.
    #[cold]
    fn padding_node_value_m(&self, j: usize, kk: usize) -> f32 {
        let nb_last = self.nb_last;
        let k = self.columns[j].k_lo + kk as i64;
        let b = (k as f64 + j as f64 * self.shear).clamp(0.0, nb_last as f64);
        let row = (b.floor() as i64).min(nb_last);
        let w = b - row as f64;
        if row == nb_last && w > 0.0 {
            // Not reached (b ≤ nb_last); a NaN keeps any block holding it stored.
            return f32::NAN;
        }
        let heights = self.field.heights_m();
        let i = j * self.stride_j + row as usize * self.stride_r;
        let h0 = heights[i] as f64;
        let h1 = if row < nb_last {
            heights[i + self.stride_r] as f64
        } else {
            h0
        };
        ground_lerp_m(h0, h1, w)
    }

    /// Blocks whose values are stored (the others are ground-lit).
    #[cfg(test)]
    fn stored_block_count(&self) -> usize {
        self.block_values_m.len() / BLOCK_NODES
    }

    /// The values of lattice nodes (j, kk) and (j, kk + 1) (`kk + 1 < nk`):
    /// `node_value_m` of each, with one block look-up and three terrain
    /// reads when both lie in one ground-lit block away from the field's edges.
    #[inline]
    fn node_pair_m(&self, j: usize, kk: usize) -> (f32, f32) {
        if kk % BLOCK_RAYS != BLOCK_RAYS - 1 {
            let slot =
                self.block_slots[(j / BLOCK_COLUMNS) * self.blocks_per_column + kk / BLOCK_RAYS];
            if slot != GROUND_LIT_BLOCK {
                let i = slot as usize * BLOCK_NODES
                    + (j % BLOCK_COLUMNS) * BLOCK_RAYS
                    + kk % BLOCK_RAYS;
                return (self.block_values_m[i], self.block_values_m[i + 1]);
            }
            let column = &self.columns[j];
            let row = column.ground_row0 + kk as i64;
            if row >= 0 && row + 2 <= self.nb_last {
                // Both nodes inside the field, and the second one's next row too: the
                // arithmetic of `ground_node_value_m` for each.
                let heights = self.field.heights_m();
                let i = j * self.stride_j + row as usize * self.stride_r;
                let h0 = heights[i] as f64;
                let h1 = heights[i + self.stride_r] as f64;
                let h2 = heights[i + 2 * self.stride_r] as f64;
                let w = column.ground_w;
                return (ground_lerp_m(h0, h1, w), ground_lerp_m(h1, h2, w));
            }
        }
        (self.node_value_m(j, kk), self.node_value_m(j, kk + 1))
    }

    /// The value of lattice node (j, kk): the stored block's, or the ground
    /// value where the block is not stored (bit-equal to the sweep's value).
    #[inline]
    fn node_value_m(&self, j: usize, kk: usize) -> f32 {
        let slot = self.block_slots[(j / BLOCK_COLUMNS) * self.blocks_per_column + kk / BLOCK_RAYS];
        if slot == GROUND_LIT_BLOCK {
            self.ground_node_value_m(j, kk)
        } else {
            self.block_values_m
                [slot as usize * BLOCK_NODES + (j % BLOCK_COLUMNS) * BLOCK_RAYS + kk % BLOCK_RAYS]
        }
    }

    /// Sun azimuth the map was built for [rad, clockwise from north].
    pub fn azimuth_rad(&self) -> f64 {
        self.azimuth_rad
    }

    /// Sun elevation the map was built for [rad].
    pub fn elevation_rad(&self) -> f64 {
        self.elevation_rad
    }

    /// True when the sun is above the horizon (else nothing is lit).
    pub fn sun_above_horizon(&self) -> bool {
        self.sun_above_horizon
    }

    /// Bytes the map holds: the stored blocks, the block index, the
    /// per-column tables and the two tile tables (the terrain is shared, not
    /// counted; the terrain's tile table, shared by a [`ShadowCache`]'s maps,
    /// is counted in each, so a cache's sum is an upper bound). The dense
    /// lattice would take `4·na·nk` bytes.
    pub fn memory_bytes(&self) -> usize {
        // TileMaxima keeps one f32 per tile of TILE_NODES × TILE_NODES nodes.
        let tiles = |ni: usize, nj: usize| {
            ni.div_ceil(TILE_NODES).max(1)
                * nj.div_ceil(TILE_NODES).max(1)
                * std::mem::size_of::<f32>()
        };
        std::mem::size_of::<Self>()
            + self.block_values_m.capacity() * std::mem::size_of::<f32>()
            + self.block_slots.capacity() * std::mem::size_of::<u32>()
            + self.columns.capacity() * std::mem::size_of::<LatticeColumn>()
            + tiles(self.nk, self.na)
            + if self.sun_above_horizon {
                tiles(self.field.ncols(), self.field.nrows())
            } else {
                // A dark map's tables are empty.
                tiles(0, 0)
            }
    }

    /// L(x, y) [m]: points at or above it see the sun. `+∞` when the sun is
    /// at or below the horizon; `−∞` (lit) outside the field's node extent,
    /// where the map has no terrain to look through.
    #[inline]
    pub fn lowest_lit_altitude_m(&self, x_m: f64, y_m: f64) -> f64 {
        self.lowest_lit_altitude_with(x_m, y_m, |j, kk| self.node_pair_m(j, kk))
    }

    /// `lowest_lit_altitude_m` reading the values of lattice nodes (j, kk) and
    /// (j, kk + 1) through `node`.
    #[inline(always)]
    fn lowest_lit_altitude_with(
        &self,
        x_m: f64,
        y_m: f64,
        node: impl Fn(usize, usize) -> (f32, f32),
    ) -> f64 {
        if !self.sun_above_horizon {
            return f64::INFINITY;
        }
        let field = &*self.field;
        if !field.contains_xy(x_m, y_m) {
            return f64::NEG_INFINITY;
        }
        let (gx, gy) = self.grid_coordinates(field, x_m, y_m);
        self.lowest_lit_altitude_at_grid(gx, gy, node)
    }

    /// The grid coordinates of `(x, y)` [m] (no division), clamped against
    /// rounding at the field's edges: the one computation that `is_lit`, the
    /// full query and the certificate share, so that a certificate speaks of
    /// the cells the queries read.
    #[inline(always)]
    fn grid_coordinates(&self, field: &HeightField, x_m: f64, y_m: f64) -> (f64, f64) {
        (
            ((x_m - field.x0_m()) * self.inverse_cell_size).clamp(0.0, (field.ncols() - 1) as f64),
            ((y_m - field.y0_m()) * self.inverse_cell_size).clamp(0.0, (field.nrows() - 1) as f64),
        )
    }

    /// L [m] at the grid coordinates `(gx, gy)` of a point inside the field
    /// (clamped to it), under a sun above the horizon, reading lattice nodes
    /// through `node` (see [`Self::lowest_lit_altitude_with`]).
    #[inline(always)]
    fn lowest_lit_altitude_at_grid(
        &self,
        gx: f64,
        gy: f64,
        node: impl Fn(usize, usize) -> (f32, f32),
    ) -> f64 {
        let field = &*self.field;
        let ground_m = field
            .height_at_grid_coordinates_m(gx, gy)
            .unwrap_or(f64::NEG_INFINITY);
        let (fa, fb) = if self.primary_is_x {
            (gx, gy)
        } else {
            (gy, gx)
        };
        let j0 = (fa as usize).min(self.na - 2);
        let t = (fa - j0 as f64).clamp(0.0, 1.0);
        let eta = fb - fa * self.shear;
        let k0f = floor_by_cast(eta);
        let w = eta - k0f;
        let k0 = k0f as i64;
        // The column of the cell on the sun's side, and how far along the
        // ray the point is from it (in columns).
        let (js, columns_to_sun) = if self.sun_side > 0 {
            (j0 + 1, 1.0 - t)
        } else {
            (j0, t)
        };
        let last = self.nk as i64 - 2;
        let k_lo = self.columns[js].k_lo;
        debug_assert!(k0 - k_lo >= 0 && k0 - k_lo <= last);
        let kk = (k0 - k_lo).clamp(0, last) as usize;
        let (v0, v1) = node(js, kk);
        let (v0, v1) = (v0 as f64, v1 as f64);
        let upstream = v0 + (v1 - v0) * w;
        ground_m.max(upstream - columns_to_sun * self.drop_per_step_m)
    }

    /// Line of sight to the sun from `(x, y, z)` [m]: `z ≥ L(x, y)`.
    ///
    /// First asks the tile maxima: L is the larger of the bilinear ground
    /// (at most its cell's highest node) and an interpolation of two map
    /// values lowered by a non-negative drop (at most the larger value), so a
    /// point at or above both tiles' maxima is lit, exactly as the full query
    /// would say, without reading the large grids. The tiles are the fine
    /// ones (8 × 8 nodes): over steep terrain a 32-node tile nearly always
    /// holds a summit above the point, while the fine tile often does not.
    #[inline]
    pub fn is_lit(&self, x_m: f64, y_m: f64, z_m: f64) -> bool {
        if self.sun_above_horizon && self.field.contains_xy(x_m, y_m) {
            let (gx, gy) = self.grid_coordinates(&self.field, x_m, y_m);
            if self.tile_test_says_lit((gx, gy), z_m) {
                return true;
            }
            // The full query from the same grid coordinates.
            return z_m >= self.full_query_m(gx, gy);
        }
        z_m >= self.lowest_lit_altitude_m(x_m, y_m)
    }

    /// L [m] by the full query at grid coordinates `(gx, gy)` of a point
    /// inside the field under a sun above the horizon: the map's own nodes
    /// (stored blocks, else the ground), as `is_lit` reads them past its
    /// tile test.
    #[inline(always)]
    fn full_query_m(&self, gx: f64, gy: f64) -> f64 {
        self.lowest_lit_altitude_at_grid(gx, gy, |j, kk| self.node_pair_m(j, kk))
    }

    /// `is_lit`'s tile test at grid coordinates `(gx, gy)` of a point inside
    /// the field, under a sun above the horizon: true when `z_m` [m] is at or
    /// above the fine ground tile of its cell and the fine value tile of the
    /// lattice nodes it reads (then it is lit); false means "ask the full
    /// query".
    #[inline(always)]
    fn tile_test_says_lit(&self, (gx, gy): (f64, f64), z_m: f64) -> bool {
        let field = &*self.field;
        let col = (gx as usize).min(field.ncols() - 2);
        let row = (gy as usize).min(field.nrows() - 2);
        if !self.ground_tiles.is_at_or_above_in_fine_tile(col, row, z_m) {
            return false;
        }
        let (fa, fb) = if self.primary_is_x {
            (gx, gy)
        } else {
            (gy, gx)
        };
        let j0 = (fa as usize).min(self.na - 2);
        let k0 = floor_by_cast(fb - fa * self.shear) as i64;
        let js = if self.sun_side > 0 { j0 + 1 } else { j0 };
        let last = self.nk as i64 - 2;
        let kk = (k0 - self.columns[js].k_lo).clamp(0, last) as usize;
        self.value_tiles.is_at_or_above_in_fine_tile(kk, js, z_m)
    }

    /// [`Self::is_lit`] with a certificate for the points around: `Some(r)`
    /// when `(x, y, z)` [m] is lit, every point within `r` [m] (Euclidean) of
    /// it being lit as well, by `is_lit`'s own answer; `r` is 0 when nothing
    /// around is known. `None` when the point is not lit.
    ///
    /// The ball is one where `is_lit`'s tile test says yes for every point:
    /// it lies in ground tiles whose maxima it clears
    /// ([`TileMaxima::ball_radius_at_or_above_m`]), and every lattice node a
    /// point of it can read (columns `⌊a⌋` ± the radius, rays
    /// `⌊b − a·shear⌋` ± the radius times `1 + |shear|`) lies in value tiles
    /// whose maxima it clears. Where the value tiles of the ground ball's
    /// radius rise above the point (shade somewhere within it), the ball of
    /// 0.4 of that radius is tried, whose smaller region often clears them:
    /// any ball inside the ground ball clears the ground tiles too.
    ///
    /// A point that fails `is_lit`'s tile test has no such ball (the ball's
    /// tiles include the point's own), so the search is made only for a
    /// point that passes it.
    pub fn lit_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> Option<f64> {
        if self.sun_above_horizon && self.field.contains_xy(x_m, y_m) {
            let (gx, gy) = self.grid_coordinates(&self.field, x_m, y_m);
            if self.tile_test_says_lit((gx, gy), z_m) {
                return Some(self.lit_ball_radius_m((gx, gy), z_m).max(0.0));
            }
            let lit = z_m >= self.full_query_m(gx, gy);
            return lit.then_some(0.0);
        }
        self.is_lit(x_m, y_m, z_m).then_some(0.0)
    }

    /// The lit ball's radius [m] of [`Self::lit_radius_m`] around a point of
    /// the field at grid coordinates `(gx, gy)` and altitude `z_m` [m] under
    /// a sun above the horizon; negative when no ball is found.
    fn lit_ball_radius_m(&self, (gx, gy): (f64, f64), z_m: f64) -> f64 {
        let field = &*self.field;
        let ground_r = self.ground_tiles.ball_radius_at_or_above_m(
            (gx, gy),
            z_m,
            field.cell_size_m(),
            (field.ncols(), field.nrows()),
        );
        if ground_r >= 0.0 {
            let (fa, fb) = if self.primary_is_x {
                (gx, gy)
            } else {
                (gy, gx)
            };
            // The ground's ball, else 0.4 of it: the larger the ball,
            // the likelier some shade within it rises above z.
            for radius_m in [ground_r, 0.4 * ground_r] {
                let rho = radius_m * self.inverse_cell_size * (1.0 + 1e-9) + 1e-6;
                let top = self.value_maximum_within(fa, fb, rho);
                let r = radius_m.min((z_m - top) * (1.0 - 1e-9) - 1e-6);
                if r >= 0.0 {
                    return r;
                }
            }
        }
        f64::NEG_INFINITY
    }

    /// The largest value tile [m] holding a lattice node that `is_lit` reads
    /// for a point whose primary and secondary grid coordinates lie within
    /// `rho` [cells] of `(fa, fb)` (inside the field).
    fn value_maximum_within(&self, fa: f64, fb: f64, rho: f64) -> f64 {
        self.fold_value_tiles_within(fa, fb, rho, f64::NEG_INFINITY, |top, cells| {
            top.max(self.value_tiles.max_over_cells_m(cells.0, cells.1))
        })
    }

    /// The least value tile [m] holding a lattice node that `is_lit` reads
    /// for a point within `rho` [cells] of `(fa, fb)` (as
    /// [`Self::value_maximum_within`]): at most every such node.
    fn value_minimum_within(&self, fa: f64, fb: f64, rho: f64) -> f64 {
        self.fold_value_tiles_within(fa, fb, rho, f64::INFINITY, |bottom, cells| {
            bottom.min(self.value_tiles.min_over_cells_m(cells.0, cells.1))
        })
    }

    /// Folds `step` over the value tiles' cell ranges `((kk_lo, kk_hi),
    /// (ja, jb))` that hold every lattice node `is_lit` reads for a point
    /// whose primary and secondary grid coordinates lie within `rho` [cells]
    /// of `(fa, fb)` (inside the field): columns `⌊a⌋` ± ρ (one further on
    /// the sun's side), rays `⌊b − a·shear⌋` ± ρ(1 + |shear|). Columns are
    /// taken a fine tile at a time: a column's first ray
    /// `k_lo = ⌊−j·shear⌋ − pad` is monotone in j, so over a run of columns
    /// it lies between the run's ends.
    #[inline]
    fn fold_value_tiles_within(
        &self,
        fa: f64,
        fb: f64,
        rho: f64,
        init: f64,
        mut step: impl FnMut(f64, ((usize, usize), (usize, usize))) -> f64,
    ) -> f64 {
        let sun_step = usize::from(self.sun_side > 0);
        let js_lo = ((fa - rho).max(0.0) as usize).min(self.na - 2) + sun_step;
        let js_hi = ((fa + rho).max(0.0) as usize).min(self.na - 2) + sun_step;
        let eta = fb - fa * self.shear;
        let spread = rho * (1.0 + self.shear.abs()) + 1e-6;
        let (e_lo, e_hi) = (
            floor_by_cast(eta - spread) as i64,
            floor_by_cast(eta + spread) as i64,
        );
        let last = self.nk as i64 - 2;
        let mut acc = init;
        let mut ja = js_lo;
        while ja <= js_hi {
            let jb = (ja - ja % FINE_TILE_NODES + FINE_TILE_NODES - 1).min(js_hi);
            let (ka, kb) = (self.columns[ja].k_lo, self.columns[jb].k_lo);
            let kk_lo = (e_lo - ka.max(kb)).clamp(0, last) as usize;
            let kk_hi = (e_hi - ka.min(kb)).clamp(0, last) as usize;
            acc = step(acc, ((kk_lo, kk_hi), (ja, jb)));
            ja = jb + 1;
        }
        acc
    }

    /// A ball of shade around `(x, y, z)` [m]: `Some(r)` when the point is
    /// not lit, every point within `r` [m] of it being not lit either, by
    /// `is_lit`'s own answer (`r` = 0 when nothing around is known); `None`
    /// when the point is lit.
    ///
    /// Inside the field, `is_lit` answers `z ≥ L` with
    /// `L = max(ground, v₀ + (v₁ − v₀) w − c·drop)`, `v₀`, `v₁` two lattice
    /// nodes, `w` and the columns to the sun `c` in [0, 1]: in floating
    /// point too, `L ≥ min(v₀, v₁) − drop` (each operation rounds
    /// monotonically). So a ball inside the field whose top lies below the
    /// least value tile holding a node its points can read, less one
    /// column's drop, is in shade throughout. The ball tried first has the
    /// point's own depth below L as its radius (at most 32 cells), then 0.4
    /// of that; both are kept a relative 10⁻⁹ and 1 µm inside the bound.
    /// Points outside the field are lit (nothing shades them), so the ball
    /// stays inside it; under a sun below the horizon nothing is lit and the
    /// ball is unbounded.
    pub fn shade_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> Option<f64> {
        if !self.sun_above_horizon {
            return (!self.is_lit(x_m, y_m, z_m)).then_some(if z_m.is_finite() {
                f64::INFINITY
            } else {
                0.0
            });
        }
        let field = &*self.field;
        if !field.contains_xy(x_m, y_m) {
            return (!self.is_lit(x_m, y_m, z_m)).then_some(0.0);
        }
        let (gx, gy) = self.grid_coordinates(field, x_m, y_m);
        let lowest_lit_m = self.full_query_m(gx, gy);
        if z_m >= lowest_lit_m {
            return None;
        }
        Some(self.shade_ball_radius_m((gx, gy), (x_m, y_m, z_m), lowest_lit_m))
    }

    /// The shade ball's radius [m] of [`Self::shade_radius_m`] around a point
    /// `(x, y, z)` [m] of the field at grid coordinates `(gx, gy)`, known to
    /// lie below L = `lowest_lit_m` [m]; 0 when no ball is found.
    fn shade_ball_radius_m(
        &self,
        (gx, gy): (f64, f64),
        (x_m, y_m, z_m): (f64, f64, f64),
        lowest_lit_m: f64,
    ) -> f64 {
        let field = &*self.field;
        let (x_lo, x_hi, y_lo, y_hi) = field.extent_m();
        let inside_m =
            (x_m - x_lo).min(x_hi - x_m).min(y_m - y_lo).min(y_hi - y_m) * (1.0 - 1e-9) - 1e-6;
        let first_m = (lowest_lit_m - z_m)
            .min(32.0 * field.cell_size_m())
            .min(inside_m);
        // Also NaN (a depth not known) gives no ball.
        if first_m.is_nan() || first_m <= 0.0 {
            return 0.0;
        }
        let (fa, fb) = if self.primary_is_x {
            (gx, gy)
        } else {
            (gy, gx)
        };
        for radius_m in [first_m, 0.4 * first_m] {
            let rho = radius_m * self.inverse_cell_size * (1.0 + 1e-9) + 1e-6;
            let bottom = self.value_minimum_within(fa, fb, rho) - self.drop_per_step_m;
            let r = radius_m.min((bottom - z_m) * (1.0 - 1e-9) - 1e-6);
            if r >= 0.0 {
                return r;
            }
        }
        0.0
    }

    /// The line of sight at `(x, y, z)` [m] with a certificate: `(lit, r)`,
    /// every point within `r` [m] of it having the same answer by `is_lit`
    /// (the ball of [`Self::lit_radius_m`] for a lit point, of
    /// [`Self::shade_radius_m`] for one in shade; `r` = 0 when nothing around
    /// is known). The line of sight is decided first, as `is_lit` decides it
    /// (the tile test, else the full query), so that each point is given the
    /// search for its own kind of ball.
    pub fn sight_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> (bool, f64) {
        let field = &*self.field;
        if !self.sun_above_horizon || !field.contains_xy(x_m, y_m) {
            return match self.shade_radius_m(x_m, y_m, z_m) {
                Some(r) => (false, r),
                None => (true, 0.0),
            };
        }
        let (gx, gy) = self.grid_coordinates(field, x_m, y_m);
        if self.tile_test_says_lit((gx, gy), z_m) {
            return (true, self.lit_ball_radius_m((gx, gy), z_m).max(0.0));
        }
        // No lit ball around a point that fails the tile test (see
        // `lit_radius_m`): the full query decides, and a point in shade gets
        // its shade ball.
        let lowest_lit_m = self.full_query_m(gx, gy);
        if z_m >= lowest_lit_m {
            (true, 0.0)
        } else {
            (
                false,
                self.shade_ball_radius_m((gx, gy), (x_m, y_m, z_m), lowest_lit_m),
            )
        }
    }
}

/// The certificate of [`ShadowCache::lit_ball`]: every point within
/// `radius_m` [m] of the point asked about is lit at every time from the one
/// asked about to `until_s` [s after the start].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LitBall {
    /// Radius [m] (0: the point alone).
    pub radius_m: f64,
    /// The last instant it holds for [s after the start].
    pub until_s: f64,
}

/// The certificate of [`ShadowCache::sight_ball`]: every point within
/// `radius_m` [m] of the point asked about has the line of sight `lit` at
/// every time from the one asked about to `until_s` [s after the start].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SightBall {
    /// The line of sight there (and throughout the ball).
    pub lit: bool,
    /// Radius [m] (0: the point alone).
    pub radius_m: f64,
    /// The last instant it holds for [s after the start].
    pub until_s: f64,
}

/// The sweep's `here` on a field line between rows of heights `h0` and `h1`
/// at fraction `w`, as stored (`f32`): the one formula of every ground value.
#[inline(always)]
fn ground_lerp_m(h0: f64, h1: f64, w: f64) -> f32 {
    (h0 + (h1 - h0) * w) as f32
}

/// The interval of ray parameters `s ≥ 0` for which `(x, y) + s (ux, uy)`
/// lies in the rectangle, `None` if it never does.
fn ray_interval_in_rectangle(
    x: f64,
    y: f64,
    ux: f64,
    uy: f64,
    extent: (f64, f64, f64, f64),
) -> Option<(f64, f64)> {
    let (x_min, x_max, y_min, y_max) = extent;
    let mut lo: f64 = 0.0;
    let mut hi = f64::INFINITY;
    for (p, u, min, max) in [(x, ux, x_min, x_max), (y, uy, y_min, y_max)] {
        if u.abs() < 1e-300 {
            if p < min || p > max {
                return None;
            }
        } else {
            let (t1, t2) = ((min - p) / u, (max - p) / u);
            lo = lo.max(t1.min(t2));
            hi = hi.min(t1.max(t2));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Line of sight by a fine ray march toward the sun, against the bilinear
/// surface: false if `z` is below the ground at `(x, y)` or if some sample
/// `s = n·step` (step = `step_m`, at most a quarter cell) has the surface
/// strictly above the ray; true once the ray is above the highest terrain
/// or out of the field. False for a sun at or below the horizon or
/// non-finite input. Independent of [`LowestLitAltitudeMap`]: the
/// reference of the tests and of validators. Cost O(ray length / step).
pub fn is_lit_brute_force(
    field: &HeightField,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    azimuth_rad: f64,
    elevation_rad: f64,
    step_m: f64,
) -> bool {
    if !(azimuth_rad.is_finite() && elevation_rad.is_finite() && z_m.is_finite())
        || elevation_rad <= 0.0
    {
        return false;
    }
    let quarter = field.cell_size_m() / 4.0;
    let step = if step_m > 0.0 {
        step_m.min(quarter)
    } else {
        quarter
    };
    if let Some(h) = field.height_at_m(x_m, y_m) {
        if z_m < h {
            return false;
        }
    }
    let (ux, uy) = horizontal_unit_vector_toward_sun(azimuth_rad);
    let tan_e = elevation_rad.tan();
    let max_h = field.max_height_m();
    let Some((s_in, s_out)) = ray_interval_in_rectangle(x_m, y_m, ux, uy, field.extent_m()) else {
        return true;
    };
    let mut n = ((s_in / step).ceil() as u64).max(1);
    loop {
        let s = n as f64 * step;
        if s > s_out {
            return true;
        }
        let z_ray = z_m + s * tan_e;
        if z_ray > max_h {
            return true;
        }
        if let Some(h) = field.height_at_m(x_m + s * ux, y_m + s * uy) {
            if h > z_ray {
                return false;
            }
        }
        n += 1;
    }
}

/// The sun's direction `(azimuth_rad, elevation_rad)` at a time [s since
/// the mission start].
pub type SunDirectionFn = Box<dyn Fn(f64) -> (f64, f64) + Send + Sync>;

/// Largest number of time slices a [`ShadowCache`] may have.
pub const MAX_SHADOW_SLICES: usize = 10_000_000;

/// Lowest-lit-altitude maps per time slice, built on first use and shared
/// between threads.
pub struct ShadowCache {
    field: Arc<HeightField>,
    sun_direction_at: SunDirectionFn,
    slice_duration_s: f64,
    horizon_s: f64,
    slices: Vec<OnceLock<Arc<LowestLitAltitudeMap>>>,
    /// The terrain's tile maxima, shared by every slice's map.
    ground_tiles: Arc<TileMaxima>,
    /// Maps shared with other caches over the same terrain, when given.
    shared: Option<Arc<SharedShadowMaps>>,
}

/// Lowest-lit-altitude maps shared by the [`ShadowCache`]s of several plans
/// over one terrain, such as a sweep over start times: a map is a function
/// of the terrain and the sun's direction alone, so slices of different
/// caches that see the same direction, bit for bit (start times a whole
/// number of slices apart, whose slice mid-times are the same instants),
/// share one map, built once. Maps are kept as long as the store lives.
pub struct SharedShadowMaps {
    field: Arc<HeightField>,
    ground_tiles: Arc<TileMaxima>,
    /// Per sun direction (the bits of azimuth and elevation): its map, built on first use.
    maps: Mutex<HashMap<(u64, u64), Arc<MapSlot>>>,
}

/// A shared map, built by the first cache that asks for it.
type MapSlot = OnceLock<Arc<LowestLitAltitudeMap>>;

// Debug shows how many maps are kept (not the maps).
summary_debug!(SharedShadowMaps, |this| {
    maps: this.map_count(),
});

impl SharedShadowMaps {
    /// An empty store for maps over `field`.
    pub fn new(field: Arc<HeightField>) -> Self {
        let ground_tiles = terrain_tile_maxima(&field);
        Self {
            field,
            ground_tiles,
            maps: Mutex::new(HashMap::new()),
        }
    }

    /// The terrain the maps are over.
    pub fn field(&self) -> &Arc<HeightField> {
        &self.field
    }

    /// Sun directions whose map the store holds (or is building).
    pub fn map_count(&self) -> usize {
        self.maps.lock().map_or(0, |maps| maps.len())
    }

    /// The map for the sun at `azimuth_rad`, `elevation_rad`, built now if no
    /// cache has asked for that direction before. Caches asking for one
    /// direction at once wait for one build; different directions build in
    /// parallel (the lock is held only to find the direction's slot).
    fn map_for(&self, azimuth_rad: f64, elevation_rad: f64) -> Arc<LowestLitAltitudeMap> {
        let slot = {
            // A panic while the lock is held (a bug) poisons it; the table is still whole.
            let mut maps = self.maps.lock().unwrap_or_else(|e| e.into_inner());
            Arc::clone(
                maps.entry((azimuth_rad.to_bits(), elevation_rad.to_bits()))
                    .or_default(),
            )
        };
        Arc::clone(slot.get_or_init(|| {
            Arc::new(build_or_dark(
                &self.field,
                &self.ground_tiles,
                azimuth_rad,
                elevation_rad,
            ))
        }))
    }
}

/// The terrain's tile maxima, the ground term's tile test of every map over
/// `field` (the same for every sun, so shared by a cache's maps).
fn terrain_tile_maxima(field: &HeightField) -> Arc<TileMaxima> {
    Arc::new(TileMaxima::of_grid(
        field.heights_m(),
        field.ncols(),
        field.nrows(),
    ))
}

/// The map for one sun direction, or a dark map when the direction is not finite.
fn build_or_dark(
    field: &Arc<HeightField>,
    ground_tiles: &Arc<TileMaxima>,
    azimuth_rad: f64,
    elevation_rad: f64,
) -> LowestLitAltitudeMap {
    LowestLitAltitudeMap::build_with_ground_tiles(
        Arc::clone(field),
        Arc::clone(ground_tiles),
        azimuth_rad,
        elevation_rad,
    )
    .unwrap_or_else(|_| LowestLitAltitudeMap::dark(Arc::clone(field), azimuth_rad, elevation_rad))
}

// Debug shows the slices and how many are built (not their maps).
summary_debug!(ShadowCache, |this| {
    slice_duration_s: this.slice_duration_s,
    horizon_s: this.horizon_s,
    slices: this.slices.len(),
    built: this.built_slice_count(),
});

impl ShadowCache {
    /// A cache over `[0, horizon_s]` [s] in slices of `slice_duration_s` [s]
    /// (finite, > 0; horizon finite, ≥ 0; at most [`MAX_SHADOW_SLICES`]
    /// slices). Nothing is built yet.
    pub fn new(
        field: Arc<HeightField>,
        sun_direction_at: SunDirectionFn,
        slice_duration_s: f64,
        horizon_s: f64,
    ) -> Result<Self, WorldError> {
        let ground_tiles = terrain_tile_maxima(&field);
        Self::with_maps(
            (field, ground_tiles, None),
            sun_direction_at,
            slice_duration_s,
            horizon_s,
        )
    }

    /// [`Self::new`] over the terrain of `shared`, taking every slice's map
    /// from it: the same maps, bit for bit, built once for all the caches
    /// that share the store.
    pub fn sharing(
        shared: Arc<SharedShadowMaps>,
        sun_direction_at: SunDirectionFn,
        slice_duration_s: f64,
        horizon_s: f64,
    ) -> Result<Self, WorldError> {
        let (field, ground_tiles) = (Arc::clone(&shared.field), Arc::clone(&shared.ground_tiles));
        Self::with_maps(
            (field, ground_tiles, Some(shared)),
            sun_direction_at,
            slice_duration_s,
            horizon_s,
        )
    }

    fn with_maps(
        (field, ground_tiles, shared): (
            Arc<HeightField>,
            Arc<TileMaxima>,
            Option<Arc<SharedShadowMaps>>,
        ),
        sun_direction_at: SunDirectionFn,
        slice_duration_s: f64,
        horizon_s: f64,
    ) -> Result<Self, WorldError> {
        if !(slice_duration_s.is_finite() && slice_duration_s > 0.0) {
            return Err(WorldError::InvalidParameter {
                name: "slice_duration_s",
                value: slice_duration_s,
                allowed: "a finite duration greater than 0 s",
            });
        }
        if !(horizon_s.is_finite() && horizon_s >= 0.0) {
            return Err(WorldError::InvalidParameter {
                name: "horizon_s",
                value: horizon_s,
                allowed: "a finite duration of at least 0 s",
            });
        }
        let count = (horizon_s / slice_duration_s).ceil().max(1.0);
        if count > MAX_SHADOW_SLICES as f64 {
            return Err(WorldError::InvalidParameter {
                name: "slice_duration_s",
                value: slice_duration_s,
                allowed: "a duration giving at most 10 million slices over the horizon",
            });
        }
        let slices = (0..count as usize).map(|_| OnceLock::new()).collect();
        Ok(Self {
            ground_tiles,
            field,
            sun_direction_at,
            slice_duration_s,
            horizon_s,
            slices,
            shared,
        })
    }

    /// The terrain.
    pub fn field(&self) -> &HeightField {
        &self.field
    }

    /// Length of one slice [s].
    pub fn slice_duration_s(&self) -> f64 {
        self.slice_duration_s
    }

    /// End of the covered time range [s].
    pub fn horizon_s(&self) -> f64 {
        self.horizon_s
    }

    /// Number of slices.
    pub fn slice_count(&self) -> usize {
        self.slices.len()
    }

    /// Slices whose map has been built so far.
    pub fn built_slice_count(&self) -> usize {
        self.slices.iter().filter(|s| s.get().is_some()).count()
    }

    /// The slice holding `t_s` [s]; times before 0 use the first slice,
    /// times past the horizon (and NaN) the nearest end.
    #[inline]
    pub fn slice_index(&self, t_s: f64) -> usize {
        // The saturating cast truncates (the floor for t ≥ 0) and maps every
        // quotient below 1 and NaN to 0.
        ((t_s / self.slice_duration_s) as usize).min(self.slices.len() - 1)
    }

    /// Mid-time of slice `index` [s]: its sun direction is taken there.
    pub fn slice_mid_time_s(&self, index: usize) -> f64 {
        (index as f64 + 0.5) * self.slice_duration_s
    }

    /// The map of slice `index` (built now if needed; a sun direction that
    /// is not finite gives a map where nothing is lit). Panics if `index`
    /// is not below [`Self::slice_count`].
    pub fn map_for_slice(&self, index: usize) -> &LowestLitAltitudeMap {
        self.slices[index].get_or_init(|| {
            let (azimuth, elevation) = (self.sun_direction_at)(self.slice_mid_time_s(index));
            match &self.shared {
                Some(shared) => shared.map_for(azimuth, elevation),
                None => Arc::new(build_or_dark(
                    &self.field,
                    &self.ground_tiles,
                    azimuth,
                    elevation,
                )),
            }
        })
    }

    /// The map of the slice holding `t_s` [s].
    #[inline]
    pub fn map_at_time(&self, t_s: f64) -> &LowestLitAltitudeMap {
        self.map_for_slice(self.slice_index(t_s))
    }

    /// L(x, y) [m] at time `t_s` [s] (see [`LowestLitAltitudeMap::lowest_lit_altitude_m`]).
    #[inline]
    pub fn lowest_lit_altitude_m(&self, x_m: f64, y_m: f64, t_s: f64) -> f64 {
        self.map_at_time(t_s).lowest_lit_altitude_m(x_m, y_m)
    }

    /// Line of sight `l` of eq. (4) from `(x, y, z)` [m] at `t_s` [s].
    #[inline]
    pub fn is_lit(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> bool {
        self.map_at_time(t_s).is_lit(x_m, y_m, z_m)
    }

    /// [`Self::is_lit`] with a certificate ([`LitBall`]): `Some` when
    /// `(x, y, z)` [m] is lit at `t_s` [s], with a radius within which every
    /// point is lit too ([`LowestLitAltitudeMap::lit_radius_m`]) until the
    /// end of `t_s`'s slice, taken a relative 10⁻¹² early so that every
    /// instant up to it falls in the same slice however the division in
    /// [`Self::slice_index`] rounds. `None` when the point is not lit.
    pub fn lit_ball(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> Option<LitBall> {
        let index = self.slice_index(t_s);
        let radius_m = self.map_for_slice(index).lit_radius_m(x_m, y_m, z_m)?;
        Some(LitBall {
            radius_m,
            until_s: self.slice_end_s(index),
        })
    }

    /// [`Self::is_lit`] with a certificate either way ([`SightBall`]): the
    /// line of sight at `(x, y, z)` [m] and `t_s` [s], with a radius within
    /// which every point has the same one
    /// ([`LowestLitAltitudeMap::sight_radius_m`]) until the end of `t_s`'s
    /// slice (as [`Self::lit_ball`]).
    pub fn sight_ball(&self, x_m: f64, y_m: f64, z_m: f64, t_s: f64) -> SightBall {
        let index = self.slice_index(t_s);
        let (lit, radius_m) = self.map_for_slice(index).sight_radius_m(x_m, y_m, z_m);
        SightBall {
            lit,
            radius_m,
            until_s: self.slice_end_s(index),
        }
    }

    /// The last instant [s] a certificate of slice `index` holds for: its
    /// end, a relative 10⁻¹² early, so that every instant up to it falls in
    /// the same slice however [`Self::slice_index`]'s division rounds (+∞
    /// for the last slice).
    fn slice_end_s(&self, index: usize) -> f64 {
        if index + 1 >= self.slices.len() {
            f64::INFINITY
        } else {
            (index + 1) as f64 * self.slice_duration_s * (1.0 - 1e-12)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::SyntheticRange;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    /// Flat ground at 0 m (zeros are where a sign bit could slip), on an
    /// oblong grid whose origin is off the coordinate axes.
    fn flat_field() -> HeightField {
        HeightField::from_fn(-1234.5, 777.25, 30.0, 120, 90, |_, _| 0.0).unwrap()
    }

    /// A 900 m cliff along an oblique line over 0 m ground, plus a single
    /// 1500 m spike on the high side.
    fn cliff_field() -> HeightField {
        HeightField::from_fn(0.0, 0.0, 40.0, 150, 130, |x, y| {
            if x == 4000.0 && y == 3000.0 {
                1500.0
            } else if x + 0.6 * y < 4000.0 {
                0.0
            } else {
                900.0
            }
        })
        .unwrap()
    }

    /// Suns from every quadrant, on both primary axes and on the diagonals,
    /// low and high: (azimuth, elevation) [rad].
    fn sun_directions() -> Vec<(f64, f64)> {
        let mut suns = Vec::new();
        for az_deg in [
            0.0, 20.0, 45.0, 70.0, 90.0, 110.0, 160.0, 180.0, 200.0, 250.0, 270.0, 290.0, 315.0,
            340.0,
        ] {
            for el_deg in [1.5f64, 8.0, 35.0, 75.0] {
                suns.push((f64::to_radians(az_deg), el_deg.to_radians()));
            }
        }
        suns
    }

    /// The block storage is exact: on random points (some on nodes, some just
    /// outside the field) over three terrains and 56 suns, the map's L and
    /// `is_lit` are bit-identical to the same query reading the sweep's dense
    /// node values; the test exercises both stored and ground-lit blocks.
    #[test]
    fn sparse_map_answers_bit_identically_to_its_dense_values() {
        let mut rng = ChaCha8Rng::seed_from_u64(606);
        let mut queries = 0usize;
        for (name, field) in [
            ("rough", rough_field()),
            ("flat", flat_field()),
            ("cliff", cliff_field()),
        ] {
            let field = Arc::new(field);
            let (x0, x1, y0, y1) = field.extent_m();
            let c = field.cell_size_m();
            let (mut stored, mut ground_lit) = (0usize, 0usize);
            for (az, el) in sun_directions() {
                let (map, dense) =
                    LowestLitAltitudeMap::build_with_dense_values(field.clone(), az, el).unwrap();
                assert_eq!(dense.len(), map.na * map.nk);
                stored += map.stored_block_count();
                ground_lit += map.block_slots.len() - map.stored_block_count();
                for n in 0..700 {
                    let (mut x, mut y) = (
                        rng.random_range(x0 - c..=x1 + c),
                        rng.random_range(y0 - c..=y1 + c),
                    );
                    if n % 10 == 0 {
                        // On a node (or a cell edge) of the field.
                        x = x0 + ((x - x0) / c).round() * c;
                        y = y0 + ((y - y0) / c).round() * c;
                    }
                    let l = map.lowest_lit_altitude_m(x, y);
                    let l_dense = map.lowest_lit_altitude_with(x, y, |j, kk| {
                        (dense[j * map.nk + kk], dense[j * map.nk + kk + 1])
                    });
                    assert_eq!(
                        l.to_bits(),
                        l_dense.to_bits(),
                        "{name}: ({x}, {y}) az {az} el {el}: {l} vs dense {l_dense}"
                    );
                    let z = match n % 3 {
                        0 => l_dense,
                        1 => l_dense + rng.random_range(-2.0..2.0),
                        _ => rng.random_range(
                            field.min_height_m() - 10.0..field.max_height_m() + 200.0,
                        ),
                    };
                    assert_eq!(map.is_lit(x, y, z), z >= l_dense, "{name}: ({x}, {y}, {z})");
                    queries += 1;
                }
            }
            println!("{name}: {stored} stored blocks, {ground_lit} ground-lit");
            assert!(ground_lit > 0, "{name}: no ground-lit block");
            if name != "flat" {
                assert!(stored > 0, "{name}: no stored block");
            }
        }
        assert!(queries >= 100_000, "{queries}");
    }

    /// Every lattice node reads back exactly the sweep's value, for every
    /// terrain and sun of the test above.
    #[test]
    fn every_lattice_node_reads_back_its_dense_value() {
        for field in [rough_field(), flat_field(), cliff_field()] {
            let field = Arc::new(field);
            for (az, el) in sun_directions() {
                let (map, dense) =
                    LowestLitAltitudeMap::build_with_dense_values(field.clone(), az, el).unwrap();
                for j in 0..map.na {
                    for kk in 0..map.nk {
                        assert_eq!(
                            map.node_value_m(j, kk).to_bits(),
                            dense[j * map.nk + kk].to_bits(),
                            "node ({j}, {kk}), az {az} el {el}"
                        );
                        if kk + 1 < map.nk {
                            let (v0, v1) = map.node_pair_m(j, kk);
                            assert_eq!(
                                (v0.to_bits(), v1.to_bits()),
                                (
                                    dense[j * map.nk + kk].to_bits(),
                                    dense[j * map.nk + kk + 1].to_bits()
                                ),
                                "pair ({j}, {kk}), az {az} el {el}"
                            );
                        }
                    }
                }
            }
        }
    }

    /// The sweep's sample loop gives the same bits in its AVX2 form (where
    /// this CPU has it) as in its portable form: random heights, steps,
    /// weights and lengths (odd lengths exercise the loop's scalar tail),
    /// NaN and infinite starting values included.
    #[test]
    fn sample_loop_gives_the_same_bits_on_every_instruction_set() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for _ in 0..2000 {
            let n = rng.random_range(0..70);
            let mut column =
                || -> Vec<f64> { (0..n).map(|_| rng.random_range(-500.0..9000.0)).collect() };
            let (here_h, here_dh, sun_h, sun_dh) = (column(), column(), column(), column());
            let start: Vec<f64> = (0..n)
                .map(|i| match i % 7 {
                    0 => f64::NEG_INFINITY,
                    1 => f64::NAN,
                    _ => rng.random_range(-500.0..9000.0),
                })
                .collect();
            let (w, f, fd) = (
                rng.random_range(0.0..1.0),
                rng.random_range(0.0..1.0),
                rng.random_range(0.0..300.0),
            );
            let mut dispatched = start.clone();
            take_samples(
                &mut dispatched,
                [&here_h, &here_dh],
                [&sun_h, &sun_dh],
                w,
                f,
                fd,
            );
            let mut portable = start;
            take_samples_portable(
                &mut portable,
                [&here_h, &here_dh],
                [&sun_h, &sun_dh],
                w,
                f,
                fd,
            );
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&dispatched), bits(&portable));
        }
    }

    /// The build chooses and stores blocks while it sweeps, never holding the
    /// dense lattice: it keeps exactly the blocks that `store_blocks` keeps
    /// from the dense values (a node compared with its ground value, bit for
    /// bit), with the same values, and its value tiles are the dense
    /// lattice's, for every terrain and sun of the tests above (suns from
    /// both sides of both axes, so columns swept up and down).
    #[test]
    fn streamed_blocks_and_tiles_equal_those_of_the_dense_lattice() {
        for field in [rough_field(), flat_field(), cliff_field()] {
            let field = Arc::new(field);
            for (az, el) in sun_directions() {
                let (map, dense) =
                    LowestLitAltitudeMap::build_with_dense_values(field.clone(), az, el).unwrap();
                if !map.sun_above_horizon {
                    continue;
                }
                let mut reference = map.clone();
                reference.store_blocks(&dense);
                assert_eq!(map.block_slots.len(), reference.block_slots.len());
                for (b, (&slot, &ref_slot)) in map
                    .block_slots
                    .iter()
                    .zip(&reference.block_slots)
                    .enumerate()
                {
                    assert_eq!(
                        slot == GROUND_LIT_BLOCK,
                        ref_slot == GROUND_LIT_BLOCK,
                        "block {b}, az {az} el {el}"
                    );
                    if slot != GROUND_LIT_BLOCK {
                        let ours =
                            &map.block_values_m[slot as usize * BLOCK_NODES..][..BLOCK_NODES];
                        let theirs = &reference.block_values_m[ref_slot as usize * BLOCK_NODES..]
                            [..BLOCK_NODES];
                        assert!(
                            ours.iter()
                                .zip(theirs)
                                .all(|(a, b)| a.to_bits() == b.to_bits()),
                            "block {b}, az {az} el {el}"
                        );
                    }
                }
                assert_eq!(
                    map.stored_block_count(),
                    reference.stored_block_count(),
                    "az {az} el {el}"
                );
                assert_eq!(map.value_tiles, TileMaxima::of_grid(&dense, map.nk, map.na));
            }
        }
    }

    /// Gentle hills (slope below 0.04) under a 60° sun (tan e = 1.73): a
    /// ray toward the sun rises faster than the terrain anywhere, so L is the
    /// ground itself at every node, also at the padding nodes (the edge
    /// height beats any upstream value lowered by the ray's rise), and no
    /// block is stored. What remains is 24 B per column (its first ray, the
    /// ground row and fraction), 4 B per 256-node block and the tile tables:
    /// 2.1–2.6 % of the dense `4·na·nk` bytes for 401 × 301 nodes (measured),
    /// asserted below 5 %.
    #[test]
    fn gentle_terrain_under_a_high_sun_stores_no_block() {
        let field = Arc::new(
            HeightField::from_fn(0.0, 0.0, 25.0, 401, 301, |x, y| {
                500.0 + 40.0 * (x / 3000.0).sin() * (y / 2500.0).cos()
            })
            .unwrap(),
        );
        assert!(max_slope(&field) < 0.04);
        for az_deg in [30.0f64, 100.0, 200.0, 290.0] {
            let map =
                LowestLitAltitudeMap::build(field.clone(), az_deg.to_radians(), 60f64.to_radians())
                    .unwrap();
            let dense_bytes = 4 * map.na * map.nk;
            println!(
                "az {az_deg}: {} B against {dense_bytes} B dense",
                map.memory_bytes()
            );
            assert_eq!(map.stored_block_count(), 0, "az {az_deg}");
            assert!(
                map.memory_bytes() * 20 < dense_bytes,
                "az {az_deg}: {} B against {dense_bytes} B dense",
                map.memory_bytes()
            );
        }
    }

    /// The clearance tests' rough range as a shared field.
    fn rough_range_field() -> Arc<HeightField> {
        Arc::new(
            crate::clearance::tests::rough_range()
                .generate_height_field()
                .unwrap(),
        )
    }

    /// The tile early-out of `is_lit` never changes an answer: random points at
    /// every altitude from under the ground to far above the peaks, many at
    /// the map's own L, for suns from every side.
    #[test]
    fn is_lit_with_tiles_equals_the_full_query() {
        let field = rough_range_field();
        let (x0, x1, y0, y1) = field.extent_m();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut early = 0;
        for case in 0..24 {
            let az = case as f64 * 0.27;
            let el = [0.05, 0.3, 0.8, 1.3][case % 4];
            let map = LowestLitAltitudeMap::build(field.clone(), az, el).unwrap();
            for n in 0..4000 {
                let x = rng.random_range(x0..=x1);
                let y = rng.random_range(y0..=y1);
                let l = map.lowest_lit_altitude_m(x, y);
                let z = if n % 2 == 0 {
                    l + rng.random_range(-3.0..3.0)
                } else {
                    rng.random_range(field.min_height_m() - 50.0..field.max_height_m() + 500.0)
                };
                if z > field.max_height_m() {
                    early += 1;
                }
                assert_eq!(
                    map.is_lit(x, y, z),
                    z >= l,
                    "({x}, {y}, {z}) az {az} el {el}"
                );
            }
        }
        assert!(early > 1000);
    }

    /// Flat ground at 0 m over 6 km × 6 km (20 m cells) with a 900 m block
    /// over `x` × `y` [m].
    fn flat_with_block(
        x: std::ops::RangeInclusive<f64>,
        y: std::ops::RangeInclusive<f64>,
    ) -> Arc<HeightField> {
        Arc::new(
            HeightField::from_fn(0.0, 0.0, 20.0, 301, 301, |px, py| {
                if x.contains(&px) && y.contains(&py) {
                    900.0
                } else {
                    0.0
                }
            })
            .unwrap(),
        )
    }

    /// Flat ground at 0 m with one line of nodes at 100 m: along column
    /// 20 (x = 1000 m) if `north_south`, else along row 20 (y = 1000 m).
    fn wall(north_south: bool) -> HeightField {
        HeightField::from_fn(0.0, 0.0, 50.0, 41, 41, |x, y| {
            let on = if north_south {
                x == 1000.0
            } else {
                y == 1000.0
            };
            if on {
                100.0
            } else {
                0.0
            }
        })
        .unwrap()
    }

    #[test]
    fn wall_with_sun_at_45_degrees_shades_the_expected_band() {
        // Sun in the east at 45°: west of the wall (a tent 100 m high, 100 m
        // wide at the base) at distance D from its crest the ray grazes the
        // crest at height 100 − D, so L = 100 − D for D ≤ 100 and the ground
        // (0 m) is shaded exactly for 0 < D < 100; east of it nothing shades.
        for (north_south, azimuth) in [(true, FRAC_PI_2), (false, 0.0)] {
            let field = Arc::new(wall(north_south));
            let map = LowestLitAltitudeMap::build(field.clone(), azimuth, FRAC_PI_4).unwrap();
            let at = |d_west: f64| {
                if north_south {
                    (1000.0 - d_west, 700.0)
                } else {
                    (700.0, 1000.0 - d_west)
                }
            };
            for d_west in [
                -300.0, -50.0, 10.0, 25.0, 50.0, 75.0, 99.0, 100.0, 125.0, 400.0,
            ] {
                let (x, y) = at(d_west);
                let expected = if d_west >= 0.0 {
                    (100.0 - d_west).max(field.height_at_m(x, y).unwrap())
                } else {
                    field.height_at_m(x, y).unwrap()
                };
                let l = map.lowest_lit_altitude_m(x, y);
                assert!(
                    (l - expected).abs() < 1e-4,
                    "D = {d_west}: L = {l}, expected {expected}"
                );
            }
            let (x, y) = at(75.0);
            assert!(!map.is_lit(x, y, 0.0) && !map.is_lit(x, y, 24.99) && map.is_lit(x, y, 25.01));
            let (x, y) = at(125.0);
            assert!(map.is_lit(x, y, 0.0));
            let (x, y) = at(-200.0);
            assert!(map.is_lit(x, y, 0.0));
            // The brute force agrees.
            for d_west in [60.0, 75.0, 90.0, 110.0] {
                let (x, y) = at(d_west);
                for z in [0.0, 5.0, 20.0, 45.0] {
                    assert_eq!(
                        map.is_lit(x, y, z),
                        is_lit_brute_force(&field, x, y, z, azimuth, FRAC_PI_4, 1.0),
                        "D {d_west} z {z}"
                    );
                }
            }
        }
    }

    #[test]
    fn diagonal_sun_past_a_spike_golden() {
        // A single 100 m node at (1000, 1000) on flat 0 m ground; the sun in
        // the north-east at 45°. On the diagonal south-west of the spike at
        // horizontal distance D, the ray meets the spike at height z + D, and
        // the bilinear hat (100 t² along the diagonal, steeper than 1 near
        // the top) is lower elsewhere on the ray, so L = 100 − D.
        let field = Arc::new(
            HeightField::from_fn(0.0, 0.0, 50.0, 41, 41, |x, y| {
                if x == 1000.0 && y == 1000.0 {
                    100.0
                } else {
                    0.0
                }
            })
            .unwrap(),
        );
        let map = LowestLitAltitudeMap::build(field.clone(), FRAC_PI_4, FRAC_PI_4).unwrap();
        for t in [10.0, 25.0, 50.0, 60.0] {
            let d = t * std::f64::consts::SQRT_2;
            let l = map.lowest_lit_altitude_m(1000.0 - t, 1000.0 - t);
            assert!(
                (l - (100.0 - d)).abs() < 1e-3,
                "t = {t}: {l} vs {}",
                100.0 - d
            );
        }
        // 40 m beside the diagonal the ray passes the spike's flank.
        for (x, y) in [(960.0, 920.0), (950.0, 990.0)] {
            let l = map.lowest_lit_altitude_m(x, y);
            let mut lo = -10.0;
            let mut hi = 100.0;
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if is_lit_brute_force(&field, x, y, mid, FRAC_PI_4, FRAC_PI_4, 0.1) {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            assert!((l - hi).abs() < 2.0, "({x}, {y}): map {l}, brute {hi}");
        }
    }

    #[test]
    fn sun_below_horizon_lights_nothing() {
        let field = Arc::new(wall(true));
        for e in [0.0, -0.1] {
            let map = LowestLitAltitudeMap::build(field.clone(), 1.0, e).unwrap();
            assert!(!map.is_lit(100.0, 100.0, 1e6));
            assert!(!is_lit_brute_force(&field, 100.0, 100.0, 1e6, 1.0, e, 1.0));
        }
        assert!(LowestLitAltitudeMap::build(field.clone(), f64::NAN, 0.3).is_err());
        assert!(LowestLitAltitudeMap::build(field.clone(), 0.0, f64::INFINITY).is_err());
        let map = LowestLitAltitudeMap::build(field.clone(), 1.0, 0.5).unwrap();
        assert!(
            !map.is_lit(100.0, 100.0, -1.0),
            "below the ground is never lit"
        );
        assert!(!map.is_lit(100.0, 100.0, f64::NAN));
        assert!(map.is_lit(-10.0, 100.0, 0.0), "outside the field is lit");
    }

    pub(crate) fn rough_field() -> HeightField {
        SyntheticRange::rough_shadow_test_range()
            .generate_height_field()
            .unwrap()
    }

    /// A day of sun: elevation 5° → 80° → 5°, azimuth from 100° through
    /// north (0°) to 260°, over 12 hours.
    fn test_sun(t_s: f64) -> (f64, f64) {
        let f = (t_s / 43_200.0).clamp(0.0, 1.0);
        let elevation = (5.0 + 75.0 * (PI * f).sin()).to_radians();
        let azimuth = (100.0 - 200.0 * f).to_radians();
        (azimuth, elevation)
    }

    /// The largest gradient of the bilinear surface (at a cell corner: the
    /// gradient of a bilinear patch is affine, so its norm is largest there).
    pub(crate) fn max_slope(field: &HeightField) -> f64 {
        let c = field.cell_size_m();
        let mut g: f64 = 0.0;
        for row in 0..field.nrows() - 1 {
            for col in 0..field.ncols() - 1 {
                let [h00, h10, h01, h11] = field.cell_corner_heights_m(col, row);
                let (s, n, w, e) = (h10 - h00, h11 - h01, h01 - h00, h11 - h10);
                for (gx, gy) in [(s, w), (s, e), (n, w), (n, e)] {
                    g = g.max(gx.hypot(gy) / c);
                }
            }
        }
        g
    }

    #[test]
    fn a_lit_ball_shrunk_away_from_shade_is_lit_throughout() {
        // Flat ground at 0 m with one 900 m tower of 3 × 3 nodes (20 m
        // cells); the sun 0.5 rad high from 250° casts its shade, a strip
        // some 50 m wide, 1.6 km to the east-north-east. Points 20–400 m
        // above the ground around it: their ground ball reaches to the
        // tower's tiles, and where the shade lies within it the certificate
        // falls back to a ball of 0.4 of it, which must still hold no shade.
        let field = flat_with_block(2980.0..=3020.0, 2980.0..=3020.0);
        let map = LowestLitAltitudeMap::build(field.clone(), 250f64.to_radians(), 0.5).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        let mut shrunk = 0;
        for _ in 0..4000 {
            let x = rng.random_range(2000.0..5500.0);
            let y = rng.random_range(2000.0..5000.0);
            let z = rng.random_range(20.0..400.0);
            let Some(r) = map.lit_radius_m(x, y, z) else {
                continue;
            };
            let (gx, gy) = map.grid_coordinates(&field, x, y);
            let ground_r = map.ground_tiles.ball_radius_at_or_above_m(
                (gx, gy),
                z,
                field.cell_size_m(),
                (field.ncols(), field.nrows()),
            );
            shrunk += usize::from(r > 0.0 && r <= 0.4 * ground_r);
            for n in 0..200 {
                // Every other point on the surface.
                let q =
                    crate::tile_maxima::tests::point_of_ball(&mut rng, [x, y, z], r, n % 2 == 0);
                assert!(
                    map.is_lit(q[0], q[1], q[2]),
                    "{q:?} in the ball of radius {r} m around ({x}, {y}, {z})"
                );
            }
        }
        assert!(shrunk > 100, "{shrunk} balls shrunk away from the shade");
    }

    #[test]
    fn a_shade_ball_stays_inside_a_broad_shadow() {
        // Flat ground at 0 m and a 900 m block 400 m × 2 km (20 m cells); the
        // sun 0.3 rad high in the west casts a shadow 2 km wide and some
        // 2.9 km long to the east. Points in and around it at every depth:
        // a shade ball must end where the lit ground begins, at the shadow's
        // sides and its far end.
        let field = flat_with_block(2800.0..=3200.0, 2000.0..=4000.0);
        let map = LowestLitAltitudeMap::build(field.clone(), 270f64.to_radians(), 0.3).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(43);
        let mut balls = 0;
        for _ in 0..6000 {
            let x = rng.random_range(3200.0..6000.0);
            let y = rng.random_range(1500.0..4500.0);
            let l = map.lowest_lit_altitude_m(x, y);
            let z = rng.random_range(1.0..l.max(2.0));
            let Some(r) = map.shade_radius_m(x, y, z) else {
                continue;
            };
            balls += usize::from(r > 100.0);
            for k in 0..100 {
                // Every other point on the surface.
                let q =
                    crate::tile_maxima::tests::point_of_ball(&mut rng, [x, y, z], r, k % 2 == 0);
                assert!(
                    !map.is_lit(q[0], q[1], q[2]),
                    "{q:?} in the shade ball of radius {r} m around ({x}, {y}, {z})"
                );
            }
        }
        assert!(balls > 500, "{balls} shade balls wider than 100 m");
    }

    #[test]
    fn every_point_of_a_certified_shade_ball_is_in_shade() {
        let field = rough_range_field();
        let (x0, x1, y0, y1) = field.extent_m();
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        let (mut wide, mut balls) = (0, 0);
        for case in 0..16 {
            let az = case as f64 * 0.41 + 0.2;
            let el = [0.05, 0.12, 0.3, 0.9][case % 4];
            let map = LowestLitAltitudeMap::build(field.clone(), az, el).unwrap();
            for n in 0..3000 {
                // Mostly points under the shade's top, some near the ground
                // and some near the map's edges.
                let (x, y) = if n % 10 == 0 {
                    (x0 + rng.random_range(0.0..60.0), rng.random_range(y0..=y1))
                } else {
                    (rng.random_range(x0..=x1), rng.random_range(y0..=y1))
                };
                let l = map.lowest_lit_altitude_m(x, y);
                let z = l - rng.random_range(-20.0..600.0);
                let certified = map.shade_radius_m(x, y, z);
                assert_eq!(certified.is_some(), !map.is_lit(x, y, z), "({x}, {y}, {z})");
                let (lit, r) = map.sight_radius_m(x, y, z);
                assert_eq!(lit, map.is_lit(x, y, z), "({x}, {y}, {z})");
                if !lit {
                    assert_eq!(Some(r), certified, "({x}, {y}, {z})");
                }
                let Some(r) = certified else { continue };
                balls += usize::from(r > 0.0);
                wide += usize::from(r > 150.0);
                for k in 0..20 {
                    // Every fourth point on the surface.
                    let q = crate::tile_maxima::tests::point_of_ball(
                        &mut rng,
                        [x, y, z],
                        r,
                        k % 4 == 0,
                    );
                    assert!(
                        !map.is_lit(q[0], q[1], q[2]),
                        "azimuth {az}, elevation {el}: {q:?} in the shade ball of radius {r} m around ({x}, {y}, {z})"
                    );
                }
            }
        }
        assert!(balls > 5000, "{balls} shade balls");
        assert!(wide > 1000, "{wide} shade balls wider than 150 m");

        // Under a sun below the horizon nothing is lit: the ball is unbounded.
        let dark = LowestLitAltitudeMap::build(field.clone(), 1.0, -0.1).unwrap();
        assert_eq!(dark.shade_radius_m(100.0, 200.0, 1e4), Some(f64::INFINITY));
        assert_eq!(
            dark.sight_radius_m(100.0, 200.0, 1e4),
            (false, f64::INFINITY)
        );
        // Outside the field everything is lit.
        let lit = LowestLitAltitudeMap::build(field.clone(), 1.0, 0.3).unwrap();
        assert_eq!(lit.shade_radius_m(x0 - 10.0, y0, 0.0), None);
    }

    /// `lit_radius_m` answers as `is_lit` at the point, and every point of
    /// the ball it certifies is lit by `is_lit`, for suns on every side
    /// (either primary axis, either sign of the shear, low and high), on
    /// seeded random points of a rough range; a cache's ball holds until its
    /// slice ends and no later.
    #[test]
    fn every_point_of_a_certified_lit_ball_is_lit() {
        let field = rough_range_field();
        let (x0, x1, y0, y1) = field.extent_m();
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let mut wide = 0;
        for case in 0..16 {
            let az = case as f64 * 0.41;
            let el = [0.08, 0.35, 0.9, 1.4][case % 4];
            let map = LowestLitAltitudeMap::build(field.clone(), az, el).unwrap();
            for _ in 0..3000 {
                let x = rng.random_range(x0..=x1);
                let y = rng.random_range(y0..=y1);
                let z = map.lowest_lit_altitude_m(x, y) + rng.random_range(-20.0..700.0);
                let certified = map.lit_radius_m(x, y, z);
                assert_eq!(certified.is_some(), map.is_lit(x, y, z), "({x}, {y}, {z})");
                let Some(r) = certified else { continue };
                wide += usize::from(r > 150.0);
                for _ in 0..20 {
                    let q = crate::tile_maxima::tests::point_in_ball(&mut rng, [x, y, z], r);
                    assert!(
                        map.is_lit(q[0], q[1], q[2]),
                        "azimuth {az}, elevation {el}: {q:?} in the ball of radius {r} m around ({x}, {y}, {z})"
                    );
                }
            }
        }
        assert!(wide > 2000, "{wide} balls wider than 150 m");

        let slice_s = 300.0;
        let cache = ShadowCache::new(field.clone(), Box::new(test_sun), slice_s, 43_200.0).unwrap();
        let top = field.max_height_m() + 2000.0;
        for _ in 0..2000 {
            let t = rng.random_range(0.0..43_200.0);
            let ball = cache
                .lit_ball(5000.0, 4000.0, top, t)
                .expect("lit far above the range");
            let slice = cache.slice_index(t);
            assert_eq!(cache.slice_index(ball.until_s), slice, "t = {t}");
            assert!(ball.until_s >= t);
            if slice + 1 < cache.slice_count() {
                assert!(ball.until_s > (slice as f64 + 1.0) * slice_s - 1e-6);
            } else {
                assert_eq!(ball.until_s, f64::INFINITY);
            }
        }
    }

    #[test]
    fn agrees_with_brute_force_on_100k_random_points() {
        let field = Arc::new(rough_field());
        let slice_s = 300.0;
        let cache = ShadowCache::new(field.clone(), Box::new(test_sun), slice_s, 43_200.0).unwrap();
        let g = max_slope(&field);
        let c = field.cell_size_m();
        let mut rng = ChaCha8Rng::seed_from_u64(4242);
        let (n, mut disagree, mut shaded) = (100_000, 0usize, 0usize);
        let mut worst_gap: f64 = 0.0;
        let top = field.max_height_m() + 100.0;
        for _ in 0..n {
            let t = rng.random_range(0.0..43_200.0);
            let x = rng.random_range(0.0..=10_000.0);
            let y = rng.random_range(0.0..=8_000.0);
            let ground = field.height_at_m(x, y).unwrap();
            // Half the points in the lowest 300 m, where the shadows are.
            let z = if rng.random_bool(0.5) {
                rng.random_range(ground..ground + 300.0)
            } else {
                rng.random_range(ground..top)
            };
            let map = cache.map_at_time(t);
            let (az, el) = (map.azimuth_rad(), map.elevation_rad());
            let brute = is_lit_brute_force(&field, x, y, z, az, el, c / 4.0);
            let lit = cache.is_lit(x, y, z, t);
            if !brute {
                shaded += 1;
            }
            if lit != brute {
                disagree += 1;
                let gap = (z - map.lowest_lit_altitude_m(x, y)).abs();
                worst_gap = worst_gap.max(gap);
                let bound = g * c / std::f64::consts::SQRT_2 + (g + el.tan()) * c / 8.0;
                assert!(gap <= bound, "disagreement {gap} m from the shadow edge at ({x}, {y}, {z}), t = {t}: bound {bound}");
            }
        }
        let agreement = 1.0 - disagree as f64 / n as f64;
        println!("shadow: agreement {:.5} ({disagree} of {n}; {:.4} of the {shaded} shaded points), worst |z − L| at a disagreement {worst_gap:.2} m, max slope {g:.2}, maps built {}", agreement, disagree as f64 / shaded as f64, cache.built_slice_count());
        assert!(shaded > 2_000, "the test must exercise shadows: {shaded}");
        assert!(agreement >= 0.999, "agreement {agreement}");
    }

    #[test]
    fn cache_builds_lazily_at_mid_slice_and_is_shared_between_threads() {
        let field = Arc::new(rough_field());
        let cache = ShadowCache::new(field.clone(), Box::new(test_sun), 60.0, 3600.0).unwrap();
        assert_eq!(cache.slice_count(), 60);
        assert_eq!(cache.built_slice_count(), 0);
        assert_eq!(cache.slice_index(-5.0), 0);
        assert_eq!(cache.slice_index(59.9), 0);
        assert_eq!(cache.slice_index(60.0), 1);
        assert_eq!(cache.slice_index(1e9), 59);
        assert_eq!(cache.slice_index(f64::NAN), 0);
        let (az, el) = test_sun(90.0);
        let direct = LowestLitAltitudeMap::build(field.clone(), az, el).unwrap();
        std::thread::scope(|scope| {
            for worker in 0..4 {
                let cache = &cache;
                let direct = &direct;
                scope.spawn(move || {
                    for i in 0..200 {
                        let x = 100.0 + 47.0 * i as f64 + worker as f64;
                        let y = 7900.0 - 31.0 * i as f64;
                        assert_eq!(
                            cache.lowest_lit_altitude_m(x, y, 61.0 + worker as f64),
                            direct.lowest_lit_altitude_m(x, y)
                        );
                    }
                });
            }
        });
        assert_eq!(cache.built_slice_count(), 1);
        assert!(ShadowCache::new(field.clone(), Box::new(test_sun), 0.0, 10.0).is_err());
        assert!(ShadowCache::new(field, Box::new(test_sun), 1.0, f64::NAN).is_err());
    }

    #[test]
    #[ignore = "measurement: cargo test -p solar-uav-world shadow_error_statistics -- --ignored --nocapture"]
    fn shadow_error_statistics() {
        let field = Arc::new(rough_field());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for elevation_deg in [5.0f64, 15.0, 45.0, 80.0] {
            let mut errors = Vec::new();
            for _ in 0..2000 {
                let az = rng.random_range(0.0..2.0 * PI);
                let map =
                    LowestLitAltitudeMap::build(field.clone(), az, elevation_deg.to_radians())
                        .unwrap();
                let x = rng.random_range(0.0..=10_000.0);
                let y = rng.random_range(0.0..=8_000.0);
                let (mut lo, mut hi) =
                    (field.height_at_m(x, y).unwrap(), field.max_height_m() + 1.0);
                if is_lit_brute_force(&field, x, y, lo, az, elevation_deg.to_radians(), 1.0) {
                    continue;
                }
                for _ in 0..30 {
                    let mid = 0.5 * (lo + hi);
                    if is_lit_brute_force(&field, x, y, mid, az, elevation_deg.to_radians(), 1.0) {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                errors.push(map.lowest_lit_altitude_m(x, y) - hi);
            }
            if errors.is_empty() {
                println!("elevation {elevation_deg}°: no shaded points");
                continue;
            }
            let mut abs: Vec<f64> = errors.iter().map(|e| e.abs()).collect();
            abs.sort_by(f64::total_cmp);
            let mean = errors.iter().sum::<f64>() / errors.len() as f64;
            println!(
                "elevation {elevation_deg}°: {} shaded points, L_map − L_brute(1 m): mean {mean:.3}, |.| median {:.3} p99 {:.3} max {:.3}",
                abs.len(),
                abs[abs.len() / 2],
                abs[abs.len() * 99 / 100],
                abs[abs.len() - 1]
            );
        }
    }
}
