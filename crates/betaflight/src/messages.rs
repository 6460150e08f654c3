//! The MSP messages the bridge reads and sends, as pure decoders and
//! encoders of their payloads (Betaflight 4.6.0's `src/main/msp/msp.c`).
//!
//! ```
//! use quatcopter_betaflight::messages::{Attitude, command};
//! // MSP_ATTITUDE: roll and pitch in tenths of a degree, yaw in degrees.
//! let a = Attitude::decode(&[0x2c, 0x01, 0x9c, 0xff, 0x5a, 0x00]).unwrap();
//! assert_eq!((a.roll_deg, a.pitch_deg, a.yaw_deg), (30.0, -10.0, 90.0));
//! assert_eq!(command::ATTITUDE, 108);
//! ```

use thiserror::Error;

use crate::arming::{ArmingDisabledSet, BoxId};

/// Command numbers (`src/main/msp/msp_protocol.h`).
pub mod command {
    /// `MSP_API_VERSION`.
    pub const API_VERSION: u8 = 1;
    /// `MSP_MODE_RANGES`: the 20 mode activation conditions.
    pub const MODE_RANGES: u8 = 34;
    /// `MSP_RAW_IMU`: accelerometer, gyro, magnetometer.
    pub const RAW_IMU: u8 = 102;
    /// `MSP_MOTOR`: the 8 motor outputs.
    pub const MOTOR: u8 = 104;
    /// `MSP_RC`: the channels as Betaflight sees them.
    pub const RC: u8 = 105;
    /// `MSP_ATTITUDE`: roll, pitch, heading.
    pub const ATTITUDE: u8 = 108;
    /// `MSP_BOXIDS`: the permanent ids of the active modes, in status order.
    pub const BOXIDS: u8 = 119;
    /// `MSP_STATUS_EX`: modes, load, arming-disable flags.
    pub const STATUS_EX: u8 = 150;
    /// `MSP_SET_RTC`: set the real-time clock (s, ms).
    pub const SET_RTC: u8 = 246;
    /// `MSP_RTC`: read it.
    pub const RTC: u8 = 247;
}

/// A payload too short for its message.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("the {what} reply has {got} bytes, at least {need} expected")]
pub struct ShortPayload {
    /// The message.
    pub what: &'static str,
    /// Bytes received.
    pub got: usize,
    /// Bytes its layout needs.
    pub need: usize,
}

fn need(what: &'static str, p: &[u8], n: usize) -> Result<(), ShortPayload> {
    if p.len() < n {
        Err(ShortPayload {
            what,
            got: p.len(),
            need: n,
        })
    } else {
        Ok(())
    }
}

fn u16_at(p: &[u8], k: usize) -> u16 {
    u16::from_le_bytes([p[k], p[k + 1]])
}

fn i16_at(p: &[u8], k: usize) -> i16 {
    i16::from_le_bytes([p[k], p[k + 1]])
}

fn u32_at(p: &[u8], k: usize) -> u32 {
    u32::from_le_bytes([p[k], p[k + 1], p[k + 2], p[k + 3]])
}

/// MSP_STATUS_EX, decoded (`msp.c` 1088–1136): `u16` PID-loop period,
/// `u16` I²C errors, `u16` sensors, `u32` mode flags, `u8` PID profile,
/// `u16` load, `u8` profile count, `u8` rate profile, `u8` n and n more
/// mode-flag bytes, `u8` arming-flag count, `u32` arming-disable flags, …
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FcStatus {
    /// The PID task's last period, in the firmware's µs.
    pub pid_period_us: u16,
    /// Average system load, in 0.1 %.
    pub load_permille: u16,
    /// Permanent ids of the modes that are on ([`BoxId`]).
    pub active_modes: Vec<u8>,
    /// Why it would refuse to arm now.
    pub arming_disabled: ArmingDisabledSet,
}

