//! Obstacles in the plane as a raster of square cells, each either free or
//! blocked (an open square: a path may run along its edges and through its
//! corners, not through its interior), grouped into 4-connected components
//! found on demand, and the free-segment test the route needs.

use std::collections::HashMap;

use crate::flight::Environment;

use super::geom::P2;

/// A raster over the plane: cell (i, j) covers
/// `[x0 + i c, x0 + (i+1) c] × [y0 + j c, y0 + (j+1) c]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// West edge [m].
    pub x0_m: f64,
    /// South edge [m].
    pub y0_m: f64,
    /// Cell side c [m].
    pub cell_m: f64,
    /// Columns.
    pub ni: usize,
    /// Rows.
    pub nj: usize,
}

impl Grid {
    /// Most cells of a grid made by [`Grid::covering`].
    pub const MAX_CELLS: f64 = 16_000_000.0;

    /// A grid of cells of about `cell_m` [m] (larger if it would need more
    /// than [`Grid::MAX_CELLS`]) covering `[x0, x1] × [y0, y1]`.
    pub fn covering(x0: f64, x1: f64, y0: f64, y1: f64, cell_m: f64) -> Grid {
        let area = ((x1 - x0).abs() * (y1 - y0).abs()).max(0.0);
        let c = if cell_m.is_finite() {
            cell_m.max(1e-3)
        } else {
            100.0
        };
        let c = if area.is_finite() {
            c.max((area / Self::MAX_CELLS).sqrt() * 1.01)
        } else {
            c
        };
        let ni = (((x1 - x0) / c).ceil() as usize).clamp(1, 1 << 20);
        let nj = (((y1 - y0) / c).ceil() as usize).clamp(1, 1 << 20);
        Grid {
            x0_m: x0,
            y0_m: y0,
            cell_m: c,
            ni,
            nj,
        }
    }

    /// Centre of cell (i, j) [m].
    pub fn centre(&self, i: usize, j: usize) -> P2 {
        [
            self.x0_m + (i as f64 + 0.5) * self.cell_m,
            self.y0_m + (j as f64 + 0.5) * self.cell_m,
        ]
    }

    /// Lattice corner (I, J) [m].
    pub fn corner(&self, i: i64, j: i64) -> P2 {
        [
            self.x0_m + i as f64 * self.cell_m,
            self.y0_m + j as f64 * self.cell_m,
        ]
    }

    /// The cell holding `p`, if inside the grid.
    pub fn cell_of(&self, p: P2) -> Option<(usize, usize)> {
        let u = (p[0] - self.x0_m) / self.cell_m;
        let v = (p[1] - self.y0_m) / self.cell_m;
        if u >= 0.0 && v >= 0.0 && u < self.ni as f64 && v < self.nj as f64 {
            Some((u as usize, v as usize))
        } else {
            None
        }
    }

    /// Grid coordinates (u, v) of `p` [cells].
    fn uv(&self, p: P2) -> (f64, f64) {
        (
            (p[0] - self.x0_m) / self.cell_m,
            (p[1] - self.y0_m) / self.cell_m,
        )
    }
}

/// Which cells are blocked.
pub trait CellOracle {
    /// The raster.
    fn grid(&self) -> &Grid;
    /// True when cell (i, j) of the grid is an obstacle.
    fn blocked(&mut self, i: usize, j: usize) -> bool;
    /// True when everything outside the grid is an obstacle.
    fn outside_blocked(&self) -> bool;
    /// True when cell (i, j) is an obstacle without any inflation (what a
    /// flown curve must never enter); the same as `blocked` by default.
    fn core_blocked(&mut self, i: usize, j: usize) -> bool {
        self.blocked(i, j)
    }
}

/// Obstacles listed cell by cell: `cells[j · ni + i]` is true where cell
/// (i, j) is blocked; everything outside the grid is free.
pub struct DenseCells {
    /// The raster.
    pub grid: Grid,
    /// Blocked cells, row-major.
    pub cells: Vec<bool>,
}

