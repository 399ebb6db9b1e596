//! Running the methods a run asks for ([`MethodSet`]) on one problem: the
//! paper's trees and `fastest`, side by side.

use crate::fastest::{plan_fastest_with, FastestSettings};
use crate::method::{Method, MethodSet};
use crate::planner::{no_slower_than, AlgorithmRun, MissionProblem};
use crate::termination::Termination;
use crate::trees::Algorithm;

impl MissionProblem<'_> {
    /// The runs of the methods of `methods`, in their order. Algorithms 1 and
    /// 2 run on two threads at once when both are asked for (each is
    /// sequential, so the results do not depend on it); Algorithm 3 follows
    /// Algorithm 2, whose trees it shortens; `fastest` runs on a thread of its
    /// own and is then never slower than the trees run beside it
    /// ([`no_slower_than`]; without any tree method it falls back on the trees
    /// itself where it finds no tour). The trees stop sampling once `term` is
    /// reached.
    pub fn run_methods(
        &self,
        methods: &MethodSet,
        term: &Termination,
    ) -> Vec<(Method, AlgorithmRun)> {
        let want = |m| methods.contains(m);
        let tree_methods = [Method::Rrt, Method::RrtStar, Method::Shortened];
        // fastest falls back on the trees itself only where they do not run here.
        let fastest_settings = FastestSettings {
            fallback_to_trees: !tree_methods.iter().any(|&m| want(m)),
            ..FastestSettings::default()
        };
        let (rrt, star, fastest) = std::thread::scope(|scope| {
            let one =
                want(Method::Rrt).then(|| scope.spawn(|| self.run_trees(Algorithm::Rrt, term)));
            let four = want(Method::Fastest)
                .then(|| scope.spawn(|| plan_fastest_with(self, term, &fastest_settings)));
            let two = want(Method::RrtStar).then(|| self.run_trees(Algorithm::EnergyRrtStar, term));
            (
                one.map(|h| h.join().expect("Algorithm 1 does not panic").0),
                two,
                four.map(|h| h.join().expect("fastest does not panic")),
            )
        });
        let shortened = match (&star, want(Method::Shortened)) {
            (Some((run, trees)), true) => Some(self.shorten(run, trees, &term.after_trees())),
            _ => None,
        };
        let mut runs = Vec::new();
        if let Some(r) = rrt {
            runs.push((Method::Rrt, r));
        }
        if let Some((r, _)) = star {
            runs.push((Method::RrtStar, r));
        }
        if let Some(r) = shortened {
            runs.push((Method::Shortened, r));
        }
        if let Some(f) = fastest {
            let trees: Vec<&AlgorithmRun> = runs.iter().map(|(_, r)| r).collect();
            let f = no_slower_than(f, &trees);
            runs.push((Method::Fastest, f));
        }
        runs
    }
}
