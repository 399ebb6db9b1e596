//! The figures `examples/jacksboro/README.md` quotes are the figures `solar-uav plan`
//! prints: the test reads the README's Table 3 and the command quoted above it, runs that
//! command with the built binary and compares every quoted cell with the printed one, as
//! printed (same rounding). It fails when the README and the program drift apart.
//!
//! Self-contained on purpose (no helper module shared with other tests).

use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A row of a Markdown table, split into trimmed cells (without the outer pipes).
fn cells(line: &str) -> Vec<String> {
    let t = line.trim();
    let t = t.strip_prefix('|').unwrap_or(t);
    let t = t.strip_suffix('|').unwrap_or(t);
    t.split('|').map(|c| c.trim().to_string()).collect()
}

/// The README's Table 3: the command quoted above it (the nearest line before the table
/// starting with `solar-uav plan `, without a trailing `# comment`), its method columns
/// (`rrt (1)`, …, `fastest`) and its rows, each a label and one cell per column.
type ReadmeTable = (Vec<String>, Vec<String>, Vec<(String, Vec<String>)>);

fn readme_table(readme: &str) -> ReadmeTable {
    let lines: Vec<&str> = readme.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.trim_start().starts_with("| Table 3"))
        .expect("examples/jacksboro/README.md has a table whose first header cell is \"Table 3\"");
    let header = cells(lines[start]);
    let columns = header[1..].to_vec();
    let command = lines[..start]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find(|l| l.starts_with("solar-uav plan "))
        .expect("a `solar-uav plan …` command line above the README's Table 3");
    let command = command.split('#').next().unwrap();
    let args: Vec<String> = command
        .split_whitespace()
        .skip(1)
        .map(String::from)
        .collect();
    let mut rows = Vec::new();
    for l in &lines[start + 2..] {
        if !l.trim_start().starts_with('|') {
            break;
        }
        let c = cells(l);
        assert_eq!(
            c.len(),
            columns.len() + 1,
            "a label and one cell per column: {l}"
        );
        rows.push((c[0].clone(), c[1..].to_vec()));
    }
    (args, columns, rows)
}

#[test]
fn jacksboro_readme_quotes_what_plan_prints() {
    let root = workspace();
    let readme = std::fs::read_to_string(root.join("examples/jacksboro/README.md")).unwrap();
    let (mut args, columns, rows) = readme_table(&readme);
    assert!(
        rows.len() >= 5,
        "the README quotes Table 3's five rows at least, found {}",
        rows.len()
    );
    for (label, _) in &rows {
        assert!(
            !label.starts_with("Planning time"),
            "planning times are measured, not reproducible: the README must not quote them in this table"
        );
    }

    // The README's command, with its output folder moved into a scratch directory and the
    // plots skipped (neither changes Table 3).
    let out = std::env::temp_dir().join(format!(
        "solar-uav-jacksboro-figures-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    match args.iter().position(|a| a == "--out") {
        Some(i) => args[i + 1] = out.display().to_string(),
        None => args.extend(["--out".to_string(), out.display().to_string()]),
    }
    if !args.iter().any(|a| a == "--no-report") {
        args.push("--no-report".to_string());
    }
    let o = Command::new(env!("CARGO_BIN_EXE_solar-uav"))
        .args(&args)
        .current_dir(&root)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "solar-uav {}: {}\n{}{}",
        args.join(" "),
        o.status,
        stdout,
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&out);

    let heading = stdout
        .lines()
        .find(|l| l.starts_with("Table 3"))
        .unwrap_or_else(|| panic!("plan prints no Table 3 heading:\n{stdout}"));
    let mut rest = &heading["Table 3".len()..];
    for c in &columns {
        let at = rest.find(c.as_str()).unwrap_or_else(|| {
            panic!("the README's column {c:?} is not, in this order, in plan's heading {heading:?}")
        });
        rest = &rest[at + c.len()..];
    }
    assert!(
        rest.trim().is_empty(),
        "plan prints columns the README's Table 3 lacks: {heading:?}"
    );
    let mut drift = Vec::new();
    for (label, quoted) in &rows {
        let printed_line = stdout
            .lines()
            .find(|l| l.starts_with(label.as_str()))
            .unwrap_or_else(|| panic!("plan prints no row {label:?}:\n{stdout}"));
        let printed: Vec<&str> = printed_line[label.len()..].split_whitespace().collect();
        assert_eq!(
            printed.len(),
            columns.len(),
            "one cell per column in {printed_line:?}"
        );
        if printed != *quoted {
            drift.push(format!(
                "{label}: README {quoted:?}, plan prints {printed:?}"
            ));
        }
    }
    assert!(
        drift.is_empty(),
        "examples/jacksboro/README.md quotes figures that `solar-uav {}` no longer prints; \
         update the README's Table 3:\n{}\n\nplan printed:\n{stdout}",
        args.join(" "),
        drift.join("\n")
    );
}

#[test]
fn readme_table_parser_reads_the_command_and_the_rows() {
    let text = "intro\n\n```sh\nsolar-uav plan a.toml --k 10 --out o   # a comment\n```\n\n\
                | Table 3 | rrt (1) | rrt_star (2) | shortened (3) |\n|---|---|---|---|\n\
                | Completion time [h] | 1.00 | 2.00 | — |\n\nafter\n";
    let (args, columns, rows) = readme_table(text);
    assert_eq!(args, ["plan", "a.toml", "--k", "10", "--out", "o"]);
    assert_eq!(columns, ["rrt (1)", "rrt_star (2)", "shortened (3)"]);
    assert_eq!(
        rows,
        [(
            "Completion time [h]".to_string(),
            vec!["1.00".to_string(), "2.00".to_string(), "—".to_string()]
        )]
    );
}
