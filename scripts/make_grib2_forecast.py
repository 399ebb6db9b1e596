#!/usr/bin/env python3
"""Writes a small GRIB2 forecast with ecCodes (the `eccodes` package of .ci/requirements.txt),
from its bundled samples, for the tests of the GRIB2 reader (crates/world/tests/grib2.rs).

    make_grib2_forecast.py OUT.grib2 [--kind wind|clouds] [options] [--json OUT.json]
                           [--query LAT,LON,ALT_M,UNIX_S ...]

The grid is regular latitude/longitude (template 3.0, from the sample `regular_ll_pl_grib2`)
from --south to --north and --west to --east every --step-deg degrees, rows written north to
south as ECMWF and GFS do (--scan south-to-north for the other order, --lon-0-360 for longitudes
written in 0..360). The reference time is --date/--time, the forecast steps --steps [h]. Values
are numpy expressions of `lat`, `lon` [deg], `lev` (the level: hPa, or m) and `step` [h]:

    wind (level type --level-type: isobaric (100), above-sea (102), above-ground (103)):
        --u, --v [m/s], --gh (isobaric levels' geopotential height [gpm]),
        --orog (the surface's height [m], written for above-ground levels)
    clouds: --base, --top (HGT at level types 2 and 3 [gpm]), --tcc (TCDC [%], level type 1),
        --clear (where there is no cloud: base and top are missing values there)
    --missing (where u is a missing value, for the reader's refusal; nowhere by default)

Every message uses --packing (grid_simple by default) with --bits bits per value (16). --only
keeps some of the parameters (u, v, gh, orog, base, top, tcc, t; `t` is temperature, 0/0/0,
a parameter the reader does not use), --omit PARAM@LEVEL@STEP drops one message, --sample
writes the wind on another sample's grid as it is (e.g. polar_stereographic_pl_grib2).

--json writes what ecCodes decodes back from the file: for every message its keys, its
binaryScaleFactor/decimalScaleFactor (the precision of simple packing: values are
R + k·2^E / 10^D, so within 2^E / 10^D / 2 of the values given), latitudes, longitudes and
values; and for each --query, the wind (or cloud) there computed independently with numpy
from those decoded values: bilinear in latitude/longitude, linear in altitude between the
levels' interpolated heights (held beyond), linear in time.
"""

import argparse
import calendar
import json
import sys

import numpy as np
import eccodes as ec

DEFAULTS = {
    "u": "3 + 2*(lat-45) - 1.5*(lon-7) + 0.8*(lat-45)*(lon-7) + 0.02*(850-lev) + 0.5*step",
    "v": "-2 + 1.2*(lon-7) + 0.5*(lat-45)**2 + 0.015*(850-lev) - 0.3*step",
    "gh": "44330*(1-(lev/1013.25)**0.1903) + 20*(lat-45) + 10*(lon-7) + 5*step",
    "orog": "800 + 300*np.sin(lat*3) + 200*np.cos(lon*2)",
    "t": "280 + 0*lat",
    "base": "1500 + 200*(lat-45) + 100*step + 0*lon",
    "top": "2300 + 200*(lat-45) + 100*(lon-7) + 100*step",
    "tcc": "np.clip(60 + 40*(lon-7) - 10*step + 0*lat, 0, 100)",
    "clear": "lat > 45.6",
    "missing": "lat < -100",
}

# (discipline, category, number) of each parameter.
CODES = {
    "u": (0, 2, 2),
    "v": (0, 2, 3),
    "gh": (0, 3, 5),
    "orog": (0, 3, 5),
    "t": (0, 0, 0),
    "base": (0, 3, 5),
    "top": (0, 3, 5),
    "tcc": (0, 6, 1),
}

LEVEL_TYPES = {"isobaric": 100, "above-sea": 102, "above-ground": 103}


