//! A Betaflight session for a front end: the firmware found, started,
//! configured from the scenario's `[betaflight]`, and the bridge flying the
//! world's vehicle with the scenario's stick script ([`Scripted`]), the
//! firmware's own state read beside it over MSP ([`MspWatch`]). The CLI
//! (`quatcopter betaflight`), the live page (`serve --betaflight`) and
//! Python use this; none repeats it.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use quatcopter_core::environment::geodetic::Origin;
use quatcopter_scenario::betaflight::{Betaflight, StickStep};
use quatcopter_world::{
    Command, CommandError, OutsidePilot, OutsideView, PilotError, Reply, World,
};
use thiserror::Error;

use crate::arming::BoxId;
use crate::betaflight::{BetaflightSitl, SitlLinkError};
use crate::bridge::{Bridge, BridgeOptions};
use crate::esc::Esc;
use crate::messages::FcStatus;
use crate::msp_client::{MspClient, MspError};
use crate::rc::{RcChannels, Sticks};
use crate::setup::{Setup, SetupError, configure};
use crate::sitl::{INSTALL, Sitl, SitlError, SitlOptions, find_in_environment};

/// The scenario `quatcopter betaflight` flies when none is named
/// (`default-scenario.toml`).
pub const DEFAULT_SCENARIO: &str = include_str!("../default-scenario.toml");

/// How long a session waits for the firmware to configure, and for an
/// answer in flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waits {
    /// To boot, take the configuration, save and boot again.
    pub configure: Duration,
    /// Without any motor packet, in flight.
    pub answer: Duration,
}

impl Default for Waits {
    /// 30 s to configure (a loaded machine has been seen to take over
    /// 10 s to open the CLI after a first boot), 5 s without an answer.
    fn default() -> Self {
        Self {
            configure: Duration::from_secs(30),
            answer: Duration::from_secs(5),
        }
    }
}

