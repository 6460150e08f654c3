//! A MAVLink client for the tests: a UDP socket speaking to a vehicle
//! started on a free loopback port.

#![allow(dead_code, deprecated)]

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use mavlink::dialects::common::{
    COMMAND_LONG_DATA, HEARTBEAT_DATA, MISSION_COUNT_DATA, MISSION_ITEM_INT_DATA, MavAutopilot,
    MavCmd, MavFrame, MavMessage, MavMissionResult, MavMissionType, MavModeFlag, MavResult,
    MavState, MavType,
};
use mavlink::error::MessageReadError;
use mavlink::{MavHeader, MavlinkReader};
use quatcopter_core::environment::geodetic::Origin;
use quatcopter_core::environment::geodetic::to_e7;
use quatcopter_mavlink::{Endpoint, MavlinkVehicle, VehicleConfig};
use quatcopter_world::{Engine, Options, Pacing, World as Session};

/// The vehicle's system id in the tests.
pub const SYSTEM: u8 = 1;

pub fn origin() -> Origin {
    let g = Origin::PX4_SITL;
    Origin::new(g.latitude, g.longitude, g.altitude).unwrap()
}

/// A session, its engine and the vehicle on `udpin://127.0.0.1:0`.
pub struct Rig {
    pub vehicle: MavlinkVehicle,
    pub engine: Engine,
    pub addr: SocketAddr,
}

pub fn rig(session: Session, pacing: Pacing) -> Rig {
    rig_on(
        session,
        pacing,
        vec!["udpin://127.0.0.1:0".parse().unwrap()],
    )
}

pub fn rig_on(session: Session, pacing: Pacing, endpoints: Vec<Endpoint>) -> Rig {
    let engine = Engine::spawn(
        session,
        Options {
            pacing,
            running: true,
            frame_interval: Duration::from_millis(5),
        },
    )
    .unwrap();
    let vehicle = MavlinkVehicle::start(
        engine.handle(),
        VehicleConfig {
            endpoints,
            system_id: SYSTEM,
            component_id: 1,
            origin: origin(),
        },
    )
    .unwrap();
    let addr = vehicle.local_addrs()[0];
    Rig {
        vehicle,
        engine,
        addr,
    }
}

/// The default vehicle, disarmed on the ground.
pub fn ground_session() -> Session {
    Session::default_vehicle()
}

pub struct Client {
    pub socket: UdpSocket,
    pub to: SocketAddr,
    seq: u8,
    pub system: u8,
}

impl Client {
    pub fn new(to: SocketAddr) -> Self {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(Duration::from_millis(50)))
            .unwrap();
        let mut c = Self {
            socket,
            to,
            seq: 0,
            system: 255,
        };
        c.heartbeat();
        c
    }

    pub fn bytes(&mut self, m: &MavMessage) -> Vec<u8> {
        let mut b = Vec::new();
        mavlink::write_v2_msg(
            &mut b,
            MavHeader {
                system_id: u32::from(self.system),
                component_id: 190,
                sequence: self.seq,
            },
            m,
        )
        .unwrap();
        self.seq = self.seq.wrapping_add(1);
        b
    }

    pub fn send(&mut self, m: &MavMessage) {
        let b = self.bytes(m);
        self.socket.send_to(&b, self.to).unwrap();
    }

    pub fn heartbeat(&mut self) {
        self.send(&MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 0,
            mavtype: MavType::MAV_TYPE_GCS,
            autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
            base_mode: MavModeFlag::empty(),
            system_status: MavState::MAV_STATE_ACTIVE,
            mavlink_version: 3,
        }));
    }

    /// Every message that arrives within `wait`.
    pub fn drain(&self, wait: Duration) -> Vec<MavMessage> {
        let mut out = Vec::new();
        let end = Instant::now() + wait;
        let mut buf = [0u8; 65536];
        while Instant::now() < end {
            if let Ok((n, _)) = self.socket.recv_from(&mut buf) {
                let mut r = MavlinkReader::new(&buf[..n]);
                loop {
                    match r.read_any_message::<MavMessage>() {
                        Ok((h, m)) => {
                            if h.system_id == u32::from(SYSTEM) {
                                out.push(m);
                            }
                        }
                        Err(MessageReadError::Io(_)) => break,
                        Err(MessageReadError::Parse(_)) => {}
                    }
                }
            }
        }
        out
    }

    /// Waits up to `wait` for the first message `f` picks.
    pub fn wait<T>(
        &self,
        wait: Duration,
        mut f: impl FnMut(&MavMessage) -> Option<T>,
    ) -> Option<T> {
        let end = Instant::now() + wait;
        let mut buf = [0u8; 65536];
        while Instant::now() < end {
            if let Ok((n, _)) = self.socket.recv_from(&mut buf) {
                let mut r = MavlinkReader::new(&buf[..n]);
                loop {
                    match r.read_any_message::<MavMessage>() {
                        Ok((h, m)) => {
                            if h.system_id == u32::from(SYSTEM)
                                && let Some(t) = f(&m)
                            {
                                return Some(t);
                            }
                        }
                        Err(MessageReadError::Io(_)) => break,
                        Err(MessageReadError::Parse(_)) => {}
                    }
                }
            }
        }
        None
    }

    /// Sends a COMMAND_LONG and waits for its COMMAND_ACK.
    pub fn command(&mut self, command: MavCmd, p: [f32; 7]) -> MavResult {
        self.command_told(command, p).0
    }

    /// Sends a COMMAND_LONG and waits for its COMMAND_ACK: the result, and
    /// every message that came before it (what the command caused comes
    /// before its answer).
    pub fn command_told(&mut self, command: MavCmd, p: [f32; 7]) -> (MavResult, Vec<MavMessage>) {
        self.send(&MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: p[0],
            param2: p[1],
            param3: p[2],
            param4: p[3],
            param5: p[4],
            param6: p[5],
            param7: p[6],
            command,
            target_system: SYSTEM,
            target_component: 1,
            confirmation: 0,
        }));
        let mut before = Vec::new();
        let result = self
            .wait(Duration::from_secs(20), |m| match m {
                MavMessage::COMMAND_ACK(a) if a.command == command => Some(a.result),
                _ => {
                    before.push(m.clone());
                    None
                }
            })
            .unwrap_or_else(|| panic!("no COMMAND_ACK for {command:?}"));
        (result, before)
    }

    /// Lockstep: advances the simulation `s` seconds; returns what the
    /// vehicle said while it ran (everything before the step's
    /// COMMAND_ACK).
    pub fn step(&mut self, s: f32) -> Vec<MavMessage> {
        let (result, told) =
            self.command_told(MavCmd::MAV_CMD_USER_1, [s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(result, MavResult::MAV_RESULT_ACCEPTED);
        told
    }

    /// Reads away whatever has arrived.
    pub fn flush(&self) {
        self.socket.set_nonblocking(true).unwrap();
        let mut buf = [0u8; 65536];
        while self.socket.recv_from(&mut buf).is_ok() {}
        self.socket.set_nonblocking(false).unwrap();
    }

    /// Asks for message `id` once and returns it (what had arrived before
    /// is read away first).
    pub fn request(&mut self, id: u32) -> MavMessage {
        self.flush();
        self.send(&MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: id as f32,
            param2: 0.0,
            param3: 0.0,
            param4: 0.0,
            param5: 0.0,
            param6: 0.0,
            param7: 0.0,
            command: MavCmd::MAV_CMD_REQUEST_MESSAGE,
            target_system: SYSTEM,
            target_component: 1,
            confirmation: 0,
        }));
        use mavlink::Message;
        self.wait(Duration::from_secs(5), |m| {
            (m.message_id() == id).then(|| m.clone())
        })
        .unwrap_or_else(|| panic!("message {id} never came"))
    }
}

