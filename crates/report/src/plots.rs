//! The plots, as PNG and SVG, drawn with plotters and the bundled font:
//! the mission map and the altitude profile (Figure 10), power and energy
//! (Figure 11), and the sweeps (Figures 12 and 13).
//!
//! Every figure is drawn twice by the same code (a [`Figure`]), on a bitmap
//! (encoded as PNG) and on an SVG string; both are written atomically. SVG
//! text names the font family `sans-serif` (the viewer's font); the PNG uses
//! the bundled DejaVu Sans. Raster layers (the hillshade) are embedded in the
//! SVG as a PNG image.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::ReportError;
use crate::font::{ensure_registered, FAMILY};
use solar_uav_experiments::sweep::{
    hhmm, KPoint, StartPoint, SweepFigure, K_METHODS, START_METHODS,
};
use solar_uav_plan::Method;

use crate::mission_data::{MissionData, Trace};

/// The colour of method `m` in the figures.
pub fn method_colour(m: Method) -> RGBColor {
    let [r, g, b] = m.rgb();
    RGBColor(r, g, b)
}

/// A figure drawn the same way on any plotters backend.
pub trait Figure {
    /// Size [px].
    fn size(&self) -> (u32, u32);
    /// Draws on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

pub(crate) fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Renders `fig` to PNG bytes.
pub fn render_png<F: Figure>(fig: &F) -> Result<Vec<u8>, String> {
    ensure_registered();
    let (w, h) = fig.size();
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        fig.draw(&root)?;
        root.present().map_err(err)?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(err)?;
        wr.write_image_data(&buf).map_err(err)?;
    }
    Ok(out)
}

/// Name under which SVGs embed the bundled font.
pub const SVG_FONT_FAMILY: &str = "solar-uav DejaVu Sans";

/// Renders `fig` to an SVG document whose text uses the bundled font,
/// embedded once as a `@font-face` data URI (so no system font is needed
/// there either; about 1 MB per file).
pub fn render_svg<F: Figure>(fig: &F) -> Result<String, String> {
    ensure_registered();
    let (w, h) = fig.size();
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        fig.draw(&root)?;
        root.present().map_err(err)?;
    }
    Ok(embed_font(&s))
}

/// Adds the bundled font to an SVG document from plotters and points its text at it.
pub fn embed_font(svg: &str) -> String {
    let Some(open) = svg.find("<svg") else {
        return svg.to_string();
    };
    let Some(end) = svg[open..].find('>').map(|i| open + i + 1) else {
        return svg.to_string();
    };
    let style = format!(
        "\n<defs><style>@font-face{{font-family:'{SVG_FONT_FAMILY}';src:url(data:font/ttf;base64,{})}}</style></defs>",
        crate::encode::base64(crate::font::DEJAVU_SANS)
    );
    let body = svg[end..].replace(
        &format!("font-family=\"{FAMILY}\""),
        &format!("font-family=\"'{SVG_FONT_FAMILY}', {FAMILY}\""),
    );
    format!("{}{style}{body}", &svg[..end])
}

/// Writes `DIR/STEM.png` and `DIR/STEM.svg`; returns the paths and the PNG bytes.
pub fn write_figure<F: Figure>(
    dir: &Path,
    stem: &str,
    fig: &F,
) -> Result<(Vec<PathBuf>, Vec<u8>), ReportError> {
    let png_path = dir.join(format!("{stem}.png"));
    let svg_path = dir.join(format!("{stem}.svg"));
    let plot_err = |p: &Path, message: String| ReportError::Plot {
        path: p.display().to_string(),
        message,
    };
    let png = render_png(fig).map_err(|m| plot_err(&png_path, m))?;
    let svg = render_svg(fig).map_err(|m| plot_err(&svg_path, m))?;
    solar_uav_io::write_atomically(&png_path, |w| w.write_all(&png)).map_err(ReportError::Write)?;
    solar_uav_io::write_atomically(&svg_path, |w| w.write_all(svg.as_bytes()))
        .map_err(ReportError::Write)?;
    Ok((vec![png_path, svg_path], png))
}

fn lerp(a: (f64, f64, f64), b: (f64, f64, f64), t: f64) -> (f64, f64, f64) {
    (
        a.0 + (b.0 - a.0) * t,
        a.1 + (b.1 - a.1) * t,
        a.2 + (b.2 - a.2) * t,
    )
}

/// Hypsometric tint for a height fraction in [0, 1]: green, olive, brown, grey, white.
pub fn terrain_colour(f: f64) -> (f64, f64, f64) {
    const STOPS: [(f64, (f64, f64, f64)); 5] = [
        (0.0, (70.0, 130.0, 70.0)),
        (0.3, (165.0, 175.0, 95.0)),
        (0.6, (160.0, 120.0, 80.0)),
        (0.85, (200.0, 190.0, 180.0)),
        (1.0, (255.0, 255.0, 255.0)),
    ];
    let f = f.clamp(0.0, 1.0);
    for w in STOPS.windows(2) {
        if f <= w[1].0 {
            return lerp(w[0].1, w[1].1, (f - w[0].0) / (w[1].0 - w[0].0));
        }
    }
    STOPS[4].1
}

/// Spacing of the thin terrain contours on the map [m].
pub const CONTOUR_STEP_M: f64 = 250.0;

/// The raster of the mission map: hillshade (sun from the north-west at 45°)
/// over a hypsometric tint, the terrain shadow at the start darkened blue,
/// contours every [`CONTOUR_STEP_M`] and the cloud-top contour in cyan.
/// `w × h` pixels covering `extent` (x0, x1, y0, y1) [m], RGB rows from the north.
pub fn map_raster(d: &MissionData, extent: (f64, f64, f64, f64), w: u32, h: u32) -> Vec<u8> {
    let (x0, x1, y0, y1) = extent;
    let t = d.terrain;
    let (hmin, hmax) = (t.min_height_m(), t.max_height_m());
    let span = (hmax - hmin).max(1.0);
    let (w, h) = (w as usize, h as usize);
    let px = (x1 - x0) / w as f64;
    let py = (y1 - y0) / h as f64;
    let mut height = vec![f64::NAN; w * h];
    for j in 0..h {
        let y = y1 - (j as f64 + 0.5) * py;
        for i in 0..w {
            let x = x0 + (i as f64 + 0.5) * px;
            height[j * w + i] = t.height_at_m(x, y).unwrap_or(f64::NAN);
        }
    }
    let at = |i: usize, j: usize| height[j.min(h - 1) * w + i.min(w - 1)];
    // Sun for the hillshade: azimuth 315° (north-west), elevation 45°.
    let (az, el) = (315f64.to_radians(), 45f64.to_radians());
    let sun = (az.sin() * el.cos(), az.cos() * el.cos(), el.sin());
    let mut out = vec![255u8; w * h * 3];
    for j in 0..h {
        let y = y1 - (j as f64 + 0.5) * py;
        for i in 0..w {
            let z = at(i, j);
            if !z.is_finite() {
                continue;
            }
            let x = x0 + (i as f64 + 0.5) * px;
            let dzdx = (at(i + 1, j) - at(i.saturating_sub(1), j)) / (2.0 * px);
            let dzdy = (at(i, j.saturating_sub(1)) - at(i, j + 1)) / (2.0 * py);
            let (nx, ny, nz) = (-dzdx, -dzdy, 1.0);
            let n = (nx * nx + ny * ny + nz * nz).sqrt();
            let shade = ((nx * sun.0 + ny * sun.1 + nz * sun.2) / n).max(0.0);
            let (mut r, mut g, mut b) = terrain_colour((z - hmin) / span);
            let k = 0.35 + 0.75 * shade;
            r *= k;
            g *= k;
            b *= k;
            if !(d.surface_lit_at_start)(x, y) {
                (r, g, b) = lerp((r, g, b), (25.0, 25.0, 90.0), 0.6);
            }
            let band = |v: f64| (v / CONTOUR_STEP_M).floor();
            let zr = at(i + 1, j);
            let zd = at(i, j + 1);
            if (zr.is_finite() && band(zr) != band(z)) || (zd.is_finite() && band(zd) != band(z)) {
                (r, g, b) = lerp((r, g, b), (40.0, 30.0, 20.0), 0.35);
            }
            if let Some((_, top)) = d.clouds_m {
                let above = |v: f64| v >= top;
                let mut edge = false;
                for (di, dj) in [(1usize, 0usize), (0, 1), (2, 0), (0, 2)] {
                    let v = at(i + di, j + dj);
                    if v.is_finite() && above(v) != above(z) {
                        edge = true;
                    }
                }
                if edge {
                    (r, g, b) = (0.0, 230.0, 255.0);
                }
            }
            let o = (j * w + i) * 3;
            out[o] = r.clamp(0.0, 255.0) as u8;
            out[o + 1] = g.clamp(0.0, 255.0) as u8;
            out[o + 2] = b.clamp(0.0, 255.0) as u8;
        }
    }
    out
}

