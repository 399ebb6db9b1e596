//! Malformed DEMs: truncated files, absurd dimensions, wrong sample types, no
//! georeferencing and all-void rasters each give a clear error naming the
//! file, and no reader allocates anything of absurd size on the way (a
//! counting global allocator records the largest single allocation).

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use solar_uav_world::dem::geotiff::{read_geotiff, write_geotiff_i16, GeoTiffSpec};
use solar_uav_world::dem::srtm_hgt::{read_srtm_hgt, write_srtm_hgt};
use solar_uav_world::dem::{esri::read_esri_dem, Crs, DemError, VoidPolicy};

struct Counting;
static LARGEST: AtomicUsize = AtomicUsize::new(0);
/// Tests that measure the largest allocation run one at a time.
static MEASURING: Mutex<()> = Mutex::new(());

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Runs `f` and returns its result with the largest single allocation it made [bytes].
fn largest_allocation<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let _guard = MEASURING.lock().unwrap_or_else(|e| e.into_inner());
    LARGEST.store(0, Ordering::SeqCst);
    let out = f();
    (out, LARGEST.load(Ordering::SeqCst))
}

/// No reader may allocate more than this on a malformed file [bytes].
const SANE_BYTES: usize = 16 << 20;

/// The error `read` fails with, having allocated less than [`SANE_BYTES`] at once.
fn refused_within_sane_memory<T: std::fmt::Debug>(
    read: impl FnOnce() -> Result<T, DemError>,
) -> DemError {
    let (r, largest) = largest_allocation(read);
    assert!(largest < SANE_BYTES, "largest allocation {largest} bytes");
    r.unwrap_err()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("solar-uav-bad-dem-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn assert_names_file(e: &DemError, path: &Path) {
    let msg = e.to_string();
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(!msg.contains('\n'), "one line: {msg}");
}

/// A little-endian TIFF with one IFD: `entries` as (tag, type, count, value),
/// followed by `extra` bytes of image data from offset 256.
fn tiff_bytes(entries: &[(u16, u16, u32, u32)], extra: usize) -> Vec<u8> {
    let mut b = b"II*\0".to_vec();
    b.extend_from_slice(&8u32.to_le_bytes());
    b.extend_from_slice(&(entries.len() as u16).to_le_bytes());
    for &(tag, ty, count, value) in entries {
        b.extend_from_slice(&tag.to_le_bytes());
        b.extend_from_slice(&ty.to_le_bytes());
        b.extend_from_slice(&count.to_le_bytes());
        b.extend_from_slice(&value.to_le_bytes());
    }
    b.extend_from_slice(&0u32.to_le_bytes());
    b.resize(256 + extra, 0);
    b
}

const SHORT: u16 = 3;
const LONG: u16 = 4;
/// Compression: none.
const UNCOMPRESSED: u32 = 1;
/// Compression: Deflate.
const DEFLATE: u32 = 8;

/// A TIFF of one band of Int16 claiming `width` × `length` samples in one
/// strip, compressed by `compression`, the strip at offset 256 holding
/// `strip_bytes` bytes (all of them in the file).
fn one_strip_i16_tiff(width: u32, length: u32, compression: u32, strip_bytes: u32) -> Vec<u8> {
    tiff_bytes(
        &[
            (256, LONG, 1, width),        // ImageWidth
            (257, LONG, 1, length),       // ImageLength
            (258, SHORT, 1, 16),          // BitsPerSample
            (259, SHORT, 1, compression), // Compression
            (262, SHORT, 1, 1),           // Photometric: min-is-black
            (273, LONG, 1, 256),          // StripOffsets
            (277, SHORT, 1, 1),           // SamplesPerPixel
            (278, LONG, 1, length),       // RowsPerStrip
            (279, LONG, 1, strip_bytes),  // StripByteCounts
            (339, SHORT, 1, 2),           // SampleFormat: signed int
        ],
        strip_bytes as usize,
    )
}

#[test]
fn geotiff_claiming_a_billion_by_a_billion_fails_fast() {
    let d = scratch("huge");
    let p = d.join("huge.tif");
    let billion = 1_000_000_000u32;
    std::fs::write(&p, one_strip_i16_tiff(billion, billion, UNCOMPRESSED, 16)).unwrap();
    let e = refused_within_sane_memory(|| read_geotiff(&p));
    assert!(
        matches!(
            e,
            DemError::TooLarge {
                ncols: 1_000_000_000,
                nrows: 1_000_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert_names_file(&e, &p);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Within the budget (8000² = 64 M samples) but compressed into 16 bytes:
/// refused before the 256 MiB of samples are allocated.
#[test]
fn compressed_geotiff_too_small_for_its_claim_fails_fast() {
    let d = scratch("deflate-claim");
    let p = d.join("claim.tif");
    std::fs::write(&p, one_strip_i16_tiff(8000, 8000, DEFLATE, 16)).unwrap();
    let e = refused_within_sane_memory(|| read_geotiff(&p));
    assert!(matches!(e, DemError::Truncated { actual: 16, .. }), "{e}");
    assert!(e.to_string().contains("4096:1"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn esri_grid_claiming_a_billion_by_a_billion_fails_fast() {
    let d = scratch("huge-esri");
    let p = d.join("huge.asc");
    std::fs::write(
        &p,
        "ncols 1000000000\nnrows 1000000000\nxllcorner 11\nyllcorner 47\ncellsize 0.001\n1 2 3\n",
    )
    .unwrap();
    let e = refused_within_sane_memory(|| read_esri_dem(&p, Crs::Wgs84Geographic));
    assert!(matches!(e, DemError::TooLarge { .. }), "{e}");
    assert_names_file(&e, &p);
    std::fs::remove_dir_all(&d).unwrap();
}

fn spec() -> GeoTiffSpec {
    GeoTiffSpec {
        crs: Crs::Wgs84Geographic,
        x0: 11.0005,
        y0: 47.9995,
        dx: 0.001,
        dy: 0.001,
        nodata: Some(-32768.0),
    }
}

#[test]
fn truncated_files_are_refused() {
    let d = scratch("truncated");
    // GeoTIFF: a real one cut in half: its strip runs past the end.
    let p = d.join("cut.tif");
    let (n, m) = (300, 200);
    let values: Vec<i16> = (0..n * m).map(|k| (k % 1000) as i16).collect();
    write_geotiff_i16(&p, &spec(), n, m, &values).unwrap();
    assert!(read_geotiff(&p).is_ok());
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    let e = refused_within_sane_memory(|| read_geotiff(&p));
    assert!(
        matches!(e, DemError::Truncated { .. } | DemError::Format { .. }),
        "{e}"
    );
    assert_names_file(&e, &p);
    // An uncompressed TIFF whose strip byte count is smaller than its samples need.
    let p2 = d.join("short.tif");
    std::fs::write(&p2, one_strip_i16_tiff(100, 100, UNCOMPRESSED, 400)).unwrap();
    let e = read_geotiff(&p2).unwrap_err();
    assert!(
        matches!(
            e,
            DemError::Truncated {
                expected: 20_000,
                actual: 400,
                ..
            }
        ),
        "{e}"
    );
    // SRTM: a tile of the wrong length.
    let p3 = d.join("N47E011.hgt");
    std::fs::write(&p3, vec![0u8; 1201 * 1201]).unwrap();
    let e = read_srtm_hgt(&p3).unwrap_err();
    assert!(matches!(e, DemError::Truncated { .. }), "{e}");
    assert_names_file(&e, &p3);
    // ESRI: fewer values than the header promises.
    let p4 = d.join("short.asc");
    std::fs::write(
        &p4,
        "ncols 3\nnrows 3\nxllcorner 11\nyllcorner 47\ncellsize 0.001\n1 2 3\n4 5 6\n7 8\n",
    )
    .unwrap();
    let e = read_esri_dem(&p4, Crs::Wgs84Geographic).unwrap_err();
    assert!(e.to_string().contains("truncated"), "{e}");
    assert_names_file(&e, &p4);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn wrong_sample_types_are_refused() {
    use tiff::encoder::{colortype, TiffEncoder};
    let d = scratch("sample-type");
    let write = |name: &str, f: &dyn Fn(&mut TiffEncoder<std::fs::File>)| {
        let p = d.join(name);
        let mut enc = TiffEncoder::new(std::fs::File::create(&p).unwrap()).unwrap();
        f(&mut enc);
        p
    };
    let rgb = write("rgb.tif", &|e| {
        e.write_image::<colortype::RGB8>(4, 4, &[0u8; 48]).unwrap()
    });
    let u16p = write("u16.tif", &|e| {
        e.write_image::<colortype::Gray16>(4, 4, &[0u16; 16])
            .unwrap()
    });
    let u8p = write("u8.tif", &|e| {
        e.write_image::<colortype::Gray8>(4, 4, &[0u8; 16]).unwrap()
    });
    for (p, found) in [
        (&rgb, "3 band(s) of UInt8"),
        (&u16p, "1 band(s) of UInt16"),
        (&u8p, "1 band(s) of UInt8"),
    ] {
        let e = read_geotiff(p).unwrap_err();
        assert!(matches!(e, DemError::SampleType { .. }), "{e}");
        let msg = e.to_string();
        assert!(
            msg.contains(found) && msg.contains("Int16, Int32, Float32 or Float64"),
            "{msg}"
        );
        assert_names_file(&e, p);
    }
    // Not a TIFF at all.
    let junk = d.join("junk.tif");
    std::fs::write(&junk, b"this is not a tiff file").unwrap();
    let e = read_geotiff(&junk).unwrap_err();
    assert!(matches!(e, DemError::Format { .. }), "{e}");
    assert_names_file(&e, &junk);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn missing_georeferencing_is_refused() {
    use tiff::encoder::{colortype, TiffEncoder};
    let d = scratch("nogeo");
    let p = d.join("plain.tif");
    let mut enc = TiffEncoder::new(std::fs::File::create(&p).unwrap()).unwrap();
    enc.write_image::<colortype::GrayI16>(4, 4, &[100i16; 16])
        .unwrap();
    let e = read_geotiff(&p).unwrap_err();
    assert!(matches!(e, DemError::NoGeoreference { .. }), "{e}");
    assert!(e.to_string().contains("GeoKeyDirectory"), "{e}");
    assert_names_file(&e, &p);
    // GeoKeys but no pixel scale / tiepoint / transformation.
    let p2 = d.join("keys-only.tif");
    let mut enc = TiffEncoder::new(std::fs::File::create(&p2).unwrap()).unwrap();
    let mut img = enc.new_image::<colortype::GrayI16>(4, 4).unwrap();
    img.encoder()
        .write_tag(
            tiff::tags::Tag::Unknown(34735),
            &[1u16, 1, 0, 2, 1024, 0, 1, 2, 2048, 0, 1, 4326][..],
        )
        .unwrap();
    img.write_data(&[100i16; 16]).unwrap();
    let e = read_geotiff(&p2).unwrap_err();
    assert!(
        matches!(e, DemError::NoGeoreference { .. }) && e.to_string().contains("ModelTiepoint"),
        "{e}"
    );
    // An SRTM tile whose name gives no corner.
    let p3 = d.join("tile.hgt");
    std::fs::write(&p3, vec![0u8; 1201 * 1201 * 2]).unwrap();
    let e = read_srtm_hgt(&p3).unwrap_err();
    assert!(matches!(e, DemError::NoGeoreference { .. }), "{e}");
    // A projected CRS we do not support (EPSG:3857).
    let p4 = d.join("mercator.tif");
    let mut enc = TiffEncoder::new(std::fs::File::create(&p4).unwrap()).unwrap();
    let mut img = enc.new_image::<colortype::GrayI16>(4, 4).unwrap();
    let e4 = img.encoder();
    e4.write_tag(tiff::tags::Tag::Unknown(33550), &[10.0f64, 10.0, 0.0][..])
        .unwrap();
    e4.write_tag(
        tiff::tags::Tag::Unknown(33922),
        &[0.0f64, 0.0, 0.0, 1e6, 6e6, 0.0][..],
    )
    .unwrap();
    e4.write_tag(
        tiff::tags::Tag::Unknown(34735),
        &[1u16, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 3857][..],
    )
    .unwrap();
    img.write_data(&[100i16; 16]).unwrap();
    let e = read_geotiff(&p4).unwrap_err();
    assert!(e.to_string().contains("EPSG:3857"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn all_void_dems_are_refused_and_voids_are_never_heights() {
    let d = scratch("voids");
    let p = d.join("void.tif");
    write_geotiff_i16(&p, &spec(), 10, 10, &[-32768i16; 100]).unwrap();
    let mut r = read_geotiff(&p).unwrap();
    assert!(r.values.iter().all(|v| v.is_nan()), "voids read as heights");
    let e = r.fill_voids(VoidPolicy::Fill).unwrap_err();
    assert!(matches!(e, DemError::AllVoid { samples: 100, .. }), "{e}");
    assert_names_file(&e, &p);
    let p2 = d.join("N00E000.hgt");
    write_srtm_hgt(&p2, 1201, |_, _| None).unwrap();
    let mut r = read_srtm_hgt(&p2).unwrap();
    assert!(matches!(
        r.fill_voids(VoidPolicy::Refuse).unwrap_err(),
        DemError::AllVoid { .. }
    ));
    // One void among heights of 500 m: filled with 500, never −32768.
    let mut v = vec![500i16; 100];
    v[55] = -32768;
    let p3 = d.join("one-void.tif");
    write_geotiff_i16(&p3, &spec(), 10, 10, &v).unwrap();
    let mut r = read_geotiff(&p3).unwrap();
    assert_eq!(r.fill_voids(VoidPolicy::Fill).unwrap(), 1);
    assert!(r.values.iter().all(|&h| h == 500.0));
    let mut r = read_geotiff(&p3).unwrap();
    let e = r.fill_voids(VoidPolicy::Refuse).unwrap_err();
    assert!(e.to_string().contains("column 5, row 5"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}
