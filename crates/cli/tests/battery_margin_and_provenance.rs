//! The battery margin and the provenance of a plan: `summary.json` gives
//! each tour's least energy and when it occurs (`least_energy_wh`,
//! `least_energy_time_s`), Table 3 prints them, and `summary.json` and
//! `report.html` say which build wrote them and how it was called
//! (`program.version`, `program.command_line`).

mod common;

use common::{plan, read, read_summary, scratch, small_scenario, stderr, stdout};

/// The least energy of `trajectory.csv` and the time of its first row with it.
fn least_energy_in_trajectory(csv: &str) -> (f64, f64) {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, e) = (col("t_s"), col("energy_wh"));
    let mut least = (f64::INFINITY, f64::NAN);
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let energy: f64 = f[e].parse().unwrap();
        if energy < least.0 {
            least = (energy, f[t].parse().unwrap());
        }
    }
    least
}

#[test]
fn summary_and_table3_give_the_least_energy_of_each_tour_and_when_it_occurs() {
    let dir = scratch("margin", "least-energy");
    let scenario = small_scenario(&dir);
    let out = dir.join("out");
    let o = plan(&scenario, &out, &["--no-report"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read_summary(&out);
    let table = stdout(&o);
    let row = |label: &str| {
        table
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("no row {label:?}:\n{table}"))
            .to_string()
    };
    let (energy_row, time_row) = (row("Least energy [Wh]"), row("Least energy at [min]"));
    let mut checked = 0;
    for (name, a) in summary["algorithms"].as_object().unwrap() {
        if a["feasible"] != true {
            assert!(a["least_energy_wh"].is_null(), "{name}: {a}");
            continue;
        }
        let least = a["least_energy_wh"].as_f64().unwrap();
        let when = a["least_energy_time_s"].as_f64().unwrap();
        // trajectory.csv holds every sub-step boundary, its energies to 1e-6 Wh:
        // its least energy is the tour's, at the same time.
        let (csv_least, csv_when) =
            least_energy_in_trajectory(&read(&out.join(name).join("trajectory.csv")));
        assert!(
            (least - csv_least).abs() <= 1e-6,
            "{name}: {least} vs {csv_least}"
        );
        assert!(
            (when - csv_when).abs() < 1e-3,
            "{name}: {when} s vs {csv_when} s"
        );
        // Never below the floor (no reserve here), never above the end's energy.
        assert!(least > 0.0, "{name}: {least}");
        assert!(least <= a["residual_energy_wh"].as_f64().unwrap() + 1e-9);
        assert!(
            energy_row.contains(&format!("{least:.1}")),
            "{name}: {least:.1} not in {energy_row:?}"
        );
        assert!(
            time_row.contains(&format!("{:.0}", when / 60.0)),
            "{name}: {:.0} min not in {time_row:?}",
            when / 60.0
        );
        checked += 1;
    }
    assert!(checked >= 2, "{summary}");
}

#[test]
fn summary_and_report_say_which_program_wrote_them_and_how_it_was_called() {
    let dir = scratch("margin", "provenance");
    let scenario = small_scenario(&dir);
    let out = dir.join("out dir");
    let o = plan(&scenario, &out, &["--seed", "3", "--methods", "fastest"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read_summary(&out);
    let program = &summary["program"];
    assert_eq!(program["version"], env!("CARGO_PKG_VERSION"), "{program}");
    let line = program["command_line"].as_str().unwrap();
    // The binary, then exactly the arguments, the one with a space quoted.
    let expected_tail = format!(
        " plan {} --out '{}' --seed 3 --methods fastest",
        scenario.display(),
        out.display()
    );
    assert!(
        line.ends_with(&expected_tail),
        "{line:?} vs …{expected_tail:?}"
    );
    assert!(line.starts_with(env!("CARGO_BIN_EXE_solar-uav")), "{line}");
    let html = read(&out.join("report.html"));
    assert!(
        html.contains(&format!(
            "<span id=\"program-version\">{}</span>",
            env!("CARGO_PKG_VERSION")
        )),
        "no version in report.html"
    );
    // The page shows the line as text (`&`, `<`, `>`, `"` escaped).
    let escaped = line
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;");
    assert!(
        html.contains(&format!("<pre id=\"program-command-line\">{escaped}</pre>")),
        "no command line in report.html"
    );
}
