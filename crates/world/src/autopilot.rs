//! Flight modes: intents (hold here, go there, fly this velocity, loop)
//! turned into the [`Trajectory`] the cascade flies, with the core's own
//! trajectory types (minimum-jerk [`Waypoints`], [`LoopManeuver`],
//! [`Trajectory::Setpoint`]).
//!
//! Every mode starts at the run's current time and state; [`Autopilot::update`]
//! moves a mode on when it is done (a go-to arrived, the loop's turn ended,
//! a stick lapsed: each then holds) and refreshes a setpoint that changes
//! with time (the stick's yaw).
//!
//! The MAVLink front end (issue 14) adds its modes here: arming (disarmed:
//! rotors cut by `Run::set_rotor_health`), take-off, land, return to launch,
//! missions, offboard setpoints of every [`Reference`] stage with their
//! timeout — each a [`Mode`] variant entered by a command and moved on by
//! `update`, as those below.

use core::f64::consts::{PI, TAU};

use nalgebra::{Rotation3, Vector3};
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::Controller;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{
    LoopManeuver, PathPoint, Reference, Trajectory, VelocityPoint, Waypoint, Waypoints,
};
use serde::Serialize;

use crate::command::{
    CommandError, MAX_DISTANCE, MAX_GO_TO_SPEED, MAX_STICK_SPEED, MAX_TIMEOUT, MAX_YAW_RATE,
    StickFrame, check_range, check_vector,
};
use crate::flight::{Flight, FlightView, LandPhase, MissionPhase, Next, ReturnPhase, Setpoint};
use crate::mission::MissionItem;
use crate::settings::FlightSettings;

/// A go-to's cruise speed unless the command gives one, m/s.
pub const DEFAULT_GO_TO_SPEED: f64 = 2.0;
/// A go-to turns at most about this fast, rad/s.
pub const GO_TO_YAW_RATE: f64 = 1.0;
/// A go-to takes at least this long, s.
pub const MIN_GO_TO_TIME: f64 = 1.0;
/// A stick lapses after this long without a new one unless it says, s.
pub const DEFAULT_STICK_TIMEOUT: f64 = 1.0;
/// The paper's loop (`scenarios/paper-loop.toml`): approach roll, rad.
pub const LOOP_APPROACH_ROLL: f64 = -PI / 9.0;
/// Approach time `T1` and turn end `T2` after the start, s.
pub const LOOP_TIMES: (f64, f64) = (1.0, 2.0);
/// Thrust during the approach and the turn, × m g.
pub const LOOP_THRUST: (f64, f64) = (1.6, 1.0);
/// Where the loop recovers, from its start, in the heading frame (x
/// ahead, y left, z up), m.
pub const LOOP_RECOVERY: [f64; 3] = [0.0, 14.0, 2.0];
/// The loop needs this much height above a ground, m.
pub const LOOP_MIN_HEIGHT: f64 = 3.0;

/// What the autopilot flies.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum Mode {
    /// The scenario's own trajectory.
    Scenario,
    /// Holding a point and a yaw.
    Hold {
        /// m, inertial.
        position: [f64; 3],
        /// rad.
        yaw: f64,
    },
    /// A minimum-jerk path to `target`, arriving at `arrival` s.
    GoTo {
        /// m, inertial.
        target: [f64; 3],
        /// rad.
        yaw: f64,
        /// s (simulated).
        arrival: f64,
    },
    /// A velocity and yaw rate (eq. 9's velocity term), until `until` s.
    Velocity {
        /// m/s, in `frame`.
        velocity: [f64; 3],
        /// The velocity's frame.
        frame: StickFrame,
        /// rad/s.
        yaw_rate: f64,
        /// When it lapses and the vehicle holds, s (simulated).
        until: f64,
    },
    /// The paper's loop, started at `start` s; its turn ends at `turn_end`
    /// s, then it holds at `recovery`.
    Loop {
        /// s.
        start: f64,
        /// s.
        turn_end: f64,
        /// m, inertial.
        recovery: [f64; 3],
    },
    /// On the ground: rotors idling (armed) or stopped (disarmed)
    /// ([`crate::flight`]).
    Ground {
        /// m, inertial.
        position: [f64; 3],
        /// rad.
        yaw: f64,
    },
    /// Climbing straight up to `target`, arriving at `arrival` s.
    Takeoff {
        /// m, inertial.
        target: [f64; 3],
        /// rad.
        yaw: f64,
        /// s (simulated).
        arrival: f64,
    },
    /// Landing at `target` (x, y).
    Land {
        /// m, inertial.
        target: [f64; 2],
        /// Approach or descent.
        phase: LandPhase,
        /// When the phase's path arrives, s.
        until: f64,
    },
    /// Returning home to land.
    Return {
        /// Climb, cruise or descent.
        phase: ReturnPhase,
        /// When the phase's path arrives, s.
        until: f64,
    },
    /// Flying mission item `current`.
    Mission {
        /// The item.
        current: usize,
        /// How far into it.
        phase: MissionPhase,
        /// When the phase's path arrives or its wait ends, s.
        until: f64,
    },
    /// An offboard setpoint entering the cascade at `stage`, until `until`
    /// s without a new one.
    Offboard {
        /// `position`, `velocity`, `attitude` or `rates`.
        stage: &'static str,
        /// When it lapses (and the vehicle holds), s.
        until: f64,
    },
}

