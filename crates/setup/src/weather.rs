//! The scenario's `[wind]` as the planner's [`WindField`], and the
//! independent check's own evaluation of it.

use std::sync::Arc;

use solar_uav_model::wind::wind_east_north_from_direction_m_s;
use solar_uav_scenario::{Scenario, ScenarioError, Wind, WindModel};
use solar_uav_world::weather::{ConstantWind, LayeredWind, WindField, WindLayer};

/// The planner's wind field for `s`, `None` for still air. `file` names the
/// scenario in errors.
pub fn wind_field(s: &Scenario, file: &str) -> Result<Option<Arc<dyn WindField>>, ScenarioError> {
    let w = &s.wind;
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
        WindModel::Grib2 => {
            return Err(ScenarioError::value(
                file,
                "wind.model",
                "\"grib2\"",
                "\"none\", \"constant\" or \"layers\" (this build reads no GRIB2 forecast)",
            ))
        }
    })
}

/// The east and north components [m/s] of `model = "constant"`.
fn constant_components_m_s(w: &Wind) -> [f64; 2] {
    wind_east_north_from_direction_m_s(w.speed_m_s.unwrap_or(0.0), w.from_deg.unwrap_or(0.0))
}

/// A bound on the wind's speed [m/s] known from the scenario alone (0 in
/// still air; the fastest layer of a profile); `None` where only the
/// forecast file tells.
pub fn wind_speed_bound_m_s(s: &Scenario) -> Option<f64> {
    let w = &s.wind;
    match w.model {
        WindModel::None => Some(0.0),
        WindModel::Constant => Some(w.speed_m_s.unwrap_or(0.0)),
        WindModel::Layers => Some(w.layers.iter().map(|l| l.speed_m_s).fold(0.0, f64::max)),
        WindModel::Grib2 => None,
    }
}

/// The independent check's wind `(x, y, z, t) → [east, north, up]` [m, s → m/s].
pub type CheckWind = Arc<dyn Fn(f64, f64, f64, f64) -> [f64; 3] + Send + Sync>;

/// The independent check's wind: the scenario's numbers evaluated by their
/// own code (a direct scan of the layers, not [`LayeredWind`]'s search), so
/// that a mistake in the planner's field is not shared by the check. `None`
/// for still air.
pub fn check_wind(s: &Scenario) -> Option<CheckWind> {
    let w = &s.wind;
    match w.model {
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
        WindModel::Grib2 => None,
    }
}
