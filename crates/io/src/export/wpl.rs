//! `QGC WPL 110` waypoint files (`.waypoints`), the text format of
//! QGroundControl, Mission Planner and MAVProxy: the line `QGC WPL 110`, then
//! one line per item of 12 tab-separated fields
//! `INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE`.
//! Row 0 is the home position (the depot, CURRENT = 1), then one
//! MAV_CMD_NAV_WAYPOINT (16) per waypoint, all in frame 0
//! (MAV_FRAME_GLOBAL, altitude above mean sea level).

use super::TourExport;

/// Writes the file.
pub fn write_qgc_wpl(w: &mut dyn std::io::Write, tour: &TourExport) -> std::io::Result<()> {
    writeln!(w, "QGC WPL 110")?;
    let h = &tour.home;
    let row = |w: &mut dyn std::io::Write, i: usize, current: u8, lat: f64, lon: f64, alt: f64| {
        writeln!(
            w,
            "{i}\t{current}\t0\t16\t0\t0\t0\t0\t{lat:.8}\t{lon:.8}\t{alt:.3}\t1"
        )
    };
    row(w, 0, 1, h.lat_deg, h.lon_deg, h.alt_amsl_m)?;
    for (k, p) in tour.waypoints.iter().enumerate() {
        row(w, k + 1, 0, p.lat_deg, p.lon_deg, p.alt_amsl_m)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twelve_tab_separated_fields_and_home_first() {
        let t = crate::export::tests::sample_tour();
        let mut out = Vec::new();
        write_qgc_wpl(&mut out, &t).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "QGC WPL 110");
        assert_eq!(lines.len(), 2 + t.waypoints.len());
        for (i, l) in lines[1..].iter().enumerate() {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), 12, "{l}");
            assert_eq!(f[0], i.to_string());
            assert_eq!(f[3], "16");
        }
        assert!(lines[1].starts_with("0\t1\t0\t16\t"));
        assert!(
            lines[1].ends_with("\t36.60000000\t-84.25000000\t1200.000\t1"),
            "{}",
            lines[1]
        );
    }
}