impl CellOracle for DenseCells {
    fn grid(&self) -> &Grid {
        &self.grid
    }
    fn blocked(&mut self, i: usize, j: usize) -> bool {
        self.cells[j * self.grid.ni + i]
    }
    fn outside_blocked(&self) -> bool {
        false
    }
}

/// Shrink of the open squares in the free-segment test [cells]: a segment
/// along an edge or through a corner is free.
const EDGE_EPS: f64 = 1e-9;

/// Visits what the segment `a`–`b` could block on: `cell(i, j)` for every
/// cell (possibly outside the grid) whose open interior the segment
/// crosses, and `pair(c1, c2)` for the two cells on either side of each
/// cell edge the segment runs along (a segment lying on a grid line is
/// inside the obstacles' union only where both sides are blocked). Only
/// cells with i in `[i_lo, i_hi]` and j in `[j_lo, j_hi]` are visited. Stops
/// and returns true as soon as a callback does.
pub fn visit_cells(
    grid: &Grid,
    a: P2,
    b: P2,
    (i_lo, i_hi, j_lo, j_hi): (i64, i64, i64, i64),
    cell: &mut dyn FnMut(i64, i64) -> bool,
    pair: &mut dyn FnMut((i64, i64), (i64, i64)) -> bool,
) -> bool {
    let (ua, va) = grid.uv(a);
    let (ub, vb) = grid.uv(b);
    if !(ua.is_finite() && va.is_finite() && ub.is_finite() && vb.is_finite()) {
        return true;
    }
    let transposed = (vb - va).abs() > (ub - ua).abs();
    // Iterate over the major axis m; n is the minor axis.
    let (m0, n0, m1, n1) = if transposed {
        (va, ua, vb, ub)
    } else {
        (ua, va, ub, vb)
    };
    let (m_lo_c, m_hi_c, n_lo_c, n_hi_c) = if transposed {
        (j_lo, j_hi, i_lo, i_hi)
    } else {
        (i_lo, i_hi, j_lo, j_hi)
    };
    let ij = |m: i64, n: i64| if transposed { (n, m) } else { (m, n) };
    let (mmin, mmax) = (m0.min(m1), m0.max(m1));
    if mmax - mmin < EDGE_EPS {
        // A point (or a segment shorter than the tolerance): the cell holding it, if any.
        let (i, j) = (m0.floor() as i64, n0.floor() as i64);
        let inside = m0 - (i as f64) > EDGE_EPS
            && (i as f64 + 1.0) - m0 > EDGE_EPS
            && n0 - (j as f64) > EDGE_EPS
            && (j as f64 + 1.0) - n0 > EDGE_EPS;
        if inside && (m_lo_c..=m_hi_c).contains(&i) && (n_lo_c..=n_hi_c).contains(&j) {
            let (ci, cj) = ij(i, j);
            return cell(ci, cj);
        }
        return false;
    }
    let slope = (n1 - n0) / (m1 - m0);
    let n_at = |m: f64| n0 + slope * (m - m0);
    let c_lo = (mmin.floor() as i64).max(m_lo_c);
    let c_hi = (mmax.floor() as i64).min(m_hi_c);
    // Along a grid line of the minor axis: the cells on both sides.
    let on_line = (n1 - n0).abs() < EDGE_EPS && (n0 - n0.round()).abs() < EDGE_EPS;
    if on_line {
        let line = n0.round() as i64;
        for col in c_lo..=c_hi {
            let a0 = mmin.max(col as f64);
            let a1 = mmax.min(col as f64 + 1.0);
            if a1 - a0 > EDGE_EPS
                && line > n_lo_c
                && line <= n_hi_c
                && pair(ij(col, line - 1), ij(col, line))
            {
                return true;
            }
        }
        return false;
    }
    let mut col = c_lo;
    while col <= c_hi {
        let a0 = mmin.max(col as f64 + EDGE_EPS);
        let a1 = mmax.min(col as f64 + 1.0 - EDGE_EPS);
        if a1 > a0 {
            let (p, q) = (n_at(a0), n_at(a1));
            let (vmin, vmax) = (p.min(q), p.max(q));
            let r_lo = (vmin.floor() as i64).max(n_lo_c);
            let r_hi = (vmax.floor() as i64).min(n_hi_c);
            let mut row = r_lo;
            while row <= r_hi {
                let o0 = vmin.max(row as f64 + EDGE_EPS);
                let o1 = vmax.min(row as f64 + 1.0 - EDGE_EPS);
                if o1 >= o0 {
                    let (ci, cj) = ij(col, row);
                    if cell(ci, cj) {
                        return true;
                    }
                }
                row += 1;
            }
        }
        col += 1;
    }
    false
}

