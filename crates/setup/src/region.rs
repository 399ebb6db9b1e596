//! Where a DEM is planned over: the mission's region and the terrain grid
//! around it (docs/MODEL.md, "The mission's region").
//!
//! * The **flight space** (where the trees sample and where the UAV may fly,
//!   for the planner and for the independent check) is, with
//!   `terrain.region = "mission"` (the default), the bounding box of the
//!   depot and the sites plus `terrain.region_margin_m` on every side,
//!   clipped to the DEM; with `"dem"` it is the whole DEM (or the
//!   `terrain.x_min_m` … `y_max_m` bounds).
//! * The **terrain grid** is the flight space plus the terrain that can shade
//!   it: for every sun direction of the mission (azimuth A, elevation e > 0)
//!   terrain farther than `(H_max − H_min) / tan e` toward the sun cannot
//!   rise above a ray from the region, with `H_max` the DEM's highest sample
//!   and `H_min` the lowest sample under the region. The grid reaches that
//!   far toward the sun on each side (capped by the DEM).
//! * The **spacing** is the DEM's native spacing at the region's centre
//!   (rounded to a whole metre), coarsened only when the memory budget
//!   requires it ([`choose_layout`]).

use solar_uav_scenario::{Scenario, ScenarioError, TerrainRegion};
use solar_uav_world::dem::{self, GeoRaster};
use solar_uav_world::geodesy::LocalFrame;
use solar_uav_world::height_field::HeightField;

use crate::budget::{self, GridSize, MemoryEstimate};
use crate::tunables::{SHADOW_SLICE_S, SUBSTEP_S};

/// A rectangle of the local frame: `(x_min, x_max, y_min, y_max)` [m].
pub type Rect = (f64, f64, f64, f64);

/// The factors of the native spacing tried, in order, when the memory budget
/// requires a coarser grid. The coarsest, 4×, turns SRTM 1″ cells (about
/// 30 m) into about 3″ ones; beyond it the grid, which bounds the DEM from
/// above, stands up to `G·c` above it on slopes G, too far for a tour that
/// has to come down to a site.
pub const COARSENING_FACTORS: [f64; 7] = [1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0];

/// How far the sun can be below a sampled elevation between two samples of
/// the caster search [deg]: it moves at most 0.25° a minute, and the samples
/// are half a minute apart.
const SUN_ELEVATION_SLACK_DEG: f64 = 0.25;

/// Step of the caster search's sun samples [s] (the shadow maps' slice
/// mid-times are multiples of it).
const SUN_SAMPLE_STEP_S: f64 = 30.0;

/// The grid a DEM is resampled onto and the flight space inside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemLayout {
    /// The flight space [m]; on grid nodes.
    pub region_m: Rect,
    /// The terrain grid's node extent [m].
    pub grid_m: Rect,
    /// Node spacing [m].
    pub cell_size_m: f64,
    /// Node columns and rows of the terrain grid.
    pub ncols: usize,
    /// Node rows of the terrain grid.
    pub nrows: usize,
    /// True for `terrain.region = "mission"`.
    pub mission: bool,
}

impl DemLayout {
    /// The terrain grid's size.
    pub fn grid_size(&self) -> GridSize {
        GridSize {
            ncols: self.ncols as u64,
            nrows: self.nrows as u64,
            cell_size_m: self.cell_size_m,
        }
    }

    /// The flight region when it is smaller than the grid.
    pub fn flight_region(&self) -> Option<Rect> {
        self.mission.then_some(self.region_m)
    }
}

/// The halo around the flight region over which the planner's clearance map
/// is built [m]: the clearance it proves is for `d_s + V·Δt/2` plus the
/// check's search error (at most a cell), and two cells more for rounding.
pub fn clearance_halo_m(s: &Scenario, cell_size_m: f64) -> f64 {
    s.mission.safety_distance_m + 0.5 * s.aircraft.speed_m_s * SUBSTEP_S + 3.0 * cell_size_m
}

/// The node index range `(i0, i1, j0, j1)` (inclusive) of a grid of `g`
/// nodes from `(x0, y0)` that covers `rect` widened by `halo_m`.
pub fn node_window(
    x0: f64,
    y0: f64,
    g: &GridSize,
    rect: Rect,
    halo_m: f64,
) -> (usize, usize, usize, usize) {
    let c = g.cell_size_m;
    let idx = |v: f64, o: f64, n: u64, up: bool| -> usize {
        let f = (v - o) / c;
        let k = if up { f.ceil() } else { f.floor() };
        (k.max(0.0) as u64).min(n - 1) as usize
    };
    (
        idx(rect.0 - halo_m, x0, g.ncols, false),
        idx(rect.1 + halo_m, x0, g.ncols, true),
        idx(rect.2 - halo_m, y0, g.nrows, false),
        idx(rect.3 + halo_m, y0, g.nrows, true),
    )
}

