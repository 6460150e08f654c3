//! The telemetry streams of one link and their rates, in simulated time.
//!
//! Rates are PX4's for a normal (ground-station) link (its
//! `mavlink_main.cpp`, `MAVLINK_MODE_NORMAL`): SYS_STATUS 1 Hz,
//! EXTENDED_SYS_STATE 1, ATTITUDE 15, ATTITUDE_QUATERNION 10,
//! LOCAL_POSITION_NED 1, GLOBAL_POSITION_INT 5, GPS_RAW_INT 1,
//! GPS_GLOBAL_ORIGIN 1, HOME_POSITION 0.5, VFR_HUD 4, ALTITUDE 1,
//! BATTERY_STATUS 0.5, and (as PX4's onboard link) SYSTEM_TIME 1,
//! MISSION_CURRENT 1 and HIGHRES_IMU 50 (sent when the scenario has
//! `[sensors]`). HEARTBEAT is not a stream here: the telemetry service
//! sends it every simulated and every wall second.

use mavlink::MessageData;
use mavlink::dialects::common::{
    ALTITUDE_DATA, ATTITUDE_DATA, ATTITUDE_QUATERNION_DATA, AUTOPILOT_VERSION_DATA,
    BATTERY_STATUS_DATA, EXTENDED_SYS_STATE_DATA, GLOBAL_POSITION_INT_DATA, GPS_GLOBAL_ORIGIN_DATA,
    GPS_RAW_INT_DATA, HEARTBEAT_DATA, HIGHRES_IMU_DATA, HOME_POSITION_DATA,
    LOCAL_POSITION_NED_DATA, MISSION_CURRENT_DATA, SYS_STATUS_DATA, SYSTEM_TIME_DATA, VFR_HUD_DATA,
};

/// The streamed messages and their default rates, Hz (of simulated time).
pub(crate) const STREAMS: &[(u32, f64)] = &[
    (SYS_STATUS_DATA::ID, 1.0),
    (EXTENDED_SYS_STATE_DATA::ID, 1.0),
    (ATTITUDE_DATA::ID, 15.0),
    (ATTITUDE_QUATERNION_DATA::ID, 10.0),
    (LOCAL_POSITION_NED_DATA::ID, 1.0),
    (GLOBAL_POSITION_INT_DATA::ID, 5.0),
    (GPS_RAW_INT_DATA::ID, 1.0),
    (GPS_GLOBAL_ORIGIN_DATA::ID, 1.0),
    (HOME_POSITION_DATA::ID, 0.5),
    (VFR_HUD_DATA::ID, 4.0),
    (ALTITUDE_DATA::ID, 1.0),
    (BATTERY_STATUS_DATA::ID, 0.5),
    (SYSTEM_TIME_DATA::ID, 1.0),
    (MISSION_CURRENT_DATA::ID, 1.0),
    (HIGHRES_IMU_DATA::ID, 50.0),
];

/// The messages this vehicle can send (streamed or on request).
pub(crate) fn can_send(message_id: u32) -> bool {
    message_id == HEARTBEAT_DATA::ID
        || message_id == AUTOPILOT_VERSION_DATA::ID
        || STREAMS.iter().any(|(m, _)| *m == message_id)
}

/// One stream: its interval (`None`: off) and when it is next due, in
/// simulated s.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stream {
    message_id: u32,
    interval: Option<f64>,
    next: f64,
}

/// The streams of one link.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Streams {
    streams: Vec<Stream>,
}

impl Default for Streams {
    fn default() -> Self {
        Self {
            streams: STREAMS
                .iter()
                .map(|&(m, hz)| Stream {
                    message_id: m,
                    interval: (hz > 0.0).then(|| 1.0 / hz),
                    next: 0.0,
                })
                .collect(),
        }
    }
}

impl Streams {
    /// Sets `message_id`'s interval (`None`: off; the default rate when
    /// `default`). Returns false for a message that is not streamed.
    pub(crate) fn set(&mut self, message_id: u32, interval: Option<f64>, default: bool) -> bool {
        let Some(s) = self.streams.iter_mut().find(|s| s.message_id == message_id) else {
            return false;
        };
        s.interval = if default {
            STREAMS
                .iter()
                .find(|(m, _)| *m == message_id)
                .and_then(|&(_, hz)| (hz > 0.0).then(|| 1.0 / hz))
        } else {
            interval
        };
        s.next = 0.0;
        true
    }

    /// The interval of `message_id`, s (`None`: off or not streamed).
    pub(crate) fn interval(&self, message_id: u32) -> Option<f64> {
        self.streams
            .iter()
            .find(|s| s.message_id == message_id)
            .and_then(|s| s.interval)
    }

    /// The messages due at simulated time `t` (each at most once; a stream
    /// that fell behind waits a whole interval from now).
    pub(crate) fn due(&mut self, t: f64) -> Vec<u32> {
        let mut out = Vec::new();
        for s in &mut self.streams {
            let Some(dt) = s.interval else { continue };
            if t + 1e-9 >= s.next {
                out.push(s.message_id);
                s.next = if t - s.next < dt { s.next + dt } else { t + dt };
            }
        }
        out
    }

    /// The clock went back (a reset): every stream is due again.
    pub(crate) fn restart(&mut self) {
        for s in &mut self.streams {
            s.next = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_fire_at_their_rates_and_catch_up_once() {
        let attitude_id = ATTITUDE_DATA::ID;
        let mut s = Streams::default();
        let mut attitude = 0;
        let mut t = 0.0;
        while t < 10.0 - 1e-9 {
            attitude += s.due(t).iter().filter(|m| **m == attitude_id).count();
            t += 0.001;
        }
        assert_eq!(attitude, 150, "15 Hz over 10 s");
        // A jump of 5 s sends each once, not 5 s worth.
        let burst = s.due(15.0);
        assert_eq!(burst.iter().filter(|m| **m == attitude_id).count(), 1);
        assert!(s.set(attitude_id, Some(0.5), false));
        assert_eq!(s.interval(attitude_id), Some(0.5));
        assert!(s.set(attitude_id, None, true));
        assert_eq!(s.interval(attitude_id), Some(1.0 / 15.0));
        assert!(s.set(attitude_id, None, false));
        assert_eq!(s.interval(attitude_id), None);
        assert!(!s.set(9999, None, false));
    }
}
