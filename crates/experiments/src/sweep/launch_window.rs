//! The launch window: the scenario planned at every start time of one day
//! with the recommended method ([`LAUNCH_METHOD`], the time-optimal one),
//! each tour checked by the independent validator, and the best start, the
//! one whose validated tour finishes earliest.
//!
//! It runs like the sweeps (cases in parallel, a journal, `--resume`,
//! byte-identical rows but for the measured computation time) and writes
//! `launch_window.csv`.

use chrono::{Duration, NaiveDateTime};
use solar_uav_plan::planner::Outcome;
use solar_uav_plan::termination::Termination;
use solar_uav_plan::{Method, MethodSet};
use solar_uav_scenario::Scenario;
use solar_uav_setup::{prepare_sharing_maps, SharedMaps, World};

use super::{
    cell, check_grid, run_spec, stopped, with_start, write_csv, RunOptions, Spec, SweepEnd,
    STATUS_FEASIBLE, STATUS_NO_TOUR, STATUS_REJECTED,
};
use crate::error::ExperimentError;

/// The method a launch window plans with: the fastest the project has.
pub const LAUNCH_METHOD: Method = Method::Fastest;

/// Header of `launch_window.csv`: the local start and finish
/// (`YYYY-MM-DDTHH:MM:SS`, at the scenario's offset), the validator's verdict
/// (`feasible`, `no-tour`, `rejected`), the completion time, the residual
/// energy, the least energy along the tour and when (seconds after the
/// start), and the measured planning time.
pub const LAUNCH_HEADER: &str = "start_local,status,completion_time_h,finish_local,residual_energy_wh,least_energy_wh,least_energy_time_s,computation_time_s";

/// The start times of a launch window.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchGrid {
    /// Start times [minutes after local midnight of the scenario's date].
    pub starts_min: Vec<u32>,
}

impl LaunchGrid {
    /// Starts from `from_min` to `to_min` (inclusive) every `step_min` minutes.
    pub fn every(from_min: u32, to_min: u32, step_min: u32) -> Self {
        LaunchGrid {
            starts_min: (from_min..=to_min)
                .step_by(step_min.max(1) as usize)
                .collect(),
        }
    }
}

/// One start of the launch window, as `launch_window.csv` has it.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchRow {
    /// Local start.
    pub start_local: NaiveDateTime,
    /// `feasible`, `no-tour` or `rejected`.
    pub status: String,
    /// Completion time [h] (NaN without a validated tour).
    pub completion_h: f64,
    /// Local finish (`None` without a validated tour).
    pub finish_local: Option<NaiveDateTime>,
    /// Residual energy at the end [Wh] (NaN without).
    pub residual_wh: f64,
    /// Least energy along the tour [Wh] (NaN without).
    pub least_energy_wh: f64,
    /// When the least energy occurs [s after the start] (NaN without).
    pub least_energy_time_s: f64,
}

impl LaunchRow {
    /// Whether the start has a validated tour.
    pub fn feasible(&self) -> bool {
        self.status == STATUS_FEASIBLE
    }
}

/// What a complete launch window found.
#[derive(Debug, Clone, PartialEq)]
pub struct LaunchWindow {
    /// Every start, in time order.
    pub rows: Vec<LaunchRow>,
    /// Index into `rows` of the best start: the validated tour that finishes
    /// earliest (the earlier start on a tie); `None` if no start has one.
    pub best: Option<usize>,
    /// The CSV written.
    pub csv: std::path::PathBuf,
}

/// How a launch window ended.
#[derive(Debug, Clone, PartialEq)]
pub enum LaunchEnd {
    /// Every start was planned.
    Complete {
        /// The table and the best start.
        window: LaunchWindow,
        /// Starts planned now (the others came from the journal).
        ran: usize,
        /// All starts.
        total: usize,
    },
    /// Stopped before the end (see [`SweepEnd::Stopped`]).
    Stopped(SweepEnd),
}

const TIME: &str = "%Y-%m-%dT%H:%M:%S";

struct LaunchSpec<'a> {
    scenario: &'a Scenario,
    world: &'a World,
    file: &'a str,
    grid: &'a LaunchGrid,
    /// The planner's maps shared by the cases: the clearance map, and each
    /// shadow map of a sun direction several cases see, built once.
    maps: SharedMaps,
}

