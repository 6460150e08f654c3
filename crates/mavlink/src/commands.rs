//! Commands (COMMAND_LONG, COMMAND_INT) and mode changes (DO_SET_MODE,
//! SET_MODE), each answered with a COMMAND_ACK: `ACCEPTED`, `DENIED` with
//! the reason in a STATUSTEXT (the live session's own words: what is wrong
//! and what would be valid), or `UNSUPPORTED`.
//!
//! | command | what it does |
//! |---|---|
//! | `COMPONENT_ARM_DISARM` (400) | param1 1 arm, 0 disarm (param2 21196 forces a disarm in the air); arming in a selected mission or take-off mode starts it |
//! | `NAV_TAKEOFF` (22) | param7 altitude above mean sea level (NaN: `MIS_TAKEOFF_ALT` above home) |
//! | `NAV_LAND` (21) | param5/6 latitude/longitude (NaN or 0: here) |
//! | `NAV_RETURN_TO_LAUNCH` (20) | return home and land |
//! | `NAV_LOITER_UNLIM` (17) | hold |
//! | `DO_SET_MODE` (176) | PX4 modes, see [`crate::px4`]: position, hold, mission, return, land, takeoff, offboard |
//! | `DO_REPOSITION` (192) | go to param5/6 (or x/y) at param7 altitude (AMSL, or above home in a relative frame), at param1 m/s, yaw param4 rad (NaN keeps each) |
//! | `MISSION_START` (300), `DO_SET_MISSION_CURRENT` (224) | fly the mission (from param1) / set its current item |
//! | `DO_CHANGE_SPEED` (178) | param2 m/s: the cruise speed |
//! | `SET_MESSAGE_INTERVAL` (511), `GET_MESSAGE_INTERVAL` (510) | a stream's interval, µs (−1 off, 0 default) |
//! | `REQUEST_MESSAGE` (512), `REQUEST_AUTOPILOT_CAPABILITIES` (520) | send a message once |
//! | `USER_1` (31010) | lockstep: advance the simulation param1 s (acknowledged once run) |
//! | `USER_2` (31011) | fly the paper's loop (a flip about body x) from here |

use mavlink::dialects::common::{
    COMMAND_ACK_DATA, COMMAND_INT_DATA, COMMAND_LONG_DATA, MESSAGE_INTERVAL_DATA, MavCmd, MavFrame,
    MavMessage, MavModeFlag, MavResult, MavSeverity, SET_MODE_DATA,
};
use nalgebra::Vector3;
use quatcopter_world::{Command, CommandError, FlightMode as Mode, ParamValue, Reply};

use crate::protocol::{Ctx, From, Protocol, Then};
use crate::px4::Px4Mode;
use crate::telemetry;
use quatcopter_core::environment::geodetic::{Geodetic, from_e7};
use quatcopter_core::math::frames;

/// PX4's magic number in param2 of ARM_DISARM that forces it.
pub const FORCE: f32 = 21196.0;
/// A lockstep step advances at most this long, simulated s.
pub const MAX_STEP: f64 = 3600.0;

/// A command's parameters, from COMMAND_LONG or COMMAND_INT: positions in
/// degrees (NaN when not given) and the frame's altitude meaning.
#[derive(Debug, Clone, Copy)]
struct Params {
    p: [f32; 4],
    lat: f64,
    lon: f64,
    alt: f32,
    relative: bool,
}

impl Protocol {
    pub(crate) fn command_long(&mut self, from: From, c: &COMMAND_LONG_DATA) {
        let p = Params {
            p: [c.param1, c.param2, c.param3, c.param4],
            lat: f64::from(c.param5),
            lon: f64::from(c.param6),
            alt: c.param7,
            relative: false,
        };
        self.command(from, c.command, p);
    }

    pub(crate) fn command_int(&mut self, from: From, c: &COMMAND_INT_DATA) {
        let relative = matches!(
            c.frame,
            MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT | MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT
        );
        let deg = |v: i32| if v == i32::MAX { f64::NAN } else { from_e7(v) };
        let p = Params {
            p: [c.param1, c.param2, c.param3, c.param4],
            lat: deg(c.x),
            lon: deg(c.y),
            alt: c.z,
            relative,
        };
        self.command(from, c.command, p);
    }

