//! Return to launch: climb to the `return_altitude` setting above home
//! when lower (at up to `climb_speed`), fly over home at up to
//! `cruise_speed`, then land there (the landing's descent, `land.rs`).
//! Each phase is one segment.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::Trajectory;

use crate::autopilot::land;
use crate::autopilot::mode::{FlightMode, LandPhase, ReturnPhase, Transition};
use crate::autopilot::path::{Leg, here, segment};
use crate::autopilot::state::AutopilotState;
use crate::error::CommandError;

/// A return's climb or cruise counts as done this close, m.
pub const RETURN_TOLERANCE: f64 = 0.05;

/// Return home: climb, cruise, land.
///
/// # Errors
/// Disarmed, or landed.
pub(crate) fn return_to_launch(
    state: &AutopilotState,
    run: &Run,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "return_to_launch";
    state.check_armed(C)?;
    if state.landed(run) {
        return Err(CommandError::refused(C, "the vehicle is landed"));
    }
    let (phase, s) = first_phase(state, run, ReturnPhase::Climb)?;
    Ok((
        FlightMode::Return {
            phase,
            until: s.arrival,
        },
        s.trajectory,
    ))
}

/// The first phase of a return from `phase` on that is left to fly, and
/// its segment.
pub(crate) fn first_phase(
    state: &AutopilotState,
    run: &Run,
    phase: ReturnPhase,
) -> Result<(ReturnPhase, Leg), CommandError> {
    const C: &str = "return_to_launch";
    let p = here(run);
    let home = state.home(run);
    let top = home.z + state.settings.return_altitude;
    let over_home = Vector3::new(home.x, home.y, p.z);
    if phase == ReturnPhase::Climb && p.z < top - RETURN_TOLERANCE {
        let s = segment(
            run,
            C,
            Vector3::new(p.x, p.y, top),
            None,
            state.settings.climb_speed,
        )?;
        return Ok((ReturnPhase::Climb, s));
    }
    if phase != ReturnPhase::Descend && (p - over_home).xy().norm() > RETURN_TOLERANCE {
        let s = segment(run, C, over_home, None, state.settings.cruise_speed)?;
        return Ok((ReturnPhase::Cruise, s));
    }
    Ok((ReturnPhase::Descend, land::descend(state, run)?))
}

/// A return's next step: the climb or cruise done, the next phase; the
/// descent as a landing's. `mode` makes the mode of a phase (a return's or
/// a mission's).
pub(crate) fn update(
    state: &mut AutopilotState,
    run: &Run,
    phase: ReturnPhase,
    until: f64,
    mode: impl Fn(ReturnPhase, f64) -> FlightMode,
) -> Result<Transition, CommandError> {
    match phase {
        ReturnPhase::Descend => land::update(state, run, LandPhase::Descend, until, |_, u| {
            mode(ReturnPhase::Descend, u)
        }),
        _ if run.time() >= until => {
            let next = match phase {
                ReturnPhase::Climb => ReturnPhase::Cruise,
                _ => ReturnPhase::Descend,
            };
            let (p, s) = first_phase(state, run, next)?;
            Ok(Transition::Go(mode(p, s.arrival), s.trajectory))
        }
        _ => Ok(Transition::Stay),
    }
}
