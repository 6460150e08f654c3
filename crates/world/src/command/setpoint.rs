//! Offboard setpoints: what a front end asks the cascade to fly, at the
//! stage it names (a path point, a velocity, an attitude with a thrust,
//! body rates with a thrust). The autopilot's offboard mode flies them
//! ([`crate::autopilot`]).

use serde::{Deserialize, Serialize};

/// An offboard setpoint: what the cascade flies, at its stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "stage", rename_all = "snake_case", deny_unknown_fields)]
pub enum Setpoint {
    /// A point to hold (eq. 9 from position on), with a velocity and
    /// acceleration fed forward.
    Position {
        /// m, inertial.
        position: [f64; 3],
        /// m/s, inertial (default 0).
        #[serde(default)]
        velocity: Option<[f64; 3]>,
        /// m/s², inertial (default 0).
        #[serde(default)]
        acceleration: Option<[f64; 3]>,
        /// rad (default: the yaw flown now).
        #[serde(default)]
        yaw: Option<f64>,
        /// rad/s: the yaw turns from `yaw` at this rate (default 0).
        #[serde(default)]
        yaw_rate: Option<f64>,
    },
    /// A velocity (eq. 9's velocity term).
    Velocity {
        /// m/s, inertial.
        velocity: [f64; 3],
        /// m/s², inertial (default 0).
        #[serde(default)]
        acceleration: Option<[f64; 3]>,
        /// rad (default: the yaw flown now).
        #[serde(default)]
        yaw: Option<f64>,
        /// rad/s (default 0).
        #[serde(default)]
        yaw_rate: Option<f64>,
    },
    /// An attitude (eq. 8 on) with a collective thrust.
    Attitude {
        /// `[qw, qx, qy, qz]`, body to inertial (normalised).
        attitude: [f64; 4],
        /// × m g.
        thrust: f64,
        /// Body rates fed forward, rad/s (default 0).
        #[serde(default)]
        rates: Option<[f64; 3]>,
    },
    /// Body rates (eq. 8 with `e = 0`) with a collective thrust.
    Rates {
        /// rad/s, body.
        rates: [f64; 3],
        /// × m g.
        thrust: f64,
    },
}

impl Setpoint {
    /// The stage's name.
    #[must_use]
    pub fn stage(&self) -> &'static str {
        match self {
            Self::Position { .. } => "position",
            Self::Velocity { .. } => "velocity",
            Self::Attitude { .. } => "attitude",
            Self::Rates { .. } => "rates",
        }
    }
}
