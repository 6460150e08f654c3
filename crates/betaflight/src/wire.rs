//! The byte layouts of Betaflight's SITL packets, encoded and decoded.
//!
//! Three UDP datagrams, little-endian, laid out as the C structs of
//! `src/platform/SIMULATOR/target/SITL/target.h` (Betaflight 4.6.0, lines
//! 246–263):
//!
//! - [`FdmPacket`], 144 bytes, to UDP [`STATE_PORT`]: 18 doubles (`fdm_packet`);
//! - [`RcPacket`], 40 bytes, to UDP [`RC_PORT`]: a double and 16 `uint16_t`
//!   (`rc_packet`);
//! - [`MotorPacket`], 16 bytes, from the firmware to UDP [`MOTOR_PORT`] on
//!   127.0.0.1: 4 floats (`servo_packet`).
//!
//! The firmware accepts a datagram only when its length is exactly the
//! struct's (`n == sizeof(fdm_packet)` in `udpThread`, `n ==
//! sizeof(rc_packet)` in `udpRCThread`, `sitl.c`): [`FdmPacket::encode`] and
//! [`RcPacket::encode`] always give that length. What each field means, in
//! which frame and with which sign, is [`crate::sensing`]'s; this file is
//! only the bytes.
//!
//! ```
//! use quatcopter_betaflight::wire::{RcPacket, RC_PACKET_LEN};
//! let p = RcPacket { timestamp: 1.5, channels: [1500; 16] };
//! let bytes = p.encode();
//! assert_eq!(bytes.len(), RC_PACKET_LEN);
//! assert_eq!(RcPacket::decode(&bytes).unwrap(), p);
//! ```

use thiserror::Error;

/// UDP port the SITL sends motor outputs to (`PORT_PWM`, `sitl.c` line 94).
pub const MOTOR_PORT: u16 = 9002;
/// UDP port of the SITL's copy of the raw PWM for RealFlight
/// (`PORT_PWM_RAW`, `sitl.c` line 93; unused by the bridge).
pub const MOTOR_RAW_PORT: u16 = 9001;
/// UDP port the SITL reads the state from (`PORT_STATE`, `sitl.c` line 95).
pub const STATE_PORT: u16 = 9003;
/// UDP port the SITL reads RC from (`PORT_RC`, `sitl.c` line 96).
pub const RC_PORT: u16 = 9004;
/// TCP port of the SITL's UART1 (MSP and the CLI): `BASE_PORT + id + 1`
/// with `BASE_PORT 5760` (`src/main/drivers/serial_tcp.c` lines 41, 119);
/// UART*n* is on 5760 + *n* when a function is assigned to it.
pub const UART1_PORT: u16 = 5761;

/// Bytes of an [`FdmPacket`]: 18 doubles.
pub const FDM_PACKET_LEN: usize = 18 * 8;
/// Bytes of an [`RcPacket`]: a double and 16 `uint16_t` (no padding).
pub const RC_PACKET_LEN: usize = 8 + RC_CHANNELS * 2;
/// Bytes of a [`MotorPacket`]: 4 floats.
pub const MOTOR_PACKET_LEN: usize = 4 * 4;
/// RC channels the SITL reads (`SIMULATOR_MAX_RC_CHANNELS`, `target.h`
/// line 238).
pub const RC_CHANNELS: usize = 16;

/// A datagram of the wrong length.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("a {what} datagram is {expected} bytes, got {got}")]
pub struct WireError {
    /// Which packet.
    pub what: &'static str,
    /// Its length.
    pub expected: usize,
    /// The datagram's.
    pub got: usize,
}

/// `fdm_packet`, field for field, as the firmware reads it. The frames and
/// signs are documented in [`crate::sensing`], which fills it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdmPacket {
    /// `timestamp`, s: the firmware's clock follows it ([`crate::sensing`]).
    pub timestamp: f64,
    /// `imu_angular_velocity_rpy`, rad/s.
    pub imu_angular_velocity_rpy: [f64; 3],
    /// `imu_linear_acceleration_xyz`, m/s².
    pub imu_linear_acceleration_xyz: [f64; 3],
    /// `imu_orientation_quat`: w, x, y, z.
    pub imu_orientation_quat: [f64; 4],
    /// `velocity_xyz`, m/s.
    pub velocity_xyz: [f64; 3],
    /// `position_xyz`: longitude (deg), latitude (deg), altitude (m) for
    /// the virtual GPS.
    pub position_xyz: [f64; 3],
    /// `pressure`, Pa.
    pub pressure: f64,
}

impl FdmPacket {
    /// The 144 bytes, in the struct's field order.
    #[must_use]
    pub fn encode(&self) -> [u8; FDM_PACKET_LEN] {
        let mut out = [0u8; FDM_PACKET_LEN];
        let fields = self.fields();
        for (chunk, v) in out.chunks_exact_mut(8).zip(fields) {
            chunk.copy_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// The packet of `bytes`.
    ///
    /// # Errors
    /// [`WireError`] unless `bytes` is 144 bytes long.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        check("state (fdm_packet)", FDM_PACKET_LEN, bytes)?;
        let mut f = [0.0; 18];
        for (v, chunk) in f.iter_mut().zip(bytes.chunks_exact(8)) {
            *v = f64::from_le_bytes(chunk.try_into().expect("8 bytes"));
        }
        Ok(Self {
            timestamp: f[0],
            imu_angular_velocity_rpy: [f[1], f[2], f[3]],
            imu_linear_acceleration_xyz: [f[4], f[5], f[6]],
            imu_orientation_quat: [f[7], f[8], f[9], f[10]],
            velocity_xyz: [f[11], f[12], f[13]],
            position_xyz: [f[14], f[15], f[16]],
            pressure: f[17],
        })
    }

    fn fields(&self) -> [f64; 18] {
        let (g, a, q, v, p) = (
            self.imu_angular_velocity_rpy,
            self.imu_linear_acceleration_xyz,
            self.imu_orientation_quat,
            self.velocity_xyz,
            self.position_xyz,
        );
        [
            self.timestamp,
            g[0],
            g[1],
            g[2],
            a[0],
            a[1],
            a[2],
            q[0],
            q[1],
            q[2],
            q[3],
            v[0],
            v[1],
            v[2],
            p[0],
            p[1],
            p[2],
            self.pressure,
        ]
    }
}

/// `rc_packet`: a timestamp (unused by the firmware: `readRCSITL` returns
/// `rcPkt.channels[channel]` and nothing reads `rcPkt.timestamp` but a
/// boot message, `sitl.c` lines 247–251, 264) and 16 channels in µs, in the
/// receiver's order (AETR by default: [`crate::rc`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RcPacket {
    /// s.
    pub timestamp: f64,
    /// µs, receiver order.
    pub channels: [u16; RC_CHANNELS],
}

