//! `solar-uav merge`: joins the CSVs of a sharded sweep (`--shard I/N`, see
//! [`super::shard`]) into exactly what the unsharded sweep writes: the full
//! CSV with the rows in the unsharded order, the summary CSV and the figure.
//!
//! Nothing is merged unless everything fits: the files are shards of one
//! sweep (the kind, read from the CSV header, agrees with the first line),
//! of one campaign (the same fingerprint of scenario and grid, methods
//! included, the same N),
//! each shard given once, every shard with cases given, and every row in
//! its place (the key cells `k,seed,algorithm` or `start_local,seed,algorithm`
//! of the case the partition puts there, a known status, numbers where the
//! sweep writes numbers). The outputs are written atomically.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::shard::{Shard, ShardGrid, ShardMeta};
use super::{
    k_summary, parse_k_rows, parse_start_rows, start_summary, write_csv, ExperimentError,
    SweepFigure, K_HEADER, K_SUMMARY_HEADER, START_HEADER, START_SUMMARY_HEADER, STATUS_FEASIBLE,
    STATUS_NO_TOUR, STATUS_REJECTED,
};

/// What a merge wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// `sweep_k` or `sweep_start_time`.
    pub stem: &'static str,
    /// Shard files read.
    pub shards: usize,
    /// N of the shards.
    pub count: usize,
    /// Cases of the campaign.
    pub cases: usize,
    /// Files written: the CSV and the summary CSV.
    pub files: Vec<PathBuf>,
    /// What the merged sweep's figure shows.
    pub figure: SweepFigure,
}

/// One shard's file, read and checked on its own.
struct ShardFile {
    path: PathBuf,
    meta: ShardMeta,
    /// The rows, in the file's (case) order.
    rows: Vec<String>,
}

fn fail(message: String) -> ExperimentError {
    ExperimentError::Merge(message)
}

/// `<stem>.shard-I-of-N.csv` → (stem, I, N).
pub fn shard_file_name(name: &str) -> Option<(&str, usize, usize)> {
    let (stem, rest) = name.strip_suffix(".csv")?.rsplit_once(".shard-")?;
    let (i, n) = rest.split_once("-of-")?;
    let shard = Shard::parse(&format!("{i}/{n}")).ok()?;
    Some((stem, shard.index(), shard.count()))
}

/// The files to merge: each file as given, and in each folder its
/// `sweep_k.shard-I-of-N.csv` and `sweep_start_time.shard-I-of-N.csv` files
/// (by sweep, N, I). A file named twice (also through its folder) counts once.
pub fn shard_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, ExperimentError> {
    let mut files = Vec::new();
    for input in inputs {
        let meta = std::fs::metadata(input)
            .map_err(|e| fail(format!("{}: cannot read: {e}", input.display())))?;
        if !meta.is_dir() {
            files.push(input.clone());
            continue;
        }
        let entries = std::fs::read_dir(input)
            .map_err(|e| fail(format!("{}: cannot read the folder: {e}", input.display())))?;
        let mut found = Vec::new();
        for entry in entries {
            let entry = entry
                .map_err(|e| fail(format!("{}: cannot read the folder: {e}", input.display())))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if let Some((stem, i, n)) = shard_file_name(&name) {
                if ["sweep_k", "sweep_start_time"].contains(&stem) {
                    found.push(((stem.to_string(), n, i), entry.path()));
                }
            }
        }
        if found.is_empty() {
            return Err(fail(format!(
                "{}: no shard files in this folder (sweep_k.shard-I-of-N.csv or sweep_start_time.shard-I-of-N.csv, written by `solar-uav sweep … --shard I/N`)",
                input.display()
            )));
        }
        found.sort();
        files.extend(found.into_iter().map(|(_, p)| p));
    }
    let mut seen = std::collections::HashSet::new();
    files.retain(|p| seen.insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())));
    Ok(files)
}

