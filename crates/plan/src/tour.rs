//! A tour as a control sequence, and its replay by the dynamics.
//!
//! A plan is a proof: the tour *is* the list of `(control, duration)`
//! segments; its trajectory, energies and site visits are whatever the
//! canonical dynamics ([`crate::flight`]) make of it from the initial state.
//! [`replay_tour`] is that replay; the planner builds tours from its trees
//! and replays them before reporting anything.

use solar_uav_model::kinematics::{Control, State};

use crate::flight::{
    fly_edge, Boundary, EdgeStart, EdgeViolation, Environment, FlightModel, SubstepPowers, Totals,
};
use crate::trees::{ChainedTrees, GoalRegion};

/// One segment: a control held for a duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// The control.
    pub control: Control,
    /// How long [s].
    pub duration_s: f64,
}

/// A tour's segments to the bit (μ, φ, duration of each): two tours are the
/// same tour, flown and checked alike, exactly when these are equal.
pub fn segment_bits(segments: &[Segment]) -> Vec<[u64; 3]> {
    segments
        .iter()
        .map(|g| {
            [
                g.control.mu_rad_s.to_bits(),
                g.control.phi_rad.to_bits(),
                g.duration_s.to_bits(),
            ]
        })
        .collect()
}

/// A flight sample (one row of `trajectory.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time [s after the start].
    pub t_s: f64,
    /// State.
    pub state: State,
    /// Control in force from this instant.
    pub control: Control,
    /// Energy [Wh].
    pub energy_wh: f64,
}

/// What a replay found.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Final state (at the completion time, or the end of the segments).
    pub end: EdgeStart,
    /// Totals over the flight up to the end.
    pub totals: Totals,
    /// Entry time [s] into each goal in order (as many as were entered).
    pub goal_entries_s: Vec<f64>,
    /// Time [s] the last goal was entered, if all were.
    pub completion_s: Option<f64>,
    /// Least energy at any sub-step boundary [Wh].
    pub min_energy_wh: f64,
    /// Time of the first boundary with the least energy [s after the start].
    pub min_energy_time_s: f64,
    /// First violation, if any, with the index of its segment.
    pub violation: Option<(usize, EdgeViolation)>,
    /// The segments actually flown (the last one cut at the completion time).
    pub flown: Vec<Segment>,
}

/// What a replay flies in: the dynamics, the world, the goals it tracks in
/// order, and the energy floor (10e) [Wh].
#[derive(Clone, Copy)]
pub struct ReplayWorld<'a> {
    /// Dynamics.
    pub model: &'a FlightModel,
    /// World.
    pub env: &'a dyn Environment,
    /// Goals N_1 … N_{n+1}, tracked in order.
    pub goals: &'a [&'a dyn GoalRegion],
    /// Energy must stay above this [Wh].
    pub energy_floor_wh: f64,
}