def evaluate(expr, lat, lon, lev, step):
    env = {"np": np, "lat": lat, "lon": lon, "lev": float(lev), "step": float(step)}
    return np.asarray(eval(expr, env), dtype=float) * np.ones_like(lat)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out")
    p.add_argument("--kind", choices=["wind", "clouds"], default="wind")
    p.add_argument("--south", type=float, default=44.0)
    p.add_argument("--north", type=float, default=46.0)
    p.add_argument("--west", type=float, default=6.0)
    p.add_argument("--east", type=float, default=8.0)
    p.add_argument("--step-deg", type=float, default=0.5)
    p.add_argument("--scan", choices=["north-to-south", "south-to-north"], default="north-to-south")
    p.add_argument("--lon-0-360", action="store_true")
    p.add_argument("--date", type=int, default=20260701)
    p.add_argument("--time", type=int, default=900, help="HHMM")
    p.add_argument("--steps", default="0,3,6")
    p.add_argument("--level-type", choices=sorted(LEVEL_TYPES), default="isobaric")
    p.add_argument("--levels", default="850,700,500")
    p.add_argument("--packing", default="grid_simple")
    p.add_argument("--bits", type=int, default=16)
    for name in DEFAULTS:
        p.add_argument("--" + name, default=DEFAULTS[name])
    p.add_argument("--only", default=None)
    p.add_argument("--omit", action="append", default=[])
    p.add_argument("--sample", default=None)
    p.add_argument("--json", default=None)
    p.add_argument("--query", action="append", default=[])
    a = p.parse_args()

    steps = [int(s) for s in a.steps.split(",")]
    levels = [float(s) for s in a.levels.split(",")]
    if a.kind == "wind":
        params = ["u", "v"] + (["gh"] if a.level_type == "isobaric" else []) + (
            ["orog"] if a.level_type == "above-ground" else [])
    else:
        params = ["base", "top", "tcc"]
    if a.only is not None:
        params = [s for s in a.only.split(",") if s]

    nlat = int(round((a.north - a.south) / a.step_deg)) + 1
    nlon = int(round((a.east - a.west) / a.step_deg)) + 1
    lats = np.linspace(a.north, a.south, nlat) if a.scan == "north-to-south" else np.linspace(a.south, a.north, nlat)
    lons = np.linspace(a.west, a.east, nlon)
    lat2, lon2 = np.meshgrid(lats, lons, indexing="ij")  # rows in scanning order
    clear = evaluate(a.clear, lat2, lon2, 0, 0).astype(bool) if a.kind == "clouds" else None

    def first_last_lon(v):
        return v % 360.0 if a.lon_0_360 else v

    written = []
    with open(a.out, "wb") as out:
        for step in steps:
            for name in params:
                per_level = name in ("u", "v", "gh", "t") and a.kind == "wind"
                for lev in (levels if per_level else [None]):
                    tag = f"{name}@{'' if lev is None else f'{lev:g}'}@{step}"
                    if tag in a.omit or f"{name}@@{step}" in a.omit:
                        continue
                    sample = a.sample or "regular_ll_pl_grib2"
                    h = ec.codes_grib_new_from_samples(sample)
                    ec.codes_set(h, "dataDate", a.date)
                    ec.codes_set(h, "dataTime", a.time)
                    d, c, n = CODES[name]
                    ec.codes_set(h, "discipline", d)
                    ec.codes_set(h, "parameterCategory", c)
                    ec.codes_set(h, "parameterNumber", n)
                    ec.codes_set(h, "indicatorOfUnitOfTimeRange", 1)
                    ec.codes_set(h, "forecastTime", step)
                    if name in ("base", "top", "tcc", "orog"):
                        kind = {"base": 2, "top": 3, "tcc": 1, "orog": 1}[name]
                        ec.codes_set(h, "typeOfFirstFixedSurface", kind)
                        ec.codes_set_missing(h, "scaleFactorOfFirstFixedSurface")
                        ec.codes_set_missing(h, "scaledValueOfFirstFixedSurface")
                        lev_value = 0.0
                    else:
                        kind = LEVEL_TYPES[a.level_type]
                        ec.codes_set(h, "typeOfFirstFixedSurface", kind)
                        ec.codes_set(h, "scaleFactorOfFirstFixedSurface", 0)
                        scaled = int(round(lev * 100)) if kind == 100 else int(round(lev))
                        ec.codes_set(h, "scaledValueOfFirstFixedSurface", scaled)
                        lev_value = lev
                    ec.codes_set(h, "typeOfSecondFixedSurface", 255)
                    if a.sample is None:
                        ec.codes_set(h, "Ni", nlon)
                        ec.codes_set(h, "Nj", nlat)
                        ec.codes_set(h, "jScansPositively", 1 if a.scan == "south-to-north" else 0)
                        ec.codes_set(h, "latitudeOfFirstGridPointInDegrees", float(lats[0]))
                        ec.codes_set(h, "latitudeOfLastGridPointInDegrees", float(lats[-1]))
                        ec.codes_set(h, "longitudeOfFirstGridPointInDegrees", first_last_lon(float(lons[0])))
                        ec.codes_set(h, "longitudeOfLastGridPointInDegrees", first_last_lon(float(lons[-1])))
                        ec.codes_set(h, "iDirectionIncrementInDegrees", a.step_deg)
                        ec.codes_set(h, "jDirectionIncrementInDegrees", a.step_deg)
                        la, lo = lat2, lon2
                    else:
                        la = ec.codes_get_array(h, "latitudes")
                        lo = ec.codes_get_array(h, "longitudes")
                    values = evaluate(getattr(a, name), la, lo, lev_value, step)
                    if name in ("base", "top") and clear is not None and a.sample is None:
                        ec.codes_set(h, "bitmapPresent", 1)
                        values = np.where(clear, 9999.0, values)
                        ec.codes_set(h, "missingValue", 9999.0)
                    missing = evaluate(a.missing, la, lo, 0, 0).astype(bool)
                    if name == "u" and missing.any():
                        ec.codes_set(h, "bitmapPresent", 1)
                        values = np.where(missing, 9999.0, values)
                        ec.codes_set(h, "missingValue", 9999.0)
                    ec.codes_set(h, "bitsPerValue", a.bits)
                    ec.codes_set(h, "packingType", a.packing)
                    ec.codes_set_values(h, values.ravel())
                    ec.codes_write(h, out)
                    ec.codes_release(h)
                    written.append([None if v == 9999.0 else float(v) for v in values.ravel()])

    if a.json:
        write_json(a, written)