/// Reads one shard's CSV and checks it against its own first line.
fn read_shard(path: &Path) -> Result<ShardFile, ExperimentError> {
    let shown = path.display();
    let text =
        std::fs::read_to_string(path).map_err(|e| fail(format!("{shown}: cannot read: {e}")))?;
    let Some(body) = text.strip_suffix('\n') else {
        return Err(fail(format!(
            "{shown}: {}",
            if text.is_empty() {
                "empty file, not a shard of a solar-uav sweep".to_string()
            } else {
                "the last line has no newline (a cut copy?); the sweep ends every line with one"
                    .to_string()
            }
        )));
    };
    let mut lines = body.split('\n');
    let first = lines.next().unwrap_or_default();
    let meta = ShardMeta::parse(first).map_err(|e| fail(format!("{shown}:1: {e}")))?;
    let header = lines.next().unwrap_or_default();
    let kind = match header {
        K_HEADER => "sweep_k",
        START_HEADER => "sweep_start_time",
        _ => {
            return Err(fail(format!(
                "{shown}:2: {header:?} is not the header of sweep_k.csv or sweep_start_time.csv"
            )))
        }
    };
    let grid = &meta.grid;
    if kind != grid.stem() {
        return Err(fail(format!(
            "{shown}:2: the header is {kind}'s but the first line says sweep={}",
            grid.stem()
        )));
    }
    let cases = meta.shard.cases(meta.cases);
    let per_case = grid.rows_per_case();
    let expected = cases.len() * per_case;
    let rows: Vec<String> = lines.map(str::to_string).collect();
    for (r, row) in rows.iter().enumerate() {
        let line = r + 3;
        let Some(&case) = cases.get(r / per_case) else {
            return Err(fail(format!(
                "{shown}:{line}: more rows than shard {} of {} cases has ({expected})",
                meta.shard, meta.cases
            )));
        };
        check_row(grid, row, &grid.key(case, r % per_case))
            .map_err(|e| fail(format!("{shown}:{line}: {e}")))?;
    }
    if rows.len() < expected {
        return Err(fail(format!(
            "{shown}: {} rows, but shard {} of {} cases has {expected} (a cut or edited file; rerun the shard with --resume)",
            rows.len(),
            meta.shard,
            meta.cases
        )));
    }
    Ok(ShardFile {
        path: path.to_path_buf(),
        meta,
        rows,
    })
}

/// Checks one row: ten cells, the key of its place, a known status, numbers
/// (present for a feasible tour, empty otherwise) and a measured time.
fn check_row(grid: &ShardGrid, row: &str, key: &str) -> Result<(), String> {
    let header: Vec<&str> = grid.header().split(',').collect();
    let cells: Vec<&str> = row.split(',').collect();
    if cells.len() != header.len() {
        return Err(format!(
            "{} cells, expected {} ({})",
            cells.len(),
            header.len(),
            grid.header()
        ));
    }
    if cells[..3].join(",") != key {
        return Err(format!(
            "row {:?} where the case {key:?} belongs (rows are in case order; an edited file?)",
            cells[..3].join(",")
        ));
    }
    let status = cells[3];
    let feasible = status == STATUS_FEASIBLE;
    if !feasible && status != STATUS_NO_TOUR && status != STATUS_REJECTED {
        return Err(format!(
            "status {status:?}: allowed: {STATUS_FEASIBLE}, {STATUS_NO_TOUR}, {STATUS_REJECTED}"
        ));
    }
    // Figures of the tour: columns 5-8 (and the shadow ratio, 9, of start-time).
    let figures = match grid {
        ShardGrid::K(_) => 4..8,
        ShardGrid::Start(_) => 4..9,
    };
    for j in figures {
        let (c, name) = (cells[j], header[j]);
        let ok = if feasible {
            c.parse::<f64>().is_ok_and(f64::is_finite)
        } else {
            c.is_empty()
        };
        if !ok {
            return Err(format!(
                "{name} {c:?}: allowed: {}",
                if feasible {
                    "a number (the tour is feasible)"
                } else {
                    "empty (no feasible tour)"
                }
            ));
        }
    }
    if matches!(grid, ShardGrid::K(_)) && cells[8].parse::<u64>().is_err() {
        return Err(format!("vertices {:?}: allowed: a whole number", cells[8]));
    }
    let time = cells[9];
    if !time.parse::<f64>().is_ok_and(|t| t.is_finite() && t >= 0.0) {
        return Err(format!(
            "computation_time_s {time:?}: allowed: a number of seconds, 0 or more"
        ));
    }
    Ok(())
}