fn circle_km(c: [f64; 3], r_m: f64) -> Vec<(f64, f64)> {
    (0..=72)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 72.0;
            (
                (c[0] + r_m * a.cos()) / 1000.0,
                (c[1] + r_m * a.sin()) / 1000.0,
            )
        })
        .collect()
}

pub(crate) fn font(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().into()
}

/// A symbol of a figure's own legend.
#[derive(Debug, Clone, Copy)]
pub enum Symbol {
    /// A line of this colour and width.
    Line(RGBColor, u32),
    /// A filled box.
    Band(RGBColor),
    /// A filled dot.
    Dot(RGBColor),
    /// A ring.
    Ring(RGBColor),
    /// A filled triangle.
    Triangle(RGBColor),
    /// A cross.
    Cross(RGBColor),
}

/// Draws a legend as a grid of `columns` entries per row on `area` (outside
/// the plots, so that it never hides data).
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Symbol)],
    columns: usize,
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let cw = (w as i32 - 20) / columns.max(1) as i32;
    for (k, (label, sym)) in entries.iter().enumerate() {
        let x = 10 + (k % columns) as i32 * cw;
        let y = 6 + (k / columns) as i32 * 20;
        let (xm, ym) = (x + 13, y + 8);
        match *sym {
            Symbol::Line(c, width) => area
                .draw(&PathElement::new(
                    vec![(x, ym), (x + 26, ym)],
                    c.stroke_width(width.max(1) + 1),
                ))
                .map_err(err)?,
            Symbol::Band(c) => area
                .draw(&Rectangle::new([(x, y + 2), (x + 26, y + 14)], c.filled()))
                .map_err(err)?,
            Symbol::Dot(c) => area
                .draw(&Circle::new((xm, ym), 5, c.filled()))
                .map_err(err)?,
            Symbol::Ring(c) => area
                .draw(&Circle::new((xm, ym), 6, c.stroke_width(2)))
                .map_err(err)?,
            Symbol::Triangle(c) => area
                .draw(&TriangleMarker::new((xm, ym), 7, c.filled()))
                .map_err(err)?,
            Symbol::Cross(c) => area
                .draw(&Cross::new((xm, ym), 5, c.stroke_width(2)))
                .map_err(err)?,
        }
        area.draw(&Text::new(label.clone(), (x + 34, y), font(13.0)))
            .map_err(err)?;
    }
    Ok(())
}

/// The traces in drawing order: Algorithm 3, then 2, then 1.
fn drawing_order(traces: &[Trace]) -> Vec<&Trace> {
    let mut v: Vec<&Trace> = traces.iter().collect();
    v.sort_by_key(|t| std::cmp::Reverse(t.method.line_width_px()));
    v
}

fn trace_legend(traces: &[Trace]) -> Vec<(String, Symbol)> {
    traces
        .iter()
        .map(|t| {
            (
                t.method.label().to_string(),
                Symbol::Line(method_colour(t.method), t.method.line_width_px().min(4)),
            )
        })
        .collect()
}

/// Figure 10, top view: the mission map.
pub struct MissionMap<'a>(pub &'a MissionData<'a>);

const MAP_PLOT_W: u32 = 900;
const MAP_LEFT: u32 = 70;
const MAP_RIGHT: u32 = 150;
const MAP_TOP: u32 = 50;
const MAP_BOTTOM: u32 = 55;
const MAP_LEGEND_H: u32 = 84;

impl MissionMap<'_> {
    fn extent_m(&self) -> (f64, f64, f64, f64) {
        self.0.terrain.extent_m()
    }
    fn plot_h(&self) -> u32 {
        let (x0, x1, y0, y1) = self.extent_m();
        ((MAP_PLOT_W as f64) * (y1 - y0) / (x1 - x0))
            .round()
            .max(100.0) as u32
    }
    fn legend(&self) -> Vec<(String, Symbol)> {
        let d = self.0;
        let depot = match d.start_in_air_m {
            None => "depot (start and end)",
            Some(_) => "depot (end)",
        };
        let mut v = vec![(depot.to_string(), Symbol::Triangle(BLACK))];
        if d.start_in_air_m.is_some() {
            v.push((
                "start in the air (re-plan)".to_string(),
                Symbol::Cross(BLACK),
            ));
        }
        v.extend(vec![
            ("site, in visiting order".to_string(), Symbol::Dot(BLACK)),
            (
                format!(
                    "site neighbourhood (radius {:.1} km)",
                    d.neighbourhood_radius_m / 1000.0
                ),
                Symbol::Ring(RGBColor(120, 120, 120)),
            ),
            (
                format!("terrain in shadow at {}", d.start_label),
                Symbol::Band(RGBColor(40, 40, 110)),
            ),
        ]);
        if let Some((_, top)) = d.clouds_m {
            v.push((
                format!("cloud-top contour ({top:.0} m)"),
                Symbol::Line(RGBColor(0, 210, 240), 2),
            ));
        }
        if d.flight_region_m.is_some() {
            v.push((
                "flight region (the sites' box plus the margin)".to_string(),
                Symbol::Line(BLACK, 1),
            ));
        }
        v.push((
            format!("terrain contours every {CONTOUR_STEP_M:.0} m"),
            Symbol::Line(RGBColor(90, 70, 50), 0),
        ));
        v.extend(trace_legend(&d.traces));
        v
    }
}