impl Mode {
    /// The mode's name, as snapshots spell it.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Scenario => "scenario",
            Self::Hold { .. } => "hold",
            Self::GoTo { .. } => "go_to",
            Self::Velocity { .. } => "velocity",
            Self::Loop { .. } => "loop",
            Self::Ground { .. } => "ground",
            Self::Takeoff { .. } => "takeoff",
            Self::Land { .. } => "land",
            Self::Return { .. } => "return",
            Self::Mission { .. } => "mission",
            Self::Offboard { .. } => "offboard",
        }
    }
}

/// The stick's setpoint, kept to refresh its yaw each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stick {
    velocity: Vector3<f64>,
    frame: StickFrame,
    yaw_rate: f64,
    start: f64,
    yaw0: f64,
}

impl Stick {
    fn reference(&self, t: f64) -> Reference {
        let yaw = self.yaw0 + self.yaw_rate * (t - self.start);
        let velocity = match self.frame {
            StickFrame::Heading => {
                Rotation3::from_axis_angle(&Vector3::z_axis(), yaw) * self.velocity
            }
            StickFrame::Inertial => self.velocity,
        };
        Reference::Velocity(VelocityPoint {
            velocity,
            acceleration: Vector3::zeros(),
            yaw,
        })
    }
}

/// The heading of `state`: the yaw of its body x axis seen from above
/// (of body y, turned back a quarter, when x points straight up or down),
/// rad in (−π, π].
#[must_use]
pub fn heading(state: &State) -> f64 {
    let r = state.attitude_ib.to_rotation_matrix();
    let m = r.matrix();
    if m[(0, 0)].hypot(m[(1, 0)]) > 1e-6 {
        m[(1, 0)].atan2(m[(0, 0)])
    } else {
        m[(1, 1)].atan2(m[(0, 1)]) - 0.5 * PI
    }
}

/// `angle` moved by whole turns to within π of `near`.
#[must_use]
pub fn unwrap_near(angle: f64, near: f64) -> f64 {
    near + (angle - near + PI).rem_euclid(TAU) - PI
}

/// Turns intents into trajectories.
#[derive(Debug, Clone)]
pub struct Autopilot {
    mode: Mode,
    scenario: Trajectory,
    stick: Option<Stick>,
    flight: Flight,
}

impl Autopilot {
    /// Flying `scenario`, the scenario's own trajectory.
    #[must_use]
    pub fn new(scenario: Trajectory) -> Self {
        Self {
            mode: Mode::Scenario,
            scenario,
            stick: None,
            flight: Flight::new(),
        }
    }

    /// The mode flown now.
    #[must_use]
    pub fn mode(&self) -> &Mode {
        &self.mode
    }

    /// The yaw flown now: the reference's, else the vehicle's heading,
    /// unwrapped near the reference's.
    fn current_yaw(run: &Run) -> f64 {
        let h = heading(run.state());
        match run.reference().yaw() {
            Some(y) => unwrap_near(h, y),
            None => h,
        }
    }

