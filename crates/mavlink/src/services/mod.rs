//! The services, one per protocol, as MAVSDK's server plugins and PX4's
//! mavlink module divide the work: each owns its messages and what it
//! waits for from the world, over the link layer ([`crate::link`]).
//!
//! | service | messages |
//! |---|---|
//! | [`telemetry`] | the streams and their rates (HEARTBEAT, SYS_STATUS, ATTITUDE, …); SET/GET_MESSAGE_INTERVAL, REQUEST_MESSAGE |
//! | [`command`] | COMMAND_LONG / COMMAND_INT (decoded and acknowledged for every service), SET_MODE; arming, take-off, landing, modes |
//! | [`mission`] | the mission protocol: upload, download, clear, set current; MISSION_CURRENT, MISSION_ITEM_REACHED |
//! | [`param`] | PARAM_REQUEST_LIST, PARAM_REQUEST_READ, PARAM_SET |
//! | [`offboard`] | SET_POSITION_TARGET_LOCAL_NED, SET_ATTITUDE_TARGET; the setpoint-loss failsafe |
//! | [`time`] | TIMESYNC, SYSTEM_TIME; the lockstep step |
//! | [`datalink`] | the data-link-loss failsafe |
//!
//! A service is a struct with its own state that implements [`Service`]
//! (what the world answered it, a new snapshot, a restart, the router's
//! pass) and has a method for each message it owns, which the router
//! ([`crate::router`]) calls after the target check. It acts through an
//! [`Io`]: answer whoever asked, broadcast, say a STATUSTEXT, ask the
//! world (the world) a [`Command`] whose answer comes back to the
//! same service with the ticket it got ([`Waiting`]).
//!
//! **Answers follow their effect**: the world answers a command once the
//! snapshot that shows its effect is out, and the router takes that
//! snapshot in (every service's [`Service::snapshot`]) before it hands the
//! answer over. So whatever a service sends on an answer (a COMMAND_ACK, a
//! MISSION_ACK, a PARAM_VALUE) comes after everything the command caused.

pub mod command;
pub mod datalink;
pub mod mission;
pub mod offboard;
pub mod param;
pub mod settings;
pub mod telemetry;
pub mod time;

use std::collections::BTreeMap;
use std::sync::Arc;

use mavlink::dialects::common::{MavMessage, MavSeverity};
use quatcopter_core::environment::geodetic::Origin;

use crate::link::inbox::{Inbox, Peer};
use crate::link::links::Links;
use crate::px4::Px4Mode;
use crate::services::settings::Settings;
use crate::site::Site;
use crate::statustext;
use crate::world::{Command, CommandError, Handle, Reply, Snapshot};

/// Who the vehicle is: its ids, where its local origin is configured, and
/// when its clock started.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Identity {
    /// MAVLink system id.
    pub(crate) system: u8,
    /// MAVLink component id.
    pub(crate) component: u8,
    /// The local origin the vehicle was started with ([`Site::of`]).
    pub(crate) origin: Origin,
    /// Unix time of the start, µs (SYSTEM_TIME).
    pub(crate) start_unix_us: u64,
}

/// Who asked: where an answer goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Client {
    /// The link and address.
    pub(crate) peer: Peer,
    /// The sender's system id.
    pub(crate) system: u8,
    /// The sender's component id.
    pub(crate) component: u8,
}

/// Which service an answer of the world goes back to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Key {
    /// [`command`].
    Command,
    /// [`mission`].
    Mission,
    /// [`param`].
    Param,
    /// [`offboard`].
    Offboard,
    /// [`time`].
    Time,
    /// [`datalink`].
    DataLink,
}

/// One request of a service to the world, numbered by that service.
pub(crate) type Ticket = u64;

/// An answer of the world, on its way back to the service that asked.
pub(crate) struct Answered {
    pub(crate) key: Key,
    pub(crate) ticket: Ticket,
    pub(crate) result: Result<Reply, CommandError>,
}

