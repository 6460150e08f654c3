//! Actuator control, the paper's eq. (13), inverting whichever motor the
//! vehicle has.

use nalgebra::{Vector3, Vector4};

use crate::math::Real;
use crate::math::lanes::lanes_fields;
use crate::math::real::{Mask, select};
use crate::vehicle::{Motor, curve_command};

/// Eq. (13): the commands under which each motor follows
/// `Ω̇ = k_m (Ω_d − Ω)` (within the command limits). `k_m` is the motor
/// loop gain, 1/s.
///
/// - The paper's DC motor (eq. 6, `t_c Ω̇ = Ω_idle U − Ω`):
///   `Uᵢ = ((1 − t_c k_m) Ωᵢ + t_c k_m Ω_d,i) / Ω_idle`, clamped to `[0, 1]`.
/// - A thrust curve (`τ Ω̇ = Ω_ss(u) − Ω`, `τ` its rise time constant when
///   `Ω_d > Ω`, its fall one otherwise): the steady speed to aim at is
///   `Ω* = (1 − τ k_m) Ω + τ k_m Ω_d`, and the command is the curve's
///   inverse there, `u = Ω_ss⁻¹(Ω*)` (the root of
///   `s₂u² + s₁u + s₀ = Ω*²`), clamped to `[0, 1]`.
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
    Actuator::new(motor, motor_gain).commands(speeds, speeds_d, None)
}

/// Eq. (13) for one motor law, over any scalar: `τ k_m` rising and falling
/// (`t_c k_m` both for eq. 6), `1/Ω_idle`, and where the motor is a curve,
/// its `s = a/k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Actuator<T: Real> {
    rise: T,
    fall: T,
    inverse_idle: T,
    curve: T::Mask,
    squares: Vector3<T>,
}

lanes_fields!(Actuator {
    rise,
    fall,
    inverse_idle,
    curve,
    squares
});

impl Actuator<f64> {
    /// Eq. (13) for `motor` with the loop gain `motor_gain` (1/s).
    pub(crate) fn new(motor: &Motor, motor_gain: f64) -> Self {
        Self {
            rise: motor.rise_time_constant() * motor_gain,
            fall: motor.fall_time_constant() * motor_gain,
            inverse_idle: 1.0 / motor.idle_speed(),
            curve: motor.thrust_curve().is_some(),
            squares: motor
                .thrust_curve()
                .map_or_else(Vector3::zeros, |c| Vector3::from(c.squares())),
        }
    }
}

impl<T: Real> Actuator<T> {
    /// The commands for the speeds `speeds_d` from `speeds` (rad/s), the
    /// motors seeing `supply = V/V_ref` of their reference voltage (`None`:
    /// all of it; a measured battery voltage is divided out, as PX4's
    /// thrust scaling by battery voltage does).
    #[must_use]
    #[inline(always)]
    pub(crate) fn commands(
        &self,
        speeds: &Vector4<T>,
        speeds_d: &Vector4<T>,
        supply: Option<T>,
    ) -> Vector4<T> {
        let (zero, one) = (T::splat(0.0), T::splat(1.0));
        let scale = supply.map(|r| one / r);
        let tk = self.rise;
        let mut dc: Vector4<T> = crate::math::real::matrix(|i, _| {
            ((one - tk) * speeds[i] + tk * speeds_d[i]) * self.inverse_idle
        });
        if let Some(s) = scale {
            dc = crate::math::real::matrix(|i, _| dc[i] * s);
        }
        let dc: Vector4<T> = crate::math::real::matrix(|i, _| dc[i].clamp(zero, one));
        if !self.curve.any() {
            return dc;
        }
        let curve = crate::math::real::matrix(|i, _| {
            let tk = T::select(speeds_d[i].gt(speeds[i]), self.rise, self.fall);
            let aim = (one - tk) * speeds[i] + tk * speeds_d[i];
            let aim = match scale {
                None => aim,
                Some(s) => aim * s,
            };
            curve_command(&self.squares, aim)
        });
        select(self.curve, curve, dc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::ThrustCurve;

    #[test]
    fn a_curve_motor_commanded_by_eq_13_follows_the_motor_loop() {
        // Ω̇ = (Ω_ss(u) − Ω)/τ with u from eq. (13) gives Ω̇ = k_m (Ω_d − Ω).
        let k = 2.27e-8;
        let curve = ThrustCurve::new([0.003_525, 0.014_373, 0.092_230], k, 0.0555, 0.2494).unwrap();
        let m = Motor::from_thrust_curve(curve);
        let km = 20.0;
        let a = Actuator::new(&m, km);
        for (w, wd) in [(1500.0, 1600.0), (1800.0, 1700.0), (1700.0, 1700.0)] {
            let u = a.commands(&Vector4::repeat(w), &Vector4::repeat(wd), None);
            let rate = m.acceleration(u[0], w);
            assert!(
                (rate - km * (wd - w)).abs() < 1e-6 * (km * (wd - w)).abs().max(1.0),
                "Ω = {w}, Ω_d = {wd}: Ω̇ = {rate}, k_m (Ω_d − Ω) = {}",
                km * (wd - w)
            );
        }
        // A sagging supply is divided out: at 90 % of the voltage the steady
        // speed of the command is 90 % of the curve's, so aim 1/0.9 higher.
        let u = a.commands(
            &Vector4::repeat(1700.0),
            &Vector4::repeat(1700.0),
            Some(0.9),
        );
        assert!((m.steady_speed(u[0]) * 0.9 - 1700.0).abs() < 1e-9);
    }
}
