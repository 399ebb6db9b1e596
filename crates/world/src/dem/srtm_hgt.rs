//! SRTM `.hgt` tiles: a square of 1201² (3″) or 3601² (1″) big-endian
//! 16-bit signed heights [m above the EGM96 geoid, i.e. mean sea level],
//! north row first, the value −32768 marking a void. The file has no header:
//! the tile's south-west corner comes from its name, `N47E011.hgt` (latitude
//! 47° N, longitude 11° E; `S` and `W` for negative), and its size from the
//! file's length, checked before anything is read. Sample `(col, row)` sits
//! at latitude `lat₀ + 1 − row/(n−1)`, longitude `lon₀ + col/(n−1)`: adjacent
//! tiles share their edge rows and columns ([`super::mosaic`]).

use std::path::Path;

use super::{check_budget, Crs, DemError, GeoRaster};

/// The SRTM void value.
pub const SRTM_VOID: i16 = -32768;

/// Samples per side of the two SRTM resolutions.
pub const SRTM_SIDES: [usize; 2] = [1201, 3601];

/// The south-west corner `(lat, lon)` [deg] from a tile name such as
/// `N47E011.hgt` or `s34w071.HGT` (any folder, any letter case).
pub fn tile_corner_from_name(path: &Path) -> Result<(i32, i32), DemError> {
    let file = path.display().to_string();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_uppercase())
        .unwrap_or_default();
    let bad = || {
        DemError::NoGeoreference {
        file: file.clone(),
        message: format!(
            "the file name {name:?} does not give the tile's corner; allowed: [NS]dd[EW]ddd.hgt, e.g. N47E011.hgt"
        ),
    }
    };
    let stem = name.strip_suffix(".HGT").ok_or_else(bad)?;
    let b = stem.as_bytes();
    if b.len() != 7 || !matches!(b[0], b'N' | b'S') || !matches!(b[3], b'E' | b'W') {
        return Err(bad());
    }
    let lat: i32 = stem[1..3].parse().map_err(|_| bad())?;
    let lon: i32 = stem[4..7].parse().map_err(|_| bad())?;
    let lat = if b[0] == b'S' { -lat } else { lat };
    let lon = if b[3] == b'W' { -lon } else { lon };
    if !(-90..90).contains(&lat) || !(-180..180).contains(&lon) {
        return Err(bad());
    }
    Ok((lat, lon))
}

/// Reads one `.hgt` tile into a raster (voids NaN).
pub fn read_srtm_hgt(path: &Path) -> Result<GeoRaster, DemError> {
    let file = path.display().to_string();
    let (lat0, lon0) = tile_corner_from_name(path)?;
    let io = |source| DemError::Io {
        file: file.clone(),
        source,
    };
    let len = std::fs::metadata(path).map_err(io)?.len();
    let n = side_from_len(&file, len)?;
    let bytes = std::fs::read(path).map_err(io)?;
    if bytes.len() as u64 != len {
        return Err(DemError::Truncated {
            file,
            what: "the tile (it changed while being read)".into(),
            expected: len,
            actual: bytes.len() as u64,
        });
    }
    Ok(raster_from_bytes(file, lat0, lon0, n, &bytes))
}

/// Reads one tile already in memory: `bytes` are the file's contents and
/// `path` its name (which gives the corner, as for [`read_srtm_hgt`]).
pub fn read_srtm_hgt_bytes(path: &Path, bytes: &[u8]) -> Result<GeoRaster, DemError> {
    let file = path.display().to_string();
    let (lat0, lon0) = tile_corner_from_name(path)?;
    let n = side_from_len(&file, bytes.len() as u64)?;
    Ok(raster_from_bytes(file, lat0, lon0, n, bytes))
}

/// The tile's side from the file's length (checked before anything is read).
fn side_from_len(file: &str, len: u64) -> Result<usize, DemError> {
    let Some(n) = SRTM_SIDES
        .iter()
        .copied()
        .find(|&n| (n * n * 2) as u64 == len)
    else {
        // Say "truncated" when the file is shorter than the smaller tile.
        let (small, big) = ((1201u64 * 1201 * 2), (3601u64 * 3601 * 2));
        return Err(if len < small {
            DemError::Truncated {
                file: file.to_string(),
                what: "an SRTM tile of 1201 × 1201 samples".into(),
                expected: small,
                actual: len,
            }
        } else {
            DemError::Format {
                file: file.to_string(),
                position: "file size".into(),
                message: format!(
                    "{len} bytes; allowed: {small} (1201² samples, 3″) or {big} (3601², 1″) bytes of big-endian 16-bit heights"
                ),
            }
        });
    };
    check_budget(file, n as u64, n as u64)?;
    Ok(n)
}

/// The raster of a tile of side `n` whose `bytes` are `n²` big-endian heights.
fn raster_from_bytes(file: String, lat0: i32, lon0: i32, n: usize, bytes: &[u8]) -> GeoRaster {
    let values = bytes
        .chunks_exact(2)
        .map(|b| {
            let v = i16::from_be_bytes([b[0], b[1]]);
            if v == SRTM_VOID {
                f32::NAN
            } else {
                v as f32
            }
        })
        .collect();
    let step = 1.0 / (n - 1) as f64;
    GeoRaster {
        source: file,
        crs: Crs::Wgs84Geographic,
        x0: lon0 as f64,
        y0: lat0 as f64 + 1.0,
        dx: step,
        dy: -step,
        ncols: n,
        nrows: n,
        values,
    }
}

