//! The data-link service: the link-loss failsafe, PX4's `NAV_DLL_ACT`.
//!
//! No message from any client for `COM_DL_LOSS_T` simulated seconds while
//! armed in the air does what `NAV_DLL_ACT` says (0 nothing, PX4's
//! default; 1 hold; 2 return; 3 land; [`Settings`]), with a STATUSTEXT;
//! the next message says "Data link regained". Before the first message
//! nothing is lost.

use mavlink::dialects::common::MavSeverity;

use crate::services::settings::{LinkLossAction, Settings};
use crate::services::{Io, Key, Service, Ticket, Waiting};
use crate::world::{Command, CommandError, LandedState, Reply};

/// The data-link service.
#[derive(Debug)]
pub(crate) struct DataLinkService {
    /// When a client was last heard, simulated s.
    heard: Option<f64>,
    /// Whether the link is lost (the failsafe ran).
    lost: bool,
    waiting: Waiting<()>,
}

impl DataLinkService {
    pub(crate) fn new() -> Self {
        Self {
            heard: None,
            lost: false,
            waiting: Waiting::new(Key::DataLink),
        }
    }

    /// A message for this vehicle arrived.
    pub(crate) fn heard(&mut self, io: &mut Io<'_>) {
        self.heard = Some(io.snap.time);
        if self.lost {
            self.lost = false;
            io.say(MavSeverity::MAV_SEVERITY_INFO, "Data link regained");
        }
    }
}

impl Service for DataLinkService {
    fn answered(&mut self, ticket: Ticket, result: Result<Reply, CommandError>, io: &mut Io<'_>) {
        if self.waiting.take(ticket).is_some()
            && let Err(e) = result
        {
            io.warn(&format!("data link failsafe: {e}"));
        }
    }

    fn snapshot(&mut self, io: &mut Io<'_>) {
        let Some(heard) = self.heard else { return };
        let s = io.snap;
        let Settings {
            link_loss_action: action,
            link_loss_time: after,
        } = *io.settings;
        if self.lost
            || action == LinkLossAction::Nothing
            || !s.flight.armed
            || s.flight.landed == LandedState::OnGround
            || s.time - heard < after
        {
            return;
        }
        self.lost = true;
        let (command, what) = match action {
            LinkLossAction::Hold => (Command::Hold, "holding"),
            LinkLossAction::Land => (Command::Land { position: None }, "landing"),
            LinkLossAction::Return | LinkLossAction::Nothing => {
                (Command::ReturnToLaunch, "returning")
            }
        };
        io.say(
            MavSeverity::MAV_SEVERITY_CRITICAL,
            &format!("Failsafe: data link lost for {after} s, {what}"),
        );
        self.waiting.ask(io, command, ());
    }

    fn restart(&mut self, _io: &mut Io<'_>) {
        self.heard = None;
        self.lost = false;
    }
}
