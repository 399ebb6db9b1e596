//! One entry point per input reader, fed arbitrary bytes by the cargo-fuzz
//! targets (`fuzz/`) and, in plain `cargo test`, by the regression test over
//! the committed corpus and crash inputs (`tests/fuzz_regressions.rs`). Each
//! must return for every input — an error is fine, a panic, a hang or an
//! allocation the input does not justify is a bug — and each checks the
//! reader's invariants on what it accepts (round trips), panicking if one
//! breaks, so that the fuzzer reports it.

use solar_uav_world::dem::geotiff::read_geotiff_from;
use solar_uav_world::dem::srtm_hgt::{read_srtm_hgt_bytes, SRTM_SIDES, SRTM_VOID};
use solar_uav_world::dem::{GeoRaster, VoidPolicy};
use solar_uav_world::esri_ascii::{read_esri_ascii, read_esri_ascii_header, write_esri_ascii};
use solar_uav_world::{Grib2Clouds, Grib2Coverage, Grib2Error, Grib2Wind};

use solar_uav_io::outputs::{read_controls_csv, read_trajectory_csv, write_controls_csv};
use solar_uav_scenario::{Scenario, TerrainSource};

/// Largest synthetic grid [nodes] whose world the scenario entry point also builds.
pub const WORLD_CHECK_MAX_NODES: f64 = 4096.0;
/// Largest d_s [m] for which the scenario entry point also builds the world
/// (the depot's brute-force clearance check costs O(d_s²)).
pub const WORLD_CHECK_MAX_SAFETY_DISTANCE_M: f64 = 200.0;

/// The scenario parser and validator. An accepted scenario must print as TOML
/// that parses back to an equal scenario; a small synthetic one also has its
/// world built (terrain checks, depot clearance).
pub fn scenario_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = Scenario::from_toml_str_validated(text, "fuzz.toml") else {
        return;
    };
    let printed = s.to_toml_string();
    let back = Scenario::from_toml_str_validated(&printed, "printed.toml").unwrap_or_else(|e| {
        panic!("a validated scenario prints as TOML that is refused: {e}\n{printed}")
    });
    assert_eq!(back, s, "the printed scenario parses back to another one");
    if s.terrain.source != TerrainSource::Synthetic
        || s.mission.safety_distance_m > WORLD_CHECK_MAX_SAFETY_DISTANCE_M
    {
        return;
    }
    if let Some(t) = &s.terrain.synthetic {
        let nodes = (t.width_m / t.cell_size_m + 1.0) * (t.depth_m / t.cell_size_m + 1.0);
        if nodes <= WORLD_CHECK_MAX_NODES {
            let _ = solar_uav_setup::world::build_world(&s, "fuzz.toml");
        }
    }
}

/// The ESRI ASCII grid reader. An accepted grid has a header the header-only
/// reader agrees with, and writes and reads back to the same heights.
pub fn esri_ascii(data: &[u8]) {
    let header = read_esri_ascii_header(data);
    let Ok(field) = read_esri_ascii(data) else {
        return;
    };
    let header =
        header.unwrap_or_else(|e| panic!("the header reader refuses an accepted grid: {e}"));
    assert_eq!(
        (header.ncols, header.nrows, header.cell_size_m),
        (field.ncols(), field.nrows(), field.cell_size_m())
    );
    let mut bytes = Vec::new();
    if write_esri_ascii(&field, &mut bytes).is_err() {
        return; // a height equal to the writer's NODATA value, refused by design
    }
    let back = read_esri_ascii(bytes.as_slice())
        .unwrap_or_else(|e| panic!("a written grid is refused: {e}"));
    assert_eq!(back.heights_m(), field.heights_m());
    assert_eq!((back.ncols(), back.nrows()), (field.ncols(), field.nrows()));
}

/// The `controls.csv` reader. Accepted controls write and read back equal.
pub fn controls_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(segments) = read_controls_csv(text, "controls.csv") else {
        return;
    };
    let mut bytes = Vec::new();
    write_controls_csv(&mut bytes, &segments).expect("writing to memory");
    let again = read_controls_csv(std::str::from_utf8(&bytes).expect("UTF-8"), "again.csv")
        .unwrap_or_else(|e| panic!("written controls are refused: {e}"));
    assert_eq!(again, segments);
}

