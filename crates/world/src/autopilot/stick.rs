//! Velocity: a pilot's stick or an offboard velocity — a velocity and a yaw
//! rate flown through eq. (9)'s velocity term, refreshed each tick (the yaw
//! turns), until it lapses into hold after its timeout of simulated time.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{Reference, Trajectory};

use crate::autopilot::mode::{FlightMode, Stick, Transition};
use crate::autopilot::path::yaw_now;
use crate::autopilot::state::AutopilotState;
use crate::command::StickFrame;
use crate::error::{
    CommandError, MAX_STICK_SPEED, MAX_TIMEOUT, MAX_YAW_RATE, check_positive, check_range,
    check_vector,
};

/// A stick lapses after this long without a new one unless it says, s.
pub const DEFAULT_STICK_TIMEOUT: f64 = 1.0;

/// Fly `velocity` (in `frame`) and `yaw_rate` from now, starting at the
/// yaw flown now (a stick that keeps coming keeps its yaw going without a
/// jump), until `timeout` s pass without another.
///
/// # Errors
/// Disarmed, a component beyond [`MAX_STICK_SPEED`], a yaw rate beyond
/// [`MAX_YAW_RATE`], a timeout outside (0, [`MAX_TIMEOUT`]].
pub(crate) fn velocity(
    state: &AutopilotState,
    run: &Run,
    mode: &FlightMode,
    velocity: [f64; 3],
    frame: StickFrame,
    yaw_rate: f64,
    timeout: Option<f64>,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "velocity";
    state.check_armed(C)?;
    let v: Vector3<f64> = check_vector(C, "velocity", velocity, MAX_STICK_SPEED)?;
    let yaw_rate = check_range(C, "yaw_rate", yaw_rate, -MAX_YAW_RATE, MAX_YAW_RATE)?;
    let timeout = match timeout {
        Some(t) => check_positive(C, "timeout", t, MAX_TIMEOUT, "s")?,
        None => DEFAULT_STICK_TIMEOUT,
    };
    let t = run.time();
    let yaw0 = match (mode, run.reference()) {
        (FlightMode::Velocity { .. }, Reference::Velocity(r)) => r.yaw,
        _ => yaw_now(run),
    };
    let stick = Stick {
        velocity: v,
        frame,
        yaw_rate,
        start: t,
        yaw0,
    };
    Ok((
        FlightMode::Velocity {
            velocity,
            frame,
            yaw_rate,
            until: t + timeout,
            stick,
        },
        Trajectory::Setpoint(stick.reference(t)),
    ))
}

/// Lapsed: hold; else the stick's setpoint at this tick.
pub(crate) fn update(run: &Run, until: f64, stick: &Stick) -> Transition {
    let t = run.time();
    if t >= until {
        Transition::Hold
    } else {
        Transition::Refresh(Trajectory::Setpoint(stick.reference(t)))
    }
}
