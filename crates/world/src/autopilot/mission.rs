//! The mission mode: each item in turn ([`MissionItem`]); from the ground
//! the vehicle first climbs to the take-off height (PX4's implicit
//! take-off). A waypoint is reached once its segment has arrived and the
//! vehicle is within its acceptance radius; it then holds `hold` s. Land
//! and return items fly the landing's and the return's phases (`land.rs`,
//! `rtl.rs`); after a landing the mission goes on when items are left.

use nalgebra::Vector3;
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{PathPoint, Reference, Trajectory};

use crate::autopilot::mode::{FlightMode, LandPhase, MissionPhase, ReturnPhase, Transition};
use crate::autopilot::path::{here, hold_at, segment, yaw_now};
use crate::autopilot::state::{AutopilotState, has_ground, touching};
use crate::autopilot::{ground, land, rtl};
use crate::command::{MissionItem, mission};
use crate::error::CommandError;

/// A take-off item is reached this close to its altitude, m.
pub const TAKEOFF_ACCEPTANCE: f64 = 0.5;

/// Replaces the mission (it starts again from its first item).
///
/// # Errors
/// An item that is wrong ([`mission::check`]).
pub(crate) fn set(
    state: &mut AutopilotState,
    run: &Run,
    items: Vec<MissionItem>,
) -> Result<(), CommandError> {
    mission::check(&items, has_ground(run))?;
    state.mission.items = items;
    state.mission.current = 0;
    state.mission.finished = false;
    Ok(())
}

/// Sets the item flown next (or now, when the mission is flown).
///
/// # Errors
/// An index past the mission's end.
pub(crate) fn set_current(state: &mut AutopilotState, index: usize) -> Result<(), CommandError> {
    let n = state.mission.items.len();
    if index >= n.max(1) {
        return Err(CommandError::new(
            "set_mission_current",
            "index",
            format!("must be below the mission's {n} items, got {index}"),
        ));
    }
    state.mission.current = index;
    state.mission.finished = false;
    Ok(())
}

/// Fly the mission from its current item (from the first when it has
/// finished).
///
/// # Errors
/// Disarmed, or no mission.
pub(crate) fn start(
    state: &mut AutopilotState,
    run: &Run,
) -> Result<(FlightMode, Trajectory), CommandError> {
    const C: &str = "start_mission";
    state.check_armed(C)?;
    if state.mission.items.is_empty() {
        return Err(CommandError::refused(
            C,
            "there is no mission: upload one first",
        ));
    }
    if state.mission.finished || state.mission.current >= state.mission.items.len() {
        state.mission.current = 0;
        state.mission.finished = false;
    }
    state.cruise = state.settings.cruise_speed;
    let current = state.mission.current;
    if touching(run) && !matches!(state.mission.items[current], MissionItem::Takeoff { .. }) {
        let p = run.state().position_i;
        let target = Vector3::new(
            p.x,
            p.y,
            state.home(run).z + state.settings.takeoff_altitude,
        );
        let s = segment(run, C, target, None, state.settings.takeoff_speed)?;
        return Ok((
            FlightMode::Mission {
                current,
                phase: MissionPhase::Climb,
                until: s.arrival,
            },
            s.trajectory,
        ));
    }
    match enter(state, run, current)? {
        Transition::Go(m, t) => Ok((m, t)),
        // Only change-speed items: nothing to fly.
        _ => Ok(hold_at(run.state().position_i, yaw_now(run))),
    }
}

/// Starts item `i` (the mission's current).
fn enter(state: &mut AutopilotState, run: &Run, i: usize) -> Result<Transition, CommandError> {
    const C: &str = "mission";
    state.mission.current = i;
    let Some(item) = state.mission.items.get(i).copied() else {
        return Ok(Transition::Hold);
    };
    let mode = |phase, until| FlightMode::Mission {
        current: i,
        phase,
        until,
    };
    let p = here(run);
    let fly = |s: crate::autopilot::path::Leg, phase| {
        Transition::Go(mode(phase, s.arrival), s.trajectory)
    };
    Ok(match item {
        MissionItem::Takeoff { altitude, yaw } => {
            let to = Vector3::new(p.x, p.y, altitude);
            fly(
                segment(run, C, to, yaw, state.settings.takeoff_speed)?,
                MissionPhase::Fly,
            )
        }
        MissionItem::Waypoint { position, yaw, .. } => fly(
            segment(run, C, position.into(), yaw, state.cruise)?,
            MissionPhase::Fly,
        ),
        MissionItem::LoiterTime { position, yaw, .. } => {
            let to = position.map_or(p, Vector3::from);
            fly(segment(run, C, to, yaw, state.cruise)?, MissionPhase::Fly)
        }
        MissionItem::Land { position, yaw } => {
            let [x, y] = position.unwrap_or([p.x, p.y]);
            fly(
                segment(run, C, Vector3::new(x, y, p.z), yaw, state.cruise)?,
                MissionPhase::Land(LandPhase::Approach),
            )
        }
        MissionItem::ReturnToLaunch => {
            let (phase, s) = rtl::first_phase(state, run, ReturnPhase::Climb)?;
            fly(s, MissionPhase::Return(phase))
        }
        MissionItem::ChangeSpeed { speed } => {
            state.cruise = speed;
            state.mission.reach(i);
            return enter(state, run, i + 1);
        }
        MissionItem::Delay { time } => {
            let yaw = yaw_now(run);
            Transition::Go(
                mode(MissionPhase::Wait, run.time() + time),
                Trajectory::Setpoint(Reference::Path(PathPoint::hold(p, yaw))),
            )
        }
    })
}

