//! MSP v1 framing (MultiWii Serial Protocol, as Betaflight speaks it).
//!
//! A frame is `$`, `M`, a direction (`<` to the flight controller, `>` its
//! reply, `!` its refusal of an unknown command), the payload size (u8),
//! the command (u8), the payload and a checksum: the XOR of the size, the
//! command and every payload byte. A payload of 255 bytes or more is a
//! "jumbo" frame: size 255, then the real size as a little-endian u16
//! (also XORed into the checksum). Betaflight 4.6:
//! `src/main/msp/msp_serial.c` (`mspSerialEncode` 320–350,
//! `mspSerialProcessReceivedData`). Written here (about 150 lines with
//! tests) rather than taken from a crate: the one MSP crate on crates.io,
//! `multiwii_serial_protocol_v2`, is iNav-oriented and brings its own
//! struct-packing stack for what is five header bytes and an XOR.
//!
//! ```
//! use quatcopter_betaflight::msp::{encode_request, Decoder, Direction};
//! let bytes = encode_request(108, &[]); // MSP_ATTITUDE
//! assert_eq!(bytes, b"$M<\x00\x6c\x6c");
//! // A reply, split anywhere, decodes once complete.
//! let reply = b"$M>\x06\x6c\x0a\x00\xf6\xff\x2d\x00\x44";
//! let mut d = Decoder::new();
//! assert!(d.push(&reply[..4]).is_empty());
//! let frames = d.push(&reply[4..]);
//! assert_eq!(frames.len(), 1);
//! assert_eq!(frames[0].direction, Direction::Reply);
//! assert_eq!(frames[0].payload, [10, 0, 246, 255, 45, 0]);
//! ```

/// Which way a frame goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// `<`: to the flight controller.
    Request,
    /// `>`: its answer.
    Reply,
    /// `!`: it does not know the command.
    Refused,
}

/// One decoded frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MspFrame {
    /// Its direction.
    pub direction: Direction,
    /// The command.
    pub command: u8,
    /// The payload.
    pub payload: Vec<u8>,
}

/// Payloads from this size on travel as jumbo frames.
const JUMBO: usize = 255;

/// The request frame of `command` with `payload`.
#[must_use]
pub fn encode_request(command: u8, payload: &[u8]) -> Vec<u8> {
    encode(Direction::Request, command, payload)
}

/// A frame of `direction` (for tests and for answering as a flight
/// controller would).
#[must_use]
pub fn encode(direction: Direction, command: u8, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 9);
    out.extend_from_slice(b"$M");
    out.push(match direction {
        Direction::Request => b'<',
        Direction::Reply => b'>',
        Direction::Refused => b'!',
    });
    let start = out.len();
    if payload.len() >= JUMBO {
        out.push(JUMBO as u8);
        out.push(command);
        out.extend_from_slice(&(payload.len() as u16).to_le_bytes());
    } else {
        out.push(payload.len() as u8);
        out.push(command);
    }
    out.extend_from_slice(payload);
    let checksum = out[start..].iter().fold(0u8, |c, b| c ^ b);
    out.push(checksum);
    out
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    Dollar,
    M,
    Direction,
    Size,
    Command,
    JumboLow,
    JumboHigh,
    Payload,
    Checksum,
}

/// A streaming decoder: bytes in, whole frames out. Garbage between frames
/// and frames with a bad checksum are skipped (counted in
/// [`Decoder::dropped`]); nothing it is fed can make it fail or grow
/// beyond one frame (at most 65 535 payload bytes).
#[derive(Debug, Clone)]
pub struct Decoder {
    stage: Stage,
    direction: Direction,
    size: usize,
    command: u8,
    checksum: u8,
    payload: Vec<u8>,
    dropped: u64,
}

impl Default for Decoder {
    fn default() -> Self {
        Self::new()
    }
}

impl Decoder {
    /// A decoder waiting for a `$`.
    #[must_use]
    pub fn new() -> Self {
        Self {
            stage: Stage::Dollar,
            direction: Direction::Reply,
            size: 0,
            command: 0,
            checksum: 0,
            payload: Vec::new(),
            dropped: 0,
        }
    }

