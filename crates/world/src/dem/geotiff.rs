//! GeoTIFF DEMs, read with the `tiff` crate (no GDAL).
//!
//! Accepted: one band (SamplesPerPixel 1) of Int16, Int32, Float32 or
//! Float64 samples, in strips or tiles, uncompressed or with any compression
//! the `tiff` crate decodes (Deflate, LZW, PackBits; horizontal and floating-
//! point predictors); georeferenced by ModelPixelScale + ModelTiepoint or by a
//! ModelTransformation without rotation; CRS from the GeoKey directory:
//! geographic WGS 84 (GeographicTypeGeoKey 4326) or WGS 84 / UTM
//! (ProjectedCSTypeGeoKey 32601–32660, 32701–32760); PixelIsArea (the
//! tiepoint is a pixel's corner) or PixelIsPoint (its centre)
//! (GTRasterTypeGeoKey); the nodata value from GDAL's GDAL_NODATA tag
//! (42113), whose samples, and NaN samples, are voids.
//!
//! Before any sample is allocated, the dimensions are checked against
//! [`super::MAX_DEM_SAMPLES`], and every strip or tile's byte range against
//! the file's length, and their total against the image's size (uncompressed:
//! at least the image's bytes; compressed: at least a [`MAX_COMPRESSION_RATIO`]th
//! of them), so that a header claiming 10⁹ × 10⁹ samples or a truncated file
//! fails at once with a message naming the file.

use std::io::{BufReader, Seek};
use std::path::Path;

use tiff::decoder::{ChunkType, Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

use super::{check_budget, Crs, DemError, GeoRaster};

const TAG_MODEL_PIXEL_SCALE: u16 = 33550;
const TAG_MODEL_TIEPOINT: u16 = 33922;
const TAG_MODEL_TRANSFORMATION: u16 = 34264;
const TAG_GEO_KEY_DIRECTORY: u16 = 34735;
const TAG_GDAL_NODATA: u16 = 42113;

const KEY_MODEL_TYPE: u16 = 1024;
const KEY_RASTER_TYPE: u16 = 1025;
const KEY_GEOGRAPHIC_TYPE: u16 = 2048;
const KEY_PROJECTED_CS_TYPE: u16 = 3072;

/// Largest compression ratio believed before allocating: above LZW's ~2730:1
/// and Deflate's ~1032:1 ceilings.
pub const MAX_COMPRESSION_RATIO: u64 = 4096;

const ALLOWED_SAMPLES: &str = "one band of Int16, Int32, Float32 or Float64 samples";

/// Reads a GeoTIFF DEM (see the module documentation for what is accepted).
pub fn read_geotiff(path: &Path) -> Result<GeoRaster, DemError> {
    let file = path.display().to_string();
    let io = |source| DemError::Io {
        file: file.clone(),
        source,
    };
    let f = std::fs::File::open(path).map_err(io)?;
    let len = f.metadata().map_err(io)?.len();
    read_geotiff_from(BufReader::new(f), len, &file)
}

fn tiff_err(file: &str, position: &str) -> impl Fn(tiff::TiffError) -> DemError {
    let file = file.to_string();
    let position = position.to_string();
    move |e| DemError::Format {
        file: file.clone(),
        position: position.clone(),
        message: format!("{e}; allowed: a valid TIFF"),
    }
}

/// Reads a GeoTIFF from any seekable reader of `len` bytes; `file` names it in errors.
///
/// The checks run in this order, each before anything it guards is
/// allocated: dimensions against the budget, the sample type, the chunks'
/// byte ranges against `len` and their total against the image's size, the
/// georeferencing and nodata tags; then the samples are decoded.
pub fn read_geotiff_from<R: std::io::Read + Seek>(
    reader: R,
    len: u64,
    file: &str,
) -> Result<GeoRaster, DemError> {
    let mut dec = Decoder::new(reader)
        .map_err(tiff_err(file, "TIFF header and first image directory"))?
        .with_limits(decoding_limits());
    let (w, h) = dec
        .dimensions()
        .map_err(tiff_err(file, "ImageWidth/ImageLength"))?;
    check_budget(file, w as u64, h as u64)?;
    let image = Image {
        width: w,
        height: h,
        sample: read_sample_type(&mut dec, file)?,
        chunks: read_chunk_table(&mut dec, file, len)?,
    };
    check_chunk_total(&mut dec, file, &image)?;
    let geo = read_georeferencing(&mut dec, file)?;
    let nodata = read_nodata(&mut dec, file)?;
    let values = read_samples(&mut dec, file, &image, nodata)?;
    Ok(GeoRaster {
        source: file.to_string(),
        crs: geo.crs,
        x0: geo.x0,
        y0: geo.y0,
        dx: geo.dx,
        dy: geo.dy,
        ncols: w as usize,
        nrows: h as usize,
        values,
    })
}

/// The decoder's limits: one chunk at a time is decoded, and a chunk as large
/// as the whole sample budget is allowed.
fn decoding_limits() -> Limits {
    let mut l = Limits::default();
    l.decoding_buffer_size = (super::MAX_DEM_SAMPLES * 8) as usize;
    l.ifd_value_size = 64 * 1024 * 1024;
    l
}

/// An accepted sample type: Int16, Int32, Float32 or Float64.
struct SampleType {
    /// Bits per sample.
    bits: u64,
    /// "Int" or "Float", for messages.
    format_name: &'static str,
}

impl SampleType {
    fn bytes(&self) -> u64 {
        self.bits / 8
    }
}

/// SamplesPerPixel, BitsPerSample and SampleFormat, checked against
/// [`ALLOWED_SAMPLES`].
fn read_sample_type<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    file: &str,
) -> Result<SampleType, DemError> {
    let spp: u64 = dec
        .find_tag_unsigned(Tag::SamplesPerPixel)
        .map_err(tiff_err(file, "tag SamplesPerPixel (277)"))?
        .unwrap_or(1);
    let bits: Vec<u64> = dec
        .find_tag_unsigned_vec(Tag::BitsPerSample)
        .map_err(tiff_err(file, "tag BitsPerSample (258)"))?
        .unwrap_or_else(|| vec![1]);
    let format: Vec<u64> = dec
        .find_tag_unsigned_vec(Tag::SampleFormat)
        .map_err(tiff_err(file, "tag SampleFormat (339)"))?
        .unwrap_or_else(|| vec![1]);
    let (b, fmt) = (
        bits.first().copied().unwrap_or(1),
        format.first().copied().unwrap_or(1),
    );
    let format_name = match fmt {
        1 => "UInt",
        2 => "Int",
        3 => "Float",
        _ => "unknown-format ",
    };
    let sample_ok = spp == 1 && matches!((fmt, b), (2, 16) | (2, 32) | (3, 32) | (3, 64));
    if !sample_ok {
        return Err(DemError::SampleType {
            file: file.to_string(),
            found: format!("{spp} band(s) of {format_name}{b}"),
            allowed: ALLOWED_SAMPLES,
        });
    }
    Ok(SampleType {
        bits: b,
        format_name,
    })
}

