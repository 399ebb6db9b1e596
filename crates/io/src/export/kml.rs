//! KML 2.2: a Document with the tour as a LineString (`altitudeMode`
//! absolute: altitudes above mean sea level) through the waypoints, a Point
//! placemark per site (at the site) and for the depot, one per visit (at
//! the waypoint where the tour enters the goal's neighbourhood, named
//! `visit K: NAME`, with its mission item number) and one for the end
//! loiter. Coordinates are `lon,lat,alt`.
//!
//! The Document's `description` says what the file is (first the
//! synthetic-terrain notice, for a tour over the synthetic range); its
//! `TimeSpan` is the tour's start and end; its `ExtendedData` holds
//! `method`, `method_label`, `start_time`, `airspeed_m_s`, `bank_max_deg`,
//! `thinning_tolerance_m`, `end`, `synthetic_terrain` (`true`/`false`),
//! for the synthetic range, `notice`, and for a tour planned in a wind or
//! under a cloud forecast the weather's pairs
//! ([`crate::weather::Weather::pairs`]: `wind_model`, its parameters
//! `wind_…`, `clouds_source`, `clouds_…` and `weather`, the sentence the
//! description ends with). Every text is escaped for XML ([`xml_escape`]).

use super::mission::waypoint_item_number;
use super::{round_to, TourEnd, TourExport};

/// Escapes text for XML element content: `&`, `<`, `>`, `"` and `'` as
/// entities, a carriage return as `&#13;` (so that a parser does not turn it
/// into a line feed); the characters XML 1.0 cannot hold at all (controls
/// other than tab, line feed and carriage return; U+FFFE, U+FFFF) as a space.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n') => out.push(' '),
            '\u{FFFE}' | '\u{FFFF}' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

fn coord(lat: f64, lon: f64, alt: f64) -> String {
    format!(
        "{},{},{}",
        round_to(lon, 8),
        round_to(lat, 8),
        round_to(alt, 3)
    )
}

fn point_placemark(
    w: &mut dyn std::io::Write,
    name: &str,
    description: &str,
    when: Option<String>,
    (lat, lon, alt): (f64, f64, f64),
) -> std::io::Result<()> {
    writeln!(w, "    <Placemark>")?;
    writeln!(w, "      <name>{}</name>", xml_escape(name))?;
    writeln!(
        w,
        "      <description>{}</description>",
        xml_escape(description)
    )?;
    if let Some(t) = when {
        writeln!(
            w,
            "      <TimeStamp><when>{}</when></TimeStamp>",
            xml_escape(&t)
        )?;
    }
    writeln!(w, "      <Point>")?;
    writeln!(w, "        <altitudeMode>absolute</altitudeMode>")?;
    writeln!(
        w,
        "        <coordinates>{}</coordinates>",
        coord(lat, lon, alt)
    )?;
    writeln!(w, "      </Point>")?;
    writeln!(w, "    </Placemark>")
}

/// The Document's description.
fn description(tour: &TourExport) -> String {
    let m = &tour.meta;
    let mut d = String::new();
    if let Some(n) = &m.synthetic_notice {
        d.push_str(n);
        d.push(' ');
    }
    d.push_str(&format!(
        "{} waypoints thinned from {} one-second samples; the flown path stays within {} m of the legs. Altitudes in metres above mean sea level.",
        tour.waypoints.len(),
        tour.samples,
        tour.tolerance_m
    ));
    d.push_str(&format!(
        " Method: {}.",
        m.method_label.as_deref().unwrap_or(&tour.algorithm)
    ));
    if let Some(t) = m.start_time() {
        d.push_str(&format!(" Start: {t}."));
    }
    d.push_str(&format!(" Airspeed {} m/s", tour.cruise_speed_m_s));
    if let Some(b) = m.bank_max_deg {
        d.push_str(&format!(", bank limit {b}°"));
    }
    d.push_str(match tour.end {
        TourEnd::Loiter => ". Ends loitering over the depot.",
        TourEnd::Rtl => ". Ends with a return to launch.",
    });
    if let Some(w) = &m.weather {
        d.push(' ');
        d.push_str(&w.sentence());
    }
    d
}

/// The Document's `ExtendedData` entries (name, value).
fn extended_data(tour: &TourExport) -> Vec<(String, String)> {
    let m = &tour.meta;
    let mut data = vec![("method", tour.algorithm.clone())];
    if let Some(l) = &m.method_label {
        data.push(("method_label", l.clone()));
    }
    if let Some(t) = m.start_time() {
        data.push(("start_time", t));
    }
    data.push(("airspeed_m_s", format!("{}", tour.cruise_speed_m_s)));
    if let Some(b) = m.bank_max_deg {
        data.push(("bank_max_deg", format!("{b}")));
    }
    data.push(("thinning_tolerance_m", format!("{}", tour.tolerance_m)));
    data.push(("end", tour.end.name().to_string()));
    data.push((
        "synthetic_terrain",
        m.synthetic_notice.is_some().to_string(),
    ));
    if let Some(n) = &m.synthetic_notice {
        data.push(("notice", n.clone()));
    }
    let mut data: Vec<(String, String)> =
        data.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    if let Some(w) = &m.weather {
        data.extend(w.pairs());
    }
    data
}

