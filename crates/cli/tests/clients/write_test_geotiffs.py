"""Writes GeoTIFF DEMs with rasterio (GDAL) for the reader tests.

    python write_test_geotiffs.py OUTDIR          # the four reader files below
    python write_test_geotiffs.py OUTDIR coarse   # coarse_geo.tif (below)
    python write_test_geotiffs.py OUTDIR nodata   # utm_nodata.tif, utm_full.tif, utm_hole.tif (below)

Heights are the analytic surface h(lat, lon) below, sampled at each pixel
centre (for the UTM files at the pixel centre's latitude and longitude, from
rasterio.warp.transform, i.e. PROJ): the Rust test samples the same surface
into an SRTM tile and an ESRI grid and compares all of them at the same
geographic points.

Files (all single band, region lat 47.30..47.70, lon 11.30..11.70):
  geo_int16.tif      EPSG:4326, Int16, strips, Deflate + horizontal predictor, nodata -32768
  geo_float64.tif    EPSG:4326, Float64, strips, uncompressed
  utm_float32.tif    EPSG:32632, Float32, 256 x 256 tiles, LZW + floating-point predictor, nodata -9999
  utm_int32.tif      EPSG:32632, Int32, 128 x 128 tiles, Deflate

With `coarse`:
  coarse_geo.tif     EPSG:4326, Float32, 0.02 deg pixels (1.5 km x 2.2 km at 47 N),
                     100 x 80 pixels, lon 10.0..12.0, lat 46.3..47.9, heights
                     h_coarse(lat, lon) at the pixel centres: isolated summits
                     18 x 15 pixels apart

With `nodata`: the geographic surface h over lat 47.30..47.70, lon 11.30..11.70
(geo_float64.tif's samples) warped by rasterio.warp.reproject (bilinear) onto
UTM 32N, 100 m pixels over that region's UTM bounding box widened by 2 km to
the west and south, Float32, nodata -9999:
  utm_nodata.tif     nodata outside the warped data (the strips to the west and
                     south and the warp's corners), all reaching the edge
  utm_full.tif       the same pixels, with h at the pixel centre wherever
                     utm_nodata.tif has nodata (so its data pixels are the same)
  utm_hole.tif       utm_nodata.tif with a 3 x 3 hole of nodata in the middle
"""

import math
import pathlib
import sys

import numpy as np
import rasterio
from rasterio.transform import from_origin
from rasterio.warp import transform as warp


def h(lat, lon):
    return (
        1000.0
        + 400.0 * np.sin(2 * math.pi * (lon - 11.0) / 0.2) * np.cos(2 * math.pi * (lat - 47.0) / 0.15)
        + 200.0 * (lat - 47.0)
    )


def write(path, z, crs, transform, dtype, **kw):
    with rasterio.open(
        path, "w", driver="GTiff", width=z.shape[1], height=z.shape[0], count=1,
        dtype=dtype, crs=crs, transform=transform, **kw,
    ) as out:
        out.write(z.astype(dtype), 1)


def h_coarse(lat, lon):
    return (
        1200.0
        + 700.0 * np.sin(2 * math.pi * (lon - 10.0) / 0.36) * np.cos(2 * math.pi * (lat - 46.3) / 0.3)
        + 100.0 * (lat - 46.3)
    )


def write_coarse(out):
    step = 0.02
    cols, rows = 100, 80
    lons = 10.0 + (np.arange(cols) + 0.5) * step
    lats = 47.9 - (np.arange(rows) + 0.5) * step
    lon_g, lat_g = np.meshgrid(lons, lats)
    write(out / "coarse_geo.tif", h_coarse(lat_g, lon_g), "EPSG:4326", from_origin(10.0, 47.9, step, step), "float32")
    print(f"wrote coarse_geo.tif to {out}")


