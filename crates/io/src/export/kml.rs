//! KML 2.2: a Document with the tour as a LineString (`altitudeMode`
//! absolute: altitudes above mean sea level) through the waypoints, and a
//! Point placemark per site (at the site) and for the depot. Coordinates are
//! `lon,lat,alt`.

use super::{round_to, TourExport};

/// Escapes text for XML element content.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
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
        "    <description>{} waypoints thinned from {} one-second samples; the flown path stays within {} m of the legs. Altitudes in metres above mean sea level.</description>",
        tour.waypoints.len(),
        tour.samples,
        super::THINNING_TOLERANCE_M
    )?;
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
        writeln!(w, "    <Placemark>")?;
        writeln!(w, "      <name>{}</name>", xml_escape(&m.name))?;
        writeln!(w, "      <description>{}</description>", m.kind)?;
        writeln!(w, "      <Point>")?;
        writeln!(w, "        <altitudeMode>absolute</altitudeMode>")?;
        writeln!(
            w,
            "        <coordinates>{}</coordinates>",
            coord(m.lat_deg, m.lon_deg, m.alt_amsl_m)
        )?;
        writeln!(w, "      </Point>")?;
        writeln!(w, "    </Placemark>")?;
    }
    writeln!(w, "  </Document>")?;
    writeln!(w, "</kml>")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_names_and_lists_lon_lat_alt() {
        let t = crate::export::tests::sample_tour();
        let mut out = Vec::new();
        write_kml(&mut out, &t).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(
            text.contains("<name>north &lt;ridge&gt; &amp; co</name>"),
            "{text}"
        );
        assert!(text.contains("<coordinates>-84.25,36.6,1200 "), "{text}");
        assert_eq!(text.matches("<Placemark>").count(), 3);
        assert_eq!(
            text.matches("<altitudeMode>absolute</altitudeMode>")
                .count(),
            3
        );
    }
}
