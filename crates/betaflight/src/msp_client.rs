//! An MSP client over the SITL's TCP UART: one request at a time, each
//! answer awaited for a bounded time.
//!
//! The SITL's UART1 accepts one TCP client at a time (a second is closed at
//! once: `onAccept`, `drivers/serial_tcp.c` 70–87), and the same port
//! carries the CLI: configure first ([`crate::configurator`]), then open
//! this client.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use thiserror::Error;

use crate::messages::{
    Attitude, FcStatus, ModeRange, MspRawImu, ShortPayload, command, decode_motors, decode_rc,
    decode_rtc, encode_set_rtc,
};
use crate::msp::{Decoder, Direction, encode_request};

/// What can go wrong talking MSP.
#[derive(Debug, Error)]
pub enum MspError {
    /// The connection could not be made or broke.
    #[error("MSP on {addr}: {what}: {source}")]
    Io {
        /// The firmware's address.
        addr: SocketAddr,
        /// What was being done.
        what: &'static str,
        /// The error.
        source: std::io::Error,
    },
    /// No answer in time.
    #[error("MSP on {addr}: no answer to command {command} within {after:?}")]
    Timeout {
        /// The firmware's address.
        addr: SocketAddr,
        /// The command asked.
        command: u8,
        /// The wait.
        after: Duration,
    },
    /// The firmware closed the connection.
    #[error("MSP on {addr}: the firmware closed the connection (it exits on reboot)")]
    Closed {
        /// The firmware's address.
        addr: SocketAddr,
    },
    /// The firmware does not know the command.
    #[error("MSP on {addr}: the firmware refused command {command}")]
    Refused {
        /// The firmware's address.
        addr: SocketAddr,
        /// The command.
        command: u8,
    },
    /// The answer was too short for its layout.
    #[error("MSP on {addr}: {source}")]
    Short {
        /// The firmware's address.
        addr: SocketAddr,
        /// Which message and how short.
        source: ShortPayload,
    },
}

/// An open MSP connection.
#[derive(Debug)]
pub struct MspClient {
    addr: SocketAddr,
    stream: TcpStream,
    decoder: Decoder,
    timeout: Duration,
    box_ids: Option<Vec<u8>>,
}

impl MspClient {
    /// Connects to `addr`, waiting at most `timeout` for the connection and
    /// for each answer after.
    ///
    /// # Errors
    /// [`MspError::Io`] when nothing accepts the connection.
    pub fn connect(addr: SocketAddr, timeout: Duration) -> Result<Self, MspError> {
        let io = |what, source| MspError::Io { addr, what, source };
        let stream = TcpStream::connect_timeout(&addr, timeout).map_err(|e| io("connect", e))?;
        stream.set_nodelay(true).map_err(|e| io("set_nodelay", e))?;
        Ok(Self {
            addr,
            stream,
            decoder: Decoder::new(),
            timeout,
            box_ids: None,
        })
    }

