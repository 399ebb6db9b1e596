//! The progress line of `solar-uav plan` on standard error, when it is a
//! terminal and `--quiet` is not given: for each tree chain that runs, the
//! leg and the samples drawn in it, the time elapsed and, once it can be
//! estimated, the time left of the trees.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use solar_uav_plan::progress::{ChainProgress, TreeProgress};
use solar_uav_plan::termination::Termination;
use solar_uav_plan::trees::Algorithm;
use solar_uav_plan::{Method, MethodSet};

/// The counters the trees of this process write.
static TREES: TreeProgress = TreeProgress::new();

/// Steps of the bar: the trees' share of samples drawn, in thousandths.
const STEPS: u64 = 1000;

const TEMPLATE_NO_ETA: &str = "{elapsed_precise} [{bar:30}] {msg}";
const TEMPLATE_ETA: &str = "{elapsed_precise} [{bar:30}] {msg}, trees done in about {eta}";

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
}

/// The tree chains `methods` grow: Algorithm 1 for `rrt`, Algorithm 2 for
/// `rrt_star` or `shortened`.
fn chains(methods: &MethodSet) -> Vec<(Algorithm, Method)> {
    let mut c = Vec::new();
    if methods.contains(Method::Rrt) {
        c.push((Algorithm::Rrt, Method::Rrt));
    }
    if methods.contains(Method::RrtStar) || methods.contains(Method::Shortened) {
        c.push((Algorithm::EnergyRrtStar, Method::RrtStar));
    }
    c
}

/// One chain as the line shows it: `rrt leg 2/4, 1200/5000 samples`.
pub fn chain_text(method: Method, p: &ChainProgress) -> String {
    if p.legs == 0 {
        return format!("{} waiting", method.name());
    }
    if p.fraction() >= 1.0 {
        return format!("{} done", method.name());
    }
    format!(
        "{} leg {}/{}, {}/{} samples",
        method.name(),
        p.leg + 1,
        p.legs,
        p.samples,
        p.k
    )
}

/// Runs `plan` (the methods, given the termination to use) with the progress
/// line; without a terminal or with `quiet`, just runs it.
pub fn with_plan_progress<T>(
    quiet: bool,
    methods: &MethodSet,
    term: Termination,
    plan: impl FnOnce(&Termination) -> T,
) -> T {
    if quiet || !std::io::stderr().is_terminal() {
        return plan(&term);
    }
    let bar = ProgressBar::with_draw_target(Some(STEPS), ProgressDrawTarget::stderr());
    bar.set_style(style(TEMPLATE_NO_ETA));
    let chains = chains(methods);
    let fastest = methods.contains(Method::Fastest);
    let finished = AtomicBool::new(false);
    let result = std::thread::scope(|scope| {
        scope.spawn(|| {
            let mut eta_shown = false;
            while !finished.load(Ordering::Relaxed) {
                let progress: Vec<(Method, ChainProgress)> =
                    chains.iter().map(|&(a, m)| (m, TREES.read(a))).collect();
                let fraction = if progress.is_empty() {
                    0.0
                } else {
                    progress.iter().map(|(_, p)| p.fraction()).sum::<f64>() / progress.len() as f64
                };
                let mut parts: Vec<String> =
                    progress.iter().map(|(m, p)| chain_text(*m, p)).collect();
                if fastest && parts.is_empty() {
                    parts.push(format!("{} planning", Method::Fastest.name()));
                }
                if !eta_shown && fraction > 0.0 && !chains.is_empty() {
                    bar.set_style(style(TEMPLATE_ETA));
                    eta_shown = true;
                }
                bar.set_message(parts.join(" · "));
                bar.set_position((fraction * STEPS as f64) as u64);
                std::thread::sleep(Duration::from_millis(100));
            }
        });
        let r = plan(&term.reporting_to(&TREES));
        finished.store(true, Ordering::Relaxed);
        r
    });
    bar.finish_and_clear();
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_reads_as_its_leg_and_samples() {
        let p = ChainProgress {
            leg: 1,
            legs: 4,
            samples: 1200,
            k: 5000,
        };
        assert_eq!(
            chain_text(Method::Rrt, &p),
            "rrt leg 2/4, 1200/5000 samples"
        );
        let waiting = ChainProgress { legs: 0, ..p };
        assert_eq!(chain_text(Method::RrtStar, &waiting), "rrt_star waiting");
        let done = ChainProgress {
            leg: 3,
            samples: 5000,
            ..p
        };
        assert_eq!(chain_text(Method::Rrt, &done), "rrt done");
    }

    #[test]
    fn the_chains_shown_are_those_the_methods_grow() {
        let all = MethodSet::all();
        assert_eq!(chains(&all).len(), 2);
        let only = MethodSet::parse("fastest").unwrap();
        assert!(chains(&only).is_empty());
        let star = MethodSet::parse("rrt_star,shortened").unwrap();
        assert_eq!(chains(&star), [(Algorithm::EnergyRrtStar, Method::RrtStar)]);
    }

    #[test]
    fn both_templates_parse() {
        for t in [TEMPLATE_NO_ETA, TEMPLATE_ETA] {
            assert!(ProgressStyle::with_template(t).is_ok(), "{t}");
        }
    }
}
