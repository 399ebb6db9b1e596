//! Sun position and sunrise/sunset, from NREL's Solar Position Algorithm (SPA,
//! Reda & Andreas 2004) as implemented by the `solar-positioning` crate.
//!
//! Azimuth is measured clockwise from north, in degrees [0, 360): 90° is east.
//! `elevation_deg` is geometric (no refraction), the direction the terrain
//! shadow and the panel incidence use; `apparent_elevation_deg` adds standard
//! refraction (1013.25 hPa, 15 °C). Sunrise and sunset are the crossings of a
//! geometric elevation of −0.8333° (refraction 34′ plus the solar radius 16′),
//! pvlib's and NOAA's convention. ΔT (TT − UT1) comes from the Espenak–Meeus
//! polynomial for the date (about 69 s in 2021; pvlib's default is 67 s).

use chrono::{DateTime, Datelike, FixedOffset, NaiveDate};
use solar_positioning::{
    delta_t, Horizon, Location, RefractionCorrection, SolarEvents, SolarPositions,
};

/// Errors of the sun-position functions: invalid coordinates or a time out of
/// the algorithm's range.
#[derive(Debug, Clone, PartialEq)]
pub struct SunError(pub String);

impl std::fmt::Display for SunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SunError {}

fn sun_error(e: impl std::fmt::Display) -> SunError {
    SunError(e.to_string())
}

/// Where the sun stands for an observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunPosition {
    /// Azimuth [deg], clockwise from north, in [0, 360).
    pub azimuth_deg: f64,
    /// Geometric elevation above the horizon [deg] (no refraction).
    pub elevation_deg: f64,
    /// Apparent elevation with standard atmospheric refraction [deg].
    pub apparent_elevation_deg: f64,
}

/// Sun position by NREL SPA at `time` for an observer at `latitude_deg`
/// [deg, −90..90, north positive], `longitude_deg` [deg, −180..180, east
/// positive] and `height_m` [m above sea level].
pub fn sun_position(
    latitude_deg: f64,
    longitude_deg: f64,
    height_m: f64,
    time: &DateTime<FixedOffset>,
) -> Result<SunPosition, SunError> {
    let location = Location {
        latitude: latitude_deg,
        longitude: longitude_deg,
    };
    let dt = delta_t::estimate_from_date_like(time).map_err(sun_error)?;
    let prepared = SolarPositions::new()
        .for_time(time, dt)
        .map_err(sun_error)?;
    let geometric = prepared.at(location, height_m, None).map_err(sun_error)?;
    let apparent = prepared
        .at(location, height_m, Some(RefractionCorrection::standard()))
        .map_err(sun_error)?;
    Ok(SunPosition {
        azimuth_deg: geometric.azimuth(),
        elevation_deg: geometric.elevation_angle(),
        apparent_elevation_deg: apparent.elevation_angle(),
    })
}

/// Sunrise and sunset of one local calendar day.
#[derive(Debug, Clone, PartialEq)]
pub struct SunEvents {
    /// First rising crossing of −0.8333° on that day, if any.
    pub sunrise: Option<DateTime<FixedOffset>>,
    /// Last setting crossing of −0.8333° on that day, if any.
    pub sunset: Option<DateTime<FixedOffset>>,
    /// The sun stays above the horizon all day (polar day).
    pub always_up: bool,
    /// The sun stays below the horizon all day (polar night).
    pub always_down: bool,
}

/// Sunrise and sunset of the local calendar `date` in the time zone `offset`
/// for an observer at `latitude_deg`, `longitude_deg` [deg].
pub fn sun_events(
    latitude_deg: f64,
    longitude_deg: f64,
    date: NaiveDate,
    offset: &FixedOffset,
) -> Result<SunEvents, SunError> {
    let location = Location {
        latitude: latitude_deg,
        longitude: longitude_deg,
    };
    let dt = delta_t::estimate_from_date(date.year(), date.month()).map_err(sun_error)?;
    let events = SolarEvents::new()
        .for_date(date, offset, location, dt, Horizon::SunriseSunset)
        .map_err(sun_error)?;
    Ok(SunEvents {
        sunrise: events.rises.first().copied(),
        sunset: events.sets.last().copied(),
        always_up: events.always_above(),
        always_down: events.always_below(),
    })
}