def read_back(path):
    """Every message of the file as ecCodes decodes it."""
    msgs = []
    with open(path, "rb") as f:
        while True:
            h = ec.codes_grib_new_from_file(f)
            if h is None:
                break
            m = {k: ec.codes_get(h, k, ktype=int) for k in (
                "discipline", "parameterCategory", "parameterNumber", "typeOfFirstFixedSurface",
                "dataDate", "dataTime", "forecastTime", "bitsPerValue", "binaryScaleFactor",
                "decimalScaleFactor")}
            m.update({k: ec.codes_get(h, k) for k in ("packingType", "gridType")})
            m["level"] = ec.codes_get_double(h, "level") if ec.codes_is_defined(h, "level") else 0.0
            if m["typeOfFirstFixedSurface"] == 100:
                m["level"] = float(ec.codes_get(h, "scaledValueOfFirstFixedSurface"))  # Pa
            d = str(m["dataDate"])
            t = int(m["dataTime"])
            ref = calendar.timegm((int(d[:4]), int(d[4:6]), int(d[6:]), t // 100, t % 100, 0))
            m["valid_unix_s"] = ref + 3600 * int(m["forecastTime"])
            if m["gridType"] == "regular_ll":
                vals = ec.codes_get_values(h)
                if ec.codes_get(h, "bitmapPresent"):
                    miss = ec.codes_get_double(h, "missingValue")
                    vals = np.where(vals == miss, np.nan, vals)
                m["latitudes"] = ec.codes_get_array(h, "latitudes").tolist()
                m["longitudes"] = ec.codes_get_array(h, "longitudes").tolist()
                m["values"] = [None if np.isnan(v) else float(v) for v in vals]
            msgs.append(m)
            ec.codes_release(h)
    return msgs


def field2d(m):
    """(unique latitudes increasing, unique longitudes increasing in -180..180, values[lat, lon])."""
    lat = np.array(m["latitudes"])
    lon = (np.array(m["longitudes"]) + 180.0) % 360.0 - 180.0
    val = np.array([np.nan if v is None else v for v in m["values"]])
    ulat, ulon = np.unique(lat), np.unique(lon)
    grid = np.full((len(ulat), len(ulon)), np.nan)
    grid[np.searchsorted(ulat, lat), np.searchsorted(ulon, lon)] = val
    return ulat, ulon, grid


def bilinear(m, lat, lon):
    ulat, ulon, g = field2d(m)
    i = int(np.clip(np.searchsorted(ulat, lat, side="right") - 1, 0, len(ulat) - 2))
    j = int(np.clip(np.searchsorted(ulon, lon, side="right") - 1, 0, len(ulon) - 2))
    ty = np.clip((lat - ulat[i]) / (ulat[i + 1] - ulat[i]), 0, 1)
    tx = np.clip((lon - ulon[j]) / (ulon[j + 1] - ulon[j]), 0, 1)
    c = g[i:i + 2, j:j + 2]
    w = np.array([[(1 - ty) * (1 - tx), (1 - ty) * tx], [ty * (1 - tx), ty * tx]])
    return c, w


def wind_at(msgs, lat, lon, alt, t):
    def key(m):
        return (m["discipline"], m["parameterCategory"], m["parameterNumber"], m["typeOfFirstFixedSurface"])

    times = sorted({m["valid_unix_s"] for m in msgs if key(m)[:3] == (0, 2, 2)})
    ground = [m for m in msgs if key(m) == (0, 3, 5, 1)]

    def at_time(vt):
        col = []
        for mu in msgs:
            if key(mu)[:3] != (0, 2, 2) or mu["valid_unix_s"] != vt:
                continue
            same = lambda m, p: key(m)[:3] == p and m["typeOfFirstFixedSurface"] == mu["typeOfFirstFixedSurface"] \
                and m["level"] == mu["level"] and m["valid_unix_s"] == vt
            mv = next(m for m in msgs if same(m, (0, 2, 3)))
            cu, w = bilinear(mu, lat, lon)
            cv, _ = bilinear(mv, lat, lon)
            kind = mu["typeOfFirstFixedSurface"]
            if kind == 100:
                ch, _ = bilinear(next(m for m in msgs if same(m, (0, 3, 5))), lat, lon)
                hh = float((ch * w).sum())
            elif kind == 103:
                cg, _ = bilinear(min(ground, key=lambda m: m["valid_unix_s"]), lat, lon)
                hh = float((cg * w).sum()) + mu["level"]
            else:
                hh = mu["level"]
            col.append((hh, float((cu * w).sum()), float((cv * w).sum())))
        col.sort()
        hs = np.array([c[0] for c in col])
        return np.array([np.interp(alt, hs, [c[1] for c in col]), np.interp(alt, hs, [c[2] for c in col])])

    tt = min(max(t, times[0]), times[-1])
    k = max(0, min(int(np.searchsorted(times, tt, side="right")) - 1, len(times) - 2)) if len(times) > 1 else 0
    if len(times) == 1:
        return at_time(times[0]).tolist()
    f = (tt - times[k]) / (times[k + 1] - times[k])
    return ((1 - f) * at_time(times[k]) + f * at_time(times[k + 1])).tolist()


def write_json(a, written):
    msgs = read_back(a.out)
    for m, w in zip(msgs, written):
        m["written"] = w
    doc = {"messages": msgs, "queries": []}
    for q in a.query:
        lat, lon, alt, t = (float(x) for x in q.split(","))
        if a.kind == "wind":
            doc["queries"].append({"lat": lat, "lon": lon, "alt_m": alt, "unix_s": t,
                                   "east_north_m_s": wind_at(msgs, lat, lon, alt, t)})
    with open(a.json, "w") as f:
        json.dump(doc, f)


if __name__ == "__main__":
    sys.exit(main())
