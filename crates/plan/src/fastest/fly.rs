//! Flying a reference: the steering law closed around the canonical
//! dynamics ([`crate::flight::fly_edge_observed`]), one control step at a
//! time. Each step's control is held for the step, so the tour is the list
//! of steps, and replaying it ([`crate::tour::replay_tour`]) reproduces this
//! flight exactly: the same function flies the same controls from the same
//! states. Goals are tracked in order as the replay tracks them.

use solar_uav_model::kinematics::State;

use crate::flight::{fly_edge_observed, Boundary, EdgeStart, EdgeViolation};
use crate::planner::MissionProblem;
use crate::termination::Termination;
use crate::tour::Segment;

use super::reference::Reference;
use super::steer::{bank, control, pitch_rate, Gains, Limits};

/// How the flight is stepped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlyOptions {
    /// Control period [s].
    pub step_s: f64,
    /// Gains of the steering law.
    pub gains: Gains,
    /// Limits it keeps.
    pub limits: Limits,
    /// A goal counts as missed once the progress is this far past its touching point [m].
    pub miss_after_m: f64,
    /// No flight beyond this time [s after the start].
    pub horizon_s: f64,
}

/// One step's end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracePoint {
    /// Time [s].
    pub t_s: f64,
    /// State.
    pub state: State,
    /// Energy [Wh].
    pub energy_wh: f64,
    /// Progress along the path [m].
    pub s_m: f64,
    /// Reference travel [m].
    pub u_m: f64,
    /// True inside a loiter.
    pub loitering: bool,
}

/// Why a flight stopped short of completion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// A constraint of the dynamics, at the state where it happened.
    Violation {
        /// Which.
        violation: EdgeViolation,
        /// State at the end of the failing step.
        state: State,
        /// Progress then [m].
        s_m: f64,
    },
    /// The progress passed goal `goal`'s touching point without entering it.
    Missed {
        /// Goal index.
        goal: usize,
        /// State then.
        state: State,
    },
    /// The horizon was reached.
    Horizon,
    /// The termination condition was reached.
    Stopped,
}

/// A flight.
#[derive(Debug, Clone)]
pub struct Flight {
    /// The steps flown.
    pub segments: Vec<Segment>,
    /// Time the last goal was entered [s], if it was.
    pub completion_s: Option<f64>,
    /// Why it stopped, if not complete.
    pub failure: Option<Failure>,
    /// The end of every step.
    pub trace: Vec<TracePoint>,
    /// Goals entered.
    pub entered: usize,
}

/// Flies `reference` from the problem's initial state.
pub fn fly(
    problem: &MissionProblem<'_>,
    reference: &Reference,
    opt: &FlyOptions,
    term: &Termination,
) -> Flight {
    let model = problem.model;
    let env = problem.env;
    let goals = &problem.goals;
    let floor = problem.settings.energy_floor_wh;
    let v = model.airframe.speed_m_s;
    let mut at: EdgeStart = problem.initial;
    let mut next_goal = 0usize;
    let mut segments = Vec::new();
    let mut trace = Vec::new();
    let mut s = 0.0f64;
    let mut loiter_idx = 0usize;
    // (remaining time [s], bank, u at its start, time at its start)
    let mut loitering: Option<(f64, f64, f64, f64)> = None;
    let path_len = reference.path.length_m();
    let max_steps = ((opt.horizon_s - at.t_s).max(0.0) / opt.step_s).ceil() as usize + 10;
    for step in 0..max_steps {
        if step % 256 == 0 && term.reached() {
            return finish(segments, None, Some(Failure::Stopped), trace, next_goal);
        }
        if at.t_s >= opt.horizon_s {
            return finish(segments, None, Some(Failure::Horizon), trace, next_goal);
        }
        let st = at.state;
        // Progress: the nearest path point ahead of the last one.
        if loitering.is_none() {
            let pr = reference.path.project(
                [st.x_m, st.y_m],
                s - 30.0,
                s + 2.0 * v * opt.step_s + 150.0,
            );
            s = pr.s_m.max(s);
            if let Some(l) = reference.loiters.get(loiter_idx) {
                if s >= l.s_m {
                    loitering = Some((l.duration_s(v), l.phi_rad, reference.u_at_s(l.s_m), at.t_s));
                    loiter_idx += 1;
                }
            }
        }
        // Missed goals.
        if let Some(t) = reference.touches.get(next_goal) {
            if loitering.is_none() && s > t.s_m + opt.miss_after_m {
                return finish(
                    segments,
                    None,
                    Some(Failure::Missed {
                        goal: next_goal,
                        state: st,
                    }),
                    trace,
                    next_goal,
                );
            }
        }
        let (phi, dt, u) = match loitering {
            Some((left, phi, u0, t0)) => {
                let dt = opt.step_s.min(left);
                (phi, dt, u0 + v * (at.t_s - t0))
            }
            None => {
                let ahead = (s + 0.5 * v * opt.step_s).min(path_len.max(s));
                let (_, _, kappa) = reference.path.at(ahead);
                let pr = reference.path.project([st.x_m, st.y_m], s - 1.0, s + 1.0);
                let phi = bank(
                    st.psi_rad,
                    st.theta_rad,
                    pr.psi_rad,
                    kappa,
                    pr.lateral_m,
                    &opt.gains,
                    &opt.limits,
                );
                (phi, opt.step_s, reference.u_at_s(s))
            }
        };
        // The altitude reference half a step ahead.
        let r = reference.profile.at(u + 0.5 * v * dt);
        let mu = pitch_rate(&st, r, dt, &opt.gains, &opt.limits);
        let c = control(phi, mu);
        let mut done = false;
        let mut observe = |b: &Boundary| {
            while next_goal < goals.len()
                && goals[next_goal].contains(b.state.x_m, b.state.y_m, b.state.z_m)
            {
                next_goal += 1;
            }
            done = next_goal == goals.len() && !goals.is_empty();
            done
        };
        let e = fly_edge_observed(model, env, &at, &c, dt, floor, &mut observe);
        segments.push(Segment {
            control: c,
            duration_s: dt,
        });
        at = EdgeStart {
            state: e.end,
            energy_wh: e.energy_wh,
            t_s: e.t_end_s,
        };
        if let Some((left, phi, u0, t0)) = loitering {
            let left = left - dt;
            loitering = if left > 1e-9 {
                Some((left, phi, u0, t0))
            } else {
                None
            };
        }
        trace.push(TracePoint {
            t_s: at.t_s,
            state: at.state,
            energy_wh: at.energy_wh,
            s_m: s,
            u_m: u + v * dt,
            loitering: loitering.is_some(),
        });
        if let Some(violation) = e.violation {
            return finish(
                segments,
                None,
                Some(Failure::Violation {
                    violation,
                    state: at.state,
                    s_m: s,
                }),
                trace,
                next_goal,
            );
        }
        if done {
            return finish(segments, Some(at.t_s), None, trace, next_goal);
        }
    }
    finish(segments, None, Some(Failure::Horizon), trace, next_goal)
}

fn finish(
    segments: Vec<Segment>,
    completion_s: Option<f64>,
    failure: Option<Failure>,
    trace: Vec<TracePoint>,
    entered: usize,
) -> Flight {
    Flight {
        segments,
        completion_s,
        failure,
        trace,
        entered,
    }
}
