//! The README's real-terrain workflow ("Planning on your own DEM"), run
//! exactly as written: every `solar-uav …` line of its `sh` block, in order,
//! in a scratch folder that sees the repository's `examples/` (a `> FILE`
//! redirect writes the command's standard output to FILE). Guards the
//! workflow a new user starts from: a depot given as latitude/longitude once
//! made its first step exit 2 with a NaN depot.

mod common;

use common::{bin, commands_under, scratch, stderr, workspace};

#[test]
fn the_readmes_real_terrain_workflow_runs_as_written() {
    let readme = std::fs::read_to_string(workspace().join("README.md")).unwrap();
    let commands = commands_under(&readme, "### Planning on your own DEM");
    assert_eq!(commands.len(), 2, "{commands:?}");
    let dir = scratch("readme", "real-terrain");
    std::os::unix::fs::symlink(workspace().join("examples"), dir.join("examples")).unwrap();
    for line in &commands {
        let (command, redirect) = match line.split_once('>') {
            Some((c, file)) => (c.trim(), Some(file.trim())),
            None => (line.as_str(), None),
        };
        let args: Vec<&str> = command.split_whitespace().skip(1).collect();
        let o = bin().args(&args).current_dir(&dir).output().unwrap();
        assert!(o.status.success(), "{line}: {}\n{}", o.status, stderr(&o));
        if let Some(file) = redirect {
            std::fs::write(dir.join(file), &o.stdout).unwrap();
        }
    }
    // What the second step promises: tours, checks and ground-station exports.
    let out = dir.join("out-mine");
    for method in ["rrt", "rrt_star", "shortened", "fastest"] {
        for f in ["controls.csv", "trajectory.csv", "tour.plan", "tour.kml"] {
            assert!(out.join(method).join(f).exists(), "{method}/{f}");
        }
    }
}
