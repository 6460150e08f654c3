//! The vehicle's MAVLink side, on its own thread: frames in, live session
//! commands out, answers and snapshots back as MAVLink messages.
//!
//! Every frame is checked for its target (`target_system` this vehicle's
//! or 0, `target_component` its or 0) before anything is done with it; what
//! is not for the vehicle, or does not parse, is dropped. Handlers:
//! [`crate::commands`] (COMMAND_LONG / COMMAND_INT, SET_MODE),
//! [`crate::param_service`] (PARAM_*), [`crate::mission_service`]
//! (MISSION_*), offboard setpoints, TIMESYNC. Telemetry follows the
//! snapshots' simulated clock ([`crate::telemetry`]).
//!
//! **Answers follow their effect**: the live session answers a command
//! once the snapshot that shows its effect is out, and the protocol takes
//! that snapshot in (its telemetry, MISSION_ITEM_REACHED, STATUSTEXTs
//! sent) before it answers. So a COMMAND_ACK (a lockstep step's too)
//! comes after everything the command caused, and whatever a client sends
//! once it has the answer is handled against the state the command left:
//! in lockstep, the same messages in the same order fly the same flight.
//!
//! **Failsafes**: an offboard setpoint stream that stops makes the vehicle
//! hold after `COM_OF_LOSS_T` simulated seconds (the live autopilot's
//! setpoint timeout); the vehicle says so in a STATUSTEXT. A link loss — no
//! message from any client for `COM_DL_LOSS_T` simulated seconds while
//! armed in the air — does what `NAV_DLL_ACT` says (0 nothing, PX4's
//! default; 1 hold; 2 return; 3 land).

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use mavlink::MavHeader;
use mavlink::dialects::common::{
    MISSION_ITEM_INT_DATA, MISSION_ITEM_REACHED_DATA, MavCmd, MavMessage, MavMissionType,
    MavParamType, MavResult, MavSeverity, MissionState, STATUSTEXT_DATA, TIMESYNC_DATA,
};
use quatcopter_world::{Command, CommandError, Handle, LandedState, Reply, Setpoint, Snapshot};

use crate::Endpoint;
use crate::link::{Event, Inbox, Out, Peer};
use crate::mission::Upload;
use crate::params::Entry;
use crate::px4::Px4Mode;
use crate::telemetry::{self, Context, Streams};
use quatcopter_core::environment::geodetic::Origin;

/// How the vehicle presents itself and where it listens.
#[derive(Debug, Clone)]
pub struct Config {
    /// The links, at least one.
    pub endpoints: Vec<Endpoint>,
    /// MAVLink system id (1–255; PX4's default 1).
    pub system_id: u8,
    /// MAVLink component id (PX4's autopilot: 1).
    pub component_id: u8,
    /// The geodetic point of the local origin.
    pub origin: Origin,
}

/// Who asked: where to answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct From {
    pub(crate) peer: Peer,
    pub(crate) system: u8,
    pub(crate) component: u8,
}

/// What to do once a command is done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Then {
    Nothing,
    StartMission,
    Takeoff,
    /// After SET_MISSION_CURRENT: say MISSION_CURRENT.
    SayCurrent,
}

