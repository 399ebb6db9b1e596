//! The README's walk-through ("A mission, start to finish"), run exactly as
//! written: launch window → plan at its best start → export → replan, each
//! `solar-uav …` line of its `sh` block in order in a scratch folder. It also
//! holds the README to what it says: the best start its comment names is
//! the one the launch window finds.

mod common;

use common::{bin, commands_under, read, read_summary, scratch, stderr, stdout};

#[test]
fn the_readmes_mission_walkthrough_runs_as_written_and_says_what_it_finds() {
    let readme = read(&common::workspace().join("README.md"));
    let commands = commands_under(&readme, "### A mission, start to finish");
    assert_eq!(commands.len(), 4, "{commands:?}");
    assert!(commands[0].starts_with("solar-uav launch-window"));
    let dir = scratch("readme", "walkthrough");
    let mut printed = Vec::new();
    for line in &commands {
        let args: Vec<&str> = line.split_whitespace().skip(1).collect();
        let o = bin().args(&args).current_dir(&dir).output().unwrap();
        assert!(o.status.success(), "{line}: {}\n{}", o.status, stderr(&o));
        printed.push(stdout(&o));
    }
    // The launch window's best start is the one the README's comment names and plans at.
    let best = printed[0]
        .lines()
        .find_map(|l| l.strip_prefix("best start: "))
        .expect("the launch window names its best start");
    let said = readme
        .lines()
        .find(|l| l.starts_with("solar-uav launch-window"))
        .and_then(|l| l.split("# best start: ").nth(1))
        .expect("the README's comment names the best start")
        .trim();
    assert!(
        best.starts_with(said),
        "the launch window found {best:?}, the README says {said}"
    );
    assert!(commands[1].contains(&format!("T{said}")), "{}", commands[1]);
    // plan at that start checked every method's tour.
    let summary = read_summary(&dir.join("mission"));
    assert!(summary["initial_state"]["start_time"]
        .as_str()
        .unwrap()
        .starts_with(&format!("2021-01-01T{said}")));
    assert_eq!(summary["algorithms"]["fastest"]["validated"], true);
    // export wrote a mission that ends with a return to launch (MAV_CMD 20).
    let waypoints = read(&dir.join("mission.waypoints"));
    assert!(waypoints.starts_with("QGC WPL 110"), "{waypoints}");
    let last = waypoints.lines().last().unwrap();
    assert_eq!(last.split('\t').nth(3), Some("20"), "{last}");
    // replan planned the rest from 20 minutes in: fewer sites, a checked tour.
    let rest = read_summary(&dir.join("mission-rp"));
    assert_eq!(rest["replan"]["at_s"], 1200.0, "{}", rest["replan"]);
    let (all, left) = (
        summary["sites"].as_array().unwrap().len(),
        rest["sites"].as_array().unwrap().len(),
    );
    assert!(left < all, "{left} of {all} sites left after 20 min");
    assert!(rest["algorithms"]
        .as_object()
        .unwrap()
        .values()
        .any(|a| a["validated"] == true));
}