impl Figure for MissionMap<'_> {
    fn size(&self) -> (u32, u32) {
        (
            MAP_LEFT + MAP_PLOT_W + MAP_RIGHT + 20,
            MAP_TOP + self.plot_h() + MAP_BOTTOM + 10 + MAP_LEGEND_H,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let d = self.0;
        let (x0, x1, y0, y1) = self.extent_m();
        let (w, h) = self.size();
        let (top, legend_area) = root.split_vertically(h - MAP_LEGEND_H);
        draw_legend(&legend_area, &self.legend(), 3)?;
        let (main, bar) = top.split_horizontally(w - MAP_RIGHT);
        let mut chart = ChartBuilder::on(&main)
            .caption(
                format!(
                    "Mission map: terrain, its shadow at the start ({}), trajectories",
                    d.start_label
                ),
                font(19.0),
            )
            .margin_top(10)
            .margin_left(10)
            .margin_right(if d.frame.is_some() { 70 } else { 10 })
            .x_label_area_size(MAP_BOTTOM - 10)
            .y_label_area_size(MAP_LEFT - 10)
            .build_cartesian_2d(x0 / 1000.0..x1 / 1000.0, y0 / 1000.0..y1 / 1000.0)
            .map_err(err)?;
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let raster = map_raster(d, (x0, x1, y0, y1), pw, ph);
        if let Some(img) =
            BitMapElement::with_owned_buffer((x0 / 1000.0, y1 / 1000.0), (pw, ph), raster)
        {
            chart.draw_series(std::iter::once(img)).map_err(err)?;
        }
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x [km east]")
            .y_desc("y [km north]")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(font(14.0))
            .axis_desc_style(font(15.0))
            .draw()
            .map_err(err)?;
        if let Some(frame) = d.frame {
            draw_geographic_ticks(&main, &chart, &frame, (x0, x1, y0, y1))?;
        }
        // The flight region, where the DEM is flown only in the mission's region.
        if let Some((rx0, rx1, ry0, ry1)) = d.flight_region_m {
            let corners = [(rx0, ry0), (rx1, ry0), (rx1, ry1), (rx0, ry1), (rx0, ry0)];
            chart
                .draw_series(std::iter::once(PathElement::new(
                    corners
                        .iter()
                        .map(|(x, y)| (x / 1000.0, y / 1000.0))
                        .collect::<Vec<_>>(),
                    BLACK.stroke_width(1),
                )))
                .map_err(err)?;
        }
        // Neighbourhoods.
        for (_, p) in &d.sites {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    circle_km(*p, d.neighbourhood_radius_m),
                    WHITE.stroke_width(2),
                )))
                .map_err(err)?;
        }
        // Trajectories: Algorithm 3 widest and first.
        for tr in drawing_order(&d.traces) {
            let c = method_colour(tr.method);
            let pts: Vec<(f64, f64)> = tr
                .x_m
                .iter()
                .zip(&tr.y_m)
                .step_by(2)
                .map(|(x, y)| (x / 1000.0, y / 1000.0))
                .collect();
            chart
                .draw_series(LineSeries::new(
                    pts,
                    c.stroke_width(tr.method.line_width_px()),
                ))
                .map_err(err)?;
        }
        let km_per_px = (x1 - x0) / 1000.0 / pw as f64;
        // The wind at the cruise altitude: grey arrows, the strongest as long as
        // a twentieth of the map, each in proportion to its speed.
        let (wind_z_m, arrows) = (d.wind_arrows.altitude_m, &d.wind_arrows.arrows);
        let strongest = arrows
            .iter()
            .map(|(_, w)| w[0].hypot(w[1]))
            .fold(0.0, f64::max);
        if strongest > 0.0 {
            let grey = RGBColor(90, 90, 90);
            let km_per_m_s = (x1 - x0) / 1000.0 / 20.0 / strongest;
            for (p, w) in arrows {
                let speed = w[0].hypot(w[1]);
                if speed == 0.0 {
                    continue;
                }
                let tail = (p[0] / 1000.0, p[1] / 1000.0);
                let tip = (tail.0 + w[0] * km_per_m_s, tail.1 + w[1] * km_per_m_s);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![tail, tip],
                        grey.stroke_width(2),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        arrow_head_km(tip, (w[0] / speed, w[1] / speed), 8.0 * km_per_px),
                        grey.stroke_width(2),
                    )))
                    .map_err(err)?;
            }
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("wind at {wind_z_m:.0} m (grey): up to {strongest:.1} m/s"),
                    (x0 / 1000.0 + 6.0 * km_per_px, y1 / 1000.0 - 6.0 * km_per_px),
                    font(15.0).color(&BLACK),
                )))
                .map_err(err)?;
        }
        // Where the tours diverge they stay apart to the eye: an arrow every
        // twelfth of the map's width along each, and a ring at each visit.
        let arrow_every_km = (x1 - x0).max(y1 - y0) / 1000.0 / 12.0;
        for tr in drawing_order(&d.traces) {
            let c = method_colour(tr.method);
            for (tip, dir) in direction_marks(&tr.x_m, &tr.y_m, arrow_every_km * 1000.0) {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        arrow_head_km(tip, dir, 11.0 * km_per_px),
                        c.stroke_width(3),
                    )))
                    .map_err(err)?;
            }
            let visits = tr.visits_h.iter().filter_map(|&t| {
                let i = tr.t_h.partition_point(|&s| s < t);
                Some((tr.x_m.get(i)? / 1000.0, tr.y_m.get(i)? / 1000.0))
            });
            chart
                .draw_series(visits.map(|p| Circle::new(p, 7, c.stroke_width(2))))
                .map_err(err)?;
        }
        // Sites (with a label on a light box) and depot.
        for (k, (name, p)) in d.sites.iter().enumerate() {
            let at = (p[0] / 1000.0, p[1] / 1000.0);
            chart
                .draw_series(std::iter::once(Circle::new(at, 5, BLACK.filled())))
                .map_err(err)?;
            let label = format!("{} {}", k + 1, name);
            let wpx = 7.3 * label.chars().count() as f64 + 6.0;
            let (lx, ly) = (at.0 + 8.0 * km_per_px, at.1 + 8.0 * km_per_px);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(lx, ly + 20.0 * km_per_px), (lx + wpx * km_per_px, ly)],
                    WHITE.mix(0.8).filled(),
                )))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    (lx + 3.0 * km_per_px, ly + 18.0 * km_per_px),
                    font(14.0).color(&BLACK),
                )))
                .map_err(err)?;
        }
        let depot = (d.depot_m[0] / 1000.0, d.depot_m[1] / 1000.0);
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                depot,
                9,
                BLACK.filled(),
            )))
            .map_err(err)?;
        if let Some(s) = d.start_in_air_m {
            chart
                .draw_series(std::iter::once(Cross::new(
                    (s[0] / 1000.0, s[1] / 1000.0),
                    7,
                    BLACK.stroke_width(3),
                )))
                .map_err(err)?;
        }
        self.draw_height_bar(&bar)
    }
}

/// Figure 12's K axis: from the first K to the last, with 6 % of the span
/// (at least 0.6 % of the last K) on either side, never below 0.
pub fn k_axis(k_min: f64, k_max: f64) -> std::ops::Range<f64> {
    let pad = 0.06 * (k_max - k_min).max(k_max * 0.1);
    (k_min - pad).max(0.0)..k_max + pad
}

/// Points every `spacing_m` [m] of path length along the polyline `xs`, `ys`
/// [m], each with the unit direction of travel there: where a tour's
/// direction-of-travel arrows go, in km.
pub fn direction_marks(xs: &[f64], ys: &[f64], spacing_m: f64) -> Vec<((f64, f64), (f64, f64))> {
    let mut marks = Vec::new();
    if spacing_m.is_nan() || spacing_m <= 0.0 {
        return marks;
    }
    let mut next = spacing_m;
    let mut walked = 0.0;
    for i in 1..xs.len().min(ys.len()) {
        let (dx, dy) = (xs[i] - xs[i - 1], ys[i] - ys[i - 1]);
        let len = dx.hypot(dy);
        if len <= 0.0 {
            continue;
        }
        while walked + len >= next {
            let f = (next - walked) / len;
            let at = ((xs[i - 1] + f * dx) / 1000.0, (ys[i - 1] + f * dy) / 1000.0);
            marks.push((at, (dx / len, dy / len)));
            next += spacing_m;
        }
        walked += len;
    }
    marks
}

