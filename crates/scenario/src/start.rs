//! The launch time from the command line: `--start` (an instant, a local
//! clock time, or `now`) and `--tz` (an IANA zone or a fixed offset), and
//! how they replace the scenario's `time.start_local` and
//! `place.utc_offset_h`.
//!
//! The scenario keeps its start as a local clock time and a fixed offset, so
//! a zone is resolved to the offset it has at the start: a start in a zone
//! with daylight saving gets the summer or the winter offset as the date
//! requires. A local time that the zone skips (the hour lost in spring) is
//! refused; one it repeats (the hour gained in autumn) is taken at its first
//! occurrence, the earlier instant.

use chrono::{DateTime, FixedOffset, NaiveDate, NaiveDateTime, NaiveTime, Offset, TimeZone, Utc};

use crate::scenario::utc_offset;
use crate::Scenario;

/// A time zone given by `--tz`: an IANA name (`Australia/Sydney`, `UTC`) or
/// a fixed offset (`+10:00`, `-03:30`, `+05:45`, `Z`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Zone {
    /// A zone of the IANA database, with its daylight-saving rules.
    Iana(chrono_tz::Tz),
    /// A fixed offset from UTC.
    Fixed(FixedOffset),
}

impl Zone {
    /// Parses `--tz`: a fixed offset `±HH:MM`, `±HHMM`, `±HH` or `Z`, else an
    /// IANA zone name (exact spelling, as in `/usr/share/zoneinfo`).
    pub fn parse(text: &str) -> Result<Zone, String> {
        let t = text.trim();
        if t == "Z" || t == "z" {
            return Ok(Zone::Fixed(FixedOffset::east_opt(0).expect("zero offset")));
        }
        if let Some(rest) = t.strip_prefix('+').or_else(|| t.strip_prefix('-')) {
            let sign = if t.starts_with('-') { -1 } else { 1 };
            let digits: String = rest.chars().filter(|c| *c != ':').collect();
            let valid_shape = matches!(digits.len(), 2 | 4)
                && digits.chars().all(|c| c.is_ascii_digit())
                && (rest.len() == digits.len() || rest.as_bytes().get(2) == Some(&b':'));
            if valid_shape {
                let hours: i32 = digits[..2].parse().expect("two digits");
                let minutes: i32 = if digits.len() == 4 {
                    digits[2..].parse().expect("two digits")
                } else {
                    0
                };
                let hours_f = sign as f64 * (hours as f64 + minutes as f64 / 60.0);
                if minutes < 60 {
                    if let Some(o) = utc_offset(hours_f) {
                        return Ok(Zone::Fixed(o));
                    }
                }
            }
            return Err(format!(
                "--tz = {text:?}: allowed: an offset from -12:00 to +14:00 in quarter hours (+10:00, -03:30), or an IANA zone name (Australia/Sydney)"
            ));
        }
        t.parse::<chrono_tz::Tz>().map(Zone::Iana).map_err(|_| {
            format!(
                "--tz = {text:?}: allowed: an IANA zone name with its exact spelling (Australia/Sydney, Europe/Zurich, UTC) or an offset (+10:00, -03:30)"
            )
        })
    }

    /// The offset this zone has at the instant `utc`.
    pub fn offset_at(&self, utc: DateTime<Utc>) -> FixedOffset {
        match self {
            Zone::Iana(tz) => tz.offset_from_utc_datetime(&utc.naive_utc()).fix(),
            Zone::Fixed(o) => *o,
        }
    }

    /// The instant of the local clock time `local` in this zone: refused in a
    /// daylight-saving gap, the earlier of the two in a repeated hour.
    pub fn instant_of_local(&self, local: NaiveDateTime) -> Result<DateTime<FixedOffset>, String> {
        self.earliest_instant_of_local(local).ok_or_else(|| {
            format!(
                "--start = {}: that local time does not exist in {} (the clocks skip it when daylight saving begins); allowed: a time outside the skipped hour",
                local.format("%Y-%m-%dT%H:%M"),
                self.name()
            )
        })
    }

    /// The earlier instant of the local clock time `local`, if the zone has it.
    fn earliest_instant_of_local(&self, local: NaiveDateTime) -> Option<DateTime<FixedOffset>> {
        match self {
            Zone::Iana(tz) => tz
                .from_local_datetime(&local)
                .earliest()
                .map(|t| t.fixed_offset()),
            Zone::Fixed(o) => o.from_local_datetime(&local).earliest(),
        }
    }

    /// The zone as the user wrote it: the IANA name or `±HH:MM`.
    pub fn name(&self) -> String {
        match self {
            Zone::Iana(tz) => tz.name().to_string(),
            Zone::Fixed(o) => o.to_string(),
        }
    }
}

