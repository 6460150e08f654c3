//! Quatcopter's autopilot: intents (hold here, go there, fly this velocity,
//! take off, land, return, fly a mission or an offboard setpoint) turned
//! into the [`Trajectory`] the cascade flies, with the core's own
//! trajectory types (minimum-jerk [`Waypoints`](quatcopter_core::trajectory::Waypoints)
//! segments, [`LoopManeuver`](quatcopter_core::trajectory::LoopManeuver),
//! held [`Trajectory::Setpoint`]s of every
//! [`Reference`](quatcopter_core::trajectory::Reference) stage).
//!
//! As PX4's navigator keeps a file per mode over a shared mission block,
//! each mode's entry and update live together in its own file, over the
//! state they share ([`state`](self) `AutopilotState`):
//!
//! | file | mode |
//! |---|---|
//! | `mode.rs` | the vocabulary: [`FlightMode`], the phases, [`LandedState`] |
//! | `path.rs` | heading, unwrap, the yaw flown now, the one segment builder |
//! | `state.rs` | arming, home, settings, mission progress, the land detector |
//! | `hold.rs` | hold here, or at a segment's end |
//! | `go_to.rs` | one segment to a target |
//! | `stick.rs` | a velocity and yaw rate, lapsing into hold |
//! | `paper_loop.rs` | the paper's loop from here |
//! | `ground.rs` | arming, disarming, idling on the ground |
//! | `takeoff.rs`, `land.rs`, `rtl.rs` | take-off, landing, return to launch |
//! | `mission.rs` (over `plan.rs`) | missions, item by item |
//! | `offboard.rs` | offboard setpoints, with their failsafe |
//! | `settings.rs`, `view.rs` | the settings; what watchers see |
//!
//! Every mode starts at the run's current time and state; [`Autopilot::update`]
//! moves a mode on when it is done (a segment arrived, the loop's turn
//! ended, a stick or setpoint lapsed: each then holds) and refreshes a
//! setpoint that changes with time. Every timeout counts simulated time, so
//! a flight does not depend on how fast it is paced.

mod go_to;
mod ground;
mod hold;
mod land;
mod mission;
mod mode;
mod offboard;
mod paper_loop;
mod path;
mod plan;
mod rtl;
mod settings;
mod state;
mod stick;
mod takeoff;
mod view;

use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::Trajectory;

pub use go_to::DEFAULT_GO_TO_SPEED;
pub use ground::IDLE_THRUST;
pub use land::LANDING_DEPTH;
pub use mission::TAKEOFF_ACCEPTANCE;
pub use mode::{
    FlightMode, HeldSetpoint, LandPhase, LandedState, MissionPhase, ReturnPhase, Stick,
};
pub use paper_loop::{LOOP_APPROACH_ROLL, LOOP_MIN_HEIGHT, LOOP_RECOVERY, LOOP_THRUST, LOOP_TIMES};
pub use path::{
    MIN_SEGMENT_TIME, NEAR_REFERENCE, SEGMENT_YAW_RATE, heading, here, unwrap_near, yaw_now,
};
pub use plan::{MissionView, REACHED_LOG};
pub use rtl::RETURN_TOLERANCE;
pub use settings::AutopilotSettings;
pub use state::{GROUND_HEIGHT, GROUND_SPEED, LAND_DETECT_TIME};
pub use stick::DEFAULT_STICK_TIMEOUT;
pub use view::AutopilotView;

use crate::command::{MissionItem, Setpoint, StickFrame};
use crate::error::CommandError;
use mode::Transition;
use state::AutopilotState;

/// What watchers see of a vehicle flown from outside, in the autopilot's
/// terms: armed, never landed by the autopilot's doing, no mission.
#[must_use]
pub(crate) fn outside_view(run: &Run) -> AutopilotView {
    view::view(&AutopilotState::new(), run, &FlightMode::Outside)
}

/// Turns intents into trajectories, one vehicle's.
#[derive(Debug, Clone)]
pub struct Autopilot {
    mode: FlightMode,
    scenario: Trajectory,
    state: AutopilotState,
}

impl Autopilot {
    /// Flying `scenario`, the scenario's own trajectory, armed.
    #[must_use]
    pub fn new(scenario: Trajectory) -> Self {
        Self {
            mode: FlightMode::Scenario,
            scenario,
            state: AutopilotState::new(),
        }
    }

