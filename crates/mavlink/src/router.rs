//! The router: the vehicle's thread, between the link layer and the
//! services. It takes each event from the inbox in order:
//!
//! - a **frame**: the vehicle's own echo is dropped; its sender is heard
//!   (a UDP peer is streamed to from then on); a message for another
//!   system or component (`target_system` not this vehicle's or 0,
//!   `target_component` not its or 0) is dropped; the rest goes to the
//!   service that owns it (COMMAND_LONG / COMMAND_INT by the command's
//!   owner), and the data-link service hears it;
//! - an **answer** of the world: the newest snapshot is taken in first
//!   (every service's [`Service::snapshot`]), then the answer goes to the
//!   service that asked — so it follows everything its command caused;
//! - a link opened or closed.
//!
//! Between events it takes the newest snapshot in and gives every service
//! its [`Service::tick`]. It holds the services and what they share (who
//! the vehicle is, the snapshot, the MAVLink layer's settings, the links,
//! the world) and decides nothing itself.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::Duration;

use mavlink::MavHeader;
use mavlink::dialects::common::MavMessage;

use crate::link::inbox::{Event, Inbox, Peer};
use crate::link::links::Links;
use crate::link::peers::Out;
use crate::px4::Px4Mode;
use crate::services::command::CommandService;
use crate::services::command::protocol::Request;
use crate::services::datalink::DataLinkService;
use crate::services::mission::items::from_float;
use crate::services::mission::{self, MissionService};
use crate::services::offboard::OffboardService;
use crate::services::param::ParamService;
use crate::services::settings::Settings;
use crate::services::telemetry::{self, TelemetryService};
use crate::services::time::{self, TimeService};
use crate::services::{Answered, Client, Identity, Io, Key, Service};
use crate::world::{Handle, Snapshot};

/// What the services share: who the vehicle is, the world, the
/// links, the newest snapshot taken in, the layer's settings.
struct Shared {
    identity: Identity,
    world: Handle,
    inbox: Inbox<Answered>,
    links: Links,
    snap: Arc<Snapshot>,
    settings: Settings,
    text_id: u16,
}

impl Shared {
    /// An [`Io`] over it, reporting the world's mode with `selected` (the
    /// mode a client selected last).
    fn io(&mut self, selected: Px4Mode) -> Io<'_> {
        Io {
            identity: &self.identity,
            mode: Px4Mode::of(&self.snap.mode, selected),
            snap: &self.snap,
            settings: &mut self.settings,
            links: &mut self.links,
            world: &self.world,
            inbox: &self.inbox,
            text_id: &mut self.text_id,
        }
    }
}

/// The router thread's state: the services, and what they share.
pub(crate) struct Router {
    shared: Shared,
    telemetry: TelemetryService,
    command: CommandService,
    mission: MissionService,
    param: ParamService,
    offboard: OffboardService,
    time: TimeService,
    datalink: DataLinkService,
}

impl Router {
    pub(crate) fn new(
        identity: Identity,
        world: Handle,
        inbox: Inbox<Answered>,
        outs: Vec<(usize, Out)>,
    ) -> Self {
        let snap = world.latest();
        Self {
            telemetry: TelemetryService::new(),
            command: CommandService::new(&snap),
            mission: MissionService::new(&snap),
            param: ParamService::new(),
            offboard: OffboardService::new(&snap),
            time: TimeService::new(),
            datalink: DataLinkService::new(),
            shared: Shared {
                links: Links::new(identity.system, identity.component, outs),
                identity,
                world,
                inbox,
                snap,
                settings: Settings::default(),
                text_id: 0,
            },
        }
    }

    /// Runs until `stop` (or every sender is gone).
    pub(crate) fn serve(mut self, rx: &Receiver<Event<Answered>>, stop: &Arc<AtomicBool>) {
        self.telemetry
            .heartbeat(&mut self.shared.io(self.command.selected()));
        while !stop.load(Ordering::Relaxed) {
            match rx.recv_timeout(Duration::from_millis(2)) {
                Ok(e) => self.event(e),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return,
            }
            for _ in 0..512 {
                match rx.try_recv() {
                    Ok(e) => self.event(e),
                    Err(_) => break,
                }
            }
            self.catch_up();
            let mut io = self.shared.io(self.command.selected());
            self.telemetry.tick(&mut io);
            self.mission.tick(&mut io);
        }
    }