    /// Frames whose checksum did not match, and bytes of broken headers.
    #[must_use]
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Feeds `bytes`; returns the frames they complete.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<MspFrame> {
        let mut frames = Vec::new();
        for &b in bytes {
            if let Some(f) = self.byte(b) {
                frames.push(f);
            }
        }
        frames
    }

    fn byte(&mut self, b: u8) -> Option<MspFrame> {
        match self.stage {
            Stage::Dollar => {
                if b == b'$' {
                    self.stage = Stage::M;
                }
            }
            Stage::M => {
                self.stage = if b == b'M' {
                    Stage::Direction
                } else {
                    self.broken()
                }
            }
            Stage::Direction => {
                self.direction = match b {
                    b'<' => Direction::Request,
                    b'>' => Direction::Reply,
                    b'!' => Direction::Refused,
                    _ => {
                        self.stage = self.broken();
                        return None;
                    }
                };
                self.stage = Stage::Size;
            }
            Stage::Size => {
                self.size = usize::from(b);
                self.checksum = b;
                self.stage = Stage::Command;
            }
            Stage::Command => {
                self.command = b;
                self.checksum ^= b;
                self.payload.clear();
                self.stage = if self.size == JUMBO {
                    Stage::JumboLow
                } else {
                    self.after_size()
                };
            }
            Stage::JumboLow => {
                self.size = usize::from(b);
                self.checksum ^= b;
                self.stage = Stage::JumboHigh;
            }
            Stage::JumboHigh => {
                self.size |= usize::from(b) << 8;
                self.checksum ^= b;
                self.stage = self.after_size();
            }
            Stage::Payload => {
                self.payload.push(b);
                self.checksum ^= b;
                if self.payload.len() == self.size {
                    self.stage = Stage::Checksum;
                }
            }
            Stage::Checksum => {
                self.stage = Stage::Dollar;
                if b == self.checksum {
                    return Some(MspFrame {
                        direction: self.direction,
                        command: self.command,
                        payload: core::mem::take(&mut self.payload),
                    });
                }
                self.dropped += 1;
            }
        }
        None
    }

    fn after_size(&self) -> Stage {
        if self.size == 0 {
            Stage::Checksum
        } else {
            Stage::Payload
        }
    }

    fn broken(&mut self) -> Stage {
        self.dropped += 1;
        Stage::Dollar
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_round_trip_in_every_direction_and_size() {
        for (dir, size) in [
            (Direction::Request, 0),
            (Direction::Reply, 1),
            (Direction::Reply, 254),
            (Direction::Reply, 255),
            (Direction::Refused, 0),
            (Direction::Reply, 1000),
        ] {
            let payload: Vec<u8> = (0..size).map(|k| (k * 7 % 256) as u8).collect();
            let bytes = encode(dir, 150, &payload);
            let mut d = Decoder::new();
            let frames = d.push(&bytes);
            assert_eq!(
                frames,
                vec![MspFrame {
                    direction: dir,
                    command: 150,
                    payload
                }],
                "size {size}"
            );
        }
    }

    #[test]
    fn jumbo_frames_carry_their_size_after_the_command() {
        let bytes = encode(Direction::Reply, 1, &[0u8; 300]);
        assert_eq!(&bytes[3..7], &[255, 1, 44, 1]);
        assert_eq!(bytes.len(), 3 + 4 + 300 + 1);
    }

    #[test]
    fn garbage_and_bad_checksums_are_skipped() {
        let good = encode(Direction::Reply, 105, &[1, 2, 3, 4]);
        let mut bad = good.clone();
        *bad.last_mut().unwrap() ^= 0xff;
        let mut stream = b"noise$X$M?".to_vec();
        stream.extend_from_slice(&bad);
        stream.extend_from_slice(b"\r\n# ");
        stream.extend_from_slice(&good);
        let mut d = Decoder::new();
        let frames = d.push(&stream);
        assert_eq!(frames.len(), 1);
        assert_eq!(frames[0].payload, [1, 2, 3, 4]);
        assert_eq!(d.dropped(), 3);
    }

    #[test]
    fn byte_at_a_time_is_the_same() {
        let bytes = encode(Direction::Reply, 34, &[9; 80]);
        let mut d = Decoder::new();
        let n: usize = bytes.iter().map(|b| d.push(&[*b]).len()).sum();
        assert_eq!(n, 1);
    }
}