/// What an answer of the live session is for.
#[derive(Debug, Clone)]
pub(crate) enum Ctx {
    /// A COMMAND_ACK for `command`.
    Ack {
        to: From,
        command: MavCmd,
        then: Then,
    },
    /// A command of the vehicle's own (a failsafe): errors become a
    /// STATUSTEXT.
    Quiet { what: &'static str },
    /// The follow-up of `command`, accepted: its error becomes a
    /// STATUSTEXT, then `command`'s COMMAND_ACK (accepted) goes out.
    FollowedUp {
        to: From,
        command: MavCmd,
        what: &'static str,
    },
    /// PARAM_REQUEST_LIST.
    ParamList { to: From },
    /// PARAM_REQUEST_READ by index or id (to every client when
    /// `broadcast`: a changed value).
    ParamRead {
        to: From,
        index: i16,
        id: String,
        broadcast: bool,
    },
    /// PARAM_SET, looking the parameter up first.
    ParamLookup {
        to: From,
        id: String,
        value: f32,
        kind: MavParamType,
    },
    /// PARAM_SET, done.
    ParamSet { to: From, id: String },
    /// A mission upload (or clear) to acknowledge.
    Mission {
        to: From,
        items: Vec<MISSION_ITEM_INT_DATA>,
        mission_type: MavMissionType,
    },
    /// MISSION_SET_CURRENT.
    MissionCurrent { to: From },
}

/// An answer of the live session, back on the protocol thread.
pub struct Answered {
    pub(crate) ctx: Ctx,
    pub(crate) result: Result<Reply, CommandError>,
}

struct Link {
    out: Out,
    seq: u8,
    streams: Streams,
}

/// The protocol thread's state.
pub(crate) struct Protocol {
    pub(crate) cfg: Config,
    live: Handle,
    inbox: Inbox,
    links: BTreeMap<usize, Link>,
    pub(crate) snap: Arc<Snapshot>,
    /// The mode a client selected last, shown while landed.
    pub(crate) selected: Px4Mode,
    /// The mission as uploaded, for downloads.
    pub(crate) stored: Vec<MISSION_ITEM_INT_DATA>,
    pub(crate) upload: Option<(From, Upload)>,
    reached_seen: u64,
    last_current: Option<(u16, u16, MissionState)>,
    /// The parameter table as last read.
    pub(crate) params: Vec<Entry>,
    /// `NAV_DLL_ACT`.
    pub(crate) dll_act: i32,
    /// `COM_DL_LOSS_T`, s.
    pub(crate) dll_time: f64,
    /// The last offboard setpoint received, with its simulated time.
    pub(crate) setpoint: Option<(Setpoint, f64)>,
    heard: Option<f64>,
    lost: bool,
    heartbeat_wall: Instant,
    heartbeat_sim: f64,
    status: &'static str,
    failsafes: u64,
    start_unix_us: u64,
    text_id: u16,
    was_on_ground: bool,
    /// Setpoint problems said once per kind.
    pub(crate) said: Vec<String>,
}

impl Protocol {
    pub(crate) fn new(cfg: Config, live: Handle, inbox: Inbox, outs: Vec<(usize, Out)>) -> Self {
        let snap = live.latest();
        let start_unix_us = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as u64);
        Self {
            cfg,
            live,
            inbox,
            links: outs
                .into_iter()
                .map(|(id, out)| {
                    (
                        id,
                        Link {
                            out,
                            seq: 0,
                            streams: Streams::default(),
                        },
                    )
                })
                .collect(),
            selected: Px4Mode::Hold,
            stored: Vec::new(),
            upload: None,
            reached_seen: snap.flight.mission.reached_total,
            last_current: None,
            params: Vec::new(),
            dll_act: 0,
            dll_time: 10.0,
            setpoint: None,
            heard: None,
            lost: false,
            heartbeat_wall: Instant::now(),
            heartbeat_sim: snap.time,
            status: "ok",
            failsafes: snap.flight.setpoint_failsafes,
            start_unix_us,
            text_id: 0,
            was_on_ground: snap.flight.landed == LandedState::OnGround,
            said: Vec::new(),
            snap,
        }
    }