    fn set(&mut self, run: &mut Run, mode: Mode, trajectory: Trajectory) {
        self.mode = mode;
        self.stick = None;
        run.set_trajectory(trajectory);
    }

    /// Hold the position and yaw the vehicle has now (on the ground:
    /// idle there).
    pub fn hold(&mut self, run: &mut Run) {
        if self.flight.landed(run) {
            let (mode, trajectory) = Flight::ground(run);
            self.set(run, mode, trajectory);
            return;
        }
        let p = run.state().position_i;
        let yaw = Self::current_yaw(run);
        self.hold_at(run, p, yaw);
    }

    fn hold_at(&mut self, run: &mut Run, p: Vector3<f64>, yaw: f64) {
        self.set(
            run,
            Mode::Hold {
                position: p.into(),
                yaw,
            },
            Trajectory::Setpoint(Reference::Path(PathPoint::hold(p, yaw))),
        );
    }

    /// Fly the scenario's own trajectory.
    pub fn scenario(&mut self, run: &mut Run) {
        let t = self.scenario.clone();
        self.set(run, Mode::Scenario, t);
    }

    /// A minimum-jerk segment from the vehicle's position and yaw now to
    /// `target` and `yaw` (default: the yaw flown now, the target's taken
    /// within π of it), lasting the longest of [`MIN_GO_TO_TIME`],
    /// `1.875 d / speed` (the segment's peak speed is `1.875 d / T`) and
    /// `1.875 |Δψ| / GO_TO_YAW_RATE`.
    ///
    /// # Errors
    /// A coordinate not finite or beyond [`MAX_DISTANCE`], a target below a
    /// ground, a yaw not finite, a speed outside (0, [`MAX_GO_TO_SPEED`]].
    pub fn go_to(
        &mut self,
        run: &mut Run,
        target: [f64; 3],
        yaw: Option<f64>,
        speed: Option<f64>,
    ) -> Result<(), CommandError> {
        const C: &str = "go_to";
        let target = check_vector(C, "position", target, MAX_DISTANCE)?;
        if run.simulation().environment().ground().is_some() && target.z < 0.0 {
            return Err(CommandError::new(
                C,
                "position[2]",
                format!("is below the ground (z = 0): got {}", target.z),
            ));
        }
        let speed = match speed {
            Some(s) if !(s.is_finite() && s > 0.0 && s <= MAX_GO_TO_SPEED) => {
                return Err(CommandError::new(
                    C,
                    "speed",
                    format!("must be a number in (0, {MAX_GO_TO_SPEED}] m/s, got {s}"),
                ));
            }
            Some(s) => s,
            None => DEFAULT_GO_TO_SPEED,
        };
        let yaw0 = Self::current_yaw(run);
        let yaw1 = match yaw {
            Some(y) => unwrap_near(check_range(C, "yaw", y, -1e3, 1e3)?, yaw0),
            None => yaw0,
        };
        let t0 = run.time();
        let p0 = run.state().position_i;
        let d = (target - p0).norm();
        let duration = MIN_GO_TO_TIME
            .max(1.875 * d / speed)
            .max(1.875 * (yaw1 - yaw0).abs() / GO_TO_YAW_RATE);
        let path = Waypoints::new(vec![
            Waypoint {
                time: t0,
                position: p0,
                yaw: yaw0,
            },
            Waypoint {
                time: t0 + duration,
                position: target,
                yaw: yaw1,
            },
        ])
        .map_err(|e| CommandError::new(C, "position", e.reason))?;
        self.set(
            run,
            Mode::GoTo {
                target: target.into(),
                yaw: yaw1,
                arrival: t0 + duration,
            },
            Trajectory::Waypoints(path),
        );
        Ok(())
    }

