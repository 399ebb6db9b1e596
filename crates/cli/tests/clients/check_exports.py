"""Checks the ground-station exports of one tour folder with real clients.

    python check_exports.py DIR/ALG [--end loiter|rtl] [--max-items N] [--csv]

- tour.waypoints: pymavlink's mavwp.MAVWPLoader loads it (QGC WPL 110);
- tour.kml: fastkml validates it against the OGC KML 2.2 schema it ships,
  and parses it;
- tour.geojson: the geojson package validates it (RFC 7946 objects), plus a
  longitude/latitude range check of every position;
- tour.plan: the rules QGroundControl's loader enforces (below, with the
  QGroundControl source each rule comes from).

Beyond the formats, what the files say is checked against DIR/summary.json
(the scenario as planned), read here independently of the exporter:

- the mission items of .waypoints (read back by mavwp) and .plan agree item
  by item: NAV_TAKEOFF (22) at the depot to the start altitude with pitch
  theta_max, DO_CHANGE_SPEED (178) with airspeed type 0, the scenario's V
  and throttle -1, NAV_WAYPOINTs (16), and the end: NAV_LOITER_UNLIM (17)
  over the depot at the final altitude with the turn radius at the bank
  limit (--end loiter, the default), or NAV_RETURN_TO_LAUNCH (20) (--end rtl);
- the site visits the .plan lists (solarUav.visits) are NAV_WAYPOINTs of
  both files, one per goal (the sites in order, then the depot) at its
  entry time, with the site names exactly as summary.json has them; the
  KML (read by lxml too, which keeps the ends of a text that fastkml strips)
  and GeoJSON visit placemarks and site placemarks carry the same names;
- the KML's ExtendedData and TimeSpan and the GeoJSON tour's properties
  hold the method, the start time, the airspeed and the bank limit;
- a tour whose scenario has terrain.source = "synthetic" carries the
  notice in the .plan (top-level "notice"), the KML (description and
  ExtendedData) and the GeoJSON (every feature); any other carries none;
- the weather: a tour planned in a wind or under a cloud forecast (a
  scenario whose wind.model is not "none" or whose clouds.source is
  "grib2") names its wind model with its parameters (constant: speed_m_s
  and from_deg; layers: their count and lowest and highest altitude;
  grib2: the file names) and its cloud source (layer: z_low_m and z_up_m;
  grib2: the file names) in the KML's ExtendedData (wind_model, wind_...,
  clouds_source, clouds_...), the GeoJSON tour's properties and the .plan's
  solarUav (weather.wind, weather.clouds), and the KML's description ends
  with the weather; any other tour says nothing of the weather;
- --max-items N: the mission has at most N items;
- --csv: every CSV under DIR, read with Python's csv module: no text cell
  (one that is not a number) starts with =, +, -, @, a tab or a carriage
  return (OWASP CSV injection), and a cell holding a site name holds it
  exactly (prefixed with ' where it would start with one of those).

Prints one line per file and exits non-zero on the first failure.
"""

import argparse
import csv
import datetime
import json
import math
import pathlib
import sys

STANDARD_GRAVITY = 9.80665
NOTICE_START = "NOT A REAL PLACE"


def fail(msg):
    print(f"FAIL {msg}")
    sys.exit(1)


def check_lon_lat(lon, lat, where):
    if not (isinstance(lon, (int, float)) and isinstance(lat, (int, float))):
        fail(f"{where}: non-numeric position {lon!r}, {lat!r}")
    if not (-180.0 <= lon <= 180.0 and -90.0 <= lat <= 90.0):
        fail(f"{where}: position out of range lon={lon} lat={lat}")


def close(a, b, tol=1e-6):
    return a is not None and b is not None and abs(a - b) <= tol


class Expected:
    """What the files must say, from DIR/summary.json and the flags."""

    def __init__(self, tour_dir, args):
        summary = json.loads((tour_dir.parent / "summary.json").read_text())
        sc = summary["scenario"]
        self.method = tour_dir.name
        self.speed = sc["aircraft"]["speed_m_s"]
        self.bank = sc["aircraft"]["bank_max_deg"]
        self.theta = sc["aircraft"].get("theta_max_deg", 10.0)
        self.synthetic = sc["terrain"]["source"] == "synthetic"
        offset = datetime.timedelta(hours=sc["place"]["utc_offset_h"])
        start = datetime.datetime.fromisoformat(sc["time"]["start_local"])
        self.start_time = start.replace(tzinfo=datetime.timezone(offset)).isoformat()
        self.site_names = [s["name"] for s in summary["sites"]]
        self.goal_names = self.site_names + ["the depot"]
        self.entry_times = summary["algorithms"][self.method]["site_entry_times_s"]
        self.end = args.end
        self.max_items = args.max_items
        radius = self.speed**2 / (STANDARD_GRAVITY * math.tan(math.radians(self.bank)))
        self.loiter_radius = math.ceil(radius)
        self.weather = expected_weather(sc)


