//! Helpers shared by the CLI tests: the binary and its output, scratch
//! folders, scenario files (the built-in one cut down or edited, the small
//! test plateau), and the sweeps' outputs without their measured-time
//! columns.
#![allow(dead_code)] // each test file uses its own subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub use solar_uav_testkit::files::read_text as read;
use solar_uav_testkit::files::{scratch_dir, without_last_column, without_last_two_columns};

/// The `solar-uav` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_solar-uav"))
}

/// Runs the binary with `args` and waits for it.
pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

/// Standard output, as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output and standard error, as text.
pub fn text(o: &Output) -> String {
    format!("{}{}", stdout(o), stderr(o))
}

/// A fresh, empty folder `solar-uav-<prefix>-<pid>-<name>` under the temp dir.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    scratch_dir(prefix, name)
}

/// The root of the workspace.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The built-in scenario as `solar-uav scenario` prints it.
pub fn built_in_toml() -> String {
    let o = run(&["scenario"]);
    assert!(o.status.success());
    String::from_utf8(o.stdout).unwrap()
}

/// Site A of the quick scenarios, at (16, 20) km and 7.4 km high, as TOML.
pub const SITE_A: &str = "[[sites]]\nname = \"A\"\nx_m = 16000.0\ny_m = 20000.0\nz_m = 7400.0\n";
/// Site B of the quick scenarios, at (24, 21) km and 7.4 km high, as TOML.
pub const SITE_B: &str = "[[sites]]\nname = \"B\"\nx_m = 24000.0\ny_m = 21000.0\nz_m = 7400.0\n";

/// The built-in scenario's TOML before its sites (to which a test appends its own).
pub fn built_in_toml_without_sites() -> String {
    let t = built_in_toml();
    let cut = t.find("[[sites]]").unwrap();
    t[..cut].to_string()
}

/// The built-in scenario cut to [`SITE_A`] and [`SITE_B`] on the built-in
/// terrain, with clouds off and K = 400 (everything else, the 8 km ceiling
/// too, as built in): a quick tour for end-to-end tests.
pub fn two_site_toml() -> String {
    let s = built_in_toml_without_sites()
        .replace("enabled = true", "enabled = false")
        .replace("k = 5000", "k = 400");
    format!("{s}{SITE_A}\n{SITE_B}")
}

/// `toml` with its `[terrain]` section replaced by an ESRI grid read from
/// `path` (relative to the scenario file).
pub fn with_esri_terrain(toml: &str, path: &str) -> String {
    let cut = toml.find("[terrain]").unwrap();
    let end = toml[cut..].find("[planner]").unwrap() + cut;
    format!(
        "{}[terrain]\nsource = \"esri-ascii\"\npath = \"{path}\"\n\n{}",
        &toml[..cut],
        &toml[end..]
    )
}

/// A 12 km × 12 km plateau with one peak and two sites, clouds off, 4 h
/// horizon, K = 120, written to `dir/small.toml`.
pub fn small_scenario(dir: &Path) -> PathBuf {
    let mut s = solar_uav_testkit::fixtures::small_plateau();
    s.planner.k = 120;
    let p = dir.join("small.toml");
    std::fs::write(&p, s.to_toml_string()).unwrap();
    p
}

/// The K grid of the sweep tests on [`small_scenario`]: 3 K values × 2 seeds.
pub const K_GRID: [&str; 4] = ["--k", "40,80,160", "--seeds", "1-2"];
/// The start-time grid of the sweep tests on [`small_scenario`]: 06:00,
/// 13:00 and 20:00 × 2 seeds.
pub const START_GRID: [&str; 8] = [
    "--from",
    "06:00",
    "--to",
    "20:00",
    "--step-min",
    "420",
    "--seeds",
    "1-2",
];

/// A sweep CSV without its last column (the measured computation time).
pub fn without_time(csv: &str) -> String {
    without_last_column(csv)
}

/// `sweep_k_summary.csv` without its two measured-time columns.
pub fn without_two(csv: &str) -> String {
    without_last_two_columns(csv)
}

/// Both sweeps' outputs in `got` equal those in `want`: `sweep_k.csv` and
/// `sweep_start_time.csv` but for their measured time column, `sweep_k_summary.csv`
/// but for its two, `sweep_start_time_summary.csv` byte for byte (it has no
/// measured column); and `got` holds both figures.
pub fn assert_same_sweep_outputs(got: &Path, want: &Path) {
    assert_eq!(
        without_time(&read(&got.join("sweep_k.csv"))),
        without_time(&read(&want.join("sweep_k.csv")))
    );
    assert_eq!(
        without_two(&read(&got.join("sweep_k_summary.csv"))),
        without_two(&read(&want.join("sweep_k_summary.csv")))
    );
    assert_eq!(
        without_time(&read(&got.join("sweep_start_time.csv"))),
        without_time(&read(&want.join("sweep_start_time.csv")))
    );
    assert_eq!(
        read(&got.join("sweep_start_time_summary.csv")),
        read(&want.join("sweep_start_time_summary.csv"))
    );
    for name in [
        "fig12_k.png",
        "fig12_k.svg",
        "fig13_start_time.png",
        "fig13_start_time.svg",
    ] {
        assert!(got.join(name).exists(), "{name}");
    }
}

/// `solar-uav plan SCENARIO --out OUT`, then the `more` arguments.
pub fn plan(scenario: &Path, out: &Path, more: &[&str]) -> Output {
    let mut args = vec![
        "plan",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(more);
    run(&args)
}

/// The `summary.json` a plan wrote into `out`.
pub fn read_summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&read(&out.join("summary.json"))).unwrap()
}

