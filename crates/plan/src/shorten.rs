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
use crate::termination::Termination;
use crate::tour::{replay_tour, ReplayWorld, Segment};
use crate::trees::{
    position, reachable, ChainProblem, ChainedTrees, GoalRegion, Tree, TreeSettings, Vertex,
    NO_PARENT,
};
use solar_uav_model::kinematics::Control;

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

/// Algorithm 3's tunables: its Reachable tolerances, looser than the trees'
/// because every candidate is proven by replaying the whole re-timed suffix,
/// not assumed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortenSettings {
    /// Reachable: position tolerance [m]; > 0 (`solar_uav_scenario::defaults`).
    pub position_tolerance_m: f64,
    /// Reachable: heading tolerance [rad]; > 0 (`solar_uav_scenario::defaults`).
    pub heading_tolerance_rad: f64,
}

/// Algorithm 3 on the tour of `trees` (all legs must have a goal vertex),
/// the legs of `chain` (its `goals[i]` the goal of leg i) from `initial`.
/// Once `term` is reached the backward pass tries no more replacements: the
/// part of the tour it has not reached yet stays the trees' path (with
/// [`Termination::never`] every vertex is tried, as the paper has it).
pub fn shorten_tour(
    chain: &ChainProblem,
    shortening: &ShortenSettings,
    trees: &ChainedTrees,
    initial: &EdgeStart,
    term: &Termination,
) -> Option<Shortened> {
    let ChainProblem {
        model,
        env,
        goals,
        settings,
    } = *chain;
    let delta = settings.delta_s;
    let floor = settings.energy_floor_wh;
    let n_legs = trees.legs.len();
    if trees.failed_leg.is_some() || n_legs != goals.len() {
        return None;
    }
    let world = ReplayWorld {
        model,
        env,
        goals,
        energy_floor_wh: floor,
    };
    // The original tour, as segments, and its completion.
    let original = crate::tour::tour_segments_from_trees(trees, delta);
    let base = replay_tour(&world, 0, initial, &original, &mut |_, _| {});
    let completion_before = base.completion_s?;
    let mut pass = BackwardPass {
        model,
        env,
        goals,
        trees,
        reach: shortening_reach(settings, shortening),
        delta_s: delta,
        floor_wh: floor,
        suffix: Vec::new(),
        best_completion_s: completion_before,
        replacements: 0,
        replays: 0,
        term: *term,
    };
    // A vertex of tree i taken as the predecessor of tree i+1's first edge: the backward
    // pass goes on in tree i from it instead of from tree i's goal vertex.
    let mut carried: Option<u32> = None;
    for i in (0..n_legs).rev() {
        let mut goal_vertex = trees.legs[i].goal_vertex?;
        if let Some(c) = carried.take() {
            goal_vertex = c;
        }
        if i + 1 == n_legs {
            goal_vertex = pass.end_at_earliest_goal_entry(&trees.legs[i].tree, goal_vertex);
        }
        carried = pass.shorten_sub_tour(i, goal_vertex);
    }
    // The shortened tour from the very start, replayed: the proof.
    let r = replay_tour(&world, 0, initial, &pass.suffix, &mut |_, _| {});
    let completion_after = r.completion_s?;
    if r.violation.is_some() || completion_after > completion_before + 1e-9 {
        // Cannot happen if every accepted step was valid; refuse to report otherwise.
        return Some(Shortened {
            segments: base.flown,
            completion_before_s: completion_before,
            completion_after_s: completion_before,
            replacements: 0,
            replays: pass.replays,
        });
    }
    Some(Shortened {
        segments: r.flown,
        completion_before_s: completion_before,
        completion_after_s: completion_after,
        replacements: pass.replacements,
        replays: pass.replays,
    })
}

/// The trees' settings with Algorithm 3's connection tolerances.
fn shortening_reach(settings: &TreeSettings, shortening: &ShortenSettings) -> TreeSettings {
    let mut reach = settings.clone();
    reach.connect_position_tolerance_m = shortening.position_tolerance_m;
    reach.connect_heading_tolerance_rad = shortening.heading_tolerance_rad;
    reach
}

