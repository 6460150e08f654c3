//! The mission service: the MAVLink mission protocol (mission type 0;
//! fence and rally lists are empty and cannot be uploaded) over the world
//! autopilot's mission.
//!
//! - **upload, download, clear** ([`transfer`]): MISSION_COUNT →
//!   MISSION_REQUEST_INT per item → MISSION_ITEM_INT (or MISSION_ITEM) →
//!   MISSION_ACK; MISSION_REQUEST_LIST → MISSION_COUNT → the items as
//!   uploaded; MISSION_CLEAR_ALL → MISSION_ACK. Items convert in
//!   [`items`].
//! - **set current**: MISSION_SET_CURRENT (answered with MISSION_CURRENT)
//!   and `MAV_CMD_DO_SET_MISSION_CURRENT` (answered with a COMMAND_ACK).
//! - **progress** while flying: MISSION_CURRENT on every change (and at
//!   1 Hz in the telemetry stream, [`progress`]), MISSION_ITEM_REACHED for
//!   every item reached, in order.
//!
//! A set-current request is followed by exactly one MISSION_CURRENT that
//! shows its result, before its answer: the change's own announcement
//! when the snapshot that shows it announced the change, else one sent
//! with the answer (the item was already current).

pub mod items;
pub mod progress;
pub mod transfer;
pub mod upload;

use mavlink::dialects::common::{
    MISSION_ITEM_INT_DATA, MISSION_ITEM_REACHED_DATA, MavCmd, MavMessage, MavMissionResult,
    MavMissionType,
};

use crate::services::command::protocol::{Request, accept, deny};
use crate::services::mission::progress::{Progress, current_data, progress};
use crate::services::mission::upload::{Upload, ack as mission_ack};
use crate::services::{Client, Io, Key, Service, Ticket, Waiting};
use crate::world::{Command, CommandError, Reply, Snapshot};

/// The commands this service owns.
pub(crate) const COMMANDS: &[MavCmd] = &[MavCmd::MAV_CMD_DO_SET_MISSION_CURRENT];

/// What an answer of the world is for.
#[derive(Debug, Clone)]
pub(crate) enum Then {
    /// A mission uploaded (or cleared) to acknowledge; `items` as
    /// uploaded, kept for downloads once accepted.
    Store {
        to: Client,
        items: Vec<MISSION_ITEM_INT_DATA>,
        mission_type: MavMissionType,
    },
    /// MISSION_SET_CURRENT, asked when `announced` announcements had gone
    /// out.
    SetCurrent { to: Client, announced: u64 },
    /// `DO_SET_MISSION_CURRENT`, the same.
    SetCurrentCommand {
        to: Client,
        command: MavCmd,
        announced: u64,
    },
}

/// The mission service.
#[derive(Debug)]
pub(crate) struct MissionService {
    /// The mission as uploaded, for downloads.
    stored: Vec<MISSION_ITEM_INT_DATA>,
    /// An upload in progress, and who sends it.
    upload: Option<(Client, Upload)>,
    /// Items reached counted by the world, as last announced.
    reached_seen: u64,
    /// The progress last announced, and how many announcements went out.
    announced: (Option<Progress>, u64),
    waiting: Waiting<Then>,
}

impl MissionService {
    /// The service, the world as `first` shows it.
    pub(crate) fn new(first: &Snapshot) -> Self {
        Self {
            stored: Vec::new(),
            upload: None,
            reached_seen: first.flight.mission.reached_total,
            announced: (None, 0),
            waiting: Waiting::new(Key::Mission),
        }
    }

    /// MISSION_SET_CURRENT.
    pub(crate) fn set_current(&mut self, from: Client, seq: u16, io: &mut Io<'_>) {
        let set = Command::SetMissionCurrent {
            index: usize::from(seq),
        };
        let announced = self.announced.1;
        self.waiting.ask(
            io,
            set,
            Then::SetCurrent {
                to: from,
                announced,
            },
        );
    }

