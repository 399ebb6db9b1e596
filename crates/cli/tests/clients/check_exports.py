"""Checks the ground-station exports of one tour folder with real clients.

    python check_exports.py DIR/ALG

- tour.waypoints: pymavlink's mavwp.MAVWPLoader loads it (QGC WPL 110);
- tour.kml: fastkml validates it against the OGC KML 2.2 schema it ships,
  and parses it;
- tour.geojson: the geojson package validates it (RFC 7946 objects), plus a
  longitude/latitude range check of every position;
- tour.plan: the rules QGroundControl's loader enforces (below, with the
  QGroundControl source each rule comes from).

Prints one line per file and exits non-zero on the first failure.
"""

import json
import math
import pathlib
import sys


def fail(msg):
    print(f"FAIL {msg}")
    sys.exit(1)


def check_lon_lat(lon, lat, where):
    if not (isinstance(lon, (int, float)) and isinstance(lat, (int, float))):
        fail(f"{where}: non-numeric position {lon!r}, {lat!r}")
    if not (-180.0 <= lon <= 180.0 and -90.0 <= lat <= 90.0):
        fail(f"{where}: position out of range lon={lon} lat={lat}")


def check_waypoints(path):
    from pymavlink import mavwp

    lines = [l for l in path.read_text().splitlines() if l.strip()]
    if lines[0].strip() != "QGC WPL 110":
        fail(f"{path}: first line {lines[0]!r}")
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(path))
    if n != len(lines) - 1 or loader.count() != n:
        fail(f"{path}: MAVWPLoader loaded {n} items, the file has {len(lines) - 1}")
    for i in range(n):
        w = loader.wp(i)
        if w.seq != i or w.command != 16 or w.frame != 0:
            fail(f"{path}: item {i}: seq {w.seq} command {w.command} frame {w.frame}")
        check_lon_lat(w.y, w.x, f"{path} item {i}")
        if not math.isfinite(w.z):
            fail(f"{path}: item {i} altitude {w.z}")
    if loader.wp(0).current != 1:
        fail(f"{path}: row 0 (home) is not current")
    print(f"ok {path}: MAVWPLoader loaded {n} items (home + {n - 1} waypoints)")


def check_kml(path):
    from fastkml import kml, validator

    if validator.validate(file_to_validate=path) is not True:
        fail(f"{path}: fastkml's schema validation did not return True")
    doc = kml.KML.parse(path)
    placemarks = list(doc.features[0].features)
    line = placemarks[0].geometry
    if line.geom_type != "LineString":
        fail(f"{path}: first placemark is {line.geom_type}")
    for lon, lat, *alt in line.coords:
        check_lon_lat(lon, lat, str(path))
    text = path.read_text()
    if "<altitudeMode>absolute</altitudeMode>" not in text:
        fail(f"{path}: no absolute altitudeMode")
    print(f"ok {path}: valid KML 2.2 (fastkml schema), {len(placemarks)} placemarks, {len(line.coords)} line positions")


