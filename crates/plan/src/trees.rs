//! Algorithms 1 and 2 of the paper: one random tree per leg
//! `s_{i−1} → N_i`, chained (the root of tree i is the vertex where tree
//! i−1 entered `N_{i−1}`), without (Algorithm 1, [`Algorithm::Rrt`]) or with
//! (Algorithm 2, [`Algorithm::EnergyRrtStar`]) choose-parent and rewire
//! that maximise residual energy. `docs/PLANNER.md` explains every choice.
//!
//! Each vertex is annotated `{state, control, energy, time}` and is the exact
//! replay of its parent's state under its control for δ (the canonical
//! dynamics of [`crate::flight`]). Rewiring replaces a vertex's state by the
//! one actually reached from its new parent and re-propagates its whole
//! subtree, re-checking every edge; a rewire that would break any descendant
//! is not made.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use solar_uav_model::kinematics::{
    heading_rate_rad_s, propagate_exact, ArcOfControl, Control, State,
};

use crate::flight::{fly_tree_edge, Edge, EdgeStart, Environment, FlightModel, SunAlongEdges};
use crate::grid_index::GridIndex;
use crate::termination::Termination;

pub use crate::algorithm::Algorithm;

/// The box samples are drawn from [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleBox {
    /// West edge [m].
    pub x_min_m: f64,
    /// East edge [m].
    pub x_max_m: f64,
    /// South edge [m].
    pub y_min_m: f64,
    /// North edge [m].
    pub y_max_m: f64,
    /// Lowest sample altitude [m].
    pub z_min_m: f64,
    /// Highest sample altitude [m].
    pub z_max_m: f64,
}

/// A goal set N_i, with a way to sample it (for the goal bias).
pub trait GoalRegion: Sync {
    /// True when the position [m] lies in the goal.
    fn contains(&self, x_m: f64, y_m: f64, z_m: f64) -> bool;
    /// Distance [m] from the position to the goal (0 inside).
    fn distance_m(&self, x_m: f64, y_m: f64, z_m: f64) -> f64;
    /// A point of the goal from three uniform numbers in [0, 1).
    fn sample(&self, u: [f64; 3]) -> [f64; 3];
    /// The goal's horizontal bounding box `[x_min, x_max, y_min, y_max]` [m],
    /// if known (used by [`TreeSettings::leg_sample_margin_m`]).
    fn bounding_box_xy_m(&self) -> Option<[f64; 4]> {
        None
    }
}

/// Tunables of the trees. Each field states its range; their defaults are
/// declared once, in `solar_uav_scenario::defaults` (the scenario file's),
/// from which `solar_uav_setup::prepare` fills them.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeSettings {
    /// δ, edge duration [s]; (0, 3600].
    pub delta_s: f64,
    /// K, samples per tree; ≥ 1.
    pub k: u64,
    /// Seed of the sample streams.
    pub seed: u64,
    /// Probability of sampling the goal; [0, 1).
    pub goal_bias: f64,
    /// Energy every sub-step boundary must stay above [Wh] (reserve + margin).
    pub energy_floor_wh: f64,
    /// Where samples are drawn.
    pub sample_box: SampleBox,
    /// When set, each leg draws its uniform samples only from the part of
    /// `sample_box` within this margin [m] of the horizontal box spanning the
    /// leg's root and its goal's bounding box ([`leg_sample_box`]); `None`
    /// (as the paper) samples all of `sample_box`. > 0. For
    /// tours whose legs are short against the terrain (many sites over a
    /// large area), where most uniform samples would pull the tree away.
    pub leg_sample_margin_m: Option<f64>,
    /// No vertex later than this [s after the start].
    pub horizon_s: f64,
    /// SuitableInput: controls whose end point is within this of the best one's
    /// distance to the sample are compared by energy [m]; ≥ 0.
    pub suitable_tolerance_m: f64,
    /// SuitableInput: at most this many such controls are flown; ≥ 1.
    pub suitable_candidates: usize,
    /// Reachable: a state reached from another vertex counts as reaching a
    /// target state within this position tolerance [m].
    pub connect_position_tolerance_m: f64,
    /// Reachable: heading tolerance [rad].
    pub connect_heading_tolerance_rad: f64,
    /// Reachable: flight-path-angle tolerance [rad].
    pub connect_theta_tolerance_rad: f64,
    /// Near radius `r = min(r_max, γ (ln n / n)^{1/3})`: γ [m]; > 0.
    pub near_gamma_m: f64,
    /// Near radius cap r_max [m]; > 0.
    pub near_radius_max_m: f64,
    /// Largest subtree a rewire may re-propagate; ≥ 1.
    pub rewire_subtree_limit: usize,
    /// Least energy gain for a choose-parent or rewire to count [Wh]; ≥ 0.
    pub min_improvement_wh: f64,
}

/// A vertex `{x, u, e, t}` of a tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// State x.
    pub state: State,
    /// Control u of the edge from the parent (zero at the root).
    pub control: Control,
    /// Residual energy e [Wh].
    pub energy_wh: f64,
    /// Time t [s after the start].
    pub t_s: f64,
    /// Parent index (`u32::MAX` at the root).
    pub parent: u32,
    /// First time the edge into this vertex is inside the goal [s], if it is.
    pub goal_entry_s: Option<f64>,
    /// Energy at that time [Wh].
    pub goal_entry_energy_wh: f64,
}

/// Index of no vertex.
pub const NO_PARENT: u32 = u32::MAX;

/// One random tree.
#[derive(Debug, Clone)]
pub struct Tree {
    /// Vertices; index 0 is the root.
    pub vertices: Vec<Vertex>,
    /// Children of each vertex.
    pub children: Vec<Vec<u32>>,
    /// Vertices from which no control of U is valid (skipped by Nearest).
    pub dead: Vec<bool>,
    /// Vertices whose path from the root has entered the goal (their own edge
    /// included): the sub-tour is complete there, so they are not extended.
    pub past_goal: Vec<bool>,
    /// Whether vertices past the goal are left unextended (the last leg, where
    /// the tour ends at its goal entry; before it, growing inside N_i lets the
    /// tree hand over from a better state, loitering there to charge).
    pub stops_at_goal: bool,
    index: GridIndex,
}

impl Tree {
    fn new(root: Vertex, b: &SampleBox) -> Tree {
        let mut index = GridIndex::new(b.x_min_m, b.x_max_m, b.y_min_m, b.y_max_m, 1000.0);
        index.insert(0, position(&root.state));
        Tree {
            past_goal: vec![root.goal_entry_s.is_some()],
            stops_at_goal: false,
            vertices: vec![root],
            children: vec![Vec::new()],
            dead: vec![false],
            index,
        }
    }

