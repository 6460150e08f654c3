//! On the ground: arming, disarming, idling. A disarmed vehicle's rotors
//! get no voltage (the world multiplies the rotors' health by 0); arming
//! spins them at idle ([`IDLE_THRUST`]) on the ground, and home moves there.
//! Disarming in the air is refused unless forced. After a landing the
//! vehicle disarms once the `disarm_after_landing` setting has passed.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{RatesPoint, Reference, Trajectory};

use crate::autopilot::mode::{FlightMode, Transition};
use crate::autopilot::path::heading;
use crate::autopilot::state::{AutopilotState, touching};
use crate::error::CommandError;

/// Collective thrust of an armed vehicle idling on the ground, × m g.
pub const IDLE_THRUST: f64 = 0.05;

/// Idling (armed) or standing (disarmed) on the ground where the vehicle
/// is.
pub(crate) fn idle(run: &Run) -> (FlightMode, Trajectory) {
    (
        FlightMode::Ground {
            position: run.state().position_i.into(),
            yaw: heading(run.state()),
        },
        Trajectory::Setpoint(Reference::Rates(RatesPoint {
            rates_b: Vector3::zeros(),
            thrust_to_weight: IDLE_THRUST,
        })),
    )
}

/// Arms (on the ground: idle there, home moves here).
pub(crate) fn arm(
    state: &mut AutopilotState,
    run: &Run,
) -> Result<Option<(FlightMode, Trajectory)>, CommandError> {
    if run.has_ended() {
        return Err(CommandError::ended("arm"));
    }
    if state.armed {
        return Ok(None);
    }
    state.armed = true;
    state.landed_at = None;
    if touching(run) {
        state.home = Some(run.state().position_i);
        return Ok(Some(idle(run)));
    }
    Ok(None)
}

/// Disarms: refused in the air unless `force`.
pub(crate) fn disarm(
    state: &mut AutopilotState,
    run: &Run,
    force: bool,
) -> Result<Option<(FlightMode, Trajectory)>, CommandError> {
    if !state.armed {
        return Ok(None);
    }
    let on_ground = touching(run);
    if !on_ground && !force {
        let s = run.state();
        return Err(CommandError::refused(
            "disarm",
            format!(
                "the vehicle is not landed (z = {:.2} m, speed {:.2} m/s): land first, or force",
                s.position_i.z,
                s.velocity_i.norm()
            ),
        ));
    }
    state.armed = false;
    Ok(on_ground.then(|| idle(run)))
}

/// The ground mode's update: the disarm after landing.
pub(crate) fn update(state: &mut AutopilotState, run: &Run) -> Transition {
    let after = state.settings.disarm_after_landing;
    if state.armed && after > 0.0 && state.landed_at.is_some_and(|l| run.time() - l >= after) {
        state.armed = false;
        state.landed_at = None;
    }
    Transition::Stay
}
