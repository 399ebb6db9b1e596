//! When no method finds a tour, `plan` says why in its one error line, as far
//! as the scenario and the flags tell: the sun down at the start, too few
//! samples per tree, too little initial energy (and what to change).

mod common;

use common::{built_in_toml, plan, scratch, small_scenario, stderr};

/// `plan` of a scenario (the small one, or the built-in one with
/// `built_in`) with `edit` applied to its TOML and `flags`: its exit code
/// and its last line on standard error.
fn no_tour_line(
    name: &str,
    built_in: bool,
    edit: impl Fn(String) -> String,
    flags: &[&str],
) -> (Option<i32>, String) {
    let dir = scratch("no-tour", name);
    let path = if built_in {
        let p = dir.join("built-in.toml");
        std::fs::write(&p, built_in_toml()).unwrap();
        p
    } else {
        small_scenario(&dir)
    };
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, edit(text)).unwrap();
    let mut args = vec!["--no-report"];
    args.extend(flags);
    let o = plan(&path, &dir.join("out"), &args);
    let e = stderr(&o);
    (o.status.code(), e.lines().last().unwrap_or("").to_string())
}

/// `text` with the value of `key = …` (the first such line) replaced by `value`.
fn with_value(text: &str, key: &str, value: &str) -> String {
    let at = text.find(&format!("\n{key} = ")).unwrap() + 1;
    let end = at + text[at..].find('\n').unwrap();
    let comment = text[at..end].find("  #").map_or("", |c| &text[at + c..end]);
    format!("{}{key} = {value}{comment}{}", &text[..at], &text[end..])
}

#[test]
fn a_night_start_says_the_sun_is_down_and_when_it_sets() {
    // The built-in tour cannot be flown on E_0 = 10 Wh alone (the small one can).
    let (code, line) = no_tour_line(
        "night",
        true,
        |t| with_value(&t, "start_local", "\"2021-01-01T23:00:00\""),
        &["--methods", "rrt,rrt_star", "--k", "300"],
    );
    assert_eq!(code, Some(1), "{line}");
    assert!(
        line.starts_with("error: no feasible tour: the sun is down at the 23:00 start"),
        "{line}"
    );
    assert!(
        line.contains("sunset 20:09 local"),
        "Sydney, 1 January: {line}"
    );
}

#[test]
fn too_few_samples_suggest_raising_k() {
    let (code, line) = no_tour_line(
        "k",
        false,
        |t| t,
        &["--k", "2", "--methods", "rrt,rrt_star,shortened"],
    );
    assert_eq!(code, Some(1), "{line}");
    assert!(
        line.contains("K = 2 samples per tree may be too few") && line.contains("raise --k"),
        "{line}"
    );
}

#[test]
fn too_little_initial_energy_points_to_min_initial_energy() {
    let (code, line) = no_tour_line(
        "e0",
        false,
        |t| with_value(&t, "e0_wh", "0.01"),
        &["--k", "1000"],
    );
    assert_eq!(code, Some(1), "{line}");
    assert!(
        line.contains("E_0 = 0.01 Wh may be too little") && line.contains("--min-initial-energy"),
        "{line}"
    );
}

/// `plan --methods rrt --k 300` of the small scenario under a cloud deck
/// from 6 km to `z_up_m`: its `rrt: no tour: leg …` line.
fn no_tour_line_under_a_deck(name: &str, z_up_m: &str) -> String {
    let dir = scratch("no-tour", name);
    let path = small_scenario(&dir);
    let text = std::fs::read_to_string(&path).unwrap();
    let clouds_at = text.find("[clouds]").unwrap();
    let (head, clouds) = text.split_at(clouds_at);
    let clouds = with_value(clouds, "enabled", "true");
    let clouds = with_value(&clouds, "z_low_m", "6000.0");
    let clouds = with_value(&clouds, "z_up_m", z_up_m);
    std::fs::write(&path, format!("{head}{clouds}")).unwrap();
    let o = plan(
        &path,
        &dir.join("out"),
        &["--no-report", "--methods", "rrt", "--k", "300"],
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    e.lines()
        .find(|l| l.starts_with("rrt: no tour: leg "))
        .unwrap_or_else(|| panic!("no rrt line: {e}"))
        .to_string()
}

/// Sites under the cloud top, where eq. (4) leaves almost no harvest: the
/// second leg starts near site A (about 7.1 km) with about 5.4 Wh and cannot
/// afford the climb back to the light; its line says what that climb costs
/// and what would help. Under an 8.8 km top the climb (1.7 km at 15 sin 10° =
/// 2.6 m/s: about 11 min) costs more than the battery holds, so a larger E_0
/// is not offered; under a 7.8 km top (about 4 min) it is.
#[test]
fn a_leg_under_the_cloud_top_says_what_the_climb_to_the_light_costs() {
    let line = no_tour_line_under_a_deck("cloud-climb-high", "8800.0");
    assert!(
        line.contains("under the cloud top at 8800 m")
            && line.contains("the climb back to the light at the steepest pitch (θ_max = 10°)")
            && line.contains("more than the battery holds (E_max = 20 Wh)")
            && line.contains("a higher approach to the sites (nearer 8800 m)")
            && !line.contains("energy.e0_wh"),
        "{line}"
    );
    let line = no_tour_line_under_a_deck("cloud-climb-low", "7800.0");
    assert!(
        line.contains("under the cloud top at 7800 m")
            && line.contains("Wh the leg starts with")
            && line.contains("a larger energy.e0_wh (up to E_max = 20 Wh)"),
        "{line}"
    );
}