    fn push(&mut self, v: Vertex) -> u32 {
        let id = self.vertices.len() as u32;
        self.index.insert(id, position(&v.state));
        if v.parent != NO_PARENT {
            self.children[v.parent as usize].push(id);
        }
        let past = v.goal_entry_s.is_some()
            || (v.parent != NO_PARENT && self.past_goal[v.parent as usize]);
        self.vertices.push(v);
        self.children.push(Vec::new());
        self.dead.push(false);
        self.past_goal.push(past);
        id
    }

    /// Nearest(τ, V): the vertex nearest to `q` [m] by Euclidean distance that
    /// can still be extended before `horizon_s` ([`Tree::extendable`]).
    pub fn nearest(&self, q: [f64; 3], horizon_s: f64, delta_s: f64) -> Option<u32> {
        self.index
            .nearest(q, |id| self.extendable(id, horizon_s, delta_s))
    }

    /// True when vertex `id` may get a new child edge of `delta_s` [s]: not a
    /// dead end, not past the goal on the last leg ([`Tree::stops_at_goal`]),
    /// and the edge ends by `horizon_s` [s].
    pub fn extendable(&self, id: u32, horizon_s: f64, delta_s: f64) -> bool {
        let i = id as usize;
        let finished = self.stops_at_goal && self.past_goal[i];
        !self.dead[i] && !finished && self.vertices[i].t_s + delta_s <= horizon_s + 1e-9
    }

    /// Near(τ, V, r): vertices within `radius_m` [m] of `q`, in index order.
    pub fn near(&self, q: [f64; 3], radius_m: f64) -> Vec<u32> {
        self.index.within(q, radius_m)
    }

    /// Vertices on the path from the root to `v`, root first.
    pub fn path_to(&self, v: u32) -> Vec<u32> {
        let mut path = vec![v];
        let mut at = v;
        while self.vertices[at as usize].parent != NO_PARENT {
            at = self.vertices[at as usize].parent;
            path.push(at);
        }
        path.reverse();
        path
    }

    fn is_ancestor(&self, a: u32, mut v: u32) -> bool {
        loop {
            if v == a {
                return true;
            }
            let p = self.vertices[v as usize].parent;
            if p == NO_PARENT {
                return false;
            }
            v = p;
        }
    }
}

/// Position of a state [m].
pub fn position(s: &State) -> [f64; 3] {
    [s.x_m, s.y_m, s.z_m]
}

/// Heading difference wrapped to [0, π] [rad].
pub fn heading_difference_rad(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// Near radius r(n) = min(r_max, γ (ln n / n)^{1/3}) [m] for a tree of n vertices.
pub fn near_radius_m(settings: &TreeSettings, n: usize) -> f64 {
    let n = n.max(2) as f64;
    (settings.near_gamma_m * (n.ln() / n).cbrt()).min(settings.near_radius_max_m)
}

/// The sample stream of tree `leg` for `seed`: its own ChaCha8 stream, so
/// Algorithms 1 and 2, and every K, see the same samples.
pub fn sample_stream(seed: u64, leg: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(leg as u64 + 1);
    rng
}

/// The box a leg's uniform samples come from: `b` itself without a margin
/// (or a goal without a bounding box), else the horizontal box spanning the
/// root's position and the goal's bounding box, grown by `margin_m` on every
/// side and clipped to `b` (altitudes as `b`). Never empty: a box that the
/// clip would empty (root and goal outside `b`) falls back to `b`.
pub fn leg_sample_box(
    b: &SampleBox,
    root_xy_m: [f64; 2],
    goal: &dyn GoalRegion,
    margin_m: Option<f64>,
) -> SampleBox {
    let (Some(m), Some([gx0, gx1, gy0, gy1])) = (margin_m, goal.bounding_box_xy_m()) else {
        return *b;
    };
    let leg = SampleBox {
        x_min_m: (root_xy_m[0].min(gx0) - m).max(b.x_min_m),
        x_max_m: (root_xy_m[0].max(gx1) + m).min(b.x_max_m),
        y_min_m: (root_xy_m[1].min(gy0) - m).max(b.y_min_m),
        y_max_m: (root_xy_m[1].max(gy1) + m).min(b.y_max_m),
        ..*b
    };
    if leg.x_min_m < leg.x_max_m && leg.y_min_m < leg.y_max_m {
        leg
    } else {
        *b
    }
}

/// Draws τ_rand: always four numbers from the stream (a coin and three
/// coordinates), so that the stream stays aligned whatever is sampled.
pub fn draw_sample(
    rng: &mut ChaCha8Rng,
    b: &SampleBox,
    goal: &dyn GoalRegion,
    goal_bias: f64,
) -> [f64; 3] {
    let coin: f64 = rng.random();
    let u: [f64; 3] = [rng.random(), rng.random(), rng.random()];
    if coin < goal_bias {
        goal.sample(u)
    } else {
        [
            b.x_min_m + u[0] * (b.x_max_m - b.x_min_m),
            b.y_min_m + u[1] * (b.y_max_m - b.y_min_m),
            b.z_min_m + u[2] * (b.z_max_m - b.z_min_m),
        ]
    }
}

/// SuitableInput(τ₁, τ₂), first half: the controls of U (within the θ bound)
/// with the distance [m] from their end point after δ to `target`, closest
/// first (ties by control index). [`suitable_input`] flies them.
pub fn controls_by_distance(
    model: &FlightModel,
    settings: &TreeSettings,
    from: &State,
    target: [f64; 3],
) -> Vec<(f64, Control)> {
    controls_by_distance_with_ends(model, settings, from, target)
        .into_iter()
        .map(|(d, c, _)| (d, c))
        .collect()
}

/// [`controls_by_distance`] with each control's closed-form end state after δ.
pub fn controls_by_distance_with_ends(
    model: &FlightModel,
    settings: &TreeSettings,
    from: &State,
    target: [f64; 3],
) -> Vec<(f64, Control, State)> {
    let arcs = arcs_of_controls(model, settings.delta_s);
    controls_by_distance_in_drift(model, settings, &arcs, from, [0.0; 3], target)
}

/// The arcs of the control set U over δ [s] ([`ArcOfControl`]), in the
/// order of `model.controls`: what a tree's closed-form ends are made of.
pub fn arcs_of_controls(model: &FlightModel, delta_s: f64) -> Vec<ArcOfControl> {
    let v = model.physics.airframe.speed_m_s;
    model
        .controls
        .iter()
        .map(|c| ArcOfControl::new(c, v, delta_s))
        .collect()
}

/// [`controls_by_distance_with_ends`] with every end moved by the wind's
/// drift over δ, `drift_m` [m] ([`FlightModel::drift_estimate_m`]); `arcs`
/// are [`arcs_of_controls`] for `settings.delta_s`.
fn controls_by_distance_in_drift(
    model: &FlightModel,
    settings: &TreeSettings,
    arcs: &[ArcOfControl],
    from: &State,
    drift_m: [f64; 3],
    target: [f64; 3],
) -> Vec<(f64, Control, State)> {
    debug_assert_eq!(arcs.len(), model.controls.len());
    debug_assert!(arcs.iter().all(|a| a.duration_s() == settings.delta_s));
    let mut scored: Vec<(f64, usize, State)> = model
        .controls
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            (from.theta_rad + c.mu_rad_s * settings.delta_s).abs()
                <= model.physics.theta_max_rad + 1e-12
        })
        .map(|(i, _)| {
            let mut e = arcs[i].end_from(from);
            e.x_m += drift_m[0];
            e.y_m += drift_m[1];
            e.z_m += drift_m[2];
            let d2 = (e.x_m - target[0]).powi(2)
                + (e.y_m - target[1]).powi(2)
                + (e.z_m - target[2]).powi(2);
            (d2.sqrt(), i, e)
        })
        .collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    scored
        .into_iter()
        .map(|(d, i, e)| (d, model.controls[i], e))
        .collect()
}