/// An open arrowhead at `tip` [km] pointing along the unit vector `dir`,
/// its sides `len_km` long at ±30°: the polyline side–tip–side.
pub fn arrow_head_km(tip: (f64, f64), dir: (f64, f64), len_km: f64) -> Vec<(f64, f64)> {
    let side = |angle: f64| {
        let (s, c) = angle.sin_cos();
        // The backward direction turned by ±angle.
        let (bx, by) = (-dir.0, -dir.1);
        (
            tip.0 + len_km * (bx * c - by * s),
            tip.1 + len_km * (bx * s + by * c),
        )
    };
    let half_angle = std::f64::consts::FRAC_PI_6;
    vec![side(half_angle), tip, side(-half_angle)]
}

/// Latitude and longitude ticks on the top edge (inside) and the right edge
/// (outside) of the map, at
/// round values: each tick where that meridian crosses the top edge (or that
/// parallel the right edge) in the scenario's local frame, so that the ticks
/// are exact although the frame's grid is not the graticule.
fn draw_geographic_ticks<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    frame: &solar_uav_world::geodesy::LocalFrame,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Result<(), String> {
    let geo = |x: f64, y: f64| frame.to_geographic(x, y);
    let (Some((_, lon_a)), Some((_, lon_b)), Some((lat_a, _)), Some((lat_b, _))) =
        (geo(x0, y1), geo(x1, y1), geo(x1, y0), geo(x1, y1))
    else {
        return Ok(());
    };
    let step = |span: f64| {
        let raw = span.abs() / 5.0;
        let mag = 10f64.powf(raw.log10().floor());
        [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(mag * 10.0)
    };
    let decimals = |s: f64| (-s.log10().floor()).max(0.0) as usize;
    let style = font(13.0);
    let ink = BLACK.stroke_width(1);
    // Meridians across the top edge: bisect x for each round longitude.
    let lon_step = step(lon_b - lon_a);
    let mut lon = (lon_a.min(lon_b) / lon_step).ceil() * lon_step;
    while lon <= lon_a.max(lon_b) {
        if let Some(x) = bisect(x0, x1, |x| geo(x, y1).map(|g| g.1 - lon)) {
            let (px, py) = chart.backend_coord(&(x / 1000.0, y1 / 1000.0));
            // Inside the top edge, on a light box (the caption is above it).
            area.draw(&PathElement::new(vec![(px, py), (px, py + 6)], ink))
                .map_err(err)?;
            area.draw(&Rectangle::new(
                [(px - 30, py + 7), (px + 34, py + 24)],
                WHITE.mix(0.8).filled(),
            ))
            .map_err(err)?;
            area.draw(&Text::new(
                format!(
                    "{:.*}° {}",
                    decimals(lon_step),
                    lon.abs(),
                    if lon < 0.0 { 'W' } else { 'E' }
                ),
                (px - 27, py + 9),
                style.clone(),
            ))
            .map_err(err)?;
        }
        lon += lon_step;
    }
    // Parallels across the right edge.
    let lat_step = step(lat_b - lat_a);
    let mut lat = (lat_a.min(lat_b) / lat_step).ceil() * lat_step;
    while lat <= lat_a.max(lat_b) {
        if let Some(y) = bisect(y0, y1, |y| geo(x1, y).map(|g| g.0 - lat)) {
            let (px, py) = chart.backend_coord(&(x1 / 1000.0, y / 1000.0));
            area.draw(&PathElement::new(vec![(px, py), (px + 6, py)], ink))
                .map_err(err)?;
            area.draw(&Text::new(
                format!(
                    "{:.*}° {}",
                    decimals(lat_step),
                    lat.abs(),
                    if lat < 0.0 { 'S' } else { 'N' }
                ),
                (px + 9, py - 7),
                style.clone(),
            ))
            .map_err(err)?;
        }
        lat += lat_step;
    }
    Ok(())
}

/// The root of `f` on [a, b] by bisection (60 halvings), if `f` changes sign
/// there or is zero at an end; `None` where `f` is undefined or keeps its sign.
fn bisect(a: f64, b: f64, f: impl Fn(f64) -> Option<f64>) -> Option<f64> {
    let (mut lo, mut hi) = (a, b);
    let (mut f_lo, f_hi) = (f(lo)?, f(hi)?);
    if f_lo == 0.0 {
        return Some(lo);
    }
    if f_hi == 0.0 {
        return Some(hi);
    }
    if f_lo.signum() == f_hi.signum() {
        return None;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let f_mid = f(mid)?;
        if f_mid.signum() == f_lo.signum() {
            lo = mid;
            f_lo = f_mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

impl MissionMap<'_> {
    /// The colour bar of the terrain heights, with the cloud top marked.
    fn draw_height_bar<DB: DrawingBackend>(
        &self,
        bar: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let d = self.0;
        let (hmin, hmax) = (d.terrain.min_height_m(), d.terrain.max_height_m());
        let mut cb = ChartBuilder::on(bar)
            .margin_top(MAP_TOP + 10)
            .margin_bottom(MAP_BOTTOM + 10)
            .margin_right(70)
            .y_label_area_size(0)
            .right_y_label_area_size(60)
            .caption("height [m]", font(14.0))
            .build_cartesian_2d(0.0..1.0, hmin..hmax)
            .map_err(err)?
            .set_secondary_coord(0.0..1.0, hmin..hmax);
        let steps = 120;
        cb.draw_series((0..steps).map(|k| {
            let a = hmin + (hmax - hmin) * k as f64 / steps as f64;
            let b = hmin + (hmax - hmin) * (k + 1) as f64 / steps as f64;
            let (r, g, bl) = terrain_colour((k as f64 + 0.5) / steps as f64);
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                RGBColor(r as u8, g as u8, bl as u8).filled(),
            )
        }))
        .map_err(err)?;
        if let Some((_, top)) = d.clouds_m {
            if top > hmin && top < hmax {
                cb.draw_series(std::iter::once(PathElement::new(
                    vec![(0.0, top), (1.0, top)],
                    RGBColor(0, 200, 230).stroke_width(3),
                )))
                .map_err(err)?;
            }
        }
        cb.configure_secondary_axes()
            .label_style(font(13.0))
            .y_labels(8)
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(err)?;
        Ok(())
    }
}

/// The y range [m] of the altitude profile.
fn profile_range(d: &MissionData) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for tr in &d.traces {
        for v in tr.z_m.iter().chain(tr.ground_m.iter()) {
            if v.is_finite() {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if let Some((_, top)) = d.clouds_m {
        hi = hi.max(top);
    }
    let pad = 0.05 * (hi - lo).max(100.0);
    (lo - pad, hi + pad)
}

fn max_t_h(traces: &[Trace]) -> f64 {
    traces
        .iter()
        .filter_map(|t| t.t_h.last().copied())
        .fold(0.1, f64::max)
}

/// A lighter tone of `c` (towards white by `f`).
fn lighter(c: RGBColor, f: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * f) as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

pub(crate) const GRID_LIGHT: RGBColor = RGBColor(246, 246, 246);
pub(crate) const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);

/// Figure 10, side view: altitude against time, the terrain under the UAV and the cloud layer.
pub struct AltitudeProfile<'a>(pub &'a MissionData<'a>);

impl Figure for AltitudeProfile<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 600)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let d = self.0;
        let (lo, hi) = profile_range(d);
        let t_max = max_t_h(&d.traces) * 1.02;
        let (title, rest) = root.split_vertically(34);
        title
            .titled(
                &format!("Altitude profile (start {})", d.start_label),
                font(19.0),
            )
            .map_err(err)?;
        let (legend_area, plot) = rest.split_vertically(70);
        let cloud = RGBColor(200, 212, 228);
        let mut entries = Vec::new();
        for tr in drawing_order(&d.traces).into_iter().rev() {
            entries.push((
                format!("UAV, {}", tr.method.label()),
                Symbol::Line(method_colour(tr.method), tr.method.line_width_px().min(4)),
            ));
        }
        for tr in drawing_order(&d.traces).into_iter().rev() {
            entries.push((
                format!(
                    "terrain under it, {}",
                    tr.method
                        .label()
                        .split(' ')
                        .take(2)
                        .collect::<Vec<_>>()
                        .join(" ")
                ),
                Symbol::Line(lighter(method_colour(tr.method), 0.45), 0),
            ));
        }
        if let Some((low, top)) = d.clouds_m {
            entries.push((
                format!("cloud layer {low:.0}–{top:.0} m (harvest attenuated below its top)"),
                Symbol::Band(cloud),
            ));
        }
        if d.ceiling_m.is_finite() && d.ceiling_m > lo && d.ceiling_m < hi {
            entries.push((
                format!("ceiling {:.0} m", d.ceiling_m),
                Symbol::Line(CEILING, 2),
            ));
        }
        entries.push((
            "site visit: the neighbourhood's height band".to_string(),
            Symbol::Line(BAND, 4),
        ));
        draw_legend(&legend_area, &entries, 3)?;
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_max, lo..hi)
            .map_err(err)?;
        if let Some((low, top)) = d.clouds_m {
            let (a, b) = (low.max(lo), top.min(hi));
            if b > a {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, a), (t_max, b)],
                        cloud.mix(0.5).filled(),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(0.0, b), (t_max, b)],
                        RGBColor(110, 130, 160).stroke_width(1),
                    )))
                    .map_err(err)?;
            }
        }
        chart
            .configure_mesh()
            .x_desc("time since the start [h]")
            .y_desc("altitude [m above sea level]")
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(font(14.0))
            .axis_desc_style(font(15.0))
            .light_line_style(GRID_LIGHT.mix(0.0))
            .bold_line_style(GRID_BOLD)
            .draw()
            .map_err(err)?;
        for tr in drawing_order(&d.traces) {
            let c = lighter(method_colour(tr.method), 0.45);
            let ground = simplify(&tr.t_h, &tr.ground_m, (hi - lo) * 0.001);
            chart
                .draw_series(LineSeries::new(
                    ground.into_iter().filter(|(_, g)| g.is_finite()),
                    c.stroke_width(1),
                ))
                .map_err(err)?;
        }
        if d.ceiling_m.is_finite() && d.ceiling_m > lo && d.ceiling_m < hi {
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, d.ceiling_m), (t_max, d.ceiling_m)],
                    8,
                    5,
                    CEILING.stroke_width(2),
                ))
                .map_err(err)?;
        }
        // At each visit, the band of altitudes of the neighbourhood entered.
        let site_z: Vec<f64> = d
            .sites
            .iter()
            .map(|s| s.1[2])
            .chain(std::iter::once(d.depot_m[2]))
            .collect();
        for tr in drawing_order(&d.traces) {
            for (&t, &z) in tr.visits_h.iter().zip(&site_z) {
                let (a, b) = (
                    (z + d.neighbourhood_band_m.0).max(lo),
                    (z + d.neighbourhood_band_m.1).min(hi),
                );
                if b > a {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(t, a), (t, b)],
                            BAND.mix(0.7).stroke_width(4),
                        )))
                        .map_err(err)?;
                }
            }
        }
        for tr in drawing_order(&d.traces) {
            let c = method_colour(tr.method);
            let pts = simplify(&tr.t_h, &tr.z_m, (hi - lo) * 0.0005);
            chart
                .draw_series(LineSeries::new(
                    pts,
                    c.stroke_width(tr.method.line_width_px()),
                ))
                .map_err(err)?;
            let visits = tr.visits_h.iter().filter_map(|&t| {
                let i = tr.t_h.partition_point(|&s| s < t);
                tr.z_m.get(i).map(|&z| (t, z))
            });
            chart
                .draw_series(visits.map(|p| Circle::new(p, 5, c.filled())))
                .map_err(err)?;
        }
        Ok(())
    }
}