    /// Fly `velocity` (in `frame`) and `yaw_rate` from now, starting at the
    /// yaw flown now, until `timeout` s pass without another.
    ///
    /// # Errors
    /// A component beyond [`MAX_STICK_SPEED`], a yaw rate beyond
    /// [`MAX_YAW_RATE`], a timeout outside (0, [`MAX_TIMEOUT`]].
    pub fn velocity(
        &mut self,
        run: &mut Run,
        velocity: [f64; 3],
        frame: StickFrame,
        yaw_rate: f64,
        timeout: Option<f64>,
    ) -> Result<(), CommandError> {
        const C: &str = "velocity";
        let v = check_vector(C, "velocity", velocity, MAX_STICK_SPEED)?;
        let yaw_rate = check_range(C, "yaw_rate", yaw_rate, -MAX_YAW_RATE, MAX_YAW_RATE)?;
        let timeout = match timeout {
            Some(t) if !(t.is_finite() && t > 0.0 && t <= MAX_TIMEOUT) => {
                return Err(CommandError::new(
                    C,
                    "timeout",
                    format!("must be a number in (0, {MAX_TIMEOUT}] s, got {t}"),
                ));
            }
            Some(t) => t,
            None => DEFAULT_STICK_TIMEOUT,
        };
        let t = run.time();
        // A stick that keeps coming keeps its yaw going without a jump.
        let yaw0 = match (&self.stick, run.reference()) {
            (Some(_), Reference::Velocity(r)) => r.yaw,
            _ => Self::current_yaw(run),
        };
        let stick = Stick {
            velocity: v,
            frame,
            yaw_rate,
            start: t,
            yaw0,
        };
        run.set_trajectory(Trajectory::Setpoint(stick.reference(t)));
        self.mode = Mode::Velocity {
            velocity,
            frame,
            yaw_rate,
            until: t + timeout,
        };
        self.stick = Some(stick);
        Ok(())
    }

    /// The paper's loop from here ([`LOOP_TIMES`], [`LOOP_THRUST`],
    /// [`LOOP_RECOVERY`] turned to the heading).
    ///
    /// # Errors
    /// Refused when the controller is a scheme (its wiring decides which
    /// references it flies) or when a ground is less than
    /// [`LOOP_MIN_HEIGHT`] below.
    pub fn start_loop(&mut self, run: &mut Run) -> Result<(), CommandError> {
        const C: &str = "loop";
        if let Controller::Scheme(_) = run.simulation().controller() {
            return Err(CommandError::refused(
                C,
                "the scenario flies a scheme, whose wiring decides which references it flies; the loop needs the preset cascade's attitude stage",
            ));
        }
        let p = run.state().position_i;
        if run.simulation().environment().ground().is_some() && p.z < LOOP_MIN_HEIGHT {
            return Err(CommandError::refused(
                C,
                format!(
                    "the loop needs {LOOP_MIN_HEIGHT} m of height above the ground; the vehicle is at z = {:.2} m",
                    p.z
                ),
            ));
        }
        let yaw = heading(run.state());
        let t0 = run.time();
        let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
        let recovery = p + turn * Vector3::from(LOOP_RECOVERY);
        let maneuver = LoopManeuver::new(
            LOOP_APPROACH_ROLL,
            t0 + LOOP_TIMES.0,
            LOOP_THRUST.0,
            t0 + LOOP_TIMES.1,
            LOOP_THRUST.1,
            recovery,
            yaw,
        )
        .map_err(|e| CommandError::refused(C, e.reason))?;
        self.set(
            run,
            Mode::Loop {
                start: t0,
                turn_end: t0 + LOOP_TIMES.1,
                recovery: recovery.into(),
            },
            Trajectory::Loop(maneuver),
        );
        Ok(())
    }

    /// Before the tick at `run.time()`: moves a finished mode on to hold
    /// and refreshes the stick's setpoint.
    pub fn update(&mut self, run: &mut Run) {
        match self.flight.update(run, &self.mode) {
            Next::Stay => {}
            Next::Go(mode, trajectory) => self.set(run, mode, trajectory),
            Next::Hold => self.hold(run),
            Next::Refresh(trajectory) => run.set_trajectory(trajectory),
        }
        let t = run.time();
        match self.mode {
            Mode::GoTo {
                target,
                yaw,
                arrival,
            } if t >= arrival => self.hold_at(run, target.into(), yaw),
            Mode::Loop {
                turn_end, recovery, ..
            } if t > turn_end => {
                let yaw = run
                    .reference()
                    .yaw()
                    .unwrap_or_else(|| heading(run.state()));
                self.hold_at(run, recovery.into(), yaw);
            }
            Mode::Velocity { until, .. } if t >= until => self.hold(run),
            Mode::Velocity { .. } => {
                if let Some(s) = &self.stick {
                    run.set_trajectory(Trajectory::Setpoint(s.reference(t)));
                }
            }
            _ => {}
        }
    }
}

