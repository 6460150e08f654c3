//! A Betaflight configuration that arms and flies quatcopter's quad-X, sent
//! over the CLI, saved, and read back over MSP.
//!
//! What it needs, each from the firmware's source (4.6.0):
//!
//! - **An ARM range on an AUX channel** (`aux 0 0 <aux> 1700 2100 0 0`:
//!   slot 0, mode 0 = ARM, AUX*n+1*, 1700–2100 µs). Without one there is
//!   no arm switch, and stick arming is off (`enable_stick_arming = OFF`),
//!   so nothing arms and no arming-disable flag says why. The range must be
//!   *usable* (start < end, `IS_RANGE_USABLE`); an unstored command leaves
//!   the slot at 900–900, which never is. [`configure`] reads the ranges
//!   back over MSP_MODE_RANGES after the reboot and refuses to go on
//!   without the ARM range.
//! - **The switch toggled after boot**: `rxInit` sets the ARM channel to an
//!   "off" value (`rx/rx.c` 306–320), and an arm switch found on while a
//!   flag is set raises `ARM_SWITCH` until it is switched off
//!   (`updateArmingStatus`, `fc/core.c` 451–458): start with AUX low.
//! - **Throttle low** to arm (`THROTTLE` while `calculateThrottleStatus()
//!   != THROTTLE_LOW`, `core.c` 335–339), level within `small_angle` (25°)
//!   (`ANGLE`), gyro calibrated (`CALIB`, `isCalibrating`): the
//!   calibration lasts `gyro_calib_duration` (in 10 ms of the firmware's
//!   clock; 125 by default, 50 at least) *counted in gyro-task cycles*
//!   (`gyroCalculateCalibratingCycles`, `sensors/gyro.c` 163–166), and
//!   restarts while the gyro's spread exceeds `gyro_calib_noise_limit`
//!   (48), so keep the vehicle still (the bridge sends the true, noiseless
//!   rates). `pwr_on_arm_grace` (5 s by default) blocks arming after boot
//!   (`BOOTGRACE`).
//! - **The motor protocol** is PWM in the SITL (its default; a DShot
//!   protocol there has no driver and would leave the motors null).
//! - **`yaw_motors_reversed = ON`**: quatcopter's rotor spin is
//!   Betaflight's "props out" ([`crate::betaflight`]).
//! - **A mode for each flight style**: ANGLE on another AUX (`aux 1 1
//!   <aux> 1700 2100 0 0`); with it off Betaflight flies acro (rate mode).
//! - No magnetometer (`mag_hardware = NONE`): none is simulated.

use std::time::{Duration, Instant};

use thiserror::Error;

use crate::arming::BoxId;
use crate::configurator::{Configurator, FirmwareCliError};
use crate::messages::ModeRange;
use crate::msp_client::{MspClient, MspError};
use crate::sitl::{Sitl, SitlError};

/// The first and last µs of a switch range ("on": 1700–2100).
const ON_RANGE_US: (u16, u16) = (1700, 2100);

/// What to configure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Setup {
    /// The AUX channel of the arm switch, from 0 (AUX1).
    pub arm_aux: u8,
    /// The AUX channel of the ANGLE switch, from 0; `None`: acro only.
    pub angle_aux: Option<u8>,
    /// `gyro_calib_duration`, in 10 ms of the firmware's clock (50–3000).
    pub gyro_calib_duration: u16,
    /// `pwr_on_arm_grace`, s (0–30).
    pub arm_grace_s: u8,
    /// Write a blackbox log (`blackbox_device = VIRTUAL`: `LOG*.BFL` in
    /// the firmware's folder, while armed).
    pub blackbox: bool,
    /// More CLI lines, sent after the bridge's own (tuning: `set p_roll =
    /// 50`, rates, failsafe…).
    pub cli: Vec<String>,
}

impl Default for Setup {
    /// ARM on AUX1, ANGLE on AUX2, the shortest gyro calibration (0.5 s),
    /// no arming grace, no blackbox.
    fn default() -> Self {
        Self {
            arm_aux: 0,
            angle_aux: Some(1),
            gyro_calib_duration: 50,
            arm_grace_s: 0,
            blackbox: false,
            cli: Vec::new(),
        }
    }
}

