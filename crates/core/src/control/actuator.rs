//! Actuator control, the paper's eq. (13).

use nalgebra::Vector4;

use crate::math::Real;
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
    motor_voltages(
        motor.time_constant() * motor_gain,
        1.0 / motor.idle_speed(),
        speeds,
        speeds_d,
    )
}

/// Eq. (13) over any scalar, from `t_c k_m` and `1/Ω_idle`.
#[must_use]
#[inline(always)]
pub(crate) fn motor_voltages<T: Real>(
    tk: T,
    inverse_idle: T,
    speeds: &Vector4<T>,
    speeds_d: &Vector4<T>,
) -> Vector4<T> {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    crate::math::real::matrix(|i, _| {
        (((one - tk) * speeds[i] + tk * speeds_d[i]) * inverse_idle).clamp(zero, one)
    })
}
