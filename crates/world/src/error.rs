//! The bottom layer: why a command is refused ([`CommandError`]), the range
//! checks every command shares, and the limits they check against. Every
//! other file of the crate builds on this one; it imports none of them.

use std::fmt;

use nalgebra::Vector3;
use serde::Serialize;

/// At most this many ticks per `step` command (10⁷: under a minute of
/// computing even for a scheme with sensors).
pub const MAX_STEP_TICKS: u64 = 10_000_000;
/// Coordinates of a go-to target are at most this far from the origin, m.
pub const MAX_DISTANCE: f64 = 10_000.0;
/// Cruise speeds of a go-to: (0, 20] m/s.
pub const MAX_GO_TO_SPEED: f64 = 20.0;
/// Stick velocities: at most 20 m/s per axis.
pub const MAX_STICK_SPEED: f64 = 20.0;
/// Stick yaw rates: at most 2π rad/s.
pub const MAX_YAW_RATE: f64 = core::f64::consts::TAU;
/// Yaws given in commands: at most this many radians either way.
pub const MAX_YAW: f64 = 1e3;
/// A stick or setpoint times out after at most this long without a new one,
/// simulated s.
pub const MAX_TIMEOUT: f64 = 60.0;
/// Mean wind, gust amplitude: at most 50 m/s per axis.
pub const MAX_WIND: f64 = 50.0;
/// Turbulence intensity `W20` (Dryden): at most 30 m/s.
pub const MAX_TURBULENCE: f64 = 30.0;
/// A gust or push lasts (0, 60] s.
pub const MAX_PULSE: f64 = 60.0;
/// A push's force at most 1000 N, its torque at most 100 N·m, per axis.
pub const MAX_PUSH: (f64, f64) = (1000.0, 100.0);
/// An offboard attitude or rates setpoint's thrust is at most this, × m g.
pub const MAX_SETPOINT_THRUST: f64 = 10.0;
/// An offboard setpoint's acceleration: at most this per axis, m/s².
pub const MAX_SETPOINT_ACCELERATION: f64 = 100.0;

/// Why a command was refused: the field (or command) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, thiserror::Error)]
pub struct CommandError {
    /// The command, as the JSON API names it.
    pub command: String,
    /// The field that is wrong (`speed`, `position[2]`, ...), or the
    /// command's name when the command as a whole cannot be done now.
    pub field: String,
    /// What is wrong, with the value, and what would be valid.
    pub message: String,
}

impl fmt::Display for CommandError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field == self.command {
            write!(f, "{}: {}", self.command, self.message)
        } else {
            write!(f, "{}: `{}` {}", self.command, self.field, self.message)
        }
    }
}

impl CommandError {
    /// `command`'s `field` is wrong.
    pub fn new(command: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            command: command.to_owned(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// `command` cannot be done now.
    pub fn refused(command: &str, message: impl Into<String>) -> Self {
        Self::new(command, command, message)
    }

    /// `command` cannot be done: the run has ended.
    pub(crate) fn ended(command: &str) -> Self {
        Self::refused(
            command,
            "the run has ended (see the status); reset to fly again",
        )
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
///
/// # Errors
/// `field` of `command` otherwise, with the range.
pub fn check_range(
    command: &str,
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, CommandError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(CommandError::new(
            command,
            field,
            format!("must be a number in [{lo}, {hi}], got {value}"),
        ))
    }
}

/// Checks that `value` is finite and within `(0, hi]`; `unit` says what it
/// is measured in.
///
/// # Errors
/// `field` of `command` otherwise, with the range.
pub fn check_positive(
    command: &str,
    field: &str,
    value: f64,
    hi: f64,
    unit: &str,
) -> Result<f64, CommandError> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(value)
    } else {
        Err(CommandError::new(
            command,
            field,
            format!("must be a number in (0, {hi}] {unit}, got {value}"),
        ))
    }
}

/// Checks every component of `v` finite and within `±limit`.
///
/// # Errors
/// The first component that is not, as `field[i]`.
pub fn check_vector(
    command: &str,
    field: &str,
    v: [f64; 3],
    limit: f64,
) -> Result<Vector3<f64>, CommandError> {
    for (i, c) in v.iter().enumerate() {
        check_range(command, &format!("{field}[{i}]"), *c, -limit, limit)?;
    }
    Ok(Vector3::from(v))
}

/// Checks a yaw given in a command (finite, within [`MAX_YAW`]).
///
/// # Errors
/// `field` otherwise.
pub fn check_yaw(command: &str, field: &str, yaw: f64) -> Result<f64, CommandError> {
    check_range(command, field, yaw, -MAX_YAW, MAX_YAW)
}

/// Checks that a point is not below a ground (the plane z = 0), when the
/// world has one.
///
/// # Errors
/// `field` (`position[2]`) below the ground.
pub fn check_above_ground(
    command: &str,
    field: &str,
    z: f64,
    ground: bool,
) -> Result<(), CommandError> {
    if ground && z < 0.0 {
        Err(CommandError::new(
            command,
            field,
            format!("is below the ground (z = 0): got {z}"),
        ))
    } else {
        Ok(())
    }
}
