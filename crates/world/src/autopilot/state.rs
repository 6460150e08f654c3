//! What every mode of the autopilot reads and keeps across modes (as PX4's
//! navigator modes share their mission block): arming, home, the settings,
//! the mission's progress and cruise speed, the land detector's timers, the
//! failsafe count.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;

use crate::autopilot::plan::MissionProgress;
use crate::autopilot::settings::AutopilotSettings;
use crate::error::CommandError;

/// On the ground: at most this high above it, m.
pub const GROUND_HEIGHT: f64 = 0.01;
/// On the ground: slower than this, m/s.
pub const GROUND_SPEED: f64 = 0.25;
/// A landing is over once the vehicle has been on the ground this long, s.
pub const LAND_DETECT_TIME: f64 = 0.5;

/// The autopilot's state across modes.
#[derive(Debug, Clone)]
pub(crate) struct AutopilotState {
    pub armed: bool,
    /// Set at arming on the ground (and at the first update); until then
    /// the run's start.
    pub home: Option<Vector3<f64>>,
    pub settings: AutopilotSettings,
    pub mission: MissionProgress,
    /// The mission's cruise speed (its change-speed items set it).
    pub cruise: f64,
    /// Since when the vehicle has been on the ground, s.
    pub ground_since: Option<f64>,
    /// When the last landing ended, s (for the disarm after landing).
    pub landed_at: Option<f64>,
    /// Offboard setpoints that lapsed, counted.
    pub failsafes: u64,
}

/// Whether the vehicle is on a ground now (not yet for how long).
pub(crate) fn touching(run: &Run) -> bool {
    let s = run.state();
    has_ground(run) && s.position_i.z <= GROUND_HEIGHT && s.velocity_i.norm() < GROUND_SPEED
}

/// Whether the world has a ground (the plane z = 0).
pub(crate) fn has_ground(run: &Run) -> bool {
    run.simulation().environment().ground().is_some()
}

impl AutopilotState {
    /// Armed, home at the run's start, the default settings, no mission.
    pub(crate) fn new() -> Self {
        let settings = AutopilotSettings::default();
        Self {
            armed: true,
            home: None,
            settings,
            mission: MissionProgress::default(),
            cruise: settings.cruise_speed,
            ground_since: None,
            landed_at: None,
            failsafes: 0,
        }
    }

    /// Home: where the vehicle was armed on the ground, else where the run
    /// started (on the ground below it when there is one; the first update
    /// keeps it).
    pub(crate) fn home(&self, run: &Run) -> Vector3<f64> {
        self.home.unwrap_or_else(|| {
            let mut home = run.state().position_i;
            if has_ground(run) {
                home.z = 0.0;
            }
            home
        })
    }

    /// Whether the vehicle has been on the ground for [`LAND_DETECT_TIME`].
    pub(crate) fn landed(&self, run: &Run) -> bool {
        self.ground_since
            .is_some_and(|t| run.time() - t >= LAND_DETECT_TIME - 1e-9)
    }

    /// Refuses `command` while disarmed.
    pub(crate) fn check_armed(&self, command: &str) -> Result<(), CommandError> {
        if self.armed {
            Ok(())
        } else {
            Err(CommandError::refused(
                command,
                "the vehicle is disarmed: arm it first",
            ))
        }
    }

    /// Before each tick: home kept, the land detector's timer.
    pub(crate) fn observe(&mut self, run: &Run) {
        if self.home.is_none() {
            self.home = Some(self.home(run));
        }
        if touching(run) {
            self.ground_since.get_or_insert(run.time());
        } else {
            self.ground_since = None;
        }
    }
}