/// The ceiling's dashed line in the altitude profile.
const CEILING: RGBColor = RGBColor(170, 40, 40);
/// The neighbourhoods' height bands at the visits.
const BAND: RGBColor = RGBColor(90, 150, 90);

/// Figure 11: consumption power, harvesting power and residual energy on one time axis.
pub struct PowerEnergy<'a>(pub &'a MissionData<'a>);

impl Figure for PowerEnergy<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 1000)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let d = self.0;
        let t_max = max_t_h(&d.traces) * 1.02;
        let (title, rest) = root.split_vertically(34);
        title
            .titled(
                &format!("Power and energy (start {})", d.start_label),
                font(19.0),
            )
            .map_err(err)?;
        let (legend_area, rest) = rest.split_vertically(30);
        draw_legend(&legend_area, &trace_legend(&d.traces), 3)?;
        let panels = rest.split_evenly((3, 1));
        type Pick = fn(&Trace) -> &Vec<f64>;
        let specs: [(&str, &str, Pick); 3] = [
            (
                "(a) consumption power P_m + P_0",
                "power [W]",
                |t: &Trace| &t.consumed_w,
            ),
            (
                "(b) harvesting power (0: in the terrain's shadow)",
                "power [W]",
                |t: &Trace| &t.solar_w,
            ),
            (
                "(c) residual energy (dashed: E_max and the floor; dots: site visits)",
                "energy [Wh]",
                |t: &Trace| &t.energy_wh,
            ),
        ];
        for (k, (panel, (caption, ydesc, pick))) in panels.iter().zip(specs).enumerate() {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for tr in &d.traces {
                for v in pick(tr) {
                    if v.is_finite() {
                        lo = lo.min(*v);
                        hi = hi.max(*v);
                    }
                }
            }
            if !lo.is_finite() {
                (lo, hi) = (0.0, 1.0);
            }
            if k == 2 {
                hi = hi.max(d.e_max_wh);
            }
            lo = lo.min(0.0);
            let hi = hi + 0.08 * (hi - lo).max(1.0);
            let mut chart = ChartBuilder::on(panel)
                .caption(caption, font(16.0))
                .margin(8)
                .margin_left(12)
                .x_label_area_size(if k == 2 { 42 } else { 30 })
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..t_max, lo..hi)
                .map_err(err)?;
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(ydesc)
                .y_label_formatter(&|v| format!("{v:.0}"))
                .label_style(font(13.0))
                .axis_desc_style(font(14.0))
                .light_line_style(GRID_LIGHT.mix(0.0))
                .bold_line_style(GRID_BOLD);
            if k == 2 {
                mesh.x_desc("time since the start [h]");
            }
            mesh.draw().map_err(err)?;
            for tr in drawing_order(&d.traces) {
                let c = method_colour(tr.method);
                let pts = simplify(&tr.t_h, pick(tr), (hi - lo) * 0.002);
                let w = if k == 2 {
                    tr.method.line_width_px()
                } else {
                    tr.method.line_width_px().div_ceil(2)
                };
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(w)))
                    .map_err(err)?;
            }
            if k == 2 {
                draw_energy_limits_and_visits(&mut chart, d, t_max)?;
            }
        }
        Ok(())
    }
}