def file_names(paths):
    return [p.replace("\\", "/").rsplit("/", 1)[-1] for p in paths]


def expected_weather(sc):
    """The wind and clouds entries the exports must hold, from the scenario; None in still
    air under the flat layer (then they must hold none)."""
    wind = sc.get("wind", {})
    clouds = sc["clouds"]
    model = wind.get("model", "none")
    source = clouds.get("source", "layer")
    if model == "none" and source == "layer":
        return None
    w = {"model": model}
    if model == "constant":
        w["speed_m_s"] = wind["speed_m_s"]
        w["from_deg"] = wind["from_deg"]
    elif model == "layers":
        alts = [l["altitude_m"] for l in wind["layers"]]
        w["layers"] = len(alts)
        w["altitude_min_m"] = min(alts)
        w["altitude_max_m"] = max(alts)
    elif model == "grib2":
        w["files"] = file_names(wind["paths"])
    c = {"source": source, "enabled": clouds["enabled"]}
    if source == "layer":
        c["z_low_m"] = clouds["z_low_m"]
        c["z_up_m"] = clouds["z_up_m"]
    else:
        c["files"] = file_names(clouds["paths"])
    return {"wind": w, "clouds": c}


def same_value(got, want):
    """A JSON value (or a KML text, when got is a str and want is not) equal to want."""
    if isinstance(got, str) and not isinstance(want, str):
        if isinstance(want, bool):
            return got == ("true" if want else "false")
        if isinstance(want, list):
            return got == ", ".join(want)
        try:
            return float(got) == float(want)
        except ValueError:
            return False
    if isinstance(want, bool) or isinstance(got, bool):
        return got is want
    if isinstance(want, (int, float)):
        return is_num(got) and float(got) == float(want)
    return got == want


def check_weather_json(where, weather, exp):
    """A .plan's or GeoJSON's weather object against the scenario's."""
    if exp.weather is None:
        if weather is not None:
            fail(f"{where}: a weather {weather!r} in still air under the flat cloud layer")
        return
    if not isinstance(weather, dict):
        fail(f"{where}: no weather object; the scenario has {exp.weather!r}")
    for group, want in exp.weather.items():
        got = weather.get(group, {})
        for k, v in want.items():
            if not same_value(got.get(k), v):
                fail(f"{where}: weather.{group}.{k} = {got.get(k)!r}, the scenario has {v!r}")
    if not str(weather.get("description", "")).startswith("Weather: "):
        fail(f"{where}: weather.description {weather.get('description')!r}")