impl Client {
    /// The next STATUSTEXT, its chunks put together.
    pub fn text(&self) -> String {
        let mut out = String::new();
        self.wait(Duration::from_secs(5), |m| match m {
            MavMessage::STATUSTEXT(t) => {
                let bytes: &[u8] = &t.text[..];
                let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
                out.push_str(&String::from_utf8_lossy(&bytes[..end]));
                (t.id == 0 || end < 50).then_some(())
            }
            _ => None,
        })
        .expect("a STATUSTEXT");
        out
    }
}

impl Client {
    /// Uploads `items` (MISSION_COUNT, then each item the vehicle asks
    /// for); the MISSION_ACK's result.
    pub fn upload(&mut self, items: &[MISSION_ITEM_INT_DATA]) -> MavMissionResult {
        self.send(&MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
            count: items.len() as u16,
            target_system: SYSTEM,
            target_component: 1,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            opaque_id: 0,
        }));
        loop {
            let got = self
                .wait(Duration::from_secs(5), |m| match m {
                    MavMessage::MISSION_REQUEST_INT(q) => Some(Err(q.seq)),
                    MavMessage::MISSION_ACK(a) => Some(Ok(a.mavtype)),
                    _ => None,
                })
                .expect("a request or an ack");
            match got {
                Err(seq) => self.send(&MavMessage::MISSION_ITEM_INT(
                    items[usize::from(seq)].clone(),
                )),
                Ok(result) => return result,
            }
        }
    }
}

/// A waypoint `seq` at east `e`, north `n` of the origin, 5 m above home,
/// holding 0 s, reached within 0.5 m, heading kept.
pub fn waypoint(seq: u16, e: f64, n: f64) -> MISSION_ITEM_INT_DATA {
    let g = origin().to_geodetic(&nalgebra::Vector3::new(e, n, 0.0));
    MISSION_ITEM_INT_DATA {
        param1: 0.0,
        param2: 0.5,
        param3: 0.0,
        param4: f32::NAN,
        x: to_e7(g.latitude),
        y: to_e7(g.longitude),
        z: 5.0,
        seq,
        command: MavCmd::MAV_CMD_NAV_WAYPOINT,
        target_system: SYSTEM,
        target_component: 1,
        frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
        current: u8::from(seq == 0),
        autocontinue: 1,
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
    }
}

pub const NAN7: [f32; 7] = [f32::NAN; 7];

/// The STATUSTEXTs among `messages`, their chunks put together, one a line.
pub fn texts(messages: &[MavMessage]) -> String {
    let mut out = String::new();
    for m in messages {
        if let MavMessage::STATUSTEXT(t) = m {
            let bytes: &[u8] = &t.text[..];
            let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
            out.push_str(&String::from_utf8_lossy(&bytes[..end]));
            if t.id == 0 || end < 50 {
                out.push('\n');
            }
        }
    }
    out
}