/// On the residual-energy panel: dashed lines at E_max and at the floor the
/// tour must stay above (0 or the reserve), and a dot on each tour's energy
/// curve at each site visit (the entry into its neighbourhood).
fn draw_energy_limits_and_visits<DB: DrawingBackend>(
    chart: &mut ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    d: &MissionData,
    t_max: f64,
) -> Result<(), String> {
    let limit = RGBColor(90, 90, 90);
    for level in [d.e_max_wh, d.energy_floor_wh] {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, level), (t_max, level)],
                6,
                4,
                limit.stroke_width(1),
            ))
            .map_err(err)?;
    }
    for tr in drawing_order(&d.traces) {
        let c = method_colour(tr.method);
        let dots = tr.visits_h.iter().filter_map(|&t| {
            let i = tr.t_h.partition_point(|&s| s < t);
            tr.energy_wh.get(i).map(|&e| (t, e))
        });
        chart
            .draw_series(dots.map(|p| Circle::new(p, 4, c.filled())))
            .map_err(err)?;
    }
    Ok(())
}

/// Drops the points of a polyline that lie within `tol` (in y) of the chord
/// between their neighbours kept (Ramer–Douglas–Peucker in y), keeping the
/// first and last: a 1 s trace of several hours becomes a few thousand points
/// without losing a shadow dip.
pub fn simplify(x: &[f64], y: &[f64], tol: f64) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n < 3 {
        return (0..n).map(|i| (x[i], y[i])).collect();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (xa, ya, xb, yb) = (x[a], y[a], x[b], y[b]);
        let mut worst = (0.0, a);
        for i in a + 1..b {
            let t = if xb > xa {
                (x[i] - xa) / (xb - xa)
            } else {
                0.0
            };
            let dev = (y[i] - (ya + t * (yb - ya))).abs();
            if dev > worst.0 || !dev.is_finite() {
                worst = (if dev.is_finite() { dev } else { f64::INFINITY }, i);
            }
        }
        if worst.0 > tol {
            keep[worst.1] = true;
            stack.push((a, worst.1));
            stack.push((worst.1, b));
        }
    }
    (0..n).filter(|&i| keep[i]).map(|i| (x[i], y[i])).collect()
}

/// Figure 12 from the K sweep.
pub struct Figure12<'a>(pub &'a [KPoint]);

