//! Why Betaflight refuses to arm, and which of its modes are on: the flag
//! sets MSP_STATUS_EX carries, with Betaflight's own names.
//!
//! The arming-disable flags are `armingDisableFlags_e` (bit *n* =
//! `1 << n`, `src/main/fc/runtime_config.h` 43–71), named as
//! `armingDisableFlagNames` names them (`runtime_config.c` 38–68: what the
//! CLI's `status` and the Configurator print). The modes are Betaflight's
//! "boxes" by permanent id (`src/main/msp/msp_box.c` 48–105).
//!
//! ```
//! use quatcopter_betaflight::arming::{ArmingDisabled, ArmingDisabledSet};
//! let set = ArmingDisabledSet::from_bits((1 << 7) | (1 << 28));
//! assert!(set.contains(ArmingDisabled::Throttle));
//! assert_eq!(set.to_string(), "THROTTLE ARM_SWITCH");
//! assert_eq!(ArmingDisabledSet::from_bits(0).to_string(), "none");
//! ```

use core::fmt;

macro_rules! flags {
    ($($(#[$doc:meta])* $name:ident = $bit:literal, $text:literal;)*) => {
        /// One reason Betaflight refuses to arm (`ARMING_DISABLED_*`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum ArmingDisabled {
            $($(#[$doc])* $name,)*
        }

        impl ArmingDisabled {
            /// Every flag, by bit.
            pub const ALL: &'static [ArmingDisabled] = &[$(ArmingDisabled::$name,)*];

            /// Its bit in the flag word.
            #[must_use]
            pub fn bit(self) -> u32 {
                match self {
                    $(ArmingDisabled::$name => 1 << $bit,)*
                }
            }

            /// Betaflight's name for it (`armingDisableFlagNames`).
            #[must_use]
            pub fn name(self) -> &'static str {
                match self {
                    $(ArmingDisabled::$name => $text,)*
                }
            }
        }
    };
}

flags! {
    /// `NOGYRO`: no gyro detected.
    NoGyro = 0, "NOGYRO";
    /// `FAILSAFE`: failsafe is (or was) active.
    Failsafe = 1, "FAILSAFE";
    /// `RXLOSS`: no valid RC.
    RxLoss = 2, "RXLOSS";
    /// `NOT_DISARMED`: the arm switch was on when RC came (back).
    NotDisarmed = 3, "NOT_DISARMED";
    /// `BOXFAILSAFE`: the failsafe switch is on.
    BoxFailsafe = 4, "BOXFAILSAFE";
    /// `RUNAWAY`: runaway take-off prevention tripped.
    Runaway = 5, "RUNAWAY";
    /// `CRASH`: crash detected.
    Crash = 6, "CRASH";
    /// `THROTTLE`: the throttle is not low.
    Throttle = 7, "THROTTLE";
    /// `ANGLE`: tilted beyond `small_angle`.
    Angle = 8, "ANGLE";
    /// `BOOTGRACE`: within `pwr_on_arm_grace` after boot.
    BootGrace = 9, "BOOTGRACE";
    /// `NOPREARM`: the pre-arm switch is off.
    NoPrearm = 10, "NOPREARM";
    /// `LOAD`: the CPU is overloaded.
    Load = 11, "LOAD";
    /// `CALIB`: sensors are calibrating.
    Calibrating = 12, "CALIB";
    /// `CLI`: the CLI is open.
    Cli = 13, "CLI";
    /// `CMS`: the on-screen menu is open.
    Cms = 14, "CMS";
    /// `BST`.
    Bst = 15, "BST";
    /// `MSP`: disarmed over MSP.
    Msp = 16, "MSP";
    /// `PARALYZE`.
    Paralyze = 17, "PARALYZE";
    /// `GPS`: GPS rescue configured without a fix.
    Gps = 18, "GPS";
    /// `RESCUE_SW`: the GPS rescue switch is on.
    RescueSwitch = 19, "RESCUE_SW";
    /// `DSHOT_TELEM`.
    DshotTelemetry = 20, "DSHOT_TELEM";
    /// `REBOOT_REQD`: a setting needs a reboot.
    RebootRequired = 21, "REBOOT_REQD";
    /// `DSHOT_BBANG`.
    DshotBitbang = 22, "DSHOT_BBANG";
    /// `NO_ACC_CAL`: the accelerometer needs calibrating.
    AccCalibration = 23, "NO_ACC_CAL";
    /// `MOTOR_PROTO`: no motor protocol.
    MotorProtocol = 24, "MOTOR_PROTO";
    /// `FLIP_SWITCH`: crash-flip switch.
    CrashFlip = 25, "FLIP_SWITCH";
    /// `ALT_HOLD_SW`: the altitude-hold switch is on.
    AltHold = 26, "ALT_HOLD_SW";
    /// `POS_HOLD_SW`: the position-hold switch is on.
    PosHold = 27, "POS_HOLD_SW";
    /// `ARM_SWITCH`: the arm switch is on while another flag is set (switch
    /// it off and on again once the others clear).
    ArmSwitch = 28, "ARM_SWITCH";
}

/// A set of [`ArmingDisabled`] flags, as MSP_STATUS_EX's u32 carries them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ArmingDisabledSet(u32);

impl ArmingDisabledSet {
    /// The set of a flag word (unknown bits are kept, shown as `bitN`).
    #[must_use]
    pub fn from_bits(bits: u32) -> Self {
        Self(bits)
    }

    /// The flag word.
    #[must_use]
    pub fn bits(self) -> u32 {
        self.0
    }

    /// Whether no flag is set: Betaflight would arm.
    #[must_use]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Whether `flag` is set.
    #[must_use]
    pub fn contains(self, flag: ArmingDisabled) -> bool {
        self.0 & flag.bit() != 0
    }

    /// The known flags set, by bit.
    pub fn iter(self) -> impl Iterator<Item = ArmingDisabled> {
        ArmingDisabled::ALL
            .iter()
            .copied()
            .filter(move |f| self.contains(*f))
    }
}

impl fmt::Display for ArmingDisabledSet {
    /// Betaflight's names, space-separated, as its `status` prints them;
    /// `none` for the empty set.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return f.write_str("none");
        }
        let mut first = true;
        let known = ArmingDisabled::ALL.iter().fold(0, |m, a| m | a.bit());
        let unknown = (0..32).filter(|b| self.0 & !known & (1 << b) != 0);
        for name in self
            .iter()
            .map(|a| a.name().to_string())
            .chain(unknown.map(|b| format!("bit{b}")))
        {
            if !first {
                f.write_str(" ")?;
            }
            first = false;
            f.write_str(&name)?;
        }
        Ok(())
    }
}

