//! The scenario's `[wind]` as the planner's [`WindField`] and a forecast's
//! clouds as its [`CloudField`], and the independent check's own evaluation
//! of each.

use std::sync::Arc;

use solar_uav_model::wind::wind_east_north_from_direction_m_s;
use solar_uav_scenario::CloudSource;
use solar_uav_scenario::{Scenario, ScenarioError, Wind, WindModel};
use solar_uav_world::weather::{
    CloudField, ConstantWind, Grib2Clouds, Grib2Wind, LatLonBox, LayeredWind, WindField, WindLayer,
};

use crate::terrain::relative_to_scenario;
use crate::world::World;

/// The scenario's forecasts, each read from its files and checked to cover
/// the mission once ([`read_forecast`], [`read_cloud_forecast`]); the
/// planner's fields and the check's evaluations are made from them.
#[derive(Clone, Default)]
pub struct Forecasts {
    /// `wind.model = "grib2"`'s forecast.
    pub wind: Option<Grib2Wind>,
    /// `clouds.source = "grib2"`'s forecast.
    pub clouds: Option<Grib2Clouds>,
}

impl Forecasts {
    /// Reads the forecasts `s` names (none for the other models).
    pub fn read(s: &Scenario, world: &World, file: &str) -> Result<Forecasts, ScenarioError> {
        Ok(Forecasts {
            wind: match s.wind.model {
                WindModel::Grib2 => Some(read_forecast(s, world, file)?),
                _ => None,
            },
            clouds: read_cloud_forecast(s, world, file)?,
        })
    }
}

/// The planner's wind field for `s` over `world`, `None` for still air.
/// `file` is the scenario file: GRIB2 paths are relative to its folder, and
/// errors name it. A forecast must cover the mission ([`read_forecast`]).
pub fn wind_field(
    s: &Scenario,
    forecasts: &Forecasts,
    file: &str,
) -> Result<Option<Arc<dyn WindField>>, ScenarioError> {
    let w = &s.wind;
    let frame = s.local_frame(file)?;
    let start = s.start_time()?.timestamp();
    Ok(match w.model {
        WindModel::None => None,
        WindModel::Constant => {
            let [east_m_s, north_m_s] = constant_components_m_s(w);
            Some(Arc::new(ConstantWind {
                east_m_s,
                north_m_s,
            }))
        }
        WindModel::Layers => {
            let layers = w
                .layers
                .iter()
                .map(|l| {
                    let [east_m_s, north_m_s] =
                        wind_east_north_from_direction_m_s(l.speed_m_s, l.from_deg);
                    WindLayer {
                        altitude_m: l.altitude_m,
                        east_m_s,
                        north_m_s,
                    }
                })
                .collect();
            let field = LayeredWind::new(layers)
                .map_err(|e| ScenarioError::value(file, "wind.layers", "", e))?;
            Some(Arc::new(field))
        }
        WindModel::Grib2 => forecasts
            .wind
            .as_ref()
            .map(|forecast| -> Arc<dyn WindField> { Arc::new(forecast.field(&frame, start)) }),
    })
}

/// The GRIB2 forecast of `wind.paths`, read and checked to cover the
/// mission: the flight space (`World::flight_bounds_m`), the altitudes from the
/// lowest site or depot to `mission.ceiling_m`, and the hours from the start
/// to the start plus `planner.horizon_h`. `file` as for [`wind_field`].
pub fn read_forecast(s: &Scenario, world: &World, file: &str) -> Result<Grib2Wind, ScenarioError> {
    let (paths, shown) = forecast_paths(file, &s.wind.paths);
    let forecast = Grib2Wind::read(&paths).map_err(|e| {
        ScenarioError::value(
            file,
            "wind.paths",
            &shown,
            format!("a GRIB2 wind forecast ({e})"),
        )
    })?;
    let frame = s.local_frame(file)?;
    let area = flight_area(world, &frame);
    let lowest = world
        .sites
        .iter()
        .map(|r| r.position_m[2])
        .fold(s.mission.depot.z_m, f64::min);
    let start = s.start_time()?.timestamp();
    let end = start + (s.planner.horizon_h * 3600.0).ceil() as i64;
    forecast
        .check_covers(&area, (lowest, s.mission.ceiling_m), (start, end))
        .map_err(|e| not_covered(file, "wind.paths", &shown, e))?;
    Ok(forecast)
}

