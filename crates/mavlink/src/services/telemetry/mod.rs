//! The telemetry service: the snapshot streamed as MAVLink messages
//! ([`messages`]) at PX4's default rates in simulated time, per link
//! ([`streams`]), and the commands about them.
//!
//! - every stream follows the simulated clock (at `--speed 10` ten times
//!   as many per wall second; in lockstep none while the clock stands);
//!   HEARTBEAT goes out every simulated second and every wall second, so a
//!   paused or lockstep clock still shows the vehicle alive;
//! - `SET_MESSAGE_INTERVAL` (511) / `GET_MESSAGE_INTERVAL` (510) set or
//!   read a stream's interval on the client's link (µs; −1 off, 0 the
//!   default); `REQUEST_MESSAGE` (512) sends one now, and
//!   `REQUEST_AUTOPILOT_CAPABILITIES` (520) AUTOPILOT_VERSION;
//! - the run's end (a crash, a divergence, an empty battery) and each
//!   scheduled failure as it happens (`[[fault]]`) are said in a
//!   STATUSTEXT.

pub mod battery;
pub mod messages;
pub mod streams;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use mavlink::dialects::common::{
    MESSAGE_INTERVAL_DATA, MavCmd, MavMessage, MavResult, MavSeverity,
};

use crate::services::command::protocol::{Request, accept, ack, deny};
use crate::services::telemetry::messages::{View, autopilot_version, heartbeat, message};
use crate::services::telemetry::streams::{Streams, can_send};
use crate::services::{Client, Io, Service};

/// The commands this service owns.
pub(crate) const COMMANDS: &[MavCmd] = &[
    MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL,
    MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL,
    MavCmd::MAV_CMD_REQUEST_MESSAGE,
    MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES,
];

/// The telemetry service.
#[derive(Debug)]
pub(crate) struct TelemetryService {
    /// Each open link's streams.
    streams: BTreeMap<usize, Streams>,
    /// When the last HEARTBEAT went out, wall and simulated.
    heartbeat: (Instant, f64),
    /// The run's status, as last said.
    status: &'static str,
    /// The failures in effect, as last said.
    failures: Vec<String>,
}

fn view<'a>(io: &'a Io<'_>) -> View<'a> {
    View {
        snap: io.snap,
        site: io.site(),
        mode: io.mode,
        start_unix_us: io.identity.start_unix_us,
    }
}

impl TelemetryService {
    pub(crate) fn new() -> Self {
        Self {
            streams: BTreeMap::new(),
            heartbeat: (Instant::now(), 0.0),
            status: "ok",
            failures: Vec::new(),
        }
    }

    /// Sends a HEARTBEAT to every client now.
    pub(crate) fn heartbeat(&mut self, io: &mut Io<'_>) {
        let hb = heartbeat(io.snap, io.mode);
        io.broadcast(&hb);
        self.heartbeat = (Instant::now(), io.snap.time);
    }

    /// The streams of `link`, when it is open.
    fn streams_of(&mut self, link: usize, io: &Io<'_>) -> Option<&mut Streams> {
        io.links
            .ids()
            .contains(&link)
            .then(|| self.streams.entry(link).or_default())
    }

    /// A command this service owns ([`COMMANDS`]).
    pub(crate) fn command(&mut self, from: Client, r: &Request, io: &mut Io<'_>) {
        let command = r.command;
        match command {
            MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL => {
                let (id, us) = (r.p[0], r.p[1]);
                let ok = id.is_finite() && id >= 0.0 && us.is_finite() && us >= -1.0;
                let done = ok && {
                    let (interval, default) = if us == 0.0 {
                        (None, true)
                    } else if us < 0.0 {
                        (None, false)
                    } else {
                        (Some((f64::from(us) * 1e-6).max(1e-3)), false)
                    };
                    self.streams_of(from.peer.link, io)
                        .is_some_and(|s| s.set(id as u32, interval, default))
                };
                if done {
                    accept(io, from, command);
                } else {
                    let why = format!(
                        "message {id} is not streamed by this vehicle (or interval {us} us is not -1, 0 or > 0)"
                    );
                    deny(io, from, command, &why);
                }
            }
            MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL => {
                let id = r.p[0] as u32;
                let interval = self
                    .streams_of(from.peer.link, io)
                    .and_then(|s| s.interval(id));
                let interval_us = match interval {
                    Some(dt) => (dt * 1e6).round() as i32,
                    None if can_send(id) => -1,
                    None => 0,
                };
                accept(io, from, command);
                io.reply(
                    from,
                    &MavMessage::MESSAGE_INTERVAL(MESSAGE_INTERVAL_DATA {
                        interval_us,
                        message_id: id as u16,
                    }),
                );
            }
            MavCmd::MAV_CMD_REQUEST_MESSAGE => {
                let id = r.p[0];
                let m = (id.is_finite() && id >= 0.0)
                    .then(|| message(id as u32, &view(io)))
                    .flatten();
                match m {
                    Some(m) => {
                        accept(io, from, command);
                        io.reply(from, &m);
                    }
                    None => ack(io, from, command, MavResult::MAV_RESULT_UNSUPPORTED),
                }
            }
            _ => {
                accept(io, from, command);
                io.reply(from, &autopilot_version());
            }
        }
    }
}

impl Service for TelemetryService {
    /// The streams due on each link; the run's end.
    fn snapshot(&mut self, io: &mut Io<'_>) {
        let ids = io.links.ids();
        self.streams.retain(|id, _| ids.contains(id));
        let t = io.snap.time;
        for id in ids {
            let due = self.streams.entry(id).or_default().due(t);
            for m in due {
                if let Some(msg) = message(m, &view(io)) {
                    io.send_on(id, &msg);
                }
            }
        }
        let failures: Vec<String> = io
            .snap
            .vehicle
            .failures
            .iter()
            .map(|f| f.text.clone())
            .collect();
        for f in &failures {
            if !self.failures.contains(f) {
                io.say(MavSeverity::MAV_SEVERITY_CRITICAL, &format!("Failure: {f}"));
            }
        }
        self.failures = failures;
        let status = &io.snap.status;
        if status.name != self.status {
            self.status = status.name;
            if status.name != "ok" {
                let why = status.message.clone().unwrap_or_default();
                io.say(
                    MavSeverity::MAV_SEVERITY_CRITICAL,
                    &format!("Simulation stopped: {why}"),
                );
            }
        }
    }

    fn restart(&mut self, io: &mut Io<'_>) {
        self.failures.clear();
        for s in self.streams.values_mut() {
            s.restart();
        }
        self.heartbeat.1 = io.snap.time;
    }

    /// A HEARTBEAT every simulated second and every wall second.
    fn tick(&mut self, io: &mut Io<'_>) {
        let (wall, sim) = self.heartbeat;
        let t = io.snap.time;
        if wall.elapsed() >= Duration::from_secs(1) || t - sim >= 1.0 || t < sim {
            self.heartbeat(io);
        }
    }
}