/// True when an edge ending (in closed form, eq. (1)) at `end` is certainly
/// invalid, so that flying it can be skipped: its end lies above the ceiling
/// or cannot avoid it, or is not clear of the terrain even 1 µm higher. The
/// sub-stepped flight ends within 1e-9 m of the closed form, so its end is
/// refused too unless it lies within 1e-9 m of the flight region's edge or
/// where the least clear altitude is steeper than 1000 m/m. `fly_tree_edge`
/// checks the same two conditions at every sub-step boundary, the end
/// included, so it would reject the edge too; skipping only saves the flight.
pub fn edge_end_certainly_invalid(p: &LegProblem, end: &State) -> bool {
    let m = p.model;
    !m.can_stay_below_ceiling_at(end.z_m - 1e-6, end.theta_rad, end.theta_rad.cos())
        || !p.env.is_clear(end.x_m, end.y_m, end.z_m + 1e-6)
}

/// True when an edge from `from` with control `c`, drifting by `drift_m` [m]
/// over δ (exact in still air and in a uniform wind,
/// [`FlightModel::drift_estimate_m`]), certainly collides: its closed-form
/// state at the sub-step boundary nearest its middle is not clear of the
/// terrain even 1 µm higher. The flight passes that boundary within 1e-9 m of
/// the closed form and checks clearance there, so, as for
/// [`edge_end_certainly_invalid`], it would refuse the edge there or before.
/// Most colliding edges hit the terrain in their first half, and an edge
/// that runs into the terrain is usually still in it at its middle.
pub fn edge_middle_certainly_collides(
    p: &LegProblem,
    from: &State,
    c: &Control,
    drift_m: [f64; 3],
) -> bool {
    let delta_s = p.settings.delta_s;
    let m = crate::flight::substep_count(delta_s, p.model.max_substep_s);
    let t_s = (m / 2) as f64 * (delta_s / m as f64);
    let speed = p.model.physics.airframe.speed_m_s;
    let middle = solar_uav_model::kinematics::propagate_exact(from, c, speed, t_s);
    let f = t_s / delta_s;
    !p.env.is_clear(
        middle.x_m + drift_m[0] * f,
        middle.y_m + drift_m[1] * f,
        middle.z_m + drift_m[2] * f + 1e-6,
    )
}

/// SuitableInput(τ₁, τ₂): the controls ordered by how close they bring
/// `from` to `target` (see [`controls_by_distance`]); the first ones, up to
/// `suitable_candidates` within `suitable_tolerance_m` of the best, are
/// returned. Kept for tests and callers that fly the candidates themselves.
pub fn suitable_inputs(
    model: &FlightModel,
    settings: &TreeSettings,
    from: &State,
    target: [f64; 3],
) -> Vec<Control> {
    let scored = controls_by_distance(model, settings, from, target);
    let Some(&(best, _)) = scored.first() else {
        return Vec::new();
    };
    scored
        .iter()
        .take_while(|(d, _)| *d <= best + settings.suitable_tolerance_m)
        .take(settings.suitable_candidates.max(1))
        .map(|&(_, c)| c)
        .collect()
}

/// SuitableInput + Steer + CollisionFree: flies the controls closest to the
/// sample first; among the first valid one and the valid ones within
/// `suitable_tolerance_m` of its distance (at most `suitable_candidates` flown
/// after it), keeps the one that leaves the most energy counting altitude
/// ([`energy_with_altitude_wh`]). `None` when no control is valid.
pub fn suitable_input(p: &LegProblem, from: &Vertex, target: [f64; 3]) -> Option<(Control, Edge)> {
    let s = p.settings;
    let mut best: Option<(Control, Edge, f64)> = None;
    let mut first_valid_distance = f64::INFINITY;
    let mut flown_after_valid = 0;
    // In a wind the ends are moved by its drift: exactly in a uniform one (and in still
    // air), so that the skip below stays a proof; otherwise estimated, and nothing skipped.
    let (drift, exact) = p.model.drift_estimate_m(&from.state, from.t_s, s.delta_s);
    for (d, c, end) in controls_by_distance_in_drift(p.model, s, p.arcs, &from.state, drift, target)
    {
        if d > first_valid_distance + s.suitable_tolerance_m
            || flown_after_valid >= s.suitable_candidates.max(1)
        {
            break;
        }
        if best.is_some() {
            flown_after_valid += 1;
        }
        // An edge that would certainly be refused counts as flown, unflown.
        if exact
            && (edge_end_certainly_invalid(p, &end)
                || edge_middle_certainly_collides(p, &from.state, &c, drift))
        {
            continue;
        }
        // So does one that cannot leave more than the best so far even with a full battery
        // at its end (the battery never ends above E_max, or above its start): it would not
        // be chosen.
        if let (true, Some((_, _, best_worth))) = (exact, &best) {
            if most_energy_with_altitude_wh(p.model, from, &end) <= *best_worth {
                continue;
            }
        }
        if proven_invalid(p, from, &c) {
            continue;
        }
        let e = fly(p, from, &c);
        if e.violation.is_some() {
            continue;
        }
        if best.is_none() {
            first_valid_distance = d;
        }
        let worth = energy_with_altitude_wh(p.model, &e, from.state.z_m);
        if best.as_ref().is_none_or(|(_, _, w)| worth > *w) {
            best = Some((c, e, worth));
        }
    }
    best.map(|(c, e, _)| (c, e))
}