    /// A command this service owns ([`COMMANDS`]).
    pub(crate) fn command(&mut self, from: Client, r: &Request, io: &mut Io<'_>) {
        let i = r.p[0];
        if !(i.is_finite() && i >= 0.0) {
            let why = format!("param1 must be an item index >= 0, got {i}");
            deny(io, from, r.command, &why);
            return;
        }
        let set = Command::SetMissionCurrent { index: i as usize };
        let then = Then::SetCurrentCommand {
            to: from,
            command: r.command,
            announced: self.announced.1,
        };
        self.waiting.ask(io, set, then);
    }

    /// Announces the progress `now` to every client.
    fn announce(&mut self, io: &mut Io<'_>) {
        let c = current_data(io.snap);
        self.announced = (Some(progress(&c)), self.announced.1 + 1);
        io.broadcast(&MavMessage::MISSION_CURRENT(c));
    }

    /// After a set-current request asked when `announced` announcements
    /// had gone out: one MISSION_CURRENT showing its result, unless the
    /// change was announced since.
    fn owe_current(&mut self, announced: u64, io: &mut Io<'_>) {
        let now = progress(&current_data(io.snap));
        if !(self.announced.1 > announced && self.announced.0 == Some(now)) {
            self.announce(io);
        }
    }
}

impl Service for MissionService {
    fn answered(&mut self, ticket: Ticket, result: Result<Reply, CommandError>, io: &mut Io<'_>) {
        let Some(then) = self.waiting.take(ticket) else {
            return;
        };
        match (then, result) {
            (
                Then::Store {
                    to,
                    items,
                    mission_type,
                },
                Ok(_),
            ) => {
                self.stored = items;
                mission_ack(io, to, MavMissionResult::MAV_MISSION_ACCEPTED, mission_type);
            }
            (
                Then::Store {
                    to, mission_type, ..
                },
                Err(e),
            ) => {
                io.warn(&format!("Mission refused: {e}"));
                mission_ack(io, to, MavMissionResult::MAV_MISSION_INVALID, mission_type);
            }
            (Then::SetCurrent { announced, .. }, Ok(_)) => self.owe_current(announced, io),
            (Then::SetCurrent { to, .. }, Err(e)) => {
                io.warn(&format!("MISSION_SET_CURRENT refused: {e}"));
                mission_ack(
                    io,
                    to,
                    MavMissionResult::MAV_MISSION_INVALID_SEQUENCE,
                    MavMissionType::MAV_MISSION_TYPE_MISSION,
                );
            }
            (
                Then::SetCurrentCommand {
                    to,
                    command,
                    announced,
                },
                Ok(_),
            ) => {
                self.owe_current(announced, io);
                accept(io, to, command);
            }
            (Then::SetCurrentCommand { to, command, .. }, Err(e)) => {
                deny(io, to, command, &e.to_string());
            }
        }
    }

    /// Items reached since the last look, in order; the progress when it
    /// changed.
    fn snapshot(&mut self, io: &mut Io<'_>) {
        let m = &io.snap.flight.mission;
        if m.reached_total > self.reached_seen {
            let new = usize::try_from(m.reached_total - self.reached_seen)
                .unwrap_or(usize::MAX)
                .min(m.reached.len());
            let reached: Vec<u16> = m.reached[m.reached.len() - new..]
                .iter()
                .map(|&seq| seq as u16)
                .collect();
            self.reached_seen = m.reached_total;
            for seq in reached {
                io.broadcast(&MavMessage::MISSION_ITEM_REACHED(
                    MISSION_ITEM_REACHED_DATA { seq },
                ));
            }
        }
        if self.announced.0 != Some(progress(&current_data(io.snap))) {
            self.announce(io);
        }
    }

    /// A new flight: its mission starts empty.
    fn restart(&mut self, io: &mut Io<'_>) {
        self.reached_seen = io.snap.flight.mission.reached_total;
        self.announced.0 = None;
        self.stored.clear();
        self.upload = None;
    }

    /// An item asked for that did not come is asked again.
    fn tick(&mut self, io: &mut Io<'_>) {
        self.upload_retry(io);
    }
}