def write_nodata(out):
    from rasterio.warp import Resampling, reproject

    step = 0.001
    n = 400
    lons = 11.30 + (np.arange(n) + 0.5) * step
    lats = 47.70 - (np.arange(n) + 0.5) * step
    lon_g, lat_g = np.meshgrid(lons, lats)
    src = h(lat_g, lon_g)
    src_t = from_origin(11.30, 47.70, step, step)
    xs, ys = warp("EPSG:4326", "EPSG:32632", [11.30, 11.70, 11.30, 11.70], [47.30, 47.30, 47.70, 47.70])
    px = 100.0
    west, east = min(xs) - 2000.0, max(xs)
    south, north = min(ys) - 2000.0, max(ys)
    cols = int((east - west) // px)
    rows = int((north - south) // px)
    dst_t = from_origin(west, north, px, px)
    dst = np.full((rows, cols), -9999.0, dtype="float64")
    reproject(
        src, dst, src_transform=src_t, src_crs="EPSG:4326", dst_transform=dst_t, dst_crs="EPSG:32632",
        resampling=Resampling.bilinear, src_nodata=-9999.0, dst_nodata=-9999.0,
    )
    write(out / "utm_nodata.tif", dst, "EPSG:32632", dst_t, "float32", nodata=-9999)
    ex = west + (np.arange(cols) + 0.5) * px
    ny = north - (np.arange(rows) + 0.5) * px
    e_g, n_g = np.meshgrid(ex, ny)
    lon_u, lat_u = warp("EPSG:32632", "EPSG:4326", e_g.ravel(), n_g.ravel())
    full = np.where(dst == -9999.0, h(np.array(lat_u), np.array(lon_u)).reshape(rows, cols), dst)
    write(out / "utm_full.tif", full, "EPSG:32632", dst_t, "float32", nodata=-9999)
    hole = dst.copy()
    hole[rows // 2 - 1 : rows // 2 + 2, cols // 2 - 1 : cols // 2 + 2] = -9999.0
    write(out / "utm_hole.tif", hole, "EPSG:32632", dst_t, "float32", nodata=-9999)
    print(f"wrote utm_nodata.tif, utm_full.tif, utm_hole.tif ({cols} x {rows}, {int((dst == -9999.0).sum())} nodata) to {out}")


def main():
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    if sys.argv[2:] == ["coarse"]:
        write_coarse(out)
        return
    if sys.argv[2:] == ["nodata"]:
        write_nodata(out)
        return
    # Geographic: 0.001 deg pixels, west 11.30, north 47.70 (pixel corners).
    step = 0.001
    n = 400
    lons = 11.30 + (np.arange(n) + 0.5) * step
    lats = 47.70 - (np.arange(n) + 0.5) * step
    lon_g, lat_g = np.meshgrid(lons, lats)
    zg = h(lat_g, lon_g)
    t = from_origin(11.30, 47.70, step, step)
    write(out / "geo_int16.tif", np.round(zg), "EPSG:4326", t, "int16", nodata=-32768, compress="deflate", predictor=2)
    write(out / "geo_float64.tif", zg, "EPSG:4326", t, "float64")
    # UTM zone 32N: 50 m pixels over the region's UTM bounding box, inside the region.
    xs, ys = warp("EPSG:4326", "EPSG:32632", [11.30, 11.70, 11.30, 11.70], [47.30, 47.30, 47.70, 47.70])
    west, east = min(xs), max(xs)
    south, north = min(ys), max(ys)
    px = 50.0
    cols = int((east - west) // px)
    rows = int((north - south) // px)
    ex = west + (np.arange(cols) + 0.5) * px
    ny = north - (np.arange(rows) + 0.5) * px
    e_g, n_g = np.meshgrid(ex, ny)
    lon_u, lat_u = warp("EPSG:32632", "EPSG:4326", e_g.ravel(), n_g.ravel())
    zu = h(np.array(lat_u), np.array(lon_u)).reshape(rows, cols)
    tu = from_origin(west, north, px, px)
    write(out / "utm_float32.tif", zu, "EPSG:32632", tu, "float32", nodata=-9999,
          tiled=True, blockxsize=256, blockysize=256, compress="lzw", predictor=3)
    write(out / "utm_int32.tif", np.round(zu), "EPSG:32632", tu, "int32",
          tiled=True, blockxsize=128, blockysize=128, compress="deflate")
    print(f"wrote 4 GeoTIFFs to {out}")


if __name__ == "__main__":
    main()
