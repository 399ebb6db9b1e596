//! The weather a run was planned in, in the scenario's words: read from a
//! `summary.json` (its `scenario.wind`, `scenario.clouds` and the
//! `weather` object the planner adds in a wind or under a cloud forecast),
//! and said as one sentence (the report, the KML's description), as JSON
//! (the `.plan`'s and the GeoJSON's `weather`) and as name/value pairs
//! (the KML's `ExtendedData`). It is the one source of these words.
//!
//! A summary without a `weather` object (still air under the scenario's
//! flat cloud layer, as the paper plans) has no [`Weather`]: its report and
//! exports say nothing of the weather, so that they are those of the paper's
//! setting byte for byte.

use serde_json::{json, Map, Value};

/// The wind model of the scenario, with its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum WindWords {
    /// `wind.model = "none"`: still air.
    Still,
    /// `wind.model = "constant"`.
    Constant {
        /// `wind.speed_m_s` [m/s].
        speed_m_s: f64,
        /// `wind.from_deg`: where the wind blows from [° clockwise from true north].
        from_deg: f64,
    },
    /// `wind.model = "layers"`.
    Layers {
        /// The number of `wind.layers`.
        count: usize,
        /// The lowest layer's `altitude_m` [m above sea level].
        altitude_min_m: f64,
        /// The highest layer's `altitude_m` [m above sea level].
        altitude_max_m: f64,
    },
    /// `wind.model = "grib2"`: the forecast's file names (without their folders).
    Grib2 {
        /// The file names of `wind.paths`.
        files: Vec<String>,
    },
}

/// Where the cloud comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum CloudWords {
    /// `clouds.source = "layer"`: one flat layer everywhere.
    Layer {
        /// `clouds.z_low_m` [m above sea level].
        z_low_m: f64,
        /// `clouds.z_up_m` [m above sea level].
        z_up_m: f64,
    },
    /// `clouds.source = "grib2"`: the forecast's file names (without their folders).
    Grib2 {
        /// The file names of `clouds.paths`.
        files: Vec<String>,
    },
}

/// The weather of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Weather {
    /// The wind model.
    pub wind: WindWords,
    /// The planner's bound on the wind's speed [m/s] (`weather.wind.max_speed_m_s`).
    pub max_wind_m_s: f64,
    /// The cloud source.
    pub clouds: CloudWords,
    /// `clouds.enabled`.
    pub clouds_enabled: bool,
}

/// The file name of each path of `v` (an array of strings).
fn file_names(v: &Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(Value::as_str)
                .map(|p| p.rsplit(['/', '\\']).next().unwrap_or(p).to_string())
                .collect()
        })
        .unwrap_or_default()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

impl Weather {
    /// The weather of the run whose `summary.json` is `summary`; `None` when
    /// it has no `weather` object (still air under the flat layer).
    pub fn of_summary(summary: &Value) -> Option<Weather> {
        let w = summary.get("weather")?;
        let sw = &summary["scenario"]["wind"];
        let wind = match sw["model"].as_str().unwrap_or("none") {
            "constant" => WindWords::Constant {
                speed_m_s: num(&sw["speed_m_s"]),
                from_deg: num(&sw["from_deg"]),
            },
            "layers" => {
                let alts: Vec<f64> = sw["layers"]
                    .as_array()
                    .map(|a| a.iter().map(|l| num(&l["altitude_m"])).collect())
                    .unwrap_or_default();
                WindWords::Layers {
                    count: alts.len(),
                    altitude_min_m: alts.iter().copied().fold(f64::NAN, f64::min),
                    altitude_max_m: alts.iter().copied().fold(f64::NAN, f64::max),
                }
            }
            "grib2" => WindWords::Grib2 {
                files: file_names(&sw["paths"]),
            },
            _ => WindWords::Still,
        };
        let c = &summary["scenario"]["clouds"];
        let clouds = if c["source"] == "grib2" {
            CloudWords::Grib2 {
                files: file_names(&c["paths"]),
            }
        } else {
            CloudWords::Layer {
                z_low_m: num(&c["z_low_m"]),
                z_up_m: num(&c["z_up_m"]),
            }
        };
        Some(Weather {
            wind,
            max_wind_m_s: w["wind"]["max_speed_m_s"].as_f64().unwrap_or(0.0),
            clouds,
            clouds_enabled: c["enabled"] == true,
        })
    }