/// The `trajectory.csv` reader.
pub fn trajectory_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(samples) = read_trajectory_csv(text, "trajectory.csv") {
        assert!(samples
            .iter()
            .all(|s| s.t_s.is_finite() && s.energy_wh.is_finite()));
    }
}

/// The `summary.json` reader of `validate` (JSON, its `scenario` key, the values).
pub fn summary_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = solar_uav_io::summary_reader::read_summary_scenario(text, "summary.json") {
        assert!(s.validate("again").is_ok());
    }
}

/// Largest raster [samples] whose voids the DEM entry points also fill (the
/// fill runs in passes, so it costs more than reading).
pub const VOID_FILL_CHECK_MAX_SAMPLES: usize = 1 << 16;

/// Invariants of every accepted DEM raster: at least 2 × 2 samples, as many
/// values as samples, each finite or NaN (a void), a finite georeferencing
/// with a positive x step and a non-zero y step; and, for a small raster,
/// filling its voids fills exactly the interior ones and leaves exactly
/// those outside the data (or it is refused as all voids).
fn check_raster(r: &GeoRaster) {
    assert!(r.ncols >= 2 && r.nrows >= 2, "{} × {}", r.ncols, r.nrows);
    assert_eq!(r.values.len(), r.ncols * r.nrows, "values against the grid");
    if let Some(v) = r.values.iter().find(|v| v.is_infinite()) {
        panic!("an accepted height is {v}");
    }
    assert!(
        r.x0.is_finite() && r.y0.is_finite() && r.dx.is_finite() && r.dy.is_finite(),
        "georeferencing ({}, {}, {}, {})",
        r.x0,
        r.y0,
        r.dx,
        r.dy
    );
    assert!(r.dx > 0.0 && r.dy != 0.0, "steps ({}, {})", r.dx, r.dy);
    if r.values.len() <= VOID_FILL_CHECK_MAX_SAMPLES {
        let voids = r.void_count();
        let outside = r.outside_data().iter().filter(|&&o| o).count() as u64;
        let mut filled = r.clone();
        match filled.fill_voids(VoidPolicy::Fill) {
            Ok(n) => {
                assert_eq!(n, voids - outside, "voids filled against interior voids");
                assert_eq!(filled.void_count(), outside, "voids left after filling");
                assert_eq!(filled.outside_data(), r.outside_data(), "outside the data");
            }
            Err(_) => assert_eq!(voids, r.values.len() as u64, "a fill refused"),
        }
    }
}

/// The GeoTIFF reader (from memory). An accepted raster satisfies
/// [`check_raster`]'s invariants.
pub fn geotiff(data: &[u8]) {
    let reader = std::io::Cursor::new(data);
    if let Ok(r) = read_geotiff_from(reader, data.len() as u64, "fuzz.tif") {
        check_raster(&r);
    }
}

/// The SRTM `.hgt` reader (from memory, named `N00E000.hgt`: its size comes
/// from the byte length, its corner from the name). An accepted tile is a
/// square of one of the SRTM sides with its corner at (0° N, 0° E), its
/// voids exactly the samples equal to −32768, its other heights the samples,
/// and satisfies [`check_raster`]'s invariants.
pub fn srtm_hgt(data: &[u8]) {
    let Ok(r) = read_srtm_hgt_bytes(std::path::Path::new("N00E000.hgt"), data) else {
        return;
    };
    assert!(SRTM_SIDES.contains(&r.ncols) && r.nrows == r.ncols);
    assert_eq!((r.x0, r.y0), (0.0, 1.0), "the corner of N00E000");
    for (k, v) in r.values.iter().enumerate() {
        let s = i16::from_be_bytes([data[2 * k], data[2 * k + 1]]);
        if s == SRTM_VOID {
            assert!(v.is_nan(), "sample {k}: a void read as {v}");
        } else {
            assert_eq!(*v, s as f32, "sample {k}");
        }
    }
    check_raster(&r);
}

/// Invariants of an accepted forecast's coverage: a finite box with south
/// below north and west below east, valid times in order.
fn check_coverage(c: &Grib2Coverage) {
    let a = &c.area;
    assert!(
        a.south_deg < a.north_deg && a.west_deg < a.east_deg,
        "coverage box {a:?}"
    );
    assert!(
        [a.south_deg, a.north_deg, a.west_deg, a.east_deg]
            .iter()
            .all(|v| v.is_finite()),
        "{a:?}"
    );
    assert!(c.first_unix_s <= c.last_unix_s, "times {c:?}");
    // The box and times it reports itself are covered.
    c.check_covers(
        a,
        c.altitude_m.unwrap_or((0.0, 0.0)),
        (c.first_unix_s, c.last_unix_s),
    )
    .unwrap_or_else(|e| panic!("a forecast does not cover its own coverage: {e}"));
}

