//! The offboard service: SET_POSITION_TARGET_LOCAL_NED and
//! SET_ATTITUDE_TARGET ([`setpoint`] converts them), and the setpoint-loss
//! failsafe.
//!
//! A setpoint is kept (for a switch to offboard, which PX4 allows only
//! while setpoints stream: [`OffboardService::entry`]) and, in offboard,
//! flown; one that cannot be flown is said once per reason. A stream that
//! stops makes the vehicle hold after `COM_OF_LOSS_T` simulated seconds
//! (the world autopilot's setpoint timeout); the vehicle says so in a
//! STATUSTEXT.

pub mod setpoint;

use mavlink::dialects::common::{SET_ATTITUDE_TARGET_DATA, SET_POSITION_TARGET_LOCAL_NED_DATA};

use crate::services::offboard::setpoint::{Here, attitude_target, position_target};
use crate::services::{Io, Key, Service, Ticket, Waiting};
use crate::world::{Command, CommandError, Mode, Reply, Setpoint, Snapshot};

/// At most this many different reasons a setpoint was ignored are said.
const MAX_SAID: usize = 64;

/// The offboard service.
#[derive(Debug)]
pub(crate) struct OffboardService {
    /// The last setpoint received, with its simulated time.
    last: Option<(Setpoint, f64)>,
    /// Why setpoints were ignored, each said once.
    said: Vec<String>,
    /// Setpoint failsafes counted by the world, as last seen.
    failsafes: u64,
    waiting: Waiting<()>,
}

impl OffboardService {
    /// The service, the world as `first` shows it.
    pub(crate) fn new(first: &Snapshot) -> Self {
        Self {
            last: None,
            said: Vec::new(),
            failsafes: first.flight.setpoint_failsafes,
            waiting: Waiting::new(Key::Offboard),
        }
    }

    /// SET_POSITION_TARGET_LOCAL_NED.
    pub(crate) fn position_target(
        &mut self,
        m: &SET_POSITION_TARGET_LOCAL_NED_DATA,
        io: &mut Io<'_>,
    ) {
        let r = position_target(m, &Here::of(io.snap));
        self.received(r, io);
    }

    /// SET_ATTITUDE_TARGET.
    pub(crate) fn attitude_target(&mut self, m: &SET_ATTITUDE_TARGET_DATA, io: &mut Io<'_>) {
        let r = attitude_target(m, &Here::of(io.snap));
        self.received(r, io);
    }

    fn received(&mut self, r: Result<Setpoint, String>, io: &mut Io<'_>) {
        match r {
            Ok(setpoint) => {
                self.last = Some((setpoint, io.snap.time));
                if let Mode::Offboard { .. } = io.snap.mode {
                    let fly = Command::Setpoint {
                        setpoint,
                        timeout: None,
                    };
                    self.waiting.ask(io, fly, ());
                }
            }
            Err(why) => {
                if !self.said.contains(&why) && self.said.len() < MAX_SAID {
                    io.warn(&format!("Offboard setpoint ignored: {why}"));
                    self.said.push(why);
                }
            }
        }
    }

    /// The setpoint to enter offboard with: the last one, when it came
    /// within `COM_OF_LOSS_T` (PX4's rule: setpoints must stream first).
    pub(crate) fn entry(&self, io: &Io<'_>) -> Option<Setpoint> {
        let timeout = io.snap.flight.settings.setpoint_timeout;
        match self.last {
            Some((setpoint, t)) if io.snap.time - t <= timeout => Some(setpoint),
            _ => None,
        }
    }
}

impl Service for OffboardService {
    fn answered(&mut self, ticket: Ticket, result: Result<Reply, CommandError>, io: &mut Io<'_>) {
        if self.waiting.take(ticket).is_some()
            && let Err(e) = result
        {
            io.warn(&format!("offboard: {e}"));
        }
    }

    /// A stream that lapsed: the world now holds; say so.
    fn snapshot(&mut self, io: &mut Io<'_>) {
        let n = io.snap.flight.setpoint_failsafes;
        if n > self.failsafes {
            self.failsafes = n;
            io.warn("Failsafe: offboard setpoints stopped, holding");
        }
    }

    fn restart(&mut self, io: &mut Io<'_>) {
        self.last = None;
        self.failsafes = io.snap.flight.setpoint_failsafes;
    }
}
