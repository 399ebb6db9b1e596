//! Euclidean terrain clearance, eq. (3): `min_{q∈S} ‖p − q‖ ≥ d_s`.
//!
//! # What is computed
//!
//! For a point `p = (x, y, z)` above the surface, `dist(p, S) ≥ d` holds iff
//! `z ≥ H(x, y)` with
//!
//! ```text
//! H(p) = max over q in the field, |q − p| ≤ d, of  h(q) + φ(|q − p|),     φ(r) = √(d² − r²)
//! ```
//!
//! the upper envelope of all balls of radius `d` centred on the surface (a
//! max-filter of h with a hemispherical structuring element). The terrain
//! ends at the node extent: S is only the bilinear surface over it.
//! [`ClearanceMap`] stores an upper bound of H at the nodes of a grid `s`
//! metres apart (`s = c/k`, `k` subdivisions of the terrain cell `c`), and a
//! query is one bilinear interpolation of four stored values: O(1), no
//! allocation. `is_clear(p)` is `z ≥ stored interpolation`.
//!
//! # Construction (all exact, no sampling)
//!
//! 1. **Upper triangulation T⁺.** In a cell with corners h00, h10, h01, h11
//!    the bilinear patch is `h00 + (h10−h00)ξ + (h01−h00)ζ + e ξζ`,
//!    `e = h00 − h10 − h01 + h11`. Since `max(0, ξ+ζ−1) ≤ ξζ ≤ min(ξ, ζ)` on
//!    the unit square, the two planes through the corners split along the
//!    SW–NE diagonal bound the patch from above when `e ≥ 0`, and the two
//!    split along the SE–NW diagonal when `e < 0`. So `T⁺ ≥ h` everywhere,
//!    with equality on all grid lines and `T⁺ − h ≤ |e|/4`.
//! 2. **H of T⁺ at the map nodes, exactly.** The maximiser q* of
//!    `T⁺(q) + φ(|q − p|)` lies in the interior of a triangle, in the interior
//!    of an edge, or at a vertex. In a triangle with gradient g the only
//!    interior stationary point is `q = p + d g/√(1+|g|²)`, value
//!    `plane(p) + d√(1+|g|²)`; on an edge of slope m at perpendicular
//!    distance ρ⊥ from p, with `R = √(d² − ρ⊥²)`, it is at
//!    `u* = u_p + R m/√(1+m²)` along the edge, value `z_a + m u_p + R√(1+m²)`;
//!    at a vertex it is `h_v + φ(|v − p|)`. Every such candidate is the value
//!    of a real surface point within `d`, so each is ≤ H, and the largest one
//!    is `H_{T⁺}(p)`. Candidates are scattered from each primitive to the map
//!    nodes where they apply.
//! 3. **Pruning.** If the terrain slope is at most G along the segment from
//!    p to q*, then `|q* − p| ≤ ρ_G = dG/√(1+G²)`: moving from q* toward p
//!    by δ lowers T⁺ by at most Gδ and raises φ by `φ'(r)δ`, so a maximiser
//!    needs `r/√(d² − r²) ≤ G`. Vertex and edge candidates farther than
//!    `ρ_G` (G the largest triangle slope within d of the primitive) can
//!    never be the maximum and are skipped. So are two kinds of primitives
//!    that never hold a maximiser (exact tests on f32 height differences):
//!    an interior vertex below the mean of its two neighbours along x or
//!    along y (along that line `T⁺ + φ` rises on one side of it), and an
//!    interior grid edge that is a strict valley of T⁺ (near it T⁺ is the
//!    larger of two planes, so a maximiser inside it would be a stationary
//!    point of both `plane + φ`, forcing equal gradients). Face candidates
//!    are taken up to 10⁻⁹ c outside their triangle, which can only raise
//!    the map, so that rounding never drops a maximiser on a border.
//! 4. **Interpolation margin.** Let p lie in a map cell with corners c_i and
//!    bilinear weights w_i, q* the maximiser of `H_{T⁺}(p)`, `|q* − p| ≤ ρ_G`,
//!    and G the largest slope within `d + s√2` of the cell. For each corner,
//!    walking from q* toward c_i to the point at distance `r' ≤ min(|q*−c_i|, d)`
//!    from c_i gives `H(c_i) ≥ T⁺(q*) + β(|q* − c_i|)` with
//!    `β(r) = φ(r)` for `r ≤ ρ_G` and `φ(ρ_G) − G(r − ρ_G)` beyond (the sphere
//!    continued by its tangent cone). Also `H(p) = T⁺(q*) + β(|q* − p|)`. So
//!    `H(p) − Σ w_i H(c_i) ≤ B(p) − Σ w_i B(c_i)` with `B(x) = β(|x − q*|)`,
//!    a concave function whose Hessian eigenvalues lie in `[−κ, 0]`,
//!    `κ = (1+G²)^{3/2}/d` (the sphere's radial curvature at ρ_G; the cone's
//!    is smaller), and which is G-Lipschitz. Linear interpolation error along
//!    x then along y gives
//!
//!    ```text
//!    H(p) − Σ w_i H(c_i) ≤ m(G) = min( κ s²/4 ,  G s/√2 )
//!    ```
//!
//!    (the second from `Σ w_i |c_i − p| ≤ s/√2`). Each stored node value is
//!    `H_{T⁺}(node) + max m over its adjacent map cells + 10⁻⁴ m`, rounded up
//!    to `f32`.
//!
//! # Guarantee (conservative, no tolerance)
//!
//! `h ≤ T⁺` gives `H_h ≤ H_{T⁺}`, and step 4 gives
//! `H_{T⁺}(p) ≤ Σ w_i stored(c_i)`. So `is_clear(p)` ⇒ `z ≥ H_h(p)` ⇒ the
//! Euclidean distance from p to the bilinear surface is at least `d`. The
//! 10⁻⁴ m absorbs floating-point rounding (relative 10⁻¹⁵ in f64); stored
//! values are rounded up, never to nearest.
//!
//! # Margin (how much higher than the exact H it may demand)
//!
//! `stored − H_h ≤ m + G s/√2 + τ/4 + 10⁻⁴ m + f32 rounding`, with τ the
//! largest |e| within `d + s√2` (T⁺ above h), `G s/√2` the interpolation
//! overshoot of the G-Lipschitz H at its creases (V valleys), and m the
//! interpolation margin of its neighbouring cells. It is stored per terrain
//! cell ([`ClearanceMap::discretisation_margin_at_m`]); its maximum is
//! [`ClearanceMap::discretisation_margin_m`]. With `d = 100 m`, `s = 25 m`:
//! m = 0 on flat ground, 1.7 m at slope 0.25, 2.2 m at 0.5, 4.4 m at 1
//! (45°), 17.5 m at 2, 49 m at 3; m scales with s², so a finer map
//! ([`ClearanceMap::build_with_subdivision`]) shrinks it fast. A dense
//! numerical search of the same worst case gives 1.8, 2.5, 5.4 and 9.5 m at
//! slopes 0.5, 1, 2, 3: m is sound but up to 5× pessimistic on steep
//! ground. The crease term `G s/√2` is the worst case of a sharp V valley;
//! smooth terrain stays far below the stated bound.
//!
//! Measured (`cargo test -p solar-uav-world clearance_margin_statistics --
//! --ignored --nocapture`, stored value minus a brute-force H sampled every
//! 0.5 m, which is itself slightly low): on the built-in 40 × 30 km range
//! (slope ≤ 1.06) with d = 107.5 m, s = 25 m: min 0.23, median 1.7, p99 3.9,
//! max 4.4 m, never negative. On a deliberately rough 6 × 5 km test range
//! (slope up to 3.1): median 4.0, p99 47, max 57 m at s = 25 m; median 1.6,
//! p99 12, max 17 m at s = 12.5 m.
//!
//! # Cost
//!
//! Build O(cells · (ρ_G/s)²) — every primitive scatters to the map nodes
//! within ρ_G ≤ d — plus separable max-filters, on all cores (bands of map
//! rows; the result does not depend on the number of threads); query O(1),
//! one bilinear interpolation, no allocation. Measured in the test profile
//! (opt-level 2, debug assertions) on 2 cores: 0.35 s for
//! the built-in 801 × 601 range (1601 × 1201 map nodes), 0.6 s for a rough
//! 801 × 801 range, 8.8 s for a 3601 × 3601 grid at 30 m (k = 1); a query
//! 18 ns along a path, about 45 ns at random places (cache misses).
//! Memory: 4 bytes per map node and 4 per terrain cell.

use crate::error::WorldError;
use crate::height_field::{bilinear, HeightField};

/// Added to every stored value to absorb floating-point rounding [m].
pub const ROUNDING_ALLOWANCE_M: f64 = 1e-4;

/// Largest number of map nodes [`ClearanceMap::build`] chooses by itself
/// (64 MiB of `f32`); finer subdivisions are reduced until the map fits.
pub const DEFAULT_MAX_MAP_NODES: u64 = 1 << 24;

/// Hard limit on map nodes for [`ClearanceMap::build_with_subdivision`].
pub const MAX_MAP_NODES: u64 = 1 << 28;

/// The default map spacing is at most `d_s / DEFAULT_SPACING_DIVISOR`.
pub const DEFAULT_SPACING_DIVISOR: f64 = 4.0;

/// Largest safety distance a map is built for, in map cells: its scatter
/// tables hold the square of this many entries.
pub const MAX_RADIUS_IN_MAP_CELLS: f64 = 4096.0;

/// The minimum safe altitude map of eq. (3): `z ≥ map(x, y)` guarantees a
/// Euclidean distance of at least `d_s` to the bilinear terrain surface.
#[derive(Clone)]
pub struct ClearanceMap {
    safety_distance_m: f64,
    x0_m: f64,
    y0_m: f64,
    x_max_m: f64,
    y_max_m: f64,
    map_cell_size_m: f64,
    inverse_map_cell_size: f64,
    subdivision: usize,
    ni: usize,
    nj: usize,
    values_m: Vec<f32>,
    tiles: crate::tile_maxima::TileMaxima,
    terrain_cell_size_m: f64,
    terrain_cells_x: usize,
    terrain_cells_y: usize,
    margin_bound_m: Vec<f32>,
    max_margin_bound_m: f64,
    max_interpolation_margin_m: f64,
}

// Debug shows parameters and sizes (not the stored values).
summary_debug!(ClearanceMap, |this| {
    safety_distance_m: this.safety_distance_m,
    map_cell_size_m: this.map_cell_size_m,
    map_dimensions: (this.ni, this.nj),
    discretisation_margin_m: this.max_margin_bound_m,
});

/// `x.floor() as i64` without the `floor` call the baseline x86-64
/// instruction set needs: truncate, then step down where the truncation lies
/// above `x`. The same value for every `x` (saturating at the ends of i64,
/// 0 for NaN, as the cast does).
#[inline(always)]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// `x.ceil() as i64` the same way: truncate, then step up where the
/// truncation lies below `x`.
#[inline(always)]
fn ceil_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) < x {
        t.saturating_add(1)
    } else {
        t
    }
}

