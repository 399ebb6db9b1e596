//! The method end to end (section 4): Algorithm 1, Algorithm 2 on the same
//! samples, and Algorithm 3 on Algorithm 2's tour; each outcome is a value
//! (a feasible tour, or the leg that failed), never a panic.

use std::time::Instant;

use solar_uav_world::neighbourhood::{Neighbourhood, NeighbourhoodShape};

use crate::flight::{EdgeStart, Environment, FlightModel, Totals};
use crate::method::Method;
use crate::shorten::{shorten_tour, ShortenSettings};
use crate::termination::Termination;
use crate::tour::{replay_tour, tour_segments_from_trees, Replay, ReplayWorld, Segment};
use crate::trees::{
    grow_chained_trees, Algorithm, ChainProblem, ChainedTrees, GoalRegion, TreeSettings, Vertex,
};

/// A neighbourhood as a goal of the trees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeighbourhoodGoal(pub Neighbourhood);

impl GoalRegion for NeighbourhoodGoal {
    fn contains(&self, x_m: f64, y_m: f64, z_m: f64) -> bool {
        self.0.contains_point(x_m, y_m, z_m)
    }
    fn distance_m(&self, x_m: f64, y_m: f64, z_m: f64) -> f64 {
        self.0.distance_to_point_m(x_m, y_m, z_m)
    }
    /// Uniform in the upper half of the neighbourhood: the site lies on the
    /// terrain, so the lower half is mostly inside it or closer than d_s to
    /// it, and samples there would only pull branches into the ground.
    fn sample(&self, u: [f64; 3]) -> [f64; 3] {
        let [sx, sy, sz] = self.0.site_m;
        match self.0.shape {
            NeighbourhoodShape::Cylinder { radius_m, height_m } => {
                let r = radius_m * u[0].sqrt();
                let a = std::f64::consts::TAU * u[1];
                [
                    sx + r * a.cos(),
                    sy + r * a.sin(),
                    sz + (0.5 + 0.5 * u[2]) * height_m,
                ]
            }
            NeighbourhoodShape::Sphere { radius_m } => {
                // Uniform in the upper half ball: radius ∝ cbrt, direction uniform on the hemisphere.
                let r = radius_m * u[0].cbrt();
                let zc = u[1];
                let a = std::f64::consts::TAU * u[2];
                let h = (1.0 - zc * zc).max(0.0).sqrt();
                [sx + r * h * a.cos(), sy + r * h * a.sin(), sz + r * zc]
            }
        }
    }
    fn bounding_box_xy_m(&self) -> Option<[f64; 4]> {
        let [sx, sy, _] = self.0.site_m;
        let r = match self.0.shape {
            NeighbourhoodShape::Cylinder { radius_m, .. } => radius_m,
            NeighbourhoodShape::Sphere { radius_m } => radius_m,
        };
        Some([sx - r, sx + r, sy - r, sy + r])
    }
}

/// The most sample counts K that [`MissionProblem::run_trees_at_each_k`]
/// grows together (their trees are held until the last is grown).
pub const MAX_K_PER_GROWTH: usize = 8;

/// One algorithm's outcome.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// A tour that meets (10a)–(10e) under the planner's dynamics.
    Feasible(FeasibleTour),
    /// No tour: the leg (0-based) whose tree never entered its goal, and the
    /// most residual energy among that tree's vertices [Wh].
    Infeasible {
        /// Failed leg, 0-based (leg i goes to goal i).
        failed_leg: usize,
        /// Best residual energy reached in that tree [Wh].
        best_energy_wh: f64,
        /// Least distance to the goal reached in that tree [m].
        closest_approach_m: f64,
        /// Where the failed leg started and with what energy: its tree's
        /// root ([m], [Wh]); `None` where no tree was grown.
        leg_start: Option<([f64; 3], f64)>,
    },
}

/// A feasible tour and its figures.
#[derive(Debug, Clone)]
pub struct FeasibleTour {
    /// The tour: controls and durations.
    pub segments: Vec<Segment>,
    /// Its replay.
    pub replay: Replay,
}

impl FeasibleTour {
    /// Completion time [s after the start].
    pub fn completion_s(&self) -> f64 {
        self.replay.completion_s.unwrap_or(f64::NAN)
    }
    /// Residual energy at completion [Wh].
    pub fn residual_energy_wh(&self) -> f64 {
        self.replay.end.energy_wh
    }
    /// Totals.
    pub fn totals(&self) -> Totals {
        self.replay.totals
    }
}

