//! What a client may ask of the world, and what it gets back: the
//! vocabulary every front end speaks ([`Command`], [`Reply`]), with the
//! offboard [`Setpoint`]s ([`setpoint`]) and the [`MissionItem`]s
//! ([`mission`]) commands carry.
//!
//! Every [`Command`] is answered exactly once: a [`Reply`] or a
//! [`CommandError`] naming the field that is wrong and what would be valid.
//! A refused command changes nothing. The serde form is the JSON API
//! (`docs/live-api.md`): `{"command": "go_to", "position": [1, 2, 3]}`.
//! A command is for one vehicle of the world: the first unless the front
//! end names another ([`VehicleKey`]; in JSON an optional `"vehicle"`).

pub mod mission;
pub mod setpoint;

use serde::{Deserialize, Serialize};

pub use mission::MissionItem;
pub use setpoint::Setpoint;

use crate::params::{ParamValue, Parameter};
use crate::recording::Recording;

#[cfg(doc)]
use crate::error::{CommandError, MAX_STEP_TICKS, MAX_TIMEOUT};
#[cfg(doc)]
use crate::pacing::SPEED_RANGE;

/// Which vehicle of the world a command is for: its index (0: the first)
/// or its name. Without one, the first.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum VehicleKey {
    /// Its place in the world's list, from 0.
    Index(usize),
    /// Its name.
    Name(String),
}

impl Default for VehicleKey {
    fn default() -> Self {
        Self::Index(0)
    }
}

/// The frame a stick's velocity is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StickFrame {
    /// x along the vehicle's heading, y to its left, z up (the yaw-rotated
    /// inertial frame): what a pilot's stick means.
    #[default]
    Heading,
    /// The inertial frame (x, y horizontal, z up).
    Inertial,
}

/// What a push pushes with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PushKind {
    /// A force at the centre of mass, N.
    Force,
    /// A torque about the centre of mass, N·m.
    Torque,
}

/// The frame a push's vector is fixed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PushFrame {
    /// Fixed in the inertial frame.
    #[default]
    Inertial,
    /// Fixed in the body frame.
    Body,
}

fn one() -> u64 {
    1
}

fn yes() -> bool {
    true
}

/// A scenario to fly, resolved by the front end (a built-in, a file).
#[derive(Debug, Clone)]
pub struct Loaded {
    /// Its name, as the front end lists it.
    pub name: String,
    /// The validated scenario.
    pub scenario: quatcopter_scenario::Scenario,
}