/// Merges the shard CSVs of `inputs` (files, or folders holding them) into
/// `out_dir`: `<sweep>.csv`, `<sweep>_summary.csv` and the figure, the same
/// files (and bytes, but the measured times) as the unsharded sweep writes.
pub fn merge_shards(inputs: &[PathBuf], out_dir: &Path) -> Result<Merged, ExperimentError> {
    let paths = shard_files(inputs)?;
    if paths.is_empty() {
        return Err(fail("no shard files given".to_string()));
    }
    let files = paths
        .iter()
        .map(|p| read_shard(p))
        .collect::<Result<Vec<_>, _>>()?;
    let first = &files[0];
    let (grid, count) = (&first.meta.grid, first.meta.shard.count());
    let by_index = one_campaign(&files)?;
    let cases = first.meta.cases;
    no_missing_shard(first, &by_index)?;
    // Every case of the campaign, each from its one shard, in the unsharded order.
    let per_case = grid.rows_per_case();
    let mut by_case: Vec<Option<&[String]>> = vec![None; cases];
    for f in &files {
        for (j, case) in f.meta.shard.cases(cases).into_iter().enumerate() {
            by_case[case] = Some(&f.rows[j * per_case..(j + 1) * per_case]);
        }
    }
    let mut rows = Vec::with_capacity(cases * per_case);
    for (case, r) in by_case.iter().enumerate() {
        let r = r.ok_or_else(|| {
            fail(format!(
                "case {} is in no shard file given",
                grid.case_name(case)
            ))
        })?;
        rows.extend(r.iter().cloned());
    }
    std::fs::create_dir_all(out_dir)
        .map_err(|e| fail(format!("{}: cannot create folder: {e}", out_dir.display())))?;
    let stem = grid.stem();
    let csv = out_dir.join(format!("{stem}.csv"));
    let summary_path = out_dir.join(format!("{stem}_summary.csv"));
    let written = vec![csv.clone(), summary_path.clone()];
    let figure = match grid {
        ShardGrid::K(g) => {
            write_csv(&csv, K_HEADER, &rows)?;
            let summary = k_summary(&parse_k_rows(&rows), g);
            write_csv(&summary_path, K_SUMMARY_HEADER, &summary.rows)?;
            SweepFigure::K(summary.points)
        }
        ShardGrid::Start(g) => {
            write_csv(&csv, START_HEADER, &rows)?;
            let summary = start_summary(&parse_start_rows(&rows), g);
            write_csv(&summary_path, START_SUMMARY_HEADER, &summary.rows)?;
            SweepFigure::StartTime(summary.points)
        }
    };
    Ok(Merged {
        stem,
        shards: files.len(),
        count,
        cases,
        files: written,
        figure,
    })
}

/// The shards of `files` (at least one) indexed by their I, refused unless
/// they are of one sweep and one campaign (fingerprint, grid and N) and each
/// shard comes once.
fn one_campaign(files: &[ShardFile]) -> Result<BTreeMap<usize, &ShardFile>, ExperimentError> {
    let first = &files[0];
    let (grid, count) = (&first.meta.grid, first.meta.shard.count());
    let mut by_index: BTreeMap<usize, &ShardFile> = BTreeMap::new();
    for f in files {
        let (shown, first_shown) = (f.path.display(), first.path.display());
        if f.meta.grid.stem() != grid.stem() {
            return Err(fail(format!(
                "{shown}: a shard of {}, but {first_shown} is one of {}: merge one sweep at a time",
                f.meta.grid.stem(),
                grid.stem()
            )));
        }
        if f.meta.fingerprint != first.meta.fingerprint {
            return Err(fail(format!(
                "{shown}: campaign fingerprint {:016x}, but {first_shown} has {:016x}: shards of two campaigns (another scenario, grid, seeds or methods); merge the shards of one campaign",
                f.meta.fingerprint, first.meta.fingerprint
            )));
        }
        if f.meta.grid != *grid {
            return Err(fail(format!(
                "{shown}: its grid differs from {first_shown}'s under the same fingerprint (an edited first line?)"
            )));
        }
        if f.meta.shard.count() != count {
            return Err(fail(format!(
                "{shown}: shard {}, but {first_shown} is shard {}: the shards of one campaign have one N",
                f.meta.shard, first.meta.shard
            )));
        }
        if let Some(other) = by_index.insert(f.meta.shard.index(), f) {
            return Err(fail(format!(
                "{shown}: shard {} again (also {}): duplicate cases; give each shard once",
                f.meta.shard,
                other.path.display()
            )));
        }
    }
    Ok(by_index)
}