/// A candidate predecessor of τ: (time, vertex, leg of its tree).
type Candidate = (f64, u32, usize);

/// The predecessor replacement accepted for τ.
struct Replacement {
    /// The new predecessor and the leg of its tree.
    vertex: u32,
    leg: usize,
    /// The control of its edge to τ.
    control: Control,
    /// The tour's completion through it [s].
    completion_s: f64,
}

/// The state of the backward pass over the sub-tours, last to first.
struct BackwardPass<'a> {
    model: &'a FlightModel,
    env: &'a dyn Environment,
    goals: &'a [&'a dyn GoalRegion],
    trees: &'a ChainedTrees,
    /// The trees' settings with Algorithm 3's looser connection tolerances.
    reach: TreeSettings,
    delta_s: f64,
    floor_wh: f64,
    /// σ_fixed as segments from the current τ on (full δ edges; the replay cuts the last).
    suffix: Vec<Segment>,
    /// Completion of the current tour [s].
    best_completion_s: f64,
    replacements: usize,
    replays: usize,
    /// When to stop trying replacements.
    term: Termination,
}

impl<'a> BackwardPass<'a> {
    /// The vertex the last sub-tour ends at: the earliest entry of the last tree
    /// (every tree path is valid, energy above the floor) when it is earlier than
    /// the tour's completion, which spends the energy the richest entry kept, for
    /// time; else `goal_vertex`.
    fn end_at_earliest_goal_entry(&mut self, tree: &Tree, goal_vertex: u32) -> u32 {
        let earliest = tree
            .vertices
            .iter()
            .enumerate()
            .filter_map(|(k, v)| v.goal_entry_s.map(|t| (t, k as u32)))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        match earliest {
            Some((t, v)) if t < self.best_completion_s - 1e-9 => {
                self.best_completion_s = t;
                self.replacements += 1;
                v
            }
            _ => goal_vertex,
        }
    }

    /// Walks σ_i back from `goal_vertex` to tree i's root, moving each τ into
    /// the suffix with the first valid earlier predecessor, or its own parent.
    /// Returns the vertex of tree i−1 to go on from when one was taken as the
    /// predecessor of σ_i's first edge.
    fn shorten_sub_tour(&mut self, i: usize, goal_vertex: u32) -> Option<u32> {
        let tree = &self.trees.legs[i].tree;
        // τ: current last vertex of σ_i (a vertex of tree i with its tree state).
        let mut tau = goal_vertex;
        loop {
            let tv = tree.vertices[tau as usize];
            if tv.parent == NO_PARENT {
                return None;
            }
            let replacement = if self.term.reached() {
                None
            } else {
                let candidates = self.candidates(i, &tv);
                self.first_valid_replacement(i, &tv, candidates)
            };
            match replacement {
                Some(r) => {
                    self.push_front(r.control);
                    self.best_completion_s = r.completion_s;
                    self.replacements += 1;
                    if r.leg < i {
                        // The pass goes on in tree i−1 from it.
                        return Some(r.vertex);
                    }
                    tau = r.vertex;
                }
                None => {
                    self.push_front(tv.control);
                    tau = tv.parent;
                }
            }
        }
    }

    /// σ_fixed gains a full δ edge with `control` at its front.
    fn push_front(&mut self, control: Control) {
        self.suffix.insert(
            0,
            Segment {
                control,
                duration_s: self.delta_s,
            },
        );
    }

