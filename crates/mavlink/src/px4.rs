//! PX4's flight modes as MAVLink carries them, and how the world autopilot's
//! modes map onto them.
//!
//! PX4 puts its mode in HEARTBEAT's `custom_mode` as `main_mode` in byte 2
//! and `sub_mode` in byte 3 (`custom_mode = main << 16 | sub << 24`; its
//! `px4_custom_mode` union), and a client sets one with
//! `MAV_CMD_DO_SET_MODE` (param1 with `MAV_MODE_FLAG_CUSTOM_MODE_ENABLED`,
//! param2 the main mode, param3 the sub mode) or `SET_MODE`. Main modes:
//! manual 1, altitude 2, position 3, auto 4, acro 5, offboard 6,
//! stabilized 7; auto's sub modes: ready 1, takeoff 2, loiter (hold) 3,
//! mission 4, RTL 5, land 6.
//!
//! ```
//! use quatcopter_mavlink::px4::Px4Mode;
//! assert_eq!(Px4Mode::Mission.custom_mode(), 0x0404_0000);
//! assert_eq!(Px4Mode::from_custom_mode(0x0404_0000), Some(Px4Mode::Mission));
//! assert_eq!(Px4Mode::from_parts(6, 0), Some(Px4Mode::Offboard));
//! ```

use mavlink::dialects::common::MavModeFlag;

use crate::world::Mode;

/// PX4's main modes.
pub mod main {
    /// Manual.
    pub const MANUAL: u8 = 1;
    /// Altitude control.
    pub const ALTCTL: u8 = 2;
    /// Position control.
    pub const POSCTL: u8 = 3;
    /// Automatic (with a sub mode).
    pub const AUTO: u8 = 4;
    /// Acro (body rates).
    pub const ACRO: u8 = 5;
    /// Offboard.
    pub const OFFBOARD: u8 = 6;
    /// Stabilized.
    pub const STABILIZED: u8 = 7;
}

/// PX4's sub modes of [`main::AUTO`].
pub mod auto {
    /// Ready.
    pub const READY: u8 = 1;
    /// Take-off.
    pub const TAKEOFF: u8 = 2;
    /// Loiter (QGroundControl's and MAVSDK's "Hold").
    pub const LOITER: u8 = 3;
    /// Mission.
    pub const MISSION: u8 = 4;
    /// Return to launch.
    pub const RTL: u8 = 5;
    /// Land.
    pub const LAND: u8 = 6;
}

/// The PX4 modes this vehicle reports and accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Px4Mode {
    /// Position control (here: hold, or a pilot's stick through the world
    /// page).
    Position,
    /// Hold (auto loiter).
    Hold,
    /// Mission.
    Mission,
    /// Return to launch.
    Return,
    /// Land.
    Land,
    /// Take-off.
    Takeoff,
    /// Offboard.
    Offboard,
    /// Acro: reported while the paper's loop flies (not settable).
    Acro,
}

impl Px4Mode {
    /// `(main, sub)`.
    #[must_use]
    pub fn parts(self) -> (u8, u8) {
        match self {
            Self::Position => (main::POSCTL, 0),
            Self::Hold => (main::AUTO, auto::LOITER),
            Self::Mission => (main::AUTO, auto::MISSION),
            Self::Return => (main::AUTO, auto::RTL),
            Self::Land => (main::AUTO, auto::LAND),
            Self::Takeoff => (main::AUTO, auto::TAKEOFF),
            Self::Offboard => (main::OFFBOARD, 0),
            Self::Acro => (main::ACRO, 0),
        }
    }

    /// HEARTBEAT's `custom_mode`.
    #[must_use]
    pub fn custom_mode(self) -> u32 {
        let (m, s) = self.parts();
        (u32::from(m) << 16) | (u32::from(s) << 24)
    }

