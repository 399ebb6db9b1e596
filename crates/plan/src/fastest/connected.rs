//! The shortest connected path in the plane from a start through a
//! sequence of goals in order, around raster obstacles, with the touching
//! points optimised jointly over all legs.
//!
//! Each goal i offers candidate touching points (samples); a path from the
//! previous touching point to one of them bends only at convex corners of
//! the obstacles (a shortest path among polygons is taut), so one
//! multi-source Dijkstra per leg over {previous touching points, obstacle
//! corners, this goal's samples} with straight free segments as edges gives,
//! for every sample, the shortest path from the start through all earlier
//! goals to it. A previous touching point that already lies in goal i
//! touches it at no cost. The obstacles are taken lazily (constraint
//! generation): first none; then every obstacle component the current best
//! path crosses joins its leg's active set and the legs from there on are
//! solved again, until the path crosses none. Each round solves the problem
//! for a subset of the obstacles, so its length never exceeds the length
//! with all of them, and the last round's path avoids all of them.

use super::geom::{dist, P2};
use super::raster::{ActiveSet, Obstacles};

/// One goal as the route sees it.
pub struct Layer<'a> {
    /// Candidate touching points [m].
    pub samples: Vec<P2>,
    /// True for points that already lie in the goal (a touch at no cost).
    pub inside: Box<dyn Fn(P2) -> bool + 'a>,
    /// Index of the obstacle set the leg to this goal avoids.
    pub obstacles: usize,
}

/// The path found.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectedPath {
    /// The polyline: start, bends and touching points [m].
    pub points: Vec<P2>,
    /// For each goal, the index in `points` of its touching point.
    pub touch: Vec<usize>,
    /// For each goal, the index of the sample used, or `None` when the
    /// previous touching point already lay in it.
    pub sample: Vec<Option<usize>>,
    /// Length [m].
    pub length_m: f64,
    /// True when the path avoids every obstacle (not only those taken so far).
    pub complete: bool,
    /// Rounds of constraint generation.
    pub rounds: usize,
}

#[derive(Debug, Clone, Copy)]
enum Origin {
    Start,
    /// Reached as sample `sample` of this leg; `node` in the leg's Dijkstra.
    Sample {
        node: usize,
        sample: usize,
    },
    /// A member of the previous leg that lies in this goal.
    Inherited {
        prev: usize,
    },
}

#[derive(Debug, Clone, Copy)]
struct Member {
    p: P2,
    d: f64,
    origin: Origin,
}

struct LegSolution {
    members: Vec<Member>,
    /// Dijkstra nodes (sources, vertices, samples) and their parents.
    nodes: Vec<P2>,
    parent: Vec<usize>,
    n_sources: usize,
}

const NONE: usize = usize::MAX;

fn solve_leg(
    prev: &[Member],
    layer: &Layer<'_>,
    active: &ActiveSet,
    obs: &Obstacles<'_>,
) -> LegSolution {
    let n_sources = prev.len();
    let n_vertices = active.vertices.len();
    let mut nodes: Vec<P2> = prev.iter().map(|m| m.p).collect();
    nodes.extend_from_slice(&active.vertices);
    nodes.extend_from_slice(&layer.samples);
    let n = nodes.len();
    let mut d = vec![f64::INFINITY; n];
    let mut parent = vec![NONE; n];
    let mut done = vec![false; n];
    for (k, m) in prev.iter().enumerate() {
        d[k] = m.d;
    }
    let first_target = n_sources;
    loop {
        // Dense Dijkstra: the graph is complete (visibility decides each edge).
        let mut u = NONE;
        let mut best = f64::INFINITY;
        for k in 0..n {
            if !done[k] && d[k] < best {
                best = d[k];
                u = k;
            }
        }
        if u == NONE {
            break;
        }
        done[u] = true;
        if u >= n_sources + n_vertices {
            continue; // samples are not passed through
        }
        let pu = nodes[u];
        for w in first_target..n {
            if done[w] {
                continue;
            }
            let nd = d[u] + dist(pu, nodes[w]);
            if nd < d[w] && active.segment_free(obs, pu, nodes[w]) {
                d[w] = nd;
                parent[w] = u;
            }
        }
    }
    let mut members = Vec::new();
    for (s, k) in (n_sources + n_vertices..n).enumerate() {
        if d[k].is_finite() {
            members.push(Member {
                p: nodes[k],
                d: d[k],
                origin: Origin::Sample { node: k, sample: s },
            });
        }
    }
    for (k, m) in prev.iter().enumerate() {
        if (layer.inside)(m.p) {
            members.push(Member {
                p: m.p,
                d: m.d,
                origin: Origin::Inherited { prev: k },
            });
        }
    }
    LegSolution {
        members,
        nodes,
        parent,
        n_sources,
    }
}