/// What a service waits for from the world: its own continuation `C` of
/// each request, by ticket.
#[derive(Debug)]
pub(crate) struct Waiting<C> {
    key: Key,
    next: Ticket,
    open: BTreeMap<Ticket, C>,
}

impl<C> Waiting<C> {
    /// Nothing waited for yet; answers come back to `key`.
    pub(crate) fn new(key: Key) -> Self {
        Self {
            key,
            next: 0,
            open: BTreeMap::new(),
        }
    }

    /// Asks the world `command`; its answer comes back with `then`.
    pub(crate) fn ask(&mut self, io: &Io<'_>, command: Command, then: C) {
        let ticket = self.next;
        self.next += 1;
        self.open.insert(ticket, then);
        let (key, inbox) = (self.key, io.inbox.clone());
        io.world.submit(
            command,
            Box::new(move |result| {
                inbox.post(Answered {
                    key,
                    ticket,
                    result,
                });
            }),
        );
    }

    /// What `ticket` was for (once).
    pub(crate) fn take(&mut self, ticket: Ticket) -> Option<C> {
        self.open.remove(&ticket)
    }
}

/// What every service is handed: who the vehicle is, the newest snapshot,
/// the PX4 mode it reports, the MAVLink layer's own settings, and the
/// links and the world engine to act on.
pub(crate) struct Io<'a> {
    pub(crate) identity: &'a Identity,
    /// The newest snapshot taken in.
    pub(crate) snap: &'a Arc<Snapshot>,
    /// The PX4 mode the vehicle reports now ([`Px4Mode::of`] of the
    /// world's mode and the mode a client selected last).
    pub(crate) mode: Px4Mode,
    /// The MAVLink layer's own parameters.
    pub(crate) settings: &'a mut Settings,
    pub(crate) links: &'a mut Links,
    /// The world engine, and the inbox its answers come back through.
    pub(crate) world: &'a Handle,
    pub(crate) inbox: &'a Inbox<Answered>,
    /// The last STATUSTEXT id given.
    pub(crate) text_id: &'a mut u16,
}

impl Io<'_> {
    /// Where the world is on Earth now.
    pub(crate) fn site(&self) -> Site {
        Site::of(self.snap, &self.identity.origin)
    }

    /// Sends `message` to whoever asked.
    pub(crate) fn reply(&mut self, to: Client, message: &MavMessage) {
        self.links.send_to(to.peer, message);
    }

    /// Sends `message` to every peer of every link.
    pub(crate) fn broadcast(&mut self, message: &MavMessage) {
        self.links.broadcast(message);
    }

    /// Sends `message` to every peer of `link`.
    pub(crate) fn send_on(&mut self, link: usize, message: &MavMessage) {
        self.links.send_on(link, message);
    }

    /// Says `text` to every client (in 50-character chunks when longer).
    pub(crate) fn say(&mut self, severity: MavSeverity, text: &str) {
        *self.text_id = self.text_id.wrapping_add(1).max(1);
        for c in statustext::chunks(severity, text, *self.text_id) {
            self.broadcast(&MavMessage::STATUSTEXT(c));
        }
    }

    /// Says a warning.
    pub(crate) fn warn(&mut self, text: &str) {
        self.say(MavSeverity::MAV_SEVERITY_WARNING, text);
    }
}

/// What the router calls on every service besides its messages.
pub(crate) trait Service {
    /// The world answered `ticket`, a request of this service.
    fn answered(
        &mut self,
        _ticket: Ticket,
        _result: Result<Reply, CommandError>,
        _io: &mut Io<'_>,
    ) {
    }

    /// A newer snapshot is in (`io.snap`): what it shows that this
    /// service reports.
    fn snapshot(&mut self, _io: &mut Io<'_>) {}

    /// The world started again (a reset, a new scenario): what belonged
    /// to the old flight is forgotten. Requests still waiting are kept:
    /// their answers come.
    fn restart(&mut self, _io: &mut Io<'_>) {}

    /// Every pass of the router's loop (about every 2 ms of wall time).
    fn tick(&mut self, _io: &mut Io<'_>) {}
}