/// Refuses a campaign with a shard missing, naming the shards and some of
/// their cases, and what to run.
fn no_missing_shard(
    first: &ShardFile,
    by_index: &BTreeMap<usize, &ShardFile>,
) -> Result<(), ExperimentError> {
    let (grid, count) = (&first.meta.grid, first.meta.shard.count());
    let cases = first.meta.cases;
    let missing: Vec<Shard> = (1..=count)
        .filter(|i| !by_index.contains_key(i))
        .filter_map(|i| Shard::new(i, count))
        .filter(|s| !s.cases(cases).is_empty())
        .collect();
    if !missing.is_empty() {
        let lost: Vec<usize> = missing.iter().flat_map(|s| s.cases(cases)).collect();
        let mut lost_sorted = lost.clone();
        lost_sorted.sort_unstable();
        const SHOWN: usize = 6;
        let mut names: Vec<String> = lost_sorted
            .iter()
            .take(SHOWN)
            .map(|&c| grid.case_name(c))
            .collect();
        if lost.len() > SHOWN {
            names.push(format!("… {} more", lost.len() - SHOWN));
        }
        return Err(fail(format!(
            "missing shard{} {} of {count} of the campaign of {} (fingerprint {:016x}): {} of {cases} cases ({}); run {} with --shard and merge again",
            if missing.len() > 1 { "s" } else { "" },
            missing
                .iter()
                .map(|s| s.index().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            first.path.display(),
            first.meta.fingerprint,
            lost.len(),
            names.join(", "),
            missing
                .iter()
                .map(Shard::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::shard::write_shard_csv;
    use super::super::KGrid;
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("solar-uav-merge-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Made-up rows of a K = 40, 80 × seeds 1, 2 campaign (8 cases): case c has
    /// residual energy c Wh, so the merged order can be read off the rows.
    fn campaign() -> (ShardGrid, Vec<String>) {
        let grid = ShardGrid::K(KGrid {
            k_values: vec![40, 80],
            seeds: vec![1, 2],
        });
        let rows = (0..grid.cases())
            .map(|c| {
                if c == 6 {
                    format!("{},no-tour,,,,,17,0.250", grid.key(c, 0))
                } else {
                    format!("{},feasible,2.5,{c}.000000,3,4,17,0.250", grid.key(c, 0))
                }
            })
            .collect();
        (grid, rows)
    }

    fn write_shards(dir: &Path, count: usize, fingerprint: u64) -> Vec<PathBuf> {
        let (grid, rows) = campaign();
        (1..=count)
            .map(|i| {
                let shard = Shard::new(i, count).unwrap();
                let mine: Vec<String> = shard
                    .cases(grid.cases())
                    .into_iter()
                    .map(|c| rows[c].clone())
                    .collect();
                let meta = ShardMeta {
                    shard,
                    cases: grid.cases(),
                    fingerprint,
                    grid: grid.clone(),
                };
                let p = dir.join(format!("{}.csv", shard.file_stem("sweep_k")));
                write_shard_csv(&p, &meta, &mine).unwrap();
                p
            })
            .collect()
    }

    #[test]
    fn shards_merge_into_the_rows_in_case_order() {
        let d = scratch("order");
        let files = write_shards(&d.join("in"), 3, 42);
        // Given in reverse and once more through their folder: the same merge.
        let mut inputs: Vec<PathBuf> = files.iter().rev().cloned().collect();
        inputs.push(d.join("in"));
        let m = merge_shards(&inputs, &d.join("out")).unwrap();
        assert_eq!((m.stem, m.shards, m.count, m.cases), ("sweep_k", 3, 3, 8));
        let (_, rows) = campaign();
        let csv = std::fs::read_to_string(d.join("out/sweep_k.csv")).unwrap();
        let mut want = format!("{K_HEADER}\n");
        for r in &rows {
            want.push_str(r);
            want.push('\n');
        }
        assert_eq!(csv, want);
        // K = 80, Algorithm 1 (rrt): cases 4 (seed 1, 4 Wh) and 6 (seed 2, no tour):
        // 2 cases, 1 feasible, residual mean 4, no sd (one value), min = max = 4;
        // times 0.25 and 0.25: mean 0.25, sd 0.
        let summary = std::fs::read_to_string(d.join("out/sweep_k_summary.csv")).unwrap();
        assert!(
            summary.contains("\n80,rrt,2,1,4.000000,,4.000000,4.000000,0.250,0.000\n"),
            "{summary}"
        );
        // Figure 12's point of that K and method says the same.
        let SweepFigure::K(points) = &m.figure else {
            panic!("{:?}", m.figure)
        };
        let p = points
            .iter()
            .find(|p| p.k == 80 && p.method == solar_uav_plan::Method::Rrt)
            .unwrap();
        assert_eq!((p.cases, p.feasible, p.residual.0), (2, 1, 4.0));
    }

    #[test]
    fn merge_refuses_what_does_not_make_one_campaign() {
        let d = scratch("refuse");
        let a = write_shards(&d.join("a"), 3, 42);
        let other = write_shards(&d.join("b"), 3, 43);
        let four = write_shards(&d.join("c"), 4, 42);
        let copy = d.join("copy.csv");
        std::fs::copy(&a[1], &copy).unwrap();
        let err = |inputs: Vec<PathBuf>| {
            merge_shards(&inputs, &d.join("out"))
                .unwrap_err()
                .to_string()
        };
        let e = err(vec![a[0].clone(), a[2].clone()]);
        assert!(e.starts_with("missing shard 2 of 3"), "{e}");
        // Shard 2 of 3 of 8 cases: 1, 4, 7 → k=40 seed=1 rrt_star, k=80 seed=1 rrt, k=80 seed=2 rrt_star.
        assert!(
            e.contains(
                "3 of 8 cases (k=40 seed=1 rrt_star, k=80 seed=1 rrt, k=80 seed=2 rrt_star)"
            ),
            "{e}"
        );
        let e = err(vec![a[0].clone(), a[1].clone(), a[2].clone(), copy.clone()]);
        assert!(
            e.contains("shard 2/3 again") && e.contains("duplicate"),
            "{e}"
        );
        let e = err(vec![a[0].clone(), other[1].clone(), a[2].clone()]);
        assert!(e.contains("campaign fingerprint 000000000000002b"), "{e}");
        let e = err(vec![a[0].clone(), four[1].clone()]);
        assert!(e.contains("one N"), "{e}");
        assert!(!d.join("out").exists(), "nothing written on a refusal");
        // A malformed row names its file and line.
        let text = std::fs::read_to_string(&a[1]).unwrap();
        std::fs::write(&copy, text.replacen("feasible", "feasable", 1)).unwrap();
        let e = err(vec![a[0].clone(), copy.clone(), a[2].clone()]);
        assert!(
            e.starts_with(&format!("{}:3: status \"feasable\"", copy.display())),
            "{e}"
        );
        std::fs::write(&copy, text.replacen("40,1,rrt_star", "40,2,rrt_star", 1)).unwrap();
        let e = err(vec![a[0].clone(), copy.clone(), a[2].clone()]);
        assert!(
            e.contains(":3: row \"40,2,rrt_star\" where the case \"40,1,rrt_star\""),
            "{e}"
        );
        let cut: String = text.lines().take(3).map(|l| format!("{l}\n")).collect();
        std::fs::write(&copy, cut).unwrap();
        let e = err(vec![a[0].clone(), copy.clone(), a[2].clone()]);
        assert!(e.contains("1 rows, but shard 2/3 of 8 cases has 3"), "{e}");
        std::fs::write(&copy, &text[..text.len() - 3]).unwrap();
        let e = err(vec![copy.clone()]);
        assert!(e.contains("no newline"), "{e}");
        std::fs::write(
            &copy,
            text.lines().skip(1).collect::<Vec<_>>().join("\n") + "\n",
        )
        .unwrap();
        let e = err(vec![copy.clone()]);
        assert!(e.contains(":1: not a shard"), "{e}");
        let e = err(vec![d.join("nowhere")]);
        assert!(e.contains("nowhere: cannot read"), "{e}");
        std::fs::create_dir_all(d.join("empty")).unwrap();
        assert!(err(vec![d.join("empty")]).contains("no shard files in this folder"));
    }

    #[test]
    fn shard_file_names_parse() {
        assert_eq!(
            shard_file_name("sweep_k.shard-2-of-3.csv"),
            Some(("sweep_k", 2, 3))
        );
        assert_eq!(
            shard_file_name("sweep_start_time.shard-10-of-10.csv"),
            Some(("sweep_start_time", 10, 10))
        );
        for bad in [
            "sweep_k.csv",
            "sweep_k.shard-4-of-3.csv",
            "sweep_k.shard-1-of-3.journal",
            "sweep_k.shard-1of3.csv",
        ] {
            assert_eq!(shard_file_name(bad), None, "{bad}");
        }
    }
}
