//! The state a re-plan starts from, in one form whatever its source: a
//! geographic position (or local coordinates), the true heading, the pitch,
//! the energy in the battery, the time and the sites already visited. Read
//! from a JSON file (`--state`) or from a MAVLink telemetry log
//! (`--state-from-tlog`), or computed from a planned tour (`--at-s`); then
//! turned into the planner's initial state in the local frame and checked
//! against the scenario. Every error is one line naming the file, the field,
//! the value and what is allowed.

use std::path::Path;

use chrono::{DateTime, FixedOffset, SecondsFormat};
use serde_json::{json, Map, Value};
use solar_uav_io::tlog::{read_tlog, HEADING_UNKNOWN_CDEG};
use solar_uav_model::kinematics::State;
use solar_uav_scenario::{Scenario, Shown};
use solar_uav_setup::world::{World, DEPOT_CHECK_STEP_M};
use solar_uav_setup::AirStart;
use solar_uav_world::clearance::minimum_safe_altitude_brute_force_m;
use solar_uav_world::geodesy::LocalFrame;

use crate::Failure;

/// Where the state is: geographic or in the local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Position {
    /// Latitude, longitude [deg] (WGS 84) and altitude above sea level [m].
    Geo {
        /// Latitude [deg].
        lat_deg: f64,
        /// Longitude [deg].
        lon_deg: f64,
        /// Altitude above mean sea level [m].
        alt_amsl_m: f64,
    },
    /// The scenario's local frame [m]: x east, y north, z above sea level.
    Local {
        /// East [m].
        x_m: f64,
        /// North [m].
        y_m: f64,
        /// Up, above sea level [m].
        z_m: f64,
    },
}

/// The names of a state's fields in its source, for messages.
#[derive(Debug, Clone)]
pub struct Labels {
    /// The source (a file, or the tour and `--at-s`).
    pub source: String,
    /// The horizontal position.
    pub position: String,
    /// The altitude.
    pub altitude: String,
    /// The pitch.
    pub pitch: String,
    /// The energy.
    pub energy: String,
    /// The visited sites.
    pub visited: String,
}

impl Labels {
    /// The fields of a JSON state file `source`.
    fn json(source: &str, local: bool) -> Labels {
        let field = |f: &str| format!("field {f}");
        Labels {
            source: source.to_string(),
            position: field(if local { "x_m/y_m" } else { "lat_deg/lon_deg" }),
            altitude: field(if local { "z_m" } else { "alt_amsl_m" }),
            pitch: field("pitch_deg"),
            energy: field("energy_wh"),
            visited: field("visited"),
        }
    }
}

/// A state a re-plan starts from.
#[derive(Debug, Clone)]
pub struct AirState {
    /// Position.
    pub position: Position,
    /// True heading [deg], clockwise from geodetic north.
    pub heading_deg: f64,
    /// Pitch (the flight path angle θ) [deg], nose up positive.
    pub pitch_deg: f64,
    /// Energy in the battery [Wh].
    pub energy_wh: f64,
    /// The time of the state.
    pub time: DateTime<FixedOffset>,
    /// Sites already visited, by name, in the order visited.
    pub visited: Vec<String>,
    /// Names of the fields in the source.
    pub labels: Labels,
}

/// Largest state file read [bytes].
const MAX_STATE_BYTES: u64 = 1024 * 1024;

/// The fields a JSON state may have.
const STATE_FIELDS: &str = "lat_deg, lon_deg, alt_amsl_m (or x_m, y_m, z_m), heading_deg, pitch_deg, energy_wh, time, visited";