    /// Candidate predecessors of τ (vertex `tv` of tree i), in the order they
    /// are tried: time, then leg, then vertex.
    fn candidates(&self, i: usize, tv: &Vertex) -> Vec<Candidate> {
        let tree = &self.trees.legs[i].tree;
        let radius_m = self.model.physics.airframe.speed_m_s * self.delta_s;
        let parent_t = tree.vertices[tv.parent as usize].t_s;
        // Vertices earlier than τ's parent, within one edge's reach of τ.
        let mut cands: Vec<Candidate> = tree
            .near(position(&tv.state), radius_m)
            .into_iter()
            .filter(|&c| tree.vertices[c as usize].t_s < parent_t - 1e-9)
            .map(|c| (tree.vertices[c as usize].t_s, c, i))
            .collect();
        // The first edge of σ_i (its parent is the root, the hand-over vertex of tree
        // i−1): vertices of tree i−1 that are earlier and whose path already entered
        // N_{i−1} may precede it too, cutting across the hand-over.
        if tv.parent == 0 && i > 0 {
            let prev = &self.trees.legs[i - 1].tree;
            let entered = vertices_past_first_goal_entry(prev);
            cands.extend(
                prev.near(position(&tv.state), radius_m)
                    .into_iter()
                    .filter(|&c| {
                        entered[c as usize] && prev.vertices[c as usize].t_s < parent_t - 1e-9
                    })
                    .map(|c| (prev.vertices[c as usize].t_s, c, i - 1)),
            );
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)).then(a.1.cmp(&b.1)));
        cands
    }

    /// The first candidate that reaches τ (vertex `tv` of tree i) in one edge
    /// and whose replay of that edge and the suffix stays valid and completes
    /// earlier than the current tour.
    fn first_valid_replacement(
        &mut self,
        i: usize,
        tv: &Vertex,
        candidates: Vec<Candidate>,
    ) -> Option<Replacement> {
        let tree = &self.trees.legs[i].tree;
        for (_, c, leg) in candidates {
            if self.term.reached() {
                return None;
            }
            let cv = self.trees.legs[leg].tree.vertices[c as usize];
            let Some((control, _)) =
                reachable(self.model, &self.reach, &cv.state, cv.t_s, &tv.state)
            else {
                continue;
            };
            let mut segs = Vec::with_capacity(self.suffix.len() + 1);
            segs.push(Segment {
                control,
                duration_s: self.delta_s,
            });
            segs.extend_from_slice(&self.suffix);
            // A vertex of tree i−1 has visited N_{i−1}: the suffix starts with N_i.
            let first_goal = if leg == i && path_entered_goal(tree, c) {
                i + 1
            } else {
                i
            };
            let start = EdgeStart {
                state: cv.state,
                energy_wh: cv.energy_wh,
                t_s: cv.t_s,
            };
            self.replays += 1;
            let r = replay_tour(
                &ReplayWorld {
                    model: self.model,
                    env: self.env,
                    goals: self.goals,
                    energy_floor_wh: self.floor_wh,
                },
                first_goal,
                &start,
                &segs,
                &mut |_, _| {},
            );
            if r.violation.is_none() {
                if let Some(done) = r.completion_s {
                    if done < self.best_completion_s - 1e-9 {
                        return Some(Replacement {
                            vertex: c,
                            leg,
                            control,
                            completion_s: done,
                        });
                    }
                }
            }
        }
        None
    }
}

/// Whether the path of `tree` up to `v` already entered the tree's goal
/// (then a suffix from `v` starts at the next goal).
fn path_entered_goal(tree: &Tree, v: u32) -> bool {
    tree.path_to(v)
        .iter()
        .any(|&u| tree.vertices[u as usize].goal_entry_s.is_some())
}

/// Per vertex of `tree`: whether it lies in the subtree of a first goal
/// entry, i.e. its path has visited the tree's goal.
fn vertices_past_first_goal_entry(tree: &Tree) -> Vec<bool> {
    let first = crate::trees::first_goal_entries(tree);
    let mut entered = vec![false; tree.vertices.len()];
    for (v, &f) in first.iter().enumerate() {
        if f {
            let mut stack = vec![v as u32];
            while let Some(u) = stack.pop() {
                entered[u as usize] = true;
                stack.extend_from_slice(&tree.children[u as usize]);
            }
        }
    }
    entered
}