/// What an edge leaves, counting altitude: the battery energy at its end plus
/// the motor energy its climb stored (or minus what its descent spent),
/// `e + W Δz / (η_m · 3600)` [Wh]. SuitableInput's "mostly energy-efficient"
/// choice maximises this, so that a dive (cheap for the battery, costly in
/// altitude, which is harvest inside the clouds) is not mistaken for efficiency.
pub fn energy_with_altitude_wh(model: &FlightModel, edge: &Edge, z_start_m: f64) -> f64 {
    energy_with_altitude_at_wh(model, edge.energy_wh, edge.end.z_m, z_start_m)
}

/// [`energy_with_altitude_wh`] of an edge from `z_start_m` [m] that ends at
/// `z_end_m` [m] with `energy_wh` [Wh]. Non-decreasing in `energy_wh` and in
/// `z_end_m`, rounding included (each operation is), so larger arguments
/// bound it from above.
pub fn energy_with_altitude_at_wh(
    model: &FlightModel,
    energy_wh: f64,
    z_end_m: f64,
    z_start_m: f64,
) -> f64 {
    let a = &model.physics.airframe;
    energy_wh + a.weight_n * (z_end_m - z_start_m) / (a.motor_efficiency * 3600.0)
}

/// How far above its closed-form end [m] a flown edge's end may lie: the
/// flight sums the wind's drift sub-step by sub-step, the closed form takes it
/// at once (equal in still air, and in the uniform winds, which are
/// horizontal), a difference of rounding only.
const END_ALTITUDE_SLACK_M: f64 = 1e-3;

/// The most [`energy_with_altitude_wh`] a valid edge from `from` can leave
/// when its closed-form end is `end` (exact in still air or a uniform wind,
/// [`FlightModel::drift_estimate_m`]): a full battery at that end's altitude.
/// The battery never ends above E_max, or above its start.
pub fn most_energy_with_altitude_wh(model: &FlightModel, from: &Vertex, end: &State) -> f64 {
    energy_with_altitude_at_wh(
        model,
        most_energy_after_edge_wh(model, from.energy_wh),
        end.z_m + END_ALTITUDE_SLACK_M,
        from.state.z_m,
    )
}

/// The most energy [Wh] any edge started with `start_energy_wh` [Wh] can end
/// with: every battery step of eq. (9) ends at or below E_max, so an edge
/// that flies a sub-step ends there too, and one refused before its first
/// sub-step keeps its start's energy.
pub fn most_energy_after_edge_wh(model: &FlightModel, start_energy_wh: f64) -> f64 {
    model.physics.e_max_wh.max(start_energy_wh)
}

/// Reachable(τ₁, τ₂) in one edge: the control of U that carries `from` closest
/// to `target` in one δ — the pitch rate that makes θ match and the bank that
/// best matches the heading — if the state it reaches is within the connect
/// tolerances of `target`, departing at `t_s` [s] (in a wind, its drift estimated
/// by [`FlightModel::drift_estimate_m`]). Returns the control and the reached state.
pub fn reachable(
    model: &FlightModel,
    settings: &TreeSettings,
    from: &State,
    t_s: f64,
    target: &State,
) -> Option<(Control, State)> {
    let d = settings.delta_s;
    let v = model.physics.airframe.speed_m_s;
    let mut best: Option<(f64, Control)> = None;
    for c in &model.controls {
        let theta = from.theta_rad + c.mu_rad_s * d;
        if (theta - target.theta_rad).abs() > settings.connect_theta_tolerance_rad
            || theta.abs() > model.physics.theta_max_rad + 1e-12
        {
            continue;
        }
        let psi = from.psi_rad + heading_rate_rad_s(c.phi_rad, v) * d;
        let e = heading_difference_rad(psi, target.psi_rad);
        if e <= settings.connect_heading_tolerance_rad && best.is_none_or(|(be, _)| e < be) {
            best = Some((e, *c));
        }
    }
    let (_, c) = best?;
    let mut reached = propagate_exact(from, &c, v, d);
    let (drift, _) = model.drift_estimate_m(from, t_s, d);
    reached.x_m += drift[0];
    reached.y_m += drift[1];
    reached.z_m += drift[2];
    let dp = ((reached.x_m - target.x_m).powi(2)
        + (reached.y_m - target.y_m).powi(2)
        + (reached.z_m - target.z_m).powi(2))
    .sqrt();
    (dp <= settings.connect_position_tolerance_m).then_some((c, reached))
}

/// Everything a leg needs.
pub struct LegProblem<'a> {
    /// Dynamics.
    pub model: &'a FlightModel,
    /// World.
    pub env: &'a dyn Environment,
    /// Goal N_i.
    pub goal: &'a dyn GoalRegion,
    /// Tunables.
    pub settings: &'a TreeSettings,
    /// Index of the leg (0-based), selecting the sample stream.
    pub leg: usize,
    /// The sun along the tree's edges, kept for the edges that start at the
    /// same instant (one per tree; `&SunAlongEdges::default()` for a new one).
    pub sun: &'a SunAlongEdges,
    /// The arcs of `model.controls` over `settings.delta_s`
    /// ([`arcs_of_controls`]), which SuitableInput's closed-form ends are made of.
    pub arcs: &'a [ArcOfControl],
}

/// The result of growing one tree.
#[derive(Debug, Clone)]
pub struct LegResult {
    /// The tree.
    pub tree: Tree,
    /// The vertex chosen to hand over to the next leg (see [`choose_goal_vertex`]).
    pub goal_vertex: Option<u32>,
    /// Samples drawn.
    pub samples: u64,
    /// Choose-parent improvements made (Algorithm 2).
    pub parent_improvements: u64,
    /// Rewires made (Algorithm 2).
    pub rewires: u64,
    /// Rewires refused because a descendant would break or the subtree was too large.
    pub rewires_refused: u64,
}

impl Vertex {
    /// The root vertex of a tree at `start`: no parent, no control, no goal entry yet.
    pub fn root(start: &EdgeStart) -> Vertex {
        Vertex {
            state: start.state,
            control: Control {
                mu_rad_s: 0.0,
                phi_rad: 0.0,
            },
            energy_wh: start.energy_wh,
            t_s: start.t_s,
            parent: NO_PARENT,
            goal_entry_s: None,
            goal_entry_energy_wh: f64::NAN,
        }
    }

