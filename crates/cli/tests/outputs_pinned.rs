//! Pins what `solar-uav` writes, so that a change meant to leave the results
//! alone (a restructure, a speed-up, a tidy-up) is seen to leave them alone:
//!
//! * `solar-uav plan --seed 1 --no-report --methods rrt,rrt_star,shortened` on the built-in scenario;
//! * `solar-uav sweep k --k 500,1000 --seeds 1`;
//! * `solar-uav sweep start-time --from 13:00 --to 14:00 --step-min 60 --seeds 1`.
//!
//! Every file each command writes, less its measured wall-time fields, must
//! hash (FNV-1a, 64 bit) to the digest recorded below, and no file may be
//! added or go missing. Taken out before hashing: the `planning_time_s`
//! lines of `summary.json`; the `computation_time_s` column of the sweep
//! CSVs and of their journals' rows, and the `computation_time_*` columns of
//! `sweep_k_summary.csv`. A journal's rows are sorted first (they are
//! written in the order the cases finish). The figures and the report
//! (`*.png`, `*.svg`, `report.html`) are not pinned.
//!
//! `plan` runs the paper's three methods (`--methods rrt,rrt_star,shortened`),
//! so that a method added later leaves these digests alone. A journal's
//! header holds the campaign's fingerprint, a hash of the grid and of the
//! scenario's TOML without comments.
//!
//! **When an output changes on purpose**, the failing test prints the whole
//! new table (`const …: &[(&str, u64)] = &[…];`): check that only the files
//! you meant to change changed, paste the table over the old one, and say
//! why in the commit. `SOLAR_UAV_PINNED_BIN=/path/to/solar-uav` runs the
//! commands with another binary (an older build, say) instead of this
//! crate's, to see its digests.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

mod common;
use common::{read, text};

fn scratch(name: &str) -> PathBuf {
    common::scratch("pinned", name)
}
/// `solar-uav plan --seed 1 --no-report --methods rrt,rrt_star,shortened` (built-in scenario).
const PLAN_SEED_1: &[(&str, u64)] = &[
    ("rrt/controls.csv", 0x660fae77d717d803),
    ("rrt/tour.geojson", 0x6efbe8d52c840802),
    ("rrt/tour.kml", 0x324edba9bb7e77ea),
    ("rrt/tour.plan", 0x94274c688e1def5f),
    ("rrt/tour.waypoints", 0xbac4593587618eea),
    ("rrt/trajectory.csv", 0xb6bc6f792bb8c2e1),
    ("rrt_star/controls.csv", 0xb537638d206f66b5),
    ("rrt_star/tour.geojson", 0xf05ea53218f97e81),
    ("rrt_star/tour.kml", 0x0f140e036cd0da82),
    ("rrt_star/tour.plan", 0x396613f73304d5db),
    ("rrt_star/tour.waypoints", 0xec33ab64751e8686),
    ("rrt_star/trajectory.csv", 0x20cafbd4dc17a89c),
    ("shortened/controls.csv", 0xd6da49bc436d9b46),
    ("shortened/tour.geojson", 0x0d1b57c5685ac2a1),
    ("shortened/tour.kml", 0x15bdd746f2507385),
    ("shortened/tour.plan", 0x148fd9b716fd4d15),
    ("shortened/tour.waypoints", 0xfd35d00912cf62d7),
    ("shortened/trajectory.csv", 0xe73d0c3f7b70b45f),
    ("summary.json", 0x329e38b6afec3809),
];

/// `solar-uav sweep k --k 500,1000 --seeds 1` (built-in scenario).
const SWEEP_K_500_1000_SEED_1: &[(&str, u64)] = &[
    ("sweep_k.csv", 0x6d18ac200833a0d0),
    ("sweep_k.journal", 0xf1f9b5937c1ee1ac),
    ("sweep_k_summary.csv", 0xed099e364778566d),
];

