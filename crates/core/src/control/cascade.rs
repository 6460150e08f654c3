//! The default cascade, composed from the blocks of the paper's Fig. 2.

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use super::{
    Allocation, AttitudeError, Gains, Mixer, acceleration_command, actuator_voltages,
    attitude_error, attitude_torque, thrust_tilt_attitude, velocity_command,
};
use crate::dynamics::State;
use crate::environment::Environment;
use crate::math::EulerZyx;
use crate::trajectory::Reference;
use crate::vehicle::{Motor, Vehicle, Wrench};

/// The settings of the cascade (the scenario's `[controller]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeConfig {
    /// `K_pt, K_vt` of eq. (9), 1/s², 1/s.
    pub position_gains: Gains,
    /// `K_pr, K_vr` of eq. (8), 1/s², 1/s.
    pub attitude_gains: Gains,
    /// `k_m` of eq. (13), 1/s.
    pub motor_gain: f64,
    /// How eq. (8) measures the attitude error.
    pub attitude_error: AttitudeError,
    /// Add `r̈_d` to eq. (9) (not in the paper).
    pub acceleration_feedforward: bool,
    /// What the mixer does at the rotor limits.
    pub allocation: Allocation,
}

impl CascadeConfig {
    /// The paper's gains: `K_pr = 100, K_vr = 20, K_pt = 0.2, K_vt = 0.75` on
    /// every axis, `k_m = 100` 1/s, geodesic error, no feedforward, clamping
    /// mixer.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            position_gains: Gains::uniform(0.2, 0.75),
            attitude_gains: Gains::uniform(100.0, 20.0),
            motor_gain: 100.0,
            attitude_error: AttitudeError::Geodesic,
            acceleration_feedforward: false,
            allocation: Allocation::Clamp,
        }
    }
}

/// Every signal of the cascade for one control step: the output
/// (`voltages`) and each intermediate stage, for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// `a` of eq. (9), m/s², inertial; `None` when an attitude schedule
    /// drives the vehicle.
    pub acceleration_d: Option<Vector3<f64>>,
    /// `F` of eq. (10) (or the schedule's thrust), N.
    pub thrust_d: f64,
    /// `(φ_d, θ_d, ψ_d)` of eqs. (11), (12) and the yaw reference; `None`
    /// when a schedule gives the attitude directly and it has no Euler form.
    pub euler_d: Option<EulerZyx>,
    /// `q_d`: eq. (7), or the schedule's attitude.
    pub attitude_d: UnitQuaternion<f64>,
    /// `ω_d`, rad/s, body frame.
    pub rates_d: Vector3<f64>,
    /// `e` of eq. (8), rad.
    pub attitude_error: Vector3<f64>,
    /// `τ` of eq. (8), N·m, body frame.
    pub torque_d: Vector3<f64>,
    /// `Ω_d,1..4` from the mixer, rad/s.
    pub rotor_speeds_d: Vector4<f64>,
    /// Whether the mixer had to limit the rotor speeds.
    pub saturated: bool,
    /// `U1..U4` of eq. (13), normalised.
    pub voltages: Vector4<f64>,
}

/// The paper's cascade for one vehicle: trajectory control (9), thrust and
/// tilt (10–12), desired quaternion (7), attitude control (8), mixer (3⁻¹),
/// actuator control (13).
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade {
    config: CascadeConfig,
    mass: f64,
    gravity: f64,
    inertia: Vector3<f64>,
    motor: Motor,
    mixer: Mixer,
}

impl Cascade {
    /// The cascade for `vehicle` in `environment`.
    #[must_use]
    pub fn new(config: CascadeConfig, vehicle: &Vehicle, environment: &Environment) -> Self {
        let motor = *vehicle.motor();
        Self {
            config,
            mass: vehicle.mass(),
            gravity: environment.gravity(),
            inertia: *vehicle.inertia(),
            motor,
            mixer: Mixer::new(*vehicle.rotors(), motor.max_speed(), config.allocation),
        }
    }

    /// The settings it was built with.
    #[must_use]
    pub fn config(&self) -> &CascadeConfig {
        &self.config
    }

    /// One control step: the voltages for `reference` from the sensed `state`.
    #[must_use]
    #[inline]
    pub fn compute(&self, reference: &Reference, state: &State) -> ControlOutput {
        let c = &self.config;
        let path = |a: Vector3<f64>, yaw: f64| {
            // Eqs. (10)–(12) and (7) with one sin_cos (the same as
            // `thrust_and_tilt` then `desired_attitude`, to rounding).
            let (tt, q_d) = thrust_tilt_attitude(&a, yaw, self.mass, self.gravity);
            let euler = EulerZyx {
                roll: tt.roll,
                pitch: tt.pitch,
                yaw,
            };
            (Some(a), tt.thrust, Some(euler), q_d, Vector3::zeros())
        };
        let (acceleration_d, thrust_d, euler_d, attitude_d, rates_d) = match reference {
            Reference::Path(p) => path(
                acceleration_command(
                    &c.position_gains,
                    &state.position_i,
                    &state.velocity_i,
                    p,
                    c.acceleration_feedforward,
                ),
                p.yaw,
            ),
            Reference::Velocity(v) => path(
                velocity_command(
                    &c.position_gains,
                    &state.velocity_i,
                    v,
                    c.acceleration_feedforward,
                ),
                v.yaw,
            ),
            Reference::Attitude(s) => {
                let thrust = s.thrust_to_weight * self.mass * self.gravity;
                (None, thrust, s.euler, s.attitude, s.rates_b)
            }
            Reference::Rates(r) => {
                // No attitude to hold: q_d is the attitude flown, e = 0.
                let thrust = r.thrust_to_weight * self.mass * self.gravity;
                (None, thrust, None, state.attitude_ib, r.rates_b)
            }
        };
        let error = match reference {
            Reference::Rates(_) => Vector3::zeros(),
            _ => attitude_error(c.attitude_error, &state.attitude_ib, &attitude_d),
        };
        let torque_d = attitude_torque(
            &c.attitude_gains,
            &self.inertia,
            &state.rates_b,
            &error,
            &rates_d,
        );
        let mixed = self.mixer.mix(&Wrench {
            thrust: thrust_d,
            torque_b: torque_d,
        });
        let voltages = actuator_voltages(
            &self.motor,
            c.motor_gain,
            &state.rotor_speeds,
            &mixed.rotor_speeds_d,
        );
        ControlOutput {
            acceleration_d,
            thrust_d,
            euler_d,
            attitude_d,
            rates_d,
            attitude_error: error,
            torque_d,
            rotor_speeds_d: mixed.rotor_speeds_d,
            saturated: mixed.saturated,
            voltages,
        }
    }
}

impl Default for ControlOutput {
    /// Nothing commanded: zero thrust, torque and voltages, level attitude.
    fn default() -> Self {
        use nalgebra::{UnitQuaternion, Vector3, Vector4};
        Self {
            acceleration_d: None,
            thrust_d: 0.0,
            euler_d: None,
            attitude_d: UnitQuaternion::identity(),
            rates_d: Vector3::zeros(),
            attitude_error: Vector3::zeros(),
            torque_d: Vector3::zeros(),
            rotor_speeds_d: Vector4::zeros(),
            saturated: false,
            voltages: Vector4::zeros(),
        }
    }
}