/// A request to the world.
///
/// Time: [`Play`](Self::Play), [`Pause`](Self::Pause), [`Step`](Self::Step),
/// [`Reset`](Self::Reset), [`Speed`](Self::Speed),
/// [`Fastest`](Self::Fastest), [`Lockstep`](Self::Lockstep). Autopilot
/// modes ([`crate::FlightMode`]): [`Hold`](Self::Hold), [`GoTo`](Self::GoTo),
/// [`Velocity`](Self::Velocity), [`Loop`](Self::Loop),
/// [`Scenario`](Self::Scenario). Controller:
/// [`Parameters`](Self::Parameters), [`SetParameter`](Self::SetParameter).
/// World: [`Wind`](Self::Wind), [`Gust`](Self::Gust), [`Push`](Self::Push),
/// [`RotorHealth`](Self::RotorHealth). A vehicle flown from outside:
/// [`MotorInputs`](Self::MotorInputs). Session: [`Load`](Self::Load),
/// [`Recording`](Self::Recording) (front-end only, not in JSON).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "snake_case", deny_unknown_fields)]
pub enum Command {
    /// Let the clock run (real time × speed, or as fast as possible).
    Play,
    /// Stop the clock.
    Pause,
    /// Pause, then advance `ticks` physics steps (1 to [`MAX_STEP_TICKS`];
    /// default 1). Answered once they have run ([`Reply::Stepped`]).
    Step {
        /// Physics steps to run.
        #[serde(default = "one")]
        ticks: u64,
    },
    /// Startup the scenario again from its initial state (the recording is
    /// cleared; the pacing and play/pause stay).
    Reset,
    /// Real time × `speed` ([`SPEED_RANGE`]).
    Speed {
        /// Simulated seconds per wall second.
        speed: f64,
    },
    /// As fast as possible.
    Fastest,
    /// Advance only on [`Command::Step`].
    Lockstep,
    /// Hold the position and heading the vehicle has now.
    Hold,
    /// Fly a minimum-jerk path from here to `position` (inertial, m), at
    /// up to about `speed` m/s (default 2), turning to `yaw` (rad; default:
    /// the yaw it flies now), then hold there.
    GoTo {
        /// Target, inertial, m.
        position: [f64; 3],
        /// Yaw at the target, rad.
        #[serde(default)]
        yaw: Option<f64>,
        /// Peak speed of the path, m/s.
        #[serde(default)]
        speed: Option<f64>,
    },
    /// Fly a velocity and a yaw rate through the cascade (eq. 9 without its
    /// position term): a pilot's stick, an offboard velocity. Held until
    /// `timeout` simulated seconds pass without a new one (default 1 s),
    /// then the vehicle holds where it is.
    Velocity {
        /// m/s, in `frame`.
        velocity: [f64; 3],
        /// Frame of `velocity` (default: heading).
        #[serde(default)]
        frame: StickFrame,
        /// `ψ̇_d`, rad/s (default 0).
        #[serde(default)]
        yaw_rate: f64,
        /// Simulated seconds until it lapses.
        #[serde(default)]
        timeout: Option<f64>,
    },
    /// Fly the paper's loop from where the vehicle is: roll −π/9 for 1 s at
    /// 1.6 m g, a full turn about body x in 1 s at m g, then hold at the
    /// paper's recovery offset (14 m ahead-left along body y, 2 m up).
    Loop,
    /// Fly the scenario's own trajectory (at the session's time).
    Scenario,
    /// List the controller's parameters ([`Reply::Parameters`]).
    Parameters,
    /// Set a controller parameter (a name from [`Command::Parameters`];
    /// `K_pt` sets `K_pt.x`, `K_pt.y`, `K_pt.z` at once). Answered with the
    /// parameters as they now are.
    SetParameter {
        /// Its name.
        name: String,
        /// Its new value.
        value: ParamValue,
    },
    /// Wind on or off, with a mean (inertial, m/s) and a Dryden turbulence
    /// intensity `W20` (m/s at 6 m; 0 for none).
    Wind {
        /// Off is calm air.
        #[serde(default = "yes")]
        enabled: bool,
        /// Mean wind, inertial, m/s.
        #[serde(default)]
        mean: [f64; 3],
        /// `W20`, m/s.
        #[serde(default)]
        turbulence: f64,
    },
    /// A "1 − cos" gust starting now: peak `amplitude` (inertial, m/s) over
    /// `duration` s, back to calm after.
    Gust {
        /// Peak gust velocity, inertial, m/s.
        amplitude: [f64; 3],
        /// s.
        duration: f64,
    },
    /// A force or torque pulse starting now.
    Push {
        /// Force or torque.
        kind: PushKind,
        /// Its frame (default inertial).
        #[serde(default)]
        frame: PushFrame,
        /// N or N·m.
        value: [f64; 3],
        /// s.
        duration: f64,
    },
    /// Set one rotor's health (1 healthy, 0 its voltage cut: a motor
    /// failure).
    RotorHealth {
        /// 1 to 4.
        rotor: u8,
        /// In [0, 1].
        health: f64,
    },
    /// Fly another scenario from its start (front ends resolve it).
    #[serde(skip)]
    Load(Box<Loaded>),
    /// A copy of what has been flown since the last reset, for downloads.
    #[serde(skip)]
    Recording,
    /// Arm: the rotors get voltage (on the ground they idle; home moves
    /// there). Automatic flight ([`crate::autopilot`]).
    Arm,
    /// Disarm: the rotors' voltage is cut. Refused unless landed, or
    /// `force`.
    Disarm {
        /// Disarm in the air too (the vehicle falls).
        #[serde(default)]
        force: bool,
    },
    /// Climb straight up to `altitude` m above home (default: the
    /// `takeoff_altitude` setting), then hold.
    Takeoff {
        /// m above home.
        #[serde(default)]
        altitude: Option<f64>,
    },
    /// Land at `position` (x, y, m; default: straight down from here).
    Land {
        /// m, inertial.
        #[serde(default)]
        position: Option<[f64; 2]>,
    },
    /// Return home (climbing to the `return_altitude` setting first when
    /// lower) and land.
    ReturnToLaunch,
    /// Replace the mission (not flown until [`Command::StartMission`]).
    Mission {
        /// Its items.
        items: Vec<MissionItem>,
    },
    /// Fly the mission from its current item.
    StartMission,
    /// Make mission item `index` the current one.
    SetMissionCurrent {
        /// 0-based.
        index: usize,
    },
    /// Fly an offboard setpoint at its stage of the cascade until
    /// `timeout` simulated seconds (default: the `setpoint_timeout`
    /// setting) pass without another; then hold.
    Setpoint {
        /// What to fly.
        setpoint: Setpoint,
        /// s.
        #[serde(default)]
        timeout: Option<f64>,
    },
    /// A vehicle flown from outside: its motor inputs `U1..U4`
    /// (normalised voltages, each in [0, 1]) from the next tick on, held
    /// until the next (refused for a vehicle the autopilot flies).
    MotorInputs {
        /// `U1..U4`.
        inputs: [f64; 4],
    },
}

impl Command {
    /// The command's name, as the JSON API spells it.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Play => "play",
            Self::Pause => "pause",
            Self::Step { .. } => "step",
            Self::Reset => "reset",
            Self::Speed { .. } => "speed",
            Self::Fastest => "fastest",
            Self::Lockstep => "lockstep",
            Self::Hold => "hold",
            Self::GoTo { .. } => "go_to",
            Self::Velocity { .. } => "velocity",
            Self::Loop => "loop",
            Self::Scenario => "scenario",
            Self::Parameters => "parameters",
            Self::SetParameter { .. } => "set_parameter",
            Self::Wind { .. } => "wind",
            Self::Gust { .. } => "gust",
            Self::Push { .. } => "push",
            Self::RotorHealth { .. } => "rotor_health",
            Self::Load(_) => "load",
            Self::Recording => "recording",
            Self::Arm => "arm",
            Self::Disarm { .. } => "disarm",
            Self::Takeoff { .. } => "takeoff",
            Self::Land { .. } => "land",
            Self::ReturnToLaunch => "return_to_launch",
            Self::Mission { .. } => "mission",
            Self::StartMission => "start_mission",
            Self::SetMissionCurrent { .. } => "set_mission_current",
            Self::Setpoint { .. } => "setpoint",
            Self::MotorInputs { .. } => "motor_inputs",
        }
    }
}

/// A command's answer.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "reply", rename_all = "snake_case")]
pub enum Reply {
    /// Done.
    Ok,
    /// The steps of a [`Command::Step`] have run: the session is at `tick`,
    /// `time` s.
    Stepped {
        /// Tick reached.
        tick: u64,
        /// Its time, s.
        time: f64,
    },
    /// The controller's parameters (all of them, or those just set).
    Parameters {
        /// Name, value, range.
        parameters: Vec<Parameter>,
    },
    /// The recording (front-end only).
    #[serde(skip)]
    Recording(Box<Recording>),
}