def check_geojson(path):
    import geojson

    with open(path) as f:
        obj = geojson.load(f)
    if not obj.is_valid:
        fail(f"{path}: geojson says invalid: {obj.errors()}")
    if obj["type"] != "FeatureCollection":
        fail(f"{path}: type {obj['type']}")
    count = 0
    for feat in obj["features"]:
        if "sea level" not in feat["properties"].get("altitude_reference", ""):
            fail(f"{path}: feature without altitude_reference above sea level")
        geom = feat["geometry"]
        coords = geom["coordinates"] if geom["type"] == "LineString" else [geom["coordinates"]]
        for c in coords:
            if len(c) != 3:
                fail(f"{path}: position {c} is not [lon, lat, alt]")
            check_lon_lat(c[0], c[1], str(path))
            count += 1
    print(f"ok {path}: valid GeoJSON, {len(obj['features'])} features, {count} positions in range")


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_plan(path):
    doc = json.loads(path.read_text())
    # JsonHelper::validateExternalQGCJSONFile (PlanMasterController::loadFromFile):
    # fileType string == "Plan", version number (1 supported), groundStation string.
    if doc.get("fileType") != "Plan":
        fail(f"{path}: fileType {doc.get('fileType')!r}")
    if not is_num(doc.get("version")) or doc["version"] != 1:
        fail(f"{path}: version {doc.get('version')!r}")
    if not isinstance(doc.get("groundStation"), str):
        fail(f"{path}: groundStation missing or not a string")
    # PlanMasterController: mission, geoFence, rallyPoints objects.
    for k in ("mission", "geoFence", "rallyPoints"):
        if not isinstance(doc.get(k), dict):
            fail(f"{path}: {k} missing or not an object")
    m = doc["mission"]
    # MissionController::load: version 2 -> _loadJsonMissionFileV2, whose root keys are
    # plannedHomePosition (array, required), items (array, required), firmwareType
    # (number, required), vehicleType, cruiseSpeed, hoverSpeed (numbers, optional).
    if m.get("version") != 2:
        fail(f"{path}: mission.version {m.get('version')!r}")
    for k, req in (("plannedHomePosition", True), ("items", True)):
        if not isinstance(m.get(k), list):
            fail(f"{path}: mission.{k} missing or not an array")
    if not is_num(m.get("firmwareType")):
        fail(f"{path}: mission.firmwareType missing or not a number")
    for k in ("vehicleType", "cruiseSpeed", "hoverSpeed"):
        if k in m and not is_num(m[k]):
            fail(f"{path}: mission.{k} not a number")
    if m.get("vehicleType") != 1:
        fail(f"{path}: mission.vehicleType {m.get('vehicleType')!r}, expected 1 (fixed wing)")
    # JsonHelper::loadGeoCoordinate (altitude required): [lat, lon, alt] numbers.
    home = m["plannedHomePosition"]
    if len(home) != 3 or not all(is_num(v) for v in home):
        fail(f"{path}: plannedHomePosition {home!r}")
    check_lon_lat(home[1], home[0], f"{path} plannedHomePosition")
    # SimpleMissionItem::load / MissionCommandItem::load (v2): type "SimpleItem",
    # autoContinue bool, command number, doJumpId number, frame number, params array of 7
    # numbers or nulls (NaN), lat/lon in params[4], params[5].
    seen = set()
    for i, it in enumerate(m["items"]):
        where = f"{path} items[{i}]"
        if it.get("type") != "SimpleItem":
            fail(f"{where}: type {it.get('type')!r}")
        if not isinstance(it.get("autoContinue"), bool):
            fail(f"{where}: autoContinue not a bool")
        for k in ("command", "doJumpId", "frame"):
            if not is_num(it.get(k)):
                fail(f"{where}: {k} missing or not a number")
        if it["command"] != 16 or it["frame"] != 0:
            fail(f"{where}: command {it['command']} frame {it['frame']}")
        if it["doJumpId"] in seen:
            fail(f"{where}: doJumpId {it['doJumpId']} repeated")
        seen.add(it["doJumpId"])
        p = it.get("params")
        if not isinstance(p, list) or len(p) != 7:
            fail(f"{where}: params {p!r} is not an array of 7")
        if not all(v is None or is_num(v) for v in p):
            fail(f"{where}: params {p!r} has a non-number")
        check_lon_lat(p[5], p[4], where)
    # GeoFenceController::load (version 2: circles, polygons arrays) and
    # RallyPointController::load (version 2: points array).
    gf, rp = doc["geoFence"], doc["rallyPoints"]
    if gf.get("version") != 2 or not isinstance(gf.get("circles"), list) or not isinstance(gf.get("polygons"), list):
        fail(f"{path}: geoFence {gf!r}")
    if rp.get("version") != 2 or not isinstance(rp.get("points"), list):
        fail(f"{path}: rallyPoints {rp!r}")
    print(f"ok {path}: QGroundControl plan rules hold for {len(m['items'])} items")


def main():
    d = pathlib.Path(sys.argv[1])
    check_waypoints(d / "tour.waypoints")
    check_kml(d / "tour.kml")
    check_geojson(d / "tour.geojson")
    check_plan(d / "tour.plan")


if __name__ == "__main__":
    main()
