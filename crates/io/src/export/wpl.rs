//! `QGC WPL 110` waypoint files (`.waypoints`), the text format of
//! QGroundControl, Mission Planner and MAVProxy: the line `QGC WPL 110`, then
//! one line per item of 12 tab-separated fields
//! `INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE`.
//! Row 0 is the home position (the depot, CURRENT = 1, a MAV_CMD_NAV_WAYPOINT
//! (16) in frame 0), then one row per mission item of
//! [`super::mission::mission_items`] (takeoff, speed, waypoints, end), the
//! row number being the item's number. Params that are NaN ("unchanged")
//! are written as 0.
//!
//! The format has nothing but numbers: no field for a name and no comment
//! line (QGroundControl's loader refuses a line that is not 12 fields), so
//! the site visits are known here only by their row numbers, and a tour
//! over the synthetic range cannot say so in this file; `solar-uav export`
//! says both on standard error, and the other formats carry them.

use super::mission::mission_items;
use super::TourExport;

/// A param as text: Rust's shortest round-trip form (`15`, `-1`, `262.5`); NaN as 0.
fn param(p: Option<f64>) -> String {
    match p {
        Some(x) if x.is_finite() => format!("{}", x + 0.0),
        _ => "0".to_string(),
    }
}

/// Writes the file.
pub fn write_qgc_wpl(w: &mut dyn std::io::Write, tour: &TourExport) -> std::io::Result<()> {
    writeln!(w, "QGC WPL 110")?;
    let h = &tour.home;
    writeln!(
        w,
        "0\t1\t0\t16\t0\t0\t0\t0\t{:.8}\t{:.8}\t{:.3}\t1",
        h.lat_deg, h.lon_deg, h.alt_amsl_m
    )?;
    for (k, it) in mission_items(tour).iter().enumerate() {
        let [lat, lon, alt] = it.position.unwrap_or([0.0; 3]);
        writeln!(
            w,
            "{}\t0\t{}\t{}\t{}\t{}\t{}\t{}\t{lat:.8}\t{lon:.8}\t{alt:.3}\t1",
            k + 1,
            it.frame,
            it.command,
            param(it.params[0]),
            param(it.params[1]),
            param(it.params[2]),
            param(it.params[3]),
        )?;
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
        assert_eq!(lines.len(), 2 + t.mission_item_count());
        for (i, l) in lines[1..].iter().enumerate() {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), 12, "{l}");
            assert_eq!(f[0], i.to_string());
        }
        assert!(lines[1].starts_with("0\t1\t0\t16\t"));
        assert!(
            lines[1].ends_with("\t36.60000000\t-84.25000000\t1200.000\t1"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].starts_with("1\t0\t0\t22\t10\t0\t0\t0\t36.60000000\t-84.25000000\t1200.000\t"),
            "{}",
            lines[2]
        );
        assert_eq!(
            lines[3],
            "2\t0\t2\t178\t0\t15\t-1\t0\t0.00000000\t0.00000000\t0.000\t1"
        );
        assert!(lines[4].starts_with("3\t0\t0\t16\t0\t0\t0\t0\t36.60000000\t"));
        assert!(
            lines.last().unwrap().starts_with(&format!(
                "{}\t0\t0\t17\t0\t0\t263\t0\t36.60000000\t-84.25000000\t",
                t.mission_item_count()
            )),
            "{}",
            lines.last().unwrap()
        );
    }
}