fn spread_range(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (a, b) in points {
        if a.is_finite() {
            lo = lo.min(a);
        }
        if b.is_finite() {
            hi = hi.max(b);
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.1 * (hi - lo).max(0.5);
    (lo - pad, hi + pad)
}

impl Figure for Figure12<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 560)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let pts = self.0;
        let k_max = pts.iter().map(|p| p.k).max().unwrap_or(1) as f64;
        let k_min = pts.iter().map(|p| p.k).min().unwrap_or(0) as f64;
        let k_range = k_axis(k_min, k_max);
        let seeds = pts.iter().map(|p| p.cases).max().unwrap_or(0);
        let (title, rest) = root.split_vertically(34);
        title
            .titled(
                &format!("Impact of K: {seeds} seeds per point, mean with bars from min to max"),
                font(18.0),
            )
            .map_err(err)?;
        let (legend_area, rest) = rest.split_vertically(30);
        let names = K_METHODS;
        let mut entries: Vec<(String, Symbol)> = names
            .iter()
            .map(|n| (n.label().to_string(), Symbol::Line(method_colour(*n), 2)))
            .collect();
        entries.push((
            "n/m: tours found in n of m seeds".to_string(),
            Symbol::Dot(RGBColor(120, 120, 120)),
        ));
        draw_legend(&legend_area, &entries, 3)?;
        let (left, right) = rest.split_horizontally(600);
        type Stat = fn(&KPoint) -> (f64, f64, f64, f64);
        let panels: [(&DrawingArea<DB, Shift>, &str, &str, Stat); 2] = [
            (
                &left,
                "(a) residual energy at the end of the tour",
                "residual energy [Wh]",
                |p: &KPoint| p.residual,
            ),
            (
                &right,
                "(b) computation time of the trees (measured)",
                "computation time [s]",
                |p: &KPoint| p.time,
            ),
        ];
        for (area, caption, ydesc, stat) in panels {
            let (lo, hi) = spread_range(pts.iter().map(|p| (stat(p).2, stat(p).3)));
            let lo = if ydesc.starts_with("computation") {
                0.0
            } else {
                lo
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, font(16.0))
                .margin(10)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(k_range.clone(), lo..hi)
                .map_err(err)?;
            draw_sweep_mesh(&mut chart, "K, samples per tree", ydesc, &|v| {
                format!("{v:.0}")
            })?;
            for (j, name) in names.iter().enumerate() {
                let c = method_colour(*name);
                let mine: Vec<&KPoint> = pts.iter().filter(|p| p.method == *name).collect();
                // Offset the two algorithms slightly so their bars do not hide each other.
                let dx = (j as f64 - 0.5) * k_max * 0.01;
                let line: Vec<(f64, f64)> = mine
                    .iter()
                    .filter(|p| stat(p).0.is_finite())
                    .map(|p| (p.k as f64 + dx, stat(p).0))
                    .collect();
                chart
                    .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
                    .map_err(err)?;
                chart
                    .draw_series(
                        line.iter()
                            .map(|&(x, y)| Circle::new((x, y), 4, c.filled())),
                    )
                    .map_err(err)?;
                chart
                    .draw_series(
                        mine.iter()
                            .filter(|p| stat(p).2.is_finite() && stat(p).3 > stat(p).2)
                            .map(|p| {
                                let s = stat(p);
                                ErrorBar::new_vertical(
                                    p.k as f64 + dx,
                                    s.2,
                                    s.0,
                                    s.3,
                                    c.stroke_width(1),
                                    8,
                                )
                            }),
                    )
                    .map_err(err)?;
                if caption.starts_with("(a)") {
                    for p in &mine {
                        if p.feasible < p.cases && stat(p).0.is_finite() {
                            chart
                                .draw_series(std::iter::once(Text::new(
                                    format!("{}/{}", p.feasible, p.cases),
                                    (p.k as f64 + dx + k_max * 0.01, stat(p).0),
                                    font(12.0).color(&RGBColor(90, 90, 90)),
                                )))
                                .map_err(err)?;
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// The grid and axes of a sweep figure's panel: `x_desc` with its labels
/// `x_label`, `y_desc`, light grid lines hidden.
fn draw_sweep_mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    x_desc: &str,
    y_desc: &str,
    x_label: &dyn Fn(&f64) -> String,
) -> Result<(), String> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(x_label)
        .label_style(font(13.0))
        .axis_desc_style(font(14.0))
        .light_line_style(GRID_LIGHT.mix(0.0))
        .bold_line_style(GRID_BOLD)
        .draw()
        .map_err(err)
}

/// Figure 13 from the start-time sweep: the methods of its points.
pub struct Figure13<'a>(pub &'a [StartPoint]);

/// The methods of Figure 13's points, in canonical order ([`START_METHODS`]
/// for no point at all).
fn start_time_methods(pts: &[StartPoint]) -> Vec<Method> {
    let present: Vec<Method> = Method::ALL
        .into_iter()
        .filter(|m| pts.iter().any(|p| p.method == *m))
        .collect();
    if present.is_empty() {
        START_METHODS.to_vec()
    } else {
        present
    }
}

/// Colour of the starts without any tour in Figure 13.
const NO_TOUR_SHADE: RGBColor = RGBColor(230, 120, 120);

/// Figure 13's legend and its entries per row: a line and a "no tour" cross
/// per method, the shading and, over several seeds, the `n/m` labels. Up to
/// two methods (Algorithms 2 and 3), three a row in that order; with more, a
/// column per method (its line above its cross), the rest in a third row.
fn start_time_legend(pts: &[StartPoint]) -> (Vec<(String, Symbol)>, usize) {
    let names = start_time_methods(pts);
    let seeds = pts.iter().map(|p| p.cases).max().unwrap_or(0);
    let lines = names
        .iter()
        .map(|&n| (n.label().to_string(), Symbol::Line(method_colour(n), 2)));
    let crosses = names.iter().map(|&n| {
        (
            format!("no tour, {}", n.label()),
            Symbol::Cross(method_colour(n)),
        )
    });
    let mut others = vec![(
        "start without any tour".to_string(),
        Symbol::Band(lighter(NO_TOUR_SHADE, 0.6)),
    )];
    if seeds > 1 {
        others.push((
            "n/m: tours found in n of m seeds".to_string(),
            Symbol::Dot(RGBColor(120, 120, 120)),
        ));
    }
    if names.len() <= 2 {
        (lines.chain(others).chain(crosses).collect(), 3)
    } else {
        (lines.chain(crosses).chain(others).collect(), names.len())
    }
}

/// Height of Figure 13's legend [px]: 50 for two rows (Algorithms 2 and 3),
/// 20 more for each further row.
fn start_time_legend_h(pts: &[StartPoint]) -> u32 {
    let (entries, columns) = start_time_legend(pts);
    50 + 20 * entries.len().div_ceil(columns).saturating_sub(2) as u32
}

/// `HH:MM` of a time of day in hours.
fn clock(h: f64) -> String {
    hhmm((h * 60.0).round().max(0.0) as u32)
}

impl Figure for Figure13<'_> {
    fn size(&self) -> (u32, u32) {
        // The panels keep their height when the legend grows.
        (1200, 530 + start_time_legend_h(self.0))
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let pts = self.0;
        let h = |p: &StartPoint| f64::from(p.start_min) / 60.0;
        let mut starts: Vec<u32> = pts.iter().map(|p| p.start_min).collect();
        starts.dedup();
        let step_h = starts.windows(2).map(|w| w[1] - w[0]).min().unwrap_or(30) as f64 / 60.0;
        let t0 = pts.iter().map(h).fold(f64::INFINITY, f64::min) - step_h;
        let t1 = pts.iter().map(h).fold(f64::NEG_INFINITY, f64::max) + step_h;
        let (t0, t1) = if t0.is_finite() {
            (t0, t1)
        } else {
            (0.0, 24.0)
        };
        let seeds = pts.iter().map(|p| p.cases).max().unwrap_or(0);
        let (title, rest) = root.split_vertically(34);
        let spread = if seeds > 1 {
            format!(": {seeds} seeds per start, mean with bars from min to max")
        } else {
            String::new()
        };
        title
            .titled(&format!("Impact of the start time{spread}"), font(18.0))
            .map_err(err)?;
        let (legend_area, rest) = rest.split_vertically(start_time_legend_h(pts));
        let shade = NO_TOUR_SHADE;
        let (entries, columns) = start_time_legend(pts);
        draw_legend(&legend_area, &entries, columns)?;
        let (left, right) = rest.split_horizontally(600);
        type Stat = fn(&StartPoint) -> (f64, f64, f64, f64);
        let panels: [(&DrawingArea<DB, Shift>, &str, &str, Stat); 2] = [
            (
                &left,
                "(a) residual energy at the end of the tour",
                "residual energy [Wh]",
                |p: &StartPoint| p.residual,
            ),
            (
                &right,
                "(b) completion time",
                "completion time [h]",
                |p: &StartPoint| p.completion,
            ),
        ];
        let panel = StartTimePanels {
            pts,
            starts: &starts,
            step_h,
            t0,
            t1,
            shade,
        };
        for (area, caption, ydesc, stat) in panels {
            panel.draw(area, caption, ydesc, stat)?;
        }
        Ok(())
    }
}

/// What both panels of Figure 13 share.
struct StartTimePanels<'a> {
    pts: &'a [StartPoint],
    starts: &'a [u32],
    step_h: f64,
    t0: f64,
    t1: f64,
    shade: RGBColor,
}

impl StartTimePanels<'_> {
    /// One panel: `stat` of every method over the start time, starts without
    /// any tour shaded, starts without a method's tour crossed.
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        ydesc: &str,
        stat: fn(&StartPoint) -> (f64, f64, f64, f64),
    ) -> Result<(), String> {
        let StartTimePanels {
            pts,
            starts,
            step_h,
            t0,
            t1,
            shade,
        } = *self;
        let h = |p: &StartPoint| f64::from(p.start_min) / 60.0;
        let names = start_time_methods(pts);
        let (lo, hi) = spread_range(pts.iter().map(|p| (stat(p).2, stat(p).3)));
        let lo = lo.min(0.0);
        let mut chart = ChartBuilder::on(area)
            .caption(caption, font(16.0))
            .margin(10)
            .margin_right(20)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(err)?;
        // Starts where no method has a tour: shaded.
        let none: Vec<u32> = starts
            .iter()
            .copied()
            .filter(|m| {
                pts.iter()
                    .filter(|p| p.start_min == *m)
                    .all(|p| p.feasible == 0)
            })
            .collect();
        chart
            .draw_series(none.iter().map(|&m| {
                let x = f64::from(m) / 60.0;
                Rectangle::new(
                    [(x - step_h / 2.0, lo), (x + step_h / 2.0, hi)],
                    lighter(shade, 0.6).filled(),
                )
            }))
            .map_err(err)?;
        draw_sweep_mesh(&mut chart, "start time [local]", ydesc, &|v| clock(*v))?;
        for (j, name) in names.iter().enumerate() {
            let c = method_colour(*name);
            let mine: Vec<&StartPoint> = pts.iter().filter(|p| p.method == *name).collect();
            // Offset the methods slightly (centred) so their bars do not hide each other.
            let dx = (j as f64 - (names.len() - 1) as f64 / 2.0) * 0.05;
            // Lines broken where a start has no tour.
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for p in &mine {
                if stat(p).0.is_finite() {
                    if let Some(r) = runs.last_mut() {
                        r.push((h(p) + dx, stat(p).0));
                    }
                } else if runs.last().is_some_and(|r| !r.is_empty()) {
                    runs.push(Vec::new());
                }
            }
            for run in &runs {
                chart
                    .draw_series(LineSeries::new(run.clone(), c.stroke_width(2)))
                    .map_err(err)?;
                chart
                    .draw_series(run.iter().map(|&(x, y)| Circle::new((x, y), 4, c.filled())))
                    .map_err(err)?;
            }
            chart
                .draw_series(
                    mine.iter()
                        .filter(|p| stat(p).2.is_finite() && stat(p).3 > stat(p).2)
                        .map(|p| {
                            let s = stat(p);
                            ErrorBar::new_vertical(h(p) + dx, s.2, s.0, s.3, c.stroke_width(1), 6)
                        }),
                )
                .map_err(err)?;
            // A label where the method found tours for some seeds only, unless a later
            // method has the same count there (Algorithm 3 has a tour exactly when
            // Algorithm 2 has, so of the two only Algorithm 3's points are labelled).
            let same_later = |p: &StartPoint| {
                pts.iter().any(|q| {
                    names[j + 1..].contains(&q.method)
                        && q.start_min == p.start_min
                        && q.feasible == p.feasible
                })
            };
            if caption.starts_with("(a)") {
                for p in &mine {
                    if p.feasible > 0
                        && p.feasible < p.cases
                        && stat(p).0.is_finite()
                        && !same_later(p)
                    {
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!("{}/{}", p.feasible, p.cases),
                                (h(p) + dx + 0.1, stat(p).0 + 0.02 * (hi - lo)),
                                font(12.0).color(&RGBColor(90, 90, 90)),
                            )))
                            .map_err(err)?;
                    }
                }
            }
            let ymark = lo + (0.04 + j as f64 * 0.05) * (hi - lo);
            chart
                .draw_series(
                    mine.iter()
                        .filter(|p| p.feasible == 0)
                        .map(|p| Cross::new((h(p), ymark), 5, c.stroke_width(2))),
                )
                .map_err(err)?;
        }
        Ok(())
    }
}

