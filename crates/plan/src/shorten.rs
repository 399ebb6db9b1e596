//! Algorithm 3 of the paper: shortening a feasible tour backward, spending
//! spare energy for time.
//!
//! The tour is the chain of sub-tours σ₁ … σ_{n+1}, σ_i a path of tree i
//! from its root to its goal vertex. The last sub-tour first ends at the
//! earliest entry of the last tree into the depot's neighbourhood (every
//! tree path is valid; this spends the energy the richest entry kept). Then,
//! from the last sub-tour back to the
//! first, the last vertex τ of the remaining σ_i joins the fixed suffix
//! σ_fixed, and every vertex τ_near of tree i that is earlier than τ's
//! predecessor and can reach τ in one edge (Reachable, within Algorithm 3's
//! tolerances, looser than the trees' since each candidate is proven by
//! replay) is a candidate predecessor. For each, in order of time, the
//! suffix is replayed from τ_near with its own controls — re-timed, so the
//! harvest, the shadow and the E_max clamp are those of the new instants
//! (Update(σ_fixed)) — and the first candidate whose replay stays valid
//! (clearance, `E > floor`, every remaining goal entered in order) and
//! completes earlier than the current tour is taken; σ_i becomes the path to
//! it. Otherwise σ_i just loses its last vertex. For the first edge of σ_i
//! (whose predecessor is the hand-over vertex, tree i's root) the vertices
//! of tree i−1 that are earlier and have visited N_{i−1} are candidates too;
//! taking one moves the pass into tree i−1 from there. The tour that comes
//! out is again a control sequence, replayed exactly.

use crate::flight::{EdgeStart, Environment, FlightModel};
use crate::tour::{replay_tour, Segment};
use crate::trees::{position, reachable, ChainedTrees, GoalRegion, TreeSettings, NO_PARENT};

/// Outcome of Algorithm 3.
#[derive(Debug, Clone, PartialEq)]
pub struct Shortened {
    /// The tour's segments, the last one cut at the completion.
    pub segments: Vec<Segment>,
    /// Completion time before [s].
    pub completion_before_s: f64,
    /// Completion time after [s].
    pub completion_after_s: f64,
    /// Predecessor replacements made.
    pub replacements: usize,
    /// Suffix replays tried.
    pub replays: usize,
}