/// The automatic flight ([`crate::flight`]): arming, take-off, landing,
/// return, missions, offboard setpoints.
impl Autopilot {
    /// Whether the rotors get voltage.
    #[must_use]
    pub fn armed(&self) -> bool {
        self.flight.armed
    }

    /// The automatic flight as watchers see it.
    #[must_use]
    pub fn flight_view(&self, run: &Run) -> FlightView {
        self.flight.view(run, &self.mode)
    }

    /// The flight settings.
    #[must_use]
    pub fn settings(&self) -> &FlightSettings {
        &self.flight.settings
    }

    /// The flight settings, to change.
    pub fn settings_mut(&mut self) -> &mut FlightSettings {
        &mut self.flight.settings
    }

    fn enter(&mut self, run: &mut Run, next: Option<(Mode, Trajectory)>) {
        if let Some((mode, trajectory)) = next {
            self.set(run, mode, trajectory);
        }
    }

    /// Arm (on the ground: idle there, home moves here).
    ///
    /// # Errors
    /// The run has ended.
    pub fn arm(&mut self, run: &mut Run) -> Result<(), CommandError> {
        let next = self.flight.arm(run)?;
        self.enter(run, next);
        Ok(())
    }

    /// Disarm.
    ///
    /// # Errors
    /// Not landed, unless `force`.
    pub fn disarm(&mut self, run: &mut Run, force: bool) -> Result<(), CommandError> {
        let next = self.flight.disarm(run, force)?;
        self.enter(run, next);
        Ok(())
    }

    /// Take off to `altitude` m above home (default: the setting).
    ///
    /// # Errors
    /// Disarmed, an altitude not above home.
    pub fn takeoff(&mut self, run: &mut Run, altitude: Option<f64>) -> Result<(), CommandError> {
        let next = self.flight.takeoff(run, altitude)?;
        self.enter(run, Some(next));
        Ok(())
    }

    /// Land at `at` (x, y; default: here).
    ///
    /// # Errors
    /// Disarmed, a position not finite or too far.
    pub fn land(&mut self, run: &mut Run, at: Option<[f64; 2]>) -> Result<(), CommandError> {
        let next = self.flight.land(run, at)?;
        self.enter(run, Some(next));
        Ok(())
    }

    /// Return home and land.
    ///
    /// # Errors
    /// Disarmed, or landed.
    pub fn return_to_launch(&mut self, run: &mut Run) -> Result<(), CommandError> {
        let next = self.flight.return_to_launch(run)?;
        self.enter(run, Some(next));
        Ok(())
    }

    /// Replace the mission; one being flown stops (the vehicle holds).
    ///
    /// # Errors
    /// An item that is wrong ([`crate::mission::check`]).
    pub fn set_mission(
        &mut self,
        run: &mut Run,
        items: Vec<MissionItem>,
    ) -> Result<(), CommandError> {
        self.flight.set_mission(run, items)?;
        if let Mode::Mission { .. } = self.mode {
            self.hold(run);
        }
        Ok(())
    }

    /// Make item `index` the current one (flown now when the mission is).
    ///
    /// # Errors
    /// An index past the mission's end.
    pub fn set_mission_current(&mut self, run: &mut Run, index: usize) -> Result<(), CommandError> {
        self.flight.set_current(index)?;
        if let Mode::Mission { .. } = self.mode {
            self.start_mission(run)?;
        }
        Ok(())
    }

    /// Fly the mission from its current item.
    ///
    /// # Errors
    /// Disarmed, or no mission.
    pub fn start_mission(&mut self, run: &mut Run) -> Result<(), CommandError> {
        let next = self.flight.start_mission(run)?;
        self.enter(run, Some(next));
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
        let next = self.flight.setpoint(run, setpoint, timeout)?;
        self.enter(run, Some(next));
        Ok(())
    }
}