/// An algorithm's result with its cost.
#[derive(Debug, Clone)]
pub struct AlgorithmRun {
    /// Outcome.
    pub outcome: Outcome,
    /// Wall time [s] (reported only; never part of a deterministic output).
    pub planning_time_s: f64,
    /// Vertices in all its trees.
    pub vertices: usize,
}

/// The three runs of `solar-uav plan`.
#[derive(Debug, Clone)]
pub struct MethodRuns {
    /// Algorithm 1.
    pub rrt: AlgorithmRun,
    /// Algorithm 2.
    pub rrt_star: AlgorithmRun,
    /// Algorithm 3 on Algorithm 2's tour.
    pub shortened: AlgorithmRun,
}

/// A planning problem: dynamics, world, goals (the sites in visiting order,
/// then the depot's neighbourhood), tunables and the initial state.
pub struct MissionProblem<'a> {
    /// Dynamics.
    pub model: &'a FlightModel,
    /// World.
    pub env: &'a dyn Environment,
    /// Goals N_1 … N_{n+1}.
    pub goals: Vec<&'a dyn GoalRegion>,
    /// The trees' tunables.
    pub settings: TreeSettings,
    /// Algorithm 3's tunables.
    pub shortening: ShortenSettings,
    /// Initial state, energy E_0 and time 0.
    pub initial: EdgeStart,
}

