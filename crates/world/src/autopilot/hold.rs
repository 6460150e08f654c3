//! Hold: the position and yaw the vehicle has now (on the ground: idle
//! there), or the point a segment arrived at. What every mode falls back to
//! when it is done or lapses.

use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::Trajectory;

use crate::autopilot::ground;
use crate::autopilot::mode::{FlightMode, Transition};
use crate::autopilot::path::{hold_at, yaw_now};
use crate::autopilot::state::AutopilotState;

/// Holding where the vehicle is, at the yaw flown now; idling when landed.
pub(crate) fn hold(state: &AutopilotState, run: &Run) -> (FlightMode, Trajectory) {
    if state.landed(run) {
        ground::idle(run)
    } else {
        hold_at(run.state().position_i, yaw_now(run))
    }
}

/// A segment's mode (a go-to, a take-off) once it has arrived: hold at its
/// target.
pub(crate) fn on_arrival(run: &Run, target: [f64; 3], yaw: f64, arrival: f64) -> Transition {
    if run.time() >= arrival {
        let (mode, trajectory) = hold_at(target.into(), yaw);
        Transition::Go(mode, trajectory)
    } else {
        Transition::Stay
    }
}
