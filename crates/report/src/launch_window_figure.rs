//! The launch window's figure (`launch_window.{png,svg}`): for every start
//! time, (a) the completion time and (b) the residual and the least energy
//! of the validated tour; starts without one marked by a cross, the best
//! start by a vertical line.

use std::path::{Path, PathBuf};

use chrono::Timelike;
use plotters::coord::Shift;
use plotters::prelude::*;
use solar_uav_experiments::sweep::launch_window::{LaunchRow, LaunchWindow, LAUNCH_METHOD};

use crate::error::ReportError;
use crate::plots::{
    draw_legend, err, font, method_colour, write_figure, Figure, Symbol, GRID_BOLD, GRID_LIGHT,
};

/// The figure of a launch window.
pub struct LaunchWindowFigure<'a>(pub &'a LaunchWindow);

/// Hours after local midnight of a row's start (past midnight runs on past 24).
fn start_h(r: &LaunchRow, day0: chrono::NaiveDate) -> f64 {
    let days = (r.start_local.date() - day0).num_days() as f64;
    days * 24.0 + f64::from(r.start_local.num_seconds_from_midnight()) / 3600.0
}

/// `HH:MM` of hours after midnight.
fn clock(h: f64) -> String {
    let m = (h * 60.0).round().max(0.0) as u32;
    format!("{:02}:{:02}", (m / 60) % 24, m % 60)
}

const NO_TOUR: RGBColor = RGBColor(200, 40, 40);
const BEST: RGBColor = RGBColor(20, 130, 60);
const LEAST: RGBColor = RGBColor(120, 120, 120);

impl Figure for LaunchWindowFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 560)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let w = self.0;
        let Some(first) = w.rows.first() else {
            return root
                .titled("Launch window: no start times", font(18.0))
                .map(|_| ())
                .map_err(err);
        };
        let day0 = first.start_local.date();
        let hs: Vec<f64> = w.rows.iter().map(|r| start_h(r, day0)).collect();
        let step = hs
            .windows(2)
            .map(|p| p[1] - p[0])
            .fold(f64::INFINITY, f64::min);
        let pad = if step.is_finite() { step } else { 0.5 };
        let (t0, t1) = (hs[0] - pad, hs[hs.len() - 1] + pad);
        let (title, rest) = root.split_vertically(34);
        let best_text = match w.best {
            Some(i) => format!(
                "best start {} (finishes {})",
                w.rows[i].start_local.format("%H:%M"),
                w.rows[i]
                    .finish_local
                    .map_or(String::new(), |f| f.format("%H:%M").to_string())
            ),
            None => "no start has a validated tour".to_string(),
        };
        title
            .titled(
                &format!(
                    "Launch window {}, {}: {best_text}",
                    day0,
                    LAUNCH_METHOD.label()
                ),
                font(18.0),
            )
            .map_err(err)?;
        let colour = method_colour(LAUNCH_METHOD);
        let (legend_area, rest) = rest.split_vertically(30);
        draw_legend(
            &legend_area,
            &[
                ("validated tour".to_string(), Symbol::Dot(colour)),
                ("least energy along it".to_string(), Symbol::Ring(LEAST)),
                ("no tour".to_string(), Symbol::Cross(NO_TOUR)),
                ("best start".to_string(), Symbol::Line(BEST, 2)),
            ],
            4,
        )?;
        let (left, right) = rest.split_horizontally(600);
        type Pick = fn(&LaunchRow) -> f64;
        let panels: [(&DrawingArea<DB, Shift>, &str, &str, Pick); 2] = [
            (&left, "(a) completion time", "completion time [h]", |r| {
                r.completion_h
            }),
            (
                &right,
                "(b) residual energy (dots) and least energy (rings)",
                "energy [Wh]",
                |r| r.residual_wh,
            ),
        ];
        for (k, (area, caption, ydesc, pick)) in panels.into_iter().enumerate() {
            let values = w.rows.iter().flat_map(|r| {
                if k == 1 {
                    vec![pick(r), r.least_energy_wh]
                } else {
                    vec![pick(r)]
                }
            });
            let hi = values.filter(|v| v.is_finite()).fold(0.0_f64, f64::max);
            let hi = if hi > 0.0 { hi * 1.12 } else { 1.0 };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, font(16.0))
                .margin(10)
                .x_label_area_size(42)
                .y_label_area_size(64)
                .build_cartesian_2d(t0..t1, 0.0..hi)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc("start time (local)")
                .y_desc(ydesc)
                .x_label_formatter(&|h| clock(*h))
                .y_label_formatter(&|v| format!("{v:.1}"))
                .label_style(font(13.0))
                .axis_desc_style(font(14.0))
                .light_line_style(GRID_LIGHT.mix(0.0))
                .bold_line_style(GRID_BOLD)
                .draw()
                .map_err(err)?;
            if let Some(b) = w.best {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(hs[b], 0.0), (hs[b], hi)],
                        BEST.stroke_width(2),
                    )))
                    .map_err(err)?;
            }
            let feasible: Vec<(f64, &LaunchRow)> = hs
                .iter()
                .zip(&w.rows)
                .filter(|(_, r)| r.feasible())
                .map(|(h, r)| (*h, r))
                .collect();
            chart
                .draw_series(LineSeries::new(
                    feasible.iter().map(|(h, r)| (*h, pick(r))),
                    colour.stroke_width(2),
                ))
                .map_err(err)?;
            chart
                .draw_series(
                    feasible
                        .iter()
                        .map(|(h, r)| Circle::new((*h, pick(r)), 4, colour.filled())),
                )
                .map_err(err)?;
            if k == 1 {
                chart
                    .draw_series(feasible.iter().map(|(h, r)| {
                        Circle::new((*h, r.least_energy_wh), 4, LEAST.stroke_width(2))
                    }))
                    .map_err(err)?;
            }
            chart
                .draw_series(
                    hs.iter()
                        .zip(&w.rows)
                        .filter(|(_, r)| !r.feasible())
                        .map(|(h, _)| Cross::new((*h, 0.04 * hi), 5, NO_TOUR.stroke_width(2))),
                )
                .map_err(err)?;
        }
        Ok(())
    }
}

/// Writes `launch_window.{png,svg}` into `dir`; returns the files written.
pub fn launch_window_figure(dir: &Path, w: &LaunchWindow) -> Result<Vec<PathBuf>, ReportError> {
    Ok(write_figure(dir, "launch_window", &LaunchWindowFigure(w))?.0)
}