impl Setup {
    /// The CLI lines, in order.
    #[must_use]
    pub fn commands(&self) -> Vec<String> {
        let (lo, hi) = ON_RANGE_US;
        let mut c = vec![format!("aux 0 0 {} {lo} {hi} 0 0", self.arm_aux)];
        if let Some(a) = self.angle_aux {
            c.push(format!("aux 1 1 {a} {lo} {hi} 0 0"));
        }
        c.push("set yaw_motors_reversed = ON".into());
        c.push("set mag_hardware = NONE".into());
        c.push(format!(
            "set gyro_calib_duration = {}",
            self.gyro_calib_duration
        ));
        c.push(format!("set pwr_on_arm_grace = {}", self.arm_grace_s));
        if self.blackbox {
            c.push("set blackbox_device = VIRTUAL".into());
        }
        c.extend(self.cli.iter().cloned());
        c
    }
}

/// What can go wrong configuring.
#[derive(Debug, Error)]
pub enum SetupError {
    /// The CLI failed or rejected a line.
    #[error(transparent)]
    Cli(#[from] FirmwareCliError),
    /// The process failed.
    #[error(transparent)]
    Sitl(#[from] SitlError),
    /// MSP failed.
    #[error(transparent)]
    Msp(#[from] MspError),
    /// A switch range did not read back as sent.
    #[error(
        "after saving, MSP_MODE_RANGES has no {mode} range on AUX{aux} at {lo}-{hi} µs (read back: {found})"
    )]
    NotStored {
        /// The mode.
        mode: &'static str,
        /// AUX number from 1.
        aux: u8,
        /// Range sent.
        lo: u16,
        /// Range sent.
        hi: u16,
        /// What is there.
        found: String,
    },
}

/// Sends `setup` over the CLI, saves, restarts the firmware and checks the
/// switch ranges over MSP; returns the CLI's answers, one per line.
///
/// # Errors
/// [`SetupError`]: the CLI's, the restart's, MSP's, or a range missing.
pub fn configure(
    sitl: &mut Sitl,
    setup: &Setup,
    timeout: Duration,
) -> Result<Vec<String>, SetupError> {
    let mut cli = Configurator::enter(sitl.uart1(), timeout)?;
    let answers = setup
        .commands()
        .iter()
        .map(|c| cli.command(c))
        .collect::<Result<Vec<_>, _>>()?;
    cli.save()?;
    sitl.restart()?;
    let ranges = read_ranges(sitl, timeout)?;
    let mut want = vec![(BoxId::Arm, "ARM", setup.arm_aux)];
    if let Some(a) = setup.angle_aux {
        want.push((BoxId::Angle, "ANGLE", a));
    }
    for (b, mode, aux) in want {
        let ok = ranges
            .iter()
            .any(|r| r.mode == b.permanent_id() && r.aux == aux && r.range_us() == ON_RANGE_US);
        if !ok {
            let found = ranges
                .iter()
                .filter(|r| r.is_usable())
                .map(|r| {
                    format!(
                        "mode {} AUX{} {}-{}",
                        r.mode,
                        r.aux + 1,
                        r.range_us().0,
                        r.range_us().1
                    )
                })
                .collect::<Vec<_>>();
            return Err(SetupError::NotStored {
                mode,
                aux: aux + 1,
                lo: ON_RANGE_US.0,
                hi: ON_RANGE_US.1,
                found: if found.is_empty() {
                    "none".into()
                } else {
                    found.join(", ")
                },
            });
        }
    }
    Ok(answers)
}

/// MSP_MODE_RANGES from a freshly booted firmware (its TCP listener may
/// take a moment to accept).
fn read_ranges(sitl: &Sitl, timeout: Duration) -> Result<Vec<ModeRange>, SetupError> {
    let deadline = Instant::now() + timeout;
    loop {
        let got = MspClient::connect(sitl.uart1(), timeout).and_then(|mut m| m.mode_ranges());
        match got {
            Ok(r) => return Ok(r),
            Err(e) if Instant::now() >= deadline => return Err(e.into()),
            Err(_) => std::thread::sleep(Duration::from_millis(50)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_setup_arms_on_aux1_and_levels_on_aux2() {
        let c = Setup::default().commands();
        assert_eq!(c[0], "aux 0 0 0 1700 2100 0 0");
        assert_eq!(c[1], "aux 1 1 1 1700 2100 0 0");
        assert!(c.contains(&"set yaw_motors_reversed = ON".to_string()));
        assert!(c.contains(&"set gyro_calib_duration = 50".to_string()));
        assert!(!c.iter().any(|l| l.contains("blackbox")));
        let s = Setup {
            angle_aux: None,
            blackbox: true,
            cli: vec!["set p_roll = 60".into()],
            ..Setup::default()
        };
        let c = s.commands();
        assert!(!c.iter().any(|l| l.starts_with("aux 1 ")));
        assert_eq!(c.last().unwrap(), "set p_roll = 60");
        assert!(c.contains(&"set blackbox_device = VIRTUAL".to_string()));
    }
}
