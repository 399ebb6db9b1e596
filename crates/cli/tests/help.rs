//! The help a person reads: every command says what it does in plain words,
//! gives examples that are real command lines (each parses: clap accepts its
//! flags), and its exit status; a command-line mistake is refused in one
//! line with exit 2, a negative number reaching the flag's own check.

mod common;

use common::{run, stderr, stdout};

const COMMANDS: [&[&str]; 12] = [
    &["scenario"],
    &["sun"],
    &["terrain"],
    &["plan"],
    &["replan"],
    &["validate"],
    &["sweep"],
    &["sweep", "k"],
    &["sweep", "start-time"],
    &["export"],
    &["launch-window"],
    &["merge"],
];

/// The example command lines of a help text: lines starting `solar-uav `,
/// cut at two spaces or ` #` (the comment after an example) and at ` > `
/// (a redirection).
fn examples(help: &str) -> Vec<Vec<String>> {
    help.lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with("solar-uav "))
        .map(|l| {
            // The command, without a comment after it or a shell redirection.
            let command = l.split("  ").next().unwrap().split(" #").next().unwrap();
            let command = command.split(" > ").next().unwrap();
            command
                .split_whitespace()
                .skip(1)
                .map(String::from)
                .collect()
        })
        .collect()
}

#[test]
fn every_command_has_examples_that_parse_and_says_its_exit_status() {
    for command in COMMANDS {
        let mut args = command.to_vec();
        args.push("--help");
        let o = run(&args);
        assert!(o.status.success(), "{command:?}: {}", stderr(&o));
        let help = stdout(&o);
        let lower = help.to_lowercase();
        assert!(
            lower.contains("exit status") || lower.contains("exit codes"),
            "{command:?} --help says no exit status:\n{help}"
        );
        let found = examples(&help);
        assert!(
            found.len() >= 2,
            "{command:?}: fewer than two examples:\n{help}"
        );
        for example in found {
            // Every flag of the example exists: with --help appended, clap prints the help.
            let mut parse = example.clone();
            parse.push("--help".into());
            let refs: Vec<&str> = parse.iter().map(String::as_str).collect();
            let o = run(&refs);
            assert!(
                o.status.success(),
                "example {example:?} does not parse: {}",
                stderr(&o)
            );
        }
    }
    let top = stdout(&run(&["--help"]));
    for jargon in ["(10a)", "Table 3", "section 5"] {
        assert!(
            !top.contains(jargon),
            "solar-uav --help uses {jargon:?}:\n{top}"
        );
    }
    assert!(
        examples(&top).len() >= 2 && top.contains("Exit status"),
        "{top}"
    );
}

#[test]
fn plan_help_shows_the_default_seed_and_k_and_explains_table_3() {
    let help = stdout(&run(&["plan", "--help"]));
    assert!(help.contains("the built-in scenario's is 1"), "{help}");
    assert!(help.contains("the built-in scenario's is 5000"), "{help}");
    assert!(help.contains("Table 3, one column per method"), "{help}");
}

#[test]
fn command_line_mistakes_are_one_line_with_exit_2() {
    for (args, says) in [
        (
            vec!["plan", "--k", "-5"],
            "invalid value '-5' for '--k <K>': allowed: a whole number of samples per tree",
        ),
        (
            vec!["plan", "--reserve-wh", "-3"],
            "energy.reserve_wh = -3: allowed: a finite number ≥ 0",
        ),
        (
            vec!["plan", "--seed", "-1"],
            "--seed <SEED>': allowed: a whole number from 0",
        ),
        (
            vec!["plna"],
            "unrecognized subcommand 'plna'; tip: some similar subcommands exist: 'replan', 'plan'",
        ),
        (
            vec!["plan", "--bogus"],
            "unexpected argument '--bogus' found (see `solar-uav plan --help`)",
        ),
        (
            vec!["sweep", "k", "--threads", "-1"],
            "allowed: a whole number, 1 or more",
        ),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{args:?}:\n{e}");
        assert!(e.contains(says), "{args:?}: {e}");
        assert!(!e.contains("-- -"), "{args:?}: clap's misleading tip: {e}");
    }
    // No command at all: the help, exit 2.
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Usage: solar-uav <COMMAND>"),
        "{}",
        stderr(&o)
    );
}
