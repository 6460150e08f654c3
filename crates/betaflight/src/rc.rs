//! RC channels as a receiver hands them to Betaflight: sticks and switches
//! in µs, in the receiver's channel order.
//!
//! The SITL's receiver is the UDP RC packet ([`crate::wire::RcPacket`]):
//! `readRCSITL` returns `rcPkt.channels[channel]` for the raw channel
//! (`sitl.c` 253–257), and `readRxChannelsApplyRanges` maps Betaflight's
//! channel *i* to raw channel `rcmap[i]` for the first 8 (`rx/rx.c` 663):
//! with the default map `AETR1234`, the packet's order is roll (aileron),
//! pitch (elevator), **throttle**, yaw (rudder), AUX1, AUX2, … — while
//! Betaflight's own order, the one MSP_RC answers in, is roll, pitch,
//! **yaw**, throttle, AUX1, … (`rx/rx.h`).
//!
//! Stick signs, as Betaflight reads them (`updateRcCommands`, `fc/rc.c`
//! 762–791): roll, pitch and yaw are `µs − 1500` (`midrc`), positive for
//! stick right (roll: right wing down), stick forward (pitch: nose down)
//! and stick right (yaw: nose right; the firmware negates yaw to its
//! FLU gyro frame, `rc.c` 773). Throttle 1000 µs is low.
//!
//! **Link loss.** The SITL's receiver reports every frame complete
//! (`rxRCFrameStatus` returns `RX_FRAME_COMPLETE`, `sitl.c` 259–263) and
//! keeps the last packet: an RC stream that stops is *not* seen as lost.
//! A receiver that has lost its link and outputs no pulses is what
//! Betaflight detects (`isPulseValid`, `rx.c` 712–756: a flight channel
//! outside `rx_min_usec`..`rx_max_usec` for 300 ms drops
//! `rxFlightChannelsValid` and starts its failsafe): [`RcChannels::LOST`]
//! is that receiver's output, every channel 0 µs.
//!
//! ```
//! use quatcopter_betaflight::rc::{RcChannels, Sticks};
//! let rc = RcChannels::from_sticks(&Sticks { roll: 0.5, pitch: 0.0, yaw: -1.0, throttle: 0.25 })
//!     .with_aux(0, true);
//! assert_eq!(&rc.channels()[..5], &[1750, 1500, 1250, 1000, 2000]);
//! ```

use crate::wire::RC_CHANNELS;

/// µs of a centred stick (`midrc`).
pub const MID_US: u16 = 1500;
/// µs of a stick at its low end, and of a switch off.
pub const LOW_US: u16 = 1000;
/// µs of a stick at its high end, and of a switch on.
pub const HIGH_US: u16 = 2000;
/// Channels before the AUX channels (roll, pitch, throttle, yaw).
pub const STICK_CHANNELS: usize = 4;
/// AUX channels the packet carries (AUX1 … AUX12).
pub const AUX_CHANNELS: usize = RC_CHANNELS - STICK_CHANNELS;

/// The four sticks, normalised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sticks {
    /// −1 (full left) … 1 (full right: right wing down).
    pub roll: f64,
    /// −1 (full back: nose up) … 1 (full forward: nose down).
    pub pitch: f64,
    /// −1 (full left) … 1 (full right: nose right).
    pub yaw: f64,
    /// 0 (low) … 1 (full).
    pub throttle: f64,
}

impl Sticks {
    /// Sticks centred, throttle low.
    pub const IDLE: Sticks = Sticks {
        roll: 0.0,
        pitch: 0.0,
        yaw: 0.0,
        throttle: 0.0,
    };
}

/// The 16 channels in the receiver's AETR order, µs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RcChannels([u16; RC_CHANNELS]);

impl RcChannels {
    /// What a receiver without a link outputs: no pulses (0 µs on every
    /// channel), which Betaflight's failsafe detects (module docs).
    pub const LOST: RcChannels = RcChannels([0; RC_CHANNELS]);

    /// `sticks` (clamped to their ranges) with every AUX switch off.
    #[must_use]
    pub fn from_sticks(sticks: &Sticks) -> Self {
        let mut c = [LOW_US; RC_CHANNELS];
        let centred = |v: f64| (f64::from(MID_US) + 500.0 * v.clamp(-1.0, 1.0)).round() as u16;
        c[0] = centred(sticks.roll);
        c[1] = centred(sticks.pitch);
        c[2] = (f64::from(LOW_US) + 1000.0 * sticks.throttle.clamp(0.0, 1.0)).round() as u16;
        c[3] = centred(sticks.yaw);
        Self(c)
    }

    /// Raw channels, µs, AETR order.
    #[must_use]
    pub fn from_raw(channels: [u16; RC_CHANNELS]) -> Self {
        Self(channels)
    }

    /// AUX*n+1* (`aux` from 0) switched on (2000 µs) or off (1000 µs);
    /// an `aux` beyond [`AUX_CHANNELS`] changes nothing.
    #[must_use]
    pub fn with_aux(mut self, aux: usize, on: bool) -> Self {
        if let Some(c) = self.0.get_mut(STICK_CHANNELS + aux) {
            *c = if on { HIGH_US } else { LOW_US };
        }
        self
    }

    /// The sticks replaced by `sticks`, the AUX channels kept.
    #[must_use]
    pub fn with_sticks(self, sticks: &Sticks) -> Self {
        let mut c = Self::from_sticks(sticks).0;
        c[STICK_CHANNELS..].copy_from_slice(&self.0[STICK_CHANNELS..]);
        Self(c)
    }

    /// The channels, µs, AETR order.
    #[must_use]
    pub fn channels(&self) -> [u16; RC_CHANNELS] {
        self.0
    }
}

impl Default for RcChannels {
    /// Sticks centred, throttle low, switches off.
    fn default() -> Self {
        Self::from_sticks(&Sticks::IDLE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_map_to_aetr_microseconds() {
        let rc = RcChannels::from_sticks(&Sticks {
            roll: -1.0,
            pitch: 1.0,
            yaw: 0.2,
            throttle: 1.0,
        });
        assert_eq!(&rc.channels()[..4], &[1000, 2000, 2000, 1600]);
        // Out of range is clamped, never wrapped.
        let rc = RcChannels::from_sticks(&Sticks {
            roll: 7.0,
            pitch: f64::NEG_INFINITY,
            yaw: 0.0,
            throttle: -3.0,
        });
        assert_eq!(&rc.channels()[..4], &[2000, 1000, 1000, 1500]);
    }

    #[test]
    fn switches_and_sticks_are_independent() {
        let rc = RcChannels::default()
            .with_aux(0, true)
            .with_aux(11, true)
            .with_aux(12, true);
        assert_eq!(rc.channels()[4], 2000);
        assert_eq!(rc.channels()[15], 2000);
        let rc = rc.with_sticks(&Sticks {
            throttle: 0.5,
            ..Sticks::IDLE
        });
        assert_eq!(rc.channels()[2], 1500);
        assert_eq!(rc.channels()[4], 2000);
        assert_eq!(rc.with_aux(0, false).channels()[4], 1000);
    }
}
