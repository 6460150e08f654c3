//! The autopilot's vocabulary of modes: what it flies ([`FlightMode`]), the
//! phases of its automatic modes, where the vehicle stands
//! ([`LandedState`]), and what a mode's update asks for next
//! ([`Transition`]). Every mode's file (`hold.rs`, `go_to.rs`, ...) builds
//! on this one; it imports none of them.

use nalgebra::{Rotation3, Vector3};
use quatcopter_core::trajectory::{Reference, Trajectory, VelocityPoint};
use serde::Serialize;

use crate::command::StickFrame;

/// What the autopilot flies.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum FlightMode {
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
        /// The stick as flown (its yaw turning from when it came).
        #[serde(skip)]
        stick: Stick,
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
    /// On the ground: rotors idling (armed) or stopped (disarmed).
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
        /// The setpoint as flown (its yaw turning from when it came); none
        /// once the vehicle was disarmed in the air.
        #[serde(skip)]
        held: Option<HeldSetpoint>,
    },
    /// Not the autopilot's: the vehicle is flown from outside (its motor
    /// inputs set each tick), as snapshots show it.
    Outside,
}

impl FlightMode {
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
            Self::Outside => "outside",
        }
    }
}

/// Where the vehicle stands, as PX4's land detector reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LandedState {
    /// On the ground.
    OnGround,
    /// Climbing from the ground (a take-off, or a mission's first climb).
    TakingOff,
    /// Flying.
    InAir,
    /// Descending to land.
    Landing,
}

/// A phase of a landing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LandPhase {
    /// Flying over the landing point.
    Approach,
    /// Descending.
    Descend,
}

/// A phase of a return to launch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReturnPhase {
    /// Climbing to the return height.
    Climb,
    /// Flying over home.
    Cruise,
    /// Descending on home.
    Descend,
}

/// A phase of a mission item.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionPhase {
    /// Climbing from the ground before the item (an implicit take-off).
    Climb,
    /// On the way to the item's position.
    Fly,
    /// At the item, waiting (a waypoint's hold, a loiter, a delay).
    Wait,
    /// A landing item's approach or descent, or a return item's.
    Land(LandPhase),
    /// A return item's.
    Return(ReturnPhase),
}

/// A stick's setpoint, kept to turn its yaw each tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stick {
    pub(crate) velocity: Vector3<f64>,
    pub(crate) frame: StickFrame,
    pub(crate) yaw_rate: f64,
    pub(crate) start: f64,
    pub(crate) yaw0: f64,
}

impl Stick {
    /// Its reference at `t` s.
    pub(crate) fn reference(&self, t: f64) -> Reference {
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

/// An offboard setpoint being flown, kept to turn its yaw each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldSetpoint {
    pub(crate) reference: Reference,
    pub(crate) yaw_rate: f64,
    pub(crate) start: f64,
}

impl HeldSetpoint {
    /// Its reference at `t` s.
    pub(crate) fn at(&self, t: f64) -> Reference {
        let dy = self.yaw_rate * (t - self.start);
        match self.reference {
            Reference::Path(mut p) => {
                p.yaw += dy;
                Reference::Path(p)
            }
            Reference::Velocity(mut v) => {
                v.yaw += dy;
                Reference::Velocity(v)
            }
            other => other,
        }
    }
}

/// What a mode's update asks of the autopilot before a tick.
#[derive(Debug, Clone)]
pub(crate) enum Transition {
    /// Nothing.
    Stay,
    /// Fly this (a new mode).
    Go(FlightMode, Trajectory),
    /// Hold where the vehicle is (idle there when landed).
    Hold,
    /// The same mode, a refreshed setpoint.
    Refresh(Trajectory),
}
