//! The visiting order (section 4): a travelling-salesman tour over Euclidean
//! distances between the depot and the sites, as the paper does.
//!
//! * Exact by Held–Karp dynamic programming, `O(2ⁿ n²)` time and `O(2ⁿ n)`
//!   memory, for up to [`EXACT_LIMIT`] sites (16 sites: 1 M states × 16,
//!   about 0.1 s).
//! * Beyond that, nearest neighbour followed by 2-opt and Or-opt moves to a
//!   local optimum (typically within a few percent of optimal).
//!
//! The depot is node 0 and is not part of the returned order; the tour is
//! depot → order\[0\] → … → order\[n−1\] → depot. Ties are broken by index so
//! the result is deterministic.

/// Largest number of sites solved exactly.
pub const EXACT_LIMIT: usize = 16;

/// Euclidean distance between two points [m].
pub fn euclidean_distance_m(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Length [m] of the closed tour depot → `order` → depot.
pub fn tour_length_m(depot: &[f64; 3], sites: &[[f64; 3]], order: &[usize]) -> f64 {
    let mut length = 0.0;
    let mut prev = *depot;
    for &i in order {
        length += euclidean_distance_m(&prev, &sites[i]);
        prev = sites[i];
    }
    length + euclidean_distance_m(&prev, depot)
}

/// Shortest closed tour from `depot` through all `sites` (indices into
/// `sites`): exact up to [`EXACT_LIMIT`] sites, 2-opt + Or-opt beyond.
pub fn visiting_order_tsp(depot: &[f64; 3], sites: &[[f64; 3]]) -> Vec<usize> {
    if sites.len() <= EXACT_LIMIT {
        held_karp(depot, sites)
    } else {
        let mut order = nearest_neighbour(depot, sites);
        improve_two_opt_or_opt(depot, sites, &mut order);
        order
    }
}

/// Largest number of sites whose orders [`best_orders`] ranks exhaustively.
pub const ALL_ORDERS_LIMIT: usize = 7;

/// The `count` shortest closed Euclidean tours from `depot` through all
/// `sites` (as orders, shortest first; ties in lexicographic order): every
/// order ranked up to [`ALL_ORDERS_LIMIT`] sites; beyond, the TSP order and
/// the orders one 2-opt reversal or one relocation of a site away from it.
pub fn best_orders(depot: &[f64; 3], sites: &[[f64; 3]], count: usize) -> Vec<Vec<usize>> {
    let n = sites.len();
    let mut candidates: Vec<Vec<usize>> = if n <= ALL_ORDERS_LIMIT {
        permutations(n)
    } else {
        neighbours_of(&visiting_order_tsp(depot, sites))
    };
    let mut ranked: Vec<(f64, Vec<usize>)> = candidates
        .drain(..)
        .map(|o| (tour_length_m(depot, sites, &o), o))
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    ranked.dedup_by(|a, b| a.1 == b.1);
    ranked.into_iter().take(count).map(|(_, o)| o).collect()
}

/// Every order of `n` items, in lexicographic order.
fn permutations(n: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut current: Vec<usize> = (0..n).collect();
    loop {
        out.push(current.clone());
        // The next permutation in lexicographic order, or the end.
        let Some(i) = (1..n).rev().find(|&i| current[i - 1] < current[i]) else {
            return out;
        };
        let j = (i..n)
            .rev()
            .find(|&j| current[j] > current[i - 1])
            .expect("a larger item after i - 1");
        current.swap(i - 1, j);
        current[i..].reverse();
    }
}

/// `order` and the orders one 2-opt reversal or one relocation away from it.
fn neighbours_of(order: &[usize]) -> Vec<Vec<usize>> {
    let n = order.len();
    let mut out = vec![order.to_vec()];
    for i in 0..n {
        for j in i + 1..n {
            let mut o = order.to_vec();
            o[i..=j].reverse();
            out.push(o);
        }
        for j in 0..n {
            if j != i {
                let mut o = order.to_vec();
                let site = o.remove(i);
                o.insert(j, site);
                out.push(o);
            }
        }
    }
    out
}

fn distance_matrix(depot: &[f64; 3], sites: &[[f64; 3]]) -> Vec<Vec<f64>> {
    let pts: Vec<[f64; 3]> = std::iter::once(*depot)
        .chain(sites.iter().copied())
        .collect();
    pts.iter()
        .map(|a| pts.iter().map(|b| euclidean_distance_m(a, b)).collect())
        .collect()
}

/// Exact Held–Karp over the sites (node 0 = depot).
pub fn held_karp(depot: &[f64; 3], sites: &[[f64; 3]]) -> Vec<usize> {
    let n = sites.len();
    if n <= 1 {
        return (0..n).collect();
    }
    let d = distance_matrix(depot, sites);
    let full = 1usize << n;
    // cost[mask * n + j]: shortest path from the depot visiting `mask`, ending at site j ∈ mask.
    let mut cost = vec![f64::INFINITY; full * n];
    let mut parent = vec![u8::MAX; full * n];
    for j in 0..n {
        cost[(1 << j) * n + j] = d[0][j + 1];
    }
    for mask in 1..full {
        for j in 0..n {
            if mask & (1 << j) == 0 {
                continue;
            }
            let c = cost[mask * n + j];
            if !c.is_finite() {
                continue;
            }
            for k in 0..n {
                if mask & (1 << k) != 0 {
                    continue;
                }
                let next = mask | (1 << k);
                let nc = c + d[j + 1][k + 1];
                if nc < cost[next * n + k] {
                    cost[next * n + k] = nc;
                    parent[next * n + k] = j as u8;
                }
            }
        }
    }
    let last_mask = full - 1;
    let mut best = (f64::INFINITY, 0);
    for j in 0..n {
        let c = cost[last_mask * n + j] + d[j + 1][0];
        if c < best.0 {
            best = (c, j);
        }
    }
    let mut order = Vec::with_capacity(n);
    let (mut mask, mut j) = (last_mask, best.1);
    loop {
        order.push(j);
        let p = parent[mask * n + j];
        mask &= !(1 << j);
        if p == u8::MAX {
            break;
        }
        j = p as usize;
    }
    order.reverse();
    canonical_direction(&mut order);
    order
}

/// A closed tour and its reverse have the same length: return the one whose
/// first site has the smaller index, so results do not depend on DP tie order.
fn canonical_direction(order: &mut [usize]) {
    if order.len() > 1 && order[order.len() - 1] < order[0] {
        order.reverse();
    }
}

/// Nearest-neighbour construction from the depot.
pub fn nearest_neighbour(depot: &[f64; 3], sites: &[[f64; 3]]) -> Vec<usize> {
    let mut left: Vec<usize> = (0..sites.len()).collect();
    let mut order = Vec::with_capacity(sites.len());
    let mut at = *depot;
    while !left.is_empty() {
        let (k, _) = left
            .iter()
            .enumerate()
            .map(|(k, &i)| (k, euclidean_distance_m(&at, &sites[i])))
            .fold(
                (0, f64::INFINITY),
                |best, c| if c.1 < best.1 { c } else { best },
            );
        let i = left.remove(k);
        order.push(i);
        at = sites[i];
    }
    order
}

/// 2-opt and Or-opt (moving segments of 1–3 sites) until no move improves
/// the tour by more than 1 mm.
pub fn improve_two_opt_or_opt(depot: &[f64; 3], sites: &[[f64; 3]], order: &mut Vec<usize>) {
    let n = order.len();
    if n < 3 {
        return;
    }
    let d = distance_matrix(depot, sites);
    // Positions 0 and n+1 are the depot (node 0); site i is node i+1.
    let node = |tour: &[usize], p: usize| {
        if p == 0 || p == tour.len() + 1 {
            0
        } else {
            tour[p - 1] + 1
        }
    };
    let eps = 1e-3;
    let mut improved = true;
    while improved {
        improved = false;
        // 2-opt: reverse tour[i..=j] (positions i+1..=j+1).
        for i in 0..n - 1 {
            for j in i + 1..n {
                let (a, b) = (node(order, i), node(order, i + 1));
                let (c, e) = (node(order, j + 1), node(order, j + 2));
                let delta = d[a][c] + d[b][e] - d[a][b] - d[c][e];
                if delta < -eps {
                    order[i..=j].reverse();
                    improved = true;
                }
            }
        }
        // Or-opt: move a segment of length 1..=3 elsewhere (either direction).
        for len in 1..=3.min(n - 1) {
            let mut i = 0;
            while i + len <= n {
                let seg: Vec<usize> = order[i..i + len].to_vec();
                let mut rest: Vec<usize> = order[..i].to_vec();
                rest.extend_from_slice(&order[i + len..]);
                let current = tour_length_m(depot, sites, order);
                let mut best: Option<(f64, Vec<usize>)> = None;
                for at in 0..=rest.len() {
                    for reversed in [false, true] {
                        let mut cand = rest[..at].to_vec();
                        if reversed {
                            cand.extend(seg.iter().rev());
                        } else {
                            cand.extend_from_slice(&seg);
                        }
                        cand.extend_from_slice(&rest[at..]);
                        let l = tour_length_m(depot, sites, &cand);
                        if l < current - eps && best.as_ref().is_none_or(|b| l < b.0) {
                            best = Some((l, cand));
                        }
                    }
                }
                if let Some((_, cand)) = best {
                    *order = cand;
                    improved = true;
                }
                i += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute_force(depot: &[f64; 3], sites: &[[f64; 3]]) -> f64 {
        fn permute(k: usize, p: &mut Vec<usize>, f: &mut dyn FnMut(&[usize])) {
            if k == p.len() {
                f(p);
                return;
            }
            for i in k..p.len() {
                p.swap(k, i);
                permute(k + 1, p, f);
                p.swap(k, i);
            }
        }
        let mut best = f64::INFINITY;
        let mut p: Vec<usize> = (0..sites.len()).collect();
        permute(0, &mut p, &mut |o| {
            best = best.min(tour_length_m(depot, sites, o))
        });
        best
    }

    fn random_instance(rng: &mut ChaCha8Rng, n: usize) -> ([f64; 3], Vec<[f64; 3]>) {
        let mut p = || {
            [
                rng.random_range(0.0..40_000.0),
                rng.random_range(0.0..30_000.0),
                rng.random_range(6000.0..8000.0),
            ]
        };
        let depot = p();
        (depot, (0..n).map(|_| p()).collect())
    }

    #[test]
    fn square_golden() {
        // Depot at a corner of a 1 km square, sites at the other three corners: the
        // optimal tour is the perimeter, 4 km, visiting the corners in cyclic order.
        let depot = [0.0, 0.0, 0.0];
        let sites = [
            [1000.0, 1000.0, 0.0],
            [1000.0, 0.0, 0.0],
            [0.0, 1000.0, 0.0],
        ];
        let order = visiting_order_tsp(&depot, &sites);
        assert!((tour_length_m(&depot, &sites, &order) - 4000.0).abs() < 1e-9);
        assert_eq!(order, vec![1, 0, 2]);
    }

    #[test]
    fn held_karp_equals_brute_force_on_seeded_random_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in 1..=8 {
            for _ in 0..6 {
                let (depot, sites) = random_instance(&mut rng, n);
                let order = visiting_order_tsp(&depot, &sites);
                let mut sorted = order.clone();
                sorted.sort();
                assert_eq!(sorted, (0..n).collect::<Vec<_>>());
                let l = tour_length_m(&depot, &sites, &order);
                assert!((l - brute_force(&depot, &sites)).abs() < 1e-6, "n = {n}");
            }
        }
    }

    #[test]
    fn heuristic_is_close_to_exact_on_seeded_random_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut worst: f64 = 0.0;
        for _ in 0..10 {
            let (depot, sites) = random_instance(&mut rng, 12);
            let exact = tour_length_m(&depot, &sites, &held_karp(&depot, &sites));
            let mut order = nearest_neighbour(&depot, &sites);
            improve_two_opt_or_opt(&depot, &sites, &mut order);
            let heuristic = tour_length_m(&depot, &sites, &order);
            assert!(heuristic >= exact - 1e-6);
            worst = worst.max(heuristic / exact - 1.0);
        }
        assert!(worst < 0.08, "worst excess {worst}");
    }

    #[test]
    fn large_instance_uses_the_heuristic_and_visits_every_site_once() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (depot, sites) = random_instance(&mut rng, 60);
        let order = visiting_order_tsp(&depot, &sites);
        let mut sorted = order.clone();
        sorted.sort();
        assert_eq!(sorted, (0..60).collect::<Vec<_>>());
        let nn = tour_length_m(&depot, &sites, &nearest_neighbour(&depot, &sites));
        assert!(tour_length_m(&depot, &sites, &order) <= nn);
    }

    #[test]
    fn best_orders_rank_every_order_of_few_sites_by_length() {
        // Four sites on a square around the depot: the two orders around the square
        // (either way) are the shortest closed tours.
        let depot = [0.0, 0.0, 0.0];
        let sites = [
            [1000.0, 1000.0, 0.0],
            [-1000.0, 1000.0, 0.0],
            [-1000.0, -1000.0, 0.0],
            [1000.0, -1000.0, 0.0],
        ];
        let best = best_orders(&depot, &sites, 30);
        assert_eq!(best.len(), 24, "every order of four sites");
        let lengths: Vec<f64> = best
            .iter()
            .map(|o| tour_length_m(&depot, &sites, o))
            .collect();
        assert!(lengths.windows(2).all(|w| w[0] <= w[1]), "{lengths:?}");
        // Around the square: 2 · 1414.2 + 3 · 2000 = 8828.4 m, eight orders (4 starts × 2 ways).
        let around = 2.0 * 2f64.sqrt() * 1000.0 + 6000.0;
        assert!((lengths[0] - around).abs() < 1e-6, "{}", lengths[0]);
        assert_eq!(
            lengths
                .iter()
                .filter(|&&l| (l - around).abs() < 1e-6)
                .count(),
            8
        );
        assert_eq!(best_orders(&depot, &sites, 5).len(), 5);
        // The exact TSP order is one of the shortest.
        let tsp = visiting_order_tsp(&depot, &sites);
        assert!((tour_length_m(&depot, &sites, &tsp) - around).abs() < 1e-6);
    }

    #[test]
    fn best_orders_of_many_sites_start_from_the_tsp_order() {
        let depot = [0.0, 0.0, 0.0];
        let sites: Vec<[f64; 3]> = (0..10)
            .map(|k| {
                let a = k as f64 * 0.6283;
                [5000.0 * a.cos(), 5000.0 * a.sin(), 0.0]
            })
            .collect();
        let best = best_orders(&depot, &sites, 5);
        assert_eq!(best.len(), 5);
        let tsp = visiting_order_tsp(&depot, &sites);
        assert!(
            tour_length_m(&depot, &sites, &best[0]) <= tour_length_m(&depot, &sites, &tsp) + 1e-9
        );
        for o in &best {
            let mut sorted = o.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..10).collect::<Vec<_>>(), "a permutation");
        }
    }
}
