"""Converts matplotlib's sample DEM `jacksboro_fault_dem.npz` into the
committed fixture `jacksboro_dem.tif` (GeoTIFF, EPSG:4326, Int16, Deflate).

Source: the PyPI package matplotlib 3.11.2, file
matplotlib/mpl-data/sample_data/jacksboro_fault_dem.npz (matplotlib licence,
a PSF-style licence: https://matplotlib.org/stable/project/license.html; the
heights are 3-arc-second SRTM-class elevations around the Jacksboro fault,
Tennessee, as matplotlib's hillshading example uses them). The npz holds
`elevation` (344 x 403 Int16, metres), `dx`, `dy` (0.000833 deg = 3"),
`xmin`, `xmax` (the west and east edges of the cells) and `ymin`, `ymax`
(36.7329 and 36.4463: the north and the south edge, under swapped names).
Row 0 is the northern row, as matplotlib's own example shows it
(`imshow`, origin upper, light from the north-west).

Command (with the venv .ci/run makes, plus matplotlib for the data):

    pip download --no-deps -d /tmp/mpl matplotlib==3.11.2
    unzip -o /tmp/mpl/matplotlib-3.11.2-*.whl 'matplotlib/mpl-data/sample_data/jacksboro_fault_dem.npz' -d /tmp/mpl
    .ci/venv/bin/python examples/jacksboro/convert_dem.py \
        /tmp/mpl/matplotlib/mpl-data/sample_data/jacksboro_fault_dem.npz examples/jacksboro/jacksboro_dem.tif
"""

import sys

import numpy as np
import rasterio
from rasterio.transform import from_origin

src, dst = sys.argv[1], sys.argv[2]
d = np.load(src)
z = d["elevation"].astype(np.int16)
west, east = float(d["xmin"]), float(d["xmax"])
north, south = max(float(d["ymin"]), float(d["ymax"])), min(float(d["ymin"]), float(d["ymax"]))
rows, cols = z.shape
dx = (east - west) / cols
dy = (north - south) / rows
assert abs(dx - float(d["dx"])) < 1e-9 and abs(dy - float(d["dy"])) < 1e-9, (dx, dy)
with rasterio.open(
    dst,
    "w",
    driver="GTiff",
    width=cols,
    height=rows,
    count=1,
    dtype="int16",
    crs="EPSG:4326",
    transform=from_origin(west, north, dx, dy),
    nodata=-32768,
    compress="deflate",
) as out:
    out.write(z, 1)
print(f"{dst}: {cols} x {rows}, west {west}, north {north}, cells {dx} x {dy} deg, heights {z.min()}..{z.max()} m")