/// Reads several tiles and joins them ([`super::mosaic`]).
pub fn read_srtm_tiles(paths: &[&Path]) -> Result<GeoRaster, DemError> {
    let tiles = paths
        .iter()
        .map(|p| read_srtm_hgt(p))
        .collect::<Result<Vec<_>, _>>()?;
    super::mosaic(tiles)
}

/// Writes a tile (for tests and fixtures): `height(lat, lon)` rounded to the
/// nearest metre, `None` writing a void.
pub fn write_srtm_hgt(
    path: &Path,
    n: usize,
    mut height: impl FnMut(f64, f64) -> Option<f64>,
) -> std::io::Result<()> {
    let (lat0, lon0) = tile_corner_from_name(path)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e.to_string()))?;
    let step = 1.0 / (n - 1) as f64;
    let mut bytes = Vec::with_capacity(n * n * 2);
    for row in 0..n {
        let lat = lat0 as f64 + 1.0 - row as f64 * step;
        for col in 0..n {
            let lon = lon0 as f64 + col as f64 * step;
            let v = match height(lat, lon) {
                Some(h) => h.round().clamp(-32767.0, 32767.0) as i16,
                None => SRTM_VOID,
            };
            bytes.extend_from_slice(&v.to_be_bytes());
        }
    }
    std::fs::write(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("solar-uav-srtm-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn names_give_the_corner() {
        assert_eq!(
            tile_corner_from_name(Path::new("a/N47E011.hgt")).unwrap(),
            (47, 11)
        );
        assert_eq!(
            tile_corner_from_name(Path::new("s34w071.HGT")).unwrap(),
            (-34, -71)
        );
        for bad in ["N47E11.hgt", "X47E011.hgt", "N47E011.tif", "N95E011.hgt"] {
            let e = tile_corner_from_name(Path::new(bad)).unwrap_err();
            assert!(matches!(e, DemError::NoGeoreference { .. }), "{bad}: {e}");
        }
    }

    #[test]
    fn reads_heights_orientation_and_voids() {
        let d = scratch("read");
        let p = d.join("N47E011.hgt");
        // h = 100·(lat − 47) + 10·(lon − 11), void at the NE corner.
        write_srtm_hgt(&p, 1201, |lat, lon| {
            (lat < 47.9999 || lon < 11.9999).then_some(1000.0 * (lat - 47.0) + 100.0 * (lon - 11.0))
        })
        .unwrap();
        let r = read_srtm_hgt(&p).unwrap();
        assert_eq!((r.ncols, r.nrows), (1201, 1201));
        // Row 0 is the north edge: its west sample is at (48, 11): 1000 m.
        assert_eq!(r.values[0], 1000.0);
        assert!(r.values[1200].is_nan());
        assert_eq!(r.void_count(), 1);
        // Exact at a sample, to rounding between.
        assert_eq!(r.sample_geographic(47.5, 11.5), Some(550.0));
        assert!((r.sample_geographic(47.2501, 11.7502).unwrap() - 325.04).abs() < 0.6);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn refuses_wrong_sizes_before_reading() {
        let d = scratch("size");
        let p = d.join("N47E011.hgt");
        std::fs::write(&p, vec![0u8; 1000]).unwrap();
        let e = read_srtm_hgt(&p).unwrap_err();
        assert!(matches!(e, DemError::Truncated { actual: 1000, .. }), "{e}");
        assert!(e.to_string().contains("N47E011.hgt"), "{e}");
        std::fs::write(&p, vec![0u8; 1201 * 1201 * 2 + 2]).unwrap();
        let e = read_srtm_hgt(&p).unwrap_err();
        assert!(e.to_string().contains("allowed: 2884802"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn all_void_tile_is_refused_when_filled() {
        let d = scratch("void");
        let p = d.join("S01W001.hgt");
        write_srtm_hgt(&p, 1201, |_, _| None).unwrap();
        let mut r = read_srtm_hgt(&p).unwrap();
        let e = r.fill_voids(super::super::VoidPolicy::Fill).unwrap_err();
        assert!(matches!(e, DemError::AllVoid { .. }), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn two_tiles_side_by_side() {
        let d = scratch("mosaic");
        let f = |lat: f64, lon: f64| Some(1000.0 * (lat - 47.0) + 100.0 * (lon - 11.0));
        write_srtm_hgt(&d.join("N47E011.hgt"), 1201, f).unwrap();
        write_srtm_hgt(&d.join("N47E012.hgt"), 1201, f).unwrap();
        let m = read_srtm_tiles(&[&d.join("N47E012.hgt"), &d.join("N47E011.hgt")]).unwrap();
        assert_eq!((m.ncols, m.nrows), (2401, 1201));
        assert_eq!((m.x0, m.y0), (11.0, 48.0));
        assert_eq!(m.sample_geographic(47.5, 12.5), Some(650.0));
        assert_eq!(m.sample_geographic(47.5, 12.0), Some(600.0));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