/// One of the four triangles a cell of T⁺ can have, named by where it lies
/// in the cell (local coordinates ξ east, ζ north, both in [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq)]
enum TriangleKind {
    /// ξ ≥ ζ, corners SW, SE, NE (SW–NE diagonal).
    LowerRight,
    /// ζ ≥ ξ, corners SW, NW, NE (SW–NE diagonal).
    UpperLeft,
    /// ξ + ζ ≤ 1, corners SW, SE, NW (SE–NW diagonal).
    LowerLeft,
    /// ξ + ζ ≥ 1, corners SE, NE, NW (SE–NW diagonal).
    UpperRight,
}

/// How far outside its triangle (in cell units) a face candidate is still
/// taken: the plane continued that far stays within `slope · 10⁻⁹ c` of T⁺
/// or above it, so this can only raise the map (safe), and it keeps
/// rounding from dropping a maximiser that lies on a triangle's border.
const TRIANGLE_SLACK: f64 = 1e-9;

impl TriangleKind {
    #[inline]
    fn contains_local_with_slack(self, xi: f64, zeta: f64) -> bool {
        let e = TRIANGLE_SLACK;
        if !(-e..=1.0 + e).contains(&xi) || !(-e..=1.0 + e).contains(&zeta) {
            return false;
        }
        match self {
            TriangleKind::LowerRight => xi >= zeta - e,
            TriangleKind::UpperLeft => zeta >= xi - e,
            TriangleKind::LowerLeft => xi + zeta <= 1.0 + e,
            TriangleKind::UpperRight => xi + zeta >= 1.0 - e,
        }
    }
}

/// A planar triangle of T⁺: its gradient and one corner on it.
#[derive(Debug, Clone, Copy)]
struct PlanarTriangle {
    kind: TriangleKind,
    gradient_x: f64,
    gradient_y: f64,
    /// Corner the plane is written from, 0 or 1 cells east / north of SW.
    reference_dx: f64,
    reference_dy: f64,
    reference_height_m: f64,
}

impl PlanarTriangle {
    fn slope(&self) -> f64 {
        self.gradient_x.hypot(self.gradient_y)
    }
}

/// The upper triangulation of one cell (step 1 of the module doc).
#[derive(Debug, Clone, Copy)]
struct UpperTriangulatedCell {
    /// True when split along the SW–NE diagonal (twist ≥ 0).
    sw_ne_diagonal: bool,
    triangles: [PlanarTriangle; 2],
    /// |h00 − h10 − h01 + h11| [m]; T⁺ − h ≤ twist/4 in this cell.
    twist_abs_m: f64,
}

/// The two planes through the corners that bound the bilinear patch from
/// above (step 1 of the module documentation).
fn upper_triangulation_of_cell(corners: [f64; 4], cell_size_m: f64) -> UpperTriangulatedCell {
    let [h00, h10, h01, h11] = corners;
    let twist = h00 - h10 - h01 + h11;
    let c = cell_size_m;
    let tri = |kind, gx: f64, gy: f64, rdx: f64, rdy: f64, rh: f64| PlanarTriangle {
        kind,
        gradient_x: gx / c,
        gradient_y: gy / c,
        reference_dx: rdx,
        reference_dy: rdy,
        reference_height_m: rh,
    };
    if twist >= 0.0 {
        UpperTriangulatedCell {
            sw_ne_diagonal: true,
            triangles: [
                tri(
                    TriangleKind::LowerRight,
                    h10 - h00,
                    h11 - h10,
                    0.0,
                    0.0,
                    h00,
                ),
                tri(TriangleKind::UpperLeft, h11 - h01, h01 - h00, 0.0, 0.0, h00),
            ],
            twist_abs_m: twist,
        }
    } else {
        UpperTriangulatedCell {
            sw_ne_diagonal: false,
            triangles: [
                tri(TriangleKind::LowerLeft, h10 - h00, h01 - h00, 0.0, 0.0, h00),
                tri(
                    TriangleKind::UpperRight,
                    h11 - h01,
                    h11 - h10,
                    1.0,
                    1.0,
                    h11,
                ),
            ],
            twist_abs_m: -twist,
        }
    }
}

/// Maximum over a square window of `radius` cells around each cell of a
/// row-major `nx × ny` array (separable: rows, then columns).
fn square_window_maximum(values: &[f32], nx: usize, ny: usize, radius: usize) -> Vec<f32> {
    let mut rows = vec![0.0; values.len()];
    for y in 0..ny {
        let line = &values[y * nx..(y + 1) * nx];
        for x in 0..nx {
            let lo = x.saturating_sub(radius);
            let hi = (x + radius).min(nx - 1);
            rows[y * nx + x] = line[lo..=hi]
                .iter()
                .copied()
                .fold(f32::NEG_INFINITY, f32::max);
        }
    }
    let mut out = vec![f32::NEG_INFINITY; values.len()];
    for y in 0..ny {
        let target = &mut out[y * nx..(y + 1) * nx];
        for yy in y.saturating_sub(radius)..=(y + radius).min(ny - 1) {
            for (o, &v) in target.iter_mut().zip(&rows[yy * nx..(yy + 1) * nx]) {
                *o = o.max(v);
            }
        }
    }
    out
}

/// `ρ_G = dG/√(1+G²)`: no maximiser lies farther than this from the query
/// point when the slope is at most G (step 3). Slightly enlarged against
/// rounding and capped at d.
fn maximiser_offset_bound_m(safety_distance_m: f64, slope: f64) -> f64 {
    let rho = safety_distance_m * slope / (1.0 + slope * slope).sqrt();
    (rho * (1.0 + 1e-9) + 1e-6).min(safety_distance_m)
}

/// `m(G) = min((1+G²)^{3/2} s²/(4d), G s/√2)`: the bound on
/// `H(p) − bilinear interpolation of H` inside a map cell of size s (step 4).
pub fn interpolation_margin_m(safety_distance_m: f64, map_cell_size_m: f64, slope: f64) -> f64 {
    let kappa = (1.0 + slope * slope).powf(1.5) / safety_distance_m;
    let curvature_bound = kappa * map_cell_size_m * map_cell_size_m / 4.0;
    let lipschitz_bound = slope * map_cell_size_m / std::f64::consts::SQRT_2;
    curvature_bound.min(lipschitz_bound)
}

/// The smallest `f32` not below `v`.
fn round_up_to_f32(v: f64) -> f32 {
    let f = v as f32;
    if (f as f64) >= v || !f.is_finite() {
        return f;
    }
    // next representable f32 above f
    if f == 0.0 {
        f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(f.to_bits() + 1)
    } else {
        f32::from_bits(f.to_bits() - 1)
    }
}

/// The map rows `j_lo..j_hi` under construction (one thread's band):
/// running maxima of the candidates.
struct MapBand<'v> {
    ni: i64,
    j_lo: i64,
    j_hi: i64,
    values: &'v mut [f64],
}

impl MapBand<'_> {
    /// Raises node (i, j) to `value` if it lies in the band.
    #[inline]
    fn raise(&mut self, i: i64, j: i64, value: f64) {
        if i >= 0 && i < self.ni && j >= self.j_lo && j < self.j_hi {
            let slot = &mut self.values[((j - self.j_lo) * self.ni + i) as usize];
            *slot = slot.max(value);
        }
    }

    /// Raises node (i, j), known to lie in the band.
    #[inline]
    fn raise_inside(&mut self, i: i64, j: i64, value: f64) {
        debug_assert!(i >= 0 && i < self.ni && j >= self.j_lo && j < self.j_hi);
        let slot = &mut self.values[((j - self.j_lo) * self.ni + i) as usize];
        *slot = slot.max(value);
    }
}

/// Everything the scatter steps share.
struct ScatterContext<'a> {
    field: &'a HeightField,
    d: f64,
    s: f64,
    k: i64,
    /// φ at map-node offsets: `phi[|dj| * (dmax+1) + |di|]`.
    phi_table: Vec<f64>,
    phi_table_width: usize,
    /// `√(d² − (n s/√2)²)` for diagonal perpendicular offsets n.
    diagonal_r_table: Vec<f64>,
    /// Largest slope over the cells within ⌈d/c⌉ cells of each cell; the
    /// maximum over a primitive's neighbouring cells bounds the slope within
    /// d of it (pruning, step 3).
    local_slope: &'a [f32],
}