    /// `none`, `constant`, `layers` or `grib2`: the scenario's `wind.model`.
    pub fn wind_model(&self) -> &'static str {
        match self.wind {
            WindWords::Still => "none",
            WindWords::Constant { .. } => "constant",
            WindWords::Layers { .. } => "layers",
            WindWords::Grib2 { .. } => "grib2",
        }
    }

    /// `layer` or `grib2`: the scenario's `clouds.source`.
    pub fn cloud_source(&self) -> &'static str {
        match self.clouds {
            CloudWords::Layer { .. } => "layer",
            CloudWords::Grib2 { .. } => "grib2",
        }
    }

    /// The weather in one sentence (`Weather: a constant wind of 8.0 m/s
    /// from 270°; a cloud layer from 3500 to 8000 m. …`).
    pub fn sentence(&self) -> String {
        let fastest = self.max_wind_m_s;
        let wind = match &self.wind {
            WindWords::Constant {
                speed_m_s,
                from_deg,
            } => format!("a constant wind of {speed_m_s:.1} m/s from {from_deg:.0}°"),
            WindWords::Layers {
                count,
                altitude_min_m,
                altitude_max_m,
            } => format!(
                "a wind in {count} layers by altitude ({altitude_min_m:.0} to {altitude_max_m:.0} m), up to {fastest:.1} m/s"
            ),
            WindWords::Grib2 { files } => format!(
                "the wind of the forecast {} (up to {fastest:.1} m/s)",
                files.join(", ")
            ),
            WindWords::Still => "still air".to_string(),
        };
        let clouds = match &self.clouds {
            _ if !self.clouds_enabled => "no clouds".to_string(),
            CloudWords::Grib2 { files } => {
                format!("the clouds of the forecast {}", files.join(", "))
            }
            CloudWords::Layer { z_low_m, z_up_m } => {
                format!("a cloud layer from {z_low_m:.0} to {z_up_m:.0} m")
            }
        };
        format!(
            "Weather: {wind}; {clouds}. Directions are where the wind blows from, clockwise from true north; the tours are planned and checked in it."
        )
    }

    /// The weather as JSON: `wind` (`model` and its parameters under their
    /// scenario names — `speed_m_s` and `from_deg`; `layers`,
    /// `altitude_min_m` and `altitude_max_m`; `files` — and
    /// `max_speed_m_s`), `clouds` (`source`, `enabled`, and `z_low_m` and
    /// `z_up_m` or `files`) and `description`, [`Weather::sentence`].
    pub fn json(&self) -> Value {
        let mut wind = Map::new();
        wind.insert("model".into(), json!(self.wind_model()));
        match &self.wind {
            WindWords::Still => {}
            WindWords::Constant {
                speed_m_s,
                from_deg,
            } => {
                wind.insert("speed_m_s".into(), json!(speed_m_s));
                wind.insert("from_deg".into(), json!(from_deg));
            }
            WindWords::Layers {
                count,
                altitude_min_m,
                altitude_max_m,
            } => {
                wind.insert("layers".into(), json!(count));
                wind.insert("altitude_min_m".into(), json!(altitude_min_m));
                wind.insert("altitude_max_m".into(), json!(altitude_max_m));
            }
            WindWords::Grib2 { files } => {
                wind.insert("files".into(), json!(files));
            }
        }
        wind.insert("max_speed_m_s".into(), json!(self.max_wind_m_s));
        let mut clouds = Map::new();
        clouds.insert("source".into(), json!(self.cloud_source()));
        clouds.insert("enabled".into(), json!(self.clouds_enabled));
        match &self.clouds {
            CloudWords::Layer { z_low_m, z_up_m } => {
                clouds.insert("z_low_m".into(), json!(z_low_m));
                clouds.insert("z_up_m".into(), json!(z_up_m));
            }
            CloudWords::Grib2 { files } => {
                clouds.insert("files".into(), json!(files));
            }
        }
        json!({"wind": wind, "clouds": clouds, "description": self.sentence()})
    }

    /// [`Weather::json`] as flat name/value pairs (`wind_model`,
    /// `wind_speed_m_s`, …, `clouds_source`, …, `weather`, the sentence),
    /// a list of names (`files`) joined by `", "`.
    pub fn pairs(&self) -> Vec<(String, String)> {
        let v = self.json();
        let mut out = Vec::new();
        for group in ["wind", "clouds"] {
            if let Some(m) = v[group].as_object() {
                for (k, x) in m {
                    let text = match x {
                        Value::String(s) => s.clone(),
                        Value::Array(a) => a
                            .iter()
                            .map(|e| e.as_str().map_or_else(|| e.to_string(), str::to_string))
                            .collect::<Vec<_>>()
                            .join(", "),
                        other => other.to_string(),
                    };
                    out.push((format!("{group}_{k}"), text));
                }
            }
        }
        out.push((
            "weather".into(),
            v["description"].as_str().unwrap_or("").to_string(),
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn still_air_under_the_layer_has_no_weather() {
        let still =
            json!({"scenario": {"clouds": {"enabled": true, "z_low_m": 3500.0, "z_up_m": 8000.0}}});
        assert_eq!(Weather::of_summary(&still), None);
    }

    #[test]
    fn a_constant_wind_is_said_with_its_speed_and_direction() {
        let windy = json!({
            "weather": {"wind": {"max_speed_m_s": 8.5}},
            "scenario": {
                "wind": {"model": "constant", "speed_m_s": 8.5, "from_deg": 292.4},
                "clouds": {"enabled": true, "z_low_m": 3500.0, "z_up_m": 8000.0},
            },
        });
        let w = Weather::of_summary(&windy).unwrap();
        assert!(
            w.sentence().starts_with(
                "Weather: a constant wind of 8.5 m/s from 292°; a cloud layer from 3500 to 8000 m."
            ),
            "{}",
            w.sentence()
        );
        let j = w.json();
        assert_eq!(j["wind"]["model"], "constant");
        assert_eq!(j["wind"]["speed_m_s"], 8.5);
        assert_eq!(j["wind"]["from_deg"], 292.4);
        assert_eq!(j["clouds"]["source"], "layer");
        assert_eq!(j["clouds"]["z_up_m"], 8000.0);
        let p = w.pairs();
        let get = |k: &str| p.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str());
        assert_eq!(get("wind_model"), Some("constant"));
        assert_eq!(get("wind_speed_m_s"), Some("8.5"));
        assert_eq!(get("wind_from_deg"), Some("292.4"));
        assert_eq!(get("clouds_source"), Some("layer"));
        assert_eq!(get("clouds_enabled"), Some("true"));
        assert_eq!(get("weather"), Some(w.sentence().as_str()));
    }

    #[test]
    fn layers_and_forecasts_are_said_by_count_range_and_file_names() {
        let layered = json!({
            "weather": {"wind": {"max_speed_m_s": 12.0}},
            "scenario": {
                "wind": {"model": "layers", "layers": [
                    {"altitude_m": 9000.0, "speed_m_s": 12.0, "from_deg": 250.0},
                    {"altitude_m": 6500.0, "speed_m_s": 4.0, "from_deg": 200.0},
                    {"altitude_m": 7000.0, "speed_m_s": 6.0, "from_deg": 220.0},
                ]},
                "clouds": {"enabled": false, "z_low_m": 3500.0, "z_up_m": 8000.0},
            },
        });
        let w = Weather::of_summary(&layered).unwrap();
        assert_eq!(
            w.wind,
            WindWords::Layers {
                count: 3,
                altitude_min_m: 6500.0,
                altitude_max_m: 9000.0
            }
        );
        assert!(
            w.sentence().contains(
                "a wind in 3 layers by altitude (6500 to 9000 m), up to 12.0 m/s; no clouds."
            ),
            "{}",
            w.sentence()
        );
        let forecast = json!({
            "weather": {"wind": {"max_speed_m_s": 6.3}},
            "scenario": {
                "wind": {"model": "grib2", "paths": ["/data/gfs.f003", "rel/gfs.f006"]},
                "clouds": {"enabled": true, "source": "grib2", "paths": ["/data/clouds.grib2"]},
            },
        });
        let w = Weather::of_summary(&forecast).unwrap();
        assert!(w.sentence().contains("the wind of the forecast gfs.f003, gfs.f006 (up to 6.3 m/s); the clouds of the forecast clouds.grib2"), "{}", w.sentence());
        let p = w.pairs();
        assert!(p.contains(&("wind_files".into(), "gfs.f003, gfs.f006".into())));
        assert!(p.contains(&("clouds_source".into(), "grib2".into())));
        assert_eq!(w.json()["clouds"]["files"], json!(["clouds.grib2"]));
    }
}
