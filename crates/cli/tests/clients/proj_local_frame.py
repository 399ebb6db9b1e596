"""Converts latitudes and longitudes to the planner's local frame with PROJ
(through rasterio), independently of the Rust conversion.

    python proj_local_frame.py LAT0 LON0 IN_CSV OUT_CSV

IN_CSV has one `lat,lon` [deg] per line; OUT_CSV gets `x,y` [m] on the same
lines: the east and north coordinates of the ellipsoid point (height 0) in the
tangent plane at (LAT0, LON0), PROJ's ellipsoidal orthographic projection
(`+proj=ortho +ellps=WGS84`), which is that tangent-plane projection (it
gives the geodesy tests' reference points, from PROJ's `topocentric`
conversion of the ECEF point, to their printed 0.1 mm).
"""

import sys

import numpy as np
from rasterio.crs import CRS
from rasterio.warp import transform


def main():
    lat0, lon0, src, dst = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3], sys.argv[4]
    pts = np.loadtxt(src, delimiter=",", ndmin=2)
    crs = CRS.from_proj4(f"+proj=ortho +lat_0={lat0!r} +lon_0={lon0!r} +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs")
    xs, ys = transform("EPSG:4326", crs, pts[:, 1].tolist(), pts[:, 0].tolist())
    np.savetxt(dst, np.column_stack([xs, ys]), delimiter=",", fmt="%.6f")
    print(f"converted {len(xs)} points")


if __name__ == "__main__":
    main()