/// Replays `segments` from `start`, tracking the goals in order starting at
/// `first_goal` (goals before it count as already entered). Stops at the
/// first boundary inside the last goal once all others are entered (the
/// completion), or at the first violation, or when the segments run out.
/// Each segment is flown by [`fly_edge`], the very function that made the
/// tree edges, so a replayed tree path reproduces the tree bit for bit.
/// Every boundary, with the control in force, goes to `sink` (the trajectory
/// samples; `&mut |_, _| {}` to keep none).
pub fn replay_tour(
    w: &ReplayWorld,
    first_goal: usize,
    start: &EdgeStart,
    segments: &[Segment],
    sink: &mut dyn FnMut(&Boundary, &Control),
) -> Replay {
    let ReplayWorld {
        model,
        env,
        goals,
        energy_floor_wh,
    } = *w;
    let mut at = *start;
    let mut totals = Totals::default();
    let mut next_goal = first_goal;
    let mut entries = Vec::new();
    let mut min_energy = start.energy_wh;
    let mut min_energy_time_s = start.t_s;
    let mut flown = Vec::new();
    for (i, seg) in segments.iter().enumerate() {
        let mut done = false;
        let mut observe = |b: &Boundary| {
            if b.powers.is_some() || i == 0 {
                sink(b, &seg.control);
            }
            if b.energy_wh < min_energy {
                min_energy = b.energy_wh;
                min_energy_time_s = b.t_s;
            }
            while next_goal < goals.len()
                && goals[next_goal].contains(b.state.x_m, b.state.y_m, b.state.z_m)
            {
                entries.push(b.t_s);
                next_goal += 1;
            }
            done = next_goal == goals.len() && !goals.is_empty();
            done
        };
        let e = fly_edge(
            model,
            env,
            &at,
            &seg.control,
            seg.duration_s,
            energy_floor_wh,
            &mut observe,
        );
        totals = totals.plus(&e.totals);
        debug_assert!(min_energy <= e.min_energy_wh);
        at = EdgeStart {
            state: e.end,
            energy_wh: e.energy_wh,
            t_s: e.t_end_s,
        };
        let duration = if done || e.violation.is_some() {
            e.t_end_s - flown_start(&flown, start)
        } else {
            seg.duration_s
        };
        if duration > 0.0 {
            flown.push(Segment {
                control: seg.control,
                duration_s: duration,
            });
        }
        if let Some(v) = e.violation {
            return Replay {
                end: at,
                totals,
                goal_entries_s: entries,
                completion_s: None,
                min_energy_wh: min_energy,
                min_energy_time_s,
                violation: Some((i, v)),
                flown,
            };
        }
        if done {
            return Replay {
                end: at,
                totals,
                goal_entries_s: entries,
                completion_s: Some(at.t_s),
                min_energy_wh: min_energy,
                min_energy_time_s,
                violation: None,
                flown,
            };
        }
    }
    Replay {
        end: at,
        totals,
        goal_entries_s: entries,
        completion_s: None,
        min_energy_wh: min_energy,
        min_energy_time_s,
        violation: None,
        flown,
    }
}

/// The state of the tour `segments` at `t_s` [s], flown from `start` by the
/// same dynamics as [`replay_tour`] and [`sample_tour`]: at a sub-step
/// boundary (a `trajectory.csv` row) it is that boundary's state and energy,
/// bit for bit; between two boundaries, the boundary before `t_s` flown on for
/// the rest of the time under the control in force (one sub-step of its own,
/// so the position and attitude are exact and the energy is the model's for
/// that stretch). `Err` with the segment's index and what it violates if the
/// replay stops at a violation before `t_s` (clearance in the planner's map,
/// the ceiling or the pitch bound; energy is not bounded here). A `t_s` after
/// the last segment gives the tour's end.
pub fn state_at(
    model: &FlightModel,
    env: &dyn Environment,
    start: &EdgeStart,
    segments: &[Segment],
    t_s: f64,
) -> Result<EdgeStart, (usize, EdgeViolation)> {
    /// Boundaries closer than this to `t_s` [s] are taken as at it.
    const SAME_INSTANT_S: f64 = 1e-9;
    let mut at = *start;
    for (i, seg) in segments.iter().enumerate() {
        let seg_end = at.t_s + seg.duration_s;
        if seg_end < t_s - SAME_INSTANT_S {
            let e = fly_edge(
                model,
                env,
                &at,
                &seg.control,
                seg.duration_s,
                f64::NEG_INFINITY,
                &mut |_| false,
            );
            if let Some(v) = e.violation {
                return Err((i, v));
            }
            at = EdgeStart {
                state: e.end,
                energy_wh: e.energy_wh,
                t_s: e.t_end_s,
            };
            continue;
        }
        // The segment holding t_s: its last boundary at or before t_s.
        let mut before = at;
        let e = fly_edge(
            model,
            env,
            &at,
            &seg.control,
            seg.duration_s,
            f64::NEG_INFINITY,
            &mut |b| {
                if b.t_s <= t_s + SAME_INSTANT_S {
                    before = EdgeStart {
                        state: b.state,
                        energy_wh: b.energy_wh,
                        t_s: b.t_s,
                    };
                }
                b.t_s >= t_s - SAME_INSTANT_S
            },
        );
        if let Some(v) = e.violation {
            if e.t_end_s < t_s - SAME_INSTANT_S {
                return Err((i, v));
            }
        }
        if (before.t_s - t_s).abs() <= SAME_INSTANT_S {
            return Ok(before);
        }
        let rest = fly_edge(
            model,
            env,
            &before,
            &seg.control,
            t_s - before.t_s,
            f64::NEG_INFINITY,
            &mut |_| false,
        );
        if let Some(v) = rest.violation {
            return Err((i, v));
        }
        return Ok(EdgeStart {
            state: rest.end,
            energy_wh: rest.energy_wh,
            t_s,
        });
    }
    Ok(at)
}

