//! `solar-uav sweep` and the report files of `solar-uav plan`, as a user
//! meets them: results independent of the thread count, Ctrl-C keeping the
//! completed cases and `--resume` finishing the same CSV, bad flags refused,
//! `--no-report`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{
    assert_same_sweep_outputs, bin, read, small_scenario, text, without_time, K_GRID, START_GRID,
};

fn scratch(name: &str) -> PathBuf {
    common::scratch("sweep-cli", name)
}

#[test]
fn sweeps_give_the_same_results_on_one_thread_and_on_two() {
    let d = scratch("threads");
    let f = small_scenario(&d);
    for threads in ["1", "2"] {
        let out = d.join(format!("t{threads}"));
        let o = bin()
            .args(["sweep", "k", f.to_str().unwrap()])
            .args(K_GRID)
            .arg("--out")
            .arg(&out)
            .arg("--quiet")
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        assert_eq!(text(&o), "", "--quiet prints nothing");
        let o = bin()
            .args(["sweep", "start-time", f.to_str().unwrap()])
            .args(START_GRID)
            .arg("--out")
            .arg(&out)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
        // Not a terminal: no progress bar, only the closing line.
        assert!(!text(&o).contains("ETA"), "{}", text(&o));
    }
    let (a, b) = (d.join("t1"), d.join("t2"));
    assert_eq!(read(&a.join("sweep_k.csv")).lines().count(), 1 + 3 * 2 * 2);
    // 3 starts × 2 seeds × 2 algorithms.
    assert_eq!(
        read(&a.join("sweep_start_time.csv")).lines().count(),
        1 + 3 * 2 * 2
    );
    assert_same_sweep_outputs(&a, &b);
}

#[test]
fn ctrl_c_keeps_the_completed_cases_and_resume_finishes_the_same_csv() {
    let d = scratch("ctrlc");
    let f = small_scenario(&d);
    let args = |out: &Path| -> Vec<String> {
        vec![
            "sweep".into(),
            "k".into(),
            f.display().to_string(),
            "--k".into(),
            "100,200,400,800".into(),
            "--seeds".into(),
            "1-3".into(),
            "--out".into(),
            out.display().to_string(),
        ]
    };
    let stopped = d.join("stopped");
    let mut child = bin()
        .args(args(&stopped))
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first completed case in the journal, then press Ctrl-C.
    let journal = stopped.join("sweep_k.journal");
    let t0 = Instant::now();
    while std::fs::read_to_string(&journal).map_or(0, |j| j.lines().count()) < 2 {
        assert!(t0.elapsed() < Duration::from_secs(300), "no case completed");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended too early"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(130), "{msg}");
    assert!(msg.contains("interrupted"), "{msg}");
    assert!(msg.contains("resume with: solar-uav sweep k"), "{msg}");
    assert!(msg.contains("--resume"), "{msg}");
    assert!(!stopped.join("sweep_k.csv").exists());
    let done = read(&journal).lines().count() - 1;
    assert!((1..24).contains(&done), "{done} cases saved");
    // Resume, then compare with an uninterrupted run.
    let mut resume = args(&stopped);
    resume.push("--resume".into());
    let o = bin().args(&resume).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains(&format!("({} run now, {done} from the journal)", 24 - done)),
        "{}",
        text(&o)
    );
    let full = d.join("full");
    let o = bin().args(args(&full)).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        without_time(&read(&stopped.join("sweep_k.csv"))),
        without_time(&read(&full.join("sweep_k.csv")))
    );
}

#[test]
fn sweep_flags_are_checked_with_exit_code_2() {
    let cases: [(&[&str], &str); 6] = [
        (&["sweep", "k", "--seeds", "x"], "--seeds \"x\""),
        (&["sweep", "k", "--k", "0,100"], "--k 0"),
        (&["sweep", "k", "--k", "100,100"], "--k \"100,100\""),
        (
            &["sweep", "start-time", "--from", "25:00"],
            "--from \"25:00\"",
        ),
        (
            &["sweep", "start-time", "--from", "12:00", "--to", "11:00"],
            "--to 11:00",
        ),
        (&["sweep", "start-time", "--step-min", "0"], "--step-min 0"),
    ];
    for (args, needle) in cases {
        let o = bin().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(text(&o).contains(needle), "{args:?}: {}", text(&o));
        assert!(text(&o).contains("allowed"), "{args:?}: {}", text(&o));
    }
}

#[test]
fn plan_writes_the_plots_and_the_report_unless_told_not_to() {
    let d = scratch("report");
    let f = small_scenario(&d);
    let with = d.join("with");
    let o = bin()
        .args(["plan", f.to_str().unwrap(), "--out"])
        .arg(&with)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    for stem in ["mission_map", "altitude_profile", "power_energy"] {
        let png = std::fs::read(with.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png");
        assert!(read(&with.join(format!("{stem}.svg"))).starts_with("<svg"));
    }
    let html = read(&with.join("report.html"));
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("id=\"table3\"") && html.contains("id=\"view3d\""));
    // Self-contained: nothing is fetched from elsewhere (the inlined plotly bundle's own
    // "produced with plotly" link aside, which is a link, not a resource).
    let bundle = html
        .find("plotly.js (gl3d - minified)")
        .expect("the bundle is inlined");
    let bundle_end = bundle + html[bundle..].find("</script>").unwrap();
    let page = format!("{}{}", &html[..bundle], &html[bundle_end..]);
    for needle in [
        "src=\"http",
        "href=\"http",
        "src=\"//",
        "<link ",
        "url(http",
    ] {
        assert!(
            !page.contains(needle),
            "report.html refers outside: {needle}"
        );
    }
    let without = d.join("without");
    let o = bin()
        .args(["plan", f.to_str().unwrap(), "--no-report", "--out"])
        .arg(&without)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(without.join("summary.json").exists());
    for f in ["report.html", "mission_map.png", "power_energy.svg"] {
        assert!(!without.join(f).exists(), "{f} written despite --no-report");
    }
}