/// `solar-uav sweep start-time --from 13:00 --to 14:00 --step-min 60 --seeds 1` (built-in scenario).
const SWEEP_START_13_14_SEED_1: &[(&str, u64)] = &[
    ("sweep_start_time.csv", 0x5d3581e86d83e8fc),
    ("sweep_start_time.journal", 0x25483bdbcc2a3bf5),
    ("sweep_start_time_summary.csv", 0xcd3b0a1964d70221),
];

/// The binary whose outputs are checked: this crate's, or `SOLAR_UAV_PINNED_BIN`.
fn binary() -> Command {
    match std::env::var_os("SOLAR_UAV_PINNED_BIN") {
        Some(p) => Command::new(p),
        None => common::bin(),
    }
}

/// FNV-1a, 64 bit.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `text` with each line (without its `\n`) replaced by what `f` makes of
/// it, or left out where `f` gives `None`; line ends kept as they were.
fn map_lines(text: &str, f: impl Fn(&str) -> Option<String>) -> String {
    let mut out = String::new();
    for piece in text.split_inclusive('\n') {
        let (line, end) = match piece.strip_suffix('\n') {
            Some(line) => (line, "\n"),
            None => (piece, ""),
        };
        if let Some(new) = f(line) {
            out.push_str(&new);
            out.push_str(end);
        }
    }
    out
}

/// The fields of one CSV line but those at `drop`, joined again.
fn without_fields(line: &str, drop: &[usize]) -> String {
    line.split(',')
        .enumerate()
        .filter(|(i, _)| !drop.contains(i))
        .map(|(_, f)| f)
        .collect::<Vec<_>>()
        .join(",")
}

/// The columns of `header` that hold measured wall time.
fn wall_time_columns(header: &str) -> Vec<usize> {
    header
        .split(',')
        .enumerate()
        .filter(|(_, name)| name.starts_with("computation_time"))
        .map(|(i, _)| i)
        .collect()
}

/// A CSV without its wall-time columns.
fn csv_without_wall_time(csv: &str) -> String {
    let header = csv.lines().next().expect("a CSV has a header");
    let drop = wall_time_columns(header);
    assert!(
        !drop.is_empty() || !header.contains("computation"),
        "{header}"
    );
    map_lines(csv, |l| Some(without_fields(l, &drop)))
}

/// `summary.json` without its `planning_time_s` lines (one per method) and
/// its `program.command_line` (which holds the scratch folder's path).
fn summary_without_wall_time(json: &str) -> String {
    let kept = map_lines(json, |l| {
        let key = l.trim_start();
        (!key.starts_with("\"planning_time_s\":") && !key.starts_with("\"command_line\":"))
            .then(|| l.to_string())
    });
    assert!(
        kept.len() < json.len(),
        "summary.json has no planning_time_s"
    );
    kept
}

/// A journal (its `#` header, then `case<TAB>row[<TAB>row…]` lines, each row
/// a line of the CSV whose header is `header`) without the rows'
/// wall-time columns, its case lines sorted.
fn journal_without_wall_time(journal: &str, header: &str) -> String {
    let drop = wall_time_columns(header);
    assert!(!drop.is_empty(), "{header}");
    let mut lines = journal.lines();
    let first = lines.next().expect("a journal has a header");
    assert!(first.starts_with('#'), "{first}");
    let mut cases: Vec<String> = lines
        .map(|l| {
            l.split('\t')
                .enumerate()
                .map(|(i, f)| {
                    if i == 0 {
                        f.to_string()
                    } else {
                        without_fields(f, &drop)
                    }
                })
                .collect::<Vec<_>>()
                .join("\t")
        })
        .collect();
    cases.sort();
    let mut out = format!("{first}\n");
    for c in cases {
        out.push_str(&c);
        out.push('\n');
    }
    out
}

/// Every file below `dir`, as a path relative to it with `/` between parts.
fn files_below(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap();
                let parts: Vec<_> = rel.iter().map(|s| s.to_string_lossy()).collect();
                out.push(parts.join("/"));
            }
        }
    }
    out.sort();
    out
}

