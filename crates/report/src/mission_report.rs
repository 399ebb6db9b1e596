//! The mission report of `solar-uav plan`: the plots of Figures 10 and 11
//! (`mission_map`, `altitude_profile`, `power_energy`, each `.png` and `.svg`)
//! and `report.html`, one self-contained page that works offline.

use std::path::{Path, PathBuf};

use solar_uav_plan::flight::SubstepPowers;
use solar_uav_plan::tour::Sample;
use solar_uav_plan::Method;
use solar_uav_scenario::{ShapeKind, TerrainSource};
use solar_uav_setup::{Prepared, World};

use crate::error::ReportError;
use crate::html::{report_html, ReportPage, TourVerdict};
use crate::mission_data::{MissionData, Trace};
use crate::plots::{write_figure, AltitudeProfile, MissionMap, PowerEnergy};

/// One method's tour as `solar-uav plan` reported it.
pub struct TourInput<'a> {
    /// The method.
    pub method: Method,
    /// The trajectory samples (`trajectory.csv`'s rows) when the tour is reported.
    pub rows: Option<&'a [(Sample, SubstepPowers)]>,
    /// The independent validator's verdict: `Some(true)` accepted,
    /// `Some(false)` rejected, `None` no tour.
    pub verdict: Option<bool>,
}

/// The trace of a tour for the plots: every sample, with the terrain under it.
pub fn trace_of(
    method: Method,
    rows: &[(Sample, SubstepPowers)],
    world: &World,
    static_power_w: f64,
) -> Trace {
    let mut t = Trace {
        method,
        t_h: Vec::new(),
        x_m: Vec::new(),
        y_m: Vec::new(),
        z_m: Vec::new(),
        ground_m: Vec::new(),
        energy_wh: Vec::new(),
        consumed_w: Vec::new(),
        solar_w: Vec::new(),
        visits_h: Vec::new(),
    };
    for (s, p) in rows {
        let st = &s.state;
        t.t_h.push(s.t_s / 3600.0);
        t.x_m.push(st.x_m);
        t.y_m.push(st.y_m);
        t.z_m.push(st.z_m);
        t.ground_m.push(
            world
                .terrain
                .height_at_m(st.x_m, st.y_m)
                .unwrap_or(f64::NAN),
        );
        t.energy_wh.push(s.energy_wh);
        t.consumed_w.push(p.motor_w + static_power_w);
        t.solar_w.push(p.solar_w);
    }
    t
}

/// The stems of the plan's figures, each written as `.png` and `.svg`.
pub const PLAN_FIGURES: [&str; 3] = ["mission_map", "altitude_profile", "power_energy"];

/// The report page of a plan.
pub const REPORT_PAGE: &str = "report.html";

/// The files [`write_plan_report`] writes into a folder (names only).
pub fn plan_report_files() -> Vec<String> {
    let mut files: Vec<String> = PLAN_FIGURES
        .iter()
        .flat_map(|stem| [format!("{stem}.png"), format!("{stem}.svg")])
        .collect();
    files.push(REPORT_PAGE.to_string());
    files
}

