//! Go to: one minimum-jerk segment from here to a target
//! ([`crate::autopilot::path`]), then hold there.

use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::Trajectory;

use crate::autopilot::mode::FlightMode;
use crate::autopilot::path::segment;
use crate::autopilot::state::{AutopilotState, has_ground};
use crate::error::{
    CommandError, MAX_DISTANCE, MAX_GO_TO_SPEED, check_above_ground, check_positive, check_vector,
    check_yaw,
};

/// A go-to's cruise speed unless the command gives one, m/s.
pub const DEFAULT_GO_TO_SPEED: f64 = 2.0;

/// Fly to `target` (inertial, m), turning to `yaw` (default: the yaw flown
/// now, the target's taken within π of it), at up to about `speed` m/s
/// (default [`DEFAULT_GO_TO_SPEED`]).
///
/// # Errors
/// Disarmed, a coordinate not finite or beyond [`MAX_DISTANCE`], a target
/// below a ground, a yaw not finite, a speed outside (0,
/// [`MAX_GO_TO_SPEED`]].
pub(crate) fn go_to(
    state: &AutopilotState,
    run: &Run,
    target: [f64; 3],
    yaw: Option<f64>,
    speed: Option<f64>,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "go_to";
    state.check_armed(C)?;
    let target = check_vector(C, "position", target, MAX_DISTANCE)?;
    check_above_ground(C, "position[2]", target.z, has_ground(run))?;
    let speed = match speed {
        Some(s) => check_positive(C, "speed", s, MAX_GO_TO_SPEED, "m/s")?,
        None => DEFAULT_GO_TO_SPEED,
    };
    let yaw = yaw.map(|y| check_yaw(C, "yaw", y)).transpose()?;
    let s = segment(run, C, target, yaw, speed)?;
    Ok((
        FlightMode::GoTo {
            target: target.into(),
            yaw: s.yaw,
            arrival: s.arrival,
        },
        s.trajectory,
    ))
}