/// The strips or tiles of the image: where they are and how long.
struct ChunkTable {
    /// "strip" or "tile", for messages.
    what: &'static str,
    offsets: Vec<u64>,
    counts: Vec<u64>,
}

/// The chunk offsets and byte counts, each chunk's byte range checked
/// against the file's `len`.
fn read_chunk_table<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    file: &str,
    len: u64,
) -> Result<ChunkTable, DemError> {
    let (off_tag, count_tag, what) = match dec.get_chunk_type() {
        ChunkType::Strip => (Tag::StripOffsets, Tag::StripByteCounts, "strip"),
        ChunkType::Tile => (Tag::TileOffsets, Tag::TileByteCounts, "tile"),
    };
    let offsets: Vec<u64> = dec
        .find_tag_unsigned_vec(off_tag)
        .map_err(tiff_err(file, "chunk offsets"))?
        .unwrap_or_default();
    let counts: Vec<u64> = dec
        .find_tag_unsigned_vec(count_tag)
        .map_err(tiff_err(file, "chunk byte counts"))?
        .unwrap_or_default();
    if offsets.is_empty() || offsets.len() != counts.len() {
        return Err(DemError::Format {
            file: file.to_string(),
            position: format!("{what} offsets and byte counts"),
            message: format!(
                "{} offsets and {} byte counts; allowed: as many of each, at least one",
                offsets.len(),
                counts.len()
            ),
        });
    }
    for (i, (&o, &c)) in offsets.iter().zip(&counts).enumerate() {
        let end = o.saturating_add(c);
        if end > len {
            return Err(DemError::Truncated {
                file: file.to_string(),
                what: format!("{what} {i} (bytes {o}..{end})"),
                expected: end,
                actual: len,
            });
        }
    }
    Ok(ChunkTable {
        what,
        offsets,
        counts,
    })
}