    fn from_edge(parent: u32, control: Control, e: &Edge) -> Vertex {
        Vertex {
            state: e.end,
            control,
            energy_wh: e.energy_wh,
            t_s: e.t_end_s,
            parent,
            goal_entry_s: e.goal_entry_s,
            goal_entry_energy_wh: e.goal_entry_energy_wh,
        }
    }

    fn edge_start(&self) -> EdgeStart {
        EdgeStart {
            state: self.state,
            energy_wh: self.energy_wh,
            t_s: self.t_s,
        }
    }
}

/// True when the edge from `from` with control `c` is proven invalid before
/// it is flown ([`crate::energy_floor::edge_certainly_runs_out_of_energy`]):
/// the trees use only valid edges, so they skip it without flying it.
fn proven_invalid(p: &LegProblem, from: &Vertex, c: &Control) -> bool {
    let s = p.settings;
    crate::energy_floor::edge_certainly_runs_out_of_energy(
        p.model,
        &from.edge_start(),
        c,
        s.delta_s,
        s.energy_floor_wh,
    )
}

fn fly(p: &LegProblem, from: &Vertex, c: &Control) -> Edge {
    let goal = |x: f64, y: f64, z: f64| p.goal.contains(x, y, z);
    fly_tree_edge(
        p.model,
        p.env,
        &from.edge_start(),
        c,
        p.settings.delta_s,
        p.settings.energy_floor_wh,
        Some(&goal),
        Some(p.sun),
    )
}

/// The rule that picks the vertex handed to the next leg, the same for
/// Algorithms 1 and 2. Among the vertices whose edge entered the goal:
///
/// * a leg before the last hands over at the end of the entering edge, where
///   the next tree starts: the **earliest** vertex whose energy there is at
///   least `root_energy_wh` (the leg leaves no less energy than it was given),
///   or, if there is none, the one with the **most** energy; in both, only
///   vertices that `can_leave` accepts (the next tree can grow from them:
///   [`can_recover`]) count, unless none does, when the rule applies to all;
/// * the last leg ends the tour at the goal entry: the entry with the **most**
///   residual energy (the figure Algorithms 1 and 2 are judged by; Algorithm 3
///   then trades it for time).
///
/// Only **first entries** count on the last leg: a vertex whose path from the
/// root already entered the goal on an earlier edge is not a candidate there,
/// because the tour completes at its path's first entry (the replay measures
/// that one), not at a later one.
///
/// Ties go to the earlier time, then the lower index. `can_leave` is called
/// only on the candidates in the rule's order until one is accepted.
pub fn choose_goal_vertex(
    tree: &Tree,
    last_leg: bool,
    root_energy_wh: f64,
    can_leave: &dyn Fn(u32) -> bool,
) -> Option<u32> {
    let first_entry = first_goal_entries(tree);
    // (energy, time, index) of every candidate.
    let candidates: Vec<(f64, f64, u32)> = tree
        .vertices
        .iter()
        .enumerate()
        .filter_map(|(i, v)| {
            if last_leg && !first_entry[i] {
                return None;
            }
            let entry = v.goal_entry_s?;
            Some(if last_leg {
                (v.goal_entry_energy_wh, entry, i as u32)
            } else {
                (v.energy_wh, v.t_s, i as u32)
            })
        })
        .collect();
    let richest_first = |a: &(f64, f64, u32), b: &(f64, f64, u32)| {
        b.0.total_cmp(&a.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.cmp(&b.2))
    };
    if last_leg {
        return candidates
            .iter()
            .min_by(|a, b| richest_first(a, b))
            .map(|c| c.2);
    }
    let mut keeping: Vec<(f64, f64, u32)> = candidates
        .iter()
        .copied()
        .filter(|c| c.0 >= root_energy_wh)
        .collect();
    keeping.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.cmp(&b.2)));
    if let Some(c) = keeping.iter().find(|c| can_leave(c.2)) {
        return Some(c.2);
    }
    let mut by_energy = candidates;
    by_energy.sort_by(richest_first);
    if let Some(c) = by_energy.iter().find(|c| can_leave(c.2)) {
        return Some(c.2);
    }
    keeping.first().or(by_energy.first()).map(|c| c.2)
}

/// Longest recovery [`can_recover`] flies [edges].
pub const RECOVERY_MAX_EDGES: usize = 12;

/// Whether a tree can grow from `v`: some bank of U (level, or the largest
/// either way) held while the pitch rate of U that brings θ nearest to level
/// is applied edge after edge,
/// stays valid on every edge (no collision, ceiling, energy or pitch-bound
/// violation); "level" is reached when no pitch rate of U brings θ nearer
/// to 0, and two such edges are flown. A vertex that fails it — for example one diving at −8° some
/// 500 m above the ground, which needs `V (1 − cos θ) / U_max` ≈ 500 m to
/// level off — would hand the next tree a root all of whose edges crash.
/// A sufficient test, not a necessary one: other control sequences may
/// still leave a vertex that fails it.
pub fn can_recover(p: &LegProblem, v: &Vertex) -> bool {
    let controls = &p.model.controls;
    let phi_max = controls.iter().map(|c| c.phi_rad).fold(0.0, f64::max);
    let phi_min = controls.iter().map(|c| c.phi_rad).fold(0.0, f64::min);
    let delta = p.settings.delta_s;
    [0.0, phi_max, phi_min].iter().any(|&phi| {
        let mut at = *v;
        let mut level_edges = 0;
        for _ in 0..RECOVERY_MAX_EDGES {
            let theta = at.state.theta_rad;
            let Some(c) = controls.iter().filter(|c| c.phi_rad == phi).min_by(|a, b| {
                (theta + a.mu_rad_s * delta)
                    .abs()
                    .total_cmp(&(theta + b.mu_rad_s * delta).abs())
                    .then(a.mu_rad_s.abs().total_cmp(&b.mu_rad_s.abs()))
            }) else {
                return false;
            };
            if proven_invalid(p, &at, c) {
                return false;
            }
            let edge = fly(p, &at, c);
            if edge.violation.is_some() {
                return false;
            }
            at.state = edge.end;
            at.energy_wh = edge.energy_wh;
            at.t_s = edge.t_end_s;
            // μ = 0 chosen: no pitch rate of U brings θ nearer to level.
            if c.mu_rad_s == 0.0 {
                level_edges += 1;
                if level_edges >= 2 {
                    return true;
                }
            }
        }
        false
    })
}

