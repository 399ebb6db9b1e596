//! The report of the built-in run in a real browser: headless Chromium
//! (Debian's `chromium`, installed by `.ci/run`) loads `report.html` with no
//! JavaScript error, the 3D view draws (its part of a screenshot is not
//! blank), Table 3 holds the numbers of `summary.json`, and the page's
//! content security policy stops a script it does not list.
//!
//! Without Chromium the test is skipped, except under CI (`CI=true`), where a
//! missing browser fails it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

/// Flags of every Chromium run: headless without sandbox, GPU or first-run
/// network chores (as this machine needs), a software WebGL that
/// newer Chromium versions no longer fall back to by themselves, a fixed
/// device scale (screenshot pixels = CSS pixels), and no first-run chores.
const CHROMIUM_FLAGS: [&str; 8] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--enable-unsafe-swiftshader",
    "--force-device-scale-factor=1",
    "--no-first-run",
    "--hide-scrollbars",
];

fn find_chromium() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// Runs Chromium with `args` on `page`, killing it after `limit`; returns stdout.
fn chromium(exe: &Path, profile: &Path, args: &[String], page: &Path, limit: Duration) -> String {
    let mut child = Command::new(exe)
        .args(CHROMIUM_FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{}: cannot start: {e}", exe.display()));
    let mut out = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).ok();
        s
    });
    let t0 = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    reader.join().unwrap()
}

/// The value of attribute `name` on the page's `<html>` element.
fn html_attribute(dom: &str, name: &str) -> Option<String> {
    let start = dom.find("<html")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    Some(tag[i..i + tag[i..].find('"')?].to_string())
}

/// The text of Table 3's cell for `alg` and `key`.
fn cell(dom: &str, alg: &str, key: &str) -> Option<String> {
    let needle = format!("data-alg=\"{alg}\" data-key=\"{key}\">");
    let i = dom.find(&needle)? + needle.len();
    Some(dom[i..i + dom[i..].find("</td>")?].to_string())
}