/// A refusal is one line.
fn check_error(e: &Grib2Error) {
    let text = e.to_string();
    assert!(
        !text.contains('\n'),
        "a GRIB2 error of several lines: {text}"
    );
}

/// The GRIB2 readers (wind and clouds, from memory, named `fuzz.grib2`). An
/// accepted wind has a finite speed bound, increasing valid times and a
/// coverage that covers itself, and its interpolated wind at points inside,
/// outside and on the edges of that coverage, at every altitude and time, is
/// finite and within the bound; accepted clouds give, where they give one, a
/// finite base at or below a finite top. A refusal is one line.
pub fn grib2(data: &[u8]) {
    match Grib2Wind::from_bytes("fuzz.grib2", data) {
        Ok(w) => {
            let bound = w.max_speed_m_s();
            assert!(bound.is_finite() && bound >= 0.0, "speed bound {bound}");
            assert!(w.times_unix_s().windows(2).all(|t| t[0] < t[1]));
            let c = w.coverage().clone();
            check_coverage(&c);
            let a = c.area;
            let (t0, t1) = (c.first_unix_s as f64, c.last_unix_s as f64);
            for lat in [
                a.south_deg - 1.0,
                a.south_deg,
                (a.south_deg + a.north_deg) / 2.0,
                a.north_deg,
            ] {
                for lon in [
                    a.west_deg - 1.0,
                    a.west_deg,
                    (a.west_deg + a.east_deg) / 2.0,
                    a.east_deg,
                    a.east_deg + 1.0,
                ] {
                    for z in [-500.0, 0.0, 1500.0, 20_000.0] {
                        for t in [t0 - 60.0, t0, (t0 + t1) / 2.0, t1 + 60.0] {
                            let [e, n] = w.east_north_at_m_s(lat, lon, z, t);
                            let s = e.hypot(n);
                            assert!(
                                s.is_finite() && s <= bound * (1.0 + 1e-9) + 1e-9,
                                "wind ({e}, {n}) at ({lat}, {lon}, {z}, {t}), bound {bound}"
                            );
                        }
                    }
                }
            }
        }
        Err(e) => check_error(&e),
    }
    match Grib2Clouds::from_bytes("fuzz.grib2", data) {
        Ok(clouds) => {
            let c = clouds.coverage().clone();
            check_coverage(&c);
            let a = c.area;
            let t = (c.first_unix_s + c.last_unix_s) as f64 / 2.0;
            for lat in [a.south_deg, (a.south_deg + a.north_deg) / 2.0, a.north_deg] {
                for lon in [a.west_deg, (a.west_deg + a.east_deg) / 2.0, a.east_deg] {
                    if let Some((base, top)) = clouds.cloud_at_lat_lon(lat, lon, t) {
                        assert!(
                            base.is_finite() && top.is_finite() && base <= top + 1e-3,
                            "cloud {base}–{top} at ({lat}, {lon})"
                        );
                    }
                }
            }
        }
        Err(e) => check_error(&e),
    }
}

/// The entry point of a fuzz target by its name (the folder names under
/// `fuzz/corpus/` and `tests/fuzz_regressions/`).
pub fn entry_point(target: &str) -> Option<fn(&[u8])> {
    Some(match target {
        "scenario_toml" => scenario_toml,
        "esri_ascii" => esri_ascii,
        "controls_csv" => controls_csv,
        "trajectory_csv" => trajectory_csv,
        "summary_json" => summary_json,
        "geotiff" => geotiff,
        "srtm_hgt" => srtm_hgt,
        "grib2" => grib2,
        _ => return None,
    })
}

