//! Path helpers every mode shares: the heading, angles unwrapped near
//! another, the yaw flown now, where the vehicle is meant to be, and the
//! one segment builder — a go-to, a take-off's climb, a landing's descent,
//! a mission leg and a return's cruise are each one minimum-jerk
//! [`Waypoints`] segment built here.
//!
//! A segment takes the longest of [`MIN_SEGMENT_TIME`], `1.875 d / v` (a
//! rest-to-rest minimum-jerk segment of length `d` peaks at `1.875 d / T`)
//! and `1.875 |Δψ| / SEGMENT_YAW_RATE`.

use core::f64::consts::{PI, TAU};

use nalgebra::Vector3;
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{PathPoint, Reference, Trajectory, Waypoint, Waypoints};

use crate::autopilot::mode::FlightMode;
use crate::error::CommandError;

/// A segment turns at most about this fast, rad/s.
pub const SEGMENT_YAW_RATE: f64 = 1.0;
/// A segment takes at least this long, s.
pub const MIN_SEGMENT_TIME: f64 = 1.0;
/// The reference is where a new segment starts when the vehicle is within
/// this distance of it, m ([`here`]).
pub const NEAR_REFERENCE: f64 = 1.0;

/// The heading of `state`: the yaw of its body x axis seen from above
/// (of body y, turned back a quarter, when x points straight up or down),
/// rad in (−π, π].
///
/// ```
/// use quatcopter_core::dynamics::State;
/// use quatcopter_world::autopilot::heading;
/// let mut s = State::at_rest(nalgebra::Vector3::zeros(), 0.0);
/// s.attitude_ib = nalgebra::UnitQuaternion::from_euler_angles(0.2, -0.1, 1.3);
/// assert!((heading(&s) - 1.3).abs() < 1e-12);
/// ```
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
///
/// ```
/// use quatcopter_world::autopilot::unwrap_near;
/// assert!((unwrap_near(0.1, 6.3) - (0.1 + std::f64::consts::TAU)).abs() < 1e-12);
/// ```
#[must_use]
pub fn unwrap_near(angle: f64, near: f64) -> f64 {
    near + (angle - near + PI).rem_euclid(TAU) - PI
}

/// The yaw flown now: the reference's, else the vehicle's heading; the
/// heading unwrapped near the reference's.
#[must_use]
pub fn yaw_now(run: &Run) -> f64 {
    let h = heading(run.state());
    match run.reference().yaw() {
        Some(y) => unwrap_near(h, y),
        None => h,
    }
}

/// Where the vehicle is meant to be: the reference's position when the
/// vehicle is within [`NEAR_REFERENCE`] of it (a phase after another starts
/// where the last one ended, not where the vehicle lags behind it), else
/// the vehicle's.
#[must_use]
pub fn here(run: &Run) -> Vector3<f64> {
    let p = run.state().position_i;
    match run.reference() {
        Reference::Path(r) if (r.position - p).norm() < NEAR_REFERENCE => r.position,
        _ => p,
    }
}

/// A leg: one segment's path, when it arrives (s), the yaw it ends at (rad).
#[derive(Debug, Clone)]
pub(crate) struct Leg {
    pub trajectory: Trajectory,
    pub arrival: f64,
    pub yaw: f64,
}

/// The one segment builder: a minimum-jerk segment from where the vehicle
/// is meant to be now ([`here`]) to `to`, turning from the yaw flown now to
/// `yaw` (default: keep; taken within π of it), at up to about `speed`
/// m/s. `command` names the command in an error.
pub(crate) fn segment(
    run: &Run,
    command: &str,
    to: Vector3<f64>,
    yaw: Option<f64>,
    speed: f64,
) -> Result<Leg, CommandError> {
    let t0 = run.time();
    let from = here(run);
    let yaw0 = yaw_now(run);
    let yaw1 = yaw.map_or(yaw0, |y| unwrap_near(y, yaw0));
    let duration = MIN_SEGMENT_TIME
        .max(1.875 * (to - from).norm() / speed)
        .max(1.875 * (yaw1 - yaw0).abs() / SEGMENT_YAW_RATE);
    let path = Waypoints::new(vec![
        Waypoint {
            time: t0,
            position: from,
            yaw: yaw0,
        },
        Waypoint {
            time: t0 + duration,
            position: to,
            yaw: yaw1,
        },
    ])
    .map_err(|e| CommandError::new(command, "position", e.reason))?;
    Ok(Leg {
        trajectory: Trajectory::Waypoints(path),
        arrival: t0 + duration,
        yaw: yaw1,
    })
}

/// Holding `position` at `yaw`: the mode and its setpoint.
pub(crate) fn hold_at(position: Vector3<f64>, yaw: f64) -> (FlightMode, Trajectory) {
    (
        FlightMode::Hold {
            position: position.into(),
            yaw,
        },
        Trajectory::Setpoint(Reference::Path(PathPoint::hold(position, yaw))),
    )
}
