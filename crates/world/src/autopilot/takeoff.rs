//! Take-off: straight up to the take-off height above home at up to the
//! `takeoff_speed` setting (one segment), then hold there.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::Trajectory;

use crate::autopilot::mode::FlightMode;
use crate::autopilot::path::{here, segment};
use crate::autopilot::state::AutopilotState;
use crate::error::{CommandError, MAX_DISTANCE, check_range};

/// Climb to `altitude` m above home (default: the `takeoff_altitude`
/// setting), straight up from here.
///
/// # Errors
/// Disarmed, an altitude not above home.
pub(crate) fn takeoff(
    state: &AutopilotState,
    run: &Run,
    altitude: Option<f64>,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "takeoff";
    state.check_armed(C)?;
    let h = match altitude {
        Some(h) => check_range(C, "altitude", h, 0.0, MAX_DISTANCE)?,
        None => state.settings.takeoff_altitude,
    };
    if h <= 0.0 {
        return Err(CommandError::new(
            C,
            "altitude",
            format!("must be above home (> 0 m), got {h}"),
        ));
    }
    let p = here(run);
    let target = Vector3::new(p.x, p.y, state.home(run).z + h);
    let s = segment(run, C, target, None, state.settings.takeoff_speed)?;
    Ok((
        FlightMode::Takeoff {
            target: target.into(),
            yaw: s.yaw,
            arrival: s.arrival,
        },
        s.trajectory,
    ))
}
