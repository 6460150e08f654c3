//! The plant derivative: Newton–Euler with quaternion kinematics and DC motors.

use nalgebra::{Quaternion, Vector3, Vector4};

use super::state::{State, StateDot};
use crate::environment::Environment;
use crate::vehicle::Vehicle;

/// What drives the plant over one step: the four normalised motor voltages
/// `U1..U4 ∈ [0, 1]`, held constant over the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// `U1..U4`, normalised (1 = the voltage that spins the unloaded motor at
    /// `Ω_idle`).
    pub voltages: Vector4<f64>,
}

/// `ẋ = f(x, u)`: the paper's eqs. (3)–(6) as `DESIGN.md` corrects them.
///
/// - eq. (3): `F, τ` from the rotor speeds;
/// - eq. (4): `m r̈ = R(q)(0, 0, F) + m(0, 0, −g)`;
/// - eq. (5): `I ω̇ = −ω × Iω + τ` (the paper prints `α̈` for `ω̇`);
/// - kinematics `q̇ = ½ q ⊗ (0, ω)` (the paper's `ȧ = ω` holds only about a
///   fixed axis);
/// - eq. (6): `t_c Ω̇ = Ω_idle U − Ω`.
#[must_use]
#[inline]
pub fn derivative(
    state: &State,
    input: &Input,
    vehicle: &Vehicle,
    environment: &Environment,
) -> StateDot {
    let wrench = vehicle.rotors().wrench(&state.rotor_speeds);
    let q = &state.attitude_ib;
    let thrust_i = q * Vector3::new(0.0, 0.0, wrench.thrust);
    let acceleration_i = thrust_i / vehicle.mass() - Vector3::new(0.0, 0.0, environment.gravity());

    let w = &state.rates_b;
    let inertia = vehicle.inertia();
    let momentum_b = inertia.component_mul(w);
    let angular_acceleration_b =
        (wrench.torque_b - w.cross(&momentum_b)).component_mul(vehicle.inverse_inertia());

    let attitude_dot = q.quaternion() * Quaternion::from_parts(0.0, *w) * 0.5;

    let motor = vehicle.motor();
    let rotor_accelerations =
        Vector4::from_fn(|i, _| motor.acceleration(input.voltages[i], state.rotor_speeds[i]));

    StateDot {
        velocity_i: state.velocity_i,
        acceleration_i,
        attitude_dot,
        angular_acceleration_b,
        rotor_accelerations,
    }
}
