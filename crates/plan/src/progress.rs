//! How far the trees have got, for a progress display: per tree
//! (Algorithm 1 and Algorithm 2, which grow side by side), the leg being
//! grown, the number of legs and the samples drawn in that leg. The trees
//! only write these counters (relaxed atomic stores, once per iteration), so
//! a display reading them from another thread changes nothing they compute.
//!
//! A [`crate::termination::Termination`] carries a `&'static TreeProgress`
//! ([`crate::termination::Termination::reporting_to`]) to the trees it stops.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::algorithm::Algorithm;

/// The counters of one tree chain.
#[derive(Debug, Default)]
struct ChainCounters {
    /// Leg being grown (0-based).
    leg: AtomicU64,
    /// Legs of the chain (0 before the chain starts).
    legs: AtomicU64,
    /// Samples drawn in this leg.
    samples: AtomicU64,
    /// Samples per tree K.
    k: AtomicU64,
}

impl ChainCounters {
    const fn new() -> Self {
        ChainCounters {
            leg: AtomicU64::new(0),
            legs: AtomicU64::new(0),
            samples: AtomicU64::new(0),
            k: AtomicU64::new(0),
        }
    }
}

/// How far Algorithm 1's and Algorithm 2's tree chains have got.
#[derive(Debug, Default)]
pub struct TreeProgress {
    chains: [ChainCounters; 2],
}

/// What a display shows of one chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChainProgress {
    /// Leg being grown (0-based).
    pub leg: u64,
    /// Legs of the chain (0: not started).
    pub legs: u64,
    /// Samples drawn in the current leg.
    pub samples: u64,
    /// Samples per tree K.
    pub k: u64,
}

impl ChainProgress {
    /// The share of the chain's samples drawn, in [0, 1] (0 before it starts).
    pub fn fraction(&self) -> f64 {
        let total = self.legs * self.k;
        if total == 0 {
            return 0.0;
        }
        ((self.leg * self.k + self.samples.min(self.k)) as f64 / total as f64).min(1.0)
    }
}

impl TreeProgress {
    /// Counters at zero.
    pub const fn new() -> Self {
        TreeProgress {
            chains: [ChainCounters::new(), ChainCounters::new()],
        }
    }

    fn chain(&self, algorithm: Algorithm) -> &ChainCounters {
        match algorithm {
            Algorithm::Rrt => &self.chains[0],
            Algorithm::EnergyRrtStar => &self.chains[1],
        }
    }

    /// A chain of `algorithm` starts leg `leg` of `legs`, with K = `k`.
    pub fn start_leg(&self, algorithm: Algorithm, leg: usize, legs: usize, k: u64) {
        let c = self.chain(algorithm);
        c.samples.store(0, Ordering::Relaxed);
        c.k.store(k, Ordering::Relaxed);
        c.leg.store(leg as u64, Ordering::Relaxed);
        c.legs.store(legs as u64, Ordering::Relaxed);
    }

    /// The current leg of `algorithm` has drawn `samples` samples.
    #[inline]
    pub fn samples_drawn(&self, algorithm: Algorithm, samples: u64) {
        self.chain(algorithm)
            .samples
            .store(samples, Ordering::Relaxed);
    }

    /// Where the chain of `algorithm` is.
    pub fn read(&self, algorithm: Algorithm) -> ChainProgress {
        let c = self.chain(algorithm);
        ChainProgress {
            leg: c.leg.load(Ordering::Relaxed),
            legs: c.legs.load(Ordering::Relaxed),
            samples: c.samples.load(Ordering::Relaxed),
            k: c.k.load(Ordering::Relaxed),
        }
    }
}

impl PartialEq for TreeProgress {
    /// The same counters (by identity: two displays' counters differ even at equal counts).
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self, other)
    }
}

impl Eq for TreeProgress {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fraction_counts_finished_legs_and_the_samples_of_the_current_one() {
        static P: TreeProgress = TreeProgress::new();
        assert_eq!(P.read(Algorithm::Rrt).fraction(), 0.0);
        // Leg 2 of 4 (0-based 1) at 250 of K = 1000: (1000 + 250) / 4000.
        P.start_leg(Algorithm::Rrt, 1, 4, 1000);
        P.samples_drawn(Algorithm::Rrt, 250);
        assert_eq!(P.read(Algorithm::Rrt).fraction(), 0.3125);
        assert_eq!(P.read(Algorithm::EnergyRrtStar).legs, 0);
        assert_eq!(P, P);
        assert_ne!(&P, &TreeProgress::new());
    }
}