impl MissionProblem<'_> {
    fn root(&self) -> Vertex {
        Vertex::root(&self.initial)
    }

    /// The legs of the tour for the chained trees.
    pub fn chain(&self) -> ChainProblem<'_> {
        ChainProblem {
            model: self.model,
            env: self.env,
            goals: &self.goals,
            settings: &self.settings,
        }
    }

    /// Algorithm 1 or 2 and the replay of its tour; the trees stop sampling
    /// once `term` is reached ([`Termination::never`] for all K samples).
    pub fn run_trees(
        &self,
        algorithm: Algorithm,
        term: &Termination,
    ) -> (AlgorithmRun, ChainedTrees) {
        let t0 = Instant::now();
        let trees = grow_chained_trees(&self.chain(), self.root(), algorithm, term);
        let outcome = self.outcome_of(&trees);
        let vertices = trees.legs.iter().map(|l| l.tree.vertices.len()).sum();
        (
            AlgorithmRun {
                outcome,
                planning_time_s: t0.elapsed().as_secs_f64(),
                vertices,
            },
            trees,
        )
    }

    /// [`MissionProblem::run_trees`] with [`Termination::never`] for every K
    /// of `ks` (any order, repeats allowed), in the order of `ks`: the same
    /// outcomes and vertex counts, from trees grown once for all K where
    /// they coincide ([`crate::each_k`]). Each run's planning time is the
    /// growth its own K needed plus its replay.
    ///
    /// The trees of every K of a growth are held until its K are all
    /// grown, so at most [`MAX_K_PER_GROWTH`] K share one growth (the
    /// smallest together, then the next ones), which bounds the memory of
    /// a long list of K.
    pub fn run_trees_at_each_k(&self, algorithm: Algorithm, ks: &[u64]) -> Vec<AlgorithmRun> {
        let mut distinct = ks.to_vec();
        distinct.sort_unstable();
        distinct.dedup();
        let mut runs: Vec<AlgorithmRun> = Vec::with_capacity(distinct.len());
        for chunk in distinct.chunks(MAX_K_PER_GROWTH) {
            let grown = crate::each_k::grow_chained_trees_at_each_k(
                &self.chain(),
                self.root(),
                algorithm,
                chunk,
            );
            runs.extend(grown.iter().map(|(trees, grown_s)| {
                let t0 = Instant::now();
                let outcome = self.outcome_of(trees);
                AlgorithmRun {
                    outcome,
                    planning_time_s: grown_s + t0.elapsed().as_secs_f64(),
                    vertices: trees.legs.iter().map(|l| l.tree.vertices.len()).sum(),
                }
            }));
        }
        ks.iter()
            .map(|k| {
                runs[distinct
                    .binary_search(k)
                    .expect("every K is among the distinct ones")]
                .clone()
            })
            .collect()
    }

    fn outcome_of(&self, trees: &ChainedTrees) -> Outcome {
        if let Some(leg) = trees.failed_leg {
            let tree = &trees.legs[leg].tree;
            let best_energy_wh = tree
                .vertices
                .iter()
                .map(|v| v.energy_wh)
                .fold(f64::NEG_INFINITY, f64::max);
            let goal = self.goals[leg];
            let closest_approach_m = tree
                .vertices
                .iter()
                .map(|v| goal.distance_m(v.state.x_m, v.state.y_m, v.state.z_m))
                .fold(f64::INFINITY, f64::min);
            let root = &tree.vertices[0];
            return Outcome::Infeasible {
                failed_leg: leg,
                best_energy_wh,
                closest_approach_m,
                leg_start: Some((
                    [root.state.x_m, root.state.y_m, root.state.z_m],
                    root.energy_wh,
                )),
            };
        }
        let segs = tour_segments_from_trees(trees, self.settings.delta_s);
        self.feasible_or_not(&segs, trees.legs.len())
    }

    /// Replays `segments`; a tour is reported feasible only if its replay is.
    pub fn feasible_or_not(&self, segments: &[Segment], legs: usize) -> Outcome {
        let r = replay_tour(
            &ReplayWorld {
                model: self.model,
                env: self.env,
                goals: &self.goals,
                energy_floor_wh: self.settings.energy_floor_wh,
            },
            0,
            &self.initial,
            segments,
            &mut |_, _| {},
        );
        match (r.violation, r.completion_s) {
            (None, Some(_)) => Outcome::Feasible(FeasibleTour {
                segments: r.flown.clone(),
                replay: r,
            }),
            _ => Outcome::Infeasible {
                failed_leg: r.goal_entries_s.len().min(legs.saturating_sub(1)),
                best_energy_wh: r.end.energy_wh,
                closest_approach_m: f64::NAN,
                leg_start: None,
            },
        }
    }

    /// Algorithms 1, 2 and 3 on the same samples, the trees stopping once `term` is reached. Algorithms 1 and 2 run on
    /// two threads at once (each is sequential, so the results do not depend
    /// on it; they share the lazily built shadow maps); Algorithm 3 follows.
    pub fn run_all(&self, term: &Termination) -> MethodRuns {
        let ((rrt, _), (rrt_star, shortened)) = std::thread::scope(|scope| {
            let one = scope.spawn(|| self.run_trees(Algorithm::Rrt, term));
            let two_then_three = self.run_rrt_star_then_shortened(term);
            (
                one.join().expect("Algorithm 1 does not panic"),
                two_then_three,
            )
        });
        MethodRuns {
            rrt,
            rrt_star,
            shortened,
        }
    }

    /// Algorithm 2, then Algorithm 3 on its tour (its trees stop sampling once
    /// `term` is reached; Algorithm 3's cost depends on the tour, not on K).
    /// Algorithm 3's planning time includes Algorithm 2's, whose trees it
    /// needs; where Algorithm 2 finds no tour, or Algorithm 3 no shorter one,
    /// Algorithm 3's outcome is Algorithm 2's.
    pub fn run_rrt_star_then_shortened(&self, term: &Termination) -> (AlgorithmRun, AlgorithmRun) {
        let (rrt_star, star_trees) = self.run_trees(Algorithm::EnergyRrtStar, term);
        let shortened = self.shorten(&rrt_star, &star_trees, &term.after_trees());
        (rrt_star, shortened)
    }

    /// Algorithm 3 on the tour of Algorithm 2's run `rrt_star` and its trees,
    /// trying replacements until `term` is reached.
    pub(crate) fn shorten(
        &self,
        rrt_star: &AlgorithmRun,
        star_trees: &ChainedTrees,
        term: &Termination,
    ) -> AlgorithmRun {
        let t0 = Instant::now();
        let outcome = match &rrt_star.outcome {
            Outcome::Feasible(_) => {
                match shorten_tour(
                    &self.chain(),
                    &self.shortening,
                    star_trees,
                    &self.initial,
                    term,
                ) {
                    Some(s) => self.feasible_or_not(&s.segments, self.goals.len()),
                    None => rrt_star.outcome.clone(),
                }
            }
            other => other.clone(),
        };
        AlgorithmRun {
            outcome,
            planning_time_s: rrt_star.planning_time_s + t0.elapsed().as_secs_f64(),
            vertices: rrt_star.vertices,
        }
    }
}