/// A Betaflight mode ("box") by its permanent id (`msp_box.c`), the ones
/// the bridge configures and reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoxId {
    /// `ARM` (0): armed.
    Arm,
    /// `ANGLE` (1): self-levelling, the stick commands an angle.
    Angle,
    /// `HORIZON` (2).
    Horizon,
    /// `FAILSAFE` (27): the failsafe is flying.
    Failsafe,
    /// `AIR MODE` (28).
    AirMode,
}

impl BoxId {
    /// Its permanent id.
    #[must_use]
    pub fn permanent_id(self) -> u8 {
        match self {
            BoxId::Arm => 0,
            BoxId::Angle => 1,
            BoxId::Horizon => 2,
            BoxId::Failsafe => 27,
            BoxId::AirMode => 28,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_flag_has_its_own_bit_and_betaflight_s_name() {
        assert_eq!(ArmingDisabled::ALL.len(), 29);
        for (n, f) in ArmingDisabled::ALL.iter().enumerate() {
            assert_eq!(f.bit(), 1 << n, "{f:?}");
        }
        assert_eq!(ArmingDisabled::Calibrating.name(), "CALIB");
        assert_eq!(ArmingDisabled::RxLoss.name(), "RXLOSS");
        assert_eq!(ArmingDisabled::ArmSwitch.bit(), 1 << 28);
    }

    #[test]
    fn sets_list_known_and_unknown_bits() {
        let s = ArmingDisabledSet::from_bits((1 << 9) | (1 << 13) | (1 << 30));
        assert_eq!(s.to_string(), "BOOTGRACE CLI bit30");
        assert_eq!(
            s.iter().collect::<Vec<_>>(),
            [ArmingDisabled::BootGrace, ArmingDisabled::Cli]
        );
        assert!(!s.is_empty());
        assert!(!s.contains(ArmingDisabled::Throttle));
    }
}
