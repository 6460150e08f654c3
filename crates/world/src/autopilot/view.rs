//! What watchers see of the autopilot ([`AutopilotView`]): arming, where
//! the vehicle stands (as PX4's land detector reports it), home, the
//! mission's progress, the failsafes, the thrust.

use quatcopter_core::sim::Run;
use serde::Serialize;

use crate::autopilot::mode::{FlightMode, LandPhase, LandedState, MissionPhase, ReturnPhase};
use crate::autopilot::plan::MissionView;
use crate::autopilot::settings::AutopilotSettings;
use crate::autopilot::state::{AutopilotState, has_ground};
use crate::command::MissionItem;

/// What the vehicle sees of its automatic flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AutopilotView {
    /// Whether the rotors get voltage.
    pub armed: bool,
    /// Where it stands.
    pub landed: LandedState,
    /// Home, m, inertial: where it was armed on the ground (or started).
    pub home_i: [f64; 3],
    /// The mission.
    pub mission: MissionView,
    /// Offboard setpoints that lapsed (the vehicle then held), counted.
    pub setpoint_failsafes: u64,
    /// Whether the scenario has a ground (the plane z = 0).
    pub ground: bool,
    /// The collective thrust at full voltage, × m g.
    pub max_thrust_to_weight: f64,
    /// The collective thrust now, × m g.
    pub thrust_to_weight: f64,
    /// The settings.
    #[serde(skip)]
    pub settings: AutopilotSettings,
    /// The virtual sensors' latest readings, when the scenario has
    /// `[sensors]`.
    #[serde(skip)]
    pub readings: Option<quatcopter_core::sim::Readings>,
}

/// Where the vehicle stands in `mode`.
pub(crate) fn landed_state(state: &AutopilotState, mode: &FlightMode) -> LandedState {
    match mode {
        FlightMode::Ground { .. } => LandedState::OnGround,
        FlightMode::Takeoff { .. }
        | FlightMode::Mission {
            phase: MissionPhase::Climb,
            ..
        } => LandedState::TakingOff,
        FlightMode::Land {
            phase: LandPhase::Descend,
            ..
        }
        | FlightMode::Return {
            phase: ReturnPhase::Descend,
            ..
        }
        | FlightMode::Mission {
            phase:
                MissionPhase::Land(LandPhase::Descend) | MissionPhase::Return(ReturnPhase::Descend),
            ..
        } => LandedState::Landing,
        FlightMode::Mission {
            current,
            phase: MissionPhase::Fly,
            ..
        } if matches!(
            state.mission.items.get(*current),
            Some(MissionItem::Takeoff { .. })
        ) =>
        {
            LandedState::TakingOff
        }
        _ if state.ground_since.is_some() => LandedState::OnGround,
        _ => LandedState::InAir,
    }
}

/// The view of `state` flying `mode` on `run`.
pub(crate) fn view(state: &AutopilotState, run: &Run, mode: &FlightMode) -> AutopilotView {
    let vehicle = run.simulation().vehicle();
    let weight = vehicle.mass() * run.simulation().environment().gravity();
    let rotors = vehicle.rotors();
    let max = 4.0 * rotors.thrust_coefficient() * vehicle.motor().max_speed().powi(2);
    let now = rotors.wrench(&run.state().rotor_speeds).thrust;
    AutopilotView {
        armed: state.armed,
        landed: landed_state(state, mode),
        home_i: state.home(run).into(),
        mission: state.mission.view(),
        setpoint_failsafes: state.failsafes,
        ground: has_ground(run),
        max_thrust_to_weight: max / weight,
        thrust_to_weight: now / weight,
        settings: state.settings,
        readings: run.sensing().map(|s| *s.readings()),
    }
}
