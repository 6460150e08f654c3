//! The ESC model: a flight controller's motor command in [0, 1] → the
//! vehicle's normalised motor input (eq. 6's voltage `U`).
//!
//! **What the firmware outputs.** Betaflight's SITL runs the PWM motor
//! protocol (its default there, `motor_pwm_protocol = PWM`: the build has
//! no DShot driver, `pg/motor.c` 62–64): a motor value in µs between
//! `mincommand` (1000, disarmed) and `maxthrottle` (2000), idle at
//! `1000 + motor_idle/10` µs (`motor_idle` 550 → 1055 µs,
//! `drivers/pwm_output.c` 44–47). The SITL sends `(value − 1000) / 1000`
//! (`pwmWriteMotor` subtracts the idle pulse `mincommand`,
//! `pwmCompleteMotorUpdate` divides by 1000: `sitl.c` 567–612): 0 disarmed,
//! 0.055 at idle, 1 at full throttle.
//!
//! **What the motor takes.** quatcopter's motor (eq. 6, `t_c Ω̇ = Ω_idle U
//! − Ω`) is driven by `U ∈ [0, 1]`, the voltage as a fraction of the one at
//! which it spins at `Ω_idle` unloaded. This model is a plain **duty-cycle
//! ESC**: it applies the command as that fraction, `U = clamp(m, 0, 1)`,
//! so the steady speed is `Ω = Ω_idle m` and thrust grows as `m²` (the
//! curve Betaflight's `thrust_linear` setting exists to straighten). No
//! RPM governor, no dead band, no battery sag.
//!
//! **Which motor is which** is the firmware adapter's business (each
//! firmware numbers its motors its own way, [`crate::betaflight`]): the
//! ESC receives commands already in quatcopter's rotor order.
//!
//! ```
//! use quatcopter_betaflight::esc::Esc;
//! use nalgebra::Vector4;
//! let u = Esc::DUTY_CYCLE.inputs(&Vector4::new(0.055, 0.7, 1.3, -0.2));
//! assert_eq!(u, Vector4::new(0.055, 0.7, 1.0, 0.0));
//! ```

use nalgebra::Vector4;

/// How motor commands become motor inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Esc {
    /// `U = clamp(m, 0, 1)` (module docs).
    DutyCycle,
}

impl Esc {
    /// The duty-cycle ESC.
    pub const DUTY_CYCLE: Esc = Esc::DutyCycle;

    /// The motor inputs `U` of commands `m` (quatcopter's rotor order); a
    /// non-finite command gives 0 (the motor stops), never NaN.
    #[must_use]
    pub fn inputs(&self, m: &Vector4<f64>) -> Vector4<f64> {
        match self {
            Esc::DutyCycle => m.map(|v| {
                if v.is_finite() {
                    v.clamp(0.0, 1.0)
                } else {
                    0.0
                }
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_are_clamped_and_never_nan() {
        let u = Esc::DUTY_CYCLE.inputs(&Vector4::new(f64::NAN, f64::INFINITY, 0.5, 1.0));
        assert_eq!(u, Vector4::new(0.0, 0.0, 0.5, 1.0));
    }
}