    fn event(&mut self, e: Event<Answered>) {
        match e {
            Event::Frame {
                peer,
                header,
                message,
            } => {
                self.shared.inbox.took_frame();
                self.frame(peer, header, &message);
            }
            Event::Opened { link, writer } => self.shared.links.open(link, Out::Tcp(writer)),
            Event::Closed { link } => self.shared.links.close(link),
            Event::Posted(a) => {
                self.catch_up();
                let mut io = self.shared.io(self.command.selected());
                let service: &mut dyn Service = match a.key {
                    Key::Command => &mut self.command,
                    Key::Mission => &mut self.mission,
                    Key::Param => &mut self.param,
                    Key::Offboard => &mut self.offboard,
                    Key::Time => &mut self.time,
                    Key::DataLink => &mut self.datalink,
                };
                service.answered(a.ticket, a.result, &mut io);
            }
        }
    }

    /// Takes the newest snapshot in: a restart first when the world
    /// started again, then every service looks at it.
    fn catch_up(&mut self) {
        let latest = self.shared.world.latest();
        if latest.version == self.shared.snap.version {
            return;
        }
        let fresh = latest.session != self.shared.snap.session;
        self.shared.snap = latest;
        let mut io = self.shared.io(self.command.selected());
        let services: [&mut dyn Service; 7] = [
            &mut self.telemetry,
            &mut self.mission,
            &mut self.offboard,
            &mut self.command,
            &mut self.param,
            &mut self.time,
            &mut self.datalink,
        ];
        for s in services {
            if fresh {
                s.restart(&mut io);
            }
            s.snapshot(&mut io);
        }
    }

    fn frame(&mut self, peer: Peer, header: MavHeader, message: &MavMessage) {
        let id = &self.shared.identity;
        if header.system_id == u32::from(id.system) && header.component_id == id.component {
            return;
        }
        self.shared.links.heard(peer);
        use mavlink::Message;
        if message
            .target_system_id()
            .is_some_and(|t| t != 0 && t != id.system)
            || message
                .target_component_id()
                .is_some_and(|c| c != 0 && c != id.component)
        {
            return;
        }
        let from = Client {
            peer,
            system: u8::try_from(header.system_id).unwrap_or(u8::MAX),
            component: header.component_id,
        };
        self.datalink
            .heard(&mut self.shared.io(self.command.selected()));
        match message {
            MavMessage::COMMAND_LONG(c) => return self.command(from, &Request::long(c)),
            MavMessage::COMMAND_INT(c) => return self.command(from, &Request::int(c)),
            _ => {}
        }
        let mut io = self.shared.io(self.command.selected());
        match message {
            MavMessage::SET_MODE(m) => {
                self.command
                    .set_mode_message(from, m, &mut io, &self.offboard);
            }
            MavMessage::TIMESYNC(t) => self.time.timesync(from, t, &mut io),
            MavMessage::SET_POSITION_TARGET_LOCAL_NED(m) => {
                self.offboard.position_target(m, &mut io);
            }
            MavMessage::SET_ATTITUDE_TARGET(m) => self.offboard.attitude_target(m, &mut io),
            MavMessage::PARAM_REQUEST_LIST(_) => self.param.request_list(from, &mut io),
            MavMessage::PARAM_REQUEST_READ(m) => self.param.request_read(from, m, &mut io),
            MavMessage::PARAM_SET(m) => self.param.set(from, m, &mut io),
            MavMessage::MISSION_COUNT(m) => self.mission.count(from, m, &mut io),
            MavMessage::MISSION_ITEM_INT(m) => self.mission.item(from, m.clone(), &mut io),
            MavMessage::MISSION_ITEM(m) => self.mission.item(from, from_float(m), &mut io),
            MavMessage::MISSION_REQUEST_LIST(m) => {
                self.mission.request_list(from, m.mission_type, &mut io);
            }
            MavMessage::MISSION_REQUEST_INT(m) => {
                self.mission
                    .request(from, m.seq, m.mission_type, true, &mut io);
            }
            MavMessage::MISSION_REQUEST(m) => {
                self.mission
                    .request(from, m.seq, m.mission_type, false, &mut io);
            }
            MavMessage::MISSION_CLEAR_ALL(m) => self.mission.clear(from, m.mission_type, &mut io),
            MavMessage::MISSION_SET_CURRENT(m) => self.mission.set_current(from, m.seq, &mut io),
            _ => {}
        }
    }

    /// A command, to the service that owns it (the command service owns
    /// every command the others do not).
    fn command(&mut self, from: Client, r: &Request) {
        let mut io = self.shared.io(self.command.selected());
        let c = &r.command;
        if telemetry::COMMANDS.contains(c) {
            self.telemetry.command(from, r, &mut io);
        } else if mission::COMMANDS.contains(c) {
            self.mission.command(from, r, &mut io);
        } else if time::COMMANDS.contains(c) {
            self.time.command(from, r, &mut io);
        } else {
            self.command.command(from, r, &mut io, &self.offboard);
        }
    }
}