/// Writes the KML document.
pub fn write_kml(w: &mut dyn std::io::Write, tour: &TourExport) -> std::io::Result<()> {
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    writeln!(w, r#"<kml xmlns="http://www.opengis.net/kml/2.2">"#)?;
    writeln!(w, "  <Document>")?;
    writeln!(
        w,
        "    <name>solar-uav tour ({})</name>",
        xml_escape(&tour.algorithm)
    )?;
    writeln!(
        w,
        "    <description>{}</description>",
        xml_escape(&description(tour))
    )?;
    let last_t = tour.waypoints.last().map(|p| p.t_s).unwrap_or(0.0);
    if let (Some(begin), Some(end)) = (tour.meta.start_time(), tour.meta.time_after_start(last_t)) {
        writeln!(
            w,
            "    <TimeSpan><begin>{}</begin><end>{}</end></TimeSpan>",
            xml_escape(&begin),
            xml_escape(&end)
        )?;
    }
    writeln!(w, "    <ExtendedData>")?;
    for (name, value) in extended_data(tour) {
        writeln!(
            w,
            "      <Data name=\"{name}\"><value>{}</value></Data>",
            xml_escape(&value)
        )?;
    }
    writeln!(w, "    </ExtendedData>")?;
    writeln!(w, "    <Placemark>")?;
    writeln!(w, "      <name>tour</name>")?;
    writeln!(w, "      <LineString>")?;
    writeln!(w, "        <altitudeMode>absolute</altitudeMode>")?;
    let coords: Vec<String> = tour
        .waypoints
        .iter()
        .map(|p| coord(p.lat_deg, p.lon_deg, p.alt_amsl_m))
        .collect();
    writeln!(w, "        <coordinates>{}</coordinates>", coords.join(" "))?;
    writeln!(w, "      </LineString>")?;
    writeln!(w, "    </Placemark>")?;
    for m in std::iter::once(&tour.home).chain(&tour.sites) {
        point_placemark(
            w,
            &m.name,
            m.kind,
            None,
            (m.lat_deg, m.lon_deg, m.alt_amsl_m),
        )?;
    }
    let visits = tour
        .waypoints
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.visit.as_ref().map(|n| (k, p, n)));
    for (i, (k, p, name)) in visits.enumerate() {
        point_placemark(
            w,
            &format!("visit {}: {name}", i + 1),
            &format!(
                "visit: entry into the neighbourhood, mission item {} at t = {} s",
                waypoint_item_number(k),
                p.t_s
            ),
            tour.meta.time_after_start(p.t_s),
            (p.lat_deg, p.lon_deg, p.alt_amsl_m),
        )?;
    }
    if tour.end == TourEnd::Loiter {
        let h = &tour.home;
        point_placemark(
            w,
            "end: loiter over the depot",
            &format!(
                "end: mission item {}, loiter radius {} m",
                tour.mission_item_count(),
                tour.loiter_radius_m()
            ),
            None,
            (h.lat_deg, h.lon_deg, tour.final_alt_amsl_m()),
        )?;
    }
    writeln!(w, "  </Document>")?;
    writeln!(w, "</kml>")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kml_text(t: &TourExport) -> String {
        let mut out = Vec::new();
        write_kml(&mut out, t).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn escapes_names_and_lists_lon_lat_alt() {
        let t = crate::export::tests::sample_tour();
        let text = kml_text(&t);
        assert!(
            text.contains("<name>north &lt;ridge&gt; &amp; co</name>"),
            "{text}"
        );
        assert!(
            text.contains("<name>visit 1: north &lt;ridge&gt; &amp; co</name>"),
            "{text}"
        );
        assert!(text.contains("<coordinates>-84.25,36.6,1200 "), "{text}");
        // The tour, the depot, the site, two visits (the site, the depot), the end.
        assert_eq!(text.matches("<Placemark>").count(), 6);
        assert_eq!(
            text.matches("<altitudeMode>absolute</altitudeMode>")
                .count(),
            6
        );
    }

    #[test]
    fn metadata_and_the_notice() {
        let t = crate::export::tests::sample_tour();
        let text = kml_text(&t);
        for needle in [
            "<TimeSpan><begin>2021-01-01T13:00:00+11:00</begin><end>2021-01-01T13:04:59+11:00</end></TimeSpan>",
            "<Data name=\"method\"><value>shortened</value></Data>",
            "<Data name=\"airspeed_m_s\"><value>15</value></Data>",
            "<Data name=\"bank_max_deg\"><value>5</value></Data>",
            "<Data name=\"synthetic_terrain\"><value>true</value></Data>",
            "<Data name=\"notice\"><value>NOT A REAL PLACE",
            "<description>NOT A REAL PLACE",
        ] {
            assert!(text.contains(needle), "{needle} not in {text}");
        }
        let mut real = t.clone();
        real.meta.synthetic_notice = None;
        let text = kml_text(&real);
        assert!(!text.contains("NOT A REAL PLACE"));
        assert!(text.contains("<Data name=\"synthetic_terrain\"><value>false</value></Data>"));
    }

    #[test]
    fn every_character_xml_cannot_hold_is_replaced_and_cr_survives() {
        let e = xml_escape("a\u{0}b\u{1b}c\u{FFFF}d\re\tf\ng]]>");
        assert_eq!(e, "a b c d&#13;e\tf\ng]]&gt;");
    }
}