    pub(crate) fn ack(&mut self, to: From, command: MavCmd, result: MavResult) {
        self.reply(
            to,
            &MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
                command,
                result,
                progress: 0,
                result_param2: 0,
                target_system: to.system,
                target_component: to.component,
            }),
        );
    }

    fn deny(&mut self, to: From, command: MavCmd, why: &str) {
        self.ack(to, command, MavResult::MAV_RESULT_DENIED);
        self.say(
            MavSeverity::MAV_SEVERITY_WARNING,
            &format!("{command:?} denied: {why}"),
        );
    }

    fn run(&self, to: From, command: MavCmd, live: Command, then: Then) {
        self.submit(live, Ctx::Ack { to, command, then });
    }

    /// A command's answer from the live session.
    pub(crate) fn acked(
        &mut self,
        to: From,
        command: MavCmd,
        then: Then,
        result: Result<Reply, CommandError>,
    ) {
        // A follow-up (arming in a selected mission or take-off mode
        // starts it) is run before the COMMAND_ACK, which then shows it.
        let follow_up = |what| Ctx::FollowedUp { to, command, what };
        match result {
            Ok(_) => match then {
                Then::Nothing => self.ack(to, command, MavResult::MAV_RESULT_ACCEPTED),
                Then::StartMission => {
                    self.submit(Command::StartMission, follow_up("mission"));
                }
                Then::Takeoff => {
                    self.submit(Command::Takeoff { altitude: None }, follow_up("takeoff"));
                }
                Then::SayCurrent => {
                    self.ack(to, command, MavResult::MAV_RESULT_ACCEPTED);
                    self.last_current_changed();
                }
            },
            Err(e) => self.deny(to, command, &e.to_string()),
        }
    }

    fn last_current_changed(&mut self) {
        let m = telemetry::mission_current(&self.latest());
        self.broadcast(&m);
    }

    /// The altitude of a position in the local frame: `alt` above mean
    /// sea level, or above home when `relative`; NaN keeps `keep`.
    fn local_altitude(&self, p: &Params, keep: f64) -> f64 {
        if !p.alt.is_finite() {
            return keep;
        }
        let home = self.snap.flight.home_i[2];
        if p.relative {
            home + f64::from(p.alt)
        } else {
            f64::from(p.alt) - self.cfg.origin.point().altitude
        }
    }

    /// The local point of `p`'s latitude and longitude (NaN or both 0:
    /// `keep`'s x and y).
    fn local_xy(&self, p: &Params, keep: [f64; 2]) -> [f64; 2] {
        if !(p.lat.is_finite() && p.lon.is_finite()) || (p.lat == 0.0 && p.lon == 0.0) {
            return keep;
        }
        let l = self.cfg.origin.to_local(&Geodetic {
            latitude: p.lat,
            longitude: p.lon,
            altitude: self.cfg.origin.point().altitude,
        });
        [l.x, l.y]
    }

    fn command(&mut self, from: From, command: MavCmd, p: Params) {
        use MavCmd as C;
        let here: Vector3<f64> = self.snap.vehicle.position_i.into();
        match command {
            C::MAV_CMD_COMPONENT_ARM_DISARM => {
                if p.p[0] == 1.0 {
                    let then = match self.selected {
                        Px4Mode::Mission => Then::StartMission,
                        Px4Mode::Takeoff => Then::Takeoff,
                        _ => Then::Nothing,
                    };
                    self.run(from, command, Command::Arm, then);
                } else if p.p[0] == 0.0 {
                    let force = p.p[1] == FORCE;
                    self.run(from, command, Command::Disarm { force }, Then::Nothing);
                } else {
                    self.deny(
                        from,
                        command,
                        &format!("param1 must be 1 (arm) or 0 (disarm), got {}", p.p[0]),
                    );
                }
            }
            C::MAV_CMD_NAV_TAKEOFF => {
                let altitude = if p.alt.is_finite() {
                    let h = self.local_altitude(&p, 0.0) - self.snap.flight.home_i[2];
                    if h <= 0.5 {
                        let home_amsl =
                            self.cfg.origin.point().altitude + self.snap.flight.home_i[2];
                        self.deny(
                            from,
                            command,
                            &format!(
                                "param7 {} m is not above home ({home_amsl:.1} m AMSL); NAV_TAKEOFF's altitude is above mean sea level, as in PX4 (NaN: MIS_TAKEOFF_ALT)",
                                p.alt
                            ),
                        );
                        return;
                    }
                    Some(h)
                } else {
                    None
                };
                self.run(from, command, Command::Takeoff { altitude }, Then::Nothing);
            }
            C::MAV_CMD_NAV_LAND => {
                let xy = self.local_xy(&p, [here.x, here.y]);
                let position = (xy != [here.x, here.y]).then_some(xy);
                self.run(from, command, Command::Land { position }, Then::Nothing);
            }
            C::MAV_CMD_NAV_RETURN_TO_LAUNCH => {
                self.run(from, command, Command::ReturnToLaunch, Then::Nothing);
            }
            C::MAV_CMD_NAV_LOITER_UNLIM => {
                self.selected = Px4Mode::Hold;
                self.run(from, command, Command::Hold, Then::Nothing);
            }
            C::MAV_CMD_DO_SET_MODE => {
                let base = p.p[0];
                if !(base.is_finite()
                    && (base as u32)
                        & u32::from(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.bits())
                        != 0)
                {
                    self.deny(from, command, "only PX4 custom modes are supported (param1 with MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)");
                    return;
                }
                let (main, sub) = (p.p[1], p.p[2]);
                let sub = if sub.is_finite() { sub as u8 } else { 0 };
                match Px4Mode::from_parts(if main.is_finite() { main as u8 } else { 0 }, sub) {
                    Some(mode) => self.set_mode(from, command, mode),
                    None => self.deny(
                        from,
                        command,
                        &format!("PX4 mode main {main} sub {sub} is not supported; supported: position, hold, mission, return, land, takeoff, offboard"),
                    ),
                }
            }
            C::MAV_CMD_DO_REPOSITION => {
                let [x, y] = self.local_xy(&p, [here.x, here.y]);
                let z = self.local_altitude(&p, here.z);
                let speed = (p.p[0].is_finite() && p.p[0] > 0.0).then(|| f64::from(p.p[0]));
                let yaw = p.p[3]
                    .is_finite()
                    .then(|| frames::yaw_from_heading(f64::from(p.p[3])));
                self.selected = Px4Mode::Hold;
                self.run(
                    from,
                    command,
                    Command::GoTo {
                        position: [x, y, z],
                        yaw,
                        speed,
                    },
                    Then::Nothing,
                );
            }
            C::MAV_CMD_MISSION_START => {
                let first = p.p[0];
                if first.is_finite()
                    && first >= 0.0
                    && (first as usize) < self.snap.flight.mission.count
                    && first as usize != self.snap.flight.mission.current
                {
                    self.submit(
                        Command::SetMissionCurrent {
                            index: first as usize,
                        },
                        Ctx::Quiet {
                            what: "mission start",
                        },
                    );
                }
                self.selected = Px4Mode::Mission;
                self.run(from, command, Command::StartMission, Then::Nothing);
            }
            C::MAV_CMD_DO_SET_MISSION_CURRENT => {
                let i = p.p[0];
                if !(i.is_finite() && i >= 0.0) {
                    self.deny(
                        from,
                        command,
                        &format!("param1 must be an item index >= 0, got {i}"),
                    );
                    return;
                }
                self.run(
                    from,
                    command,
                    Command::SetMissionCurrent { index: i as usize },
                    Then::SayCurrent,
                );
            }
            C::MAV_CMD_DO_CHANGE_SPEED => {
                let v = p.p[1];
                if !(v.is_finite() && v > 0.0) {
                    self.deny(
                        from,
                        command,
                        &format!("param2 must be a speed > 0 m/s, got {v}"),
                    );
                    return;
                }
                self.run(
                    from,
                    command,
                    Command::SetParameter {
                        name: "cruise_speed".into(),
                        value: ParamValue::Number(f64::from(v)),
                    },
                    Then::Nothing,
                );
            }
            C::MAV_CMD_SET_MESSAGE_INTERVAL => {
                let (id, us) = (p.p[0], p.p[1]);
                let ok = id.is_finite() && id >= 0.0 && us.is_finite() && us >= -1.0;
                let id = id as u32;
                let done = ok && {
                    let (interval, default) = if us == 0.0 {
                        (None, true)
                    } else if us < 0.0 {
                        (None, false)
                    } else {
                        (Some((f64::from(us) * 1e-6).max(1e-3)), false)
                    };
                    self.set_interval(from.peer.link, id, interval, default)
                };
                if done {
                    self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                } else {
                    self.deny(
                        from,
                        command,
                        &format!("message {} is not streamed by this vehicle (or interval {} us is not -1, 0 or > 0)", p.p[0], p.p[1]),
                    );
                }
            }
            C::MAV_CMD_GET_MESSAGE_INTERVAL => {
                let id = p.p[0] as u32;
                let interval_us = match self.interval(from.peer.link, id) {
                    Some(dt) => (dt * 1e6).round() as i32,
                    None if telemetry::can_send(id) => -1,
                    None => 0,
                };
                self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                self.reply(
                    from,
                    &MavMessage::MESSAGE_INTERVAL(MESSAGE_INTERVAL_DATA {
                        interval_us,
                        message_id: id as u16,
                    }),
                );
            }
            C::MAV_CMD_REQUEST_MESSAGE => {
                let id = p.p[0];
                let message = (id.is_finite() && id >= 0.0)
                    .then(|| telemetry::message(id as u32, &self.snap, &self.context()))
                    .flatten();
                match message {
                    Some(m) => {
                        self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                        self.reply(from, &m);
                    }
                    None => self.ack(from, command, MavResult::MAV_RESULT_UNSUPPORTED),
                }
            }
            C::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES => {
                self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                self.reply(from, &telemetry::autopilot_version());
            }
            C::MAV_CMD_USER_1 => {
                let s = f64::from(p.p[0]);
                if !(s.is_finite() && s > 0.0 && s <= MAX_STEP) {
                    self.deny(from, command, &format!("param1 must be the simulated seconds to advance, in (0, {MAX_STEP}], got {s}"));
                    return;
                }
                let ticks = ((s / self.snap.dt).round() as u64).max(1);
                self.run(from, command, Command::Step { ticks }, Then::Nothing);
            }
            C::MAV_CMD_USER_2 => self.run(from, command, Command::Loop, Then::Nothing),
            other => self.ack(from, other, MavResult::MAV_RESULT_UNSUPPORTED),
        }
    }

    /// A PX4 mode a client asks for.
    fn set_mode(&mut self, from: From, command: MavCmd, mode: Px4Mode) {
        let armed = self.snap.flight.armed;
        let landed = matches!(self.snap.mode, Mode::Ground { .. });
        match mode {
            Px4Mode::Hold | Px4Mode::Position => {
                self.selected = mode;
                self.run(from, command, Command::Hold, Then::Nothing);
            }
            Px4Mode::Mission => {
                self.selected = mode;
                if armed {
                    self.run(from, command, Command::StartMission, Then::Nothing);
                } else {
                    self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                }
            }
            Px4Mode::Takeoff => {
                if armed {
                    self.run(
                        from,
                        command,
                        Command::Takeoff { altitude: None },
                        Then::Nothing,
                    );
                } else {
                    self.selected = mode;
                    self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                }
            }
            Px4Mode::Return => self.run(from, command, Command::ReturnToLaunch, Then::Nothing),
            Px4Mode::Land => {
                if landed {
                    self.ack(from, command, MavResult::MAV_RESULT_ACCEPTED);
                } else {
                    self.run(
                        from,
                        command,
                        Command::Land { position: None },
                        Then::Nothing,
                    );
                }
            }
            Px4Mode::Offboard => {
                let timeout = self.snap.flight.settings.setpoint_timeout;
                match self.setpoint {
                    Some((sp, t)) if self.snap.time - t <= timeout => self.run(
                        from,
                        command,
                        Command::Setpoint {
                            setpoint: sp,
                            timeout: None,
                        },
                        Then::Nothing,
                    ),
                    _ => self.deny(
                        from,
                        command,
                        "offboard needs setpoints streaming first (SET_POSITION_TARGET_LOCAL_NED or SET_ATTITUDE_TARGET), as PX4 does",
                    ),
                }
            }
            Px4Mode::Acro => self.deny(from, command, "acro is not a mode clients can set"),
        }
    }

    /// The legacy SET_MODE message (no acknowledgement beyond a COMMAND_ACK
    /// for DO_SET_MODE, as PX4 sends).
    pub(crate) fn set_mode_message(&mut self, from: From, m: &SET_MODE_DATA) {
        let command = MavCmd::MAV_CMD_DO_SET_MODE;
        if !m
            .base_mode
            .contains(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)
        {
            self.deny(from, command, "only PX4 custom modes are supported");
            return;
        }
        match Px4Mode::from_custom_mode(m.custom_mode) {
            Some(mode) => self.set_mode(from, command, mode),
            None => self.deny(
                from,
                command,
                &format!("custom mode {:#010x} is not supported", m.custom_mode),
            ),
        }
    }
}