impl RcPacket {
    /// The 40 bytes.
    #[must_use]
    pub fn encode(&self) -> [u8; RC_PACKET_LEN] {
        let mut out = [0u8; RC_PACKET_LEN];
        out[..8].copy_from_slice(&self.timestamp.to_le_bytes());
        for (chunk, c) in out[8..].chunks_exact_mut(2).zip(self.channels) {
            chunk.copy_from_slice(&c.to_le_bytes());
        }
        out
    }

    /// The packet of `bytes`.
    ///
    /// # Errors
    /// [`WireError`] unless `bytes` is 40 bytes long.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        check("RC (rc_packet)", RC_PACKET_LEN, bytes)?;
        let mut channels = [0u16; RC_CHANNELS];
        for (c, chunk) in channels.iter_mut().zip(bytes[8..].chunks_exact(2)) {
            *c = u16::from_le_bytes([chunk[0], chunk[1]]);
        }
        Ok(Self {
            timestamp: f64::from_le_bytes(bytes[..8].try_into().expect("8 bytes")),
            channels,
        })
    }
}

/// `servo_packet`: the four motor outputs as the SITL sends them, in [0, 1]
/// (3D mode: [−1, 1]), in the packet's own motor order ([`crate::esc`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorPacket {
    /// `motor_speed[4]`.
    pub motor_speed: [f32; 4],
}

impl MotorPacket {
    /// The 16 bytes.
    #[must_use]
    pub fn encode(&self) -> [u8; MOTOR_PACKET_LEN] {
        let mut out = [0u8; MOTOR_PACKET_LEN];
        for (chunk, m) in out.chunks_exact_mut(4).zip(self.motor_speed) {
            chunk.copy_from_slice(&m.to_le_bytes());
        }
        out
    }

    /// The packet of `bytes`.
    ///
    /// # Errors
    /// [`WireError`] unless `bytes` is 16 bytes long.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        check("motor (servo_packet)", MOTOR_PACKET_LEN, bytes)?;
        let mut motor_speed = [0.0f32; 4];
        for (m, chunk) in motor_speed.iter_mut().zip(bytes.chunks_exact(4)) {
            *m = f32::from_le_bytes(chunk.try_into().expect("4 bytes"));
        }
        Ok(Self { motor_speed })
    }
}

fn check(what: &'static str, expected: usize, bytes: &[u8]) -> Result<(), WireError> {
    if bytes.len() == expected {
        Ok(())
    } else {
        Err(WireError {
            what,
            expected,
            got: bytes.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fdm_fields_sit_at_the_struct_offsets() {
        let p = FdmPacket {
            timestamp: 1.0,
            imu_angular_velocity_rpy: [2.0, 3.0, 4.0],
            imu_linear_acceleration_xyz: [5.0, 6.0, 7.0],
            imu_orientation_quat: [8.0, 9.0, 10.0, 11.0],
            velocity_xyz: [12.0, 13.0, 14.0],
            position_xyz: [15.0, 16.0, 17.0],
            pressure: 18.0,
        };
        let b = p.encode();
        // Field k (in declaration order) is the k-th double: the C struct
        // of doubles has no padding.
        for k in 0..18 {
            let v = f64::from_le_bytes(b[8 * k..8 * k + 8].try_into().unwrap());
            assert_eq!(v, (k + 1) as f64, "field {k}");
        }
        assert_eq!(FdmPacket::decode(&b).unwrap(), p);
    }

    #[test]
    fn rc_channels_follow_the_timestamp() {
        let mut channels = [0u16; RC_CHANNELS];
        for (k, c) in channels.iter_mut().enumerate() {
            *c = 1000 + k as u16;
        }
        let p = RcPacket {
            timestamp: -2.5,
            channels,
        };
        let b = p.encode();
        assert_eq!(&b[..8], &(-2.5f64).to_le_bytes());
        assert_eq!(&b[8..10], &1000u16.to_le_bytes());
        assert_eq!(&b[38..40], &1015u16.to_le_bytes());
        assert_eq!(RcPacket::decode(&b).unwrap(), p);
    }

    #[test]
    fn motor_packet_round_trips() {
        let p = MotorPacket {
            motor_speed: [0.0, 0.055, 0.5, 1.0],
        };
        assert_eq!(MotorPacket::decode(&p.encode()).unwrap(), p);
    }

    #[test]
    fn wrong_lengths_name_the_packet() {
        let e = FdmPacket::decode(&[0; 143]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a state (fdm_packet) datagram is 144 bytes, got 143"
        );
        assert!(RcPacket::decode(&[0; 41]).is_err());
        assert!(MotorPacket::decode(&[0; 15]).is_err());
        assert!(MotorPacket::decode(&[]).is_err());
    }
}
