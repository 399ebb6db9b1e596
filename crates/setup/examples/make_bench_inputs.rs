//! Writes the inputs of the performance targets that are larger than
//! the built-in scenario (`scripts/bench_targets.py` runs them):
//!
//! * `thirty_sites.toml`: a synthetic range over 100 km × 100 km (100 m
//!   cells) with 30 sites over its middle 50 km × 50 km, under a clear sky (`clouds.enabled
//!   = false`: the tour is ~7 h long, and under the paper's clouds sites
//!   this close together drain the battery between recharges at the cloud
//!   top), started at 08:00 with a full battery so that the
//!   ~7 h tour fits into the day, each leg sampling within 5 km of its start
//!   and goal (`planner.leg_sample_margin_m`);
//! * `S34E151.hgt`: an SRTM 1″ tile's size (3601 × 3601 big-endian `i16`
//!   heights, 1° × 1° at 33–34° S, 151–152° E), made from a synthetic range of
//!   the same kind as the built-in one, and `srtm_four_sites.toml`, a
//!   4-site mission on it (resampled to 30 m, the DEM's own spacing);
//! * `srtm3/` and `srtm1/`: two adjacent SRTM tiles of 3″ (1201 × 1201) and
//!   1″ (3601 × 3601) samples, `N46E010.hgt` and `N46E011.hgt`, of the
//!   mission-region tests' Alpine range, each with `two_tiles.toml`: the
//!   built-in aircraft, battery, clouds and flight band at 46.5° N on 21 June
//!   from 10:00 CEST, four sites about 35 km apart, a 6 h horizon, and the
//!   default mission region and grid spacing.
//!
//! Deterministic: the same files every run.
//!
//! `cargo run --release -p solar-uav-setup --example make_bench_inputs -- DIR`

use std::io::Write;
use std::path::{Path, PathBuf};

use solar_uav_scenario::Scenario;
use solar_uav_world::synthetic::{splitmix64, Peak, Ridge, SyntheticRange};
use toml::Value;

/// A number in [0, 1) from `(seed, i)`.
fn uniform(seed: u64, i: u64) -> f64 {
    (splitmix64(seed ^ splitmix64(i)) >> 11) as f64 / (1u64 << 53) as f64
}

fn table<'a>(v: &'a mut Value, path: &[&str]) -> &'a mut toml::value::Table {
    let mut t = v.as_table_mut().expect("a table");
    for p in path {
        t = t
            .get_mut(*p)
            .and_then(Value::as_table_mut)
            .unwrap_or_else(|| panic!("table {p}"));
    }
    t
}

fn peak_value(p: &Peak) -> Value {
    let mut t = toml::value::Table::new();
    t.insert("x_m".into(), Value::Float(p.x_m));
    t.insert("y_m".into(), Value::Float(p.y_m));
    t.insert("height_m".into(), Value::Float(p.height_m));
    t.insert("radius_m".into(), Value::Float(p.radius_m));
    Value::Table(t)
}

fn site_value(name: &str, x_m: f64, y_m: f64) -> Value {
    let mut t = toml::value::Table::new();
    t.insert("name".into(), Value::String(name.into()));
    t.insert("x_m".into(), Value::Float(x_m));
    t.insert("y_m".into(), Value::Float(y_m));
    Value::Table(t)
}

/// 36 peaks on a jittered 6 × 6 lattice over a `side_m` square.
fn lattice_peaks(side_m: f64, seed: u64) -> Vec<Peak> {
    let n = 6;
    let pitch = side_m / n as f64;
    (0..n * n)
        .map(|i| {
            let (ix, iy) = ((i % n) as f64, (i / n) as f64);
            let u = |k: u64| uniform(seed, 8 * i as u64 + k);
            Peak {
                x_m: (ix + 0.2 + 0.6 * u(0)) * pitch,
                y_m: (iy + 0.2 + 0.6 * u(1)) * pitch,
                height_m: 300.0 + 700.0 * u(2),
                radius_m: 1500.0 + 2000.0 * u(3),
            }
        })
        .collect()
}

/// `count` sites drawn uniformly in the square of side `side_m` with its
/// south-west corner at `(x0_m, y0_m)`, 4 km in from its edges, each more
/// than 2.5 σ from every peak (so on the plain) and at least `spacing_m`
/// from the sites before it.
fn plain_sites(
    (x0_m, y0_m): (f64, f64),
    side_m: f64,
    peaks: &[Peak],
    count: usize,
    spacing_m: f64,
    seed: u64,
) -> Vec<(f64, f64)> {
    let mut sites: Vec<(f64, f64)> = Vec::new();
    let margin = 4000.0;
    let mut i = 0u64;
    while sites.len() < count {
        let x = margin + (side_m - 2.0 * margin) * uniform(seed, 2 * i) + x0_m;
        let y = margin + (side_m - 2.0 * margin) * uniform(seed, 2 * i + 1) + y0_m;
        i += 1;
        let off_peaks = peaks
            .iter()
            .all(|p| ((x - p.x_m).powi(2) + (y - p.y_m).powi(2)).sqrt() > 2.5 * p.radius_m);
        let apart = sites
            .iter()
            .all(|s| ((x - s.0).powi(2) + (y - s.1).powi(2)).sqrt() > spacing_m);
        if off_peaks && apart {
            sites.push((x, y));
        }
        assert!(i < 1_000_000, "no room for {count} sites");
    }
    sites
}

