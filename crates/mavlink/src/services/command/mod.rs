//! The command service: the vehicle's flight commands and modes, each
//! answered with a COMMAND_ACK ([`protocol`]: `ACCEPTED`, `DENIED` with the
//! reason in a STATUSTEXT — the world's own words: what is wrong
//! and what would be valid — or `UNSUPPORTED`).
//!
//! | command | what it does |
//! |---|---|
//! | `COMPONENT_ARM_DISARM` (400) | param1 1 arm, 0 disarm (param2 21196 forces a disarm in the air); arming in a selected mission or take-off mode starts it |
//! | `NAV_TAKEOFF` (22) | param7 altitude above mean sea level (NaN: `MIS_TAKEOFF_ALT` above home) |
//! | `NAV_LAND` (21) | param5/6 latitude/longitude (NaN or 0: here) |
//! | `NAV_RETURN_TO_LAUNCH` (20) | return home and land |
//! | `NAV_LOITER_UNLIM` (17) | hold |
//! | `DO_SET_MODE` (176) | PX4 modes ([`modes`], [`crate::px4`]): position, hold, mission, return, land, takeoff, offboard |
//! | `DO_REPOSITION` (192) | go to param5/6 (or x/y) at param7 altitude (AMSL, or above home in a relative frame), at param1 m/s, yaw param4 rad (NaN keeps each) |
//! | `MISSION_START` (300) | fly the mission (from param1) |
//! | `DO_CHANGE_SPEED` (178) | param2 m/s: the cruise speed |
//! | `USER_2` (31011) | fly the paper's loop (a flip about body x) from here |
//!
//! Other services own their commands (the router hands them over):
//! telemetry the message intervals and requests, the mission service
//! `DO_SET_MISSION_CURRENT`, the time service the lockstep step. Any other
//! command is `UNSUPPORTED`.
//!
//! The service keeps the PX4 mode a client selected last: shown while
//! landed (PX4 keeps a selected mode on the ground), started on arming
//! (mission, take-off), back to hold on landing.

pub mod modes;
pub mod protocol;

use mavlink::dialects::common::{MavCmd, MavResult};
use quatcopter_core::math::frames;

use crate::px4::Px4Mode;
use crate::services::command::protocol::{Request, accept, ack, deny};
use crate::services::offboard::OffboardService;
use crate::services::{Client, Io, Key, Service, Ticket, Waiting};
use crate::world::{Command, CommandError, LandedState, ParamValue, Reply, Snapshot};

/// PX4's magic number in param2 of ARM_DISARM that forces it.
pub const FORCE: f32 = 21196.0;

/// What follows an accepted command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Next {
    Nothing,
    /// Arming with the mission selected: start it.
    StartMission,
    /// Arming with take-off selected: take off.
    Takeoff,
}

/// What an answer of the world is for.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Then {
    /// A COMMAND_ACK for `command`; `next` follows an accepted one.
    Ack {
        to: Client,
        command: MavCmd,
        next: Next,
    },
    /// The follow-up of `command`, accepted: its error becomes a
    /// STATUSTEXT, then `command`'s COMMAND_ACK (accepted) goes out.
    FollowUp {
        to: Client,
        command: MavCmd,
        what: &'static str,
    },
    /// A request of the service's own: its error becomes a STATUSTEXT.
    Quiet { what: &'static str },
}

/// The command service.
#[derive(Debug)]
pub(crate) struct CommandService {
    /// The mode a client selected last.
    selected: Px4Mode,
    was_on_ground: bool,
    waiting: Waiting<Then>,
}

impl CommandService {
    /// The service, the world as `first` shows it.
    pub(crate) fn new(first: &Snapshot) -> Self {
        Self {
            selected: Px4Mode::Hold,
            was_on_ground: first.flight.landed == LandedState::OnGround,
            waiting: Waiting::new(Key::Command),
        }
    }

    /// The mode a client selected last.
    pub(crate) fn selected(&self) -> Px4Mode {
        self.selected
    }

    /// Runs `command` for `to`: acknowledged once the world has done it.
    fn run(&mut self, io: &Io<'_>, to: Client, command: MavCmd, world: Command, next: Next) {
        self.waiting.ask(io, world, Then::Ack { to, command, next });
    }