/// Every fuzz target, by name.
pub const TARGETS: [&str; 8] = [
    "scenario_toml",
    "esri_ascii",
    "controls_csv",
    "trajectory_csv",
    "summary_json",
    "geotiff",
    "srtm_hgt",
    "grib2",
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed GRIB2 corpus, its files mutated 50 000 times in all (as
    /// evenly as the count of files allows, at least 50 times each) by a
    /// fixed pseudo-random sequence (bytes overwritten with random, 0x00 or
    /// 0xFF values, cut, duplicated, removed): a fuzzer's work in small, on
    /// stable, in every `cargo test`. Every mutant must be handled by [`grib2`].
    #[test]
    fn grib2_entry_point_survives_mutations_of_the_corpus() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/grib2");
        let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| std::fs::read(e.unwrap().path()).unwrap())
            .collect();
        seeds.sort();
        assert!(seeds.len() >= 4);
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut accepted = 0;
        let mutants_per_file = (50_000 / seeds.len()).max(50);
        for seed in &seeds {
            grib2(seed);
            accepted += Grib2Wind::from_bytes("s", seed).is_ok() as usize
                + Grib2Clouds::from_bytes("s", seed).is_ok() as usize;
            for _ in 0..mutants_per_file {
                let mut m = seed.clone();
                for _ in 0..1 + next() % 4 {
                    if m.is_empty() {
                        break;
                    }
                    let at = (next() % m.len() as u64) as usize;
                    match next() % 6 {
                        0 => m[at] = next() as u8,
                        1 => m[at] = 0xff,
                        2 => m[at] = 0,
                        3 => m.truncate(at),
                        4 => {
                            let b = m[at];
                            m.insert(at, b);
                        }
                        _ => {
                            m.remove(at);
                        }
                    }
                }
                grib2(&m);
            }
        }
        // The untruncated seeds are accepted (by one reader or the other).
        assert!(accepted >= 6, "{accepted} seeds accepted");
        // A complex-packed field whose last group claims 2³¹ − 1 values (the
        // decoder once allocated them, 34 GB) is refused before unpacking.
        let hostile = std::fs::read(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(
                "../setup/tests/fuzz_regressions/grib2/complex_packing_last_group_longer_than_the_grid.grib2",
            ),
        )
        .unwrap();
        let e = Grib2Wind::from_bytes("h.grib2", &hostile)
            .unwrap_err()
            .to_string();
        assert!(e.contains("the group lengths add up to"), "{e}");
    }

    /// A valid tile is 2.9 MB, too big for the committed corpus and out of the
    /// fuzzer's reach (`-max_len=65536`): the accepted path is exercised here.
    #[test]
    fn srtm_entry_point_accepts_a_whole_tile_and_checks_it() {
        let n = SRTM_SIDES[0];
        let mut bytes = Vec::with_capacity(n * n * 2);
        for k in 0..n * n {
            let v: i16 = if k % 1000 == 3 {
                SRTM_VOID
            } else {
                (k % 3000) as i16 - 500
            };
            bytes.extend_from_slice(&v.to_be_bytes());
        }
        let r = read_srtm_hgt_bytes(std::path::Path::new("N00E000.hgt"), &bytes).unwrap();
        assert_eq!((r.ncols, r.nrows), (n, n));
        // Voids at k = 3, 1003, …: ⌈(n² − 3) / 1000⌉ of them.
        assert_eq!(r.void_count(), ((n * n - 3) as u64).div_ceil(1000));
        srtm_hgt(&bytes);
        bytes.pop();
        assert!(read_srtm_hgt_bytes(std::path::Path::new("N00E000.hgt"), &bytes).is_err());
        srtm_hgt(&bytes);
    }

    #[test]
    fn geotiff_entry_point_accepts_a_written_geotiff_and_checks_it() {
        use solar_uav_world::dem::geotiff::{write_geotiff_i16, GeoTiffSpec};
        use solar_uav_world::dem::Crs;
        let dir = std::env::temp_dir().join(format!("solar-uav-robust-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("small.tif");
        let spec = GeoTiffSpec {
            crs: Crs::Wgs84Geographic,
            x0: 11.0,
            y0: 47.5,
            dx: 0.001,
            dy: 0.001,
            nodata: Some(-9999.0),
        };
        let values: Vec<i16> = (0..12)
            .map(|k| if k == 5 { -9999 } else { 100 + k })
            .collect();
        write_geotiff_i16(&path, &spec, 4, 3, &values).unwrap();
        let data = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        let r = read_geotiff_from(std::io::Cursor::new(&data), data.len() as u64, "t").unwrap();
        assert_eq!((r.ncols, r.nrows, r.void_count()), (4, 3, 1));
        geotiff(&data);
        geotiff(&data[..data.len() / 2]);
    }
}