/// What can stop a session from starting.
#[derive(Debug, Error)]
pub enum SessionError {
    /// No firmware found.
    #[error(
        "no Betaflight SITL firmware found (looked in {looked}); install it with `{INSTALL}` in the active Python environment, or `bash crates/betaflight/firmware.sh` (a venv under target/, builds the SITL in about 30 s)"
    )]
    NotFound {
        /// Where it looked.
        looked: String,
    },
    /// The process.
    #[error(transparent)]
    Sitl(#[from] SitlError),
    /// The configuration.
    #[error("configuring the firmware: {0}")]
    Setup(#[from] SetupError),
    /// The UDP link.
    #[error(transparent)]
    Link(#[from] SitlLinkError),
    /// MSP.
    #[error("reading the firmware's state over MSP: {0}")]
    Msp(#[from] MspError),
}

/// The firmware: in the active Python environment (`$VIRTUAL_ENV`, else
/// the prefix of `python3` on the `PATH`), else in `target/betaflight-venv`
/// of the working directory (where `crates/betaflight/firmware.sh` installs
/// it, run from the repository).
///
/// # Errors
/// [`SessionError::NotFound`], naming where it looked and how to install.
pub fn find_firmware() -> Result<PathBuf, SessionError> {
    let mut prefixes: Vec<PathBuf> = Vec::new();
    if let Some(v) = std::env::var_os("VIRTUAL_ENV") {
        prefixes.push(PathBuf::from(v));
    }
    if let Ok(out) = std::process::Command::new("python3")
        .args(["-c", "import sys; print(sys.prefix)"])
        .stderr(std::process::Stdio::null())
        .output()
        && out.status.success()
    {
        let p = String::from_utf8_lossy(&out.stdout).trim().to_owned();
        if !p.is_empty() {
            prefixes.push(PathBuf::from(p));
        }
    }
    prefixes.push(PathBuf::from("target/betaflight-venv"));
    for p in &prefixes {
        if let Some(exe) = find_in_environment(p) {
            return Ok(exe);
        }
    }
    Err(SessionError::NotFound {
        looked: prefixes
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// The firmware configuration `[betaflight]` asks for (AUX numbers from 1
/// there, from 0 here).
#[must_use]
pub fn setup_of(b: &Betaflight) -> Setup {
    Setup {
        arm_aux: b.arm_aux - 1,
        angle_aux: b.angle_aux.checked_sub(1),
        blackbox: b.blackbox,
        cli: b.cli.clone(),
        ..Setup::default()
    }
}

/// The RC channels of a stick-script entry under `setup`'s switches.
#[must_use]
pub fn channels_of(step: &StickStep, setup: &Setup) -> RcChannels {
    if step.lost {
        return RcChannels::LOST;
    }
    let mut rc = RcChannels::from_sticks(&Sticks {
        roll: step.roll,
        pitch: step.pitch,
        yaw: step.yaw,
        throttle: step.throttle,
    })
    .with_aux(usize::from(setup.arm_aux), step.arm);
    if let Some(a) = setup.angle_aux {
        rc = rc.with_aux(usize::from(a), step.angle);
    }
    rc
}

/// What [`MspWatch`] last read: MSP_STATUS_EX and MSP_MOTOR (µs).
pub type FirmwareState = (FcStatus, [u16; 8]);

/// The firmware's own state, read over MSP on a thread of its own every
/// [`MspWatch::PERIOD`] (so the flight loop never waits for it).
#[derive(Debug)]
pub struct MspWatch {
    latest: Arc<Mutex<Option<FirmwareState>>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl MspWatch {
    /// How often the state is read.
    pub const PERIOD: Duration = Duration::from_millis(200);

    /// Connects to the firmware's UART1 and starts reading.
    ///
    /// # Errors
    /// [`MspError`] connecting.
    pub fn start(sitl: &Sitl) -> Result<Self, MspError> {
        let addr = sitl.uart1();
        let mut msp = MspClient::connect(addr, Duration::from_secs(5))?;
        let latest = Arc::new(Mutex::new(None));
        let stop = Arc::new(AtomicBool::new(false));
        let (l, s) = (Arc::clone(&latest), Arc::clone(&stop));
        let thread = std::thread::Builder::new()
            .name("betaflight-msp".into())
            .spawn(move || {
                while !s.load(Ordering::Relaxed) {
                    let t = Instant::now();
                    if let (Ok(st), Ok(m)) = (msp.status(), msp.motors()) {
                        *l.lock().unwrap_or_else(PoisonError::into_inner) = Some((st, m));
                    }
                    std::thread::sleep(Self::PERIOD.saturating_sub(t.elapsed()));
                }
            })
            .map_err(|source| MspError::Io {
                addr,
                what: "start the MSP thread",
                source,
            })?;
        Ok(Self {
            latest,
            stop,
            thread: Some(thread),
        })
    }

    /// The latest status and MSP_MOTOR (µs), once read.
    #[must_use]
    pub fn latest(&self) -> Option<FirmwareState> {
        self.latest
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }
}

impl Drop for MspWatch {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The name of the mode of permanent id `id`, as Betaflight names it.
fn mode_name(id: u8) -> String {
    [
        BoxId::Arm,
        BoxId::Angle,
        BoxId::Horizon,
        BoxId::Failsafe,
        BoxId::AirMode,
    ]
    .into_iter()
    .find(|b| b.permanent_id() == id)
    .map_or_else(
        || format!("BOX{id}"),
        |b| {
            match b {
                BoxId::Arm => "ARM",
                BoxId::Angle => "ANGLE",
                BoxId::Horizon => "HORIZON",
                BoxId::Failsafe => "FAILSAFE",
                BoxId::AirMode => "AIR MODE",
            }
            .to_owned()
        },
    )
}

/// The bridge flying the scenario's stick script until a front end sends
/// RC channels of its own (the page's sticks, Python): from then on those.
#[derive(Debug)]
pub struct Scripted {
    bridge: Bridge<BetaflightSitl>,
    setup: Setup,
    script: Option<Betaflight>,
    manual: bool,
    watch: Option<MspWatch>,
}

impl Scripted {
    /// `bridge` under `setup`, flying `script`'s sticks (none: at rest),
    /// the firmware's state from `watch`.
    #[must_use]
    pub fn new(
        bridge: Bridge<BetaflightSitl>,
        setup: Setup,
        script: Option<Betaflight>,
        watch: Option<MspWatch>,
    ) -> Self {
        Self {
            bridge,
            setup,
            script,
            manual: false,
            watch,
        }
    }

    /// The bridge.
    pub fn bridge(&mut self) -> &mut Bridge<BetaflightSitl> {
        &mut self.bridge
    }

    /// The firmware's latest state read over MSP.
    #[must_use]
    pub fn firmware_status(&self) -> Option<FirmwareState> {
        self.watch.as_ref().and_then(MspWatch::latest)
    }
}

impl OutsidePilot for Scripted {
    fn before_tick(&mut self, world: &mut World, until: Option<Instant>) -> Result<(), PilotError> {
        if !self.manual {
            let step = self
                .script
                .as_ref()
                .map_or(StickStep::REST, |s| s.sticks_at(world.time()));
            self.bridge.set_rc(channels_of(&step, &self.setup));
        }
        self.bridge.before_tick(world, until)
    }

    fn command(
        &mut self,
        vehicle: usize,
        command: &Command,
    ) -> Option<Result<Reply, CommandError>> {
        let r = self.bridge.command(vehicle, command);
        match command {
            Command::RcChannels { .. } if r.as_ref().is_some_and(Result::is_ok) => {
                self.manual = true
            }
            Command::Reset => self.manual = false,
            _ => {}
        }
        r
    }

    fn view(&self) -> Option<OutsideView> {
        let mut v = self.bridge.view();
        if let Some((st, _)) = self.firmware_status() {
            v.armed = Some(st.armed());
            v.modes = st.active_modes.iter().map(|m| mode_name(*m)).collect();
            v.arming_disabled = if st.arming_disabled.is_empty() {
                Vec::new()
            } else {
                st.arming_disabled
                    .to_string()
                    .split_whitespace()
                    .map(str::to_owned)
                    .collect()
            };
        }
        Some(v)
    }
}

/// A running session: the firmware process (reaped on drop) and the pilot
/// that flies it.
#[derive(Debug)]
pub struct Session {
    /// The firmware process; keep it on the thread that started it
    /// ([`crate::sitl`]: the kernel kills the firmware with that thread).
    pub sitl: Sitl,
    /// The pilot, for the world.
    pub pilot: Scripted,
}

/// Starts `exe`, configures it from `betaflight` (none: the defaults),
/// opens the link (positions sent around `origin`) and MSP.
///
/// # Errors
/// [`SessionError`]: nothing is left running then.
pub fn start(
    exe: &Path,
    betaflight: Option<&Betaflight>,
    origin: Origin,
    waits: Waits,
) -> Result<Session, SessionError> {
    let setup = betaflight.map(setup_of).unwrap_or_default();
    // It runs in its scratch folder: a relative path would miss.
    let exe = exe.canonicalize().unwrap_or_else(|_| exe.to_path_buf());
    let mut sitl = Sitl::start(&exe, SitlOptions::default())?;
    configure(&mut sitl, &setup, waits.configure)?;
    let link = BetaflightSitl::open(origin)?;
    let bridge = Bridge::new(
        link,
        Esc::DUTY_CYCLE,
        BridgeOptions {
            answer_timeout: waits.answer,
            ..BridgeOptions::default()
        },
    );
    let watch = MspWatch::start(&sitl)?;
    Ok(Session {
        sitl,
        pilot: Scripted::new(bridge, setup, betaflight.cloned(), Some(watch)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scenario_arms_after_calibrating_and_disarms_before_its_end() {
        let s = quatcopter_scenario::parse(DEFAULT_SCENARIO, "default-scenario.toml").unwrap();
        let b = s.betaflight().unwrap();
        let setup = setup_of(b);
        assert_eq!((setup.arm_aux, setup.angle_aux), (0, Some(1)));
        // At rest at first: switches off, throttle low (Betaflight arms
        // only from there).
        let rest = channels_of(&b.sticks_at(0.0), &setup).channels();
        assert_eq!(&rest[..6], &[1500, 1500, 1000, 1500, 1000, 1000]);
        let armed = channels_of(&b.sticks_at(4.0), &setup).channels();
        assert_eq!((armed[2], armed[4], armed[5]), (1000, 2000, 2000));
        assert_eq!(channels_of(&b.sticks_at(7.5), &setup).channels()[0], 1650);
        let end = s.simulation().clock().duration();
        assert!(!b.sticks_at(end).arm && b.sticks_at(end).throttle == 0.0);
        let lost = StickStep {
            lost: true,
            ..StickStep::REST
        };
        assert_eq!(channels_of(&lost, &setup), RcChannels::LOST);
    }
}