/// The size of the grid the clearance map is built on: the flight region
/// plus [`clearance_halo_m`], within the terrain grid.
pub fn flight_grid_size(s: &Scenario, x0: f64, y0: f64, g: &GridSize, region: Rect) -> GridSize {
    let (i0, i1, j0, j1) = node_window(x0, y0, g, region, clearance_halo_m(s, g.cell_size_m));
    GridSize {
        ncols: (i1 - i0 + 1).max(2) as u64,
        nrows: (j1 - j0 + 1).max(2) as u64,
        cell_size_m: g.cell_size_m,
    }
}

/// The part of `field` over `rect` widened by `halo_m` (whole nodes).
pub fn crop(field: &HeightField, rect: Rect, halo_m: f64) -> HeightField {
    let g = GridSize::of(field);
    let (i0, i1, j0, j1) = node_window(field.x0_m(), field.y0_m(), &g, rect, halo_m);
    let (i1, j1) = (i1.max(i0 + 1), j1.max(j0 + 1));
    let (i1, j1) = (i1.min(field.ncols() - 1), j1.min(field.nrows() - 1));
    let i0 = i0.min(i1 - 1);
    let j0 = j0.min(j1 - 1);
    let (nc, nr) = (i1 - i0 + 1, j1 - j0 + 1);
    let src = field.heights_m();
    let mut heights = Vec::with_capacity(nc * nr);
    for j in j0..=j1 {
        let row = j * field.ncols();
        heights.extend_from_slice(&src[row + i0..=row + i1]);
    }
    HeightField::new(
        field.node_x_m(i0),
        field.node_y_m(j0),
        field.cell_size_m(),
        nc,
        nr,
        heights,
    )
    .expect("a window of a valid field is valid")
}

/// The scenario's depot and sites in the local frame: `(field, shown, x, y)`.
fn mission_points(s: &Scenario, frame: &LocalFrame) -> Vec<(String, String, f64, f64)> {
    let mut out = Vec::with_capacity(s.sites.len() + 1);
    let d = &s.mission.depot;
    let (x, y, shown) = match d.geo {
        Some(g) => {
            let (x, y) = frame.to_local_xy(g.lat_deg, g.lon_deg);
            (x, y, format!("(lat {}°, lon {}°)", g.lat_deg, g.lon_deg))
        }
        None => (d.x_m, d.y_m, format!("({}, {}) m", d.x_m, d.y_m)),
    };
    out.push(("mission.depot".to_string(), shown, x, y));
    for (i, site) in s.sites.iter().enumerate() {
        let (x, y, shown) = match site.geo {
            Some(g) => {
                let (x, y) = frame.to_local_xy(g.lat_deg, g.lon_deg);
                (x, y, format!("(lat {}°, lon {}°)", g.lat_deg, g.lon_deg))
            }
            None => (
                site.x_m,
                site.y_m,
                format!("({}, {}) m", site.x_m, site.y_m),
            ),
        };
        out.push((format!("sites[{i}] ({:?})", site.name), shown, x, y));
    }
    out
}

/// The DEM's data in the frame, as a one-line description for messages.
fn coverage(raster: &GeoRaster, dem_m: Rect) -> String {
    let xa = raster.x0;
    let xb = raster.x0 + (raster.ncols - 1) as f64 * raster.dx;
    let ya = raster.y0;
    let yb = raster.y0 + (raster.nrows - 1) as f64 * raster.dy;
    let (what, unit) = match raster.crs {
        dem::Crs::Wgs84Geographic => (("longitude", "latitude"), "°"),
        dem::Crs::Utm(_) => (("easting", "northing"), " m"),
    };
    format!(
        "{} {:.6}{unit} to {:.6}{unit}, {} {:.6}{unit} to {:.6}{unit} ({}), x {:.0} to {:.0} m and y {:.0} to {:.0} m in the local frame",
        what.0,
        xa.min(xb),
        xa.max(xb),
        what.1,
        ya.min(yb),
        ya.max(yb),
        raster.crs,
        dem_m.0,
        dem_m.1,
        dem_m.2,
        dem_m.3
    )
}

