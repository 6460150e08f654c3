//! The Betaflight SITL adapter: [`FirmwareAdapter`] over its three UDP
//! ports.
//!
//! **Motor order.** Betaflight's QUADX motors are 1 rear right, 2 front
//! right, 3 rear left, 4 front left (`mixerQuadX`, `flight/mixer_init.c`
//! 76–81), and the SITL reorders them in the packet as Gazebo's ArduCopter
//! plugin expects: `motor_speed[3] = M1, [0] = M2, [1] = M3, [2] = M4`
//! (`pwmCompleteMotorUpdate`, `sitl.c` 602–605). So the packet is front
//! right, rear left, front left, rear right, and quatcopter's rotors
//! (eq. 3: 1 front left, 2 rear left, 3 rear right, 4 front right) are
//! packet entries 2, 1, 3, 0.
//!
//! **Spin directions.** quatcopter's rotors 1 and 3 (front left, rear
//! right) turn counter-clockwise seen from above, 2 and 4 clockwise
//! (`docs/conventions.md`). Betaflight's default ("props in") is the
//! mirror: it speeds up rear right and front left for a positive (nose
//! left, FLU) yaw (`mixer.c` 717–719 negate the yaw PID unless
//! `yaw_motors_reversed`, then `mixerQuadX`'s yaw column), which on this
//! airframe *adds* to a yaw error. The airframe is Betaflight's "props
//! out": `set yaw_motors_reversed = ON` ([`crate::setup`] sends it).
//!
//! **Answers.** The firmware runs its gyro, PID and motor tasks only on a
//! *new* gyro sample: `virtualGyroRead` consumes the sample `updateState`
//! publishes (`accgyro_virtual.c` 55–80) and `gyroUpdateSensor` returns
//! early without one (`sensors/gyro.c` 381–386), so each state packet is
//! one gyro sample and one PID iteration, and at most one motor packet
//! comes back for it (`updateLock`, `sitl.c` 226 and 608). The first
//! packet after the clock pairing starts (its first packet, or one after
//! 500 ms of silence) is answered at once by the receiving thread
//! (`sendMotorUpdate`, `sitl.c` 136–141) and returns *without* setting
//! `last_ts`, the wall time of the previous packet (a `static struct
//! timespec`, zero at start: `sitl.c` 130). The next packet then computes
//! `simRate = Δtimestamp / (now − last_ts)` (`sitl.c` 212–217) over the
//! machine's whole uptime (CLOCK_MONOTONIC since boot): about 10⁻⁷ after an
//! hour of uptime, which all but stops the firmware's clock, so its
//! scheduler runs nothing and nothing answers (reproduced here every time:
//! the second packet is never answered, the third only after a long
//! crawl). So the adapter starts each pairing ([`PAIRING_GAP`]) by sending
//! the first state **twice**: the copy takes the normal path with
//! Δtimestamp = 0, which sets `last_ts` and leaves `simRate` alone (it is
//! only updated for 0 < Δ < 20 ms, `sitl.c` 212). And a state packet left
//! without an answer for [`RESEND_AFTER`] while the bridge waits is sent
//! again, with the same timestamp (again Δ = 0: the sample is published
//! again, the clock rate untouched); not sooner, because each copy earns
//! its own answer, and a late answer taken for the next state's would send
//! that one too early (below, and [`crate::bridge`]). Answers that arrived
//! before a state was sent are never taken as its answer.
//!
//! **Timestamps** are chosen by [`ClockSteer`] to keep the firmware's clock
//! on the simulated time, not copied from it ([`crate::clock`]).
//!
//! **Garbage.** Datagrams of the wrong length on the motor port are
//! counted ([`BetaflightSitl::dropped`]) and ignored; so are packets from
//! any sender: the SITL is the only one expected on 127.0.0.1.

