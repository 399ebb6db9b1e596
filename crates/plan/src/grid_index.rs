//! A uniform horizontal grid of buckets over vertex positions, for the
//! Nearest and Near queries of section 4 with vertices that can move (a
//! rewired subtree is re-propagated). Distances are 3D Euclidean; the grid
//! buckets by (x, y) only, since trees are wide and flat.

/// Bucket index over 3D points keyed by `u32` ids.
#[derive(Debug, Clone)]
pub struct GridIndex {
    x0: f64,
    y0: f64,
    cell_m: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<u32>>,
    positions: Vec<[f64; 3]>,
    present: Vec<bool>,
}

impl GridIndex {
    /// An empty index over the rectangle `[x0, x1] × [y0, y1]` [m] with
    /// buckets of `cell_m` [m]; points outside are clamped to the border buckets.
    pub fn new(x0: f64, x1: f64, y0: f64, y1: f64, cell_m: f64) -> Self {
        let nx = (((x1 - x0) / cell_m).ceil() as usize).clamp(1, 4096);
        let ny = (((y1 - y0) / cell_m).ceil() as usize).clamp(1, 4096);
        let cell_m = ((x1 - x0) / nx as f64).max((y1 - y0) / ny as f64).max(1e-9);
        GridIndex {
            x0,
            y0,
            cell_m,
            nx,
            ny,
            buckets: vec![Vec::new(); nx * ny],
            positions: Vec::new(),
            present: Vec::new(),
        }
    }

    /// The bucket of `(x, y)` [m], clamped into the grid. The saturating cast
    /// is the floor clamped to `[0, n − 1]` without a `floor` call: it
    /// truncates (the floor for values ≥ 0), maps every value below 1 and NaN
    /// to 0, and `min` clamps the top.
    fn cell_of(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = (((x - self.x0) / self.cell_m) as usize).min(self.nx - 1);
        let cy = (((y - self.y0) / self.cell_m) as usize).min(self.ny - 1);
        (cx, cy)
    }

    /// Inserts (or moves) point `id` to `p` [m].
    pub fn insert(&mut self, id: u32, p: [f64; 3]) {
        let i = id as usize;
        if i >= self.positions.len() {
            self.positions.resize(i + 1, [0.0; 3]);
            self.present.resize(i + 1, false);
        }
        if self.present[i] {
            self.remove(id);
        }
        let (cx, cy) = self.cell_of(p[0], p[1]);
        self.buckets[cy * self.nx + cx].push(id);
        self.positions[i] = p;
        self.present[i] = true;
    }

    /// Removes point `id` if present.
    pub fn remove(&mut self, id: u32) {
        let i = id as usize;
        if i >= self.present.len() || !self.present[i] {
            return;
        }
        let p = self.positions[i];
        let (cx, cy) = self.cell_of(p[0], p[1]);
        let b = &mut self.buckets[cy * self.nx + cx];
        if let Some(k) = b.iter().position(|&v| v == id) {
            b.swap_remove(k);
        }
        self.present[i] = false;
    }

    fn dist2(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
    }

    /// Nearest of the points for which `accept(id)` holds, by 3D distance;
    /// ties go to the smaller id. `None` if there is none.
    pub fn nearest(&self, q: [f64; 3], accept: impl Fn(u32) -> bool) -> Option<u32> {
        let (cx, cy) = self.cell_of(q[0], q[1]);
        let mut best: Option<(f64, u32)> = None;
        let max_ring = self.nx.max(self.ny);
        for ring in 0..=max_ring {
            // Every point in ring `ring` or beyond is at least (ring − 1)·cell away horizontally.
            if let Some((d2, _)) = best {
                let gap = (ring as f64 - 1.0).max(0.0) * self.cell_m;
                if gap * gap > d2 {
                    break;
                }
            }
            let (r, cxi, cyi) = (ring as isize, cx as isize, cy as isize);
            let mut visit = |x: isize, y: isize| {
                if x < 0 || y < 0 || x >= self.nx as isize || y >= self.ny as isize {
                    return;
                }
                for &id in &self.buckets[y as usize * self.nx + x as usize] {
                    if !accept(id) {
                        continue;
                    }
                    let d2 = Self::dist2(&self.positions[id as usize], &q);
                    if best.is_none_or(|(bd, bid)| d2 < bd || (d2 == bd && id < bid)) {
                        best = Some((d2, id));
                    }
                }
            };
            // The ring's cells only (the answer, the least (distance, id), does not
            // depend on the order): its bottom and top rows, then the two ends of
            // the rows between.
            for y in [cyi - r, cyi + r]
                .into_iter()
                .take(if r == 0 { 1 } else { 2 })
            {
                if y < 0 || y >= self.ny as isize {
                    continue;
                }
                for x in (cxi - r).max(0)..=(cxi + r).min(self.nx as isize - 1) {
                    visit(x, y);
                }
            }
            for y in (cyi - r + 1).max(0)..=(cyi + r - 1).min(self.ny as isize - 1) {
                visit(cxi - r, y);
                visit(cxi + r, y);
            }
        }
        best.map(|(_, id)| id)
    }

    /// All points within `radius_m` [m] of `q`, in increasing id order.
    pub fn within(&self, q: [f64; 3], radius_m: f64) -> Vec<u32> {
        let r2 = radius_m * radius_m;
        let (x0, y0) = self.cell_of(q[0] - radius_m, q[1] - radius_m);
        let (x1, y1) = self.cell_of(q[0] + radius_m, q[1] + radius_m);
        let mut out = Vec::new();
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &id in &self.buckets[y * self.nx + x] {
                    if Self::dist2(&self.positions[id as usize], &q) <= r2 {
                        out.push(id);
                    }
                }
            }
        }
        out.sort_unstable();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn nearest_and_within_equal_brute_force_on_seeded_points() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut g = GridIndex::new(0.0, 40_000.0, 0.0, 30_000.0, 1000.0);
        let mut pts = Vec::new();
        for id in 0..3000u32 {
            let p = [
                rng.random_range(-500.0..40_500.0),
                rng.random_range(0.0..30_000.0),
                rng.random_range(6000.0..9000.0),
            ];
            g.insert(id, p);
            pts.push(p);
        }
        // Move some, remove some.
        for id in (0..3000u32).step_by(7) {
            let p = [
                rng.random_range(0.0..40_000.0),
                rng.random_range(0.0..30_000.0),
                7000.0,
            ];
            g.insert(id, p);
            pts[id as usize] = p;
        }
        for id in (0..3000u32).step_by(11) {
            g.remove(id);
        }
        let alive = |id: u32| !id.is_multiple_of(11);
        for _ in 0..300 {
            let q = [
                rng.random_range(0.0..40_000.0),
                rng.random_range(0.0..30_000.0),
                rng.random_range(6000.0..9000.0),
            ];
            let brute = (0..3000u32)
                .filter(|&i| alive(i))
                .min_by(|&a, &b| {
                    GridIndex::dist2(&pts[a as usize], &q)
                        .total_cmp(&GridIndex::dist2(&pts[b as usize], &q))
                        .then(a.cmp(&b))
                })
                .unwrap();
            assert_eq!(g.nearest(q, |_| true), Some(brute));
            let r = rng.random_range(100.0..3000.0);
            let want: Vec<u32> = (0..3000u32)
                .filter(|&i| alive(i) && GridIndex::dist2(&pts[i as usize], &q) <= r * r)
                .collect();
            assert_eq!(g.within(q, r), want);
        }
    }
}