impl FcStatus {
    /// The status of `payload`; the mode bits are indexes into `box_ids`
    /// (the MSP_BOXIDS answer: `packFlightModeFlags`, `msp_box.c` 402–418,
    /// counts only the active boxes, in that order).
    ///
    /// # Errors
    /// [`ShortPayload`] when the payload ends early.
    pub fn decode(payload: &[u8], box_ids: &[u8]) -> Result<Self, ShortPayload> {
        const WHAT: &str = "MSP_STATUS_EX";
        need(WHAT, payload, 16)?;
        let extra = usize::from(payload[15]);
        need(WHAT, payload, 21 + extra)?;
        let mut flags: Vec<u8> = payload[6..10].to_vec();
        flags.extend_from_slice(&payload[16..16 + extra]);
        let active_modes = box_ids
            .iter()
            .enumerate()
            .filter(|(k, _)| flags.get(k / 8).is_some_and(|b| b & (1 << (k % 8)) != 0))
            .map(|(_, id)| *id)
            .collect();
        Ok(Self {
            pid_period_us: u16_at(payload, 0),
            load_permille: u16_at(payload, 11),
            active_modes,
            arming_disabled: ArmingDisabledSet::from_bits(u32_at(payload, 17 + extra)),
        })
    }

    /// Whether mode `b` is on.
    #[must_use]
    pub fn is_on(&self, b: BoxId) -> bool {
        self.active_modes.contains(&b.permanent_id())
    }

    /// Whether the firmware is armed.
    #[must_use]
    pub fn armed(&self) -> bool {
        self.is_on(BoxId::Arm)
    }
}

/// MSP_ATTITUDE (`msp.c` 1317–1321): Betaflight's Euler angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// Right wing down positive, deg (0.1° steps).
    pub roll_deg: f64,
    /// Nose down positive, deg (0.1° steps).
    pub pitch_deg: f64,
    /// Heading, clockwise from north, deg in [0, 360).
    pub yaw_deg: f64,
}

impl Attitude {
    /// # Errors
    /// [`ShortPayload`] under 6 bytes.
    pub fn decode(p: &[u8]) -> Result<Self, ShortPayload> {
        need("MSP_ATTITUDE", p, 6)?;
        Ok(Self {
            roll_deg: f64::from(i16_at(p, 0)) / 10.0,
            pitch_deg: f64::from(i16_at(p, 2)) / 10.0,
            yaw_deg: f64::from(i16_at(p, 4)),
        })
    }
}

/// MSP_RAW_IMU (`msp.c` 1139–1157), in Betaflight's (FLU) sensor frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MspRawImu {
    /// Accelerometer, raw counts (the virtual sensor: 256 per g, `sitl.c`
    /// `ACC_SCALE`).
    pub acc: [i16; 3],
    /// Gyro, sensor counts: 16.384 per deg/s (`gyroRateDps` returns
    /// `gyroADCf / scale`, `sensors/gyro_init.c` 747–750, with the virtual
    /// gyro's `GYRO_SCALE_2000DPS`, `accgyro_virtual.c` 97). The SITL writes
    /// 16.4 counts per deg/s (`sitl.c` 119): Betaflight reads rates 0.1 %
    /// high.
    pub gyro: [i16; 3],
}

impl MspRawImu {
    /// # Errors
    /// [`ShortPayload`] under 12 bytes.
    pub fn decode(p: &[u8]) -> Result<Self, ShortPayload> {
        need("MSP_RAW_IMU", p, 12)?;
        Ok(Self {
            acc: [i16_at(p, 0), i16_at(p, 2), i16_at(p, 4)],
            gyro: [i16_at(p, 6), i16_at(p, 8), i16_at(p, 10)],
        })
    }
}

/// The channels of MSP_RC (`msp.c` 1311–1315), µs, in Betaflight's order:
/// roll, pitch, yaw, throttle, AUX1, …
///
/// # Errors
/// Never short; an odd trailing byte is ignored.
#[must_use]
pub fn decode_rc(p: &[u8]) -> Vec<u16> {
    p.chunks_exact(2)
        .map(|c| u16::from_le_bytes([c[0], c[1]]))
        .collect()
}

/// The 8 outputs of MSP_MOTOR (`msp.c` 1192–1205), in Betaflight's motor
/// order (QUADX: rear right, front right, rear left, front left), in the
/// protocol's units (PWM: 1000–2000).
///
/// # Errors
/// [`ShortPayload`] under 16 bytes.
pub fn decode_motors(p: &[u8]) -> Result<[u16; 8], ShortPayload> {
    need("MSP_MOTOR", p, 16)?;
    let mut m = [0u16; 8];
    for (k, v) in m.iter_mut().enumerate() {
        *v = u16_at(p, 2 * k);
    }
    Ok(m)
}

