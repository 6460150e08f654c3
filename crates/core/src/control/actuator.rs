//! Actuator control, the paper's eq. (13).

use nalgebra::Vector4;

use crate::vehicle::Motor;

/// Eq. (13): `Ui = ((1 − t_c k_m) Ωi + t_c k_m Ω_d,i) / Ω_idle`, clamped to
/// `[0, 1]`, so that the motor of eq. (6) follows `Ω̇ = k_m (Ω_d − Ω)`
/// (within the voltage limits). `k_m` is the motor loop gain, 1/s.
///
/// ```
/// # use quatcopter_core::control::actuator_voltages;
/// # use quatcopter_core::vehicle::Motor;
/// # use nalgebra::Vector4;
/// let motor = Motor::from_time_constant(1000.0, 0.05).unwrap();
/// let speeds = Vector4::repeat(500.0);
/// let u = actuator_voltages(&motor, 100.0, &speeds, &speeds);
/// // At the set point the voltage just holds the speed: U = Ω/Ω_idle.
/// assert!((u[0] - 0.5).abs() < 1e-15);
/// ```
#[must_use]
#[inline]
pub fn actuator_voltages(
    motor: &Motor,
    motor_gain: f64,
    speeds: &Vector4<f64>,
    speeds_d: &Vector4<f64>,
) -> Vector4<f64> {
    let tk = motor.time_constant() * motor_gain;
    let inv_idle = 1.0 / motor.idle_speed();
    Vector4::from_fn(|i, _| {
        (((1.0 - tk) * speeds[i] + tk * speeds_d[i]) * inv_idle).clamp(0.0, 1.0)
    })
}