/// Writes Figure 12 (`fig12_k.{png,svg}`) into `dir`.
pub fn figure12(dir: &Path, points: &[KPoint]) -> Result<Vec<PathBuf>, ReportError> {
    Ok(write_figure(dir, "fig12_k", &Figure12(points))?.0)
}

/// Writes Figure 13 (`fig13_start_time.{png,svg}`) into `dir`.
pub fn figure13(dir: &Path, points: &[StartPoint]) -> Result<Vec<PathBuf>, ReportError> {
    Ok(write_figure(dir, "fig13_start_time", &Figure13(points))?.0)
}

/// Writes the figure of a sweep (Figure 12 or 13) into `dir`; returns the files written.
pub fn sweep_figure(dir: &Path, figure: &SweepFigure) -> Result<Vec<PathBuf>, ReportError> {
    match figure {
        SweepFigure::K(points) => figure12(dir, points),
        SweepFigure::StartTime(points) => figure13(dir, points),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplify_keeps_ends_and_dips_and_drops_flat_runs() {
        // A flat line at 100 W with a 5-sample dip to 0 (a shadow) in the middle.
        let x: Vec<f64> = (0..1000).map(f64::from).collect();
        let y: Vec<f64> = (0..1000)
            .map(|i| if (500..505).contains(&i) { 0.0 } else { 100.0 })
            .collect();
        let s = simplify(&x, &y, 0.2);
        assert_eq!(s.first(), Some(&(0.0, 100.0)));
        assert_eq!(s.last(), Some(&(999.0, 100.0)));
        assert!(s.iter().any(|p| p.1 == 0.0), "the dip survives");
        // Flat runs collapse: the ends, and the two corners at each side of the dip.
        assert!(s.len() <= 8, "{} points", s.len());
    }

    #[test]
    fn svg_text_uses_the_embedded_font() {
        let s = embed_font("<svg width=\"10\">\n<text font-family=\"sans-serif\">a</text>\n</svg>");
        assert!(s.starts_with("<svg width=\"10\">\n<defs><style>@font-face{font-family:'solar-uav DejaVu Sans';src:url(data:font/ttf;base64,AAEAAA"));
        assert!(s.contains("<text font-family=\"'solar-uav DejaVu Sans', sans-serif\">a</text>"));
    }

    #[test]
    fn figure13_shows_the_methods_of_its_points_with_the_default_layout_kept() {
        let point = |method| StartPoint {
            start_min: 780,
            method,
            cases: 2,
            feasible: 1,
            residual: (1.0, f64::NAN, 1.0, 1.0),
            completion: (1.0, f64::NAN, 1.0, 1.0),
        };
        let default: Vec<StartPoint> = START_METHODS.into_iter().map(point).collect();
        assert_eq!(start_time_methods(&default), START_METHODS);
        // Algorithms 2 and 3: six entries, three a row, 580 px high as before `--methods`.
        let (entries, columns) = start_time_legend(&default);
        assert_eq!((entries.len(), columns), (6, 3));
        assert_eq!(Figure13(&default).size(), (1200, 580));
        // Points in any order: the methods in canonical order, a column each.
        let three: Vec<StartPoint> = [Method::Fastest, Method::Shortened, Method::RrtStar]
            .into_iter()
            .map(point)
            .collect();
        assert_eq!(
            start_time_methods(&three),
            [Method::RrtStar, Method::Shortened, Method::Fastest]
        );
        let (entries, columns) = start_time_legend(&three);
        assert_eq!((entries.len(), columns), (8, 3));
        assert_eq!(entries[3].0, "no tour, Algorithm 2 (energy RRT*)");
        assert_eq!(Figure13(&three).size(), (1200, 600));
        assert!(render_svg(&Figure13(&three)).unwrap().starts_with("<svg"));
    }

    #[test]
    fn tint_runs_from_green_to_white() {
        assert_eq!(terrain_colour(0.0), (70.0, 130.0, 70.0));
        assert_eq!(terrain_colour(1.0), (255.0, 255.0, 255.0));
        assert_eq!(terrain_colour(2.0), (255.0, 255.0, 255.0));
    }

    #[test]
    fn the_k_axis_starts_at_the_first_k() {
        // K = 1000 … 40000: span 39000, pad 0.06 × 39000 = 2340.
        let r = k_axis(1000.0, 40_000.0);
        assert_eq!(r, 0.0..42_340.0);
        // K = 20000 … 40000: pad 1200, the axis from 18800, not from 0.
        assert_eq!(k_axis(20_000.0, 40_000.0), 18_800.0..41_200.0);
        // One K: pad 0.06 × 0.1 × 5000 = 30.
        assert_eq!(k_axis(5000.0, 5000.0), 4970.0..5030.0);
    }

    #[test]
    fn direction_marks_fall_every_spacing_along_the_path_with_its_direction() {
        // East 10 km in 1 km steps, then north 2 km: marks every 3 km of path, at 3, 6 and
        // 9 km east heading east, and at 12 km, the end of the northward leg, heading north.
        let mut xs: Vec<f64> = (0..=10).map(|k| f64::from(k) * 1000.0).collect();
        let mut ys = vec![0.0; 11];
        xs.extend([10_000.0, 10_000.0]);
        ys.extend([1000.0, 2000.0]);
        let marks = direction_marks(&xs, &ys, 3000.0);
        assert_eq!(marks.len(), 4);
        for (k, (at, dir)) in marks.iter().take(3).enumerate() {
            assert!(
                (at.0 - 3.0 * (k as f64 + 1.0)).abs() < 1e-12 && at.1 == 0.0,
                "{at:?}"
            );
            assert_eq!(*dir, (1.0, 0.0));
        }
        assert!((marks[3].0 .0 - 10.0).abs() < 1e-12 && (marks[3].0 .1 - 2.0).abs() < 1e-12);
        assert_eq!(marks[3].1, (0.0, 1.0));
        assert!(direction_marks(&xs, &ys, 0.0).is_empty());
    }

    #[test]
    fn an_arrow_head_opens_backwards_at_thirty_degrees() {
        // Pointing east from (0, 0), sides 1 km: back by cos 30° = 0.866, out by ±sin 30° = 0.5.
        let a = arrow_head_km((0.0, 0.0), (1.0, 0.0), 1.0);
        assert_eq!(a[1], (0.0, 0.0));
        for p in [a[0], a[2]] {
            let back = (p.0 + 0.75f64.sqrt()).abs();
            assert!(back < 1e-12 && (p.1.abs() - 0.5).abs() < 1e-12, "{p:?}");
        }
        assert!((a[0].1 + a[2].1).abs() < 1e-12, "one side each way: {a:?}");
    }

    #[test]
    fn bisection_finds_a_sign_change_and_refuses_none() {
        let r = bisect(0.0, 4.0, |x| Some(x * x - 2.0)).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(bisect(0.0, 1.0, |x| Some(x + 1.0)), None);
        assert_eq!(bisect(0.0, 1.0, |_| None), None);
    }
}
