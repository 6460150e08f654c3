//! PX4 modes a client asks for, by `DO_SET_MODE` (param1 with
//! `MAV_MODE_FLAG_CUSTOM_MODE_ENABLED`, param2 the main mode, param3 the
//! sub mode) or the legacy SET_MODE message (answered with a COMMAND_ACK
//! for `DO_SET_MODE`, as PX4 does).
//!
//! | PX4 mode | what the vehicle does |
//! |---|---|
//! | Position, Hold | holds (idles when landed) |
//! | Mission | flies the mission; while disarmed it is selected and starts on arming |
//! | Return | returns to launch |
//! | Land | lands here |
//! | Takeoff | takes off to `MIS_TAKEOFF_ALT`; while disarmed it is selected and starts on arming |
//! | Offboard | flies the streamed setpoints; refused unless setpoints arrived within `COM_OF_LOSS_T` (PX4's rule, [`OffboardService::entry`]) |

use mavlink::dialects::common::{MavCmd, MavModeFlag, SET_MODE_DATA};

use crate::px4::Px4Mode;
use crate::services::command::protocol::{Request, accept, deny};
use crate::services::command::{CommandService, Next};
use crate::services::offboard::OffboardService;
use crate::services::{Client, Io};
use crate::world::{Command, Mode};

impl CommandService {
    /// `DO_SET_MODE`.
    pub(crate) fn set_mode_command(
        &mut self,
        from: Client,
        r: &Request,
        io: &mut Io<'_>,
        offboard: &OffboardService,
    ) {
        let command = r.command;
        let base = r.p[0];
        if !(base.is_finite()
            && (base as u32) & u32::from(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.bits())
                != 0)
        {
            deny(
                io,
                from,
                command,
                "only PX4 custom modes are supported (param1 with MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)",
            );
            return;
        }
        let (main, sub) = (r.p[1], r.p[2]);
        let sub = if sub.is_finite() { sub as u8 } else { 0 };
        match Px4Mode::from_parts(if main.is_finite() { main as u8 } else { 0 }, sub) {
            Some(mode) => self.set_mode(from, command, mode, io, offboard),
            None => deny(
                io,
                from,
                command,
                &format!(
                    "PX4 mode main {main} sub {sub} is not supported; supported: position, hold, mission, return, land, takeoff, offboard"
                ),
            ),
        }
    }

    /// The legacy SET_MODE message.
    pub(crate) fn set_mode_message(
        &mut self,
        from: Client,
        m: &SET_MODE_DATA,
        io: &mut Io<'_>,
        offboard: &OffboardService,
    ) {
        let command = MavCmd::MAV_CMD_DO_SET_MODE;
        if !m
            .base_mode
            .contains(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)
        {
            deny(io, from, command, "only PX4 custom modes are supported");
            return;
        }
        match Px4Mode::from_custom_mode(m.custom_mode) {
            Some(mode) => self.set_mode(from, command, mode, io, offboard),
            None => deny(
                io,
                from,
                command,
                &format!("custom mode {:#010x} is not supported", m.custom_mode),
            ),
        }
    }

    /// A PX4 mode a client asks for.
    fn set_mode(
        &mut self,
        from: Client,
        command: MavCmd,
        mode: Px4Mode,
        io: &mut Io<'_>,
        offboard: &OffboardService,
    ) {
        let armed = io.snap.flight.armed;
        let landed = matches!(io.snap.mode, Mode::Ground { .. });
        let plain = Next::Nothing;
        match mode {
            Px4Mode::Hold | Px4Mode::Position => {
                self.selected = mode;
                self.run(io, from, command, Command::Hold, plain);
            }
            Px4Mode::Mission => {
                self.selected = mode;
                if armed {
                    self.run(io, from, command, Command::StartMission, plain);
                } else {
                    accept(io, from, command);
                }
            }
            Px4Mode::Takeoff => {
                if armed {
                    self.run(
                        io,
                        from,
                        command,
                        Command::Takeoff { altitude: None },
                        plain,
                    );
                } else {
                    self.selected = mode;
                    accept(io, from, command);
                }
            }
            Px4Mode::Return => self.run(io, from, command, Command::ReturnToLaunch, plain),
            Px4Mode::Land => {
                if landed {
                    accept(io, from, command);
                } else {
                    self.run(io, from, command, Command::Land { position: None }, plain);
                }
            }
            Px4Mode::Offboard => match offboard.entry(io) {
                Some(setpoint) => {
                    let fly = Command::Setpoint {
                        setpoint,
                        timeout: None,
                    };
                    self.run(io, from, command, fly, plain);
                }
                None => deny(
                    io,
                    from,
                    command,
                    "offboard needs setpoints streaming first (SET_POSITION_TARGET_LOCAL_NED or SET_ATTITUDE_TARGET), as PX4 does",
                ),
            },
            Px4Mode::Acro => deny(io, from, command, "acro is not a mode clients can set"),
        }
    }
}