/// The image's size and layout, as checked before any sample is read.
struct Image {
    /// ImageWidth and ImageLength [samples].
    width: u32,
    height: u32,
    sample: SampleType,
    chunks: ChunkTable,
}

/// The chunks' total length against the image's size: uncompressed, at
/// least its bytes; compressed, at least a [`MAX_COMPRESSION_RATIO`]th.
fn check_chunk_total<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    file: &str,
    image: &Image,
) -> Result<(), DemError> {
    let compression: u64 = dec
        .find_tag_unsigned(Tag::Compression)
        .map_err(tiff_err(file, "tag Compression (259)"))?
        .unwrap_or(1);
    let (w, h, sample) = (image.width, image.height, &image.sample);
    let (fmt_name, b) = (sample.format_name, sample.bits);
    let need = w as u64 * h as u64 * sample.bytes();
    let have: u64 = image.chunks.counts.iter().sum();
    if compression != 1 && have.saturating_mul(MAX_COMPRESSION_RATIO) < need {
        // No codec the tiff crate reads packs more than ~2730:1 (LZW), so a
        // compressed image this small cannot hold the samples its header claims.
        return Err(DemError::Truncated {
            file: file.to_string(),
            what: format!(
                "{w} × {h} {fmt_name}{b} samples compressed at most {MAX_COMPRESSION_RATIO}:1"
            ),
            expected: need.div_ceil(MAX_COMPRESSION_RATIO),
            actual: have,
        });
    }
    if compression == 1 && have < need {
        return Err(DemError::Truncated {
            file: file.to_string(),
            what: format!("{w} × {h} uncompressed {fmt_name}{b} samples"),
            expected: need,
            actual: have,
        });
    }
    Ok(())
}

/// The image's samples (row-major), one chunk at a time, into a buffer
/// allocated after every check; voids (NaN and `nodata`) become NaN.
fn read_samples<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    file: &str,
    image: &Image,
    nodata: Option<f64>,
) -> Result<Vec<f32>, DemError> {
    let (w, h) = (image.width as usize, image.height as usize);
    let chunks = &image.chunks;
    let what = chunks.what;
    let bytes_per_sample = image.sample.bytes();
    let mut values = vec![f32::NAN; w * h];
    let (cw, ch) = dec.chunk_dimensions();
    let (cw, ch) = (cw as usize, ch as usize);
    let across = match dec.get_chunk_type() {
        ChunkType::Strip => 1,
        ChunkType::Tile => w.div_ceil(cw.max(1)),
    };
    for i in 0..chunks.offsets.len() {
        let (dw, dh) = dec.chunk_data_dimensions(i as u32);
        let (dw, dh) = (dw as usize, dh as usize);
        let (c0, r0) = ((i % across) * cw, (i / across) * ch);
        let data = dec
            .read_chunk(i as u32)
            .map_err(tiff_err(file, &format!("{what} {i}")))?;
        let n = decoded_len(&data);
        if n < dw * dh {
            return Err(DemError::Truncated {
                file: file.to_string(),
                what: format!("{what} {i} ({dw} × {dh} samples)"),
                expected: (dw * dh) as u64 * bytes_per_sample,
                actual: n as u64 * bytes_per_sample,
            });
        }
        let stride = n / dh.max(1);
        for r in 0..dh {
            let row = r0 + r;
            if row >= h {
                break;
            }
            for c in 0..dw {
                let col = c0 + c;
                if col >= w {
                    break;
                }
                let v = decoded_sample(&data, r * stride + c);
                let void = !v.is_finite() || nodata.is_some_and(|nd| v == nd);
                if !void && !(v as f32).is_finite() {
                    // A Float64 height beyond f32's range would become ±inf.
                    return Err(DemError::Format {
                        file: file.to_string(),
                        position: format!("sample (col {col}, row {row})"),
                        message: format!(
                            "height {v}; allowed: a finite height within ±{:e} m, or the nodata value",
                            f32::MAX
                        ),
                    });
                }
                values[row * w + col] = if void { f32::NAN } else { v as f32 };
            }
        }
    }
    Ok(values)
}