/// Unit vector toward the sun in the local ENU frame, for azimuth
/// `azimuth_deg` [deg, clockwise from north] and elevation `elevation_deg`
/// [deg]: `[cos e sin A, cos e cos A, sin e]` (east, north, up).
///
/// The paper writes `V_s = [cos α_e cos α_z, cos α_e sin α_z, sin α_e]`, which is
/// the same vector when its α_z is counted from the x axis (east) toward north;
/// SPA counts from north clockwise, hence the swap (`docs/MODEL.md`).
pub fn sun_unit_vector_enu(azimuth_deg: f64, elevation_deg: f64) -> [f64; 3] {
    let (sa, ca) = azimuth_deg.to_radians().sin_cos();
    let (se, ce) = elevation_deg.to_radians().sin_cos();
    [ce * sa, ce * ca, se]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sydney_1300() -> DateTime<FixedOffset> {
        DateTime::parse_from_rfc3339("2021-01-01T13:00:00+11:00").unwrap()
    }

    #[test]
    fn sydney_new_year_1300_matches_pvlib() {
        // pvlib.solarposition.get_solarposition(2021-01-01 13:00+11:00, -33.87, 151.21):
        // azimuth 358.334°, elevation 79.12° (both rounded as printed by pvlib). SPA here
        // gives 358.33447° and 79.11775°: the tolerance is the rounding of the reference.
        let p = sun_position(-33.87, 151.21, 0.0, &sydney_1300()).unwrap();
        assert!((p.azimuth_deg - 358.334).abs() < 0.000_5 + 1e-6, "{p:?}");
        assert!((p.elevation_deg - 79.12).abs() < 0.005, "{p:?}");
        // Refraction raises the sun by about 0.003° at 79° elevation.
        let r = p.apparent_elevation_deg - p.elevation_deg;
        assert!(r > 0.002 && r < 0.005, "{r}");
    }

    /// Sunrise and sunset on 2021-01-01 (UTC+11) at Sydney's latitude
    /// (−33.87°) and `longitude_deg`.
    fn new_year_2021_events_at_sydney_latitude(longitude_deg: f64) -> SunEvents {
        let off = FixedOffset::east_opt(11 * 3600).unwrap();
        let day = NaiveDate::from_ymd_opt(2021, 1, 1).unwrap();
        sun_events(-33.87, longitude_deg, day, &off).unwrap()
    }

    #[test]
    fn sydney_new_year_sunrise_and_sunset_match_pvlib() {
        // pvlib (SPA, −0.8333°): sunrise 05:47:40, sunset 20:09:25 local.
        let e = new_year_2021_events_at_sydney_latitude(151.21);
        let rise = e.sunrise.unwrap();
        let set = e.sunset.unwrap();
        let want_rise = DateTime::parse_from_rfc3339("2021-01-01T05:47:40+11:00").unwrap();
        let want_set = DateTime::parse_from_rfc3339("2021-01-01T20:09:25+11:00").unwrap();
        // Reference times are whole seconds; this crate's search gives 05:47:40.28 and 20:09:25.70.
        assert!((rise - want_rise).num_milliseconds().abs() < 1000, "{rise}");
        assert!((set - want_set).num_milliseconds().abs() < 1000, "{set}");
        assert!(!e.always_up && !e.always_down);
    }

    #[test]
    fn the_paper_longitude_115_21_is_a_typo() {
        // At 115.21° E (Perth's meridian) with UTC+11 the sun would rise near 08:27,
        // not the paper's 5:47.
        let e = new_year_2021_events_at_sydney_latitude(115.21);
        let rise = e.sunrise.unwrap();
        let paper = DateTime::parse_from_rfc3339("2021-01-01T05:47:00+11:00").unwrap();
        assert!((rise - paper).num_minutes() > 120, "{rise}");
    }

    #[test]
    fn polar_night_and_day_have_no_events() {
        let off = FixedOffset::east_opt(0).unwrap();
        let d = NaiveDate::from_ymd_opt(2021, 1, 1).unwrap();
        let north = sun_events(80.0, 0.0, d, &off).unwrap();
        assert!(north.always_down && north.sunrise.is_none() && north.sunset.is_none());
        let south = sun_events(-80.0, 0.0, d, &off).unwrap();
        assert!(south.always_up && south.sunrise.is_none());
    }

    #[test]
    fn invalid_latitude_is_an_error() {
        assert!(sun_position(95.0, 0.0, 0.0, &sydney_1300()).is_err());
    }

    #[test]
    fn sun_vector_points_north_east_up_as_documented() {
        let n = sun_unit_vector_enu(0.0, 0.0);
        assert!((n[1] - 1.0).abs() < 1e-15 && n[0].abs() < 1e-15);
        let e = sun_unit_vector_enu(90.0, 0.0);
        assert!((e[0] - 1.0).abs() < 1e-15 && e[1].abs() < 1e-15);
        let up = sun_unit_vector_enu(123.0, 90.0);
        assert!((up[2] - 1.0).abs() < 1e-15);
    }
}

/// The sun's direction over a mission, tabulated by SPA at a fixed step from
/// the start and linearly interpolated between entries (then renormalised).
/// The sun moves about 0.25° per minute, so a 60 s table is accurate to about
/// 0.0003° between entries (the chord error of a 0.25° arc).
#[derive(Debug, Clone, PartialEq)]
pub struct SunTrack {
    /// Table step [s].
    pub step_s: f64,
    /// Unit vectors toward the sun (ENU) at `k · step_s` after the start.
    pub unit_vectors_enu: Vec<[f64; 3]>,
    /// Geometric elevations [deg] at the same instants.
    pub elevations_deg: Vec<f64>,
}

