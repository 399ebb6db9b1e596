//! MAVLink telemetry logs (`.tlog`, as QGroundControl, Mission Planner and
//! MAVProxy write them): each record is an 8-byte big-endian timestamp (µs
//! since the Unix epoch, when the ground station received it) followed by one
//! MAVLink v1 or v2 frame. [`read_tlog`] keeps, for the vehicle, the last
//! `GLOBAL_POSITION_INT`, `ATTITUDE`, `BATTERY_STATUS` and `SYSTEM_TIME`, and
//! the track of every `GLOBAL_POSITION_INT`.
//!
//! Frames are decoded by the `mavlink` crate (common dialect; checksums
//! checked). A frame it does not know (another dialect's message) or whose
//! checksum fails is skipped; a record that is cut short, or that does not
//! start a MAVLink frame where one must start, makes the whole log refused:
//! every error is one line naming the file and the byte offset.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use mavlink::dialects::common::MavMessage;

/// `GLOBAL_POSITION_INT.hdg` when the heading is unknown.
pub const HEADING_UNKNOWN_CDEG: u16 = u16::MAX;

/// MAVLink v1's start byte.
const STX_V1: u8 = 0xFE;
/// MAVLink v2's start byte.
const STX_V2: u8 = 0xFD;
/// MAVLink v2's incompatibility flag of a signed frame.
const V2_SIGNED: u8 = 0x01;
/// Bytes of a MAVLink v2 signature.
const V2_SIGNATURE_BYTES: usize = 13;

/// The last `GLOBAL_POSITION_INT` of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlobalPosition {
    /// Time since the autopilot booted [ms].
    pub time_boot_ms: u32,
    /// Latitude [1e-7 deg].
    pub lat_e7: i32,
    /// Longitude [1e-7 deg].
    pub lon_e7: i32,
    /// Altitude above mean sea level [mm].
    pub alt_mm: i32,
    /// Heading [cdeg], 0..35999, or [`HEADING_UNKNOWN_CDEG`].
    pub hdg_cdeg: u16,
}

/// The last `ATTITUDE` of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// Time since the autopilot booted [ms].
    pub time_boot_ms: u32,
    /// Pitch [rad], nose up positive.
    pub pitch_rad: f32,
    /// Yaw [rad], clockwise from north.
    pub yaw_rad: f32,
}

/// The last `BATTERY_STATUS` of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Battery {
    /// Battery id.
    pub id: u8,
    /// Energy consumed [hJ], −1 when the autopilot does not estimate it.
    pub energy_consumed_hj: i32,
    /// Remaining charge [%], −1 when unknown.
    pub battery_remaining_pct: i8,
}

/// The last `SYSTEM_TIME` of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemTime {
    /// Unix time [µs], 0 when the vehicle has no clock.
    pub time_unix_usec: u64,
    /// Time since the autopilot booted [ms].
    pub time_boot_ms: u32,
}

/// What a telemetry log says of one vehicle (one MAVLink system id).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VehicleLog {
    /// The last `GLOBAL_POSITION_INT`.
    pub position: Option<GlobalPosition>,
    /// The last `ATTITUDE`.
    pub attitude: Option<Attitude>,
    /// The last `BATTERY_STATUS`.
    pub battery: Option<Battery>,
    /// The last `SYSTEM_TIME`.
    pub system_time: Option<SystemTime>,
    /// Every `GLOBAL_POSITION_INT` position in log order: latitude, longitude
    /// [deg] and altitude above sea level [m].
    pub track: Vec<[f64; 3]>,
}

/// A telemetry log read: the vehicle's messages and what was skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Tlog {
    /// The system id of the vehicle: the sender of the last `GLOBAL_POSITION_INT`
    /// (a ground station's own messages, of another system id, are left out).
    pub system_id: u8,
    /// Its messages.
    pub vehicle: VehicleLog,
    /// Records read.
    pub records: usize,
    /// Frames skipped (not in the common dialect, or a failed checksum).
    pub skipped: usize,
}