/// Sample `k` of a decoded chunk of an accepted sample type (NaN for another).
fn decoded_sample(data: &DecodingResult, k: usize) -> f64 {
    match data {
        DecodingResult::I16(v) => v[k] as f64,
        DecodingResult::I32(v) => v[k] as f64,
        DecodingResult::F32(v) => v[k] as f64,
        DecodingResult::F64(v) => v[k],
        _ => f64::NAN,
    }
}

/// How many samples a decoded chunk of an accepted sample type holds (0 for another).
fn decoded_len(data: &DecodingResult) -> usize {
    match data {
        DecodingResult::I16(v) => v.len(),
        DecodingResult::I32(v) => v.len(),
        DecodingResult::F32(v) => v.len(),
        DecodingResult::F64(v) => v.len(),
        _ => 0,
    }
}

struct Georef {
    crs: Crs,
    x0: f64,
    y0: f64,
    dx: f64,
    dy: f64,
}

fn f64_tag<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    tag: u16,
    file: &str,
    name: &str,
) -> Result<Option<Vec<f64>>, DemError> {
    dec.find_tag(Tag::Unknown(tag))
        .map_err(tiff_err(file, &format!("tag {name} ({tag})")))?
        .map(|v| v.into_f64_vec())
        .transpose()
        .map_err(tiff_err(file, &format!("tag {name} ({tag})")))
}

fn read_georeferencing<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    file: &str,
) -> Result<Georef, DemError> {
    let no_geo = |message: String| DemError::NoGeoreference {
        file: file.to_string(),
        message,
    };
    let keys: Vec<u16> = dec
        .find_tag(Tag::Unknown(TAG_GEO_KEY_DIRECTORY))
        .map_err(tiff_err(file, "tag GeoKeyDirectory (34735)"))?
        .map(|v| v.into_u16_vec())
        .transpose()
        .map_err(tiff_err(file, "tag GeoKeyDirectory (34735)"))?
        .ok_or_else(|| {
            no_geo("no GeoKeyDirectory tag (34735), so no CRS; allowed: a GeoTIFF in EPSG:4326 or WGS 84 / UTM".into())
        })?;
    if keys.len() < 4 || keys.len() < 4 + 4 * keys[3] as usize {
        return Err(DemError::Format {
            file: file.to_string(),
            position: "tag GeoKeyDirectory (34735)".into(),
            message: format!(
                "{} values, fewer than its header's key count needs",
                keys.len()
            ),
        });
    }
    let key = |id: u16| -> Option<u16> {
        keys[4..4 + 4 * keys[3] as usize]
            .chunks_exact(4)
            .find(|e| e[0] == id && e[1] == 0)
            .map(|e| e[3])
    };
    let model = key(KEY_MODEL_TYPE);
    let crs = match (model, key(KEY_GEOGRAPHIC_TYPE), key(KEY_PROJECTED_CS_TYPE)) {
        (Some(1), _, Some(code)) => Crs::from_epsg(code as u32)
            .filter(|c| matches!(c, Crs::Utm(_)))
            .ok_or_else(|| {
                no_geo(format!("projected CRS EPSG:{code} is not supported; allowed: WGS 84 / UTM (EPSG:32601–32660, 32701–32760) or EPSG:4326"))
            })?,
        (Some(2), Some(4326), _) => Crs::Wgs84Geographic,
        (Some(2), Some(code), _) => {
            return Err(no_geo(format!("geographic CRS EPSG:{code} is not supported; allowed: EPSG:4326 (WGS 84)")))
        }
        (m, g, p) => {
            return Err(no_geo(format!(
                "GeoKeys GTModelType = {m:?}, GeographicType = {g:?}, ProjectedCSType = {p:?} name no supported CRS; allowed: EPSG:4326 or WGS 84 / UTM"
            )))
        }
    };
    // PixelIsArea (1, the default) puts the tiepoint at a pixel's corner.
    let half = if key(KEY_RASTER_TYPE) == Some(2) {
        0.0
    } else {
        0.5
    };
    let scale = f64_tag(dec, TAG_MODEL_PIXEL_SCALE, file, "ModelPixelScale")?;
    let tie = f64_tag(dec, TAG_MODEL_TIEPOINT, file, "ModelTiepoint")?;
    let trans = f64_tag(dec, TAG_MODEL_TRANSFORMATION, file, "ModelTransformation")?;
    let (x0, y0, dx, dy) = match (scale, tie, trans) {
        (Some(s), Some(t), _) if s.len() >= 2 && t.len() >= 6 => {
            let (sx, sy) = (s[0], s[1]);
            let (i, j, x, y) = (t[0], t[1], t[3], t[4]);
            (x + (half - i) * sx, y - (half - j) * sy, sx, -sy)
        }
        (_, _, Some(m)) if m.len() >= 16 => {
            if m[1] != 0.0 || m[4] != 0.0 {
                return Err(no_geo(format!(
                    "ModelTransformation has rotation terms ({}, {}); allowed: a north-up raster",
                    m[1], m[4]
                )));
            }
            (m[3] + half * m[0], m[7] + half * m[5], m[0], m[5])
        }
        _ => {
            return Err(no_geo(
                "neither ModelPixelScale (33550) + ModelTiepoint (33922) nor ModelTransformation (34264); allowed: a georeferenced GeoTIFF".into(),
            ))
        }
    };
    if !(dx.is_finite() && dy.is_finite() && x0.is_finite() && y0.is_finite())
        || dx <= 0.0
        || dy == 0.0
    {
        return Err(no_geo(format!(
            "pixel size ({dx}, {dy}) and origin ({x0}, {y0}); allowed: finite, a positive x step and a non-zero y step"
        )));
    }
    Ok(Georef {
        crs,
        x0,
        y0,
        dx,
        dy,
    })
}