/// The mission's next step at item `current`, `phase`, `until`.
pub(crate) fn update(
    state: &mut AutopilotState,
    run: &Run,
    current: usize,
    phase: MissionPhase,
    until: f64,
) -> Result<Transition, CommandError> {
    let t = run.time();
    let Some(item) = state.mission.items.get(current).copied() else {
        return Ok(Transition::Hold);
    };
    let mode = |phase, until| FlightMode::Mission {
        current,
        phase,
        until,
    };
    match phase {
        MissionPhase::Climb if t >= until => enter(state, run, current),
        MissionPhase::Fly if t >= until => {
            if !arrived(state, run, item) {
                return Ok(Transition::Stay);
            }
            state.mission.reach(current);
            let wait = match item {
                MissionItem::Waypoint { hold, .. } => hold,
                MissionItem::LoiterTime { time, .. } => time,
                _ => 0.0,
            };
            if wait > 0.0 {
                Ok(Transition::Go(
                    mode(MissionPhase::Wait, t + wait),
                    run.simulation().trajectory().clone(),
                ))
            } else {
                next(state, run, current)
            }
        }
        MissionPhase::Wait if t >= until => {
            if let MissionItem::Delay { .. } = item {
                state.mission.reach(current);
            }
            next(state, run, current)
        }
        MissionPhase::Land(lp) => {
            let step = land::update(state, run, lp, until, |p, u| mode(MissionPhase::Land(p), u))?;
            after_phase(state, run, current, step)
        }
        MissionPhase::Return(rp) => {
            let step = rtl::update(state, run, rp, until, |p, u| {
                mode(MissionPhase::Return(p), u)
            })?;
            after_phase(state, run, current, step)
        }
        _ => Ok(Transition::Stay),
    }
}

/// Whether the vehicle is at `item`'s target (within its acceptance
/// radius; a take-off's in height), or the item has none.
fn arrived(state: &AutopilotState, run: &Run, item: MissionItem) -> bool {
    let p = run.state().position_i;
    match item {
        MissionItem::Takeoff { altitude, .. } => (p.z - altitude).abs() <= TAKEOFF_ACCEPTANCE,
        MissionItem::Waypoint {
            position,
            acceptance_radius,
            ..
        } => {
            let radius = acceptance_radius.unwrap_or(state.settings.acceptance_radius);
            (p - Vector3::from(position)).norm() <= radius
        }
        _ => true,
    }
}

/// A landing or return phase's step: once down, the item is reached.
fn after_phase(
    state: &mut AutopilotState,
    run: &Run,
    current: usize,
    step: Transition,
) -> Result<Transition, CommandError> {
    match step {
        Transition::Go(FlightMode::Ground { .. }, _) => {
            state.mission.reach(current);
            after_landing(state, run, current)
        }
        other => Ok(other),
    }
}

/// After item `i`: the next one, or the end (hold).
fn next(state: &mut AutopilotState, run: &Run, i: usize) -> Result<Transition, CommandError> {
    if i + 1 < state.mission.items.len() {
        enter(state, run, i + 1)
    } else {
        Ok(Transition::Hold)
    }
}

/// A mission's landing is over: go on when items are left, else idle.
fn after_landing(
    state: &mut AutopilotState,
    run: &Run,
    i: usize,
) -> Result<Transition, CommandError> {
    if i + 1 < state.mission.items.len() {
        state.landed_at = None;
        enter(state, run, i + 1)
    } else {
        let (m, t) = ground::idle(run);
        Ok(Transition::Go(m, t))
    }
}