/// Start time [s] of the next segment after `flown`.
fn flown_start(flown: &[Segment], start: &EdgeStart) -> f64 {
    start.t_s + flown.iter().map(|s| s.duration_s).sum::<f64>()
}

/// The segments of the tour the chained trees found: for each leg the
/// controls along the path from its root to its goal vertex, δ each.
pub fn tour_segments_from_trees(trees: &ChainedTrees, delta_s: f64) -> Vec<Segment> {
    let mut segs = Vec::new();
    for leg in &trees.legs {
        let Some(g) = leg.goal_vertex else { break };
        let path = leg.tree.path_to(g);
        for &v in path.iter().skip(1) {
            segs.push(Segment {
                control: leg.tree.vertices[v as usize].control,
                duration_s: delta_s,
            });
        }
    }
    segs
}

/// Samples of a flown tour at its start and every sub-step boundary (every
/// second for integral durations): the rows of `trajectory.csv`. Each row
/// carries the control and the powers of the sub-step that *starts* there
/// (the last row repeats the last sub-step's).
pub fn sample_tour(
    model: &FlightModel,
    env: &dyn Environment,
    start: &EdgeStart,
    segments: &[Segment],
) -> Vec<(Sample, SubstepPowers)> {
    let mut boundaries: Vec<(Boundary, Control)> = Vec::new();
    let world = ReplayWorld {
        model,
        env,
        goals: &[],
        energy_floor_wh: f64::NEG_INFINITY,
    };
    replay_tour(&world, 0, start, segments, &mut |b, c| {
        boundaries.push((*b, *c))
    });
    let mut out = Vec::with_capacity(boundaries.len());
    for (k, (b, c)) in boundaries.iter().enumerate() {
        // Powers and control of the sub-step starting here are those reported at the next boundary.
        let (powers, control) = match boundaries.get(k + 1) {
            Some((nb, nc)) => (
                nb.powers.expect("boundaries after the start carry powers"),
                *nc,
            ),
            None => (
                b.powers.unwrap_or(SubstepPowers {
                    solar_w: 0.0,
                    motor_w: 0.0,
                    lit: false,
                }),
                *c,
            ),
        };
        out.push((
            Sample {
                t_s: b.t_s,
                state: b.state,
                control,
                energy_wh: b.energy_wh,
            },
            powers,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_bits_tell_tours_apart_by_the_last_bit_of_any_field() {
        let tour = |mu: f64, phi: f64, d: f64| {
            vec![
                Segment {
                    control: Control {
                        mu_rad_s: 0.0,
                        phi_rad: 0.05,
                    },
                    duration_s: 120.0,
                },
                Segment {
                    control: Control {
                        mu_rad_s: mu,
                        phi_rad: phi,
                    },
                    duration_s: d,
                },
            ]
        };
        let a = segment_bits(&tour(1e-4, -0.05, 37.5));
        assert_eq!(a, segment_bits(&tour(1e-4, -0.05, 37.5)));
        let next = |x: f64| f64::from_bits(x.to_bits() + 1);
        assert_ne!(a, segment_bits(&tour(next(1e-4), -0.05, 37.5)));
        assert_ne!(a, segment_bits(&tour(1e-4, next(-0.05), 37.5)));
        assert_ne!(a, segment_bits(&tour(1e-4, -0.05, next(37.5))));
        assert_ne!(a, segment_bits(&tour(1e-4, -0.05, 37.5)[..1]));
    }
}