fn read_nodata<R: std::io::Read + Seek>(
    dec: &mut Decoder<R>,
    file: &str,
) -> Result<Option<f64>, DemError> {
    let v = dec
        .find_tag(Tag::Unknown(TAG_GDAL_NODATA))
        .map_err(tiff_err(file, "tag GDAL_NODATA (42113)"))?;
    let Some(v) = v else { return Ok(None) };
    let text = v
        .into_string()
        .map_err(tiff_err(file, "tag GDAL_NODATA (42113)"))?;
    let t = text.trim_matches(|c: char| c == '\0' || c.is_whitespace());
    if t.eq_ignore_ascii_case("nan") {
        return Ok(None); // NaN samples are voids anyway.
    }
    t.parse::<f64>().map(Some).map_err(|_| DemError::Format {
        file: file.to_string(),
        position: "tag GDAL_NODATA (42113)".into(),
        message: format!("{t:?} is not a number; allowed: the nodata value as text"),
    })
}

/// What [`write_geotiff_i16`] writes.
#[derive(Debug, Clone)]
pub struct GeoTiffSpec {
    /// CRS (written as GeoKeys).
    pub crs: Crs,
    /// x of the centre of pixel (0, 0).
    pub x0: f64,
    /// y of the centre of pixel (0, 0).
    pub y0: f64,
    /// Pixel size in x (> 0).
    pub dx: f64,
    /// Pixel size in y (> 0; rows run south).
    pub dy: f64,
    /// Nodata value, if any.
    pub nodata: Option<f64>,
}