#[test]
fn the_built_in_report_loads_draws_its_3d_view_and_shows_summary_numbers() {
    let Some(exe) = find_chromium() else {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("chromium is not installed; under CI the browser test must run (.ci/run installs it)");
        }
        eprintln!("skipped: no chromium on PATH (set CHROMIUM=/path/to/chromium)");
        return;
    };
    let d = common::scratch("browser", "report");
    let out = d.join("out");
    // One run of the built-in scenario, as `cargo run --release -- plan` makes it.
    let o = common::bin()
        .args(["plan", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.code() == Some(0), "{}", common::text(&o));
    let page = out.join("report.html");
    let summary = common::read_summary(&out);

    // 1. The DOM after the scripts ran: no error recorded, the 3D view drawn.
    let dom = chromium(
        &exe,
        &d.join("profile-dom"),
        &[
            "--window-size=1280,1600".into(),
            "--virtual-time-budget=20000".into(),
            "--dump-dom".into(),
        ],
        &page,
        Duration::from_secs(180),
    );
    assert!(
        dom.contains("id=\"table3\""),
        "no DOM dumped: {}",
        &dom[..dom.len().min(500)]
    );
    assert_eq!(
        html_attribute(&dom, "data-js-errors"),
        None,
        "JavaScript errors"
    );
    assert_eq!(
        html_attribute(&dom, "data-view3d").as_deref(),
        Some("drawn")
    );
    assert_eq!(
        html_attribute(&dom, "data-view3d-canvas").as_deref(),
        Some("yes")
    );
    let rect: Vec<u32> = html_attribute(&dom, "data-view3d-rect")
        .expect("the page says where its 3D view is")
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let (x, y, w, h) = (rect[0], rect[1], rect[2], rect[3]);
    assert!(w >= 600 && h >= 400, "{rect:?}");

    // 2. Table 3 holds summary.json's numbers, with Table 3's decimals.
    let rows: [(&str, f64, usize); 6] = [
        ("completion_time_h", 1.0, 2),
        ("residual_energy_wh", 1.0, 1),
        ("energy_consumed_wh", 1.0, 1),
        ("energy_harvested_wh", 1.0, 1),
        ("in_shadow_ratio", 100.0, 1),
        ("planning_time_s", 1.0, 2),
    ];
    let mut checked = 0;
    for alg in ["rrt", "rrt_star", "shortened"] {
        let a = &summary["algorithms"][alg];
        for (key, scale, decimals) in rows {
            let shown = cell(&dom, alg, key).unwrap_or_else(|| panic!("no cell {alg} {key}"));
            match a[key].as_f64() {
                Some(v) if a["feasible"] == true || key == "planning_time_s" => {
                    assert_eq!(shown, format!("{:.*}", decimals, v * scale), "{alg} {key}");
                    checked += 1;
                }
                _ => assert_eq!(shown, "—", "{alg} {key}"),
            }
        }
    }
    assert!(checked >= 6, "the built-in run has tours");

    // 3. A screenshot: the 3D view's rectangle is not blank.
    let shot = d.join("shot.png");
    chromium(
        &exe,
        &d.join("profile-shot"),
        &[
            format!("--window-size=1280,{}", y + h + 40),
            "--virtual-time-budget=20000".into(),
            format!("--screenshot={}", shot.display()),
        ],
        &page,
        Duration::from_secs(180),
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("a screenshot"),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let (sw, sh) = (info.width, info.height);
    assert!(
        x + w <= sw && y + h <= sh,
        "view {rect:?} outside the {sw}x{sh} screenshot"
    );
    let mut coloured = 0u64;
    let mut colours = std::collections::HashSet::new();
    for py in y..y + h {
        for px in x..x + w {
            let o = ((py * sw + px) as usize) * channels;
            let p = &buf[o..o + 3];
            // Not the white page background.
            if p.iter().any(|&c| c < 225) {
                coloured += 1;
            }
            colours.insert([p[0] >> 3, p[1] >> 3, p[2] >> 3]);
        }
    }
    let share = coloured as f64 / f64::from(w * h);
    assert!(
        share > 0.15,
        "3D view blank: only {:.1}% of its pixels drawn",
        100.0 * share
    );
    assert!(
        colours.len() > 50,
        "3D view flat: {} colours",
        colours.len()
    );

    // 4. The content security policy: a script the page does not list (as text that got
    //    past the escaping would be) does not run, while the page's own scripts do; the
    //    same script in the page without its policy runs, so the check can fail.
    let html = common::read(&page);
    let injected = html.replace(
        "</body>",
        "<script>document.documentElement.setAttribute('data-injected','ran');</script></body>",
    );
    let with_policy = d.join("injected.html");
    std::fs::write(&with_policy, &injected).unwrap();
    let csp_start = injected
        .find("<meta http-equiv=\"Content-Security-Policy\"")
        .expect("report.html has a content security policy");
    let csp_end = csp_start + injected[csp_start..].find('>').unwrap() + 1;
    let without_policy = d.join("injected-no-policy.html");
    std::fs::write(
        &without_policy,
        format!("{}{}", &injected[..csp_start], &injected[csp_end..]),
    )
    .unwrap();
    let dom_of = |page: &Path, profile: &str| {
        chromium(
            &exe,
            &d.join(profile),
            &[
                "--window-size=1280,1600".into(),
                "--virtual-time-budget=20000".into(),
                "--dump-dom".into(),
            ],
            page,
            Duration::from_secs(180),
        )
    };
    let guarded = dom_of(&with_policy, "profile-csp");
    assert_eq!(
        html_attribute(&guarded, "data-injected"),
        None,
        "an unlisted script ran"
    );
    assert_eq!(
        html_attribute(&guarded, "data-view3d").as_deref(),
        Some("drawn")
    );
    assert_eq!(html_attribute(&guarded, "data-js-errors"), None);
    let open = dom_of(&without_policy, "profile-no-csp");
    assert_eq!(
        html_attribute(&open, "data-injected").as_deref(),
        Some("ran")
    );
    let _ = std::fs::remove_dir_all(&d);
}