/// For each vertex: true when its edge entered the goal and no edge on its
/// path from the root did before (the root counts as an entry when it lies
/// in the goal). Walks the tree from the root over the children lists, so
/// it holds whatever the index order after rewiring.
pub fn first_goal_entries(tree: &Tree) -> Vec<bool> {
    let n = tree.vertices.len();
    let mut first = vec![false; n];
    // (vertex, whether an edge before it on its path entered the goal)
    let mut stack: Vec<(u32, bool)> = vec![(0, false)];
    while let Some((v, before)) = stack.pop() {
        let entered_here = tree.vertices[v as usize].goal_entry_s.is_some();
        first[v as usize] = entered_here && !before;
        for &c in &tree.children[v as usize] {
            stack.push((c, before || entered_here));
        }
    }
    first
}

/// Grows one tree of Algorithm 1 or 2 from `root` with K samples, stopping
/// before them once `term` is reached ([`Termination::never`] for all K).
pub fn grow_tree(
    p: &LegProblem,
    root: Vertex,
    algorithm: Algorithm,
    last_leg: bool,
    term: &Termination,
) -> LegResult {
    let mut result = None;
    grow_tree_observed(
        p,
        root,
        algorithm,
        last_leg,
        term,
        &[p.settings.k],
        &mut |r, _| result = Some(r),
    );
    result.expect("grow_tree_observed hands over its last snapshot")
}

/// [`grow_tree`] for several K at once: the tree of K samples is the tree of
/// a larger K after its first K samples (the samples of a leg come from one
/// stream, and nothing but the count depends on K), so one tree grown to the
/// largest of `ks` (ascending) gives every K's result, each what
/// [`grow_tree`] returns with that K and [`Termination::never`], bit for bit.
/// Each comes with the wall time [s] its tree took to reach its K samples and
/// choose its goal vertex (the copying of the trees of the smaller K left out).
pub fn grow_tree_at_each_k(
    p: &LegProblem,
    root: Vertex,
    algorithm: Algorithm,
    last_leg: bool,
    ks: &[u64],
) -> Vec<(LegResult, f64)> {
    let mut results = Vec::with_capacity(ks.len());
    grow_tree_observed(
        p,
        root,
        algorithm,
        last_leg,
        &Termination::never(),
        ks,
        &mut |r, seconds| results.push((r, seconds)),
    );
    results
}

/// The tree of Algorithm 1 or 2 grown from `root`, handed to `take` after
/// each of the sample counts `snapshots` (ascending, at least one; the last
/// one's tree is moved, the others' copied) together with the wall time [s]
/// of the growth up to it and of its goal vertex's choice. Once `term` is
/// reached the tree stops growing, and the counts not reached yet all take
/// the tree as it is then.
fn grow_tree_observed(
    p: &LegProblem,
    root: Vertex,
    algorithm: Algorithm,
    last_leg: bool,
    term: &Termination,
    snapshots: &[u64],
    take: &mut dyn FnMut(LegResult, f64),
) {
    let started = std::time::Instant::now();
    // Time spent on the snapshots so far (copying their trees, choosing their goal
    // vertices), which no later K's growth includes.
    let mut copying_s = 0.0;
    let s = p.settings;
    let mut tree = Tree::new(root, &s.sample_box);
    tree.stops_at_goal = last_leg;
    let mut rng = sample_stream(s.seed, p.leg);
    let sample_box = leg_sample_box(
        &s.sample_box,
        [root.state.x_m, root.state.y_m],
        p.goal,
        s.leg_sample_margin_m,
    );
    let (mut improvements, mut rewires, mut refused) = (0, 0, 0);
    if p.goal
        .contains(root.state.x_m, root.state.y_m, root.state.z_m)
    {
        tree.vertices[0].goal_entry_s = Some(root.t_s);
        tree.vertices[0].goal_entry_energy_wh = root.energy_wh;
        tree.past_goal[0] = true;
    }
    let (mut drawn, mut entered) = (0, tree.vertices[0].goal_entry_s.is_some());
    let (last, earlier) = snapshots
        .split_last()
        .expect("at least one sample count to hand over");
    // The result of the tree as grown so far: `drawn` samples and the counts of Algorithm 2.
    let result = |tree: Tree, drawn: u64, counts: (u64, u64, u64)| {
        let goal_vertex = choose_goal_vertex(&tree, last_leg, root.energy_wh, &|i| {
            can_recover(p, &tree.vertices[i as usize])
        });
        LegResult {
            tree,
            goal_vertex,
            samples: drawn,
            parent_improvements: counts.0,
            rewires: counts.1,
            rewires_refused: counts.2,
        }
    };
    let mut next_snapshot = 0;
    // Hands over the snapshots of `due` samples (all those left when `None`) of the tree.
    let mut hand_over = |due: Option<u64>,
                         tree: &Tree,
                         drawn: u64,
                         counts: (u64, u64, u64),
                         copying_s: &mut f64| {
        while earlier
            .get(next_snapshot)
            .is_some_and(|&k| due.is_none_or(|d| k == d))
        {
            let copy_started = std::time::Instant::now();
            let copy = tree.clone();
            *copying_s += copy_started.elapsed().as_secs_f64();
            let grown_s = started.elapsed().as_secs_f64() - *copying_s;
            let choice_started = std::time::Instant::now();
            let r = result(copy, drawn, counts);
            let choice_s = choice_started.elapsed().as_secs_f64();
            *copying_s += choice_s;
            take(r, grown_s + choice_s);
            next_snapshot += 1;
        }
    };
    for iteration in 0..*last {
        let counts = (improvements, rewires, refused);
        hand_over(Some(iteration), &tree, drawn, counts, &mut copying_s);
        if term.should_stop(entered) {
            break;
        }
        drawn += 1;
        term.note_samples(algorithm, drawn);
        let q = draw_sample(&mut rng, &sample_box, p.goal, s.goal_bias);
        let Some(nearest) = tree.nearest(q, s.horizon_s, s.delta_s) else {
            continue;
        };
        let from = tree.vertices[nearest as usize];
        // SuitableInput + Steer + CollisionFree: the valid candidate with the most energy.
        let Some((mut control, mut edge)) = suitable_input(p, &from, q) else {
            // No control of U leaves this vertex validly: it is a dead end.
            tree.dead[nearest as usize] = true;
            continue;
        };
        let mut parent = nearest;
        if algorithm == Algorithm::EnergyRrtStar {
            // Choose-parent: vertices near τ_nearest whose one-edge reach lands on τ_new.
            let r = near_radius_m(s, tree.vertices.len());
            for cand in tree.near(position(&from.state), r) {
                if cand == nearest {
                    continue;
                }
                let cv = tree.vertices[cand as usize];
                if !tree.extendable(cand, s.horizon_s, s.delta_s) {
                    continue;
                }
                // No edge from it can end with more than this: it could not improve, unflown.
                if most_energy_after_edge_wh(p.model, cv.energy_wh)
                    <= edge.energy_wh + s.min_improvement_wh
                {
                    continue;
                }
                let Some((c, _)) = reachable(p.model, s, &cv.state, cv.t_s, &edge.end) else {
                    continue;
                };
                if proven_invalid(p, &cv, &c) {
                    continue;
                }
                let e = fly(p, &cv, &c);
                if e.violation.is_none() && e.energy_wh > edge.energy_wh + s.min_improvement_wh {
                    edge = e;
                    control = c;
                    parent = cand;
                }
            }
            if parent != nearest {
                improvements += 1;
            }
        }
        let new_id = tree.push(Vertex::from_edge(parent, control, &edge));
        entered |= tree.vertices[new_id as usize].goal_entry_s.is_some();
        // A vertex past the goal parents nothing, so it rewires nothing either.
        if algorithm == Algorithm::EnergyRrtStar
            && !(tree.stops_at_goal && tree.past_goal[new_id as usize])
        {
            let r = near_radius_m(s, tree.vertices.len());
            let new_v = tree.vertices[new_id as usize];
            for near_parent in tree.near(position(&new_v.state), r) {
                if near_parent == new_id {
                    continue;
                }
                let kids = tree.children[near_parent as usize].clone();
                for c in kids {
                    if c == new_id || tree.is_ancestor(c, new_id) {
                        continue;
                    }
                    match try_rewire(p, &mut tree, new_id, c) {
                        RewireOutcome::Done => rewires += 1,
                        RewireOutcome::Refused => refused += 1,
                        RewireOutcome::NotBetter => {}
                    }
                }
            }
        }
    }
    // The counts reached (or not reached, the tree having stopped) take the tree as it is.
    let counts = (improvements, rewires, refused);
    hand_over(None, &tree, drawn, counts, &mut copying_s);
    let grown_s = started.elapsed().as_secs_f64() - copying_s;
    let choice_started = std::time::Instant::now();
    let r = result(tree, drawn, (improvements, rewires, refused));
    take(r, grown_s + choice_started.elapsed().as_secs_f64());
}