/// `fastest`'s run, or where it found no tour or a later-finishing one, the
/// earliest-finishing feasible tour of `others` (the trees of the same run),
/// with the planning times added: the method is never slower than the
/// methods it ran beside.
pub fn no_slower_than(fastest: AlgorithmRun, others: &[&AlgorithmRun]) -> AlgorithmRun {
    let completion = |r: &AlgorithmRun| match &r.outcome {
        Outcome::Feasible(t) => t.completion_s(),
        Outcome::Infeasible { .. } => f64::INFINITY,
    };
    let best = others
        .iter()
        .copied()
        .filter(|r| completion(r) < completion(&fastest))
        .min_by(|a, b| completion(a).total_cmp(&completion(b)));
    match best {
        Some(b) => AlgorithmRun {
            outcome: b.outcome.clone(),
            planning_time_s: fastest.planning_time_s + b.planning_time_s,
            vertices: b.vertices,
        },
        None => fastest,
    }
}

impl MethodRuns {
    /// The run of method `m`: one of the paper's three (`None` for
    /// [`Method::Fastest`], which runs through [`MissionProblem::run_methods`]).
    pub fn get(&self, m: Method) -> Option<&AlgorithmRun> {
        match m {
            Method::Rrt => Some(&self.rrt),
            Method::RrtStar => Some(&self.rrt_star),
            Method::Shortened => Some(&self.shortened),
            Method::Fastest => None,
        }
    }
}

/// Result of the minimum-initial-energy variant of (10).
#[derive(Debug, Clone)]
pub struct MinimumInitialEnergy {
    /// The least E_0 found [Wh] (a tour exists with it).
    pub energy_wh: f64,
    /// The largest E_0 tried without a tour [Wh] (the answer is within `energy_wh − this`).
    pub infeasible_below_wh: f64,
    /// Probes made (each a run of Algorithms 2 and 3).
    pub probes: usize,
}

impl MissionProblem<'_> {
    /// Whether Algorithms 2 and 3 find a tour from `energy_wh` [Wh] finishing
    /// by `deadline_s` [s] (the better of the two counts).
    fn has_tour_with(&self, energy_wh: f64, deadline_s: f64, term: &Termination) -> bool {
        let mut p = MissionProblem {
            model: self.model,
            env: self.env,
            goals: self.goals.clone(),
            settings: self.settings.clone(),
            shortening: self.shortening,
            initial: self.initial,
        };
        p.initial.energy_wh = energy_wh;
        let in_time = |run: &AlgorithmRun| matches!(&run.outcome, Outcome::Feasible(t) if t.completion_s() <= deadline_s);
        let (star, trees) = p.run_trees(Algorithm::EnergyRrtStar, term);
        in_time(&star) || in_time(&p.shorten(&star, &trees, &term.after_trees()))
    }

    /// The variant of (10) that minimises E(t₀): bisection on E_0 over
    /// `[low_wh, high_wh]` [Wh] down to `tolerance_wh`, the same samples at
    /// every probe, a tour counting only if it completes by `deadline_s` [s].
    /// `None` if even `high_wh` gives no tour. With random trees feasibility
    /// need not be monotone in E_0: the answer is the bisection's, and is
    /// itself verified feasible. Each probe's trees stop as `term` says
    /// ([`Termination::never`] for all K samples and a deterministic answer).
    pub fn minimum_initial_energy(
        &self,
        low_wh: f64,
        high_wh: f64,
        tolerance_wh: f64,
        deadline_s: f64,
        term: &Termination,
    ) -> Option<MinimumInitialEnergy> {
        let mut probes = 1;
        if !self.has_tour_with(high_wh, deadline_s, term) {
            return None;
        }
        let (mut lo, mut hi) = (low_wh, high_wh);
        while hi - lo > tolerance_wh {
            let mid = 0.5 * (lo + hi);
            probes += 1;
            if self.has_tour_with(mid, deadline_s, term) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(MinimumInitialEnergy {
            energy_wh: hi,
            infeasible_below_wh: lo,
            probes,
        })
    }
}
