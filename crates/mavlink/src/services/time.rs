//! The time service: the vehicle's clock is the simulated one.
//!
//! - TIMESYNC requests (`tc1` 0) are answered with the simulated clock in
//!   ns, as PX4 answers with its boot clock;
//! - SYSTEM_TIME (a telemetry stream, built here): Unix time as the wall
//!   clock at the vehicle's start plus the simulated time, `time_boot_ms`
//!   simulated;
//! - in lockstep the clock advances only when a client asks:
//!   `MAV_CMD_USER_1` (31010), param1 simulated seconds in
//!   (0, [`MAX_STEP`]], acknowledged once they have run (after their
//!   telemetry, so a client that waits for the answer has seen them).

use mavlink::dialects::common::{MavCmd, MavMessage, SYSTEM_TIME_DATA, TIMESYNC_DATA};

use crate::services::command::protocol::{Request, accept, deny};
use crate::services::{Client, Io, Key, Service, Ticket, Waiting};
use crate::world::{Command, CommandError, Reply, Snapshot};

/// A lockstep step advances at most this long, simulated s.
pub const MAX_STEP: f64 = 3600.0;

/// The commands this service owns.
pub(crate) const COMMANDS: &[MavCmd] = &[MavCmd::MAV_CMD_USER_1];

/// SYSTEM_TIME for snapshot `s` of a vehicle started at `start_unix_us`.
pub(crate) fn system_time(s: &Snapshot, start_unix_us: u64) -> MavMessage {
    MavMessage::SYSTEM_TIME(SYSTEM_TIME_DATA {
        time_unix_usec: start_unix_us + (s.time * 1e6).max(0.0) as u64,
        time_boot_ms: (s.time * 1e3).max(0.0) as u32,
    })
}

/// The time service.
#[derive(Debug)]
pub(crate) struct TimeService {
    /// Steps running, to acknowledge.
    waiting: Waiting<(Client, MavCmd)>,
}

impl TimeService {
    pub(crate) fn new() -> Self {
        Self {
            waiting: Waiting::new(Key::Time),
        }
    }

    /// TIMESYNC: a request is answered with the simulated clock.
    pub(crate) fn timesync(&mut self, from: Client, t: &TIMESYNC_DATA, io: &mut Io<'_>) {
        if t.tc1 == 0 {
            let now = (io.snap.time * 1e9) as i64;
            io.reply(
                from,
                &MavMessage::TIMESYNC(TIMESYNC_DATA {
                    tc1: now,
                    ts1: t.ts1,
                    target_system: from.system,
                    target_component: from.component,
                }),
            );
        }
    }

    /// A command this service owns ([`COMMANDS`]): the lockstep step.
    pub(crate) fn command(&mut self, from: Client, r: &Request, io: &mut Io<'_>) {
        let s = f64::from(r.p[0]);
        if !(s.is_finite() && s > 0.0 && s <= MAX_STEP) {
            let why = format!(
                "param1 must be the simulated seconds to advance, in (0, {MAX_STEP}], got {s}"
            );
            deny(io, from, r.command, &why);
            return;
        }
        let ticks = ((s / io.snap.dt).round() as u64).max(1);
        self.waiting
            .ask(io, Command::Step { ticks }, (from, r.command));
    }
}

impl Service for TimeService {
    fn answered(&mut self, ticket: Ticket, result: Result<Reply, CommandError>, io: &mut Io<'_>) {
        if let Some((to, command)) = self.waiting.take(ticket) {
            match result {
                Ok(_) => accept(io, to, command),
                Err(e) => deny(io, to, command, &e.to_string()),
            }
        }
    }
}