use std::net::{Ipv4Addr, SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use nalgebra::Vector4;
use quatcopter_core::environment::geodetic::Origin;
use thiserror::Error;

use crate::adapter::{Actuators, AdapterError, FirmwareAdapter, FirmwareClock};
use crate::clock::ClockSteer;
use crate::rc::RcChannels;
use crate::sensing::{Sensed, fdm_packet};
use crate::wire::{FDM_PACKET_LEN, MOTOR_PORT, MotorPacket, RC_PORT, RcPacket, STATE_PORT};

/// A silence after which the next state starts a new clock pairing: the
/// SITL restarts it after 500 ms (`sitl.c` 136); a margin below that.
pub const PAIRING_GAP: Duration = Duration::from_millis(400);

/// How long to wait for an answer before sending the state again.
pub const RESEND_AFTER: Duration = Duration::from_millis(25);

/// quatcopter's rotor *k* (0-based) is entry `PACKET_OF_ROTOR[k]` of the
/// SITL's motor packet (module docs).
pub const PACKET_OF_ROTOR: [usize; 4] = [2, 1, 3, 0];

/// The adapter's failures.
#[derive(Debug, Error)]
pub enum SitlLinkError {
    /// The motor port is taken.
    #[error(
        "UDP port {MOTOR_PORT} (where the Betaflight SITL sends its motor outputs) is already in use: another Betaflight bridge (or simulator) is running"
    )]
    MotorPortInUse(#[source] std::io::Error),
    /// A socket operation failed.
    #[error("Betaflight SITL link: {what}: {source}")]
    Io {
        /// What was being done.
        what: &'static str,
        /// The error.
        source: std::io::Error,
    },
}

/// The UDP link to a Betaflight SITL on this machine.
#[derive(Debug)]
pub struct BetaflightSitl {
    out: UdpSocket,
    motors: UdpSocket,
    state_to: SocketAddr,
    rc_to: SocketAddr,
    origin: Origin,
    latest: Option<Actuators>,
    received: u64,
    dropped: u64,
    last_state: Option<[u8; FDM_PACKET_LEN]>,
    last_sent: Option<Instant>,
    epoch: Instant,
    steer: ClockSteer,
    /// Answers received when the last state was sent.
    answered_before: u64,
    resent: u64,
}

impl BetaflightSitl {
    /// Binds the motor port and aims state and RC at the SITL's ports;
    /// positions are sent as geodetic around `origin`.
    ///
    /// # Errors
    /// [`SitlLinkError::MotorPortInUse`], [`SitlLinkError::Io`].
    pub fn open(origin: Origin) -> Result<Self, SitlLinkError> {
        let io = |what, source| SitlLinkError::Io { what, source };
        let motors = UdpSocket::bind((Ipv4Addr::UNSPECIFIED, MOTOR_PORT))
            .map_err(SitlLinkError::MotorPortInUse)?;
        let out = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).map_err(|e| io("bind", e))?;
        Ok(Self {
            out,
            motors,
            state_to: SocketAddr::from((Ipv4Addr::LOCALHOST, STATE_PORT)),
            rc_to: SocketAddr::from((Ipv4Addr::LOCALHOST, RC_PORT)),
            origin,
            latest: None,
            received: 0,
            dropped: 0,
            last_state: None,
            last_sent: None,
            epoch: Instant::now(),
            steer: ClockSteer::new(),
            answered_before: 0,
            resent: 0,
        })
    }

    /// Malformed datagrams ignored on the motor port.
    #[must_use]
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// The latest actuator commands (quatcopter's rotor order).
    #[must_use]
    pub fn latest(&self) -> Option<Actuators> {
        self.latest
    }

    /// The adapter's estimate of the firmware's clock minus the simulated
    /// time, s ([`ClockSteer::error`]).
    #[must_use]
    pub fn clock_error(&self) -> f64 {
        self.steer.error()
    }

    /// State packets sent again while waiting for an answer (module docs).
    #[must_use]
    pub fn resent(&self) -> u64 {
        self.resent
    }

    fn take(&mut self, bytes: &[u8]) {
        match MotorPacket::decode(bytes) {
            Ok(p) => {
                self.received += 1;
                let m = p.motor_speed.map(f64::from);
                self.latest = Some(Actuators {
                    motors: Vector4::from_fn(|k, _| m[PACKET_OF_ROTOR[k]]),
                    fresh: false,
                });
            }
            Err(_) => self.dropped += 1,
        }
    }

    /// Reads every datagram waiting, without blocking.
    fn drain(&mut self) -> Result<(), SitlLinkError> {
        let io = |what, source| SitlLinkError::Io { what, source };
        self.motors
            .set_nonblocking(true)
            .map_err(|e| io("set_nonblocking", e))?;
        let mut buf = [0u8; 64];
        loop {
            match self.motors.recv(&mut buf) {
                Ok(n) => self.take(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => return Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {}
                Err(e) => return Err(io("recv", e)),
            }
        }
    }

    fn wait_one(&mut self, left: Duration) -> Result<(), SitlLinkError> {
        let io = |what, source| SitlLinkError::Io { what, source };
        self.motors
            .set_nonblocking(false)
            .map_err(|e| io("set_nonblocking", e))?;
        self.motors
            .set_read_timeout(Some(left.max(Duration::from_micros(1))))
            .map_err(|e| io("set_read_timeout", e))?;
        let mut buf = [0u8; 64];
        match self.motors.recv(&mut buf) {
            Ok(n) => {
                self.take(&buf[..n]);
                Ok(())
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::ConnectionRefused
                ) =>
            {
                Ok(())
            }
            Err(e) => Err(io("recv", e)),
        }
    }
}

