//! `solar-uav plan --methods`: the methods a run uses, `fastest` among them.
//! Every method listed appears in Table 3, in `summary.json` with the same
//! keys, and (with a tour) in `DIR/<method>/`; `validate` accepts the tours;
//! a list that cannot run is refused before anything is read or written.

mod common;

use common::{plan, read_summary, run, scratch, small_scenario, stderr, stdout};

#[test]
fn plan_runs_fastest_beside_the_paper_methods_and_reports_it_like_them() {
    let dir = scratch("methods", "all");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    let o = plan(&scenario, &out, &["--no-report"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    let heading = table.lines().next().unwrap();
    for column in ["rrt (1)", "rrt_star (2)", "shortened (3)", "fastest"] {
        assert!(heading.contains(column), "{heading}");
    }
    let gap = table
        .lines()
        .find(|l| l.starts_with("Completion / bound"))
        .unwrap_or_else(|| panic!("no optimality gap row:\n{table}"));
    let summary = read_summary(&out);
    let algorithms = summary["algorithms"].as_object().unwrap();
    assert_eq!(
        algorithms.keys().collect::<Vec<_>>(),
        ["fastest", "rrt", "rrt_star", "shortened"]
    );
    let keys = |name: &str| {
        let mut k: Vec<String> = algorithms[name]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        k.sort();
        k
    };
    assert_eq!(keys("fastest"), keys("rrt_star"));
    let fastest = &algorithms["fastest"];
    assert_eq!(fastest["feasible"], true, "{fastest}");
    assert_eq!(fastest["validated"], true, "{fastest}");
    // Never slower than the trees beside it, never faster than the proven bound.
    let t = fastest["completion_time_h"].as_f64().unwrap();
    let bound = fastest["lower_bound_h"].as_f64().unwrap();
    assert!(t >= bound, "{t} h below the bound {bound} h");
    for name in ["rrt", "rrt_star", "shortened"] {
        if let Some(other) = algorithms[name]["completion_time_h"].as_f64() {
            assert!(t <= other + 1e-9, "fastest {t} h, {name} {other} h");
        }
    }
    // The gap row prints completion / bound.
    let printed: f64 = gap.split_whitespace().last().unwrap().parse().unwrap();
    assert!(
        (printed - t / bound).abs() < 0.006,
        "{gap} vs {}",
        t / bound
    );
    // The tour is written, exported and accepted by the independent check.
    for f in ["controls.csv", "trajectory.csv", "tour.plan", "tour.kml"] {
        assert!(out.join("fastest").join(f).exists(), "{f}");
    }
    let v = run(&["validate", out.join("fastest").to_str().unwrap()]);
    assert!(v.status.success(), "{}{}", stdout(&v), stderr(&v));
}

#[test]
fn plan_with_one_method_writes_only_that_method_and_clears_the_others() {
    let dir = scratch("methods", "one");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    assert!(plan(&scenario, &out, &["--no-report"]).status.success());
    let o = plan(&scenario, &out, &["--no-report", "--methods", "fastest"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let heading = stdout(&o).lines().next().unwrap().to_string();
    assert!(
        heading.contains("fastest") && !heading.contains("rrt"),
        "{heading}"
    );
    let summary = read_summary(&out);
    assert_eq!(
        summary["algorithms"]
            .as_object()
            .unwrap()
            .keys()
            .collect::<Vec<_>>(),
        ["fastest"]
    );
    for name in ["rrt", "rrt_star", "shortened"] {
        assert!(
            !out.join(name).join("controls.csv").exists(),
            "{name}'s tour of the earlier run was left beside this run's summary"
        );
    }
    assert!(out.join("fastest/controls.csv").exists());
}

#[test]
fn method_lists_that_cannot_run_are_refused_in_one_line_with_exit_2() {
    let dir = scratch("methods", "bad");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    for (list, needle) in [
        (
            "shortened",
            "shortened shortens the tour of rrt_star, so it needs rrt_star",
        ),
        (
            "rrt,astar",
            "\"astar\" is not a method; the methods are rrt, rrt_star, shortened, fastest",
        ),
        ("", "at least one method"),
    ] {
        let o = plan(&scenario, &out, &["--methods", list]);
        assert_eq!(o.status.code(), Some(2), "--methods {list:?}");
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "one line for --methods {list:?}: {e}");
        assert!(e.contains("--methods") && e.contains(needle), "{e}");
        assert!(
            !out.exists(),
            "--methods {list:?} left {} behind",
            out.display()
        );
    }
}

#[test]
fn a_hostile_site_name_cannot_run_script_in_the_report() {
    let dir = scratch("methods", "hostile");
    let scenario = small_scenario(&dir);
    let payload = "<img src=x onerror=alert(1)></script><script>document.title=4242</script>";
    let text = std::fs::read_to_string(&scenario).unwrap();
    let renamed = text.replacen("name = \"A\"", &format!("name = {:?}", payload), 1);
    assert_ne!(renamed, text, "the small scenario has a site named A");
    std::fs::write(&scenario, renamed).unwrap();
    let out = dir.join("out");
    let o = plan(&scenario, &out, &["--methods", "fastest"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        !page.contains(payload),
        "the site name went into the page raw"
    );
    assert!(
        !page.contains("<script>document.title"),
        "an injected script element"
    );
    // The name is still shown, escaped.
    assert!(
        page.contains("document.title=4242"),
        "the name is kept, as text"
    );
}