    /// The mode of a `(main, sub)` pair a client asks for; `None` for one
    /// this vehicle does not fly (manual, altitude, stabilized, acro, ...).
    /// The sub mode of position and offboard is not looked at.
    #[must_use]
    pub fn from_parts(main_mode: u8, sub_mode: u8) -> Option<Self> {
        Some(match (main_mode, sub_mode) {
            (main::POSCTL, _) => Self::Position,
            (main::OFFBOARD, _) => Self::Offboard,
            (main::AUTO, auto::LOITER) => Self::Hold,
            (main::AUTO, auto::MISSION) => Self::Mission,
            (main::AUTO, auto::RTL) => Self::Return,
            (main::AUTO, auto::LAND) => Self::Land,
            (main::AUTO, auto::TAKEOFF) => Self::Takeoff,
            _ => return None,
        })
    }

    /// The mode of a HEARTBEAT `custom_mode`.
    #[must_use]
    pub fn from_custom_mode(custom_mode: u32) -> Option<Self> {
        let [_, _, m, s] = custom_mode.to_le_bytes();
        Self::from_parts(m, s)
    }

    /// Its name, as QGroundControl shows it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Position => "Position",
            Self::Hold => "Hold",
            Self::Mission => "Mission",
            Self::Return => "Return",
            Self::Land => "Land",
            Self::Takeoff => "Takeoff",
            Self::Offboard => "Offboard",
            Self::Acro => "Acro",
        }
    }

    /// HEARTBEAT's `base_mode` flags besides armed, as PX4 sets them:
    /// custom mode always; manual input, stabilize, guided and auto by mode.
    #[must_use]
    pub fn base_mode(self) -> MavModeFlag {
        let custom = MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
        let auto = MavModeFlag::MAV_MODE_FLAG_AUTO_ENABLED
            | MavModeFlag::MAV_MODE_FLAG_STABILIZE_ENABLED
            | MavModeFlag::MAV_MODE_FLAG_GUIDED_ENABLED;
        custom
            | match self {
                Self::Position => {
                    MavModeFlag::MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
                        | MavModeFlag::MAV_MODE_FLAG_STABILIZE_ENABLED
                        | MavModeFlag::MAV_MODE_FLAG_GUIDED_ENABLED
                }
                Self::Acro => MavModeFlag::MAV_MODE_FLAG_MANUAL_INPUT_ENABLED,
                _ => auto,
            }
    }

    /// The PX4 mode that describes what the world autopilot flies. On the
    /// ground (and for a hold or go-to) it is the mode a client selected
    /// last (`selected`: position or hold; PX4 keeps a selected mode while
    /// landed).
    #[must_use]
    pub fn of(mode: &Mode, selected: Self) -> Self {
        match mode {
            Mode::Ground { .. } => selected,
            Mode::Hold { .. } | Mode::GoTo { .. } => match selected {
                Self::Position => Self::Position,
                _ => Self::Hold,
            },
            Mode::Velocity { .. } => Self::Position,
            Mode::Loop { .. } | Mode::Outside => Self::Acro,
            Mode::Scenario | Mode::Mission { .. } => Self::Mission,
            Mode::Takeoff { .. } => Self::Takeoff,
            Mode::Land { .. } => Self::Land,
            Mode::Return { .. } => Self::Return,
            Mode::Offboard { .. } => Self::Offboard,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_round_trips_its_custom_mode() {
        for m in [
            Px4Mode::Position,
            Px4Mode::Hold,
            Px4Mode::Mission,
            Px4Mode::Return,
            Px4Mode::Land,
            Px4Mode::Takeoff,
            Px4Mode::Offboard,
        ] {
            assert_eq!(Px4Mode::from_custom_mode(m.custom_mode()), Some(m), "{m:?}");
            let [r0, r1, _, _] = m.custom_mode().to_le_bytes();
            assert_eq!((r0, r1), (0, 0), "reserved bytes");
        }
        // PX4's own numbers: hold is 0x03040000, offboard 0x00060000.
        assert_eq!(Px4Mode::Hold.custom_mode(), 0x0304_0000);
        assert_eq!(Px4Mode::Offboard.custom_mode(), 0x0006_0000);
        assert_eq!(Px4Mode::from_parts(main::MANUAL, 0), None);
        assert_eq!(Px4Mode::from_parts(main::AUTO, auto::READY), None);
    }
}
