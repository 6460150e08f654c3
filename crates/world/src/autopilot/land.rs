//! Land: (fly over the landing point, then) straight down at up to the
//! `land_speed` setting to [`LANDING_DEPTH`] below the ground, so that once
//! down the position loop asks for less than the weight and the vehicle
//! stays pressed on it. Over once the land detector has seen the vehicle on
//! the ground for its time; it then idles. The descent and its end are the
//! return's and the mission's too.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::Trajectory;

use crate::autopilot::ground;
use crate::autopilot::mode::{FlightMode, LandPhase, Transition};
use crate::autopilot::path::{Leg, here, segment};
use crate::autopilot::state::{AutopilotState, has_ground};
use crate::error::{CommandError, MAX_DISTANCE, check_vector};

/// A landing aims this far below the ground, m.
pub const LANDING_DEPTH: f64 = 0.1;

/// Land at `at` (x, y; default: here).
///
/// # Errors
/// Disarmed, a position not finite or too far.
pub(crate) fn land(
    state: &AutopilotState,
    run: &Run,
    at: Option<[f64; 2]>,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "land";
    state.check_armed(C)?;
    if state.landed(run) {
        return Ok(ground::idle(run));
    }
    let p = here(run);
    match at {
        Some([x, y]) => {
            check_vector(C, "position", [x, y, 0.0], MAX_DISTANCE)?;
            let s = segment(
                run,
                C,
                Vector3::new(x, y, p.z),
                None,
                state.settings.cruise_speed,
            )?;
            Ok((
                FlightMode::Land {
                    target: [x, y],
                    phase: LandPhase::Approach,
                    until: s.arrival,
                },
                s.trajectory,
            ))
        }
        None => {
            let s = descend(state, run)?;
            Ok((
                FlightMode::Land {
                    target: [p.x, p.y],
                    phase: LandPhase::Descend,
                    until: s.arrival,
                },
                s.trajectory,
            ))
        }
    }
}

/// The descent from here to the ground below (to z = 0 without one).
pub(crate) fn descend(state: &AutopilotState, run: &Run) -> Result<Leg, CommandError> {
    let p = here(run);
    let bottom = if has_ground(run) { -LANDING_DEPTH } else { 0.0 };
    segment(
        run,
        "land",
        Vector3::new(p.x, p.y, bottom),
        None,
        state.settings.land_speed,
    )
}

/// A landing's next step: the approach done, descend; landed, idle.
/// `mode` makes the mode of a phase (a landing's, a return's or a
/// mission's).
pub(crate) fn update(
    state: &mut AutopilotState,
    run: &Run,
    phase: LandPhase,
    until: f64,
    mode: impl Fn(LandPhase, f64) -> FlightMode,
) -> Result<Transition, CommandError> {
    match phase {
        LandPhase::Approach if run.time() >= until => {
            let s = descend(state, run)?;
            Ok(Transition::Go(
                mode(LandPhase::Descend, s.arrival),
                s.trajectory,
            ))
        }
        LandPhase::Descend if state.landed(run) => {
            state.landed_at = Some(run.time());
            let (m, t) = ground::idle(run);
            Ok(Transition::Go(m, t))
        }
        _ => Ok(Transition::Stay),
    }
}
