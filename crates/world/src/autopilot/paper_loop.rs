//! The paper's loop flown from where the vehicle is
//! (`scenarios/paper-loop.toml`): roll −π/9 for 1 s at 1.6 m g, a full turn
//! about body x in 1 s at m g, then hold at the recovery offset.

use core::f64::consts::PI;

use nalgebra::{Rotation3, Vector3};
use quatcopter_core::sim::{Controller, Run};
use quatcopter_core::trajectory::{LoopManeuver, Trajectory};

use crate::autopilot::mode::{FlightMode, Transition};
use crate::autopilot::path::{heading, hold_at};
use crate::autopilot::state::{AutopilotState, has_ground};
use crate::error::CommandError;

/// The paper's loop (`scenarios/paper-loop.toml`): approach roll, rad.
pub const LOOP_APPROACH_ROLL: f64 = -PI / 9.0;
/// Approach time `T1` and turn end `T2` after the start, s.
pub const LOOP_TIMES: (f64, f64) = (1.0, 2.0);
/// Thrust during the approach and the turn, × m g.
pub const LOOP_THRUST: (f64, f64) = (1.6, 1.0);
/// Where the loop recovers, from its start, in the heading frame (x
/// ahead, y left, z up), m.
pub const LOOP_RECOVERY: [f64; 3] = [0.0, 14.0, 2.0];
/// The loop needs this much height above a ground, m.
pub const LOOP_MIN_HEIGHT: f64 = 3.0;

/// The paper's loop from here ([`LOOP_TIMES`], [`LOOP_THRUST`],
/// [`LOOP_RECOVERY`] turned to the heading).
///
/// # Errors
/// Disarmed; refused when the controller is a scheme (its wiring decides
/// which references it flies) or when a ground is less than
/// [`LOOP_MIN_HEIGHT`] below.
pub(crate) fn start(
    state: &AutopilotState,
    run: &Run,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "loop";
    state.check_armed(C)?;
    if let Controller::Scheme(_) = run.simulation().controller() {
        return Err(CommandError::refused(
            C,
            "the scenario flies a scheme, whose wiring decides which references it flies; the loop needs the preset cascade's attitude stage",
        ));
    }
    let p = run.state().position_i;
    if has_ground(run) && p.z < LOOP_MIN_HEIGHT {
        return Err(CommandError::refused(
            C,
            format!(
                "the loop needs {LOOP_MIN_HEIGHT} m of height above the ground; the vehicle is at z = {:.2} m",
                p.z
            ),
        ));
    }
    let yaw = heading(run.state());
    let t0 = run.time();
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let recovery = p + turn * Vector3::from(LOOP_RECOVERY);
    let maneuver = LoopManeuver::new(
        LOOP_APPROACH_ROLL,
        t0 + LOOP_TIMES.0,
        LOOP_THRUST.0,
        t0 + LOOP_TIMES.1,
        LOOP_THRUST.1,
        recovery,
        yaw,
    )
    .map_err(|e| CommandError::refused(C, e.reason))?;
    Ok((
        FlightMode::Loop {
            start: t0,
            turn_end: t0 + LOOP_TIMES.1,
            recovery: recovery.into(),
        },
        Trajectory::Loop(maneuver),
    ))
}

/// The turn is over: hold at the recovery point.
pub(crate) fn update(run: &Run, turn_end: f64, recovery: [f64; 3]) -> Transition {
    if run.time() > turn_end {
        let yaw = run
            .reference()
            .yaw()
            .unwrap_or_else(|| heading(run.state()));
        let (mode, trajectory) = hold_at(recovery.into(), yaw);
        Transition::Go(mode, trajectory)
    } else {
        Transition::Stay
    }
}