/// One mode activation condition of MSP_MODE_RANGES (`msp.c` 1403–1412).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModeRange {
    /// The mode's permanent id.
    pub mode: u8,
    /// AUX channel, from 0 (AUX1).
    pub aux: u8,
    /// Range start, in 25 µs steps from 900 µs.
    pub start_step: u8,
    /// Range end, same steps.
    pub end_step: u8,
}

impl ModeRange {
    /// The range in µs, as the CLI's `aux` prints it: `900 + 25·step`
    /// (`MODE_STEP_TO_CHANNEL_VALUE`, `fc/rc_modes.h` 101).
    #[must_use]
    pub fn range_us(&self) -> (u16, u16) {
        let us = |s: u8| 900 + 25 * u16::from(s);
        (us(self.start_step), us(self.end_step))
    }

    /// Whether the range can ever be on (`IS_RANGE_USABLE`: start < end,
    /// `rc_modes.h` 142); the empty slots are 900–900.
    #[must_use]
    pub fn is_usable(&self) -> bool {
        self.start_step < self.end_step
    }

    /// Whether channel value `us` is inside (`isRangeActive`,
    /// `rc_modes.c` 80–89: the value clamped to 900–2099, start ≤ v < end).
    #[must_use]
    pub fn contains(&self, us: u16) -> bool {
        let (lo, hi) = self.range_us();
        let v = us.clamp(900, 2099);
        self.is_usable() && v >= lo && v < hi
    }

    /// The ranges of an MSP_MODE_RANGES payload.
    #[must_use]
    pub fn decode_all(p: &[u8]) -> Vec<ModeRange> {
        p.chunks_exact(4)
            .map(|c| ModeRange {
                mode: c[0],
                aux: c[1],
                start_step: c[2],
                end_step: c[3],
            })
            .collect()
    }
}

/// The MSP_SET_RTC payload of `ms` milliseconds since 1970 (`msp.c`
/// 4052–4063: `u32` seconds, `u16` milliseconds).
#[must_use]
pub fn encode_set_rtc(ms: u64) -> Vec<u8> {
    let secs = (ms / 1000) as u32;
    let mut p = secs.to_le_bytes().to_vec();
    p.extend_from_slice(&((ms % 1000) as u16).to_le_bytes());
    p
}

/// Milliseconds since 1970 of an MSP_RTC answer (`msp.c` 2204–2215: `u16`
/// year, `u8` month, day, hours, minutes, seconds, `u16` ms); `None` when
/// the clock was never set (empty payload). The firmware's RTC is
/// `started + millis()` (`common/time.c` 238–250), so it advances with the
/// firmware's own (simulated) clock.
///
/// # Errors
/// [`ShortPayload`] for 1 to 8 bytes.
pub fn decode_rtc(p: &[u8]) -> Result<Option<u64>, ShortPayload> {
    if p.is_empty() {
        return Ok(None);
    }
    need("MSP_RTC", p, 9)?;
    let (y, mo, d) = (i64::from(u16_at(p, 0)), i64::from(p[2]), i64::from(p[3]));
    let days = days_from_civil(y, mo, d);
    let secs = days * 86_400 + i64::from(p[4]) * 3600 + i64::from(p[5]) * 60 + i64::from(p[6]);
    Ok(Some((secs.max(0) as u64) * 1000 + u64::from(u16_at(p, 7))))
}

/// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's
/// `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * (m + if m > 2 { -3 } else { 9 }) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arming::ArmingDisabled;

    /// MSP_STATUS_EX as `msp.c` writes it.
    fn status_payload(mode_bits: &[u8], arming: u32) -> Vec<u8> {
        let mut p = vec![];
        p.extend_from_slice(&125u16.to_le_bytes()); // PID period
        p.extend_from_slice(&0u16.to_le_bytes()); // i2c
        p.extend_from_slice(&0x21u16.to_le_bytes()); // sensors
        let mut first = [0u8; 4];
        first.copy_from_slice(&mode_bits[..4]);
        p.extend_from_slice(&first);
        p.push(0); // pid profile
        p.extend_from_slice(&250u16.to_le_bytes()); // load
        p.push(4); // profile count
        p.push(0); // rate profile
        let extra = &mode_bits[4..];
        p.push(extra.len() as u8);
        p.extend_from_slice(extra);
        p.push(29);
        p.extend_from_slice(&arming.to_le_bytes());
        p.push(0);
        p.extend_from_slice(&0u16.to_le_bytes());
        p.push(4);
        p
    }

    #[test]
    fn status_decodes_modes_by_box_index_and_the_arming_flags() {
        // Active boxes: ARM, ANGLE, HORIZON, ..., FAILSAFE at index 33.
        let mut ids: Vec<u8> = (0..33).collect();
        ids[3] = 28;
        ids.push(27);
        let mut bits = vec![0u8; 5];
        bits[0] = 0b011; // ARM, ANGLE
        bits[4] = 0b10; // index 33: FAILSAFE
        let s = FcStatus::decode(&status_payload(&bits, (1 << 2) | (1 << 12)), &ids).unwrap();
        assert!(s.armed() && s.is_on(BoxId::Angle) && s.is_on(BoxId::Failsafe));
        assert!(!s.is_on(BoxId::Horizon) && !s.is_on(BoxId::AirMode));
        assert_eq!(s.pid_period_us, 125);
        assert_eq!(s.load_permille, 250);
        assert!(s.arming_disabled.contains(ArmingDisabled::RxLoss));
        assert!(s.arming_disabled.contains(ArmingDisabled::Calibrating));
        assert!(FcStatus::decode(&status_payload(&bits, 0)[..20], &ids).is_err());
    }

    #[test]
    fn mode_ranges_are_steps_of_25_us_from_900() {
        let r = ModeRange::decode_all(&[0, 0, 32, 48, 1, 1, 0, 0]);
        assert_eq!(r.len(), 2);
        assert_eq!(r[0].range_us(), (1700, 2100));
        assert!(r[0].contains(1900) && r[0].contains(2000) && !r[0].contains(1000));
        // The empty slot the CLI lists as 900–900 is never on.
        assert_eq!(r[1].range_us(), (900, 900));
        assert!(!r[1].is_usable() && !r[1].contains(900));
    }

    #[test]
    fn rtc_round_trips_milliseconds() {
        // 2000-01-01 00:00:00.000 + 90 061.250 s = 2000-01-02 01:01:01.250.
        let t0 = 946_684_800_000u64;
        let p = encode_set_rtc(t0 + 90_061_250);
        assert_eq!(u32::from_le_bytes(p[..4].try_into().unwrap()), 946_774_861);
        assert_eq!(u16::from_le_bytes([p[4], p[5]]), 250);
        let reply = [0xd0, 0x07, 1, 2, 1, 1, 1, 250, 0];
        assert_eq!(decode_rtc(&reply).unwrap(), Some(t0 + 90_061_250));
        assert_eq!(decode_rtc(&[]).unwrap(), None);
        assert!(decode_rtc(&[1, 2]).is_err());
        // Leap years: 2024-03-01 is day 19 783.
        assert_eq!(days_from_civil(2024, 3, 1), 19_783);
    }

    #[test]
    fn rc_imu_and_motors() {
        assert_eq!(decode_rc(&[0xdc, 0x05, 0xe8, 0x03, 7]), [1500, 1000]);
        let imu = MspRawImu::decode(&[0, 0, 0, 0, 0, 1, 10, 0, 0xf6, 0xff, 0, 0]).unwrap();
        assert_eq!(imu.acc, [0, 0, 256]);
        assert_eq!(imu.gyro, [10, -10, 0]);
        let mut p = vec![];
        for m in [1055u16, 1100, 1200, 1300, 0, 0, 0, 0] {
            p.extend_from_slice(&m.to_le_bytes());
        }
        assert_eq!(decode_motors(&p).unwrap()[..4], [1055, 1100, 1200, 1300]);
        assert!(decode_motors(&p[..15]).is_err());
    }
}