/// Writes a single-band Int16 GeoTIFF (PixelIsArea, ModelPixelScale +
/// ModelTiepoint, Deflate) of `values` (row-major, row 0 north), rounding to
/// whole metres: for fixtures and tests.
pub fn write_geotiff_i16(
    path: &Path,
    spec: &GeoTiffSpec,
    ncols: usize,
    nrows: usize,
    values: &[i16],
) -> Result<(), String> {
    use tiff::encoder::{colortype, Compression, TiffEncoder};
    let f = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut enc = TiffEncoder::new(std::io::BufWriter::new(f))
        .map_err(|e| e.to_string())?
        .with_compression(Compression::Deflate(Default::default()));
    let mut img = enc
        .new_image::<colortype::GrayI16>(ncols as u32, nrows as u32)
        .map_err(|e| e.to_string())?;
    let e = img.encoder();
    e.write_tag(
        Tag::Unknown(TAG_MODEL_PIXEL_SCALE),
        &[spec.dx, spec.dy, 0.0][..],
    )
    .map_err(|e| e.to_string())?;
    e.write_tag(
        Tag::Unknown(TAG_MODEL_TIEPOINT),
        &[
            0.0,
            0.0,
            0.0,
            spec.x0 - 0.5 * spec.dx,
            spec.y0 + 0.5 * spec.dy,
            0.0,
        ][..],
    )
    .map_err(|e| e.to_string())?;
    let keys: Vec<u16> = match spec.crs {
        Crs::Wgs84Geographic => vec![
            1,
            1,
            0,
            3, //
            KEY_MODEL_TYPE,
            0,
            1,
            2, //
            KEY_RASTER_TYPE,
            0,
            1,
            1, //
            KEY_GEOGRAPHIC_TYPE,
            0,
            1,
            4326,
        ],
        Crs::Utm(z) => vec![
            1,
            1,
            0,
            3,
            KEY_MODEL_TYPE,
            0,
            1,
            1,
            KEY_RASTER_TYPE,
            0,
            1,
            1,
            KEY_PROJECTED_CS_TYPE,
            0,
            1,
            z.epsg() as u16,
        ],
    };
    e.write_tag(Tag::Unknown(TAG_GEO_KEY_DIRECTORY), &keys[..])
        .map_err(|e| e.to_string())?;
    if let Some(nd) = spec.nodata {
        e.write_tag(Tag::Unknown(TAG_GDAL_NODATA), &format!("{nd}")[..])
            .map_err(|e| e.to_string())?;
    }
    img.write_data(values).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_reads_back_a_geographic_dem() {
        let d = std::env::temp_dir().join(format!("solar-uav-gtiff-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("g.tif");
        let (nc, nr) = (5, 4);
        let mut v: Vec<i16> = (0..(nc * nr) as i16).map(|k| 100 + k).collect();
        v[7] = -32768;
        let spec = GeoTiffSpec {
            crs: Crs::Wgs84Geographic,
            x0: 11.0,
            y0: 47.03,
            dx: 0.01,
            dy: 0.01,
            nodata: Some(-32768.0),
        };
        write_geotiff_i16(&p, &spec, nc, nr, &v).unwrap();
        let r = read_geotiff(&p).unwrap();
        assert_eq!(r.crs, Crs::Wgs84Geographic);
        assert_eq!((r.ncols, r.nrows), (5, 4));
        assert!((r.x0 - 11.0).abs() < 1e-12 && (r.y0 - 47.03).abs() < 1e-12);
        assert!((r.dy + 0.01).abs() < 1e-15);
        assert_eq!(r.values[0], 100.0);
        assert!(r.values[7].is_nan());
        assert_eq!(r.values[19], 119.0);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// A UTM GeoTIFF georeferenced by ModelTransformation, PixelIsPoint, Float32
    /// samples; and the same with a rotation term, refused (tiles: the rasterio files).
    #[test]
    fn model_transformation_and_pixel_is_point() {
        use tiff::encoder::{colortype, TiffEncoder};
        let d = std::env::temp_dir().join(format!("solar-uav-gtiff-mt-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let write = |name: &str, rot: f64| {
            let p = d.join(name);
            let mut enc = TiffEncoder::new(std::fs::File::create(&p).unwrap()).unwrap();
            let mut img = enc.new_image::<colortype::Gray32Float>(3, 3).unwrap();
            let e = img.encoder();
            // x = 500000 + 30 col, y = 4100000 − 30 row at pixel centres (PixelIsPoint).
            e.write_tag(
                Tag::Unknown(TAG_MODEL_TRANSFORMATION),
                &[
                    30.0,
                    rot,
                    0.0,
                    500_000.0,
                    0.0,
                    -30.0,
                    0.0,
                    4_100_000.0,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    1.0,
                ][..],
            )
            .unwrap();
            e.write_tag(
                Tag::Unknown(TAG_GEO_KEY_DIRECTORY),
                &[
                    1u16, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 2, 3072, 0, 1, 32616,
                ][..],
            )
            .unwrap();
            img.write_data(&[1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, f32::NAN])
                .unwrap();
            p
        };
        let r = read_geotiff(&write("mt.tif", 0.0)).unwrap();
        assert_eq!(r.crs, Crs::from_epsg(32616).unwrap());
        assert_eq!(
            (r.x0, r.y0, r.dx, r.dy),
            (500_000.0, 4_100_000.0, 30.0, -30.0)
        );
        assert_eq!(r.sample(500_015.0, 4_099_985.0), Some(3.0)); // mean of 1, 2, 4, 5
        assert!(r.values[8].is_nan());
        let e = read_geotiff(&write("rot.tif", 0.5)).unwrap_err();
        assert!(e.to_string().contains("rotation"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