/// The pinned files of the output folder `dir`, each with the digest of its
/// content less the wall-time fields, in path order.
fn digests(dir: &Path) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    for rel in files_below(dir) {
        if rel.ends_with(".png") || rel.ends_with(".svg") || rel.ends_with("report.html") {
            continue;
        }
        let p = dir.join(&rel);
        let name = rel.rsplit('/').next().unwrap();
        let content = if name == "summary.json" {
            summary_without_wall_time(&read(&p)).into_bytes()
        } else if name.ends_with(".journal") {
            let csv = dir.join(name.replace(".journal", ".csv"));
            let header = read(&csv).lines().next().unwrap().to_string();
            journal_without_wall_time(&read(&p), &header).into_bytes()
        } else if name.starts_with("sweep_") && name.ends_with(".csv") {
            csv_without_wall_time(&read(&p)).into_bytes()
        } else {
            std::fs::read(&p).unwrap()
        };
        out.push((rel, fnv1a64(&content)));
    }
    out
}

/// Runs `args` (with `--out DIR` added) and checks the digests of what it
/// wrote against `pinned`; on a difference, fails naming the files that
/// differ and printing the table to paste if the change is meant.
fn assert_pinned(name: &str, args: &[&str], table: &str, pinned: &[(&str, u64)]) {
    let out = scratch(name).join("out");
    let t0 = Instant::now();
    let o = binary().args(args).arg("--out").arg(&out).output().unwrap();
    let took = t0.elapsed();
    assert!(o.status.success(), "solar-uav {args:?}: {}", text(&o));
    eprintln!("solar-uav {}: {:.1} s", args.join(" "), took.as_secs_f64());
    let got = digests(&out);
    let want: Vec<(String, u64)> = pinned.iter().map(|&(p, d)| (p.to_string(), d)).collect();
    if got == want {
        let _ = std::fs::remove_dir_all(out.parent().unwrap());
        return;
    }
    let mut report = String::new();
    for (p, d) in &got {
        match want.iter().find(|(q, _)| q == p) {
            Some((_, e)) if e == d => {}
            Some((_, e)) => report.push_str(&format!("  changed: {p} ({e:#018x} → {d:#018x})\n")),
            None => report.push_str(&format!("  new: {p}\n")),
        }
    }
    for (p, _) in &want {
        if !got.iter().any(|(q, _)| q == p) {
            report.push_str(&format!("  missing: {p}\n"));
        }
    }
    let mut paste = format!("const {table}: &[(&str, u64)] = &[\n");
    for (p, d) in &got {
        paste.push_str(&format!("    (\"{p}\", {d:#018x}),\n"));
    }
    paste.push_str("];\n");
    panic!(
        "the outputs of `solar-uav {}` differ from the pinned ones:\n{report}\
         If the change is meant, replace {table} in {} by:\n\n{paste}",
        args.join(" "),
        file!()
    );
}

#[test]
fn plan_seed_1_writes_the_pinned_tours_exports_and_summary() {
    assert_pinned(
        "plan",
        &[
            "plan",
            "--seed",
            "1",
            "--no-report",
            "--methods",
            "rrt,rrt_star,shortened",
        ],
        "PLAN_SEED_1",
        PLAN_SEED_1,
    );
}

#[test]
fn sweep_k_on_a_small_grid_writes_the_pinned_csvs_and_journal() {
    assert_pinned(
        "sweep-k",
        &["sweep", "k", "--k", "500,1000", "--seeds", "1", "--quiet"],
        "SWEEP_K_500_1000_SEED_1",
        SWEEP_K_500_1000_SEED_1,
    );
}

#[test]
fn sweep_start_time_on_a_small_grid_writes_the_pinned_csvs_and_journal() {
    assert_pinned(
        "sweep-start-time",
        &[
            "sweep",
            "start-time",
            "--from",
            "13:00",
            "--to",
            "14:00",
            "--step-min",
            "60",
            "--seeds",
            "1",
            "--quiet",
        ],
        "SWEEP_START_13_14_SEED_1",
        SWEEP_START_13_14_SEED_1,
    );
}