impl Spec for LaunchSpec<'_> {
    fn stem(&self) -> &'static str {
        "launch_window"
    }
    fn header(&self) -> &'static str {
        LAUNCH_HEADER
    }
    fn fingerprint_text(&self) -> String {
        format!(
            "launch-window\n{}\n{:?}\n{}",
            self.scenario.to_plain_toml_string(),
            self.grid.starts_min,
            LAUNCH_METHOD.name()
        )
    }
    fn cases(&self) -> usize {
        self.grid.starts_min.len()
    }
    fn rows_per_case(&self) -> usize {
        1
    }
    fn cost(&self, i: usize) -> f64 {
        // Near dawn and dusk the energy binds and the method repairs longest.
        let m = f64::from(self.grid.starts_min[i]);
        1.0 + (m - 720.0).abs()
    }
    fn run_case(&self, i: usize) -> Result<Vec<String>, ExperimentError> {
        let s = with_start(self.scenario, self.grid.starts_min[i]);
        let planning = prepare_sharing_maps(&s, self.world, self.file, &self.maps)?;
        let methods = MethodSet::new(&[LAUNCH_METHOD]).expect("one method is a set");
        let runs = planning
            .problem()
            .run_methods(&methods, &Termination::never());
        let start = s.start_time()?.naive_local();
        let (_, run) = &runs[0];
        let mut status = STATUS_NO_TOUR;
        let mut figures = [f64::NAN; 4];
        if let Outcome::Feasible(tour) = &run.outcome {
            status = STATUS_REJECTED;
            if planning
                .sample_and_check(&s, self.world, &tour.segments)
                .is_valid()
            {
                status = STATUS_FEASIBLE;
                figures = [
                    tour.completion_s() / 3600.0,
                    tour.residual_energy_wh(),
                    tour.replay.min_energy_wh,
                    tour.replay.min_energy_time_s,
                ];
            }
        }
        let finish = figures[0].is_finite().then(|| {
            (start + Duration::milliseconds((figures[0] * 3.6e6).round() as i64))
                .format(TIME)
                .to_string()
        });
        Ok(vec![format!(
            "{},{status},{},{},{},{},{},{:.3}",
            start.format(TIME),
            cell(figures[0], 6),
            finish.unwrap_or_default(),
            cell(figures[1], 6),
            cell(figures[2], 6),
            cell(figures[3], 1),
            run.planning_time_s
        )])
    }
}

/// Plans the scenario at every start of `grid` with [`LAUNCH_METHOD`],
/// validates each tour, writes `launch_window.csv` and returns the table and
/// the best start.
pub fn run_launch_window(
    scenario: &Scenario,
    world: &World,
    file: &str,
    grid: &LaunchGrid,
    opts: &RunOptions,
) -> Result<LaunchEnd, ExperimentError> {
    check_grid(
        grid.starts_min.is_empty(),
        "--from/--to",
        "at least one start time",
    )?;
    for &m in &grid.starts_min {
        with_start(scenario, m).validate(file)?;
    }
    let spec = LaunchSpec {
        scenario,
        world,
        file,
        grid,
        maps: SharedMaps::default(),
    };
    let (rows, ran, journal) = run_spec(&spec, opts)?;
    let total = spec.cases();
    let Some(rows) = rows else {
        return Ok(LaunchEnd::Stopped(stopped(&journal, opts, &spec, total)));
    };
    let csv = opts.out_dir.join("launch_window.csv");
    write_csv(&csv, LAUNCH_HEADER, &rows)?;
    let rows = parse_launch_rows(&rows);
    let best = best_start(&rows);
    Ok(LaunchEnd::Complete {
        window: LaunchWindow { rows, best, csv },
        ran,
        total,
    })
}

/// The rows of `launch_window.csv` (without its header).
pub fn parse_launch_rows(rows: &[String]) -> Vec<LaunchRow> {
    let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
    let time = |s: &str| NaiveDateTime::parse_from_str(s, TIME).ok();
    rows.iter()
        .filter_map(|r| {
            let f: Vec<&str> = r.split(',').collect();
            (f.len() == LAUNCH_HEADER.split(',').count()).then(|| LaunchRow {
                start_local: time(f[0]).unwrap_or_default(),
                status: f[1].to_string(),
                completion_h: num(f[2]),
                finish_local: time(f[3]),
                residual_wh: num(f[4]),
                least_energy_wh: num(f[5]),
                least_energy_time_s: num(f[6]),
            })
        })
        .collect()
}

/// The best start: the validated tour that finishes earliest, the earlier
/// start on a tie.
pub fn best_start(rows: &[LaunchRow]) -> Option<usize> {
    rows.iter()
        .enumerate()
        .filter(|(_, r)| r.feasible())
        .filter_map(|(i, r)| r.finish_local.map(|f| (f, r.start_local, i)))
        .min()
        .map(|(_, _, i)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(start: &str, status: &str, completion_h: f64) -> String {
        let t = NaiveDateTime::parse_from_str(start, TIME).unwrap();
        let finish = (t + Duration::milliseconds((completion_h * 3.6e6) as i64)).format(TIME);
        format!("{start},{status},{completion_h},{finish},10,5,60,0.1")
    }

    #[test]
    fn the_best_start_is_the_earliest_finish_among_the_feasible_ones() {
        // 13:00 + 2.0 h = 15:00; 13:30 + 1.0 h = 14:30 (best); 14:00 + 0.2 h = 14:12 but no tour.
        let rows = parse_launch_rows(&[
            row("2021-01-01T13:00:00", "feasible", 2.0),
            row("2021-01-01T13:30:00", "feasible", 1.0),
            row("2021-01-01T14:00:00", "no-tour", 0.2),
        ]);
        assert_eq!(rows.len(), 3);
        assert_eq!(best_start(&rows), Some(1));
        assert_eq!(
            rows[1].finish_local.unwrap().format(TIME).to_string(),
            "2021-01-01T14:30:00"
        );
    }

    #[test]
    fn a_tie_goes_to_the_earlier_start_and_no_feasible_start_has_no_best() {
        // 13:00 + 1.5 h and 13:30 + 1.0 h both finish at 14:30.
        let rows = parse_launch_rows(&[
            row("2021-01-01T13:30:00", "feasible", 1.0),
            row("2021-01-01T13:00:00", "feasible", 1.5),
        ]);
        assert_eq!(best_start(&rows), Some(1));
        let none = parse_launch_rows(&[row("2021-01-01T13:00:00", "rejected", 1.0)]);
        assert_eq!(best_start(&none), None);
    }
}