/// Lowest raster sample under `rect` (its raster index window widened by a
/// sample) and the highest sample of the whole raster [m].
fn height_range(raster: &GeoRaster, frame: &LocalFrame, rect: Rect) -> (f64, f64) {
    let (mut c0, mut c1, mut r0, mut r1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let n = 32;
    for k in 0..=n {
        let f = k as f64 / n as f64;
        let xs = rect.0 + f * (rect.1 - rect.0);
        let ys = rect.2 + f * (rect.3 - rect.2);
        for (x, y) in [(xs, rect.2), (xs, rect.3), (rect.0, ys), (rect.1, ys)] {
            if let Some((lat, lon)) = frame.to_geographic(x, y) {
                let (u, v) = raster.crs.from_geographic(lat, lon);
                let (gx, gy) = ((u - raster.x0) / raster.dx, (v - raster.y0) / raster.dy);
                c0 = c0.min(gx);
                c1 = c1.max(gx);
                r0 = r0.min(gy);
                r1 = r1.max(gy);
            }
        }
    }
    let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
    let (c0, c1) = (
        clamp(c0.floor() - 1.0, raster.ncols),
        clamp(c1.ceil() + 1.0, raster.ncols),
    );
    let (r0, r1) = (
        clamp(r0.floor() - 1.0, raster.nrows),
        clamp(r1.ceil() + 1.0, raster.nrows),
    );
    let mut lo = f64::INFINITY;
    for r in r0..=r1 {
        for &v in &raster.values[r * raster.ncols + c0..=r * raster.ncols + c1] {
            lo = lo.min(v as f64);
        }
    }
    let hi = raster
        .values
        .iter()
        .fold(f64::NEG_INFINITY, |a, &v| a.max(v as f64));
    (lo, hi)
}

/// How far the terrain grid reaches beyond the region toward the sun on each
/// side, `(west, east, south, north)` [m] (∞ where the sun is too low for a
/// bound): the largest `(H_max − H_min) / tan e` times the component of the
/// direction toward the sun, over the sun's directions from the start to the
/// end of the shadow maps' span (the horizon plus an hour), its elevation
/// lowered by [`SUN_ELEVATION_SLACK_DEG`].
pub fn caster_reach_m(s: &Scenario, file: &str, rise_m: f64) -> Result<[f64; 4], ScenarioError> {
    let mut reach = [0.0f64; 4];
    if rise_m <= 0.0 {
        return Ok(reach);
    }
    let start = s.start_time()?.fixed_offset();
    let span_s = s.planner.horizon_h * 3600.0 + 3600.0;
    let sun = crate::sun_table::sun_track(s, &start, span_s - 3600.0, file)?;
    // The shadow maps' slice mid-times are among the samples.
    const { assert!(SHADOW_SLICE_S % (2.0 * SUN_SAMPLE_STEP_S) == 0.0) };
    let steps = (span_s / SUN_SAMPLE_STEP_S).ceil() as usize;
    for k in 0..=steps {
        let t = (k as f64 * SUN_SAMPLE_STEP_S).min(span_s);
        let (az, el) = sun.azimuth_elevation_rad_at(t);
        if el <= 0.0 {
            continue;
        }
        let e = el - SUN_ELEVATION_SLACK_DEG.to_radians();
        let d = if e > 0.0 {
            rise_m / e.tan()
        } else {
            f64::INFINITY
        };
        let (ux, uy) = (az.sin(), az.cos());
        let parts = [(-ux).max(0.0), ux.max(0.0), (-uy).max(0.0), uy.max(0.0)];
        for (r, p) in reach.iter_mut().zip(parts) {
            if p > 0.0 {
                *r = r.max(d * p);
            }
        }
    }
    Ok(reach)
}

/// What the layout needs from the DEM and the scenario, computed once.
pub struct LayoutInputs {
    /// The DEM's data in the frame, shrunk by a thousandth of a metre.
    dem_m: Rect,
    /// The region before snapping to nodes (mission) or the grid's bounds (dem).
    region_m: Rect,
    /// The caster reach `(west, east, south, north)` [m].
    reach_m: [f64; 4],
    /// The DEM's native spacing at the region's centre, rounded [m].
    pub native_cell_m: f64,
    mission: bool,
    /// The scenario's `terrain.x_min_m`, `y_min_m`: the nodes' lattice passes through them.
    anchor: (Option<f64>, Option<f64>),
}

/// Checks the depot and the sites against the DEM and computes the region,
/// the caster reach and the native spacing.
pub fn layout_inputs(
    s: &Scenario,
    file: &str,
    raster: &GeoRaster,
    frame: &LocalFrame,
) -> Result<LayoutInputs, ScenarioError> {
    let t = &s.terrain;
    let (bx0, bx1, by0, by1) = dem::local_bounds_inside(raster, frame);
    let mission = t.region_or_default() == TerrainRegion::Mission;
    if !mission {
        // The whole DEM (or the scenario's bounds), as resample_to_local takes it.
        let c = t
            .cell_size_m
            .unwrap_or_else(|| raster.native_spacing_m().round().max(1.0));
        let shrink = 1e-3 * c;
        let region = (
            t.x_min_m.unwrap_or(bx0 + shrink),
            t.x_max_m.unwrap_or(bx1 - shrink),
            t.y_min_m.unwrap_or(by0 + shrink),
            t.y_max_m.unwrap_or(by1 - shrink),
        );
        return Ok(LayoutInputs {
            dem_m: (bx0, bx1, by0, by1),
            region_m: region,
            reach_m: [0.0; 4],
            native_cell_m: raster.native_spacing_m().round().max(1.0),
            mission,
            anchor: (t.x_min_m, t.y_min_m),
        });
    }
    let eps = 1e-3;
    let dem_m = (bx0 + eps, bx1 - eps, by0 + eps, by1 - eps);
    let points = mission_points(s, frame);
    for (field, shown, x, y) in &points {
        if !(*x >= dem_m.0 && *x <= dem_m.1 && *y >= dem_m.2 && *y <= dem_m.3) {
            return Err(ScenarioError::value(
                file,
                field,
                shown,
                format!(
                    "a position inside the DEM's data: {}",
                    coverage(raster, (bx0, bx1, by0, by1))
                ),
            ));
        }
    }
    for (field, v, inside) in [
        (
            "terrain.x_min_m",
            t.x_min_m,
            t.x_min_m.is_none_or(|v| v >= dem_m.0),
        ),
        (
            "terrain.x_max_m",
            t.x_max_m,
            t.x_max_m.is_none_or(|v| v <= dem_m.1),
        ),
        (
            "terrain.y_min_m",
            t.y_min_m,
            t.y_min_m.is_none_or(|v| v >= dem_m.2),
        ),
        (
            "terrain.y_max_m",
            t.y_max_m,
            t.y_max_m.is_none_or(|v| v <= dem_m.3),
        ),
    ] {
        if let (Some(v), false) = (v, inside) {
            return Err(ScenarioError::value(
                file,
                field,
                v,
                format!(
                    "a bound inside the DEM's data ({v} m lies outside the DEM, which covers {})",
                    coverage(raster, (bx0, bx1, by0, by1))
                ),
            ));
        }
    }
    let m = t.region_margin_or_default_m();
    let fold = |f: fn(f64, f64) -> f64, init: f64, pick: fn(&(String, String, f64, f64)) -> f64| {
        points.iter().map(pick).fold(init, f)
    };
    let caps = (
        t.x_min_m.unwrap_or(f64::NEG_INFINITY).max(dem_m.0),
        t.x_max_m.unwrap_or(f64::INFINITY).min(dem_m.1),
        t.y_min_m.unwrap_or(f64::NEG_INFINITY).max(dem_m.2),
        t.y_max_m.unwrap_or(f64::INFINITY).min(dem_m.3),
    );
    let region = (
        (fold(f64::min, f64::INFINITY, |p| p.2) - m).max(caps.0),
        (fold(f64::max, f64::NEG_INFINITY, |p| p.2) + m).min(caps.1),
        (fold(f64::min, f64::INFINITY, |p| p.3) - m).max(caps.2),
        (fold(f64::max, f64::NEG_INFINITY, |p| p.3) + m).min(caps.3),
    );
    if !(region.0 < region.1 && region.2 < region.3) {
        return Err(ScenarioError::value(
            file,
            "terrain.x_min_m",
            format!(
                "bounds x {:.0}..{:.0} m, y {:.0}..{:.0} m",
                caps.0, caps.1, caps.2, caps.3
            ),
            "bounds that hold the depot and the sites",
        ));
    }
    let (cx, cy) = (0.5 * (region.0 + region.1), 0.5 * (region.2 + region.3));
    let native = frame
        .to_geographic(cx, cy)
        .map(|(lat, lon)| raster.native_spacing_at_m(lat, lon))
        .unwrap_or_else(|| raster.native_spacing_m());
    let native_cell_m = native.round().max(1.0);
    // The lowest sample under the region widened by the coarsest spacing's snapping.
    let widen = COARSENING_FACTORS[COARSENING_FACTORS.len() - 1] * native_cell_m;
    let (lo, hi) = height_range(
        raster,
        frame,
        (
            (region.0 - widen).max(dem_m.0),
            (region.1 + widen).min(dem_m.1),
            (region.2 - widen).max(dem_m.2),
            (region.3 + widen).min(dem_m.3),
        ),
    );
    let reach_m = caster_reach_m(s, file, hi - lo)?;
    Ok(LayoutInputs {
        dem_m: caps,
        region_m: region,
        reach_m,
        native_cell_m,
        mission,
        anchor: (t.x_min_m, t.y_min_m),
    })
}

/// The layout at spacing `c` [m].
pub fn layout_at(inputs: &LayoutInputs, c: f64) -> DemLayout {
    let r = inputs.region_m;
    if !inputs.mission {
        let ncols = (((r.1 - r.0) / c).floor().max(0.0) as usize) + 1;
        let nrows = (((r.3 - r.2) / c).floor().max(0.0) as usize) + 1;
        return DemLayout {
            region_m: r,
            grid_m: r,
            cell_size_m: c,
            ncols,
            nrows,
            mission: false,
        };
    }
    let d = inputs.dem_m;
    let [w, e, so, n] = inputs.reach_m.map(|v| v + 2.0 * c);
    let (gx0, gx1) = ((r.0 - w).max(d.0), (r.1 + e).min(d.1));
    let (gy0, gy1) = ((r.2 - so).max(d.2), (r.3 + n).min(d.3));
    // Nodes on the lattice through the scenario's x_min_m/y_min_m where given, else
    // through the region's south-west corner; the first node at or inside the grid's edge.
    let (ox, oy) = (
        inputs.anchor.0.unwrap_or(r.0),
        inputs.anchor.1.unwrap_or(r.2),
    );
    let first = |g: f64, o: f64| o + ((g - o) / c - 1e-9).ceil() * c;
    let (x0, y0) = (first(gx0, ox), first(gy0, oy));
    let ncols = (((gx1 - x0) / c + 1e-9).floor().max(1.0) as usize) + 1;
    let nrows = (((gy1 - y0) / c + 1e-9).floor().max(1.0) as usize) + 1;
    let x_last = x0 + (ncols - 1) as f64 * c;
    let y_last = y0 + (nrows - 1) as f64 * c;
    // The region snapped outward to nodes, within the grid, at least one cell.
    let down = |v: f64, o: f64, lo: f64| (o + ((v - o) / c + 1e-9).floor() * c).max(lo);
    let up = |v: f64, o: f64, hi: f64| (o + ((v - o) / c - 1e-9).ceil() * c).min(hi);
    let rx0 = down(r.0, x0, x0);
    let ry0 = down(r.2, y0, y0);
    let rx1 = up(r.1, x0, x_last).max((rx0 + c).min(x_last));
    let ry1 = up(r.3, y0, y_last).max((ry0 + c).min(y_last));
    DemLayout {
        region_m: (rx0, rx1, ry0, ry1),
        grid_m: (x0, x_last, y0, y_last),
        cell_size_m: c,
        ncols,
        nrows,
        mission: true,
    }
}

/// The estimate of a run over `layout`.
pub fn layout_estimate(s: &Scenario, layout: &DemLayout) -> MemoryEstimate {
    let g = layout.grid_size();
    let flight = match layout.flight_region() {
        Some(r) => flight_grid_size(s, layout.grid_m.0, layout.grid_m.2, &g, r),
        None => g,
    };
    budget::estimate_split(s, &g, &flight)
}

/// The layout to resample onto: at the scenario's `terrain.cell_size_m`, or
/// at the native spacing coarsened by [`COARSENING_FACTORS`] until the run's
/// estimate fits `budget_mb` (no budget: the native spacing). The line for
/// standard error when the spacing was coarsened.
pub fn choose_layout(
    s: &Scenario,
    file: &str,
    inputs: &LayoutInputs,
    budget_mb: Option<u64>,
) -> Result<(DemLayout, Option<String>), ScenarioError> {
    let native = inputs.native_cell_m;
    let given = s.terrain.cell_size_m;
    let candidates: Vec<f64> = match (given, budget_mb) {
        (Some(c), _) => vec![c],
        (None, None) => vec![native],
        (None, Some(_)) => {
            let mut v: Vec<f64> = COARSENING_FACTORS
                .iter()
                .map(|f| (native * f).round().max(1.0))
                .collect();
            v.dedup();
            v
        }
    };
    let Some(budget) = budget_mb else {
        return Ok((layout_at(inputs, candidates[0]), None));
    };
    let limit = budget as f64 * MIB;
    let first = layout_at(inputs, candidates[0]);
    let first_estimate = layout_estimate(s, &first);
    let mut last = (first, first_estimate);
    for (k, &c) in candidates.iter().enumerate() {
        let layout = layout_at(inputs, c);
        let e = layout_estimate(s, &layout);
        if e.peak() <= limit {
            let note = (k > 0).then(|| {
                format!(
                    "terrain: grid spacing {c} m instead of the DEM's own {native} m, so that the run fits the memory budget of {budget} MiB (--memory-budget-mb): at {native} m it would need about {:.0} MiB ({}), at {c} m about {:.0} MiB",
                    first_estimate.peak() / MIB,
                    largest_part(&first_estimate),
                    e.peak() / MIB
                )
            });
            return Ok((layout, note));
        }
        last = (layout, e);
    }
    let (layout, e) = last;
    if e.trees > e.shadow + e.terrain + e.clearance_build.max(e.clearance) {
        // Not the terrain: the generic refusal names planner.k.
        budget::check_split(s, &layout.grid_size(), &layout.grid_size(), budget, file)?;
    }
    Err(refusal(s, file, inputs, &layout, &e, budget))
}

const MIB: f64 = 1024.0 * 1024.0;

/// "mostly shadow maps, 3012 MiB" and the like.
fn largest_part(e: &MemoryEstimate) -> String {
    let parts = [
        (e.shadow, "shadow maps"),
        (e.clearance_build.max(e.clearance), "the clearance map"),
        (e.terrain, "the terrain grid"),
        (e.trees, "the trees"),
    ];
    let (v, name) = parts
        .iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .expect("four parts");
    format!("mostly {name}, {:.0} MiB", v / MIB)
}

/// The refusal of a DEM layout that does not fit even at the coarsest spacing.
fn refusal(
    s: &Scenario,
    file: &str,
    inputs: &LayoutInputs,
    layout: &DemLayout,
    e: &MemoryEstimate,
    budget: u64,
) -> ScenarioError {
    let km = |a: f64, b: f64| (b - a) / 1000.0;
    let (r, g) = (layout.region_m, layout.grid_m);
    let c = layout.cell_size_m;
    let spacing = match s.terrain.cell_size_m {
        Some(_) => format!("terrain.cell_size_m = {c} m"),
        None => format!(
            "{c} m, the coarsest tried ({}× the DEM's own {} m)",
            (c / inputs.native_cell_m * 100.0).round() / 100.0,
            inputs.native_cell_m
        ),
    };
    let (field, what, knobs) = if layout.mission {
        (
            "terrain.region_margin_m",
            format!(
                "{} (a region of {:.1} × {:.1} km, a terrain grid of {:.1} × {:.1} km with the terrain that can shade it, {} × {} nodes at {spacing})",
                s.terrain.region_margin_or_default_m(),
                km(r.0, r.1),
                km(r.2, r.3),
                km(g.0, g.1),
                km(g.2, g.3),
                layout.ncols,
                layout.nrows
            ),
            "a smaller terrain.region_margin_m, sites closer together (a smaller region), a larger terrain.cell_size_m, or a larger --memory-budget-mb",
        )
    } else {
        (
            "terrain.region",
            format!(
                "\"dem\" (the whole DEM: {:.1} × {:.1} km, {} × {} nodes at {spacing})",
                km(g.0, g.1),
                km(g.2, g.3),
                layout.ncols,
                layout.nrows
            ),
            "terrain.region = \"mission\" (the sites' region only), smaller terrain.x_min_m … y_max_m bounds, a larger terrain.cell_size_m, or a larger --memory-budget-mb",
        )
    };
    ScenarioError::value(
        file,
        field,
        what,
        format!(
            "a terrain within the memory budget of {budget} MiB (--memory-budget-mb); this one would need about {:.0} MiB (shadow maps {:.0}, clearance map {:.0} while built, terrain {:.0}, trees {:.0}): choose {knobs}",
            e.peak() / MIB,
            e.shadow / MIB,
            e.clearance_build / MIB,
            e.terrain / MIB,
            e.trees / MIB
        ),
    )
}