impl FirmwareAdapter for BetaflightSitl {
    fn name(&self) -> &'static str {
        "Betaflight SITL"
    }

    fn clock(&self) -> FirmwareClock {
        FirmwareClock::FollowsTimestamps
    }

    fn send_state(&mut self, time: f64, sensed: &Sensed) -> Result<(), AdapterError> {
        // Whatever came before this state is no answer to it.
        self.drain()?;
        self.answered_before = self.received;
        let now = Instant::now();
        let stamp = self
            .steer
            .timestamp(now.duration_since(self.epoch).as_secs_f64(), time);
        let p = fdm_packet(stamp, sensed, &self.origin).encode();
        self.last_state = Some(p);
        // A new pairing (first packet, or after a silence the firmware
        // takes as a restart): the packet twice (module docs).
        let copies = if self
            .last_sent
            .is_none_or(|t| now.duration_since(t) > PAIRING_GAP)
        {
            2
        } else {
            1
        };
        self.last_sent = Some(now);
        for _ in 0..copies {
            self.out
                .send_to(&p, self.state_to)
                .map_err(|source| SitlLinkError::Io {
                    what: "send the state",
                    source,
                })?;
        }
        Ok(())
    }

    fn send_rc(&mut self, time: f64, rc: &RcChannels) -> Result<(), AdapterError> {
        let p = RcPacket {
            timestamp: time,
            channels: rc.channels(),
        }
        .encode();
        self.out
            .send_to(&p, self.rc_to)
            .map_err(|source| SitlLinkError::Io {
                what: "send RC",
                source,
            })?;
        Ok(())
    }

    fn actuators(&mut self, wait: Duration) -> Result<Option<Actuators>, AdapterError> {
        let deadline = Instant::now() + wait;
        let mut resend_at = Instant::now() + RESEND_AFTER;
        self.drain()?;
        while self.received <= self.answered_before {
            let now = Instant::now();
            let left = deadline.saturating_duration_since(now);
            if left.is_zero() {
                break;
            }
            if now >= resend_at
                && let Some(p) = self.last_state
            {
                // The same timestamp: Δ = 0 leaves the firmware's clock rate
                // as it was and republishes the gyro sample.
                self.out
                    .send_to(&p, self.state_to)
                    .map_err(|source| SitlLinkError::Io {
                        what: "send the state again",
                        source,
                    })?;
                self.resent += 1;
                self.steer
                    .resent(now.duration_since(self.epoch).as_secs_f64());
                resend_at = now + RESEND_AFTER;
            }
            self.wait_one(left.min(resend_at.saturating_duration_since(now)))?;
            self.drain()?;
        }
        let fresh = self.received > self.answered_before;
        Ok(self.latest.map(|a| Actuators { fresh, ..a }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotors_take_the_packet_entries_of_their_corner() {
        // Packet: FR, RL, FL, RR. Ours: FL, RL, RR, FR.
        let packet = ["FR", "RL", "FL", "RR"];
        let ours: Vec<&str> = PACKET_OF_ROTOR.iter().map(|k| packet[*k]).collect();
        assert_eq!(ours, ["FL", "RL", "RR", "FR"]);
    }
}