impl SunTrack {
    /// Tabulates the sun for an observer at `latitude_deg`, `longitude_deg`
    /// [deg] from `start` over `duration_s` [s] every `step_s` [s].
    pub fn compute(
        latitude_deg: f64,
        longitude_deg: f64,
        start: &DateTime<FixedOffset>,
        duration_s: f64,
        step_s: f64,
    ) -> Result<SunTrack, SunError> {
        if !(step_s.is_finite() && step_s > 0.0 && duration_s.is_finite() && duration_s >= 0.0) {
            return Err(SunError(format!(
                "invalid sun table: duration {duration_s} s, step {step_s} s"
            )));
        }
        let n = (duration_s / step_s).ceil() as usize + 2;
        let mut unit_vectors_enu = Vec::with_capacity(n);
        let mut elevations_deg = Vec::with_capacity(n);
        for k in 0..n {
            let t = *start
                + chrono::Duration::milliseconds((k as f64 * step_s * 1000.0).round() as i64);
            let p = sun_position(latitude_deg, longitude_deg, 0.0, &t)?;
            unit_vectors_enu.push(sun_unit_vector_enu(p.azimuth_deg, p.elevation_deg));
            elevations_deg.push(p.elevation_deg);
        }
        Ok(SunTrack {
            step_s,
            unit_vectors_enu,
            elevations_deg,
        })
    }

    /// Duration covered by the table [s].
    pub fn duration_s(&self) -> f64 {
        (self.unit_vectors_enu.len().saturating_sub(1)) as f64 * self.step_s
    }

    /// Unit vector toward the sun (ENU) at `t_s` [s] after the start; clamped
    /// to the table's ends.
    pub fn unit_vector_enu_at(&self, t_s: f64) -> [f64; 3] {
        self.unit_vector_enu_and_elevation_deg_at(t_s).0
    }

    /// [`SunTrack::unit_vector_enu_at`] and [`SunTrack::elevation_deg_at`] in
    /// one table look-up: (unit vector [1], elevation [°]).
    pub fn unit_vector_enu_and_elevation_deg_at(&self, t_s: f64) -> ([f64; 3], f64) {
        let (i, f) = self.index_and_fraction(t_s);
        let j = (i + 1).min(self.elevations_deg.len() - 1);
        let elevation =
            self.elevations_deg[i] + f * (self.elevations_deg[j] - self.elevations_deg[i]);
        let (a, b) = (
            self.unit_vectors_enu[i],
            self.unit_vectors_enu[(i + 1).min(self.unit_vectors_enu.len() - 1)],
        );
        let v = [
            a[0] + f * (b[0] - a[0]),
            a[1] + f * (b[1] - a[1]),
            a[2] + f * (b[2] - a[2]),
        ];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        ([v[0] / n, v[1] / n, v[2] / n], elevation)
    }

    /// Geometric elevation [deg] at `t_s` [s] after the start (linear interpolation).
    pub fn elevation_deg_at(&self, t_s: f64) -> f64 {
        let (i, f) = self.index_and_fraction(t_s);
        let (a, b) = (
            self.elevations_deg[i],
            self.elevations_deg[(i + 1).min(self.elevations_deg.len() - 1)],
        );
        a + f * (b - a)
    }

    /// Azimuth [rad, clockwise from north] and elevation [rad] at `t_s` [s].
    pub fn azimuth_elevation_rad_at(&self, t_s: f64) -> (f64, f64) {
        let v = self.unit_vector_enu_at(t_s);
        (
            v[0].atan2(v[1]).rem_euclid(std::f64::consts::TAU),
            v[2].clamp(-1.0, 1.0).asin(),
        )
    }

    fn index_and_fraction(&self, t_s: f64) -> (usize, f64) {
        let last = self.unit_vectors_enu.len() - 1;
        let u = (t_s / self.step_s).clamp(0.0, last as f64);
        // u ≥ 0 (or NaN, which `as` maps to 0): truncation is the floor, without a call.
        let i = (u as usize).min(last.saturating_sub(1));
        (i, (u - i as f64).clamp(0.0, 1.0))
    }
}

#[cfg(test)]
mod track_tests {
    use super::*;

    #[test]
    fn interpolated_track_matches_spa_between_entries() {
        let start = DateTime::parse_from_rfc3339("2021-01-01T13:00:00+11:00").unwrap();
        let track = SunTrack::compute(-33.87, 151.21, &start, 3.0 * 3600.0, 60.0).unwrap();
        for k in [0.0, 17.5, 1234.5, 7777.7, 10_799.0] {
            let t = start + chrono::Duration::milliseconds((k * 1000.0) as i64);
            let p = sun_position(-33.87, 151.21, 0.0, &t).unwrap();
            let exact = sun_unit_vector_enu(p.azimuth_deg, p.elevation_deg);
            let v = track.unit_vector_enu_at(k);
            let cos = (0..3).map(|i| v[i] * exact[i]).sum::<f64>().min(1.0);
            assert!(
                cos.acos().to_degrees() < 0.001,
                "t = {k}: {}°",
                cos.acos().to_degrees()
            );
            assert!((track.elevation_deg_at(k) - p.elevation_deg).abs() < 0.001);
        }
        let (az, el) = track.azimuth_elevation_rad_at(0.0);
        assert!(
            (az.to_degrees() - 358.3345).abs() < 1e-3 && (el.to_degrees() - 79.1178).abs() < 1e-3
        );
    }
}