    /// A command for this service (any the other services do not own).
    pub(crate) fn command(
        &mut self,
        from: Client,
        r: &Request,
        io: &mut Io<'_>,
        offboard: &OffboardService,
    ) {
        use MavCmd as C;
        let command = r.command;
        let here = io.snap.vehicle.position_i;
        let site = io.site();
        match command {
            C::MAV_CMD_COMPONENT_ARM_DISARM => {
                if r.p[0] == 1.0 {
                    let next = match self.selected {
                        Px4Mode::Mission => Next::StartMission,
                        Px4Mode::Takeoff => Next::Takeoff,
                        _ => Next::Nothing,
                    };
                    self.run(io, from, command, Command::Arm, next);
                } else if r.p[0] == 0.0 {
                    let force = r.p[1] == FORCE;
                    self.run(io, from, command, Command::Disarm { force }, Next::Nothing);
                } else {
                    let why = format!("param1 must be 1 (arm) or 0 (disarm), got {}", r.p[0]);
                    deny(io, from, command, &why);
                }
            }
            C::MAV_CMD_NAV_TAKEOFF => {
                let altitude = if r.alt.is_finite() {
                    let home = site.home_i().z;
                    let h = r.local_z(&site, 0.0) - home;
                    if h <= 0.5 {
                        let why = format!(
                            "param7 {} m is not above home ({:.1} m AMSL); NAV_TAKEOFF's altitude is above mean sea level, as in PX4 (NaN: MIS_TAKEOFF_ALT)",
                            r.alt,
                            site.amsl(home)
                        );
                        deny(io, from, command, &why);
                        return;
                    }
                    Some(h)
                } else {
                    None
                };
                self.run(
                    io,
                    from,
                    command,
                    Command::Takeoff { altitude },
                    Next::Nothing,
                );
            }
            C::MAV_CMD_NAV_LAND => {
                let xy = r.local_xy(&site, [here[0], here[1]]);
                let position = (xy != [here[0], here[1]]).then_some(xy);
                self.run(io, from, command, Command::Land { position }, Next::Nothing);
            }
            C::MAV_CMD_NAV_RETURN_TO_LAUNCH => {
                self.run(io, from, command, Command::ReturnToLaunch, Next::Nothing);
            }
            C::MAV_CMD_NAV_LOITER_UNLIM => {
                self.selected = Px4Mode::Hold;
                self.run(io, from, command, Command::Hold, Next::Nothing);
            }
            C::MAV_CMD_DO_SET_MODE => self.set_mode_command(from, r, io, offboard),
            C::MAV_CMD_DO_REPOSITION => {
                let [x, y] = r.local_xy(&site, [here[0], here[1]]);
                let z = r.local_z(&site, here[2]);
                let speed = (r.p[0].is_finite() && r.p[0] > 0.0).then(|| f64::from(r.p[0]));
                let yaw = r.p[3]
                    .is_finite()
                    .then(|| frames::yaw_from_heading(f64::from(r.p[3])));
                self.selected = Px4Mode::Hold;
                let go = Command::GoTo {
                    position: [x, y, z],
                    yaw,
                    speed,
                };
                self.run(io, from, command, go, Next::Nothing);
            }
            C::MAV_CMD_MISSION_START => {
                let first = r.p[0];
                let mission = &io.snap.flight.mission;
                if first.is_finite()
                    && first >= 0.0
                    && (first as usize) < mission.count
                    && first as usize != mission.current
                {
                    let set = Command::SetMissionCurrent {
                        index: first as usize,
                    };
                    let then = Then::Quiet {
                        what: "mission start",
                    };
                    self.waiting.ask(io, set, then);
                }
                self.selected = Px4Mode::Mission;
                self.run(io, from, command, Command::StartMission, Next::Nothing);
            }
            C::MAV_CMD_DO_CHANGE_SPEED => {
                let v = r.p[1];
                if !(v.is_finite() && v > 0.0) {
                    deny(
                        io,
                        from,
                        command,
                        &format!("param2 must be a speed > 0 m/s, got {v}"),
                    );
                    return;
                }
                let set = Command::SetParameter {
                    name: "cruise_speed".into(),
                    value: ParamValue::Number(f64::from(v)),
                };
                self.run(io, from, command, set, Next::Nothing);
            }
            C::MAV_CMD_USER_2 => self.run(io, from, command, Command::Loop, Next::Nothing),
            other => ack(io, from, other, MavResult::MAV_RESULT_UNSUPPORTED),
        }
    }
}

impl Service for CommandService {
    fn answered(&mut self, ticket: Ticket, result: Result<Reply, CommandError>, io: &mut Io<'_>) {
        let Some(then) = self.waiting.take(ticket) else {
            return;
        };
        match then {
            Then::Ack { to, command, next } => match result {
                // A follow-up (arming in a selected mission or take-off
                // mode starts it) is run before the COMMAND_ACK, which then
                // shows it.
                Ok(_) => {
                    let (world, what) = match next {
                        Next::Nothing => return accept(io, to, command),
                        Next::StartMission => (Command::StartMission, "mission"),
                        Next::Takeoff => (Command::Takeoff { altitude: None }, "takeoff"),
                    };
                    self.waiting
                        .ask(io, world, Then::FollowUp { to, command, what });
                }
                Err(e) => deny(io, to, command, &e.to_string()),
            },
            Then::FollowUp { to, command, what } => {
                if let Err(e) = result {
                    io.warn(&format!("{what}: {e}"));
                }
                accept(io, to, command);
            }
            Then::Quiet { what } => {
                if let Err(e) = result {
                    io.warn(&format!("{what}: {e}"));
                }
            }
        }
    }

    /// Landed: the selected mode goes back to hold, as PX4's does.
    fn snapshot(&mut self, io: &mut Io<'_>) {
        let on_ground = io.snap.flight.landed == LandedState::OnGround;
        if on_ground && !self.was_on_ground {
            self.selected = Px4Mode::Hold;
        }
        self.was_on_ground = on_ground;
    }

    fn restart(&mut self, _io: &mut Io<'_>) {
        self.selected = Px4Mode::Hold;
    }
}