impl ScatterContext<'_> {
    fn cells_x(&self) -> usize {
        self.field.ncols() - 1
    }

    fn cells_y(&self) -> usize {
        self.field.nrows() - 1
    }

    /// Largest `local_slope` over the cells with column in `cols` and row in
    /// `rows` (clipped to the grid).
    fn slope_over_cells(&self, cols: (i64, i64), rows: (i64, i64)) -> f64 {
        let mut g: f64 = 0.0;
        for cy in rows.0.max(0)..=rows.1.min(self.cells_y() as i64 - 1) {
            for cx in cols.0.max(0)..=cols.1.min(self.cells_x() as i64 - 1) {
                g = g.max(self.local_slope[cy as usize * self.cells_x() + cx as usize] as f64);
            }
        }
        g
    }

    /// Largest slope within d of node (col, row): its ≤ 4 cells' `local_slope`.
    fn slope_around_node(&self, col: usize, row: usize) -> f64 {
        let (c, r) = (col as i64, row as i64);
        self.slope_over_cells((c - 1, c), (r - 1, r))
    }

    #[inline]
    fn phi(&self, di: i64, dj: i64) -> f64 {
        self.phi_table
            [dj.unsigned_abs() as usize * self.phi_table_width + di.unsigned_abs() as usize]
    }

    /// True when node (col, row) lies strictly below the mean of its two
    /// neighbours along x or along y (and has all four). Such a vertex is
    /// never where the ball touches: along that grid line T⁺ has slopes
    /// a₋ < a₊ on either side of it, and φ is smooth there (|v − p| ≤ ρ < d),
    /// so `T⁺ + φ` restricted to the line increases on one side. (Sums of
    /// f32 heights are exact in f64, so the test is exact.)
    fn vertex_can_never_be_a_maximiser(&self, col: usize, row: usize) -> bool {
        let f = self.field;
        if col == 0 || row == 0 || col + 1 >= f.ncols() || row + 1 >= f.nrows() {
            return false;
        }
        let twice = 2.0 * f.node_height_m(col, row);
        f.node_height_m(col - 1, row) + f.node_height_m(col + 1, row) > twice
            || f.node_height_m(col, row - 1) + f.node_height_m(col, row + 1) > twice
    }

    /// True when the grid edge from node (col, row) along x (`along_x`) or
    /// y is interior and a strict valley of T⁺: the slope across it is larger
    /// on the far (north or east) side. No maximiser lies inside such an
    /// edge: near it T⁺ is the larger of the two planes, so a maximiser there
    /// would also be a stationary point of both `plane + φ`, forcing equal
    /// gradients. (Compared on exact differences of f32 heights.)
    fn edge_is_a_strict_valley(&self, col: usize, row: usize, along_x: bool) -> bool {
        let f = self.field;
        // Across-edge rise (times c) of the triangle of `cell` that holds
        // the cell's edge on side `near_side` (true: south / west edge).
        let across_rise = |ccol: usize, crow: usize, near_side: bool| -> f64 {
            let [h00, h10, h01, h11] = f.cell_corner_heights_m(ccol, crow);
            let sw_ne = h00 - h10 - h01 + h11 >= 0.0;
            match (along_x, near_side, sw_ne) {
                // Edge along x: the slope in y of the triangle on that edge.
                (true, true, true) => h11 - h10,   // LowerRight
                (true, true, false) => h01 - h00,  // LowerLeft
                (true, false, true) => h01 - h00,  // UpperLeft
                (true, false, false) => h11 - h10, // UpperRight
                // Edge along y: the slope in x of the triangle on that edge.
                (false, true, true) => h11 - h01,   // UpperLeft
                (false, true, false) => h10 - h00,  // LowerLeft
                (false, false, true) => h10 - h00,  // LowerRight
                (false, false, false) => h11 - h01, // UpperRight
            }
        };
        if along_x {
            if row == 0 || row + 1 >= f.nrows() {
                return false;
            }
            // Cell above holds the edge as its south edge, cell below as its north.
            across_rise(col, row, true) > across_rise(col, row - 1, false)
        } else {
            if col == 0 || col + 1 >= f.ncols() {
                return false;
            }
            across_rise(col, row, true) > across_rise(col - 1, row, false)
        }
    }

    /// All candidates that can land in the band: those of the terrain rows
    /// whose primitives reach it (every candidate lands within d + c of its
    /// primitive, i.e. ⌈d/s⌉ + k map rows).
    fn scatter_all_candidates_into(&self, map: &mut MapBand) {
        let reach = (self.d / self.s).ceil() as i64 + 2 * self.k;
        let lo = ((map.j_lo - reach).div_euclid(self.k) - 1).max(0) as usize;
        let hi = ((map.j_hi - 1 + reach).div_euclid(self.k) + 1).max(0) as usize;
        let rows = (lo, hi.min(self.field.nrows() - 1));
        self.scatter_vertex_candidates(map, rows);
        self.scatter_axis_edge_candidates(map, rows);
        self.scatter_diagonal_edge_candidates(map, rows);
        self.scatter_face_candidates(map, rows);
    }

    /// Vertex candidates `h_v + φ(|v − p|)` for `|v − p| ≤ ρ_G`.
    fn scatter_vertex_candidates(&self, map: &mut MapBand, rows: (usize, usize)) {
        let (s, k) = (self.s, self.k);
        let ni = map.ni;
        let width = self.phi_table_width;
        let dmax = (width - 1) as i64;
        for row in rows.0..=rows.1.min(self.field.nrows() - 1) {
            for col in 0..self.field.ncols() {
                if self.vertex_can_never_be_a_maximiser(col, row) {
                    continue;
                }
                let hv = self.field.node_height_m(col, row);
                let rho = maximiser_offset_bound_m(self.d, self.slope_around_node(col, row));
                let reach = floor_i64(rho / s).min(dmax);
                let (i0, j0) = (k * col as i64, k * row as i64);
                for dj in (-reach).max(map.j_lo - j0)..=reach.min(map.j_hi - 1 - j0) {
                    let rem = rho * rho - (dj as f64 * s).powi(2);
                    if rem < 0.0 {
                        continue;
                    }
                    let wi = floor_i64(rem.sqrt() / s).min(dmax);
                    let (lo, hi) = ((-wi).max(-i0), wi.min(ni - 1 - i0));
                    if lo > hi {
                        continue;
                    }
                    let phi_row = &self.phi_table[dj.unsigned_abs() as usize * width..][..width];
                    for di in lo..=hi {
                        map.raise_inside(
                            i0 + di,
                            j0 + dj,
                            hv + phi_row[di.unsigned_abs() as usize],
                        );
                    }
                }
            }
        }
    }

    /// Candidates of the interior of one grid-line edge from node `a` to the
    /// next node along x (`along_x`) or y.
    fn scatter_axis_edge(
        &self,
        map: &mut MapBand,
        col: usize,
        row: usize,
        along_x: bool,
        rho: f64,
    ) {
        let (s, k, c) = (self.s, self.k, self.field.cell_size_m());
        let ha = self.field.node_height_m(col, row);
        let hb = if along_x {
            self.field.node_height_m(col + 1, row)
        } else {
            self.field.node_height_m(col, row + 1)
        };
        let m = (hb - ha) / c;
        let stretch = (1.0 + m * m).sqrt();
        let m_hat = m / stretch;
        let dmax = (self.phi_table_width - 1) as i64;
        let reach = floor_i64(rho / s).min(dmax);
        let (i0, j0) = (k * col as i64, k * row as i64);
        // The edge's start along and across it, and the band's node ranges that way.
        let (i_range, j_range) = ((0, map.ni - 1), (map.j_lo, map.j_hi - 1));
        let (along0, across0, along_range, across_range) = if along_x {
            (i0, j0, i_range, j_range)
        } else {
            (j0, i0, j_range, i_range)
        };
        for n in (-reach).max(across_range.0 - across0)..=reach.min(across_range.1 - across0) {
            let perpendicular = n.unsigned_abs() as f64 * s;
            let r = self.phi(0, n);
            let offset = r * m_hat;
            if offset * offset + perpendicular * perpendicular > rho * rho {
                continue;
            }
            let lo = ceil_i64(-offset / s).max(along_range.0 - along0);
            let hi = floor_i64((c - offset) / s).min(along_range.1 - along0);
            let base = ha + r * stretch;
            for a in lo..=hi {
                let value = base + m * (a as f64 * s);
                if along_x {
                    map.raise_inside(along0 + a, across0 + n, value);
                } else {
                    map.raise_inside(across0 + n, along0 + a, value);
                }
            }
        }
    }

    /// Candidates of the interiors of all grid-line edges.
    fn scatter_axis_edge_candidates(&self, map: &mut MapBand, rows: (usize, usize)) {
        let (nc, nr) = (self.field.ncols(), self.field.nrows());
        for row in rows.0..=rows.1.min(nr - 1) {
            for col in 0..nc {
                let (c, r) = (col as i64, row as i64);
                if col + 1 < nc && !self.edge_is_a_strict_valley(col, row, true) {
                    // The cells around both ends: within d of the edge.
                    let g = self.slope_over_cells((c - 1, c + 1), (r - 1, r));
                    self.scatter_axis_edge(
                        map,
                        col,
                        row,
                        true,
                        maximiser_offset_bound_m(self.d, g),
                    );
                }
                if row + 1 < nr && !self.edge_is_a_strict_valley(col, row, false) {
                    let g = self.slope_over_cells((c - 1, c), (r - 1, r + 1));
                    self.scatter_axis_edge(
                        map,
                        col,
                        row,
                        false,
                        maximiser_offset_bound_m(self.d, g),
                    );
                }
            }
        }
    }

    /// Candidates of the interior of each cell's diagonal.
    fn scatter_diagonal_edge_candidates(&self, map: &mut MapBand, rows: (usize, usize)) {
        let (s, k, c) = (self.s, self.k, self.field.cell_size_m());
        let length = c * std::f64::consts::SQRT_2;
        let nmax = (self.diagonal_r_table.len() - 1) as i64;
        for row in rows.0..=rows.1.min(self.cells_y() - 1) {
            for col in 0..self.cells_x() {
                let [h00, h10, h01, h11] = self.field.cell_corner_heights_m(col, row);
                let cell = upper_triangulation_of_cell([h00, h10, h01, h11], c);
                // Start node, direction (dx, dy) of the diagonal.
                let (start_col, ha, hb, dx, dy) = if cell.sw_ne_diagonal {
                    (col, h00, h11, 1i64, 1i64)
                } else {
                    (col + 1, h10, h01, -1i64, 1i64)
                };
                let m = (hb - ha) / length;
                let stretch = (1.0 + m * m).sqrt();
                let m_hat = m / stretch;
                let (c, r) = (col as i64, row as i64);
                let rho = maximiser_offset_bound_m(
                    self.d,
                    self.slope_over_cells((c - 1, c + 1), (r - 1, r + 1)),
                );
                let reach = ((rho * std::f64::consts::SQRT_2 / s).floor() as i64).min(nmax);
                let (ia, ja) = (k * start_col as i64, k * row as i64);
                for n in -reach..=reach {
                    let perpendicular = n.unsigned_abs() as f64 * s / std::f64::consts::SQRT_2;
                    let r = self.diagonal_r_table[n.unsigned_abs() as usize];
                    let offset = r * m_hat;
                    if offset * offset + perpendicular * perpendicular > rho * rho {
                        continue;
                    }
                    let mut lo = (-offset * std::f64::consts::SQRT_2 / s).ceil() as i64;
                    let hi = ((length - offset) * std::f64::consts::SQRT_2 / s).floor() as i64;
                    if (lo - n).rem_euclid(2) != 0 {
                        lo += 1;
                    }
                    let base = ha + r * stretch;
                    let mut sigma = lo;
                    while sigma <= hi {
                        let a = (sigma * dx + n * dy) / 2;
                        let b = (sigma * dy - n * dx) / 2;
                        let along = sigma as f64 * s / std::f64::consts::SQRT_2;
                        map.raise(ia + a, ja + b, base + m * along);
                        sigma += 2;
                    }
                }
            }
        }
    }

    /// Candidates of the triangle interiors: `plane(p) + d√(1+|g|²)` where
    /// `p + d g/√(1+|g|²)` lies in the triangle.
    fn scatter_face_candidates(&self, map: &mut MapBand, rows: (usize, usize)) {
        let (s, k, c, d) = (self.s, self.k, self.field.cell_size_m(), self.d);
        for row in rows.0..=rows.1.min(self.cells_y() - 1) {
            for col in 0..self.cells_x() {
                let cell =
                    upper_triangulation_of_cell(self.field.cell_corner_heights_m(col, row), c);
                let (i0, j0) = (k * col as i64, k * row as i64);
                for t in &cell.triangles {
                    let (gx, gy) = (t.gradient_x, t.gradient_y);
                    let stretch = (1.0 + gx * gx + gy * gy).sqrt();
                    let (ox, oy) = (d * gx / stretch, d * gy / stretch);
                    let lift = d * stretch;
                    let slack = TRIANGLE_SLACK * c;
                    let ilo = ((-ox - slack) / s).ceil().max(-i0 as f64) as i64;
                    let ihi = ((c - ox + slack) / s).floor().min((map.ni - 1 - i0) as f64) as i64;
                    let jlo = ((-oy - slack) / s).ceil().max((map.j_lo - j0) as f64) as i64;
                    let jhi = ((c - oy + slack) / s)
                        .floor()
                        .min((map.j_hi - 1 - j0) as f64) as i64;
                    for b in jlo..=jhi {
                        let zeta = (b as f64 * s + oy) / c;
                        for a in ilo..=ihi {
                            let xi = (a as f64 * s + ox) / c;
                            if !t.kind.contains_local_with_slack(xi, zeta) {
                                continue;
                            }
                            let px = a as f64 * s - t.reference_dx * c;
                            let py = b as f64 * s - t.reference_dy * c;
                            map.raise_inside(
                                i0 + a,
                                j0 + b,
                                t.reference_height_m + gx * px + gy * py + lift,
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Step 1: the slope and the twist of the upper triangulation of each
/// terrain cell (row-major), rounded up to f32: a larger slope only
/// enlarges radii and margins.
fn cell_slopes_and_twists(field: &HeightField) -> (Vec<f32>, Vec<f32>) {
    let c = field.cell_size_m();
    let (cells_x, cells_y) = (field.ncols() - 1, field.nrows() - 1);
    let mut slope = Vec::with_capacity(cells_x * cells_y);
    let mut twist = Vec::with_capacity(cells_x * cells_y);
    for row in 0..cells_y {
        for col in 0..cells_x {
            let t = upper_triangulation_of_cell(field.cell_corner_heights_m(col, row), c);
            slope.push(round_up_to_f32(
                t.triangles[0].slope().max(t.triangles[1].slope()),
            ));
            twist.push(round_up_to_f32(t.twist_abs_m));
        }
    }
    (slope, twist)
}

/// The map's nodes over a terrain: safety distance, spacing and sizes.
struct MapGrid {
    /// Safety distance d [m].
    d: f64,
    /// Map node spacing s = c / k [m].
    s: f64,
    /// Subdivision k (map cells per terrain cell edge).
    k: usize,
    /// Map nodes along x and y.
    ni: usize,
    nj: usize,
    /// Terrain cells along x and y.
    cells_x: usize,
    cells_y: usize,
}

/// The stated margins of a map (`ClearanceMap::discretisation_margin_at_m`).
struct StatedMargins {
    /// Per terrain cell, row-major [m].
    per_cell_m: Vec<f32>,
    /// The largest of them [m].
    max_m: f64,
    /// The largest interpolation margin m(G) added anywhere [m].
    max_interpolation_m: f64,
}

impl MapGrid {
    /// The grid for `safety_distance_m` (finite, > 0) and `subdivision`
    /// (1 to 64, at most [`MAX_MAP_NODES`] nodes, d at most
    /// [`MAX_RADIUS_IN_MAP_CELLS`] map cells).
    fn checked(
        field: &HeightField,
        safety_distance_m: f64,
        subdivision: usize,
    ) -> Result<Self, WorldError> {
        if !(safety_distance_m.is_finite() && safety_distance_m > 0.0) {
            return Err(WorldError::InvalidParameter {
                name: "safety_distance_m",
                value: safety_distance_m,
                allowed: "a finite distance greater than 0 m",
            });
        }
        if !(1..=64).contains(&subdivision)
            || ClearanceMap::map_node_count(field, subdivision) > MAX_MAP_NODES
        {
            return Err(WorldError::InvalidParameter {
                name: "subdivision",
                value: subdivision as f64,
                allowed: "a whole number from 1 to 64 giving at most 2^28 map nodes",
            });
        }
        let d = safety_distance_m;
        let k = subdivision;
        let s = field.cell_size_m() / k as f64;
        if d / s > MAX_RADIUS_IN_MAP_CELLS {
            // The scatter tables hold (d/s)² entries and each node's work grows with it.
            return Err(WorldError::InvalidParameter {
                name: "safety_distance_m",
                value: d,
                allowed: "a distance of at most 4096 map cells (cell size / subdivision)",
            });
        }
        let (cells_x, cells_y) = (field.ncols() - 1, field.nrows() - 1);
        Ok(Self {
            d,
            s,
            k,
            ni: cells_x * k + 1,
            nj: cells_y * k + 1,
            cells_x,
            cells_y,
        })
    }

    /// Steps 2–3: the exact H of T⁺ at the map nodes (row-major), scattered
    /// from every primitive on `threads` threads, one band of map rows each.
    /// `slope` is step 1's per-cell slope.
    fn exact_heights(&self, field: &HeightField, slope: &[f32], threads: usize) -> Vec<f64> {
        let (d, s, ni, nj) = (self.d, self.s, self.ni, self.nj);
        let c = field.cell_size_m();
        // Slopes within d of each cell's neighbours (pruning, step 3).
        let pruning_slope =
            square_window_maximum(slope, self.cells_x, self.cells_y, (d / c).ceil() as usize);
        let dmax = (d / s).floor() as usize;
        let width = dmax + 1;
        let mut phi_table = vec![0.0; width * width];
        for dj in 0..width {
            for di in 0..width {
                let r2 = ((di * di + dj * dj) as f64) * s * s;
                phi_table[dj * width + di] = (d * d - r2).max(0.0).sqrt();
            }
        }
        let nmax = (d * std::f64::consts::SQRT_2 / s).floor() as usize;
        let diagonal_r_table: Vec<f64> = (0..=nmax)
            .map(|n| (d * d - (n as f64 * s).powi(2) / 2.0).max(0.0).sqrt())
            .collect();
        let mut exact_h = vec![f64::NEG_INFINITY; ni * nj];
        let context = ScatterContext {
            field,
            d,
            s,
            k: self.k as i64,
            phi_table,
            phi_table_width: width,
            diagonal_r_table,
            local_slope: &pruning_slope,
        };
        // Bands of map rows, one per thread; each thread writes only its own.
        let rows_per_band = nj.div_ceil(threads.max(1)).max(1);
        std::thread::scope(|scope| {
            for (b, chunk) in exact_h.chunks_mut(rows_per_band * ni).enumerate() {
                let context = &context;
                let j_lo = (b * rows_per_band) as i64;
                let j_hi = j_lo + (chunk.len() / ni) as i64;
                scope.spawn(move || {
                    let mut band = MapBand {
                        ni: ni as i64,
                        j_lo,
                        j_hi,
                        values: chunk,
                    };
                    context.scatter_all_candidates_into(&mut band);
                });
            }
        });
        exact_h
    }

    /// Terrain cells of the (up to two) map cells on either side of each of
    /// `n` map columns (or rows) over `cells` terrain cells.
    fn adjacent_terrain_cells(&self, n: usize, cells: usize) -> Vec<(usize, usize)> {
        let k = self.k;
        (0..n)
            .map(|i| {
                let before = if i > 0 { (i - 1) / k } else { 0 };
                let after = if i + 1 < n { i / k } else { cells - 1 };
                (before.min(cells - 1), after.min(cells - 1))
            })
            .collect()
    }

    /// Step 4: the stored values, `exact_h` plus the largest interpolation
    /// margin of the terrain cells around each node plus the rounding
    /// allowance, rounded up to f32.
    fn add_interpolation_margins(&self, exact_h: Vec<f64>, cell_margin: &[f32]) -> Vec<f32> {
        let (ni, nj, cells_x) = (self.ni, self.nj, self.cells_x);
        let columns = self.adjacent_terrain_cells(ni, cells_x);
        let rows = self.adjacent_terrain_cells(nj, self.cells_y);
        let mut values_m = vec![0f32; ni * nj];
        for (j, (out_row, h_row)) in values_m.chunks_mut(ni).zip(exact_h.chunks(ni)).enumerate() {
            let (r0, r1) = rows[j];
            for (i, (out, &h)) in out_row.iter_mut().zip(h_row).enumerate() {
                debug_assert!(h.is_finite(), "map node ({i}, {j}) received no candidate");
                let (c0, c1) = columns[i];
                let add = cell_margin[r0 * cells_x + c0]
                    .max(cell_margin[r0 * cells_x + c1])
                    .max(cell_margin[r1 * cells_x + c0])
                    .max(cell_margin[r1 * cells_x + c1]);
                *out = round_up_to_f32(h + add as f64 + ROUNDING_ALLOWANCE_M);
            }
        }
        values_m
    }

    /// The stated margin per terrain cell: the neighbouring cells' largest
    /// interpolation margin, the across-cell slope and twist terms, the
    /// rounding allowance and the f32 rounding of the stored values.
    fn stated_margins(
        &self,
        field: &HeightField,
        cell_margin: &[f32],
        local_slope: &[f32],
        local_twist: &[f32],
    ) -> StatedMargins {
        let (cells_x, cells_y, d, s) = (self.cells_x, self.cells_y, self.d, self.s);
        let max_abs_height = field.max_height_m().abs().max(field.min_height_m().abs()) + d;
        let mut margin_bound_m = Vec::with_capacity(cells_x * cells_y);
        let mut max_margin_bound_m: f64 = 0.0;
        let mut max_interpolation_margin_m: f64 = 0.0;
        for row in 0..cells_y {
            for col in 0..cells_x {
                let mut m_neighbours: f64 = 0.0;
                for cy in row.saturating_sub(1)..=(row + 1).min(cells_y - 1) {
                    for cx in col.saturating_sub(1)..=(col + 1).min(cells_x - 1) {
                        m_neighbours = m_neighbours.max(cell_margin[cy * cells_x + cx] as f64);
                    }
                }
                let index = row * cells_x + col;
                let f32_rounding = (max_abs_height + m_neighbours) * f32::EPSILON as f64;
                let bound = m_neighbours
                    + local_slope[index] as f64 * s / std::f64::consts::SQRT_2
                    + local_twist[index] as f64 / 4.0
                    + ROUNDING_ALLOWANCE_M
                    + f32_rounding;
                let stored = round_up_to_f32(bound);
                max_margin_bound_m = max_margin_bound_m.max(stored as f64);
                max_interpolation_margin_m =
                    max_interpolation_margin_m.max(cell_margin[index] as f64);
                margin_bound_m.push(stored);
            }
        }
        StatedMargins {
            per_cell_m: margin_bound_m,
            max_m: max_margin_bound_m,
            max_interpolation_m: max_interpolation_margin_m,
        }
    }
}

impl ClearanceMap {
    /// The subdivision `k` that [`Self::build`] uses: the smallest with
    /// `c/k ≤ d_s/4`, reduced (down to 1) until the map has at most
    /// [`DEFAULT_MAX_MAP_NODES`] nodes.
    pub fn default_subdivision(field: &HeightField, safety_distance_m: f64) -> usize {
        let target = safety_distance_m / DEFAULT_SPACING_DIVISOR;
        let mut k = ((field.cell_size_m() / target).ceil() as usize).clamp(1, 64);
        while k > 1 && Self::map_node_count(field, k) > DEFAULT_MAX_MAP_NODES {
            k -= 1;
        }
        k
    }

    fn map_node_count(field: &HeightField, k: usize) -> u64 {
        let ni = (field.ncols() as u64 - 1) * k as u64 + 1;
        let nj = (field.nrows() as u64 - 1) * k as u64 + 1;
        ni.saturating_mul(nj)
    }

    /// Builds the map for safety distance `safety_distance_m` [m] (finite,
    /// > 0) with [`Self::default_subdivision`].
    pub fn build(field: &HeightField, safety_distance_m: f64) -> Result<Self, WorldError> {
        if !(safety_distance_m.is_finite() && safety_distance_m > 0.0) {
            return Err(WorldError::InvalidParameter {
                name: "safety_distance_m",
                value: safety_distance_m,
                allowed: "a finite distance greater than 0 m",
            });
        }
        Self::build_with_subdivision(
            field,
            safety_distance_m,
            Self::default_subdivision(field, safety_distance_m),
        )
    }

    /// Builds the map with map nodes `c / subdivision` apart (`subdivision`
    /// from 1 to 64, at most [`MAX_MAP_NODES`] map nodes).
    pub fn build_with_subdivision(
        field: &HeightField,
        safety_distance_m: f64,
        subdivision: usize,
    ) -> Result<Self, WorldError> {
        let threads = crate::worker_threads().clamp(1, 8);
        Self::build_with_threads(field, safety_distance_m, subdivision, threads)
    }

    /// [`Self::build_with_subdivision`] on `threads` threads (bands of map
    /// rows); the result does not depend on `threads`. The steps are those of
    /// the module doc.
    fn build_with_threads(
        field: &HeightField,
        safety_distance_m: f64,
        subdivision: usize,
        threads: usize,
    ) -> Result<Self, WorldError> {
        let grid = MapGrid::checked(field, safety_distance_m, subdivision)?;
        let (d, s) = (grid.d, grid.s);
        let c = field.cell_size_m();
        let (slope, twist) = cell_slopes_and_twists(field);
        let exact_h = grid.exact_heights(field, &slope, threads);
        // Step 4: interpolation margin per terrain cell, folded into nodes.
        // Slopes and twists within d + s√2 of each cell.
        let window = ((d + s * std::f64::consts::SQRT_2) / c).ceil() as usize;
        let local_slope = square_window_maximum(&slope, grid.cells_x, grid.cells_y, window);
        drop(slope);
        let local_twist = square_window_maximum(&twist, grid.cells_x, grid.cells_y, window);
        drop(twist);
        let cell_margin: Vec<f32> = local_slope
            .iter()
            .map(|&g| round_up_to_f32(interpolation_margin_m(d, s, g as f64)))
            .collect();
        let values_m = grid.add_interpolation_margins(exact_h, &cell_margin);
        let margins = grid.stated_margins(field, &cell_margin, &local_slope, &local_twist);
        let (_, x_max_m, _, y_max_m) = field.extent_m();
        let tiles = crate::tile_maxima::TileMaxima::of_grid(&values_m, grid.ni, grid.nj);
        Ok(Self {
            safety_distance_m: d,
            x0_m: field.x0_m(),
            y0_m: field.y0_m(),
            x_max_m,
            y_max_m,
            map_cell_size_m: s,
            inverse_map_cell_size: 1.0 / s,
            subdivision: grid.k,
            ni: grid.ni,
            nj: grid.nj,
            values_m,
            tiles,
            terrain_cell_size_m: c,
            terrain_cells_x: grid.cells_x,
            terrain_cells_y: grid.cells_y,
            margin_bound_m: margins.per_cell_m,
            max_margin_bound_m: margins.max_m,
            max_interpolation_margin_m: margins.max_interpolation_m,
        })
    }

    /// The safety distance d_s the map was built for [m].
    pub fn safety_distance_m(&self) -> f64 {
        self.safety_distance_m
    }

    /// Spacing of the map nodes [m] (terrain cell / subdivision).
    pub fn map_cell_size_m(&self) -> f64 {
        self.map_cell_size_m
    }

    /// Map nodes per terrain cell edge.
    pub fn subdivision(&self) -> usize {
        self.subdivision
    }

    /// Number of map nodes (columns, rows).
    pub fn map_dimensions(&self) -> (usize, usize) {
        (self.ni, self.nj)
    }

    /// The map coordinates [nodes] of `(x, y)` [m]: the one computation
    /// that the query, its tile test and the certificate share, so that a
    /// certificate speaks of the cells the queries read. Multiplying by the
    /// inverse moves the interpolation weights by ~1e-16: far inside the
    /// rounding allowance.
    #[inline(always)]
    fn map_coordinates(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        (
            (x_m - self.x0_m) * self.inverse_map_cell_size,
            (y_m - self.y0_m) * self.inverse_map_cell_size,
        )
    }

    /// The lowest altitude [m] at which `(x, y)` [m] is certainly at least
    /// d_s from the surface: an upper bound of the exact H, by at most
    /// [`Self::discretisation_margin_at_m`]. `None` outside the terrain.
    #[inline]
    pub fn minimum_safe_altitude_m(&self, x_m: f64, y_m: f64) -> Option<f64> {
        if !(x_m >= self.x0_m && x_m <= self.x_max_m && y_m >= self.y0_m && y_m <= self.y_max_m) {
            return None;
        }
        let (fx, fy) = self.map_coordinates(x_m, y_m);
        let i = (fx as usize).min(self.ni - 2);
        let j = (fy as usize).min(self.nj - 2);
        let tx = (fx - i as f64).clamp(0.0, 1.0);
        let ty = (fy - j as f64).clamp(0.0, 1.0);
        let base = j * self.ni + i;
        let v = &self.values_m;
        Some(bilinear(
            v[base] as f64,
            v[base + 1] as f64,
            v[base + self.ni] as f64,
            v[base + self.ni + 1] as f64,
            tx,
            ty,
        ))
    }

    /// True when `(x, y, z)` [m] is certainly at least d_s from the terrain
    /// surface (eq. 3). False outside the terrain and for NaN.
    #[inline]
    pub fn is_clear(&self, x_m: f64, y_m: f64, z_m: f64) -> bool {
        if x_m >= self.x0_m && x_m <= self.x_max_m && y_m >= self.y0_m && y_m <= self.y_max_m {
            // Far above the whole tile: clear without reading the (large) node grid. The
            // same cell indices as `minimum_safe_altitude_m`; a bilinear value never exceeds
            // its nodes, so this is exactly the full answer.
            let (fx, fy) = self.map_coordinates(x_m, y_m);
            let (i, j) = (
                (fx as usize).min(self.ni - 2),
                (fy as usize).min(self.nj - 2),
            );
            if self.tiles.is_at_or_above(i, j, z_m) {
                return true;
            }
        }
        match self.minimum_safe_altitude_m(x_m, y_m) {
            Some(h) => z_m >= h,
            None => false,
        }
    }

    /// [`Self::is_clear`] with a certificate for the points around:
    /// `Some(r)` when `(x, y, z)` [m] is clear, every point within `r` [m]
    /// (Euclidean) of it being clear as well, by `is_clear`'s own answer
    /// (the ball lies in tiles of the map whose maxima it clears, see
    /// [`TileMaxima::ball_radius_at_or_above_m`]); `r` is 0 when the point is
    /// clear by its own cell's nodes only. `None` when it is not clear.
    ///
    /// [`TileMaxima::ball_radius_at_or_above_m`]: crate::tile_maxima::TileMaxima::ball_radius_at_or_above_m
    pub fn clear_radius_m(&self, x_m: f64, y_m: f64, z_m: f64) -> Option<f64> {
        if x_m >= self.x0_m && x_m <= self.x_max_m && y_m >= self.y0_m && y_m <= self.y_max_m {
            let (fx, fy) = self.map_coordinates(x_m, y_m);
            let r = self.tiles.ball_radius_at_or_above_m(
                (fx, fy),
                z_m,
                self.map_cell_size_m,
                (self.ni, self.nj),
            );
            if r >= 0.0 {
                return Some(r);
            }
        }
        self.is_clear(x_m, y_m, z_m).then_some(0.0)
    }

    /// The largest stated margin over the whole map [m]: nowhere does
    /// [`Self::minimum_safe_altitude_m`] exceed the exact H by more.
    pub fn discretisation_margin_m(&self) -> f64 {
        self.max_margin_bound_m
    }

    /// The stated margin [m] at `(x, y)` [m] (per terrain cell): the map's
    /// minimum safe altitude exceeds the exact H there by at most this.
    /// `None` outside the terrain.
    pub fn discretisation_margin_at_m(&self, x_m: f64, y_m: f64) -> Option<f64> {
        if !(x_m >= self.x0_m && x_m <= self.x_max_m && y_m >= self.y0_m && y_m <= self.y_max_m) {
            return None;
        }
        let col =
            (((x_m - self.x0_m) / self.terrain_cell_size_m) as usize).min(self.terrain_cells_x - 1);
        let row =
            (((y_m - self.y0_m) / self.terrain_cell_size_m) as usize).min(self.terrain_cells_y - 1);
        Some(self.margin_bound_m[row * self.terrain_cells_x + col] as f64)
    }

    /// The largest interpolation margin m(G) of step 4 added anywhere [m].
    pub fn max_interpolation_margin_m(&self) -> f64 {
        self.max_interpolation_margin_m
    }
}

/// Euclidean distance [m] from `(x, y, z)` [m] to the bilinear surface,
/// by brute force: the minimum over samples of S on a square lattice
/// `step_m` apart centred on `(x, y)` (coordinates clamped into the field,
/// so its edges are sampled), within horizontal distance
/// `search_radius_m`. `f64::INFINITY` when no sample lies within the radius.
///
/// The result is never below the true distance; when the true distance is
/// at most `search_radius_m − step_m`, it exceeds it by at most
/// `step_m·√((1 + G²)/2)`, G the largest terrain slope (the nearest surface
/// point has a sample within `step/√2` horizontally, whose height differs by
/// at most `G·step/√2`). Independent of [`ClearanceMap`]: a reference for
/// tests and validators. Cost O((radius/step)²).
pub fn distance_to_surface_brute_force_m(
    field: &HeightField,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    search_radius_m: f64,
    step_m: f64,
) -> f64 {
    let lattice = SampleLattice::new(field, (x_m, y_m, z_m), search_radius_m, step_m);
    let n = lattice.n;
    let mut best2 = f64::INFINITY;
    for b in -n..=n {
        let dy2 = lattice.row_offset2(b);
        if dy2 > lattice.r2 {
            continue;
        }
        for a in -n..=n {
            if let Some((_, d2)) = lattice.sample(a, b) {
                best2 = best2.min(d2);
            }
        }
    }
    best2.sqrt()
}

/// The square lattice of samples of the distance references: points
/// `step_m` apart centred on `(x, y)`, their coordinates clamped into the
/// field, within horizontal distance `search_radius_m`, at lattice offsets
/// `-n..=n` on each axis.
struct SampleLattice<'a> {
    field: &'a HeightField,
    /// The point the distance is measured from [m].
    x_m: f64,
    y_m: f64,
    z_m: f64,
    step_m: f64,
    /// Squared search radius [m²].
    r2: f64,
    n: i64,
    /// The field's extent (x min, x max, y min, y max) [m].
    extent: (f64, f64, f64, f64),
}

impl<'a> SampleLattice<'a> {
    fn new(
        field: &'a HeightField,
        (x_m, y_m, z_m): (f64, f64, f64),
        search_radius_m: f64,
        step_m: f64,
    ) -> Self {
        assert!(
            step_m > 0.0 && search_radius_m >= 0.0,
            "step_m must be > 0 and search_radius_m ≥ 0"
        );
        Self {
            field,
            x_m,
            y_m,
            z_m,
            step_m,
            r2: search_radius_m * search_radius_m,
            n: (search_radius_m / step_m).ceil() as i64 + 1,
            extent: field.extent_m(),
        }
    }

    /// The squared horizontal offset of lattice row `b` (clamped) [m²].
    #[inline]
    fn row_offset2(&self, b: i64) -> f64 {
        let (_, _, y_min, y_max) = self.extent;
        let dy = (self.y_m + b as f64 * self.step_m).clamp(y_min, y_max) - self.y_m;
        dy * dy
    }

    /// The squared horizontal offset of lattice column `a` (clamped) [m²].
    #[inline]
    fn col_offset2(&self, a: i64) -> f64 {
        let (x_min, x_max, _, _) = self.extent;
        let dx = (self.x_m + a as f64 * self.step_m).clamp(x_min, x_max) - self.x_m;
        dx * dx
    }

    /// The least of `offset2(self, k)` over `k0 ..= k1` [m²]: the signed
    /// offset grows with k (clamping included), so its square is least at
    /// the end nearer zero, or zero where the range straddles the point.
    #[inline]
    fn least_offset2(&self, k0: i64, k1: i64, offset2: fn(&Self, i64) -> f64) -> f64 {
        if k0 <= 0 && k1 >= 0 {
            offset2(self, 0)
        } else {
            offset2(self, k0).min(offset2(self, k1))
        }
    }

    /// The highest node [m] under the samples `a0 ..= a1` × `b0 ..= b1`
    /// (clamped), plus a rounding allowance: no bilinear height of those
    /// samples exceeds it. The nodes are those [`HeightField::height_at_m`]
    /// interpolates for them (the cell index is monotone in the sample's
    /// position). `+∞` if a node is not finite.
    fn highest_node_under(&self, a0: i64, a1: i64, b0: i64, b1: i64) -> f64 {
        let f = self.field;
        let (x_min, x_max, y_min, y_max) = self.extent;
        let c = f.cell_size_m();
        // The grid coordinate of a lattice offset, as the height query computes it.
        let grid = |k: i64, centre: f64, lo: f64, hi: f64, origin: f64| {
            ((centre + k as f64 * self.step_m).clamp(lo, hi) - origin) / c
        };
        let (last_col, last_row) = (f.ncols() - 1, f.nrows() - 1);
        // `as` truncates toward zero and saturates below at 0: the floor, clamped at 0.
        let first = |g: f64, last: usize| (g as usize).min(last - 1);
        let col0 = first(grid(a0, self.x_m, x_min, x_max, f.x0_m()), last_col);
        let col1 = first(grid(a1, self.x_m, x_min, x_max, f.x0_m()), last_col) + 1;
        let row0 = first(grid(b0, self.y_m, y_min, y_max, f.y0_m()), last_row);
        let row1 = first(grid(b1, self.y_m, y_min, y_max, f.y0_m()), last_row) + 1;
        let (heights, ncols) = (f.heights_m(), f.ncols());
        let mut top = f32::NEG_INFINITY;
        for row in row0..=row1 {
            for &h in &heights[row * ncols + col0..=row * ncols + col1] {
                if !h.is_finite() {
                    return f64::INFINITY;
                }
                top = top.max(h);
            }
        }
        let top = top as f64;
        // A bilinear combination of nodes can round a few ulps above the largest.
        top + 1e-9 * (1.0 + top.abs())
    }

    /// Sample (a, b): its squared horizontal and squared 3-D distance from
    /// the point [m²], or None outside the search radius or the surface.
    #[inline]
    fn sample(&self, a: i64, b: i64) -> Option<(f64, f64)> {
        let (x_min, x_max, y_min, y_max) = self.extent;
        let qy = (self.y_m + b as f64 * self.step_m).clamp(y_min, y_max);
        let qx = (self.x_m + a as f64 * self.step_m).clamp(x_min, x_max);
        let (dx, dy) = (qx - self.x_m, qy - self.y_m);
        let h2 = dx * dx + dy * dy;
        if h2 > self.r2 {
            return None;
        }
        let h = self.field.height_at_m(qx, qy)?;
        let dz = self.z_m - h;
        Some((h2, h2 + dz * dz))
    }
}

/// The value of [`distance_to_surface_brute_force_m`] — the minimum over the
/// same lattice samples — found without visiting every sample [m]. The
/// lattice is cut into square blocks of about two cells; a block is skipped
/// when a lower bound of every one of its samples' squared distances,
/// `h²_min + max(0, z − H)²` (`h_min` the block's least horizontal offset,
/// `H` the highest node under its footprint, which no bilinear sample in it
/// exceeds), is not below the best squared distance so far; the others are
/// visited sample by sample, a sample skipped by the same bound with its own
/// horizontal offset. Blocks are visited by block rows outward from
/// the centre, leaving a block row or the rest of one as soon as its
/// horizontal offset alone reaches the best so far (offsets only grow
/// outward, clamping included). Each sample's squared distance is computed
/// as the brute force computes it and rounding is monotone, so the bound
/// never exceeds a skipped sample's value: same samples, same minimum,
/// tested bit for bit against the brute force on random points. Cost: a few
/// node reads per block near the point, and the samples of the blocks that
/// can hold the minimum.
pub fn distance_to_surface_lattice_pruned_m(
    field: &HeightField,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    search_radius_m: f64,
    step_m: f64,
) -> f64 {
    let lattice = SampleLattice::new(field, (x_m, y_m, z_m), search_radius_m, step_m);
    let (n, r2) = (lattice.n, lattice.r2);
    // The sample right below the point bounds the answer from above at once.
    let mut best2 = lattice.sample(0, 0).map_or(f64::INFINITY, |(_, d2)| d2);
    let block = ((field.cell_size_m() / step_m).round() as i64).clamp(2, 64);
    // Block p covers lattice indices p·block ..= p·block + block − 1 (within ±n).
    let (p_lo, p_hi) = ((-n).div_euclid(block), n.div_euclid(block));
    let p_centre = 0;
    let span = |p: i64| ((p * block).max(-n), (p * block + block - 1).min(n));
    for dir_q in [1i64, -1] {
        let mut q = if dir_q > 0 { p_centre } else { p_centre - 1 };
        while (p_lo..=p_hi).contains(&q) {
            let (b0, b1) = span(q);
            let dy2 = lattice.least_offset2(b0, b1, SampleLattice::row_offset2);
            if dy2 >= best2 || dy2 > r2 {
                break;
            }
            for dir_p in [1i64, -1] {
                let mut p = if dir_p > 0 { p_centre } else { p_centre - 1 };
                while (p_lo..=p_hi).contains(&p) {
                    let (a0, a1) = span(p);
                    let h2 = dy2 + lattice.least_offset2(a0, a1, SampleLattice::col_offset2);
                    if h2 >= best2 || h2 > r2 {
                        break;
                    }
                    let top = lattice.highest_node_under(a0, a1, b0, b1);
                    let below = (z_m - top).max(0.0);
                    let below2 = below * below;
                    if h2 + below2 < best2 {
                        for b in b0..=b1 {
                            let dy2 = lattice.row_offset2(b);
                            for a in a0..=a1 {
                                // The block's bound for this sample alone.
                                if dy2 + lattice.col_offset2(a) + below2 >= best2 {
                                    continue;
                                }
                                if let Some((_, d2)) = lattice.sample(a, b) {
                                    best2 = best2.min(d2);
                                }
                            }
                        }
                    }
                    p += dir_p;
                }
            }
            q += dir_q;
        }
    }
    best2.sqrt()
}

/// Brute-force H [m]: the maximum over the same lattice samples as
/// [`distance_to_surface_brute_force_m`] of `h(q) + √(d² − |q − p|²)`
/// (`None` if no sample). Never above the exact H; below it by at most
/// `G·step/√2 + step·G'` in steep terrain. For tests and measurements.
pub fn minimum_safe_altitude_brute_force_m(
    field: &HeightField,
    x_m: f64,
    y_m: f64,
    safety_distance_m: f64,
    step_m: f64,
) -> Option<f64> {
    let (x_min, x_max, y_min, y_max) = field.extent_m();
    let d = safety_distance_m;
    let n = (d / step_m).ceil() as i64 + 1;
    let mut best: Option<f64> = None;
    for b in -n..=n {
        let qy = (y_m + b as f64 * step_m).clamp(y_min, y_max);
        let dy = qy - y_m;
        for a in -n..=n {
            let qx = (x_m + a as f64 * step_m).clamp(x_min, x_max);
            let dx = qx - x_m;
            let r2 = dx * dx + dy * dy;
            if r2 > d * d {
                continue;
            }
            if let Some(h) = field.height_at_m(qx, qy) {
                let v = h + (d * d - r2).sqrt();
                best = Some(best.map_or(v, |b: f64| b.max(v)));
            }
        }
    }
    best
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::synthetic::{Peak, Ridge, SyntheticRange};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn flat(h0: f32) -> HeightField {
        HeightField::new(0.0, 0.0, 50.0, 21, 17, vec![h0; 21 * 17]).unwrap()
    }

    #[test]
    fn flat_terrain_golden() {
        let field = flat(1234.5);
        let map = ClearanceMap::build(&field, 100.0).unwrap();
        assert_eq!(map.subdivision(), 2);
        for &(x, y) in &[
            (0.0, 0.0),
            (500.0, 400.0),
            (512.3, 377.7),
            (1000.0, 800.0),
            (3.0, 799.0),
        ] {
            let h = map.minimum_safe_altitude_m(x, y).unwrap();
            assert!(h >= 1334.5, "{h}");
            assert!(
                h - 1334.5 < 1e-3,
                "flat terrain must give h0 + d_s exactly: {h}"
            );
            assert!(map.is_clear(x, y, 1334.5 + 1e-3));
            assert!(!map.is_clear(x, y, 1334.4));
        }
        assert!(map.discretisation_margin_m() < 1e-3);
        assert!(!map.is_clear(-1.0, 0.0, 1e6));
        assert!(!map.is_clear(f64::NAN, 10.0, 1e6));
        assert_eq!(map.minimum_safe_altitude_m(1000.1, 0.0), None);
    }

    /// Square pyramid `h = 1000 − 0.2·max(|x|, |y|)` on 50 m cells, apex at
    /// the origin; T⁺ is the pyramid itself (every cell's upper split follows
    /// its faces).
    fn pyramid() -> HeightField {
        HeightField::from_fn(-1000.0, -1000.0, 50.0, 41, 41, |x, y| {
            1000.0 - 0.2 * x.abs().max(y.abs())
        })
        .unwrap()
    }

    #[test]
    fn pyramid_golden() {
        let field = pyramid();
        let map = ClearanceMap::build(&field, 100.0).unwrap();
        let m = interpolation_margin_m(100.0, 25.0, 0.2);
        // Apex: the sphere on the apex, 1000 + 100 (every face falls away).
        let apex = map.minimum_safe_altitude_m(0.0, 0.0).unwrap();
        assert!((1100.0..=1100.0 + m + 1e-3).contains(&apex), "{apex}");
        // On the east face at (300, 20): the ball touches the face at
        // q = p + d g/√(1+|g|²), g = (−0.2, 0), i.e. 19.6 m toward the apex,
        // still on the face; H = plane(p) + d√(1.04) = 940 + 101.980 390 = 1041.980 390.
        let exact = 940.0 + 100.0 * 1.04f64.sqrt();
        let h = map.minimum_safe_altitude_m(300.0, 20.0).unwrap();
        assert!(h >= exact && h <= exact + m + 1e-3, "{h} vs {exact}");
        assert!(h <= exact + map.discretisation_margin_at_m(300.0, 20.0).unwrap());
    }

    #[test]
    fn cliff_golden() {
        // A step from 0 m to 500 m over one 50 m cell at x from 1000 to 1050.
        let field = HeightField::from_fn(0.0, 0.0, 50.0, 61, 21, |x, _| {
            if x <= 1000.0 {
                0.0
            } else if x >= 1050.0 {
                500.0
            } else {
                500.0 * (x - 1000.0) / 50.0
            }
        })
        .unwrap();
        let map = ClearanceMap::build(&field, 100.0).unwrap();
        // 60 m west of the top edge (x = 990): the nearest point of S is on
        // the top edge, H = 500 + √(100² − 60²) = 580.
        let h = map.minimum_safe_altitude_m(990.0, 500.0).unwrap();
        let bound = map.discretisation_margin_at_m(990.0, 500.0).unwrap();
        assert!(h >= 580.0 && h <= 580.0 + bound, "{h}, margin {bound}");
        // On the plateau far from the edge: 500 + 100 exactly.
        let h = map.minimum_safe_altitude_m(2500.0, 500.0).unwrap();
        assert!((600.0..600.001).contains(&h), "{h}");
        // On the plain beyond the reach of the cliff's slope: 0 + 100 exactly.
        let h = map.minimum_safe_altitude_m(300.0, 500.0).unwrap();
        assert!((100.0..100.001).contains(&h), "{h}");
        // Above the ramp's foot (x = 960, ground 0 m), 90 m from the top
        // edge: along the ramp h + φ grows all the way up (slope 10 beats
        // φ' = t/√(d² − t²) ≤ 2.1 for t ≤ 90), so H = 500 + √(100² − 90²)
        // = 543.589 m although the ground below is at 0 m.
        let exact = 500.0 + 1900f64.sqrt();
        let brute = minimum_safe_altitude_brute_force_m(&field, 960.0, 500.0, 100.0, 0.25).unwrap();
        assert!((brute - exact).abs() < 1e-6, "{brute}");
        let h = map.minimum_safe_altitude_m(960.0, 500.0).unwrap();
        assert!(
            h >= exact && h <= exact + map.discretisation_margin_at_m(960.0, 500.0).unwrap(),
            "{h} vs {exact}"
        );
    }

    #[test]
    fn result_does_not_depend_on_the_number_of_threads() {
        let field = rough_range().generate_height_field().unwrap();
        let one = ClearanceMap::build_with_threads(&field, 100.0, 2, 1).unwrap();
        for threads in [2, 3, 7] {
            let many = ClearanceMap::build_with_threads(&field, 100.0, 2, threads).unwrap();
            assert!(one.values_m == many.values_m, "{threads} threads differ");
        }
    }

    #[test]
    fn refuses_bad_safety_distance() {
        let field = flat(0.0);
        assert!(ClearanceMap::build(&field, 0.0)
            .unwrap_err()
            .to_string()
            .contains("safety_distance_m"));
        assert!(ClearanceMap::build(&field, f64::NAN).is_err());
        assert!(ClearanceMap::build_with_subdivision(&field, 100.0, 0).is_err());
    }

    pub(crate) fn rough_range() -> SyntheticRange {
        SyntheticRange {
            x_min_m: 0.0,
            y_min_m: 0.0,
            width_m: 6000.0,
            depth_m: 5000.0,
            cell_size_m: 50.0,
            base_height_m: 400.0,
            peaks: vec![
                Peak {
                    x_m: 2000.0,
                    y_m: 2500.0,
                    height_m: 1200.0,
                    radius_m: 500.0,
                },
                Peak {
                    x_m: 4500.0,
                    y_m: 1200.0,
                    height_m: 700.0,
                    radius_m: 250.0,
                },
                Peak {
                    x_m: 4000.0,
                    y_m: 4000.0,
                    height_m: 900.0,
                    radius_m: 350.0,
                },
            ],
            ridges: vec![Ridge {
                x0_m: 500.0,
                y0_m: 4500.0,
                x1_m: 5500.0,
                y1_m: 3000.0,
                height_m: 500.0,
                half_width_m: 150.0,
            }],
            noise_amplitude_m: 150.0,
            noise_wavelength_m: 600.0,
            seed: 2024,
        }
    }

    fn max_slope(field: &HeightField) -> f64 {
        let mut g: f64 = 0.0;
        for row in 0..field.nrows() - 1 {
            for col in 0..field.ncols() - 1 {
                let t = upper_triangulation_of_cell(
                    field.cell_corner_heights_m(col, row),
                    field.cell_size_m(),
                );
                g = g.max(t.triangles[0].slope()).max(t.triangles[1].slope());
            }
        }
        g
    }

    /// `floor_i64` and `ceil_i64` equal `floor` and `ceil` then the cast, on
    /// integers and their neighbours, halves, tiny and huge values of both
    /// signs, the infinities and NaN, and random values.
    #[test]
    fn floor_and_ceil_by_cast_equal_the_library_calls() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut xs = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            f64::MIN,
            9.3e18,
            -9.3e18,
            9.223372036854775e18,
            -9.223372036854775e18,
            1e-300,
            -1e-300,
        ];
        for i in -300..=300 {
            let v = i as f64 * 0.5;
            xs.extend([v, v.next_up(), v.next_down()]);
        }
        xs.extend((0..100_000).map(|_| rng.random_range(-1e6..1e6)));
        for x in xs {
            assert_eq!(floor_i64(x), x.floor() as i64, "floor of {x}");
            assert_eq!(ceil_i64(x), x.ceil() as i64, "ceil of {x}");
        }
    }

    /// The tile early-out of `is_clear` never changes an answer.
    #[test]
    fn is_clear_with_tiles_equals_the_full_query() {
        let field = rough_range().generate_height_field().unwrap();
        let map = ClearanceMap::build(&field, 100.0).unwrap();
        let (x0, x1, y0, y1) = field.extent_m();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for n in 0..40_000 {
            let x = rng.random_range(x0..=x1);
            let y = rng.random_range(y0..=y1);
            let h = map.minimum_safe_altitude_m(x, y).unwrap();
            let z = if n % 2 == 0 {
                h + rng.random_range(-2.0..2.0)
            } else {
                rng.random_range(field.min_height_m()..field.max_height_m() + 400.0)
            };
            assert_eq!(map.is_clear(x, y, z), z >= h, "({x}, {y}, {z})");
        }
    }

    /// `clear_radius_m` answers as `is_clear` at the point, and every point
    /// of the ball it certifies is clear by `is_clear`, on seeded random
    /// points of a rough range near and far above the map.
    #[test]
    fn every_point_of_a_certified_clear_ball_is_clear() {
        let field = rough_range().generate_height_field().unwrap();
        let map = ClearanceMap::build(&field, 100.0).unwrap();
        let (x0, x1, y0, y1) = field.extent_m();
        let mut rng = ChaCha8Rng::seed_from_u64(19);
        let mut wide = 0;
        for _ in 0..20_000 {
            let x = rng.random_range(x0..=x1);
            let y = rng.random_range(y0..=y1);
            let h = map.minimum_safe_altitude_m(x, y).unwrap();
            let z = h + rng.random_range(-20.0..600.0);
            let certified = map.clear_radius_m(x, y, z);
            assert_eq!(
                certified.is_some(),
                map.is_clear(x, y, z),
                "({x}, {y}, {z})"
            );
            let Some(r) = certified else { continue };
            wide += usize::from(r > 200.0);
            for _ in 0..20 {
                let q = crate::tile_maxima::tests::point_in_ball(&mut rng, [x, y, z], r);
                assert!(
                    map.is_clear(q[0], q[1], q[2]),
                    "{q:?} in the ball of radius {r} m around ({x}, {y}, {z})"
                );
            }
        }
        assert!(wide > 2000, "{wide} balls wider than 200 m");
    }

    /// The pruned lattice search returns exactly the brute force's minimum
    /// (same samples), on random points of a rough range, near and far from
    /// the surface, near the field's edges (clamped samples) and inside.
    #[test]
    fn pruned_lattice_distance_equals_brute_force() {
        let field = rough_range().generate_height_field().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (x_max, y_max) = (6000.0, 5000.0);
        for n in 0..3000 {
            let x = if n % 10 == 0 {
                rng.random_range(0.0..=60.0)
            } else {
                rng.random_range(0.0..=x_max)
            };
            let y = if n % 10 == 1 {
                rng.random_range(y_max - 60.0..=y_max)
            } else {
                rng.random_range(0.0..=y_max)
            };
            let ground = field.height_at_m(x, y).unwrap();
            let z = ground + rng.random_range(0.0..700.0);
            let radius = rng.random_range(0.0..600.0);
            let step = [2.0, 5.0, 10.0, 17.0][n % 4];
            let brute = distance_to_surface_brute_force_m(&field, x, y, z, radius, step);
            let pruned = distance_to_surface_lattice_pruned_m(&field, x, y, z, radius, step);
            assert_eq!(
                brute.to_bits(),
                pruned.to_bits(),
                "({x}, {y}, {z}) r {radius} step {step}: {brute} vs {pruned}"
            );
        }
    }

    /// Random points over a rough terrain, many close to the decision
    /// boundary, against the brute-force distance.
    #[test]
    fn conservative_and_tight_against_brute_force() {
        let field = rough_range().generate_height_field().unwrap();
        let d = 100.0;
        let map = ClearanceMap::build(&field, d).unwrap();
        let g = max_slope(&field);
        assert!(g > 1.0, "the test terrain should be steep somewhere: {g}");
        let step = 2.0;
        let sampling_error = step * ((1.0 + g * g) / 2.0).sqrt();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (x_max, y_max) = (6000.0, 5000.0);
        let (mut clear, mut checked, mut blocked) = (0, 0, 0);
        for n in 0..10_000 {
            let x = rng.random_range(0.0..=x_max);
            let y = rng.random_range(0.0..=y_max);
            let ground = field.height_at_m(x, y).unwrap();
            let msa = map.minimum_safe_altitude_m(x, y).unwrap();
            let margin = map.discretisation_margin_at_m(x, y).unwrap();
            let z = if n % 4 == 0 {
                rng.random_range(ground..ground + 400.0)
            } else {
                msa + rng.random_range(-margin - 15.0..15.0)
            };
            if z < ground {
                continue;
            }
            checked += 1;
            let radius = d + margin + sampling_error + 2.0 * step + 5.0;
            let brute = distance_to_surface_brute_force_m(&field, x, y, z, radius, step);
            if map.is_clear(x, y, z) {
                clear += 1;
                // The brute force never underestimates the distance.
                assert!(
                    brute >= d,
                    "clear at ({x}, {y}, {z}) but brute-force distance {brute} < {d}"
                );
            }
            if brute >= d + margin + sampling_error + 1e-6 {
                assert!(map.is_clear(x, y, z), "({x}, {y}, {z}): distance ≥ {brute} but not clear (msa {msa}, margin {margin})");
            } else {
                blocked += 1;
            }
        }
        assert!(
            checked > 9000 && clear > 2000 && blocked > 2000,
            "{checked} {clear} {blocked}"
        );
    }

    /// The sharpest check of conservativeness: a brute-force H sampled on a
    /// lattice never exceeds the true H, so the map must never be below it.
    /// (Without the interpolation margin of step 4 this fails by up to 3 m.)
    #[test]
    fn never_below_a_sampled_h_and_within_the_stated_margin() {
        let field = rough_range().generate_height_field().unwrap();
        let d = 100.0;
        let map = ClearanceMap::build(&field, d).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(1234);
        for _ in 0..1500 {
            let x = rng.random_range(0.0..=6000.0);
            let y = rng.random_range(0.0..=5000.0);
            let sampled = minimum_safe_altitude_brute_force_m(&field, x, y, d, 1.0).unwrap();
            let msa = map.minimum_safe_altitude_m(x, y).unwrap();
            assert!(
                msa >= sampled,
                "({x}, {y}): map {msa} below a sampled H {sampled}"
            );
            // The sampled H is low by at most G·step/√2 + step·G (its lattice
            // misses the maximiser by ≤ step/√2): allow that much beyond the margin.
            let g = max_slope(&field);
            let slack = g * 1.0 * (1.0 + std::f64::consts::FRAC_1_SQRT_2);
            let margin = map.discretisation_margin_at_m(x, y).unwrap();
            assert!(
                msa <= sampled + margin + slack,
                "({x}, {y}): map {msa}, sampled {sampled}, margin {margin}"
            );
        }
    }

    #[test]
    #[ignore = "measurement: cargo test -p solar-uav-world clearance_margin_statistics -- --ignored --nocapture"]
    fn clearance_margin_statistics() {
        let built_in = super::measurements::built_in_like_range()
            .generate_height_field()
            .unwrap();
        let map = ClearanceMap::build(&built_in, 107.5).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut over = Vec::new();
        for _ in 0..2000 {
            let x = rng.random_range(0.0..=40_000.0);
            let y = rng.random_range(0.0..=30_000.0);
            let brute = minimum_safe_altitude_brute_force_m(&built_in, x, y, 107.5, 0.5).unwrap();
            over.push(map.minimum_safe_altitude_m(x, y).unwrap() - brute);
        }
        over.sort_by(f64::total_cmp);
        let q = |v: &Vec<f64>, p: f64| v[((v.len() - 1) as f64 * p) as usize];
        println!(
            "built-in range, d = 107.5 m, s = {} m: msa − H_brute: min {:.3} median {:.3} p99 {:.3} max {:.3}; max slope {:.2}; global stated margin {:.2}",
            map.map_cell_size_m(),
            over[0],
            q(&over, 0.5),
            q(&over, 0.99),
            over[over.len() - 1],
            max_slope(&built_in),
            map.discretisation_margin_m()
        );
        let field = rough_range().generate_height_field().unwrap();
        let d = 100.0;
        for k in [1, 2, 4] {
            let map = ClearanceMap::build_with_subdivision(&field, d, k).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(99);
            let mut over = Vec::new();
            let mut stated = Vec::new();
            for _ in 0..4000 {
                let x = rng.random_range(0.0..=6000.0);
                let y = rng.random_range(0.0..=5000.0);
                let brute = minimum_safe_altitude_brute_force_m(&field, x, y, d, 0.5).unwrap();
                let msa = map.minimum_safe_altitude_m(x, y).unwrap();
                over.push(msa - brute);
                stated.push(map.discretisation_margin_at_m(x, y).unwrap());
            }
            over.sort_by(f64::total_cmp);
            stated.sort_by(f64::total_cmp);
            let q = |v: &Vec<f64>, p: f64| v[((v.len() - 1) as f64 * p) as usize];
            println!(
                "k = {k} (s = {} m): msa − H_brute: min {:.3} median {:.3} p99 {:.3} max {:.3}; stated margin median {:.2} max {:.2} (global {:.2}), max slope {:.2}",
                50.0 / k as f64,
                over[0],
                q(&over, 0.5),
                q(&over, 0.99),
                over[over.len() - 1],
                q(&stated, 0.5),
                stated[stated.len() - 1],
                map.discretisation_margin_m(),
                max_slope(&field)
            );
        }
    }
}

#[cfg(test)]
mod measurements {
    use super::*;
    use crate::synthetic::{Peak, Ridge, SyntheticRange};
    use std::time::Instant;

    /// The built-in scenario's range (crates/mission/src/paper.rs), 801 × 601 nodes.
    pub(crate) fn built_in_like_range() -> SyntheticRange {
        let peak = |x_m, y_m, height_m, radius_m| Peak {
            x_m,
            y_m,
            height_m,
            radius_m,
        };
        let ridge = |x0_m, y0_m, x1_m, y1_m, height_m, half_width_m| Ridge {
            x0_m,
            y0_m,
            x1_m,
            y1_m,
            height_m,
            half_width_m,
        };
        SyntheticRange {
            x_min_m: 0.0,
            y_min_m: 0.0,
            width_m: 40_000.0,
            depth_m: 30_000.0,
            cell_size_m: 50.0,
            base_height_m: 6_000.0,
            noise_amplitude_m: 150.0,
            noise_wavelength_m: 4_000.0,
            seed: 2021,
            peaks: vec![
                peak(13_000.0, 24_500.0, 900.0, 1_200.0),
                peak(27_000.0, 25_000.0, 1_000.0, 1_300.0),
                peak(15_000.0, 5_000.0, 800.0, 1_200.0),
                peak(26_000.0, 4_500.0, 1_000.0, 1_300.0),
                peak(20_000.0, 11_000.0, 1_900.0, 2_200.0),
                peak(34_000.0, 14_500.0, 2_300.0, 1_800.0),
                peak(5_000.0, 15_000.0, 2_200.0, 1_800.0),
            ],
            ridges: vec![
                ridge(2_000.0, 26_000.0, 38_000.0, 27_000.0, 2_000.0, 1_400.0),
                ridge(2_000.0, 3_500.0, 38_000.0, 3_000.0, 1_900.0, 1_400.0),
            ],
        }
    }

    /// A cheap pseudo-random point in [0, 40 km] × [0, 30 km] (an LCG).
    fn next_point(state: &mut u64) -> (f64, f64) {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let a = (*state >> 40) as f64 / (1u64 << 24) as f64;
        let b = ((*state >> 16) & 0xFF_FFFF) as f64 / (1u64 << 24) as f64;
        (a * 40_000.0, b * 30_000.0)
    }

    #[test]
    #[ignore = "measurement: cargo test -p solar-uav-world build_times -- --ignored --nocapture"]
    fn build_times() {
        let t = Instant::now();
        let field = built_in_like_range().generate_height_field().unwrap();
        println!(
            "generate {}×{}: {:.0} ms",
            field.ncols(),
            field.nrows(),
            t.elapsed().as_secs_f64() * 1e3
        );
        for (label, field) in [
            ("built-in 801×601", field.clone()),
            (
                "800×800 rough",
                SyntheticRange {
                    width_m: 40_000.0,
                    depth_m: 40_000.0,
                    noise_wavelength_m: 800.0,
                    ..built_in_like_range()
                }
                .generate_height_field()
                .unwrap(),
            ),
        ] {
            for d in [100.0, 107.5] {
                let t = Instant::now();
                let map = ClearanceMap::build(&field, d).unwrap();
                let build_s = t.elapsed().as_secs_f64();
                let t = Instant::now();
                let mut acc = 0.0;
                let n = 2_000_000;
                let mut state = 12345u64;
                for _ in 0..n {
                    let (x, y) = next_point(&mut state);
                    acc += map.minimum_safe_altitude_m(x, y).unwrap();
                }
                let q_ns = t.elapsed().as_secs_f64() / n as f64 * 1e9;
                // Coherent queries, as along a trajectory: 1 m steps.
                let t = Instant::now();
                for i in 0..n {
                    let x = 1000.0 + (i % 38_000) as f64;
                    let y = 1000.0 + (i / 38_000) as f64 * 400.0;
                    acc += map.minimum_safe_altitude_m(x, y).unwrap();
                }
                let coherent_ns = t.elapsed().as_secs_f64() / n as f64 * 1e9;
                println!(
                    "{label}, d = {d}: coherent query {coherent_ns:.1} ns; clearance build {:.0} ms (k = {}, {:?} map nodes), random query {q_ns:.1} ns, global margin {:.2} m, max interpolation margin {:.2} m ({acc:.0})",
                    build_s * 1e3,
                    map.subdivision(),
                    map.map_dimensions(),
                    map.discretisation_margin_m(),
                    map.max_interpolation_margin_m()
                );
            }
            let field = std::sync::Arc::new(field);
            for (az, el) in [(1.0f64, 0.3f64), (0.3, 0.09), (2.5, 1.2)] {
                let t = Instant::now();
                let map =
                    crate::shadow::LowestLitAltitudeMap::build(field.clone(), az, el).unwrap();
                let build_s = t.elapsed().as_secs_f64();
                let t = Instant::now();
                let mut lit = 0usize;
                let n = 2_000_000;
                let mut state = 12345u64;
                for _ in 0..n {
                    let (x, y) = next_point(&mut state);
                    lit += map.is_lit(x, y, 7000.0) as usize;
                }
                let q_ns = t.elapsed().as_secs_f64() / n as f64 * 1e9;
                let t = Instant::now();
                for i in 0..n {
                    let x = 1000.0 + (i % 38_000) as f64;
                    let y = 1000.0 + (i / 38_000) as f64 * 400.0;
                    lit += map.is_lit(x, y, 7000.0) as usize;
                }
                let coherent_ns = t.elapsed().as_secs_f64() / n as f64 * 1e9;
                println!(
                    "{label}: coherent query {coherent_ns:.1} ns; shadow map (A = {az}, e = {el}) build {:.0} ms, {:.1} MB, random query {q_ns:.1} ns ({lit})",
                    build_s * 1e3,
                    map.memory_bytes() as f64 / 1e6
                );
            }
        }
    }

    #[test]
    #[ignore = "measurement: cargo test -p solar-uav-world dem_sized_build_time -- --ignored --nocapture"]
    fn dem_sized_build_time() {
        // A 3601 × 3601 grid at 30 m (one SRTM tile), rolling mountains.
        let field = HeightField::from_fn(0.0, 0.0, 30.0, 3601, 3601, |x, y| {
            1500.0
                + 600.0 * (x / 2300.0).sin() * (y / 1700.0).cos()
                + 150.0 * ((x + 2.0 * y) / 450.0).sin()
        })
        .unwrap();
        let t = Instant::now();
        let map = ClearanceMap::build(&field, 100.0).unwrap();
        println!(
            "3601×3601 at 30 m, d = 100 m: clearance build {:.2} s (k = {}, {:?} map nodes), max interpolation margin {:.2} m",
            t.elapsed().as_secs_f64(),
            map.subdivision(),
            map.map_dimensions(),
            map.max_interpolation_margin_m()
        );
        let field = std::sync::Arc::new(field);
        let t = Instant::now();
        let shadow = crate::shadow::LowestLitAltitudeMap::build(field, 2.0, 0.4).unwrap();
        println!(
            "3601×3601: one shadow map {:.2} s, {:.0} MB",
            t.elapsed().as_secs_f64(),
            shadow.memory_bytes() as f64 / 1e6
        );
    }

    #[test]
    #[ignore = "measurement: cargo test -p solar-uav-world built_in_margins -- --ignored --nocapture"]
    fn built_in_margins() {
        let field = built_in_like_range().generate_height_field().unwrap();
        let map = ClearanceMap::build(&field, 107.5).unwrap();
        let mut margins: Vec<f32> = map.margin_bound_m.clone();
        margins.sort_by(f32::total_cmp);
        let q = |p: f64| margins[((margins.len() - 1) as f64 * p) as usize];
        println!(
            "built-in, d = 107.5 m, s = {} m: stated margin per cell median {:.2} p90 {:.2} p99 {:.2} max {:.2} m",
            map.map_cell_size_m(),
            q(0.5),
            q(0.9),
            q(0.99),
            q(1.0)
        );
    }
}