/// Reconstructs the best path from the solved legs: points, touch indices,
/// samples used, and per leg the polyline piece (from its previous touching
/// point to its own).
fn reconstruct(legs: &[LegSolution], start: P2) -> Option<(ConnectedPath, Vec<Vec<P2>>)> {
    let last = legs.last()?;
    let (mut m_idx, best) = last
        .members
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.d.total_cmp(&b.1.d))?;
    let length = best.d;
    let n = legs.len();
    let mut pieces: Vec<Vec<P2>> = vec![Vec::new(); n];
    let mut samples = vec![None; n];
    for i in (0..n).rev() {
        let leg = &legs[i];
        let m = leg.members[m_idx];
        match m.origin {
            Origin::Start => return None,
            Origin::Inherited { prev } => {
                pieces[i] = vec![m.p];
                m_idx = prev;
            }
            Origin::Sample { node, sample } => {
                samples[i] = Some(sample);
                let mut chain = vec![leg.nodes[node]];
                let mut k = leg.parent[node];
                while k != NONE && k >= leg.n_sources {
                    chain.push(leg.nodes[k]);
                    k = leg.parent[k];
                }
                if k == NONE {
                    return None;
                }
                chain.push(leg.nodes[k]);
                chain.reverse();
                pieces[i] = chain;
                m_idx = k;
            }
        }
    }
    let mut points = vec![start];
    let mut touch = Vec::with_capacity(n);
    for piece in &pieces {
        // The piece starts at the previous touching point (already in `points`).
        for &p in piece.iter().skip(1) {
            points.push(p);
        }
        touch.push(points.len() - 1);
    }
    Some((
        ConnectedPath {
            points,
            touch,
            sample: samples,
            length_m: length,
            complete: false,
            rounds: 0,
        },
        pieces,
    ))
}