    /// Runs until `stop` (or every sender is gone).
    pub(crate) fn serve(mut self, rx: &Receiver<Event>, stop: &Arc<AtomicBool>) {
        self.send_heartbeat();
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
            self.tick();
        }
    }

    fn event(&mut self, e: Event) {
        match e {
            Event::Frame {
                peer,
                header,
                message,
            } => {
                self.inbox.took_frame();
                self.frame(peer, header, *message);
            }
            Event::Opened { link, writer } => {
                self.links.insert(
                    link,
                    Link {
                        out: Out::Tcp(writer),
                        seq: 0,
                        streams: Streams::default(),
                    },
                );
            }
            Event::Closed { link } => {
                self.links.remove(&link);
            }
            Event::Answer(a) => {
                self.catch_up();
                self.answered(a.ctx, a.result);
            }
        }
    }

    /// The newest snapshot (answers come once it shows their effect).
    pub(crate) fn latest(&self) -> Arc<Snapshot> {
        self.live.latest()
    }

    pub(crate) fn context(&self) -> Context {
        Context {
            origin: self.cfg.origin,
            selected: self.selected,
            start_unix_us: self.start_unix_us,
        }
    }

    /// Sends a live session command; its answer comes back with `ctx`.
    pub(crate) fn submit(&self, command: Command, ctx: Ctx) {
        let inbox = self.inbox.clone();
        self.live.submit(
            command,
            Box::new(move |result| inbox.send(Event::Answer(Box::new(Answered { ctx, result })))),
        );
    }

    fn encode(&mut self, link: usize, message: &MavMessage) -> Option<Vec<u8>> {
        let l = self.links.get_mut(&link)?;
        let header = MavHeader {
            system_id: u32::from(self.cfg.system_id),
            component_id: self.cfg.component_id,
            sequence: l.seq,
        };
        l.seq = l.seq.wrapping_add(1);
        let mut bytes = Vec::with_capacity(64);
        mavlink::write_v2_msg(&mut bytes, header, message).ok()?;
        Some(bytes)
    }

    /// Sends `message` on every link, to every peer.
    pub(crate) fn broadcast(&mut self, message: &MavMessage) {
        let ids: Vec<usize> = self.links.keys().copied().collect();
        for id in ids {
            if let Some(bytes) = self.encode(id, message)
                && let Some(l) = self.links.get_mut(&id)
            {
                l.out.send_all(&bytes);
            }
        }
    }

    /// Sends `message` to whoever asked.
    pub(crate) fn reply(&mut self, to: From, message: &MavMessage) {
        if let Some(bytes) = self.encode(to.peer.link, message)
            && let Some(l) = self.links.get_mut(&to.peer.link)
        {
            l.out.send_to(to.peer.addr, &bytes);
        }
    }

    /// Says `text` (split into 50-character chunks when longer) to every
    /// client.
    pub(crate) fn say(&mut self, severity: MavSeverity, text: &str) {
        self.text_id = self.text_id.wrapping_add(1).max(1);
        // Chunks of at most 50 bytes, cut between characters.
        let mut chunks: Vec<&[u8]> = Vec::new();
        let mut rest = text;
        while !rest.is_empty() {
            let mut cut = rest.len().min(50);
            while !rest.is_char_boundary(cut) {
                cut -= 1;
            }
            let (c, r) = rest.split_at(cut);
            chunks.push(c.as_bytes());
            rest = r;
        }
        if chunks.is_empty() {
            chunks.push(&[]);
        }
        let single = chunks.len() == 1;
        for (i, c) in chunks.iter().enumerate() {
            let mut t = [0u8; 50];
            t[..c.len()].copy_from_slice(c);
            self.broadcast(&MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity,
                text: t.into(),
                id: if single { 0 } else { self.text_id },
                chunk_seq: i as u8,
            }));
        }
        // A text of whole chunks ends with an empty one.
        if !single && chunks.last().is_some_and(|c| c.len() == 50) {
            self.broadcast(&MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity,
                text: [0u8; 50].into(),
                id: self.text_id,
                chunk_seq: chunks.len() as u8,
            }));
        }
    }

    fn frame(&mut self, peer: Peer, header: MavHeader, message: MavMessage) {
        if header.system_id == u32::from(self.cfg.system_id)
            && header.component_id == self.cfg.component_id
        {
            return;
        }
        if let (Some(addr), Some(l)) = (peer.addr, self.links.get_mut(&peer.link)) {
            l.out.heard(addr);
        }
        use mavlink::Message;
        if message
            .target_system_id()
            .is_some_and(|t| t != 0 && t != self.cfg.system_id)
            || message
                .target_component_id()
                .is_some_and(|c| c != 0 && c != self.cfg.component_id)
        {
            return;
        }
        self.heard = Some(self.snap.time);
        if self.lost {
            self.lost = false;
            self.say(MavSeverity::MAV_SEVERITY_INFO, "Data link regained");
        }
        let from = From {
            peer,
            system: u8::try_from(header.system_id).unwrap_or(u8::MAX),
            component: header.component_id,
        };
        match message {
            MavMessage::COMMAND_LONG(c) => self.command_long(from, &c),
            MavMessage::COMMAND_INT(c) => self.command_int(from, &c),
            MavMessage::SET_MODE(m) => self.set_mode_message(from, &m),
            MavMessage::TIMESYNC(t) => self.timesync(from, &t),
            MavMessage::SET_POSITION_TARGET_LOCAL_NED(m) => self.position_target(&m),
            MavMessage::SET_ATTITUDE_TARGET(m) => self.attitude_target(&m),
            MavMessage::PARAM_REQUEST_LIST(_) => self.param_request_list(from),
            MavMessage::PARAM_REQUEST_READ(m) => self.param_request_read(from, &m),
            MavMessage::PARAM_SET(m) => self.param_set(from, &m),
            MavMessage::MISSION_COUNT(m) => self.mission_count(from, &m),
            MavMessage::MISSION_ITEM_INT(m) => self.mission_item(from, m),
            MavMessage::MISSION_ITEM(m) => self.mission_item(from, crate::mission::from_float(&m)),
            MavMessage::MISSION_REQUEST_LIST(m) => self.mission_request_list(from, &m),
            MavMessage::MISSION_REQUEST_INT(m) => {
                self.mission_request(from, m.seq, m.mission_type, true)
            }
            MavMessage::MISSION_REQUEST(m) => {
                self.mission_request(from, m.seq, m.mission_type, false)
            }
            MavMessage::MISSION_CLEAR_ALL(m) => self.mission_clear(from, m.mission_type),
            MavMessage::MISSION_SET_CURRENT(m) => self.mission_set_current(from, m.seq),
            _ => {}
        }
    }

    fn timesync(&mut self, from: From, t: &TIMESYNC_DATA) {
        if t.tc1 == 0 {
            let now = (self.snap.time * 1e9) as i64;
            self.reply(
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

    /// Where a setpoint's frame needs the vehicle.
    pub(crate) fn here(&self) -> crate::offboard::Here {
        let [w, x, y, z] = self.snap.vehicle.attitude_ib;
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        let yaw = quatcopter_core::math::frames::yaw_from_heading(
            quatcopter_core::math::frames::euler_ned(
                &quatcopter_core::math::frames::attitude_to_ned(&q),
            )
            .yaw,
        );
        crate::offboard::Here {
            position_i: self.snap.vehicle.position_i.into(),
            yaw,
            max_thrust_to_weight: self.snap.flight.max_thrust_to_weight,
        }
    }

    fn position_target(
        &mut self,
        m: &mavlink::dialects::common::SET_POSITION_TARGET_LOCAL_NED_DATA,
    ) {
        let r = crate::offboard::position_target(m, &self.here());
        self.offboard(r);
    }

    fn attitude_target(&mut self, m: &mavlink::dialects::common::SET_ATTITUDE_TARGET_DATA) {
        let r = crate::offboard::attitude_target(m, &self.here());
        self.offboard(r);
    }

    /// A setpoint is kept (for a switch to offboard) and, in offboard,
    /// flown; one that cannot be flown is said once per reason.
    fn offboard(&mut self, r: Result<Setpoint, String>) {
        match r {
            Ok(sp) => {
                self.setpoint = Some((sp, self.snap.time));
                if let quatcopter_world::FlightMode::Offboard { .. } = self.snap.mode {
                    self.submit(
                        Command::Setpoint {
                            setpoint: sp,
                            timeout: None,
                        },
                        Ctx::Quiet { what: "offboard" },
                    );
                }
            }
            Err(why) => {
                if !self.said.contains(&why) && self.said.len() < 64 {
                    self.said.push(why.clone());
                    self.say(
                        MavSeverity::MAV_SEVERITY_WARNING,
                        &format!("Offboard setpoint ignored: {why}"),
                    );
                }
            }
        }
    }

    /// An answer of the live session.
    fn answered(&mut self, ctx: Ctx, result: Result<Reply, CommandError>) {
        match ctx {
            Ctx::Ack { to, command, then } => self.acked(to, command, then, result),
            Ctx::Quiet { what } => {
                if let Err(e) = result {
                    self.say(MavSeverity::MAV_SEVERITY_WARNING, &format!("{what}: {e}"));
                }
            }
            Ctx::FollowedUp { to, command, what } => {
                if let Err(e) = result {
                    self.say(MavSeverity::MAV_SEVERITY_WARNING, &format!("{what}: {e}"));
                }
                self.ack(to, command, MavResult::MAV_RESULT_ACCEPTED);
            }
            Ctx::ParamList { to } => self.param_list_answered(to, result),
            Ctx::ParamRead {
                to,
                index,
                id,
                broadcast,
            } => self.param_read_answered(to, index, &id, broadcast, result),
            Ctx::ParamLookup {
                to,
                id,
                value,
                kind,
            } => self.param_lookup_answered(to, &id, value, kind, result),
            Ctx::ParamSet { to, id } => self.param_set_answered(to, &id, result),
            Ctx::Mission {
                to,
                items,
                mission_type,
            } => self.mission_answered(to, items, mission_type, result),
            Ctx::MissionCurrent { to } => self.mission_current_answered(to, result),
        }
    }

    fn send_heartbeat(&mut self) {
        let hb = telemetry::heartbeat(&self.snap, &self.context());
        self.broadcast(&hb);
        self.heartbeat_wall = Instant::now();
        self.heartbeat_sim = self.snap.time;
    }

    /// Takes the newest snapshot in: telemetry due, items reached, the
    /// run's end, lapsed setpoints.
    fn catch_up(&mut self) {
        let latest = self.live.latest();
        if latest.version != self.snap.version {
            let fresh = latest.session != self.snap.session;
            self.snap = latest;
            if fresh {
                self.fresh_session();
            }
            self.on_snapshot();
        }
    }

    fn tick(&mut self) {
        self.catch_up();
        if self.heartbeat_wall.elapsed() >= Duration::from_secs(1)
            || self.snap.time - self.heartbeat_sim >= 1.0
            || self.snap.time < self.heartbeat_sim
        {
            self.send_heartbeat();
        }
        self.upload_retry();
    }

    /// A reset or a new scenario: counters and the mission start again.
    fn fresh_session(&mut self) {
        self.reached_seen = self.snap.flight.mission.reached_total;
        self.failsafes = self.snap.flight.setpoint_failsafes;
        self.last_current = None;
        self.stored.clear();
        self.upload = None;
        self.setpoint = None;
        self.selected = Px4Mode::Hold;
        self.heard = None;
        self.lost = false;
        for l in self.links.values_mut() {
            l.streams.restart();
        }
        self.heartbeat_sim = self.snap.time;
    }

    fn on_snapshot(&mut self) {
        let s = Arc::clone(&self.snap);
        let ctx = self.context();
        // Telemetry due on each link.
        let ids: Vec<usize> = self.links.keys().copied().collect();
        for id in ids {
            let due = match self.links.get_mut(&id) {
                Some(l) => l.streams.due(s.time),
                None => continue,
            };
            for m in due {
                if let Some(msg) = telemetry::message(m, &s, &ctx)
                    && let Some(bytes) = self.encode(id, &msg)
                    && let Some(l) = self.links.get_mut(&id)
                {
                    l.out.send_all(&bytes);
                }
            }
        }
        // Mission items reached since the last look, in order.
        let m = &s.flight.mission;
        if m.reached_total > self.reached_seen {
            let new = usize::try_from(m.reached_total - self.reached_seen)
                .unwrap_or(usize::MAX)
                .min(m.reached.len());
            for &seq in &m.reached[m.reached.len() - new..] {
                self.broadcast(&MavMessage::MISSION_ITEM_REACHED(
                    MISSION_ITEM_REACHED_DATA { seq: seq as u16 },
                ));
            }
            self.reached_seen = m.reached_total;
        }
        if let MavMessage::MISSION_CURRENT(c) = telemetry::mission_current(&s) {
            let now = (c.seq, c.total, c.mission_state);
            if self.last_current != Some(now) {
                self.last_current = Some(now);
                self.broadcast(&MavMessage::MISSION_CURRENT(c));
            }
        }
        // The run's end, and lapsed setpoints.
        if s.status.name != self.status {
            self.status = s.status.name;
            if s.status.name != "ok" {
                let why = s.status.message.clone().unwrap_or_default();
                self.say(
                    MavSeverity::MAV_SEVERITY_CRITICAL,
                    &format!("Simulation stopped: {why}"),
                );
            }
        }
        if s.flight.setpoint_failsafes > self.failsafes {
            self.failsafes = s.flight.setpoint_failsafes;
            self.say(
                MavSeverity::MAV_SEVERITY_WARNING,
                "Failsafe: offboard setpoints stopped, holding",
            );
        }
        // Landed: the selected mode goes back to hold, as PX4's does.
        let on_ground = s.flight.landed == LandedState::OnGround;
        if on_ground && !self.was_on_ground {
            self.selected = Px4Mode::Hold;
        }
        self.was_on_ground = on_ground;
        self.link_loss();
    }

    fn link_loss(&mut self) {
        let Some(heard) = self.heard else { return };
        let s = &self.snap;
        if self.lost
            || self.dll_act == 0
            || !s.flight.armed
            || s.flight.landed == LandedState::OnGround
            || s.time - heard < self.dll_time
        {
            return;
        }
        self.lost = true;
        let (command, what) = match self.dll_act {
            1 => (Command::Hold, "holding"),
            3 => (Command::Land { position: None }, "landing"),
            _ => (Command::ReturnToLaunch, "returning"),
        };
        self.say(
            MavSeverity::MAV_SEVERITY_CRITICAL,
            &format!("Failsafe: data link lost for {} s, {what}", self.dll_time),
        );
        self.submit(
            command,
            Ctx::Quiet {
                what: "data link failsafe",
            },
        );
    }

    /// Sets how often `message_id` streams on `link` (`None`: off;
    /// `default`: its default rate). Returns false for one not streamed.
    pub(crate) fn set_interval(
        &mut self,
        link: usize,
        message_id: u32,
        interval: Option<f64>,
        default: bool,
    ) -> bool {
        self.links
            .get_mut(&link)
            .is_some_and(|l| l.streams.set(message_id, interval, default))
    }

    /// The interval of `message_id` on `link`, s.
    pub(crate) fn interval(&self, link: usize, message_id: u32) -> Option<f64> {
        self.links
            .get(&link)
            .and_then(|l| l.streams.interval(message_id))
    }
}