/// Algorithm 3 on the tour of `trees` (all legs must have a goal vertex).
/// `goals[i]` is the goal of leg i; `initial` the tour's start.
pub fn shorten_tour(
    model: &FlightModel,
    env: &dyn Environment,
    goals: &[&dyn GoalRegion],
    settings: &TreeSettings,
    trees: &ChainedTrees,
    initial: &EdgeStart,
) -> Option<Shortened> {
    let delta = settings.delta_s;
    let mut reach = settings.clone();
    reach.connect_position_tolerance_m = settings.shorten_position_tolerance_m;
    reach.connect_heading_tolerance_rad = settings.shorten_heading_tolerance_rad;
    let floor = settings.energy_floor_wh;
    let n_legs = trees.legs.len();
    if trees.failed_leg.is_some() || n_legs != goals.len() {
        return None;
    }
    // The original tour, as segments, and its completion.
    let original = crate::tour::tour_segments_from_trees(trees, delta);
    let base = replay_tour(model, env, goals, 0, initial, &original, floor);
    let completion_before = base.completion_s?;
    let mut best_completion = completion_before;
    // σ_fixed as segments from the current τ on (full δ edges; the replay cuts the last).
    let mut suffix: Vec<Segment> = Vec::new();
    let (mut replacements, mut replays) = (0usize, 0usize);
    // A vertex of tree i taken as the predecessor of tree i+1's first edge: the backward
    // pass goes on in tree i from it instead of from tree i's goal vertex.
    let mut carried: Option<u32> = None;
    for i in (0..n_legs).rev() {
        let tree = &trees.legs[i].tree;
        let mut goal_vertex = trees.legs[i].goal_vertex?;
        if let Some(c) = carried.take() {
            goal_vertex = c;
        }
        if i + 1 == n_legs {
            // The last sub-tour ends at its goal entry: the earliest entry of the last tree
            // (every tree path is valid, energy above the floor) spends the energy the
            // richest entry kept, for time.
            if let Some((t, v)) = tree
                .vertices
                .iter()
                .enumerate()
                .filter_map(|(k, v)| v.goal_entry_s.map(|t| (t, k as u32)))
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            {
                if t < best_completion - 1e-9 {
                    goal_vertex = v;
                    best_completion = t;
                    replacements += 1;
                }
            }
        }
        // τ: current last vertex of σ_i (a vertex of tree i with its tree state).
        let mut tau = goal_vertex;
        loop {
            let tv = tree.vertices[tau as usize];
            if tv.parent == NO_PARENT {
                break;
            }
            // Whether σ_i up to a vertex already entered N_i (then the suffix starts at goal i+1).
            let entered_before = |v: u32| -> bool {
                tree.path_to(v)
                    .iter()
                    .any(|&u| tree.vertices[u as usize].goal_entry_s.is_some())
            };
            let parent_t = tree.vertices[tv.parent as usize].t_s;
            // Candidates: vertices earlier than τ's parent, within one edge's reach of τ.
            // (time, vertex, leg of its tree).
            let mut cands: Vec<(f64, u32, usize)> = tree
                .near(position(&tv.state), model.airframe.speed_m_s * delta)
                .into_iter()
                .filter(|&c| tree.vertices[c as usize].t_s < parent_t - 1e-9)
                .map(|c| (tree.vertices[c as usize].t_s, c, i))
                .collect();
            // The first edge of σ_i (its parent is the root, the hand-over vertex of tree
            // i−1): vertices of tree i−1 that are earlier and whose path already entered
            // N_{i−1} may precede it too, cutting across the hand-over.
            if tv.parent == 0 && i > 0 {
                let prev = &trees.legs[i - 1].tree;
                let first = crate::trees::first_goal_entries(prev);
                let mut entered = vec![false; prev.vertices.len()];
                for (v, &f) in first.iter().enumerate() {
                    if f {
                        // Mark the subtree of a first entry: every vertex there has visited.
                        let mut stack = vec![v as u32];
                        while let Some(u) = stack.pop() {
                            entered[u as usize] = true;
                            stack.extend_from_slice(&prev.children[u as usize]);
                        }
                    }
                }
                cands.extend(
                    prev.near(position(&tv.state), model.airframe.speed_m_s * delta)
                        .into_iter()
                        .filter(|&c| {
                            entered[c as usize] && prev.vertices[c as usize].t_s < parent_t - 1e-9
                        })
                        .map(|c| (prev.vertices[c as usize].t_s, c, i - 1)),
                );
            }
            cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)).then(a.1.cmp(&b.1)));
            let mut taken = None;
            for (_, c, leg) in cands {
                let cv = trees.legs[leg].tree.vertices[c as usize];
                let Some((control, _)) = reachable(model, &reach, &cv.state, &tv.state) else {
                    continue;
                };
                let mut segs = Vec::with_capacity(suffix.len() + 1);
                segs.push(Segment {
                    control,
                    duration_s: delta,
                });
                segs.extend_from_slice(&suffix);
                // A vertex of tree i−1 has visited N_{i−1}: the suffix starts with N_i.
                let first_goal = if leg == i && entered_before(c) {
                    i + 1
                } else {
                    i
                };
                let start = EdgeStart {
                    state: cv.state,
                    energy_wh: cv.energy_wh,
                    t_s: cv.t_s,
                };
                replays += 1;
                let r = replay_tour(model, env, goals, first_goal, &start, &segs, floor);
                if r.violation.is_none() {
                    if let Some(done) = r.completion_s {
                        if done < best_completion - 1e-9 {
                            taken = Some((c, control, done, leg));
                            break;
                        }
                    }
                }
            }
            match taken {
                Some((c, control, done, leg)) => {
                    suffix.insert(
                        0,
                        Segment {
                            control,
                            duration_s: delta,
                        },
                    );
                    best_completion = done;
                    replacements += 1;
                    if leg < i {
                        // The pass goes on in tree i−1 from c.
                        carried = Some(c);
                        break;
                    }
                    tau = c;
                }
                None => {
                    suffix.insert(
                        0,
                        Segment {
                            control: tv.control,
                            duration_s: delta,
                        },
                    );
                    tau = tv.parent;
                }
            }
        }
    }
    // The shortened tour from the very start, replayed: the proof.
    let r = replay_tour(model, env, goals, 0, initial, &suffix, floor);
    let completion_after = r.completion_s?;
    if r.violation.is_some() || completion_after > completion_before + 1e-9 {
        // Cannot happen if every accepted step was valid; refuse to report otherwise.
        return Some(Shortened {
            segments: base.flown,
            completion_before_s: completion_before,
            completion_after_s: completion_before,
            replacements: 0,
            replays,
        });
    }
    Some(Shortened {
        segments: r.flown,
        completion_before_s: completion_before,
        completion_after_s: completion_after,
        replacements,
        replays,
    })
}
