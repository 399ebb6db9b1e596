//! `solar-uav sweep … --shard I/N` and `solar-uav merge`, as a user of a batch
//! system meets them: three shards in one shared folder, each on its own
//! thread count, merged into the CSVs of the unsharded run (all but the
//! measured `computation_time_s` columns byte-identical); a shard resumed
//! from its own journal; merge refusing a missing shard, a duplicate, shards
//! of two campaigns or of two sweeps, and an edited row; bad `--shard` values;
//! a start-time sweep with `--methods` (fastest beside Algorithms 2 and 3)
//! sharded and merged, and bad method lists.

use std::path::{Path, PathBuf};

mod common;
use common::{
    assert_same_sweep_outputs, bin, read, small_scenario, text, without_time, K_GRID, START_GRID,
};

fn scratch(name: &str) -> PathBuf {
    common::scratch("shards", name)
}

/// Runs the binary; asserts success and returns standard error.
fn ok(args: &[&str]) -> String {
    let o = bin().args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", text(&o));
    text(&o)
}

/// Runs the binary; asserts exit code 2 and a one-line message, which it returns.
fn refused(args: &[&str]) -> String {
    let o = bin().args(args).output().unwrap();
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {msg}");
    assert_eq!(msg.trim_end().lines().count(), 1, "{args:?}: {msg}");
    msg
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn three_shards_merged_give_the_unsharded_csvs_and_merge_refuses_the_rest() {
    let d = scratch("merge");
    let f = small_scenario(&d);
    let (full, shards) = (d.join("full"), d.join("shards"));
    for (sweep, grid) in [("k", &K_GRID[..]), ("start-time", &START_GRID[..])] {
        let mut args = vec!["sweep", sweep, s(&f)];
        args.extend(grid);
        let mut unsharded = args.clone();
        unsharded.extend(["--out", s(&full), "--quiet", "--threads", "2"]);
        ok(&unsharded);
        // Three shards sharing one folder, on 1, 2 and 1 threads.
        for (shard, threads) in [("1/3", "1"), ("2/3", "2"), ("3/3", "1")] {
            let mut sharded = args.clone();
            sharded.extend(["--out", s(&shards), "--shard", shard, "--threads", threads]);
            let msg = ok(&sharded);
            assert!(msg.contains(&format!("of shard {shard}")), "{msg}");
            assert!(msg.contains("solar-uav merge"), "{msg}");
        }
    }
    // 12 cases of sweep k in 3 shards: 4 rows each, after the shard line and the header.
    for i in 1..=3 {
        let csv = read(&shards.join(format!("sweep_k.shard-{i}-of-3.csv")));
        assert!(csv.starts_with(&format!(
            "# solar-uav-shard v1 sweep=sweep_k shard={i}/3 cases=12 fingerprint="
        )));
        assert_eq!(
            csv.lines().nth(1),
            read(&full.join("sweep_k.csv")).lines().next()
        );
        assert_eq!(csv.lines().count(), 2 + 4);
        assert!(shards
            .join(format!("sweep_k.shard-{i}-of-3.journal"))
            .exists());
        // 6 start-time cases of 2 rows each: 2 cases, 4 rows per shard.
        let st = read(&shards.join(format!("sweep_start_time.shard-{i}-of-3.csv")));
        assert_eq!(st.lines().count(), 2 + 4);
    }
    // A shard pretends no summary and no figure.
    for name in [
        "sweep_k.csv",
        "sweep_k_summary.csv",
        "fig12_k.png",
        "sweep_start_time_summary.csv",
        "fig13_start_time.svg",
    ] {
        assert!(!shards.join(name).exists(), "{name} written by a shard");
    }

    let shard_file = |stem: &str, i: usize| shards.join(format!("{stem}.shard-{i}-of-3.csv"));
    let merged = d.join("merged");
    // Files in any order.
    let msg = ok(&[
        "merge",
        s(&shard_file("sweep_k", 3)),
        s(&shard_file("sweep_k", 1)),
        s(&shard_file("sweep_k", 2)),
        "--out",
        s(&merged),
    ]);
    assert!(msg.contains("3 shards of 3 (12 cases of sweep_k)"), "{msg}");
    let st: Vec<PathBuf> = (1..=3).map(|i| shard_file("sweep_start_time", i)).collect();
    ok(&[
        "merge",
        s(&st[0]),
        s(&st[1]),
        s(&st[2]),
        "--out",
        s(&merged),
    ]);
    assert_eq!(read(&merged.join("sweep_k.csv")).lines().count(), 1 + 12);
    assert_same_sweep_outputs(&merged, &full);

    // A shard resumes from its own journal: nothing to run, the same rows.
    let before = read(&shard_file("sweep_k", 2));
    let mut resume = vec!["sweep", "k", s(&f)];
    resume.extend(K_GRID);
    resume.extend(["--out", s(&shards), "--shard", "2/3", "--resume"]);
    let msg = ok(&resume);
    assert!(msg.contains("(0 run now, 4 from the journal)"), "{msg}");
    assert_eq!(
        without_time(&read(&shard_file("sweep_k", 2))),
        without_time(&before)
    );

    // Refusals: exit 2, one line naming the file (or the missing shard), nothing written.
    let refused_out = d.join("refused");
    let merge = |inputs: &[&Path]| {
        let mut args = vec!["merge"];
        args.extend(inputs.iter().map(|p| s(p)));
        args.extend(["--out", s(&refused_out)]);
        refused(&args)
    };
    let (k1, k2, k3) = (
        shard_file("sweep_k", 1),
        shard_file("sweep_k", 2),
        shard_file("sweep_k", 3),
    );
    let msg = merge(&[&k1, &k3]);
    assert!(msg.contains("missing shard 2 of 3"), "{msg}");
    // Shard 2 of 3 of 12 cases holds cases 1, 4, 7, 10 (dealt 1 2 3, 3 2 1, 1 2 3, 3 2 1):
    // 4 cases, the first K = 40, seed 1, Algorithm 2.
    assert!(
        msg.contains("4 of 12 cases (k=40 seed=1 rrt_star, "),
        "{msg}"
    );
    assert!(msg.contains("2/3"), "{msg}");
    let copy = d.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    let dup = copy.join("sweep_k.shard-2-of-3.csv");
    std::fs::copy(&k2, &dup).unwrap();
    let msg = merge(&[&k1, &k2, &k3, &dup]);
    assert!(
        msg.contains("shard 2/3 again") && msg.contains("duplicate"),
        "{msg}"
    );
    assert!(msg.contains(s(&dup)), "{msg}");
    // The shards' folder holds both sweeps.
    let msg = merge(&[&shards]);
    assert!(msg.contains("merge one sweep at a time"), "{msg}");
    // Another campaign (seed 3 only): its shard 2 does not fit.
    let other = d.join("other");
    ok(&[
        "sweep",
        "k",
        s(&f),
        "--k",
        "40",
        "--seeds",
        "3",
        "--out",
        s(&other),
        "--shard",
        "2/3",
        "--quiet",
    ]);
    let stranger = other.join("sweep_k.shard-2-of-3.csv");
    let msg = merge(&[&k1, &stranger, &k3]);
    assert!(msg.contains(s(&stranger)), "{msg}");
    assert!(msg.contains("shards of two campaigns"), "{msg}");
    // An edited row: its file and line.
    let edited = before.replacen(",rrt_star,", ",rrt,", 1);
    assert_ne!(edited, before);
    std::fs::write(&dup, edited).unwrap();
    let msg = merge(&[&k1, &dup, &k3]);
    assert!(msg.contains(&format!("{}:3: row ", s(&dup))), "{msg}");
    // The unsharded CSV is not a shard.
    let msg = merge(&[&full.join("sweep_k.csv")]);
    assert!(msg.contains("sweep_k.csv:1: not a shard"), "{msg}");
    assert!(
        !refused_out.exists(),
        "a refused merge wrote {}",
        refused_out.display()
    );
}

#[test]
fn bad_shard_values_exit_with_code_2() {
    for sweep in ["k", "start-time"] {
        for bad in ["0/4", "5/4", "1/0", "x", "1/", "4", "/4", "1/4/4", "-1/4"] {
            // `--shard=VALUE`, so that clap takes "-1/4" as the value, not as a flag.
            let flag = format!("--shard={bad}");
            let msg = refused(&["sweep", sweep, &flag, "--out", "/nonexistent"]);
            assert!(
                msg.contains(&format!("--shard {bad:?}: allowed: I/N")),
                "{bad}: {msg}"
            );
        }
    }
    // No input at all is clap's refusal (exit code 2 too).
    let o = bin().arg("merge").output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

/// The three methods of the `--methods` tests: Algorithms 2 and 3 and fastest.
const THREE: &str = "rrt_star,shortened,fastest";

#[test]
fn a_start_time_sweep_with_fastest_has_its_rows_and_merges_from_shards() {
    let d = scratch("methods");
    let f = small_scenario(&d);
    let (full, shards) = (d.join("full"), d.join("shards"));
    let mut args = vec!["sweep", "start-time", s(&f), "--methods", THREE];
    args.extend(START_GRID);
    let mut unsharded = args.clone();
    unsharded.extend(["--out", s(&full), "--quiet", "--threads", "2"]);
    ok(&unsharded);
    // 3 starts × 2 seeds, a row per method in canonical order.
    let csv = read(&full.join("sweep_start_time.csv"));
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3 * 2 * 3, "{csv}");
    let mut compared = 0;
    for case in rows.chunks(3) {
        let names: Vec<&str> = case.iter().map(|r| r[2]).collect();
        assert_eq!(names, ["rrt_star", "shortened", "fastest"], "{csv}");
        assert!(case.iter().all(|r| r[..2] == case[0][..2]), "{csv}");
        // fastest finishes no later than Algorithm 3 where both have a validated tour.
        let (short, fast) = (&case[1], &case[2]);
        if short[3] == "feasible" && fast[3] == "feasible" {
            let (ts, tf): (f64, f64) = (short[4].parse().unwrap(), fast[4].parse().unwrap());
            assert!(tf <= ts, "fastest {tf} h after shortened {ts} h:\n{csv}");
            compared += 1;
        }
    }
    assert!(compared > 0, "no start where both have a tour:\n{csv}");
    let summary = read(&full.join("sweep_start_time_summary.csv"));
    assert_eq!(summary.lines().count(), 1 + 3 * 3, "{summary}");
    assert!(summary.contains("\n13:00,fastest,2,"), "{summary}");
    for name in ["fig13_start_time.png", "fig13_start_time.svg"] {
        assert!(full.join(name).exists(), "{name}");
    }
    // A shard of the default campaign (Algorithms 2 and 3), for the checks below.
    let default_out = d.join("default");
    let mut default_args = vec!["sweep", "start-time", s(&f)];
    default_args.extend(START_GRID);
    default_args.extend(["--out", s(&default_out), "--shard", "2/3", "--quiet"]);
    ok(&default_args);

    // Three shards, merged: the unsharded files (but the measured times).
    for shard in ["1/3", "2/3", "3/3"] {
        let mut sharded = args.clone();
        sharded.extend(["--out", s(&shards), "--shard", shard, "--threads", "1"]);
        ok(&sharded);
    }
    let shard_file =
        |dir: &Path, i: usize| dir.join(format!("sweep_start_time.shard-{i}-of-3.csv"));
    let first = read(&shard_file(&shards, 1));
    let line = first.lines().next().unwrap();
    assert!(
        line.ends_with(&format!(" k=scenario methods={THREE}")),
        "{line}"
    );
    // 2 cases of 3 rows per shard.
    assert_eq!(first.lines().count(), 2 + 2 * 3);
    // The default campaign's shard line is as before `--methods`: no methods=.
    let default_line = read(&shard_file(&default_out, 2));
    assert!(
        default_line
            .lines()
            .next()
            .unwrap()
            .ends_with(" k=scenario"),
        "{default_line}"
    );
    let merged = d.join("merged");
    let msg = ok(&["merge", s(&shards), "--out", s(&merged)]);
    assert!(
        msg.contains("3 shards of 3 (6 cases of sweep_start_time)"),
        "{msg}"
    );
    assert_eq!(
        without_time(&read(&merged.join("sweep_start_time.csv"))),
        without_time(&csv)
    );
    assert_eq!(read(&merged.join("sweep_start_time_summary.csv")), summary);
    assert!(merged.join("fig13_start_time.svg").exists());
    // A shard of the default campaign does not join the three methods' shards.
    let refused_out = d.join("refused");
    let msg = refused(&[
        "merge",
        s(&shard_file(&shards, 1)),
        s(&shard_file(&default_out, 2)),
        s(&shard_file(&shards, 3)),
        "--out",
        s(&refused_out),
    ]);
    assert!(msg.contains("shards of two campaigns"), "{msg}");
    assert!(!refused_out.exists());
}

#[test]
fn bad_method_lists_exit_with_code_2() {
    for (list, needle) in [
        ("shortened", "needs rrt_star"),
        ("rrt_star,astar", "\"astar\" is not a method"),
        ("", "at least one method"),
    ] {
        let flag = format!("--methods={list}");
        let msg = refused(&["sweep", "start-time", &flag, "--out", "/nonexistent"]);
        assert!(
            msg.contains(&format!("--methods {list:?}: allowed: ")) && msg.contains(needle),
            "{list}: {msg}"
        );
    }
    // `sweep k` is Algorithms 1 and 2 whatever: no --methods there.
    let o = bin()
        .args(["sweep", "k", "--methods", THREE, "--out", "/nonexistent"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--methods"), "{}", text(&o));
}