/// `--start`: when the mission starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// An instant: RFC 3339 with its offset (`2021-01-01T13:00:00+10:00`, `…Z`).
    Instant(DateTime<FixedOffset>),
    /// A local clock time (`2021-01-01T13:00`, seconds optional) in `--tz`,
    /// or in the scenario's `place.utc_offset_h` without `--tz`.
    Local(NaiveDateTime),
    /// The moment the command runs (to the second).
    Now,
}

impl Start {
    /// Parses `--start`: `now`, an RFC 3339 instant, or a local
    /// `YYYY-MM-DDTHH:MM[:SS]` (a space may stand for the `T`).
    pub fn parse(text: &str) -> Result<Start, String> {
        let t = text.trim();
        if t.eq_ignore_ascii_case("now") {
            return Ok(Start::Now);
        }
        if let Ok(instant) = DateTime::parse_from_rfc3339(t) {
            return Ok(Start::Instant(instant));
        }
        for format in [
            "%Y-%m-%dT%H:%M:%S",
            "%Y-%m-%dT%H:%M",
            "%Y-%m-%d %H:%M:%S",
            "%Y-%m-%d %H:%M",
        ] {
            if let Ok(local) = NaiveDateTime::parse_from_str(t, format) {
                return Ok(Start::Local(local));
            }
        }
        Err(format!(
            "--start = {text:?}: allowed: now, an RFC 3339 instant (2021-01-01T13:00:00+10:00) or a local date and time YYYY-MM-DDTHH:MM (in --tz, else in place.utc_offset_h)"
        ))
    }
}

/// Replaces the scenario's start (`time.start_local`, `place.utc_offset_h`)
/// by `--start` and `--tz`; `now` is the instant `Start::Now` stands for.
///
/// * `--start` alone: a local time keeps the scenario's offset; an instant
///   (or `now`) is shown at the scenario's offset.
/// * `--tz` alone: the scenario's local clock time, in that zone.
/// * both: the local time in that zone, or the instant shown in that zone.
///
/// The start is kept to the second (an instant's fraction is dropped).
pub fn apply_start(
    s: &mut Scenario,
    start: Option<Start>,
    zone: Option<Zone>,
    now: DateTime<Utc>,
) -> Result<(), String> {
    if start.is_none() && zone.is_none() {
        return Ok(());
    }
    let scenario_offset = utc_offset(s.place.utc_offset_h);
    let instant: DateTime<Utc> = match (start, zone) {
        (Some(Start::Now), _) => now,
        (Some(Start::Instant(t)), _) => t.with_timezone(&Utc),
        (Some(Start::Local(local)), Some(z)) => z.instant_of_local(local)?.with_timezone(&Utc),
        (Some(Start::Local(local)), None) => {
            let offset = scenario_offset.ok_or_else(|| bad_scenario_offset(s))?;
            Zone::Fixed(offset)
                .instant_of_local(local)?
                .with_timezone(&Utc)
        }
        (None, Some(z)) => {
            let local =
                NaiveDateTime::parse_from_str(&s.time.start_local, "%Y-%m-%dT%H:%M:%S").map_err(
                    |_| {
                        format!(
                            "time.start_local = {:?}: allowed: a local date and time YYYY-MM-DDTHH:MM:SS",
                            s.time.start_local
                        )
                    },
                )?;
            z.instant_of_local(local)?.with_timezone(&Utc)
        }
        (None, None) => unreachable!("returned above"),
    };
    let offset = match zone {
        Some(z) => z.offset_at(instant),
        None => scenario_offset.ok_or_else(|| bad_scenario_offset(s))?,
    };
    let hours = f64::from(offset.local_minus_utc()) / 3600.0;
    if utc_offset(hours).is_none() {
        return Err(format!(
            "--tz = {}: its offset at {} is {offset}, not a whole number of quarter hours from -12:00 to +14:00, which the scenario's place.utc_offset_h requires",
            zone.map(|z| z.name()).unwrap_or_default(),
            instant.format("%Y-%m-%dT%H:%MZ")
        ));
    }
    let local = instant.with_timezone(&offset).naive_local();
    s.place.utc_offset_h = hours;
    s.time.start_local = local.format("%Y-%m-%dT%H:%M:%S").to_string();
    Ok(())
}