/// The arguments of `solar-uav sun --lat LAT --lon LON --time TIME`.
pub fn sun_args<'a>(lat: &'a str, lon: &'a str, time: &'a str) -> Vec<&'a str> {
    vec!["sun", "--lat", lat, "--lon", lon, "--time", time]
}

/// The Python of the venv `.ci/run` makes (`.ci/venv`, or `SOLAR_UAV_PYTHON`)
/// for the real-client checks, or `None` (skip, with a message) outside CI;
/// panics under CI=true, where those checks cannot be skipped.
pub fn venv_python() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("SOLAR_UAV_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = workspace().join(".ci/venv/bin/python");
    if p.exists() {
        return Some(p);
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "CI=true but there is no Python venv at {} (bash .ci/run creates it): the real-client checks cannot be skipped under CI",
            p.display()
        );
    }
    eprintln!(
        "SKIPPED: no Python venv at {} (run bash .ci/run, or set SOLAR_UAV_PYTHON)",
        p.display()
    );
    None
}

/// Runs the client script `crates/cli/tests/clients/SCRIPT` with `py` and waits for it.
pub fn python<S: AsRef<std::ffi::OsStr>>(py: &Path, script: &str, args: &[S]) -> Output {
    Command::new(py)
        .arg(workspace().join("crates/cli/tests/clients").join(script))
        .args(args)
        .output()
        .expect("python runs")
}

/// The `solar-uav` command lines of the README's sh block under `heading`,
/// without their `# comments`.
pub fn commands_under(readme: &str, heading: &str) -> Vec<String> {
    let after = &readme[readme.find(heading).expect("the README has the section")..];
    let start = after.find("```sh\n").expect("a sh block in the section") + "```sh\n".len();
    let block = &after[start..start + after[start..].find("```").unwrap()];
    block
        .lines()
        .map(|l| l.split('#').next().unwrap().trim().to_string())
        .filter(|l| l.starts_with("solar-uav "))
        .collect()
}

/// A scenario at a place on Earth for real-terrain tests, written into `dir`:
/// the built-in aircraft, battery, clouds and flight band (depot 7850 m,
/// sites 7400 m), `place` (latitude, longitude [°]) at UTC+2 on 21 June from
/// 10:00, the depot at `depot` (latitude, longitude [°]), `[terrain]` from
/// `terrain_lines`, K = 5000 over a 6 h horizon, and `sites` (name,
/// latitude, longitude). Returns its path.
pub fn geographic_scenario(
    dir: &Path,
    place: (f64, f64),
    depot: (f64, f64),
    terrain_lines: &str,
    sites: &[(&str, f64, f64)],
) -> PathBuf {
    let built_in = built_in_toml();
    // The built-in file from [aircraft] up to [mission.depot], and its [neighbourhood].
    let middle =
        &built_in[built_in.find("[aircraft]").unwrap()..built_in.find("[mission.depot]").unwrap()];
    let neighbourhood =
        &built_in[built_in.find("[neighbourhood]").unwrap()..built_in.find("[terrain]").unwrap()];
    let mut toml = format!(
        "[place]\nlatitude_deg = {:?}\nlongitude_deg = {:?}\nutc_offset_h = 2.0\n\n\
         [time]\nstart_local = \"2021-06-21T10:00:00\"\n\n{middle}\
         [mission.depot]\nlat_deg = {:?}\nlon_deg = {:?}\nalt_amsl_m = 7850.0\n\n{neighbourhood}\
         [terrain]\n{terrain_lines}\n\
         [planner]\ndelta_s = 120.0\nk = 5000\nseed = 1\ngoal_bias = 0.15\nhorizon_h = 6.0\n\n",
        place.0, place.1, depot.0, depot.1
    );
    for (name, lat, lon) in sites {
        toml.push_str(&format!(
            "[[sites]]\nname = \"{name}\"\nlat_deg = {lat}\nlon_deg = {lon}\nalt_amsl_m = 7400.0\n\n"
        ));
    }
    let p = dir.join(format!("scenario-{}.toml", toml.len()));
    std::fs::write(&p, toml).unwrap();
    p
}

/// Panics unless the KML text `kml` holds each entry of `entries` as
/// `<Data name="NAME"><value>VALUE</value></Data>` (its ExtendedData).
pub fn assert_kml_data(kml: &str, entries: &[(&str, &str)]) {
    for (name, value) in entries {
        let entry = format!("<Data name=\"{name}\"><value>{value}</value></Data>");
        assert!(kml.contains(&entry), "{entry} not in the KML:\n{kml}");
    }
}

/// `check_exports.py TOUR ARGS…` (`crates/cli/tests/clients/check_exports.py`)
/// with the venv's Python `py`: the exports of `tour` (a method's folder)
/// read back by their real clients (pymavlink, fastkml, geojson, the `.plan`
/// loader's keys) and checked against `summary.json`. Its output; panics when
/// it fails.
pub fn check_exports(py: &Path, tour: &Path, args: &[&str]) -> String {
    let mut all: Vec<&std::ffi::OsStr> = vec![tour.as_os_str()];
    all.extend(args.iter().map(std::ffi::OsStr::new));
    let c = python(py, "check_exports.py", &all);
    assert!(
        c.status.success(),
        "check_exports.py {args:?}: {}",
        text(&c)
    );
    text(&c)
}