/// Reads the telemetry log at `path`. Errors are one line naming the file:
/// unreadable, a record cut short or not starting a MAVLink frame (with its
/// byte offset), or no `GLOBAL_POSITION_INT` at all.
pub fn read_tlog(path: &Path) -> Result<Tlog, String> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    let mut reader = std::io::BufReader::new(file);
    let mut systems: BTreeMap<u8, VehicleLog> = BTreeMap::new();
    let mut last_position_system = None;
    let (mut records, mut skipped) = (0usize, 0usize);
    let mut offset: u64 = 0;
    let mut frame = Vec::with_capacity(300);
    loop {
        let mut stamp = [0u8; 8];
        let got = read_up_to(&mut reader, &mut stamp).map_err(|e| format!("{shown}: {e}"))?;
        if got == 0 {
            break;
        }
        if got < stamp.len() {
            return Err(truncated(&shown, offset, got, "its 8-byte timestamp"));
        }
        let frame_at = offset + 8;
        let mut head = [0u8; 3];
        let got = read_up_to(&mut reader, &mut head).map_err(|e| format!("{shown}: {e}"))?;
        if got < head.len() {
            return Err(truncated(&shown, offset, 8 + got, "its MAVLink frame"));
        }
        let length = match head[0] {
            // STX, len, seq, sysid, compid, msgid, payload, crc.
            STX_V1 => 6 + head[1] as usize + 2,
            // STX, len, incompat, compat, seq, sysid, compid, msgid (3), payload, crc, signature.
            STX_V2 => {
                let signature = if head[2] & V2_SIGNED != 0 {
                    V2_SIGNATURE_BYTES
                } else {
                    0
                };
                10 + head[1] as usize + 2 + signature
            }
            other => {
                return Err(format!(
                    "{shown}: byte {frame_at}: 0x{other:02X} does not start a MAVLink frame (0xFE for v1, 0xFD for v2); allowed: a telemetry log, each record an 8-byte big-endian timestamp in µs followed by one MAVLink frame"
                ))
            }
        };
        frame.clear();
        frame.extend_from_slice(&head);
        frame.resize(length, 0);
        let got = read_up_to(&mut reader, &mut frame[3..]).map_err(|e| format!("{shown}: {e}"))?;
        if got < length - 3 {
            return Err(truncated(&shown, offset, 8 + 3 + got, "its MAVLink frame"));
        }
        records += 1;
        offset = frame_at + length as u64;
        let mut one = mavlink::MavlinkReader::new(frame.as_slice());
        let Ok((header, message)) = one.read_any_message::<MavMessage>() else {
            skipped += 1;
            continue;
        };
        let v = systems.entry(header.system_id).or_default();
        match message {
            MavMessage::GLOBAL_POSITION_INT(m) => {
                v.position = Some(GlobalPosition {
                    time_boot_ms: m.time_boot_ms,
                    lat_e7: m.lat,
                    lon_e7: m.lon,
                    alt_mm: m.alt,
                    hdg_cdeg: m.hdg,
                });
                v.track.push([
                    f64::from(m.lat) * 1e-7,
                    f64::from(m.lon) * 1e-7,
                    f64::from(m.alt) * 1e-3,
                ]);
                last_position_system = Some(header.system_id);
            }
            MavMessage::ATTITUDE(m) => {
                v.attitude = Some(Attitude {
                    time_boot_ms: m.time_boot_ms,
                    pitch_rad: m.pitch,
                    yaw_rad: m.yaw,
                });
            }
            MavMessage::BATTERY_STATUS(m) => {
                v.battery = Some(Battery {
                    id: m.id,
                    energy_consumed_hj: m.energy_consumed,
                    battery_remaining_pct: m.battery_remaining,
                });
            }
            MavMessage::SYSTEM_TIME(m) => {
                v.system_time = Some(SystemTime {
                    time_unix_usec: m.time_unix_usec,
                    time_boot_ms: m.time_boot_ms,
                });
            }
            _ => {}
        }
    }
    let Some(system_id) = last_position_system else {
        return Err(format!(
            "{shown}: no GLOBAL_POSITION_INT message in {records} records; allowed: a MAVLink telemetry log of the vehicle with GLOBAL_POSITION_INT, ATTITUDE, BATTERY_STATUS and SYSTEM_TIME"
        ));
    };
    let vehicle = systems.remove(&system_id).unwrap_or_default();
    Ok(Tlog {
        system_id,
        vehicle,
        records,
        skipped,
    })
}