/// Reads a JSON state file (`--state`).
pub fn read_state_json(path: &Path) -> Result<AirState, Failure> {
    let shown = path.display().to_string();
    let meta = std::fs::metadata(path)
        .map_err(|e| Failure::input(format!("{shown}: cannot read: {e}")))?;
    if meta.len() > MAX_STATE_BYTES {
        return Err(Failure::input(format!(
            "{shown}: {} bytes; allowed: a state file of at most {MAX_STATE_BYTES} bytes",
            meta.len()
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("{shown}: cannot read: {e}")))?;
    parse_state_json(&text, &shown)
}

/// Parses the text of a JSON state; `file` names it in errors.
pub fn parse_state_json(text: &str, file: &str) -> Result<AirState, Failure> {
    let value: Value = serde_json::from_str(text).map_err(|e| {
        Failure::input(format!(
            "{file}: not JSON ({e}); allowed: an object with {STATE_FIELDS}"
        ))
    })?;
    let Value::Object(o) = value else {
        return Err(Failure::input(format!(
            "{file}: not a JSON object; allowed: an object with {STATE_FIELDS}"
        )));
    };
    for key in o.keys() {
        let known = [
            "lat_deg",
            "lon_deg",
            "alt_amsl_m",
            "x_m",
            "y_m",
            "z_m",
            "heading_deg",
            "pitch_deg",
            "energy_wh",
            "time",
            "visited",
        ];
        if !known.contains(&key.as_str()) {
            return Err(Failure::input(format!(
                "{file}: field {key:?} is not a state field; allowed: {STATE_FIELDS}"
            )));
        }
    }
    let geo = ["lat_deg", "lon_deg", "alt_amsl_m"]
        .iter()
        .any(|k| o.contains_key(*k));
    let local = ["x_m", "y_m", "z_m"].iter().any(|k| o.contains_key(*k));
    let position = match (geo, local) {
        (true, true) => {
            return Err(Failure::input(format!(
                "{file}: both lat_deg/lon_deg/alt_amsl_m and x_m/y_m/z_m are given; allowed: one of the two forms of the position"
            )))
        }
        (false, false) => {
            return Err(Failure::input(format!(
                "{file}: field lat_deg is missing; allowed: the position as lat_deg, lon_deg, alt_amsl_m (or x_m, y_m, z_m in the scenario's local frame)"
            )))
        }
        (true, false) => {
            let lat_deg = number(&o, file, "lat_deg")?;
            let lon_deg = number(&o, file, "lon_deg")?;
            if !(-90.0..=90.0).contains(&lat_deg) {
                return Err(Failure::input(format!(
                    "{file}: field lat_deg = {lat_deg}: allowed: a latitude from -90 to 90"
                )));
            }
            if !(-180.0..=180.0).contains(&lon_deg) {
                return Err(Failure::input(format!(
                    "{file}: field lon_deg = {lon_deg}: allowed: a longitude from -180 to 180"
                )));
            }
            Position::Geo {
                lat_deg,
                lon_deg,
                alt_amsl_m: number(&o, file, "alt_amsl_m")?,
            }
        }
        (false, true) => Position::Local {
            x_m: number(&o, file, "x_m")?,
            y_m: number(&o, file, "y_m")?,
            z_m: number(&o, file, "z_m")?,
        },
    };
    let heading_deg = number(&o, file, "heading_deg")?;
    if !(0.0..=360.0).contains(&heading_deg) {
        return Err(Failure::input(format!(
            "{file}: field heading_deg = {heading_deg}: allowed: a true heading from 0 to 360 degrees, clockwise from north"
        )));
    }
    let pitch_deg = number(&o, file, "pitch_deg")?;
    let energy_wh = number(&o, file, "energy_wh")?;
    let time = match o.get("time") {
        Some(Value::String(t)) => DateTime::parse_from_rfc3339(t).map_err(|_| {
            Failure::input(format!(
                "{file}: field time = {t:?}: allowed: an RFC 3339 date and time with its offset, e.g. \"2021-01-01T14:30:00+11:00\""
            ))
        })?,
        Some(other) => {
            return Err(Failure::input(format!(
                "{file}: field time = {other}: allowed: an RFC 3339 date and time as a string, e.g. \"2021-01-01T14:30:00+11:00\""
            )))
        }
        None => {
            return Err(Failure::input(format!(
                "{file}: field time is missing; allowed: an RFC 3339 date and time, e.g. \"2021-01-01T14:30:00+11:00\""
            )))
        }
    };
    let visited = match o.get("visited") {
        None => Vec::new(),
        Some(Value::Array(a)) => a
            .iter()
            .map(|v| match v {
                Value::String(s) => Ok(s.clone()),
                other => Err(Failure::input(format!(
                    "{file}: field visited holds {other}: allowed: a list of site names (strings)"
                ))),
            })
            .collect::<Result<_, _>>()?,
        Some(other) => {
            return Err(Failure::input(format!(
                "{file}: field visited = {other}: allowed: a list of site names, e.g. [\"A\"]"
            )))
        }
    };
    Ok(AirState {
        position,
        heading_deg,
        pitch_deg,
        energy_wh,
        time,
        visited,
        labels: Labels::json(file, matches!(position, Position::Local { .. })),
    })
}

/// A required finite number of a JSON state.
fn number(o: &Map<String, Value>, file: &str, key: &str) -> Result<f64, Failure> {
    match o.get(key) {
        Some(v) => v
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| Failure::input(format!("{file}: field {key} = {v}: allowed: a number"))),
        None => Err(Failure::input(format!(
            "{file}: field {key} is missing; allowed: an object with {STATE_FIELDS}"
        ))),
    }
}

/// Watt-hours in a hectojoule (`BATTERY_STATUS.energy_consumed`).
pub const WH_PER_HJ: f64 = 100.0 / 3600.0;

/// What a telemetry log gives besides the state: the track of every
/// `GLOBAL_POSITION_INT` (latitude, longitude [deg], altitude [m]).
pub struct TlogState {
    /// The state (`visited` empty: a log does not say).
    pub state: AirState,
    /// The vehicle's logged positions.
    pub track: Vec<[f64; 3]>,
    /// How the energy was obtained, for summary.json.
    pub energy_from: &'static str,
}

/// The state in a MAVLink telemetry log (`--state-from-tlog`): the vehicle's
/// last `GLOBAL_POSITION_INT` (position; heading from `hdg`, or from
/// `ATTITUDE.yaw` when `hdg` is unknown), `ATTITUDE` (pitch),
/// `BATTERY_STATUS` (energy: `E_max − energy_consumed`, or
/// `battery_remaining` % of `E_max` when the autopilot does not estimate the
/// energy) and `SYSTEM_TIME` (the time, advanced to the position's
/// `time_boot_ms`). `e_max_wh` is the scenario's battery capacity.
pub fn read_state_tlog(path: &Path, e_max_wh: f64) -> Result<TlogState, Failure> {
    let file = path.display().to_string();
    let log = read_tlog(path).map_err(Failure::input)?;
    let v = &log.vehicle;
    let sys = log.system_id;
    let missing = |message: &str, what: &str| {
        Failure::input(format!(
            "{file}: no {message} message from system {sys} (the vehicle whose GLOBAL_POSITION_INT is last); allowed: a telemetry log with GLOBAL_POSITION_INT, ATTITUDE, BATTERY_STATUS and SYSTEM_TIME ({message} gives {what})"
        ))
    };
    let p = v
        .position
        .ok_or_else(|| missing("GLOBAL_POSITION_INT", "the position"))?;
    let attitude = v.attitude.ok_or_else(|| missing("ATTITUDE", "the pitch"))?;
    let battery = v
        .battery
        .ok_or_else(|| missing("BATTERY_STATUS", "the energy in the battery"))?;
    let clock = v
        .system_time
        .ok_or_else(|| missing("SYSTEM_TIME", "the time"))?;
    let heading_deg = if p.hdg_cdeg != HEADING_UNKNOWN_CDEG {
        f64::from(p.hdg_cdeg) / 100.0
    } else {
        f64::from(attitude.yaw_rad).to_degrees().rem_euclid(360.0)
    };
    let (energy_wh, energy_from) = if battery.energy_consumed_hj >= 0 {
        (
            e_max_wh - f64::from(battery.energy_consumed_hj) * WH_PER_HJ,
            "BATTERY_STATUS.energy_consumed",
        )
    } else if battery.battery_remaining_pct >= 0 {
        (
            e_max_wh * f64::from(battery.battery_remaining_pct) / 100.0,
            "BATTERY_STATUS.battery_remaining",
        )
    } else {
        return Err(Failure::input(format!(
            "{file}: BATTERY_STATUS (battery {}) has energy_consumed = -1 and battery_remaining = -1; allowed: a BATTERY_STATUS that gives the energy consumed or the remaining charge",
            battery.id
        )));
    };
    if clock.time_unix_usec == 0 {
        return Err(Failure::input(format!(
            "{file}: SYSTEM_TIME time_unix_usec = 0 (the vehicle has no clock); allowed: the Unix time in µs"
        )));
    }
    let usec = i64::try_from(clock.time_unix_usec)
        .unwrap_or(i64::MAX)
        .saturating_add(
            (i64::from(p.time_boot_ms) - i64::from(clock.time_boot_ms)).saturating_mul(1000),
        );
    let time = DateTime::from_timestamp_micros(usec)
        .map(|t| t.fixed_offset())
        .ok_or_else(|| {
            Failure::input(format!(
                "{file}: SYSTEM_TIME time_unix_usec = {}: allowed: a representable Unix time in µs",
                clock.time_unix_usec
            ))
        })?;
    let message = |m: &str, f: &str| format!("{m} {f}");
    let state = AirState {
        position: Position::Geo {
            lat_deg: f64::from(p.lat_e7) * 1e-7,
            lon_deg: f64::from(p.lon_e7) * 1e-7,
            alt_amsl_m: f64::from(p.alt_mm) * 1e-3,
        },
        heading_deg,
        pitch_deg: f64::from(attitude.pitch_rad).to_degrees(),
        energy_wh,
        time,
        visited: Vec::new(),
        labels: Labels {
            source: file.clone(),
            position: message("GLOBAL_POSITION_INT", "lat/lon"),
            altitude: message("GLOBAL_POSITION_INT", "alt"),
            pitch: message("ATTITUDE", "pitch"),
            energy: message("BATTERY_STATUS", "energy"),
            visited: "--visited".to_string(),
        },
    };
    Ok(TlogState {
        state,
        track: v.track.clone(),
        energy_from,
    })
}

impl AirState {
    /// The state in the form of a JSON state file, every number with all its
    /// digits (so `replan --state` of it starts from the same state).
    pub fn to_json(&self, offset: &FixedOffset) -> Value {
        let mut o = Map::new();
        match self.position {
            Position::Geo {
                lat_deg,
                lon_deg,
                alt_amsl_m,
            } => {
                o.insert("lat_deg".into(), json!(lat_deg));
                o.insert("lon_deg".into(), json!(lon_deg));
                o.insert("alt_amsl_m".into(), json!(alt_amsl_m));
            }
            Position::Local { x_m, y_m, z_m } => {
                o.insert("x_m".into(), json!(x_m));
                o.insert("y_m".into(), json!(y_m));
                o.insert("z_m".into(), json!(z_m));
            }
        }
        o.insert("heading_deg".into(), json!(self.heading_deg));
        o.insert("pitch_deg".into(), json!(self.pitch_deg));
        o.insert("energy_wh".into(), json!(self.energy_wh));
        o.insert(
            "time".into(),
            json!(self
                .time
                .with_timezone(offset)
                .to_rfc3339_opts(SecondsFormat::AutoSi, true)),
        );
        o.insert("visited".into(), json!(self.visited));
        Value::Object(o)
    }

    /// The checks that need no terrain: |θ| ≤ θ_max, and the energy above 0
    /// (and above the reserve) and at most E_max.
    pub fn check_pitch_and_energy(&self, s: &Scenario) -> Result<(), Failure> {
        let l = &self.labels;
        let bad = |label: &str, value: String, allowed: String| {
            Failure::input(format!(
                "{}: {label} = {value}: allowed: {allowed}",
                l.source
            ))
        };
        let theta_max = s.aircraft.theta_max_deg;
        if self.pitch_deg.abs() > theta_max {
            return Err(bad(
                &l.pitch,
                format!("{} deg", self.pitch_deg),
                format!("a pitch from -{theta_max} to {theta_max} deg (aircraft.theta_max_deg)"),
            ));
        }
        let (e_max, reserve) = (s.energy.e_max_wh, s.energy.reserve_wh);
        if !(self.energy_wh > 0.0 && self.energy_wh > reserve && self.energy_wh <= e_max) {
            let floor = if reserve > 0.0 {
                format!("above the reserve {reserve} Wh")
            } else {
                "above 0".to_string()
            };
            return Err(bad(
                &l.energy,
                format!("{} Wh", self.energy_wh),
                format!("{floor} and at most E_max = {e_max} Wh (energy.e_max_wh)"),
            ));
        }
        Ok(())
    }

    /// The planner's initial state of this state in `s`'s local frame,
    /// checked against `s` and its `world`: over the terrain, at least d_s
    /// from it and not above the ceiling, |θ| ≤ θ_max, the energy above 0
    /// (and above the reserve) and at most E_max.
    pub fn air_start(
        &self,
        s: &Scenario,
        world: &World,
        frame: &LocalFrame,
    ) -> Result<AirStart, Failure> {
        let l = &self.labels;
        let bad = |label: &str, value: String, allowed: String| {
            Failure::input(format!(
                "{}: {label} = {value}: allowed: {allowed}",
                l.source
            ))
        };
        let (x, y, z, lat, lon) = match self.position {
            Position::Geo {
                lat_deg,
                lon_deg,
                alt_amsl_m,
            } => {
                let (x, y) = frame.to_local_xy(lat_deg, lon_deg);
                (x, y, alt_amsl_m, lat_deg, lon_deg)
            }
            Position::Local { x_m, y_m, z_m } => {
                let (lat, lon) = frame.to_geographic(x_m, y_m).ok_or_else(|| {
                    bad(
                        &l.position,
                        format!("({x_m}, {y_m})"),
                        "a position over the terrain".into(),
                    )
                })?;
                (x_m, y_m, z_m, lat, lon)
            }
        };
        let terrain = &world.terrain;
        let (x0, x1, y0, y1) = terrain.extent_m();
        let shown_position = match self.position {
            Position::Geo {
                lat_deg, lon_deg, ..
            } => format!("({lat_deg}, {lon_deg}), at ({x:.1}, {y:.1}) m in the local frame"),
            Position::Local { .. } => format!("({x}, {y})"),
        };
        let Some(ground) = terrain.height_at_m(x, y) else {
            return Err(bad(
                &l.position,
                shown_position,
                format!(
                    "a position over the terrain: x from {x0} to {x1} m and y from {y0} to {y1} m"
                ),
            ));
        };
        let d_s = s.mission.safety_distance_m;
        let need = minimum_safe_altitude_brute_force_m(terrain, x, y, d_s, DEPOT_CHECK_STEP_M)
            .unwrap_or(f64::INFINITY);
        if z < need {
            return Err(bad(
                &l.altitude,
                format!("{z}"),
                format!(
                    "an altitude at least d_s = {d_s} m from the terrain (ground {ground:.1} m; at least {need:.1} m here)"
                ),
            ));
        }
        if z > s.mission.ceiling_m {
            return Err(bad(
                &l.altitude,
                format!("{z}"),
                format!(
                    "at most the ceiling mission.ceiling_m = {}",
                    Shown(s.mission.ceiling_m)
                ),
            ));
        }
        self.check_pitch_and_energy(s)?;
        Ok(AirStart {
            state: State {
                x_m: x,
                y_m: y,
                z_m: z,
                theta_rad: self.pitch_deg.to_radians(),
                psi_rad: frame.psi_of_heading_rad(lat, lon, self.heading_deg),
            },
            energy_wh: self.energy_wh,
        })
    }
}