enum RewireOutcome {
    Done,
    Refused,
    NotBetter,
}

/// Rewire: make `new_id` the parent of `child` if the state it reaches is
/// within the connect tolerances of `child`'s and leaves more energy there;
/// then `child` takes the reached state and its subtree is re-propagated
/// (times and energies recomputed, every edge re-checked). Nothing changes
/// unless the whole subtree stays valid and loses nothing: no descendant ends
/// with less energy, and no goal entry is lost or entered with less energy
/// (the reached state differs from the old one by up to the connect
/// tolerances, so its subtree shifts; a rewire must only ever improve).
fn try_rewire(p: &LegProblem, tree: &mut Tree, new_id: u32, child: u32) -> RewireOutcome {
    let s = p.settings;
    let nv = tree.vertices[new_id as usize];
    let cv = tree.vertices[child as usize];
    if nv.t_s + s.delta_s > s.horizon_s + 1e-9 {
        return RewireOutcome::NotBetter;
    }
    // No edge from `new_id` can end with more than this: the flight below would not be better.
    if most_energy_after_edge_wh(p.model, nv.energy_wh) <= cv.energy_wh + s.min_improvement_wh {
        return RewireOutcome::NotBetter;
    }
    let Some((control, _)) = reachable(p.model, s, &nv.state, nv.t_s, &cv.state) else {
        return RewireOutcome::NotBetter;
    };
    if proven_invalid(p, &nv, &control) {
        return RewireOutcome::NotBetter;
    }
    let e = fly(p, &nv, &control);
    if e.violation.is_some()
        || e.energy_wh <= cv.energy_wh + s.min_improvement_wh
        || !keeps_goal_entry(&cv, &e)
    {
        return RewireOutcome::NotBetter;
    }
    // Re-propagate the subtree of `child` from its new state, breadth first.
    let mut updates: Vec<(u32, Vertex)> = vec![(child, Vertex::from_edge(new_id, control, &e))];
    let mut k = 0;
    while k < updates.len() {
        if updates.len() > s.rewire_subtree_limit {
            return RewireOutcome::Refused;
        }
        let (id, v) = updates[k];
        for &g in &tree.children[id as usize] {
            let gv = tree.vertices[g as usize];
            if v.t_s + s.delta_s > s.horizon_s + 1e-9 {
                return RewireOutcome::Refused;
            }
            if proven_invalid(p, &v, &gv.control) {
                return RewireOutcome::Refused;
            }
            let ge = fly(p, &v, &gv.control);
            // The re-timed, slightly moved subtree must stay valid and lose nothing: no
            // descendant may end with less energy or lose (or worsen) its goal entry.
            if ge.violation.is_some()
                || ge.energy_wh < gv.energy_wh - 1e-9
                || !keeps_goal_entry(&gv, &ge)
            {
                return RewireOutcome::Refused;
            }
            updates.push((g, Vertex::from_edge(id, gv.control, &ge)));
        }
        k += 1;
    }
    // Commit.
    let old_parent = cv.parent;
    tree.children[old_parent as usize].retain(|&x| x != child);
    tree.children[new_id as usize].push(child);
    // Breadth first: every parent is updated before its children.
    for (id, v) in updates {
        tree.index.insert(id, position(&v.state));
        tree.past_goal[id as usize] = v.goal_entry_s.is_some() || tree.past_goal[v.parent as usize];
        tree.vertices[id as usize] = v;
    }
    RewireOutcome::Done
}

/// True when re-flying the edge into `old` as `new` keeps its goal entry, if it
/// had one, with at least the same energy there.
fn keeps_goal_entry(old: &Vertex, new: &Edge) -> bool {
    match old.goal_entry_s {
        None => true,
        Some(_) => {
            new.goal_entry_s.is_some()
                && new.goal_entry_energy_wh >= old.goal_entry_energy_wh - 1e-9
        }
    }
}

/// The result of Algorithm 1 or 2 over all legs.
#[derive(Debug, Clone)]
pub struct ChainedTrees {
    /// One result per leg, in order.
    pub legs: Vec<LegResult>,
    /// The first leg whose tree never entered its goal, if any.
    pub failed_leg: Option<usize>,
}