    /// The payload of the answer to `command` with `payload` (frames of
    /// other commands that arrive first are skipped).
    ///
    /// # Errors
    /// [`MspError::Timeout`] after the client's timeout,
    /// [`MspError::Refused`], [`MspError::Closed`], [`MspError::Io`].
    pub fn request(&mut self, command: u8, payload: &[u8]) -> Result<Vec<u8>, MspError> {
        let addr = self.addr;
        let io = |what, source| MspError::Io { addr, what, source };
        self.stream
            .write_all(&encode_request(command, payload))
            .map_err(|e| io("write", e))?;
        let deadline = Instant::now() + self.timeout;
        let mut buf = [0u8; 1024];
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Err(MspError::Timeout {
                    addr,
                    command,
                    after: self.timeout,
                });
            }
            self.stream
                .set_read_timeout(Some(left))
                .map_err(|e| io("set_read_timeout", e))?;
            let n = match self.stream.read(&mut buf) {
                Ok(0) => return Err(MspError::Closed { addr }),
                Ok(n) => n,
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) =>
                {
                    continue;
                }
                Err(e) => return Err(io("read", e)),
            };
            for f in self.decoder.push(&buf[..n]) {
                if f.command != command {
                    continue;
                }
                match f.direction {
                    Direction::Reply => return Ok(f.payload),
                    Direction::Refused => return Err(MspError::Refused { addr, command }),
                    Direction::Request => {}
                }
            }
        }
    }

    fn short(&self, source: ShortPayload) -> MspError {
        MspError::Short {
            addr: self.addr,
            source,
        }
    }

    /// MSP_STATUS_EX: modes and arming-disable flags (MSP_BOXIDS asked once,
    /// on the first call, to name the mode bits).
    ///
    /// # Errors
    /// As [`MspClient::request`]; [`MspError::Short`].
    pub fn status(&mut self) -> Result<FcStatus, MspError> {
        if self.box_ids.is_none() {
            self.box_ids = Some(self.request(command::BOXIDS, &[])?);
        }
        let p = self.request(command::STATUS_EX, &[])?;
        FcStatus::decode(&p, self.box_ids.as_deref().unwrap_or(&[])).map_err(|e| self.short(e))
    }

    /// MSP_RC: the channels as Betaflight sees them (its order: roll, pitch,
    /// yaw, throttle, AUX1, …), µs.
    ///
    /// # Errors
    /// As [`MspClient::request`].
    pub fn rc(&mut self) -> Result<Vec<u16>, MspError> {
        Ok(decode_rc(&self.request(command::RC, &[])?))
    }

    /// MSP_MODE_RANGES: the mode activation conditions.
    ///
    /// # Errors
    /// As [`MspClient::request`].
    pub fn mode_ranges(&mut self) -> Result<Vec<ModeRange>, MspError> {
        Ok(ModeRange::decode_all(
            &self.request(command::MODE_RANGES, &[])?,
        ))
    }

    /// MSP_ATTITUDE.
    ///
    /// # Errors
    /// As [`MspClient::request`]; [`MspError::Short`].
    pub fn attitude(&mut self) -> Result<Attitude, MspError> {
        let p = self.request(command::ATTITUDE, &[])?;
        Attitude::decode(&p).map_err(|e| self.short(e))
    }

    /// MSP_RAW_IMU.
    ///
    /// # Errors
    /// As [`MspClient::request`]; [`MspError::Short`].
    pub fn raw_imu(&mut self) -> Result<MspRawImu, MspError> {
        let p = self.request(command::RAW_IMU, &[])?;
        MspRawImu::decode(&p).map_err(|e| self.short(e))
    }

    /// MSP_MOTOR: the 8 outputs in Betaflight's motor order.
    ///
    /// # Errors
    /// As [`MspClient::request`]; [`MspError::Short`].
    pub fn motors(&mut self) -> Result<[u16; 8], MspError> {
        let p = self.request(command::MOTOR, &[])?;
        decode_motors(&p).map_err(|e| self.short(e))
    }

    /// Sets the firmware's real-time clock to `ms` (ms since 1970).
    ///
    /// # Errors
    /// As [`MspClient::request`].
    pub fn set_clock_ms(&mut self, ms: u64) -> Result<(), MspError> {
        self.request(command::SET_RTC, &encode_set_rtc(ms))
            .map(|_| ())
    }

    /// The firmware's real-time clock, ms since 1970 (`None` before
    /// [`MspClient::set_clock_ms`]): it runs on the firmware's own clock,
    /// so two readings give how far the firmware's time advanced.
    ///
    /// # Errors
    /// As [`MspClient::request`]; [`MspError::Short`].
    pub fn clock_ms(&mut self) -> Result<Option<u64>, MspError> {
        let p = self.request(command::RTC, &[])?;
        decode_rtc(&p).map_err(|e| self.short(e))
    }
}
