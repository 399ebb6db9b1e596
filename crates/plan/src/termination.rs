//! When the trees stop sampling early: a wall-clock deadline
//! (`solar-uav plan --time-limit`). Without one ([`Termination::never`]) every
//! tree draws all K samples and the results are deterministic; with one, a
//! tree stops at the first iteration that starts after its deadline, so the
//! result depends on the machine's speed once the limit is reached.
//!
//! Chained trees share the time left: the tree of leg i of n has a soft
//! deadline `now + (deadline − now) / (n − i)`, after which it stops as soon
//! as it has entered its goal, so an early leg cannot use up the time of the
//! later ones; a leg that has not entered its goal yet goes on to the hard
//! deadline (without a goal entry there is no tour at all), and a leg that
//! finishes its K samples early leaves its time to the legs after it.

use std::time::{Duration, Instant};

use crate::algorithm::Algorithm;
use crate::progress::TreeProgress;

/// A termination condition checked once per tree iteration; it also tells
/// a progress display, if it has one, how far the trees have got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Termination {
    deadline: Option<Instant>,
    soft: Option<Instant>,
    /// The deadline of the work after the trees (Algorithm 3), if any.
    after_trees: Option<Instant>,
    progress: Option<&'static TreeProgress>,
}

impl Termination {
    /// No deadline: all K samples.
    pub const fn never() -> Self {
        Termination {
            deadline: None,
            soft: None,
            after_trees: None,
            progress: None,
        }
    }

    /// Stop at `deadline`.
    pub fn at(deadline: Instant) -> Self {
        Termination {
            deadline: Some(deadline),
            soft: Some(deadline),
            after_trees: Some(deadline),
            progress: None,
        }
    }

    /// The same condition for the trees, with the work after them
    /// (Algorithm 3's replacements) stopping at `deadline` instead (no
    /// earlier than the trees' own deadline).
    pub fn then_until(self, deadline: Instant) -> Self {
        Termination {
            after_trees: Some(self.deadline.map_or(deadline, |d| d.max(deadline))),
            ..self
        }
    }

    /// The condition for the work after the trees: its own deadline (the
    /// trees' unless [`Termination::then_until`] set another; none without one).
    pub fn after_trees(&self) -> Self {
        Termination {
            deadline: self.after_trees,
            soft: self.after_trees,
            after_trees: self.after_trees,
            progress: None,
        }
    }

    /// The same condition, with the trees' progress written to `progress`
    /// (which changes nothing they compute).
    pub fn reporting_to(self, progress: &'static TreeProgress) -> Self {
        Termination {
            progress: Some(progress),
            ..self
        }
    }

    /// A chain of `algorithm` starts leg `leg` of `legs` with K = `k`.
    #[inline]
    pub fn note_leg(&self, algorithm: Algorithm, leg: usize, legs: usize, k: u64) {
        if let Some(p) = self.progress {
            p.start_leg(algorithm, leg, legs, k);
        }
    }

    /// The current leg of `algorithm` has drawn `samples` samples.
    #[inline]
    pub fn note_samples(&self, algorithm: Algorithm, samples: u64) {
        if let Some(p) = self.progress {
            p.samples_drawn(algorithm, samples);
        }
    }

    /// Stop `limit` from now.
    pub fn after(limit: Duration) -> Self {
        Self::at(Instant::now() + limit)
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// The soft deadline of this share (the deadline itself unless shared).
    pub fn soft_deadline(&self) -> Option<Instant> {
        self.soft
    }

    /// True once the (hard) deadline has passed (never without one).
    #[inline]
    pub fn reached(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether a tree should stop now: the deadline has passed, or its soft
    /// deadline has and it has `entered` its goal.
    #[inline]
    pub fn should_stop(&self, entered: bool) -> bool {
        match (self.deadline, self.soft) {
            (Some(hard), Some(soft)) => {
                let now = Instant::now();
                now >= hard || (entered && now >= soft)
            }
            _ => false,
        }
    }

    /// The first of `parts` equal shares of the time left: the soft deadline
    /// becomes `(deadline − now) / parts` from now; the deadline is kept
    /// (`parts` ≥ 1; no deadline stays none).
    pub fn share(&self, parts: usize) -> Self {
        match self.deadline {
            None => *self,
            Some(d) => {
                let now = Instant::now();
                let left = d.saturating_duration_since(now);
                Termination {
                    deadline: Some(d),
                    soft: Some(now + left / parts.max(1) as u32),
                    after_trees: self.after_trees,
                    progress: self.progress,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn never_is_never_reached_and_a_past_deadline_is() {
        assert!(!Termination::never().reached());
        assert!(!Termination::never().share(3).reached());
        assert!(Termination::at(Instant::now()).reached());
        assert!(!Termination::after(Duration::from_secs(3600)).reached());
    }

    #[test]
    fn a_share_ends_no_later_than_the_whole_and_keeps_its_deadline() {
        let whole = Termination::after(Duration::from_secs(100));
        let third = whole.share(3);
        let w = whole.deadline().unwrap();
        let t = third.soft_deadline().unwrap();
        assert_eq!(third.deadline(), Some(w));
        assert!(t <= w);
        // A third of ≤ 100 s from now: at most 34 s away.
        assert!(t <= Instant::now() + Duration::from_secs(34));
        assert!(whole.share(1).soft_deadline().unwrap() <= w);
        assert!(whole.share(0).soft_deadline().unwrap() <= w);
    }

    #[test]
    fn past_its_share_a_tree_stops_only_once_it_has_entered_its_goal() {
        let share = Termination::after(Duration::from_secs(3600)).share(1_000_000_000);
        // The share (3.6 µs) is over at once; the deadline is an hour away.
        std::thread::sleep(Duration::from_millis(1));
        assert!(share.should_stop(true));
        assert!(!share.should_stop(false));
        let over = Termination::at(Instant::now()).share(2);
        assert!(over.should_stop(false) && over.should_stop(true));
        assert!(!Termination::never().should_stop(true));
    }
}
