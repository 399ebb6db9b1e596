//! Flying a reference: the steering law closed around the canonical
//! dynamics ([`crate::flight::fly_edge`]), one control step at a
//! time. Each step's control is held for the step, so the tour is the list
//! of steps, and replaying it ([`crate::tour::replay_tour`]) reproduces this
//! flight exactly: the same function flies the same controls from the same
//! states. Goals are tracked in order as the replay tracks them.

use solar_uav_model::kinematics::{Control, State};

use crate::flight::{fly_edge, Boundary, EdgeStart, EdgeViolation};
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
    let mut f = Flying::new(problem, reference, opt);
    let max_steps = ((opt.horizon_s - f.at.t_s).max(0.0) / opt.step_s).ceil() as usize + 10;
    for step in 0..max_steps {
        if step % 256 == 0 && term.reached() {
            return f.stop(Failure::Stopped);
        }
        if f.at.t_s >= opt.horizon_s {
            return f.stop(Failure::Horizon);
        }
        let st = f.at.state;
        if f.loitering.is_none() {
            f.track(&st);
        }
        if let Some(missed) = f.missed(&st) {
            return f.stop(missed);
        }
        let (phi, dt, u) = f.bank_and_step(&st);
        // The altitude reference half a step ahead.
        let r = reference.profile.at(u + 0.5 * f.v * dt);
        let c = control(phi, pitch_rate(&st, r, dt, &opt.gains, &opt.limits));
        match f.step(problem, c, dt, u) {
            Ok(false) => {}
            Ok(true) => {
                let t = f.at.t_s;
                return f.finish(Some(t), None);
            }
            Err(failure) => return f.stop(failure),
        }
    }
    f.stop(Failure::Horizon)
}

/// A loiter being flown.
#[derive(Debug, Clone, Copy)]
struct Circling {
    /// Time left [s].
    left_s: f64,
    /// Bank [rad].
    phi_rad: f64,
    /// Reference travel at its start [m].
    u0_m: f64,
    /// Time at its start [s].
    t0_s: f64,
}

/// A flight under way.
struct Flying<'r> {
    reference: &'r Reference,
    /// The wind the steering law corrects for.
    wind: Option<&'r dyn solar_uav_world::weather::WindField>,
    opt: &'r FlyOptions,
    /// V [m/s].
    v: f64,
    /// Length of the reference path [m].
    path_len: f64,
    /// The end of the last step.
    at: EdgeStart,
    /// Goals entered so far: the index of the next one.
    next_goal: usize,
    /// Progress along the path [m].
    s: f64,
    /// Loiters begun so far.
    loiter_idx: usize,
    loitering: Option<Circling>,
    segments: Vec<Segment>,
    trace: Vec<TracePoint>,
}

impl<'r> Flying<'r> {
    fn new(problem: &'r MissionProblem<'_>, reference: &'r Reference, opt: &'r FlyOptions) -> Self {
        Flying {
            reference,
            wind: problem.model.wind.as_deref(),
            opt,
            v: problem.model.physics.airframe.speed_m_s,
            path_len: reference.path.length_m(),
            at: problem.initial,
            next_goal: 0,
            s: 0.0,
            loiter_idx: 0,
            loitering: None,
            segments: Vec::new(),
            trace: Vec::new(),
        }
    }

    /// Progress: the nearest path point ahead of the last one; the next
    /// loiter begins once it is reached.
    fn track(&mut self, st: &State) {
        let s = self.s;
        let pr = self.reference.path.project(
            [st.x_m, st.y_m],
            s - 30.0,
            s + 2.0 * self.v * self.opt.step_s + 150.0,
        );
        self.s = pr.s_m.max(s);
        if let Some(l) = self.reference.loiters.get(self.loiter_idx) {
            if self.s >= l.s_m {
                self.loitering = Some(Circling {
                    left_s: l.duration_s(self.v),
                    phi_rad: l.phi_rad,
                    u0_m: self.reference.u_at_s(l.s_m),
                    t0_s: self.at.t_s,
                });
                self.loiter_idx += 1;
            }
        }
    }

    /// The next goal, if the progress has passed its touching point by
    /// more than `miss_after_m` outside a loiter.
    fn missed(&self, st: &State) -> Option<Failure> {
        let t = self.reference.touches.get(self.next_goal)?;
        (self.loitering.is_none() && self.s > t.s_m + self.opt.miss_after_m).then_some(
            Failure::Missed {
                goal: self.next_goal,
                state: *st,
            },
        )
    }

    /// The next step's bank [rad], duration [s] and reference travel at its
    /// start [m]: the loiter's bank until it ends, else the lateral law.
    fn bank_and_step(&self, st: &State) -> (f64, f64, f64) {
        let (v, opt) = (self.v, self.opt);
        if let Some(c) = self.loitering {
            let dt = opt.step_s.min(c.left_s);
            return (c.phi_rad, dt, c.u0_m + v * (self.at.t_s - c.t0_s));
        }
        let (path, s) = (&self.reference.path, self.s);
        let ahead = (s + 0.5 * v * opt.step_s).min(self.path_len.max(s));
        let (_, _, kappa) = path.at(ahead);
        let pr = path.project([st.x_m, st.y_m], s - 1.0, s + 1.0);
        let wind = self.wind.map_or([0.0; 2], |w| {
            let [e, n, _] = w.wind_enu_m_s(st.x_m, st.y_m, st.z_m, self.at.t_s);
            [e, n]
        });
        let phi = bank(st, &pr, kappa, wind, &opt.gains, &opt.limits);
        (phi, opt.step_s, self.reference.u_at_s(s))
    }

    /// Flies control `c` for `dt` [s] from reference travel `u` [m]:
    /// `Ok(true)` once the last goal is entered.
    fn step(
        &mut self,
        problem: &MissionProblem<'_>,
        c: Control,
        dt: f64,
        u: f64,
    ) -> Result<bool, Failure> {
        let goals = &problem.goals;
        let next_goal = &mut self.next_goal;
        let mut done = false;
        let mut observe = |b: &Boundary| {
            while *next_goal < goals.len()
                && goals[*next_goal].contains(b.state.x_m, b.state.y_m, b.state.z_m)
            {
                *next_goal += 1;
            }
            done = *next_goal == goals.len() && !goals.is_empty();
            done
        };
        let floor = problem.settings.energy_floor_wh;
        let e = fly_edge(
            problem.model,
            problem.env,
            &self.at,
            &c,
            dt,
            floor,
            &mut observe,
        );
        self.segments.push(Segment {
            control: c,
            duration_s: dt,
        });
        self.at = EdgeStart {
            state: e.end,
            energy_wh: e.energy_wh,
            t_s: e.t_end_s,
        };
        if let Some(l) = self.loitering {
            let left_s = l.left_s - dt;
            self.loitering = (left_s > 1e-9).then_some(Circling { left_s, ..l });
        }
        self.trace.push(TracePoint {
            t_s: self.at.t_s,
            state: self.at.state,
            energy_wh: self.at.energy_wh,
            s_m: self.s,
            u_m: u + self.v * dt,
            loitering: self.loitering.is_some(),
        });
        match e.violation {
            Some(violation) => Err(Failure::Violation {
                violation,
                state: self.at.state,
                s_m: self.s,
            }),
            None => Ok(done),
        }
    }

    fn stop(self, failure: Failure) -> Flight {
        self.finish(None, Some(failure))
    }

    fn finish(self, completion_s: Option<f64>, failure: Option<Failure>) -> Flight {
        Flight {
            segments: self.segments,
            completion_s,
            failure,
            trace: self.trace,
            entered: self.next_goal,
        }
    }
}