/// For a grid of start times on one day (`sweep start-time`,
/// `launch-window`): moves the scenario to `date` (`--date`, keeping its
/// clock time) and into `zone` (`--tz`), whose offset must be the same at
/// every start of the grid (`starts_min`, minutes after local midnight):
/// a grid that crosses a daylight-saving change is refused, since the
/// scenario holds one offset.
pub fn apply_date_and_zone(
    s: &mut Scenario,
    date: Option<NaiveDate>,
    zone: Option<Zone>,
    starts_min: &[u32],
) -> Result<(), String> {
    if let Some(d) = date {
        let clock = s
            .time
            .start_local
            .get(10..)
            .unwrap_or("T13:00:00")
            .to_string();
        s.time.start_local = format!("{}{clock}", d.format("%Y-%m-%d"));
    }
    let Some(z) = zone else {
        return Ok(());
    };
    let day = NaiveDateTime::parse_from_str(&s.time.start_local, "%Y-%m-%dT%H:%M:%S")
        .map_err(|_| {
            format!(
                "time.start_local = {:?}: allowed: a local date and time YYYY-MM-DDTHH:MM:SS",
                s.time.start_local
            )
        })?
        .date();
    let mut offsets = Vec::new();
    for &m in starts_min {
        let clock = NaiveTime::from_num_seconds_from_midnight_opt(m * 60, 0)
            .ok_or_else(|| format!("start {m} min: allowed: a time of day from 00:00 to 23:59"))?;
        let instant = z
            .earliest_instant_of_local(day.and_time(clock))
            .ok_or_else(|| {
                format!(
                    "--from/--to: the start {} does not exist in {} on {day} (the clocks skip it when daylight saving begins); allowed: a grid on one side of the change",
                    hhmm(m),
                    z.name()
                )
            })?;
        offsets.push((m, *instant.offset()));
    }
    if let (Some(first), Some(change)) = (
        offsets.first(),
        offsets
            .iter()
            .find(|(_, o)| Some(o) != offsets.first().map(|f| &f.1)),
    ) {
        return Err(format!(
            "--tz = {}: its offset changes from {} to {} between the starts {} and {} on {} (daylight saving); allowed: a grid on one side of the change",
            z.name(),
            first.1,
            change.1,
            hhmm(first.0),
            hhmm(change.0),
            day
        ));
    }
    match offsets.first() {
        Some((_, o)) => {
            s.place.utc_offset_h = f64::from(o.local_minus_utc()) / 3600.0;
            if utc_offset(s.place.utc_offset_h).is_none() {
                return Err(format!(
                    "--tz = {}: its offset on {day} is {o}, not a whole number of quarter hours from -12:00 to +14:00, which the scenario's place.utc_offset_h requires",
                    z.name()
                ));
            }
            Ok(())
        }
        None => apply_start(s, None, Some(z), Utc::now()),
    }
}

fn hhmm(minutes: u32) -> String {
    format!("{:02}:{:02}", minutes / 60, minutes % 60)
}

/// Parses `--date`: `YYYY-MM-DD`.
pub fn parse_date(text: &str) -> Result<NaiveDate, String> {
    NaiveDate::parse_from_str(text.trim(), "%Y-%m-%d")
        .map_err(|_| format!("--date = {text:?}: allowed: a date YYYY-MM-DD"))
}