fn write_atomically(path: &Path, bytes: &[u8]) {
    let tmp = path.with_extension("tmp");
    let mut f = std::fs::File::create(&tmp).expect("create");
    f.write_all(bytes).expect("write");
    f.sync_all().ok();
    std::fs::rename(&tmp, path).expect("rename");
}

/// The plain both ranges stand on [m]: site neighbourhoods (500 m tall)
/// then reach 7.8 km, near the cloud top (8 km) where the panels harvest,
/// as the built-in scenario's flank sites do; the peaks (300–1000 m) reach
/// above the ceiling.
const BASE_HEIGHT_M: f64 = 7300.0;

fn thirty_sites(dir: &Path) {
    let side = 100_000.0;
    let peaks = lattice_peaks(side, 30);
    // The sites in the middle 50 km x 50 km: spread over all of it, the
    // tour (~0.71 sqrt(n A) = 390 km) would outlast the day at 15 m/s.
    let sites = plain_sites((21_000.0, 21_000.0), 58_000.0, &peaks, 30, 5_000.0, 31);
    let mut v: Value = toml::from_str(&Scenario::paper().to_toml_string()).expect("paper TOML");
    table(&mut v, &["time"]).insert(
        "start_local".into(),
        Value::String("2021-01-01T08:00:00".into()),
    );
    table(&mut v, &["energy"]).insert("e0_wh".into(), Value::Float(20.0));
    table(&mut v, &["clouds"]).insert("enabled".into(), Value::Boolean(false));
    let planner = table(&mut v, &["planner"]);
    planner.insert("horizon_h".into(), Value::Float(12.0));
    // Legs of ~11 km in a 100 km square: sample near each leg (docs/PLANNER.md).
    planner.insert("leg_sample_margin_m".into(), Value::Float(5000.0));
    let depot = table(&mut v, &["mission", "depot"]);
    depot.insert("x_m".into(), Value::Float(50_000.0));
    depot.insert("y_m".into(), Value::Float(50_000.0));
    let syn = table(&mut v, &["terrain", "synthetic"]);
    syn.insert("base_height_m".into(), Value::Float(BASE_HEIGHT_M));
    syn.insert("width_m".into(), Value::Float(side));
    syn.insert("depth_m".into(), Value::Float(side));
    syn.insert("cell_size_m".into(), Value::Float(100.0));
    syn.insert(
        "peaks".into(),
        Value::Array(peaks.iter().map(peak_value).collect()),
    );
    syn.insert("ridges".into(), Value::Array(Vec::new()));
    v.as_table_mut().unwrap().insert(
        "sites".into(),
        Value::Array(
            sites
                .iter()
                .enumerate()
                .map(|(i, s)| site_value(&format!("site {:02}", i + 1), s.0, s.1))
                .collect(),
        ),
    );
    let text = format!(
        "# 30 sites over 100 km x 100 km (made by the make_bench_inputs example)\n{}",
        toml::to_string(&v).expect("TOML")
    );
    write_atomically(&dir.join("thirty_sites.toml"), text.as_bytes());
}

