//! The mission map of a place on Earth carries latitude and longitude
//! ticks (at round values, placed where the meridians and parallels cross
//! the map's edges); the map of the synthetic range, which is no place on
//! Earth, carries none. A DEM flown in the mission's region shows the
//! region's rectangle (the terrain drawn reaches beyond it for the terrain
//! that can shade it); the synthetic range, flown whole, shows none.

mod common;

use common::{plan, read, scratch, small_scenario, stderr, workspace};

#[test]
fn a_real_terrain_map_has_latitude_and_longitude_ticks_and_the_synthetic_one_none() {
    let dir = scratch("maps", "ticks");
    let jacksboro = workspace().join("examples/jacksboro/scenario.toml");
    let out = dir.join("jacksboro");
    let o = plan(&jacksboro, &out, &["--methods", "fastest", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = read(&out.join("mission_map.svg"));
    // Jacksboro, Tennessee: about 36.5-36.7° N, 84.1-84.4° W.
    for tick in ["36.6° N", "84.2° W"] {
        assert!(svg.contains(tick), "no {tick:?} tick on the map");
    }
    assert!(
        svg.contains("flight region"),
        "no flight region on the DEM's map"
    );
    let synthetic = dir.join("synthetic");
    let o = plan(
        &small_scenario(&dir),
        &synthetic,
        &["--methods", "fastest", "--quiet"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = read(&synthetic.join("mission_map.svg"));
    assert!(
        !svg.contains("° N") && !svg.contains("° S"),
        "ticks on the synthetic range"
    );
    assert!(
        !svg.contains("flight region"),
        "a flight region on the synthetic range, which is flown whole"
    );
}