/// The shortest connected path from `start` through `layers` in order.
/// `obstacles[k]` is the obstacle set of the legs whose `Layer::obstacles`
/// is k. At most `max_rounds` rounds of constraint generation; `stop` is
/// asked between rounds. `None` when some goal cannot be reached.
pub fn shortest_connected_path(
    start: P2,
    layers: &[Layer<'_>],
    obstacles: &mut [Obstacles<'_>],
    max_rounds: usize,
    stop: &dyn Fn() -> bool,
) -> Option<ConnectedPath> {
    let n = layers.len();
    if n == 0 || layers.iter().any(|l| l.obstacles >= obstacles.len()) {
        return None;
    }
    let mut active: Vec<ActiveSet> = vec![ActiveSet::default(); n];
    let mut legs: Vec<LegSolution> = Vec::with_capacity(n);
    let mut first_dirty = 0usize;
    let mut rounds = 0;
    loop {
        rounds += 1;
        legs.truncate(first_dirty);
        for i in first_dirty..n {
            let prev: Vec<Member> = if i == 0 {
                vec![Member {
                    p: start,
                    d: 0.0,
                    origin: Origin::Start,
                }]
            } else {
                legs[i - 1].members.clone()
            };
            if prev.is_empty() {
                return None;
            }
            let sol = solve_leg(
                &prev,
                &layers[i],
                &active[i],
                &obstacles[layers[i].obstacles],
            );
            legs.push(sol);
        }
        let (mut path, pieces) = reconstruct(&legs, start)?;
        path.rounds = rounds;
        // Which legs cross obstacles not yet taken?
        let mut dirty = None;
        for (i, piece) in pieces.iter().enumerate() {
            let obs = &mut obstacles[layers[i].obstacles];
            let mut added = false;
            for w in piece.windows(2) {
                if let Some(new) = obs.new_components_on(w[0], w[1], &active[i].comps) {
                    for c in new {
                        active[i].comps.push(c);
                        added = true;
                    }
                }
            }
            if added {
                active[i].refresh(obs);
                dirty.get_or_insert(i);
            }
        }
        match dirty {
            None => {
                path.complete = true;
                return Some(path);
            }
            Some(i) => {
                if rounds >= max_rounds || stop() {
                    return Some(path);
                }
                first_dirty = i;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fastest::raster::{DenseCells, Grid};

    fn circle(c: P2, r: f64, n: usize) -> Vec<P2> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect()
    }

    #[test]
    fn a_wall_between_start_and_goal_is_walked_around_at_its_corner() {
        // Wall x ∈ [4, 5], y ∈ [0, 8] on a 1 m grid; start (0, 6); goal point (9, 6).
        let grid = Grid::covering(0.0, 10.0, 0.0, 10.0, 1.0);
        let mut cells = vec![false; 100];
        for j in 0..8 {
            cells[j * 10 + 4] = true;
        }
        let mut obs = vec![Obstacles::new(Box::new(DenseCells { grid, cells }))];
        let layers = [Layer {
            samples: vec![[9.0, 6.0]],
            inside: Box::new(|_| false),
            obstacles: 0,
        }];
        let p = shortest_connected_path([0.0, 6.0], &layers, &mut obs, 10, &|| false).unwrap();
        let expected = dist([0.0, 6.0], [4.0, 8.0]) + 1.0 + dist([5.0, 8.0], [9.0, 6.0]);
        assert!(
            (p.length_m - expected).abs() < 1e-9,
            "{} vs {expected}",
            p.length_m
        );
        assert!(p.complete);
        assert_eq!(
            p.points,
            vec![[0.0, 6.0], [4.0, 8.0], [5.0, 8.0], [9.0, 6.0]]
        );
    }

    #[test]
    fn touching_points_are_chosen_jointly() {
        // Start (0, 0), goal A a disk at (10, 0) radius 2, goal B the point (0, 0.5): the joint
        // optimum touches A at (8, 0) and comes back: 8 + √(64 + 0.25) ≈ 16.016, where a
        // per-leg choice would give the same here; with B at (20, 0) it passes straight through.
        let grid = Grid::covering(-5.0, 30.0, -5.0, 5.0, 1.0);
        let cells = vec![false; grid.ni * grid.nj];
        let mut obs = vec![Obstacles::new(Box::new(DenseCells { grid, cells }))];
        // Goal A, then the point goal `b`.
        let a_then = |b: P2| {
            [
                Layer {
                    samples: circle([10.0, 0.0], 2.0, 3600),
                    inside: Box::new(|p: P2| dist(p, [10.0, 0.0]) <= 2.0),
                    obstacles: 0,
                },
                Layer {
                    samples: vec![b],
                    inside: Box::new(|_| false),
                    obstacles: 0,
                },
            ]
        };
        let layers = a_then([20.0, 0.0]);
        let p = shortest_connected_path([0.0, 0.0], &layers, &mut obs, 10, &|| false).unwrap();
        assert!((p.length_m - 20.0).abs() < 1e-9, "{}", p.length_m);
        let layers = a_then([0.0, 0.5]);
        let p = shortest_connected_path([0.0, 0.0], &layers, &mut obs, 10, &|| false).unwrap();
        // Touching at (8, 0) gives 8 + √64.25; the optimum lies a little above it.
        let at_axis = 8.0 + (64.0f64 + 0.25).sqrt();
        assert!(
            p.length_m <= at_axis + 1e-9 && p.length_m > at_axis - 0.01,
            "{}",
            p.length_m
        );
    }
}