/// Writes the plots and `report.html` of a plan into `out_dir`; returns the files written.
pub fn write_plan_report(
    out_dir: &Path,
    prepared: &Prepared,
    summary: &serde_json::Value,
    tours: &[TourInput],
) -> Result<Vec<PathBuf>, ReportError> {
    let Prepared {
        scenario,
        world,
        planning,
    } = prepared;
    let traces: Vec<Trace> = tours
        .iter()
        .filter_map(|t| {
            t.rows.map(|r| {
                let mut trace = trace_of(t.method, r, world, planning.model.physics.static_power_w);
                trace.visits_h = summary["algorithms"][t.method.name()]["site_entry_times_s"]
                    .as_array()
                    .map(|a| {
                        a.iter()
                            .filter_map(|v| v.as_f64())
                            .map(|s| s / 3600.0)
                            .collect()
                    })
                    .unwrap_or_default();
                trace
            })
        })
        .collect();
    let terrain = &world.terrain;
    let shadow = &planning.env.shadow;
    let lit = |x: f64, y: f64| match terrain.height_at_m(x, y) {
        // The surface is lit when the lowest lit altitude there is not above it (1 m tolerance).
        Some(h) => shadow.is_lit(x, y, h + 1.0, 0.0),
        None => true,
    };
    let data = MissionData {
        terrain,
        surface_lit_at_start: &lit,
        start_label: planning.start.format("%Y-%m-%d %H:%M").to_string(),
        clouds_m: scenario
            .clouds
            .enabled
            .then_some((scenario.clouds.z_low_m, scenario.clouds.z_up_m)),
        depot_m: [
            scenario.mission.depot.x_m,
            scenario.mission.depot.y_m,
            scenario.mission.depot.z_m,
        ],
        start_in_air_m: {
            let (i, d) = (planning.initial.state, scenario.mission.depot);
            let at_depot = i.x_m == d.x_m && i.y_m == d.y_m && i.z_m == d.z_m;
            (!at_depot).then_some([i.x_m, i.y_m, i.z_m])
        },
        sites: planning
            .ordered_sites
            .iter()
            .map(|s| (s.name.clone(), s.position_m))
            .collect(),
        neighbourhood_radius_m: scenario.neighbourhood.radius_m,
        e_max_wh: planning.model.physics.e_max_wh,
        energy_floor_wh: planning.settings.energy_floor_wh,
        frame: match scenario.terrain.source {
            TerrainSource::Synthetic => None,
            _ => scenario.local_frame("").ok(),
        },
        ceiling_m: scenario.mission.ceiling_m,
        neighbourhood_band_m: match scenario.neighbourhood.shape {
            ShapeKind::Cylinder => (0.0, scenario.neighbourhood.height_m),
            ShapeKind::Sphere => (
                -scenario.neighbourhood.radius_m,
                scenario.neighbourhood.radius_m,
            ),
        },
        traces,
        wind_arrows: wind_arrows(planning, terrain, scenario.mission.depot.z_m),
        flight_region_m: world.flight_region_m.filter(|&(a, b, c, e)| {
            let (x0, x1, y0, y1) = terrain.extent_m();
            a > x0 || b < x1 || c > y0 || e < y1
        }),
    };
    let mut files = Vec::new();
    let [map, profile, power] = PLAN_FIGURES;
    let (f, map_png) = write_figure(out_dir, map, &MissionMap(&data))?;
    files.extend(f);
    let (f, profile_png) = write_figure(out_dir, profile, &AltitudeProfile(&data))?;
    files.extend(f);
    let (f, power_png) = write_figure(out_dir, power, &PowerEnergy(&data))?;
    files.extend(f);
    let verdicts: Vec<TourVerdict> = tours
        .iter()
        .map(|t| TourVerdict {
            method: t.method,
            verdict: t.verdict,
        })
        .collect();
    let page = ReportPage {
        scenario_toml: scenario.to_toml_string(),
        summary,
        verdicts: &verdicts,
        data: &data,
        images: vec![
            ("Mission map (Figure 10, top view)", map_png),
            ("Altitude profile (Figure 10, side view)", profile_png),
            ("Power and energy (Figure 11)", power_png),
        ],
    };
    let html = report_html(&page);
    let path = out_dir.join(REPORT_PAGE);
    solar_uav_io::write_atomically(&path, |w| w.write_all(html.as_bytes()))?;
    files.push(path);
    Ok(files)
}

/// Arrows per side of the map's wind grid.
const WIND_ARROWS_PER_SIDE: usize = 7;

/// The wind at altitude `z_m` [m] (the depot's: the cruise) at the start, on a
/// grid of [`WIND_ARROWS_PER_SIDE`]² points inside the terrain's extent; none
/// in still air.
fn wind_arrows(
    planning: &solar_uav_setup::Planning,
    terrain: &solar_uav_world::HeightField,
    z_m: f64,
) -> crate::mission_data::WindArrows {
    let Some(field) = planning.model.wind.as_deref() else {
        return crate::mission_data::WindArrows {
            altitude_m: z_m,
            arrows: Vec::new(),
        };
    };
    let (x0, x1, y0, y1) = terrain.extent_m();
    let n = WIND_ARROWS_PER_SIDE as f64;
    let mut arrows = Vec::new();
    for i in 0..WIND_ARROWS_PER_SIDE {
        for j in 0..WIND_ARROWS_PER_SIDE {
            let x = x0 + (x1 - x0) * (i as f64 + 0.5) / n;
            let y = y0 + (y1 - y0) * (j as f64 + 0.5) / n;
            let [e, north, _] = field.wind_enu_m_s(x, y, z_m, planning.initial.t_s);
            arrows.push(([x, y], [e, north]));
        }
    }
    crate::mission_data::WindArrows {
        altitude_m: z_m,
        arrows,
    }
}
