//! Every committed fuzz input — the corpus the fuzzers grew (`fuzz/corpus/<target>/`)
//! and every crash or hang they found (`tests/fuzz_regressions/<target>/`, fixed
//! since) — fed to its reader's entry point in plain `cargo test`, without nightly.
//! An entry point panics on a broken invariant; the test fails if any does, or
//! if a folder is missing or empty (so a corpus cannot silently disappear).

use std::path::{Path, PathBuf};

use solar_uav_testkit::robustness::{entry_point, TARGETS};

fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && !p.file_name().unwrap().to_string_lossy().starts_with('.'))
        .collect();
    files.sort();
    files
}

fn feed(root: &Path) -> usize {
    let mut fed = 0;
    for target in TARGETS {
        let dir = root.join(target);
        let run = entry_point(target).expect("a known target");
        let files = files_under(&dir);
        assert!(!files.is_empty(), "{}: no inputs", dir.display());
        for f in files {
            let data = std::fs::read(&f).unwrap();
            let outcome = std::panic::catch_unwind(|| run(&data));
            assert!(outcome.is_ok(), "{target}: {} panics", f.display());
            fed += 1;
        }
    }
    fed
}

#[test]
fn every_fuzz_regression_input_is_handled_without_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    assert!(feed(&root) >= TARGETS.len());
}

#[test]
fn every_fuzz_corpus_input_is_handled_without_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    assert!(feed(&root) >= TARGETS.len());
}