fn srtm_tile(dir: &Path) {
    // The tile S34E151 spans 34° S–33° S, 151° E–152° E; its centre is the
    // local frame's origin. An equirectangular map of the tile onto a
    // synthetic range over the same metres (close enough for a benchmark).
    const N: usize = 3601;
    let (lat0, lon0) = (-33.5f64, 151.5f64);
    let m_per_deg_lat = 110_900.0;
    let m_per_deg_lon = 111_320.0 * lat0.to_radians().cos();
    let width = m_per_deg_lon;
    let depth = m_per_deg_lat;
    let mut peaks = lattice_peaks(width.max(depth), 34);
    for p in &mut peaks {
        p.x_m -= width / 2.0;
        p.y_m -= depth / 2.0;
    }
    let ridges = vec![Ridge {
        x0_m: -30_000.0,
        y0_m: -40_000.0,
        x1_m: 20_000.0,
        y1_m: 35_000.0,
        height_m: 500.0,
        half_width_m: 1500.0,
    }];
    let range = SyntheticRange {
        x_min_m: -width / 2.0,
        y_min_m: -depth / 2.0,
        width_m: width,
        depth_m: depth,
        cell_size_m: 30.0,
        base_height_m: BASE_HEIGHT_M,
        peaks,
        ridges,
        noise_amplitude_m: 60.0,
        noise_wavelength_m: 2500.0,
        seed: 151,
    };
    let mut bytes = Vec::with_capacity(N * N * 2);
    // Rows from north to south, columns from west to east (the .hgt layout).
    for row in 0..N {
        let lat = -33.0 - row as f64 / (N - 1) as f64;
        for col in 0..N {
            let lon = 151.0 + col as f64 / (N - 1) as f64;
            let x = (lon - lon0) * m_per_deg_lon;
            let y = (lat - lat0) * m_per_deg_lat;
            let h = range.height_at_analytic_m(x, y).round() as i16;
            bytes.extend_from_slice(&h.to_be_bytes());
        }
    }
    write_atomically(&dir.join("S34E151.hgt"), &bytes);

    // Four sites on the plain around the centre, 10–20 km out.
    let mut v: Value = toml::from_str(&Scenario::paper().to_toml_string()).expect("paper TOML");
    let place = table(&mut v, &["place"]);
    place.insert("latitude_deg".into(), Value::Float(lat0));
    place.insert("longitude_deg".into(), Value::Float(lon0));
    let mut terrain = toml::value::Table::new();
    terrain.insert("source".into(), Value::String("srtm-hgt".into()));
    terrain.insert("path".into(), Value::String("S34E151.hgt".into()));
    terrain.insert("cell_size_m".into(), Value::Float(30.0));
    v.as_table_mut()
        .unwrap()
        .insert("terrain".into(), Value::Table(terrain));
    // The flight band of the built-in scenario (clouds 3.5–8 km, the ceiling
    // at the cloud top, sites high up): unreal heights for this latitude, but
    // an energy budget like the built-in mission's.
    let depot = table(&mut v, &["mission", "depot"]);
    depot.insert("x_m".into(), Value::Float(0.0));
    depot.insert("y_m".into(), Value::Float(0.0));
    depot.insert("z_m".into(), Value::Float(7850.0));
    let sites = plain_sites((-20_000.0, -20_000.0), 40_000.0, &[], 4, 12_000.0, 35)
        .into_iter()
        .enumerate()
        .map(|(i, (x, y))| site_value(&format!("site {}", i + 1), x, y))
        .collect();
    v.as_table_mut()
        .unwrap()
        .insert("sites".into(), Value::Array(sites));
    let text = format!(
        "# 4 sites on a 3601 x 3601 SRTM-sized tile (made by the make_bench_inputs example)\n{}",
        toml::to_string(&v).expect("TOML")
    );
    write_atomically(&dir.join("srtm_four_sites.toml"), text.as_bytes());
}

fn two_tiles(dir: &Path, samples: usize) {
    use solar_uav_testkit::fixtures::alpine_tiles;
    std::fs::create_dir_all(dir).expect("output folder");
    alpine_tiles::write(dir, samples).expect("SRTM tiles");
    let mut v: Value = toml::from_str(&Scenario::paper().to_toml_string()).expect("paper TOML");
    let root = v.as_table_mut().expect("a table");
    let parse = |text: &str| -> Value { toml::from_str(text).expect("TOML") };
    root.insert(
        "place".into(),
        parse("latitude_deg = 46.5\nlongitude_deg = 11.0\nutc_offset_h = 2.0"),
    );
    root.insert(
        "time".into(),
        parse("start_local = \"2021-06-21T10:00:00\""),
    );
    root.insert(
        "terrain".into(),
        parse("source = \"srtm-hgt\"\npaths = [\"N46E010.hgt\", \"N46E011.hgt\"]"),
    );
    root.insert(
        "planner".into(),
        parse("delta_s = 120.0\nk = 5000\nseed = 1\ngoal_bias = 0.15\nhorizon_h = 6.0"),
    );
    let depot = table(&mut v, &["mission"]);
    depot.insert(
        "depot".into(),
        parse("lat_deg = 46.51\nlon_deg = 11.005\nalt_amsl_m = 7850.0"),
    );
    let sites = alpine_tiles::SITES
        .iter()
        .map(|(name, lat, lon)| {
            parse(&format!(
                "name = \"{name}\"\nlat_deg = {lat}\nlon_deg = {lon}\nalt_amsl_m = 7400.0"
            ))
        })
        .collect();
    v.as_table_mut()
        .unwrap()
        .insert("sites".into(), Value::Array(sites));
    let text = format!(
        "# 4 sites 35 km apart on two SRTM tiles of {samples} samples a side (made by the make_bench_inputs example)\n{}",
        toml::to_string(&v).expect("TOML")
    );
    write_atomically(&dir.join("two_tiles.toml"), text.as_bytes());
}

fn main() {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out/bench-inputs"));
    std::fs::create_dir_all(&dir).expect("output folder");
    thirty_sites(&dir);
    srtm_tile(&dir);
    two_tiles(&dir.join("srtm3"), 1201);
    two_tiles(&dir.join("srtm1"), 3601);
    println!("wrote {}", dir.display());
}
