//! `solar-uav plan` shows its progress on standard error when that is a
//! terminal (here a pseudo-terminal made by util-linux's `script`), and
//! nothing with `--quiet` or when standard error is a pipe.

mod common;

use std::process::Command;

use common::{plan, scratch, small_scenario, stderr};

/// Runs `command` under `script`, on a pseudo-terminal; returns what it printed there.
fn on_a_terminal(command: &str) -> String {
    let o = Command::new("script")
        .args(["-qec", command, "/dev/null"])
        .output()
        .expect("util-linux's script runs (Debian's bsdutils, an essential package)");
    assert!(
        o.status.success(),
        "{command}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn plan_shows_the_legs_and_samples_of_each_tree_on_a_terminal_and_nothing_with_quiet() {
    let dir = scratch("plan-progress", "terminal");
    let scenario = small_scenario(&dir);
    let bin = env!("CARGO_BIN_EXE_solar-uav");
    // K = 3000 keeps the trees busy for about a second, some ten updates of the line.
    let command = |more: &str| {
        format!(
            "{bin} plan {} --out {} --no-report --k 3000 --methods rrt,rrt_star{more}",
            scenario.display(),
            dir.join("out").display()
        )
    };
    let shown = on_a_terminal(&command(""));
    assert!(
        shown.contains("rrt leg ") && shown.contains("/3000 samples"),
        "no progress line:\n{shown}"
    );
    assert!(shown.contains("rrt_star "), "{shown}");
    let quiet = on_a_terminal(&command(" --quiet"));
    assert!(
        !quiet.contains("samples"),
        "--quiet showed progress:\n{quiet}"
    );
    // Not a terminal: standard error holds only what the run says at its end.
    let o = plan(
        &scenario,
        &dir.join("piped"),
        &["--no-report", "--k", "3000"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("samples"), "{}", stderr(&o));
}