    /// The mode flown now.
    #[must_use]
    pub fn mode(&self) -> &FlightMode {
        &self.mode
    }

    /// Whether the rotors get voltage.
    #[must_use]
    pub fn armed(&self) -> bool {
        self.state.armed
    }

    /// The automatic flight as watchers see it.
    #[must_use]
    pub fn view(&self, run: &Run) -> AutopilotView {
        view::view(&self.state, run, &self.mode)
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &AutopilotSettings {
        &self.state.settings
    }

    /// The settings, to change.
    pub fn settings_mut(&mut self) -> &mut AutopilotSettings {
        &mut self.state.settings
    }

    fn set(&mut self, run: &mut Run, (mode, trajectory): (FlightMode, Trajectory)) {
        self.mode = mode;
        run.set_trajectory(trajectory);
    }

    /// Before the tick at `run.time()`: the land detector, then what the
    /// mode does next (moves on, lapses into hold, refreshes its setpoint).
    pub fn update(&mut self, run: &mut Run) {
        self.state.observe(run);
        let state = &mut self.state;
        // A path that cannot be built (never for finite states) holds.
        let next = match self.mode {
            FlightMode::Scenario | FlightMode::Hold { .. } | FlightMode::Outside => {
                Transition::Stay
            }
            FlightMode::Ground { .. } => ground::update(state, run),
            FlightMode::GoTo {
                target,
                yaw,
                arrival,
            }
            | FlightMode::Takeoff {
                target,
                yaw,
                arrival,
            } => hold::on_arrival(run, target, yaw, arrival),
            FlightMode::Velocity {
                until, stick: s, ..
            } => stick::update(run, until, &s),
            FlightMode::Loop {
                turn_end, recovery, ..
            } => paper_loop::update(run, turn_end, recovery),
            FlightMode::Land {
                target,
                phase,
                until,
            } => land::update(state, run, phase, until, |phase, until| FlightMode::Land {
                target,
                phase,
                until,
            })
            .unwrap_or(Transition::Hold),
            FlightMode::Return { phase, until } => {
                rtl::update(state, run, phase, until, |phase, until| {
                    FlightMode::Return { phase, until }
                })
                .unwrap_or(Transition::Hold)
            }
            FlightMode::Mission {
                current,
                phase,
                until,
            } => mission::update(state, run, current, phase, until).unwrap_or(Transition::Hold),
            FlightMode::Offboard { until, held, .. } => {
                offboard::update(state, run, until, held.as_ref())
            }
        };
        match next {
            Transition::Stay => {}
            Transition::Go(mode, trajectory) => self.set(run, (mode, trajectory)),
            Transition::Hold => self.hold(run),
            Transition::Refresh(trajectory) => run.set_trajectory(trajectory),
        }
    }

    /// Hold the position and yaw the vehicle has now (on the ground: idle
    /// there).
    pub fn hold(&mut self, run: &mut Run) {
        let next = hold::hold(&self.state, run);
        self.set(run, next);
    }

    /// Fly the scenario's own trajectory.
    ///
    /// # Errors
    /// Disarmed.
    pub fn scenario(&mut self, run: &mut Run) -> Result<(), CommandError> {
        self.state.check_armed("scenario")?;
        let t = self.scenario.clone();
        self.set(run, (FlightMode::Scenario, t));
        Ok(())
    }

    /// One segment from here to `target` (inertial, m) and `yaw` (default:
    /// the yaw flown now), at up to about `speed` m/s (default
    /// [`DEFAULT_GO_TO_SPEED`]), then hold there.
    ///
    /// # Errors
    /// Disarmed, a coordinate not finite or beyond
    /// [`MAX_DISTANCE`](crate::error::MAX_DISTANCE), a target below a
    /// ground, a yaw not finite, a speed out of range.
    pub fn go_to(
        &mut self,
        run: &mut Run,
        target: [f64; 3],
        yaw: Option<f64>,
        speed: Option<f64>,
    ) -> Result<(), CommandError> {
        let next = go_to::go_to(&self.state, run, target, yaw, speed)?;
        self.set(run, next);
        Ok(())
    }

    /// Fly `velocity` (in `frame`) and `yaw_rate` until `timeout` s pass
    /// without another (default [`DEFAULT_STICK_TIMEOUT`]).
    ///
    /// # Errors
    /// Disarmed, a value out of range.
    pub fn velocity(
        &mut self,
        run: &mut Run,
        velocity: [f64; 3],
        frame: StickFrame,
        yaw_rate: f64,
        timeout: Option<f64>,
    ) -> Result<(), CommandError> {
        let next = stick::velocity(
            &self.state,
            run,
            &self.mode,
            velocity,
            frame,
            yaw_rate,
            timeout,
        )?;
        self.set(run, next);
        Ok(())
    }

    /// The paper's loop from here, then hold at its recovery point.
    ///
    /// # Errors
    /// Disarmed, a scheme, or a ground less than [`LOOP_MIN_HEIGHT`] below.
    pub fn start_loop(&mut self, run: &mut Run) -> Result<(), CommandError> {
        let next = paper_loop::start(&self.state, run)?;
        self.set(run, next);
        Ok(())
    }

    /// Arm (on the ground: idle there, home moves here).
    ///
    /// # Errors
    /// The run has ended.
    pub fn arm(&mut self, run: &mut Run) -> Result<(), CommandError> {
        if let Some(next) = ground::arm(&mut self.state, run)? {
            self.set(run, next);
        }
        Ok(())
    }

    /// Disarm.
    ///
    /// # Errors
    /// Not landed, unless `force`.
    pub fn disarm(&mut self, run: &mut Run, force: bool) -> Result<(), CommandError> {
        let next = ground::disarm(&mut self.state, run, force)?;
        if let FlightMode::Offboard { held, .. } = &mut self.mode {
            *held = None;
        }
        if let Some(next) = next {
            self.set(run, next);
        }
        Ok(())
    }

    /// Take off to `altitude` m above home (default: the setting).
    ///
    /// # Errors
    /// Disarmed, an altitude not above home.
    pub fn takeoff(&mut self, run: &mut Run, altitude: Option<f64>) -> Result<(), CommandError> {
        let next = takeoff::takeoff(&self.state, run, altitude)?;
        self.set(run, next);
        Ok(())
    }

    /// Land at `at` (x, y; default: here).
    ///
    /// # Errors
    /// Disarmed, a position not finite or too far.
    pub fn land(&mut self, run: &mut Run, at: Option<[f64; 2]>) -> Result<(), CommandError> {
        let next = land::land(&self.state, run, at)?;
        self.set(run, next);
        Ok(())
    }

    /// Return home and land.
    ///
    /// # Errors
    /// Disarmed, or landed.
    pub fn return_to_launch(&mut self, run: &mut Run) -> Result<(), CommandError> {
        let next = rtl::return_to_launch(&self.state, run)?;
        self.set(run, next);
        Ok(())
    }

    /// Replace the mission; one being flown stops (the vehicle holds).
    ///
    /// # Errors
    /// An item that is wrong ([`crate::command::mission::check`]).
    pub fn set_mission(
        &mut self,
        run: &mut Run,
        items: Vec<MissionItem>,
    ) -> Result<(), CommandError> {
        mission::set(&mut self.state, run, items)?;
        if let FlightMode::Mission { .. } = self.mode {
            self.hold(run);
        }
        Ok(())
    }

    /// Make item `index` the current one (flown now when the mission is).
    ///
    /// # Errors
    /// An index past the mission's end.
    pub fn set_mission_current(&mut self, run: &mut Run, index: usize) -> Result<(), CommandError> {
        mission::set_current(&mut self.state, index)?;
        if let FlightMode::Mission { .. } = self.mode {
            self.start_mission(run)?;
        }
        Ok(())
    }

    /// Fly the mission from its current item.
    ///
    /// # Errors
    /// Disarmed, or no mission.
    pub fn start_mission(&mut self, run: &mut Run) -> Result<(), CommandError> {
        let next = mission::start(&mut self.state, run)?;
        self.set(run, next);
        Ok(())
    }

    /// Fly an offboard setpoint until `timeout` s pass without another.
    ///
    /// # Errors
    /// Disarmed, a value not finite or out of range.
    pub fn setpoint(
        &mut self,
        run: &mut Run,
        setpoint: Setpoint,
        timeout: Option<f64>,
    ) -> Result<(), CommandError> {
        let next = offboard::fly(&self.state, run, &self.mode, setpoint, timeout)?;
        self.set(run, next);
        Ok(())
    }
}