def check_waypoints(path, exp):
    from pymavlink import mavwp

    lines = [l for l in path.read_text().splitlines() if l.strip()]
    if lines[0].strip() != "QGC WPL 110":
        fail(f"{path}: first line {lines[0]!r}")
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(path))
    if n != len(lines) - 1 or loader.count() != n:
        fail(f"{path}: MAVWPLoader loaded {n} items, the file has {len(lines) - 1}")
    items = [loader.wp(i) for i in range(n)]
    for i, w in enumerate(items):
        if w.seq != i:
            fail(f"{path}: item {i}: seq {w.seq}")
        if w.frame == 0:
            check_lon_lat(w.y, w.x, f"{path} item {i}")
        elif w.frame != 2 or (w.x, w.y, w.z) != (0, 0, 0):
            fail(f"{path}: item {i}: frame {w.frame} position {(w.x, w.y, w.z)}")
        if not math.isfinite(w.z):
            fail(f"{path}: item {i} altitude {w.z}")
    home = items[0]
    if home.current != 1 or home.command != 16 or home.frame != 0:
        fail(f"{path}: row 0 (home) is not a current NAV_WAYPOINT in frame 0")
    mission = items[1:]
    if len(mission) < 5:
        fail(f"{path}: {len(mission)} mission items; a tour has at least 5")
    takeoff, speed, end = mission[0], mission[1], mission[-1]
    if (takeoff.command, takeoff.frame) != (22, 0) or not close(takeoff.param1, exp.theta):
        fail(f"{path}: item 1 is not NAV_TAKEOFF (22) with pitch {exp.theta}: {takeoff}")
    if not (close(takeoff.x, home.x) and close(takeoff.y, home.y) and close(takeoff.z, home.z)):
        fail(f"{path}: the takeoff is not at the depot at the start altitude")
    if (speed.command, speed.frame) != (178, 2) or (speed.param1, speed.param2, speed.param3) != (0, exp.speed, -1):
        fail(
            f"{path}: item 2 is not DO_CHANGE_SPEED (178) airspeed {exp.speed} m/s throttle -1: "
            f"{speed.command} {speed.param1} {speed.param2} {speed.param3}"
        )
    for w in mission[2:-1]:
        if (w.command, w.frame, w.param1) != (16, 0, 0):
            fail(f"{path}: item {w.seq}: command {w.command} frame {w.frame} hold {w.param1}")
    last_wp = mission[-2]
    if exp.end == "loiter":
        if (end.command, end.frame) != (17, 0):
            fail(f"{path}: the last item is command {end.command}, not NAV_LOITER_UNLIM (17)")
        if not (close(end.x, home.x) and close(end.y, home.y)):
            fail(f"{path}: the loiter is not over the depot")
        if not close(end.z, last_wp.z):
            fail(f"{path}: the loiter is at {end.z} m, the tour ends at {last_wp.z} m")
        if end.param3 != exp.loiter_radius:
            fail(f"{path}: loiter radius {end.param3}, expected {exp.loiter_radius}")
    elif (end.command, end.frame) != (20, 2):
        fail(f"{path}: the last item is command {end.command}, not NAV_RETURN_TO_LAUNCH (20)")
    if exp.max_items is not None and len(mission) > exp.max_items:
        fail(f"{path}: {len(mission)} mission items, above the cap of {exp.max_items}")
    print(f"ok {path}: MAVWPLoader loaded {n} items (home + takeoff, speed, {len(mission) - 3} waypoints, {exp.end})")
    return items


def check_kml(path, exp):
    from fastkml import kml, validator

    if validator.validate(file_to_validate=path) is not True:
        fail(f"{path}: fastkml's schema validation did not return True")
    doc = kml.KML.parse(path)
    document = doc.features[0]
    placemarks = list(document.features)
    line = placemarks[0].geometry
    if line.geom_type != "LineString":
        fail(f"{path}: first placemark is {line.geom_type}")
    for lon, lat, *alt in line.coords:
        check_lon_lat(lon, lat, str(path))
    text = path.read_text()
    if "<altitudeMode>absolute</altitudeMode>" not in text:
        fail(f"{path}: no absolute altitudeMode")
    data = {e.name: e.value for e in document.extended_data.elements}
    want = {
        "method": exp.method,
        "start_time": exp.start_time,
        "synthetic_terrain": "true" if exp.synthetic else "false",
        "end": exp.end,
    }
    for k, v in want.items():
        if data.get(k) != v:
            fail(f"{path}: ExtendedData {k} = {data.get(k)!r}, expected {v!r}")
    if float(data.get("airspeed_m_s", "nan")) != exp.speed or float(data.get("bank_max_deg", "nan")) != exp.bank:
        fail(f"{path}: ExtendedData airspeed {data.get('airspeed_m_s')!r} bank {data.get('bank_max_deg')!r}")
    if exp.weather is None:
        if any(k.startswith(("wind_", "clouds_")) or k == "weather" for k in data) or "Weather: " in text:
            fail(f"{path}: weather entries in still air under the flat cloud layer")
    else:
        for group, want in exp.weather.items():
            for k, v in want.items():
                got = data.get(f"{group}_{k}")
                if got is None or not same_value(got, v):
                    fail(f"{path}: ExtendedData {group}_{k} = {got!r}, the scenario has {v!r}")
        if not data.get("weather", "").startswith("Weather: ") or data["weather"] not in document.description:
            fail(f"{path}: ExtendedData weather {data.get('weather')!r} is not in the description")
    if document.times is None or document.times.begin.dt.isoformat() != exp.start_time:
        fail(f"{path}: Document TimeSpan does not begin at {exp.start_time}")
    has_notice = document.description.startswith(NOTICE_START) and data.get("notice", "").startswith(NOTICE_START)
    if has_notice != exp.synthetic or (not exp.synthetic and NOTICE_START in text):
        fail(f"{path}: synthetic-terrain notice {'missing' if exp.synthetic else 'present'}")
    # fastkml strips the ends of a text; lxml, an XML parser, gives the text exactly.
    from lxml import etree

    ns = {"k": "http://www.opengis.net/kml/2.2"}
    marks = etree.parse(str(path)).findall(".//k:Placemark", ns)
    names = [m.findtext("k:name", "", ns) for m in marks]
    if [p.name for p in placemarks] != [n.strip() for n in names]:
        fail(f"{path}: fastkml's names {[p.name for p in placemarks]!r} are not lxml's {names!r}")
    if names[1] != "depot" or names[2 : 2 + len(exp.site_names)] != exp.site_names:
        fail(f"{path}: site placemark names {names[1:2 + len(exp.site_names)]!r}, expected {exp.site_names!r}")
    visits = [n for n, m in zip(names, marks) if m.findtext("k:description", "", ns).startswith("visit:")]
    if ", ".join(v.split(": ", 1)[1] for v in visits) != ", ".join(exp.goal_names):
        fail(f"{path}: visit placemarks {visits!r}, goals {exp.goal_names!r}")
    for i, v in enumerate(visits):
        if not v.startswith(f"visit {i + 1}: "):
            fail(f"{path}: visit placemark {v!r}")
    print(
        f"ok {path}: valid KML 2.2 (fastkml schema), {len(placemarks)} placemarks, {len(line.coords)} line positions, "
        f"{len(visits)} visits, metadata{' and notice' if exp.synthetic else ''}"
        f"{', weather ' + exp.weather['wind']['model'] + ' wind' if exp.weather else ''}"
    )