fn bad_scenario_offset(s: &Scenario) -> String {
    format!(
        "place.utc_offset_h = {}: allowed: an offset in hours from -12 to 14, in quarter hours",
        s.place.utc_offset_h
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario() -> Scenario {
        // The built-in scenario: 2021-01-01T13:00:00 at UTC+11.
        let s = Scenario::paper();
        assert_eq!(s.time.start_local, "2021-01-01T13:00:00");
        assert_eq!(s.place.utc_offset_h, 11.0);
        s
    }

    fn now() -> DateTime<Utc> {
        Utc.with_ymd_and_hms(2026, 12, 16, 20, 3, 4).unwrap()
    }

    fn applied(start: Option<&str>, tz: Option<&str>) -> Result<(String, f64), String> {
        let mut s = scenario();
        let start = start.map(Start::parse).transpose()?;
        let zone = tz.map(Zone::parse).transpose()?;
        apply_start(&mut s, start, zone, now())?;
        Ok((s.time.start_local, s.place.utc_offset_h))
    }

    #[test]
    fn nothing_given_leaves_the_scenario_alone() {
        assert_eq!(
            applied(None, None).unwrap(),
            ("2021-01-01T13:00:00".into(), 11.0)
        );
    }

    #[test]
    fn a_local_start_keeps_the_scenario_offset_without_tz() {
        assert_eq!(
            applied(Some("2021-01-02T09:30"), None).unwrap(),
            ("2021-01-02T09:30:00".into(), 11.0)
        );
    }

    #[test]
    fn an_instant_is_shown_at_the_scenario_offset_or_in_the_zone() {
        // 02:00Z is 13:00 at the scenario's +11, and 12:00 at +10:00.
        assert_eq!(
            applied(Some("2021-01-01T02:00:00Z"), None).unwrap(),
            ("2021-01-01T13:00:00".into(), 11.0)
        );
        assert_eq!(
            applied(Some("2021-01-01T12:00:00+10:00"), None).unwrap(),
            ("2021-01-01T13:00:00".into(), 11.0)
        );
        assert_eq!(
            applied(Some("2021-01-01T02:00:00Z"), Some("+10:00")).unwrap(),
            ("2021-01-01T12:00:00".into(), 10.0)
        );
    }

    #[test]
    fn an_iana_zone_gives_the_summer_or_winter_offset_of_the_date() {
        // Sydney: AEDT +11 in January, AEST +10 in July.
        assert_eq!(
            applied(Some("2021-01-01T13:00"), Some("Australia/Sydney")).unwrap(),
            ("2021-01-01T13:00:00".into(), 11.0)
        );
        assert_eq!(
            applied(Some("2021-07-01T13:00"), Some("Australia/Sydney")).unwrap(),
            ("2021-07-01T13:00:00".into(), 10.0)
        );
        // Kathmandu's +05:45 is a whole number of quarter hours.
        assert_eq!(
            applied(Some("2021-07-01T13:00"), Some("Asia/Kathmandu")).unwrap(),
            ("2021-07-01T13:00:00".into(), 5.75)
        );
    }

    #[test]
    fn tz_alone_reads_the_scenario_clock_time_in_that_zone() {
        assert_eq!(
            applied(None, Some("-03:30")).unwrap(),
            ("2021-01-01T13:00:00".into(), -3.5)
        );
    }

    #[test]
    fn now_is_the_given_instant_to_the_second_in_the_zone() {
        // 2026-12-16 20:03:04Z is 07:03:04 on the 17th in Sydney (AEDT, +11).
        assert_eq!(
            applied(Some("now"), Some("Australia/Sydney")).unwrap(),
            ("2026-12-17T07:03:04".into(), 11.0)
        );
    }

    #[test]
    fn a_skipped_local_time_is_refused_and_a_repeated_one_is_the_earlier() {
        // Sydney's clocks went 02:00 → 03:00 on 2021-10-03 and 03:00 → 02:00 on 2021-04-04.
        let e = applied(Some("2021-10-03T02:30"), Some("Australia/Sydney")).unwrap_err();
        assert!(e.contains("does not exist in Australia/Sydney"), "{e}");
        assert_eq!(
            applied(Some("2021-04-04T02:30"), Some("Australia/Sydney")).unwrap(),
            ("2021-04-04T02:30:00".into(), 11.0)
        );
    }

    #[test]
    fn bad_values_are_refused_in_one_line_naming_the_flag() {
        for (start, tz, flag) in [
            (Some("13:00"), None, "--start = \"13:00\""),
            (Some("2021-13-01T13:00"), None, "--start"),
            (
                None,
                Some("Australia/Sidney"),
                "--tz = \"Australia/Sidney\"",
            ),
            (None, Some("+15:00"), "--tz = \"+15:00\""),
            (None, Some("+10:10"), "--tz"),
            (None, Some("+1"), "--tz"),
        ] {
            let e = applied(start, tz).unwrap_err();
            assert!(e.starts_with(flag) && e.contains("allowed:"), "{e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn fixed_offsets_parse_in_their_usual_spellings() {
        for (text, seconds) in [
            ("+10:00", 36_000),
            ("+1000", 36_000),
            ("+10", 36_000),
            ("-03:30", -12_600),
            ("Z", 0),
        ] {
            assert_eq!(
                Zone::parse(text).unwrap(),
                Zone::Fixed(FixedOffset::east_opt(seconds).unwrap()),
                "{text}"
            );
        }
        assert!(matches!(Zone::parse("UTC"), Ok(Zone::Iana(_))));
    }

    #[test]
    fn a_grid_moves_to_the_date_and_takes_the_zone_offset_of_that_day() {
        let mut s = scenario();
        let date = parse_date("2021-07-01").unwrap();
        let zone = Zone::parse("Australia/Sydney").unwrap();
        apply_date_and_zone(&mut s, Some(date), Some(zone), &[360, 720, 1080]).unwrap();
        assert_eq!(s.time.start_local, "2021-07-01T13:00:00");
        assert_eq!(s.place.utc_offset_h, 10.0);
    }

    #[test]
    fn a_grid_across_a_daylight_saving_change_is_refused() {
        // 2021-10-03: Sydney moves from +10 to +11 at 02:00 local.
        let mut s = scenario();
        let date = parse_date("2021-10-03").unwrap();
        let zone = Zone::parse("Australia/Sydney").unwrap();
        let e = apply_date_and_zone(&mut s, Some(date), Some(zone), &[60, 240]).unwrap_err();
        assert!(
            e.contains("changes from +10:00 to +11:00 between the starts 01:00 and 04:00"),
            "{e}"
        );
        let e = apply_date_and_zone(&mut s, Some(date), Some(zone), &[120]).unwrap_err();
        assert!(
            e.starts_with("--from/--to: the start 02:00 does not exist"),
            "{e}"
        );
        assert!(parse_date("2021-02-30")
            .unwrap_err()
            .starts_with("--date = \"2021-02-30\""));
    }
}
