"""Writes a MAVLink telemetry log (.tlog) of a vehicle state with pymavlink.

    write_tlog.py STATE.json OUT.tlog --e-max WH [--omit MESSAGE] [--track LAT,LON,ALT]...

STATE.json is a `solar-uav replan --state` file (lat_deg, lon_deg, alt_amsl_m,
heading_deg, pitch_deg, energy_wh, time). The log holds, for system 1
(component 1), in this order: a HEARTBEAT; one GLOBAL_POSITION_INT per
--track point (the vehicle's earlier positions); SYSTEM_TIME; ATTITUDE (as a
MAVLink v1 frame, the rest v2); BATTERY_STATUS; the GLOBAL_POSITION_INT of the
state; and a SYSTEM_TIME of the ground station (system 255), which a reader
must not take for the vehicle's. Every record is the 8-byte big-endian
receive time in µs since the Unix epoch followed by the frame, as
pymavlink's mavutil writes logs.

Mapping (the inverse of what replan reads): lat/lon in 1e-7 deg and alt in mm
(rounded), hdg in cdeg (rounded), pitch as float32 rad, yaw = heading in rad,
energy_consumed = (E_max - energy_wh) in hJ (rounded), battery_remaining the
percentage (rounded), SYSTEM_TIME.time_unix_usec the state's time in µs, and
every time_boot_ms equal, so that the state's time is time_unix_usec itself.
--omit leaves one message type out (e.g. BATTERY_STATUS).
"""

import argparse
import datetime
import json
import math
import struct

from pymavlink.dialects.v10 import common as mavlink1
from pymavlink.dialects.v20 import common as mavlink2

BOOT_MS = 600_000


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("state")
    ap.add_argument("out")
    ap.add_argument("--e-max", type=float, required=True)
    ap.add_argument("--omit", default="")
    ap.add_argument("--track", action="append", default=[])
    a = ap.parse_args()
    with open(a.state) as f:
        s = json.load(f)
    t = datetime.datetime.fromisoformat(s["time"])
    epoch = datetime.datetime(1970, 1, 1, tzinfo=datetime.timezone.utc)
    usec = (t - epoch) // datetime.timedelta(microseconds=1)

    v2 = mavlink2.MAVLink(None, srcSystem=1, srcComponent=1)
    v1 = mavlink1.MAVLink(None, srcSystem=1, srcComponent=1)
    gcs = mavlink2.MAVLink(None, srcSystem=255, srcComponent=190)
    records = []

    def add(name, link, msg):
        if name != a.omit:
            records.append(msg.pack(link))

    def position(lat, lon, alt, hdg):
        return v2.global_position_int_encode(
            BOOT_MS,
            round(lat * 1e7),
            round(lon * 1e7),
            round(alt * 1000),
            0,
            0,
            0,
            0,
            hdg,
        )

    add("HEARTBEAT", v2, v2.heartbeat_encode(1, 3, 0, 0, 4, 3))
    for p in a.track:
        lat, lon, alt = (float(x) for x in p.split(","))
        add("GLOBAL_POSITION_INT", v2, position(lat, lon, alt, 0))
    add("SYSTEM_TIME", v2, v2.system_time_encode(usec, BOOT_MS))
    heading = s["heading_deg"]
    add(
        "ATTITUDE",
        v1,
        v1.attitude_encode(
            BOOT_MS,
            0.0,
            math.radians(s["pitch_deg"]),
            math.radians(heading if heading <= 180 else heading - 360),
            0.0,
            0.0,
            0.0,
        ),
    )
    consumed_hj = round((a.e_max - s["energy_wh"]) * 36.0)
    remaining_pct = round(100.0 * s["energy_wh"] / a.e_max)
    add(
        "BATTERY_STATUS",
        v2,
        v2.battery_status_encode(
            0, 0, 0, 2500, [65535] * 10, -1, -1, consumed_hj, remaining_pct
        ),
    )
    add(
        "GLOBAL_POSITION_INT",
        v2,
        position(
            s["lat_deg"], s["lon_deg"], s["alt_amsl_m"], round(heading * 100) % 36000
        ),
    )
    add("GCS_SYSTEM_TIME", gcs, gcs.system_time_encode(1, 0))

    with open(a.out, "wb") as f:
        for k, frame in enumerate(records):
            f.write(struct.pack(">Q", usec + k))
            f.write(bytes(frame))


if __name__ == "__main__":
    main()