/// The message of a record cut short at `offset` after `got` of its bytes.
fn truncated(shown: &std::path::Display, offset: u64, got: usize, what: &str) -> String {
    format!(
        "{shown}: the record at byte {offset} is cut short after {got} bytes, in {what}; allowed: a complete telemetry log (each record an 8-byte timestamp and a whole MAVLink frame)"
    )
}

/// Reads into `buf` until it is full or the input ends; the bytes read.
fn read_up_to(r: &mut dyn Read, buf: &mut [u8]) -> Result<usize, String> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(format!("cannot read: {e}")),
        }
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use mavlink::dialects::common::{GLOBAL_POSITION_INT_DATA, SYSTEM_TIME_DATA};
    use mavlink::{MavHeader, MavlinkVersion};

    fn record(out: &mut Vec<u8>, version: MavlinkVersion, system_id: u8, m: &MavMessage) {
        out.extend_from_slice(&1_700_000_000_000_000u64.to_be_bytes());
        let header = MavHeader {
            system_id,
            component_id: 1,
            sequence: 0,
        };
        mavlink::write_versioned_msg(out, version, header, m).unwrap();
    }

    fn position(lat: i32) -> MavMessage {
        MavMessage::GLOBAL_POSITION_INT(GLOBAL_POSITION_INT_DATA {
            time_boot_ms: 1000,
            lat,
            lon: 1_512_100_000,
            alt: 7_500_000,
            relative_alt: 0,
            vx: 0,
            vy: 0,
            vz: 0,
            hdg: 9000,
        })
    }

    fn scratch(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("solar-uav-tlog-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn keeps_the_vehicles_last_messages_in_v1_and_v2_and_skips_other_systems() {
        let mut bytes = Vec::new();
        record(&mut bytes, MavlinkVersion::V1, 1, &position(-338_000_000));
        record(&mut bytes, MavlinkVersion::V2, 255, &position(0));
        record(
            &mut bytes,
            MavlinkVersion::V2,
            255,
            &MavMessage::SYSTEM_TIME(SYSTEM_TIME_DATA {
                time_unix_usec: 5,
                time_boot_ms: 0,
            }),
        );
        record(&mut bytes, MavlinkVersion::V2, 1, &position(-338_700_000));
        let p = scratch("ok.tlog", &bytes);
        let t = read_tlog(&p).unwrap();
        assert_eq!(t.system_id, 1);
        assert_eq!(t.records, 4);
        assert_eq!(t.vehicle.position.unwrap().lat_e7, -338_700_000);
        assert_eq!(t.vehicle.track.len(), 2);
        assert!(
            t.vehicle.system_time.is_none(),
            "the ground station's clock is not the vehicle's"
        );
        // Every cut of the log is refused with the offset, never a panic.
        for cut in [1, 7, 8, 9, 12, bytes.len() - 1] {
            let p = scratch("cut.tlog", &bytes[..bytes.len() - cut]);
            let e = read_tlog(&p).unwrap_err();
            assert!(
                e.contains("cut short") || e.contains("does not start"),
                "{cut}: {e}"
            );
        }
        let mut garbage = bytes.clone();
        garbage[8] = 0x00;
        let e = read_tlog(&scratch("bad.tlog", &garbage)).unwrap_err();
        assert!(
            e.contains("byte 8: 0x00 does not start a MAVLink frame"),
            "{e}"
        );
        let e = read_tlog(&scratch("empty.tlog", &[])).unwrap_err();
        assert!(e.contains("no GLOBAL_POSITION_INT"), "{e}");
    }
}
