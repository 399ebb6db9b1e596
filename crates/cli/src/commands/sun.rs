//! `solar-uav sun`: the sun's position (NREL SPA) and that local day's sunrise and sunset.

use chrono::{DateTime, FixedOffset, SecondsFormat, Timelike};
use clap::Args;

use crate::outln;
use crate::Failure;

/// Arguments of `solar-uav sun`.
#[derive(Args, Debug)]
#[command(
    after_help = "Azimuth is clockwise from true north; elevation is geometric (no refraction), and the apparent
elevation adds the atmosphere's refraction.

Examples:
  solar-uav sun --lat -33.87 --lon 151.21 --time 2021-01-01T13:00:00+11:00
  solar-uav sun --lat 47.37 --lon 8.54 --time 2021-06-21T12:00:00Z --json

Exit status: 0; 2 on bad input."
)]
pub struct SunArgs {
    /// Latitude [deg], −90..90, north positive.
    #[arg(long, allow_hyphen_values = true)]
    pub lat: f64,
    /// Longitude [deg], −180..180, east positive.
    #[arg(long, allow_hyphen_values = true)]
    pub lon: f64,
    /// Instant, RFC 3339 with an offset, e.g. 2021-01-01T13:00:00+11:00.
    #[arg(long)]
    pub time: String,
    /// Print JSON with keys azimuth_deg, elevation_deg, apparent_elevation_deg, sunrise, sunset.
    #[arg(long)]
    pub json: bool,
}

/// `solar-uav sun`: sun position and that local day's sunrise and sunset.
pub fn sun(args: SunArgs) -> Result<(), Failure> {
    if !(args.lat.is_finite() && (-90.0..=90.0).contains(&args.lat)) {
        return Err(Failure::input(format!(
            "--lat {}: allowed: a latitude in degrees from -90 to 90",
            args.lat
        )));
    }
    if !(args.lon.is_finite() && (-180.0..=180.0).contains(&args.lon)) {
        return Err(Failure::input(format!(
            "--lon {}: allowed: a longitude in degrees from -180 to 180",
            args.lon
        )));
    }
    let time = DateTime::<FixedOffset>::parse_from_rfc3339(&args.time).map_err(|e| {
        Failure::input(format!(
            "--time {:?}: allowed: an RFC 3339 time with offset such as 2021-01-01T13:00:00+11:00 ({e})",
            args.time
        ))
    })?;
    let pos = solar_uav_model::sun::sun_position(args.lat, args.lon, 0.0, &time)
        .map_err(|e| Failure::input(format!("--time {:?}: {e}", args.time)))?;
    let events =
        solar_uav_model::sun::sun_events(args.lat, args.lon, time.date_naive(), time.offset())
            .map_err(|e| Failure::input(format!("--time {:?}: {e}", args.time)))?;
    let fmt = |t: Option<DateTime<FixedOffset>>| {
        t.map(|t| {
            t.with_nanosecond(0)
                .unwrap_or(t)
                .to_rfc3339_opts(SecondsFormat::Secs, true)
        })
    };
    let (sunrise, sunset) = (fmt(events.sunrise), fmt(events.sunset));
    if args.json {
        let v = serde_json::json!({
            "azimuth_deg": pos.azimuth_deg,
            "elevation_deg": pos.elevation_deg,
            "apparent_elevation_deg": pos.apparent_elevation_deg,
            "sunrise": sunrise,
            "sunset": sunset,
        });
        outln!(
            "{}",
            serde_json::to_string_pretty(&v).expect("JSON of plain values")
        );
    } else {
        let none = if events.always_up {
            "none (the sun stays up all day)"
        } else if events.always_down {
            "none (the sun stays down all day)"
        } else {
            "none"
        };
        outln!(
            "azimuth_deg            {:>10.4}  clockwise from north",
            pos.azimuth_deg
        );
        outln!(
            "elevation_deg          {:>10.4}  geometric",
            pos.elevation_deg
        );
        outln!(
            "apparent_elevation_deg {:>10.4}  with standard refraction",
            pos.apparent_elevation_deg
        );
        outln!(
            "sunrise                {}",
            sunrise.as_deref().unwrap_or(none)
        );
        outln!(
            "sunset                 {}",
            sunset.as_deref().unwrap_or(none)
        );
    }
    Ok(())
}