/// The files of a forecast, taken relative to the scenario `file`, and as the
/// scenario gives them (for messages).
fn forecast_paths(file: &str, given: &[String]) -> (Vec<std::path::PathBuf>, String) {
    let paths = given
        .iter()
        .map(|p| relative_to_scenario(file, p))
        .collect();
    (paths, format!("{given:?}"))
}

/// The refusal of a forecast that does not cover the mission.
fn not_covered(file: &str, field: &str, shown: &str, e: impl std::fmt::Display) -> ScenarioError {
    ScenarioError::value(
        file,
        field,
        shown,
        format!(
            "a forecast over the mission's area, altitudes and hours (from the start to planner.horizon_h later): {e}"
        ),
    )
}

/// The latitude and longitude box of the flight space.
fn flight_area(world: &World, frame: &solar_uav_world::LocalFrame) -> LatLonBox {
    let (x0, x1, y0, y1) = world.flight_bounds_m();
    let corners: Vec<(f64, f64)> = [(x0, y0), (x0, y1), (x1, y0), (x1, y1)]
        .iter()
        .filter_map(|&(x, y)| frame.to_geographic(x, y))
        .collect();
    let (lats, lons) = (corners.iter().map(|c| c.0), corners.iter().map(|c| c.1));
    LatLonBox {
        south_deg: lats.clone().fold(f64::INFINITY, f64::min),
        north_deg: lats.fold(f64::NEG_INFINITY, f64::max),
        west_deg: lons.clone().fold(f64::INFINITY, f64::min),
        east_deg: lons.fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The cloud forecast of `clouds.paths` (`clouds.source = "grib2"`), read
/// and checked to cover the flight space and the hours from the start to
/// `planner.horizon_h` later; `None` for the flat layer.
pub fn read_cloud_forecast(
    s: &Scenario,
    world: &World,
    file: &str,
) -> Result<Option<Grib2Clouds>, ScenarioError> {
    if s.clouds.source != CloudSource::Grib2 {
        return Ok(None);
    }
    let (paths, shown) = forecast_paths(file, &s.clouds.paths);
    let forecast = Grib2Clouds::read(&paths).map_err(|e| {
        ScenarioError::value(
            file,
            "clouds.paths",
            &shown,
            format!("a GRIB2 cloud forecast ({e})"),
        )
    })?;
    let frame = s.local_frame(file)?;
    let start = s.start_time()?.timestamp();
    let end = start + (s.planner.horizon_h * 3600.0).ceil() as i64;
    forecast
        .check_covers(&flight_area(world, &frame), (start, end))
        .map_err(|e| not_covered(file, "clouds.paths", &shown, e))?;
    Ok(Some(forecast))
}

/// The planner's cloud field (`clouds.source = "grib2"`), `None` for the flat layer.
pub fn cloud_field(
    s: &Scenario,
    forecasts: &Forecasts,
    file: &str,
) -> Result<Option<Arc<dyn CloudField>>, ScenarioError> {
    let Some(forecast) = &forecasts.clouds else {
        return Ok(None);
    };
    let frame = s.local_frame(file)?;
    let start = s.start_time()?.timestamp();
    Ok(Some(Arc::new(forecast.field(&frame, start))))
}

/// The independent check's clouds `(x, y, t) → (base, top)` [m, s → m].
pub type CheckClouds = Arc<dyn Fn(f64, f64, f64) -> Option<(f64, f64)> + Send + Sync>;

/// The independent check's clouds: the forecast evaluated by latitude and
/// longitude through the reader (its interpolation tested against ecCodes'
/// values), not through the planner's field; `None` for the flat layer.
pub fn check_clouds(
    s: &Scenario,
    forecasts: &Forecasts,
    file: &str,
) -> Result<Option<CheckClouds>, ScenarioError> {
    let Some(forecast) = forecasts.clouds.clone() else {
        return Ok(None);
    };
    let frame = s.local_frame(file)?;
    let start = s.start_time()?.timestamp() as f64;
    Ok(Some(Arc::new(move |x, y, t| {
        let (lat, lon) = frame
            .to_geographic(x, y)
            .unwrap_or((frame.origin_lat_deg(), frame.origin_lon_deg()));
        forecast.cloud_at_lat_lon(lat, lon, start + t)
    })))
}

/// The east and north components [m/s] of `model = "constant"`.
fn constant_components_m_s(w: &Wind) -> [f64; 2] {
    wind_east_north_from_direction_m_s(w.speed_m_s.unwrap_or(0.0), w.from_deg.unwrap_or(0.0))
}

/// The independent check's wind `(x, y, z, t) → [east, north, up]` [m, s → m/s].
pub type CheckWind = Arc<dyn Fn(f64, f64, f64, f64) -> [f64; 3] + Send + Sync>;

/// The independent check's wind: the scenario's numbers evaluated by their
/// own code (a direct scan of the layers, not [`LayeredWind`]'s search), so
/// that a mistake in the planner's field is not shared by the check. A
/// forecast is evaluated by latitude and longitude through the reader's own
/// interpolation (tested against numpy), not through the planner's field in
/// the local frame. `None` for still air.
pub fn check_wind(
    s: &Scenario,
    forecasts: &Forecasts,
    file: &str,
) -> Result<Option<CheckWind>, ScenarioError> {
    let w = &s.wind;
    Ok(match w.model {
        WindModel::None => None,
        WindModel::Constant => {
            let [e, n] = constant_components_m_s(w);
            Some(Arc::new(move |_, _, _, _| [e, n, 0.0]))
        }
        WindModel::Layers => {
            // (altitude, east, north), by altitude.
            let mut profile: Vec<(f64, f64, f64)> = w
                .layers
                .iter()
                .map(|l| {
                    let [e, n] = wind_east_north_from_direction_m_s(l.speed_m_s, l.from_deg);
                    (l.altitude_m, e, n)
                })
                .collect();
            profile.sort_by(|a, b| a.0.total_cmp(&b.0));
            Some(Arc::new(move |_, _, z, _| {
                let (first, last) = (profile[0], profile[profile.len() - 1]);
                if z <= first.0 {
                    return [first.1, first.2, 0.0];
                }
                if z >= last.0 {
                    return [last.1, last.2, 0.0];
                }
                let mut below = first;
                for &above in &profile {
                    if above.0 >= z {
                        let f = (z - below.0) / (above.0 - below.0);
                        return [
                            (1.0 - f) * below.1 + f * above.1,
                            (1.0 - f) * below.2 + f * above.2,
                            0.0,
                        ];
                    }
                    below = above;
                }
                [last.1, last.2, 0.0]
            }))
        }
        WindModel::Grib2 => {
            let Some(forecast) = forecasts.wind.clone() else {
                return Ok(None);
            };
            let frame = s.local_frame(file)?;
            let start = s.start_time()?.timestamp() as f64;
            Some(Arc::new(move |x, y, z, t| {
                let (lat, lon) = frame
                    .to_geographic(x, y)
                    .unwrap_or((frame.origin_lat_deg(), frame.origin_lon_deg()));
                let [e, n] = forecast.east_north_at_m_s(lat, lon, z, start + t);
                [e, n, 0.0]
            }))
        }
    })
}