def check_geojson(path, exp):
    import geojson

    with open(path) as f:
        obj = geojson.load(f)
    if not obj.is_valid:
        fail(f"{path}: geojson says invalid: {obj.errors()}")
    if obj["type"] != "FeatureCollection":
        fail(f"{path}: type {obj['type']}")
    count = 0
    for feat in obj["features"]:
        props = feat["properties"]
        if "sea level" not in props.get("altitude_reference", ""):
            fail(f"{path}: feature without altitude_reference above sea level")
        if props.get("synthetic_terrain") is not exp.synthetic:
            fail(f"{path}: feature {props.get('name')!r}: synthetic_terrain {props.get('synthetic_terrain')!r}")
        notice = props.get("notice")
        if exp.synthetic != (isinstance(notice, str) and notice.startswith(NOTICE_START)):
            fail(f"{path}: feature {props.get('name')!r}: notice {notice!r}")
        geom = feat["geometry"]
        coords = geom["coordinates"] if geom["type"] == "LineString" else [geom["coordinates"]]
        for c in coords:
            if len(c) != 3:
                fail(f"{path}: position {c} is not [lon, lat, alt]")
            check_lon_lat(c[0], c[1], str(path))
            count += 1
    tour = obj["features"][0]["properties"]
    for k, v in (("algorithm", exp.method), ("start_time", exp.start_time), ("airspeed_m_s", exp.speed),
                 ("bank_max_deg", exp.bank), ("end", exp.end)):
        if tour.get(k) != v:
            fail(f"{path}: tour property {k} = {tour.get(k)!r}, expected {v!r}")
    check_weather_json(f"{path}: tour properties", tour.get("weather"), exp)
    sites = [f["properties"]["name"] for f in obj["features"] if f["properties"].get("kind") == "site"]
    if sites != exp.site_names:
        fail(f"{path}: site names {sites!r}, expected {exp.site_names!r}")
    visits = [f["properties"]["name"] for f in obj["features"] if f["properties"].get("kind") == "visit"]
    if ", ".join(visits) != ", ".join(exp.goal_names):
        fail(f"{path}: visit features {visits!r}, goals {exp.goal_names!r}")
    print(f"ok {path}: valid GeoJSON, {len(obj['features'])} features, {count} positions in range, metadata")


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_plan(path, exp, wpl_items):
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
    # SimpleMissionItem::load / MissionItem::load (v2): type "SimpleItem", autoContinue
    # bool, command number, doJumpId number, frame number, params array of 7 numbers or
    # nulls (NaN), lat/lon in params[4], params[5].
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
        if it["doJumpId"] in seen:
            fail(f"{where}: doJumpId {it['doJumpId']} repeated")
        seen.add(it["doJumpId"])
        p = it.get("params")
        if not isinstance(p, list) or len(p) != 7:
            fail(f"{where}: params {p!r} is not an array of 7")
        if not all(v is None or is_num(v) for v in p):
            fail(f"{where}: params {p!r} has a non-number")
        check_lon_lat(p[5], p[4], where)
        # The same item as the .waypoints row of the same number (NaN there is 0).
        w = wpl_items[i + 1]
        theirs = [w.param1, w.param2, w.param3, w.param4, w.x, w.y, w.z]
        ours = [0 if v is None else v for v in p]
        if (it["command"], it["frame"], it["doJumpId"]) != (w.command, w.frame, w.seq) or not all(
            close(a, b, 1e-3) for a, b in zip(ours, theirs)
        ):
            fail(f"{where}: {it['command']} {it['frame']} {p} differs from .waypoints row {w.seq}: {w.command} {w.frame} {theirs}")
    if len(m["items"]) != len(wpl_items) - 1:
        fail(f"{path}: {len(m['items'])} items, .waypoints has {len(wpl_items) - 1}")
    # GeoFenceController::load (version 2: circles, polygons arrays) and
    # RallyPointController::load (version 2: points array).
    gf, rp = doc["geoFence"], doc["rallyPoints"]
    if gf.get("version") != 2 or not isinstance(gf.get("circles"), list) or not isinstance(gf.get("polygons"), list):
        fail(f"{path}: geoFence {gf!r}")
    if rp.get("version") != 2 or not isinstance(rp.get("points"), list):
        fail(f"{path}: rallyPoints {rp!r}")
    # What the items cannot say: top-level keys QGroundControl ignores.
    notice = doc.get("notice")
    if exp.synthetic != (isinstance(notice, str) and notice.startswith(NOTICE_START)):
        fail(f"{path}: top-level notice {notice!r} (synthetic terrain: {exp.synthetic})")
    s = doc.get("solarUav", {})
    for k, v in (("method", exp.method), ("start_time", exp.start_time), ("airspeed_m_s", exp.speed),
                 ("bank_max_deg", exp.bank), ("end", exp.end), ("synthetic_terrain", exp.synthetic)):
        if s.get(k) != v:
            fail(f"{path}: solarUav.{k} = {s.get(k)!r}, expected {v!r}")
    check_weather_json(f"{path}: solarUav", s.get("weather"), exp)
    visits = s.get("visits", [])
    if ", ".join(v["name"] for v in visits) != ", ".join(exp.goal_names):
        fail(f"{path}: solarUav.visits {[v['name'] for v in visits]!r}, goals {exp.goal_names!r}")
    if len(visits) == len(exp.entry_times):
        for v, t in zip(visits, exp.entry_times):
            if abs(v["t_s"] - t) >= 0.5:
                fail(f"{path}: visit {v['name']!r} at {v['t_s']} s, entered at {t} s")
    for v in visits:
        n = v["mission_item"]
        if m["items"][n - 1]["command"] != 16 or wpl_items[n].command != 16:
            fail(f"{path}: visit {v['name']!r}: mission item {n} is not a NAV_WAYPOINT in both files")
    print(f"ok {path}: QGroundControl plan rules hold for {len(m['items'])} items, the same as .waypoints; {len(visits)} visits")


FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def is_number(cell):
    try:
        float(cell)
        return True
    except ValueError:
        return False


def check_csvs(root, exp):
    files = sorted(root.rglob("*.csv"))
    cells = named = 0
    for f in files:
        with open(f, newline="") as fh:
            for r, row in enumerate(csv.reader(fh)):
                for c, cell in enumerate(row):
                    cells += 1
                    if cell and not is_number(cell) and cell.startswith(FORMULA_START):
                        fail(f"{f}: row {r + 1} column {c + 1}: text cell {cell!r} starts like a formula")
                    for name in exp.site_names:
                        if name in cell:
                            want = "'" + name if name.startswith(FORMULA_START) else name
                            if cell != want:
                                fail(f"{f}: row {r + 1} column {c + 1}: {cell!r} holds the site name {name!r} but is not {want!r}")
                            named += 1
    if not files:
        fail(f"{root}: no CSV files")
    print(f"ok CSV: {len(files)} files under {root}, {cells} cells, no text cell starts like a formula; {named} cells hold site names")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tour_dir")
    ap.add_argument("--end", choices=("loiter", "rtl"), default="loiter")
    ap.add_argument("--max-items", type=int)
    ap.add_argument("--csv", action="store_true")
    args = ap.parse_args()
    d = pathlib.Path(args.tour_dir)
    exp = Expected(d, args)
    items = check_waypoints(d / "tour.waypoints", exp)
    check_kml(d / "tour.kml", exp)
    check_geojson(d / "tour.geojson", exp)
    check_plan(d / "tour.plan", exp, items)
    if args.csv:
        check_csvs(d.parent, exp)


if __name__ == "__main__":
    main()
