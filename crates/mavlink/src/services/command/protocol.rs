//! The command protocol every service's commands travel by: COMMAND_LONG
//! and COMMAND_INT decoded into one [`Request`] (positions in degrees, NaN
//! when not given, and the frame's altitude meaning), and its answer, a
//! COMMAND_ACK: `ACCEPTED`, `DENIED` followed by a STATUSTEXT with the
//! reason, or `UNSUPPORTED`.

use mavlink::dialects::common::{
    COMMAND_ACK_DATA, COMMAND_INT_DATA, COMMAND_LONG_DATA, MavCmd, MavFrame, MavMessage, MavResult,
};
use quatcopter_core::environment::geodetic::{Geodetic, from_e7};

use crate::services::{Client, Io};
use crate::site::Site;

/// A command, from COMMAND_LONG or COMMAND_INT.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Request {
    /// Which.
    pub(crate) command: MavCmd,
    /// param1 … param4.
    pub(crate) p: [f32; 4],
    /// Latitude, degrees (param5, or x × 10⁻⁷; NaN when not given).
    pub(crate) lat: f64,
    /// Longitude, degrees (param6, or y × 10⁻⁷; NaN when not given).
    pub(crate) lon: f64,
    /// Altitude, m (param7 or z): above mean sea level, or above home when
    /// `relative`.
    pub(crate) alt: f32,
    /// A COMMAND_INT in a `GLOBAL_RELATIVE_ALT` frame.
    pub(crate) relative: bool,
}

impl Request {
    /// A COMMAND_LONG's.
    pub(crate) fn long(c: &COMMAND_LONG_DATA) -> Self {
        Self {
            command: c.command,
            p: [c.param1, c.param2, c.param3, c.param4],
            lat: f64::from(c.param5),
            lon: f64::from(c.param6),
            alt: c.param7,
            relative: false,
        }
    }

    /// A COMMAND_INT's (`INT32_MAX` in x or y: not given).
    pub(crate) fn int(c: &COMMAND_INT_DATA) -> Self {
        let relative = matches!(
            c.frame,
            MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT | MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT
        );
        let deg = |v: i32| if v == i32::MAX { f64::NAN } else { from_e7(v) };
        Self {
            command: c.command,
            p: [c.param1, c.param2, c.param3, c.param4],
            lat: deg(c.x),
            lon: deg(c.y),
            alt: c.z,
            relative,
        }
    }
}

impl Request {
    /// The local height of the request's altitude (above mean sea level,
    /// or above home when `relative`); NaN keeps `keep`.
    pub(crate) fn local_z(&self, site: &Site, keep: f64) -> f64 {
        if !self.alt.is_finite() {
            return keep;
        }
        if self.relative {
            site.home_i().z + f64::from(self.alt)
        } else {
            site.local_z(f64::from(self.alt))
        }
    }

    /// The local point of the request's latitude and longitude (NaN or
    /// both 0: `keep`'s x and y).
    pub(crate) fn local_xy(&self, site: &Site, keep: [f64; 2]) -> [f64; 2] {
        if !(self.lat.is_finite() && self.lon.is_finite()) || (self.lat == 0.0 && self.lon == 0.0) {
            return keep;
        }
        let origin = site.origin();
        let l = origin.to_local(&Geodetic {
            latitude: self.lat,
            longitude: self.lon,
            altitude: origin.point().altitude,
        });
        [l.x, l.y]
    }
}

/// Answers `command` with `result`.
pub(crate) fn ack(io: &mut Io<'_>, to: Client, command: MavCmd, result: MavResult) {
    io.reply(
        to,
        &MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
            command,
            result,
            progress: 0,
            result_param2: 0,
            target_system: to.system,
            target_component: to.component,
        }),
    );
}

/// Accepts `command`.
pub(crate) fn accept(io: &mut Io<'_>, to: Client, command: MavCmd) {
    ack(io, to, command, MavResult::MAV_RESULT_ACCEPTED);
}

/// Refuses `command`, then says why.
pub(crate) fn deny(io: &mut Io<'_>, to: Client, command: MavCmd, why: &str) {
    ack(io, to, command, MavResult::MAV_RESULT_DENIED);
    io.warn(&format!("{command:?} denied: {why}"));
}
