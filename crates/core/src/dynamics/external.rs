//! The plant derivative with the world's loads: wind, aerodynamics and
//! external disturbances added to eqs. (3)–(6).

use nalgebra::Vector3;

use super::aero::AeroLoads;
use super::derivative::{Input, derivative};
use super::state::{State, StateDot};
use crate::environment::{Environment, Loads};
use crate::vehicle::Vehicle;

/// What the world applies over one step, held over it (as the voltages are).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Exogenous {
    /// Wind velocity at the vehicle, m/s, inertial.
    pub wind_i: Vector3<f64>,
    /// External disturbances, by frame (a body-frame force turns with the
    /// vehicle within the step).
    pub loads: Loads,
}

/// `ẋ = f(x, u, e)`: [`derivative`] plus the vehicle's aerodynamic wrench
/// ([`Aero`](super::Aero), on the air velocity `v − w`) and the external
/// loads, added to eq. (4) as `m r̈ += F_i` and to eq. (5) as `I ω̇ += τ_b`.
/// Without aerodynamics the wind moves nothing (the paper's plant has no
/// air-relative term).
#[must_use]
#[inline]
pub fn derivative_with(
    state: &State,
    input: &Input,
    vehicle: &Vehicle,
    environment: &Environment,
    exogenous: &Exogenous,
) -> StateDot {
    let mut d = derivative(state, input, vehicle, environment);
    let q = &state.attitude_ib;
    let (mut force_i, mut torque_b) = exogenous.loads.resolved(q);
    if let Some(aero) = vehicle.aero() {
        let air_b = q.inverse_transform_vector(&(state.velocity_i - exogenous.wind_i));
        let (f_b, t_b) = aero.wrench_b(state, &air_b, &d.rotor_accelerations, vehicle.rotors());
        force_i += q * f_b;
        torque_b += t_b;
    }
    d.acceleration_i += force_i / vehicle.mass();
    d.angular_acceleration_b += torque_b.component_mul(vehicle.inverse_inertia());
    d
}
