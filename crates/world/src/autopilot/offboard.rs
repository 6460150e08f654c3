//! Offboard: a [`Setpoint`] enters the cascade at its stage (a path point,
//! a velocity, an attitude with a thrust, body rates with a thrust),
//! refreshed each tick (a yaw rate turns the yaw), and lapses after the
//! `setpoint_timeout` setting in simulated seconds without a new one: the
//! vehicle then holds where it is (the failsafe, counted). A position far
//! from the vehicle is approached as the cascade's position-control limits
//! allow (at a bounded speed, when the scenario flies with them).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quatcopter_core::math::EulerZyx;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{
    AttitudePoint, PathPoint, RatesPoint, Reference, Trajectory, VelocityPoint,
};

use crate::autopilot::mode::{FlightMode, HeldSetpoint, Transition};
use crate::autopilot::path::yaw_now;
use crate::autopilot::state::{AutopilotState, has_ground};
use crate::command::Setpoint;
use crate::error::{
    CommandError, MAX_DISTANCE, MAX_SETPOINT_ACCELERATION, MAX_SETPOINT_THRUST, MAX_STICK_SPEED,
    MAX_TIMEOUT, MAX_YAW_RATE, check_above_ground, check_positive, check_range, check_vector,
    check_yaw,
};

/// Fly `setpoint` until `timeout` s (default: the `setpoint_timeout`
/// setting) pass without another. `mode` is the mode flown now: a stream
/// of setpoints without a yaw keeps the yaw it turns.
///
/// # Errors
/// Disarmed, a value not finite or out of range.
pub(crate) fn fly(
    state: &AutopilotState,
    run: &Run,
    mode: &FlightMode,
    setpoint: Setpoint,
    timeout: Option<f64>,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "setpoint";
    state.check_armed(C)?;
    let timeout = match timeout {
        Some(t) => check_positive(C, "timeout", t, MAX_TIMEOUT, "s")?,
        None => state.settings.setpoint_timeout,
    };
    let now = run.time();
    let yaw_of = |yaw: Option<f64>| -> Result<f64, CommandError> {
        match yaw {
            Some(y) => check_yaw(C, "yaw", y),
            // A stream of setpoints keeps its yaw going without a jump.
            None => Ok(match mode {
                FlightMode::Offboard { held: Some(h), .. } => h.at(now).yaw(),
                _ => None,
            }
            .unwrap_or_else(|| yaw_now(run))),
        }
    };
    let rate = |r: Option<f64>| {
        r.map_or(Ok(0.0), |r| {
            check_range(C, "yaw_rate", r, -MAX_YAW_RATE, MAX_YAW_RATE)
        })
    };
    let vector = |field: &str, v: Option<[f64; 3]>, limit: f64| {
        v.map_or(Ok(Vector3::zeros()), |v| check_vector(C, field, v, limit))
    };
    let thrust = |t: f64| check_range(C, "thrust", t, 0.0, MAX_SETPOINT_THRUST);
    let (reference, yaw_rate) = match setpoint {
        Setpoint::Position {
            position,
            velocity,
            acceleration,
            yaw,
            yaw_rate,
        } => {
            let position = check_vector(C, "position", position, MAX_DISTANCE)?;
            check_above_ground(C, "position[2]", position.z, has_ground(run))?;
            (
                Reference::Path(PathPoint {
                    position,
                    velocity: vector("velocity", velocity, MAX_STICK_SPEED)?,
                    acceleration: vector("acceleration", acceleration, MAX_SETPOINT_ACCELERATION)?,
                    yaw: yaw_of(yaw)?,
                }),
                rate(yaw_rate)?,
            )
        }
        Setpoint::Velocity {
            velocity,
            acceleration,
            yaw,
            yaw_rate,
        } => (
            Reference::Velocity(VelocityPoint {
                velocity: check_vector(C, "velocity", velocity, MAX_STICK_SPEED)?,
                acceleration: vector("acceleration", acceleration, MAX_SETPOINT_ACCELERATION)?,
                yaw: yaw_of(yaw)?,
            }),
            rate(yaw_rate)?,
        ),
        Setpoint::Attitude {
            attitude,
            thrust: t,
            rates,
        } => {
            let q = Quaternion::new(attitude[0], attitude[1], attitude[2], attitude[3]);
            let n = q.norm();
            if !(n.is_finite() && (0.5..=2.0).contains(&n)) {
                return Err(CommandError::new(
                    C,
                    "attitude",
                    format!("must be a unit quaternion [qw, qx, qy, qz], got {attitude:?}"),
                ));
            }
            let attitude = UnitQuaternion::from_quaternion(q);
            (
                Reference::Attitude(AttitudePoint {
                    attitude,
                    rates_b: vector("rates", rates, MAX_YAW_RATE * 4.0)?,
                    thrust_to_weight: thrust(t)?,
                    euler: EulerZyx::from_quaternion(&attitude),
                }),
                0.0,
            )
        }
        Setpoint::Rates { rates, thrust: t } => (
            Reference::Rates(RatesPoint {
                rates_b: check_vector(C, "rates", rates, MAX_YAW_RATE * 4.0)?,
                thrust_to_weight: thrust(t)?,
            }),
            0.0,
        ),
    };
    let held = HeldSetpoint {
        reference,
        yaw_rate,
        start: now,
    };
    Ok((
        FlightMode::Offboard {
            stage: setpoint.stage(),
            until: now + timeout,
            held: Some(held),
        },
        Trajectory::Setpoint(held.at(now)),
    ))
}

/// Lapsed: the failsafe (hold, counted); else the setpoint at this tick.
pub(crate) fn update(
    state: &mut AutopilotState,
    run: &Run,
    until: f64,
    held: Option<&HeldSetpoint>,
) -> Transition {
    let t = run.time();
    if t >= until {
        state.failsafes += 1;
        Transition::Hold
    } else {
        held.map_or(Transition::Stay, |h| {
            Transition::Refresh(Trajectory::Setpoint(h.at(t)))
        })
    }
}