/// A 4-connected set of blocked cells.
#[derive(Debug, Clone)]
pub struct Component {
    /// Bounding box in cells, inclusive: (i0, i1, j0, j1).
    pub bbox: (i64, i64, i64, i64),
    /// Membership over the bounding box, row-major.
    bits: Vec<bool>,
    /// Convex hull of its cells, counter-clockwise [m].
    pub hull: Vec<P2>,
}

/// Convex hull of `points`, counter-clockwise, without collinear points
/// (Andrew's monotone chain).
pub fn convex_hull(mut points: Vec<P2>) -> Vec<P2> {
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let turn =
        |o: P2, a: P2, b: P2| super::geom::cross(super::geom::sub(a, o), super::geom::sub(b, o));
    let mut lower: Vec<P2> = Vec::new();
    for &p in &points {
        while lower.len() >= 2 && turn(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<P2> = Vec::new();
    for &p in points.iter().rev() {
        while upper.len() >= 2 && turn(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// True when the segment `a`–`b` and the convex polygon `hull`
/// (counter-clockwise) are strictly separated by the segment's line or by a
/// line through an edge of the polygon (so they do not meet).
pub fn separated_from_hull(a: P2, b: P2, hull: &[P2]) -> bool {
    use super::geom::{cross, sub};
    if hull.len() < 3 {
        return false;
    }
    let ab = sub(b, a);
    let (mut left, mut right) = (false, false);
    for &v in hull {
        let c = cross(ab, sub(v, a));
        left |= c >= 0.0;
        right |= c <= 0.0;
    }
    if !(left && right) {
        return true;
    }
    for k in 0..hull.len() {
        let (p, q) = (hull[k], hull[(k + 1) % hull.len()]);
        let e = sub(q, p);
        if cross(e, sub(a, p)) < 0.0 && cross(e, sub(b, p)) < 0.0 {
            return true;
        }
    }
    false
}

impl Component {
    /// True when cell (i, j) belongs to the component.
    pub fn has(&self, i: i64, j: i64) -> bool {
        let (i0, i1, j0, j1) = self.bbox;
        if i < i0 || i > i1 || j < j0 || j > j1 {
            return false;
        }
        let w = (i1 - i0 + 1) as usize;
        self.bits[(j - j0) as usize * w + (i - i0) as usize]
    }
}

/// An oracle with its components, found by flood fill on first use.
pub struct Obstacles<'a> {
    oracle: Box<dyn CellOracle + 'a>,
    comp_of: HashMap<(i64, i64), usize>,
    /// Components found so far.
    pub comps: Vec<Component>,
    /// Largest component flood-filled [cells]; larger ones are cut there.
    pub max_component_cells: usize,
}

impl<'a> Obstacles<'a> {
    /// Wraps an oracle.
    pub fn new(oracle: Box<dyn CellOracle + 'a>) -> Self {
        Obstacles {
            oracle,
            comp_of: HashMap::new(),
            comps: Vec::new(),
            max_component_cells: 4_000_000,
        }
    }

    /// The raster.
    pub fn grid(&self) -> Grid {
        *self.oracle.grid()
    }

    /// True when cell (i, j) is blocked (outside the grid: the oracle's rule).
    pub fn blocked(&mut self, i: i64, j: i64) -> bool {
        let g = *self.oracle.grid();
        if i < 0 || j < 0 || i >= g.ni as i64 || j >= g.nj as i64 {
            return self.oracle.outside_blocked();
        }
        self.oracle.blocked(i as usize, j as usize)
    }

    /// True when the point `p` lies in a cell that is an obstacle without
    /// inflation (outside the grid: the oracle's rule).
    pub fn core_blocked_at(&mut self, p: P2) -> bool {
        match self.oracle.grid().cell_of(p) {
            Some((i, j)) => self.oracle.core_blocked(i, j),
            None => self.oracle.outside_blocked(),
        }
    }

    /// The component holding blocked cell (i, j) (flood-filled now if new);
    /// `None` for a free cell or one outside the grid.
    pub fn component_of(&mut self, i: i64, j: i64) -> Option<usize> {
        if let Some(&c) = self.comp_of.get(&(i, j)) {
            return Some(c);
        }
        let g = *self.oracle.grid();
        if i < 0 || j < 0 || i >= g.ni as i64 || j >= g.nj as i64 || !self.blocked(i, j) {
            return None;
        }
        let id = self.comps.len();
        let mut cells = vec![(i, j)];
        let mut stack = vec![(i, j)];
        self.comp_of.insert((i, j), id);
        while let Some((ci, cj)) = stack.pop() {
            if cells.len() >= self.max_component_cells {
                break;
            }
            for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let (ni, nj) = (ci + di, cj + dj);
                if ni < 0 || nj < 0 || ni >= g.ni as i64 || nj >= g.nj as i64 {
                    continue;
                }
                if self.comp_of.contains_key(&(ni, nj)) || !self.blocked(ni, nj) {
                    continue;
                }
                self.comp_of.insert((ni, nj), id);
                cells.push((ni, nj));
                stack.push((ni, nj));
            }
        }
        let (mut i0, mut i1, mut j0, mut j1) = (i, i, j, j);
        for &(a, b) in &cells {
            i0 = i0.min(a);
            i1 = i1.max(a);
            j0 = j0.min(b);
            j1 = j1.max(b);
        }
        let w = (i1 - i0 + 1) as usize;
        let mut bits = vec![false; w * (j1 - j0 + 1) as usize];
        let mut corners = Vec::new();
        for &(a, b) in &cells {
            bits[(b - j0) as usize * w + (a - i0) as usize] = true;
        }
        for &(a, b) in &cells {
            // Corners of cells on the component's boundary are enough for the hull.
            let inner = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().all(|&(di, dj)| {
                let (x, y) = (a + di, b + dj);
                x >= i0
                    && x <= i1
                    && y >= j0
                    && y <= j1
                    && bits[(y - j0) as usize * w + (x - i0) as usize]
            });
            if !inner {
                for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    corners.push(g.corner(a + di, b + dj));
                }
            }
        }
        self.comps.push(Component {
            bbox: (i0, i1, j0, j1),
            bits,
            hull: convex_hull(corners),
        });
        Some(id)
    }

    /// The blocked cells the segment crosses that belong to none of `known`:
    /// the components holding them (flood-filled now if new). `None` when the
    /// segment leaves the grid where the outside is blocked.
    pub fn new_components_on(&mut self, a: P2, b: P2, known: &[usize]) -> Option<Vec<usize>> {
        let g = self.grid();
        let mut crossed = Vec::new();
        let mut pairs = Vec::new();
        let outside = self.oracle.outside_blocked();
        let mut left = false;
        let outside_grid = |i: i64, j: i64| i < 0 || j < 0 || i >= g.ni as i64 || j >= g.nj as i64;
        visit_cells(
            &g,
            a,
            b,
            (i64::MIN / 4, i64::MAX / 4, i64::MIN / 4, i64::MAX / 4),
            &mut |i, j| {
                if outside_grid(i, j) {
                    if outside {
                        left = true;
                        return true;
                    }
                    return false;
                }
                crossed.push((i, j));
                false
            },
            &mut |p, q| {
                pairs.push((p, q));
                false
            },
        );
        if left {
            return None;
        }
        let mut out: Vec<usize> = Vec::new();
        let mut hits = Vec::new();
        for (i, j) in crossed {
            if self.blocked(i, j) {
                hits.push((i, j));
            }
        }
        for (p, q) in pairs {
            if outside_grid(p.0, p.1) || outside_grid(q.0, q.1) {
                continue;
            }
            if self.blocked(p.0, p.1) && self.blocked(q.0, q.1) {
                hits.push(p);
            }
        }
        for (i, j) in hits {
            if let Some(c) = self.component_of(i, j) {
                if !known.contains(&c) && !out.contains(&c) {
                    out.push(c);
                }
            }
        }
        Some(out)
    }
}

/// The obstacles one leg of the route avoids: some of the components.
#[derive(Debug, Clone, Default)]
pub struct ActiveSet {
    /// Component ids.
    pub comps: Vec<usize>,
    /// Convex corners of their union (where shortest paths may bend) [m].
    pub vertices: Vec<P2>,
}

impl ActiveSet {
    /// Recomputes the vertices from the components of `obs`.
    pub fn refresh(&mut self, obs: &Obstacles<'_>) {
        let g = obs.grid();
        let member = |i: i64, j: i64| self.comps.iter().any(|&c| obs.comps[c].has(i, j));
        let mut seen = std::collections::HashSet::new();
        let mut vertices = Vec::new();
        for &c in &self.comps {
            let (i0, i1, j0, j1) = obs.comps[c].bbox;
            for j in j0..=j1 + 1 {
                for i in i0..=i1 + 1 {
                    // Lattice corner (i, j): cells (i-1, j-1), (i, j-1), (i-1, j), (i, j).
                    let q = [
                        member(i - 1, j - 1),
                        member(i, j - 1),
                        member(i - 1, j),
                        member(i, j),
                    ];
                    let n = q.iter().filter(|&&b| b).count();
                    let diagonal = n == 2 && q[0] == q[3];
                    if (n == 1 || diagonal) && seen.insert((i, j)) {
                        vertices.push(g.corner(i, j));
                    }
                }
            }
        }
        self.vertices = vertices;
    }

    /// True when the segment `a`–`b` crosses the interior of no cell of the set.
    pub fn segment_free(&self, obs: &Obstacles<'_>, a: P2, b: P2) -> bool {
        if self.comps.is_empty() {
            return true;
        }
        let g = obs.grid();
        let (ua, va) = ((a[0] - g.x0_m) / g.cell_m, (a[1] - g.y0_m) / g.cell_m);
        let (ub, vb) = ((b[0] - g.x0_m) / g.cell_m, (b[1] - g.y0_m) / g.cell_m);
        let (umin, umax, vmin, vmax) = (ua.min(ub), ua.max(ub), va.min(vb), va.max(vb));
        for &c in &self.comps {
            let comp = &obs.comps[c];
            let (i0, i1, j0, j1) = comp.bbox;
            if umax < i0 as f64
                || umin > (i1 + 1) as f64
                || vmax < j0 as f64
                || vmin > (j1 + 1) as f64
            {
                continue;
            }
            let (i0, i1, j0, j1) = comp.bbox;
            let hit = visit_cells(
                &g,
                a,
                b,
                (i0 - 1, i1 + 1, j0 - 1, j1 + 1),
                &mut |i, j| comp.has(i, j),
                &mut |p, q| comp.has(p.0, p.1) && comp.has(q.0, q.1),
            );
            if hit {
                return false;
            }
        }
        true
    }
}

/// The planner's obstacles at one altitude: a cell is blocked where the
/// world is not clear at its centre or at the centres of the cells within
/// the inflation radius (evaluated lazily, each cell once), or where the
/// repair forced it.
pub struct ClearanceOracle<'a> {
    env: &'a dyn Environment,
    grid: Grid,
    z_m: f64,
    inflate_cells: i64,
    /// 0 unknown, 1 free, 2 blocked.
    raw: Vec<u8>,
    inflated: Vec<u8>,
    forced: Vec<(P2, f64)>,
    free: Vec<(P2, f64)>,
}

impl<'a> ClearanceOracle<'a> {
    /// Obstacles at altitude `z_m` [m], inflated by `inflate_m` [m]; cells
    /// within a `forced` disk `(centre, radius)` are blocked, cells within a
    /// `free` disk are free (the start, where it lies in an inflated obstacle).
    pub fn new(
        env: &'a dyn Environment,
        grid: Grid,
        z_m: f64,
        inflate_m: f64,
        forced: Vec<(P2, f64)>,
        free: Vec<(P2, f64)>,
    ) -> Self {
        let n = grid.ni * grid.nj;
        ClearanceOracle {
            env,
            grid,
            z_m,
            inflate_cells: (inflate_m.max(0.0) / grid.cell_m).ceil() as i64,
            raw: vec![0; n],
            inflated: vec![0; n],
            forced,
            free,
        }
    }

    fn raw_blocked(&mut self, i: i64, j: i64) -> bool {
        if i < 0 || j < 0 || i >= self.grid.ni as i64 || j >= self.grid.nj as i64 {
            return true;
        }
        let k = j as usize * self.grid.ni + i as usize;
        if self.raw[k] == 0 {
            let c = self.grid.centre(i as usize, j as usize);
            let h = 0.45 * self.grid.cell_m;
            let clear = [[0.0, 0.0], [h, h], [-h, h], [h, -h], [-h, -h]]
                .iter()
                .all(|d| self.env.is_clear(c[0] + d[0], c[1] + d[1], self.z_m));
            let forced = self
                .forced
                .iter()
                .any(|(p, r)| super::geom::dist(*p, c) <= *r);
            self.raw[k] = if clear && !forced { 1 } else { 2 };
        }
        self.raw[k] == 2
    }
}

impl CellOracle for ClearanceOracle<'_> {
    fn grid(&self) -> &Grid {
        &self.grid
    }
    fn blocked(&mut self, i: usize, j: usize) -> bool {
        let k = j * self.grid.ni + i;
        if self.inflated[k] == 0 {
            let c = self.grid.centre(i, j);
            let free = self
                .free
                .iter()
                .any(|(p, r)| super::geom::dist(*p, c) <= *r);
            let mut b = false;
            if !free {
                let r = self.inflate_cells;
                'search: for dj in -r..=r {
                    for di in -r..=r {
                        if di * di + dj * dj > r * r + r {
                            continue;
                        }
                        if self.raw_blocked(i as i64 + di, j as i64 + dj) {
                            b = true;
                            break 'search;
                        }
                    }
                }
            }
            self.inflated[k] = if b { 2 } else { 1 };
        }
        self.inflated[k] == 2
    }
    fn outside_blocked(&self) -> bool {
        true
    }
    fn core_blocked(&mut self, i: usize, j: usize) -> bool {
        self.raw_blocked(i as i64, j as i64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_along_edges_and_through_corners_are_free() {
        let grid = Grid::covering(0.0, 10.0, 0.0, 10.0, 1.0);
        let mut cells = vec![false; 100];
        cells[5 * 10 + 5] = true; // cell (5, 5)
        cells[6 * 10 + 6] = true; // cell (6, 6): touches (5, 5) at the corner (6, 6)
        let mut obs = Obstacles::new(Box::new(DenseCells { grid, cells }));
        let c0 = obs.component_of(5, 5).unwrap();
        let c1 = obs.component_of(6, 6).unwrap();
        assert_ne!(c0, c1, "diagonal cells are separate components");
        let mut set = ActiveSet {
            comps: vec![c0, c1],
            vertices: vec![],
        };
        set.refresh(&obs);
        // Along the edge y = 5 and through the pinch corner (6, 6).
        assert!(set.segment_free(&obs, [0.0, 5.0], [10.0, 5.0]));
        assert!(set.segment_free(&obs, [4.0, 8.0], [8.0, 4.0]));
        assert!(set.segment_free(&obs, [5.0, 0.0], [5.0, 10.0]));
        // Through the interior.
        assert!(!set.segment_free(&obs, [0.0, 5.5], [10.0, 5.5]));
        assert!(!set.segment_free(&obs, [0.0, 0.0], [10.0, 10.0]));
        assert!(!set.segment_free(&obs, [5.2, 0.0], [5.3, 10.0]));
        // Corners: (5,5), (6,5), (5,6) of the first, (7,6), (6,7), (7,7) of the second, and the pinch (6,6).
        assert_eq!(set.vertices.len(), 7, "{:?}", set.vertices);
    }
}