/// The legs of a tour for the chained trees: the dynamics, the world, the
/// goals in visiting order and the tunables.
#[derive(Clone, Copy)]
pub struct ChainProblem<'a> {
    /// Dynamics.
    pub model: &'a FlightModel,
    /// World.
    pub env: &'a dyn Environment,
    /// Goals N_1 … N_{n+1} (the last one the depot's).
    pub goals: &'a [&'a dyn GoalRegion],
    /// Tunables.
    pub settings: &'a TreeSettings,
}

/// Algorithm 1 or 2: one tree per leg, chained through the chosen goal
/// vertices, from `initial`. Stops at the first leg that does not reach its
/// goal. Under a deadline `term` each leg's tree gets an equal share of the
/// time left ([`Termination::share`]); [`Termination::never`] grows every
/// tree to its K samples.
pub fn grow_chained_trees(
    p: &ChainProblem,
    initial: Vertex,
    algorithm: Algorithm,
    term: &Termination,
) -> ChainedTrees {
    let ChainProblem {
        model,
        env,
        goals,
        settings,
    } = *p;
    let mut legs = Vec::with_capacity(goals.len());
    let mut root = initial;
    let arcs = arcs_of_controls(model, settings.delta_s);
    for (i, goal) in goals.iter().enumerate() {
        let sun = SunAlongEdges::default();
        let problem = LegProblem {
            model,
            env,
            goal: *goal,
            settings,
            leg: i,
            sun: &sun,
            arcs: &arcs,
        };
        let leg_term = term.share(goals.len() - i);
        leg_term.note_leg(algorithm, i, goals.len(), settings.k);
        let result = grow_tree(&problem, root, algorithm, i + 1 == goals.len(), &leg_term);
        let next = result.goal_vertex;
        legs.push(result);
        match next {
            None => {
                return ChainedTrees {
                    legs,
                    failed_leg: Some(i),
                }
            }
            Some(g) => root = handed_over_root(&legs[i].tree, g),
        }
    }
    ChainedTrees {
        legs,
        failed_leg: None,
    }
}

/// The root of the next leg's tree: the goal vertex `g` of `tree` without
/// its parent, control and goal entry.
pub fn handed_over_root(tree: &Tree, g: u32) -> Vertex {
    let mut r = tree.vertices[g as usize];
    r.parent = NO_PARENT;
    r.control = Control {
        mu_rad_s: 0.0,
        phi_rad: 0.0,
    };
    r.goal_entry_s = None;
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(parent: u32, x: f64, t: f64, energy: f64, entry: Option<(f64, f64)>) -> Vertex {
        Vertex {
            state: State {
                x_m: x,
                y_m: 0.0,
                z_m: 7000.0,
                theta_rad: 0.0,
                psi_rad: 0.0,
            },
            control: Control {
                mu_rad_s: 0.0,
                phi_rad: 0.0,
            },
            energy_wh: energy,
            t_s: t,
            parent,
            goal_entry_s: entry.map(|(t, _)| t),
            goal_entry_energy_wh: entry.map_or(f64::NAN, |(_, e)| e),
        }
    }

    /// The sample box of the hand-over tests.
    fn test_box() -> SampleBox {
        SampleBox {
            x_min_m: 0.0,
            x_max_m: 10_000.0,
            y_min_m: -5000.0,
            y_max_m: 5000.0,
            z_min_m: 6000.0,
            z_max_m: 8000.0,
        }
    }

    /// Regression: the last leg picked the richest vertex whose edge was in the goal even
    /// when its path had entered the goal earlier, so the tour (which completes at the first
    /// entry) reported far less energy than the rule promised (seed 12: 20 Wh chosen, 11.5 Wh
    /// flown). Only first entries count on the last leg.
    #[test]
    fn last_leg_picks_the_richest_first_entry_not_a_later_pass_through_the_goal() {
        let b = test_box();
        let mut tree = Tree::new(vertex(NO_PARENT, 0.0, 0.0, 10.0, None), &b);
        // Path root → a (enters with 11 Wh) → a2 (inside again, 20 Wh): a2 is no first entry.
        let a = tree.push(vertex(0, 1000.0, 120.0, 11.5, Some((100.0, 11.0))));
        let a2 = tree.push(vertex(a, 2000.0, 240.0, 20.0, Some((120.0, 19.0))));
        // Another branch root → c (enters first with 12 Wh).
        let c = tree.push(vertex(0, 3000.0, 120.0, 12.5, Some((110.0, 12.0))));
        let first = first_goal_entries(&tree);
        assert_eq!(first, vec![false, true, false, true]);
        assert_eq!(choose_goal_vertex(&tree, true, 10.0, &|_| true), Some(c));
        // Before the last leg, a later vertex inside the goal may hand over (loitering there to
        // charge is a valid tour): earliest with energy ≥ the root's is `a`.
        assert_eq!(choose_goal_vertex(&tree, false, 10.0, &|_| true), Some(a));
        assert_eq!(choose_goal_vertex(&tree, false, 15.0, &|_| true), Some(a2));
    }

    /// The hand-over rule skips an entry the next tree could not leave, in the rule's own
    /// order: the earliest entry keeping the energy refused, the next earliest is taken; none
    /// keeping the energy accepted, the richest accepted; none accepted, the rule as before.
    #[test]
    fn hand_over_skips_entries_that_cannot_be_left() {
        let b = test_box();
        let mut tree = Tree::new(vertex(NO_PARENT, 0.0, 0.0, 10.0, None), &b);
        let a = tree.push(vertex(0, 1000.0, 120.0, 12.0, Some((60.0, 11.0))));
        let b2 = tree.push(vertex(0, 2000.0, 240.0, 11.0, Some((180.0, 11.0))));
        let c = tree.push(vertex(0, 3000.0, 360.0, 9.0, Some((300.0, 9.0))));
        assert_eq!(choose_goal_vertex(&tree, false, 10.0, &|_| true), Some(a));
        assert_eq!(
            choose_goal_vertex(&tree, false, 10.0, &|i| i != a),
            Some(b2)
        );
        assert_eq!(choose_goal_vertex(&tree, false, 10.0, &|i| i == c), Some(c));
        assert_eq!(choose_goal_vertex(&tree, false, 10.0, &|_| false), Some(a));
        // The last leg ignores the test (the tour ends there).
        assert_eq!(choose_goal_vertex(&tree, true, 10.0, &|_| false), Some(a));
    }
}
