//! The motors over one step: each rotor's steady speed and the rate it
//! approaches it at, from the motor commands (held over the step, as the
//! paper holds its voltages), the supply and the motor law.

use nalgebra::Vector4;

use super::plant::Plant;
use crate::math::real::{Mask, Real, select};
use crate::vehicle::curve_speed;

/// What drives the rotors over one step, per rotor: eq. (6)'s lag (or a
/// curve's) as `Ω̇ᵢ = (targetᵢ − Ωᵢ) · rateᵢ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive<T: Real = f64> {
    /// `Ω_ss,i`, rad/s: the speed the command holds in steady state.
    pub target: Vector4<T>,
    /// `1/τᵢ`, 1/s.
    pub rate: Vector4<T>,
}

impl<T: Real> Drive<T> {
    /// No command (the rotors run down).
    #[must_use]
    pub(crate) fn idle(plant: &Plant<T>) -> Self {
        let zero = T::splat(0.0);
        let f = plant.inverse_fall;
        Self {
            target: Vector4::new(zero, zero, zero, zero),
            rate: Vector4::new(f, f, f, f),
        }
    }
}

impl<T: Real> Plant<T> {
    /// [`Plant::drive`] for the paper's DC motors at their reference
    /// voltage: `Ω_ss = Ω_idle U`, rate `1/t_c`.
    #[must_use]
    #[inline(always)]
    pub(crate) fn drive_dc(&self, u: &Vector4<T>) -> Drive<T> {
        let r = self.inverse_rise;
        Drive {
            target: crate::math::real::matrix(|i, _| self.idle * u[i]),
            rate: Vector4::new(r, r, r, r),
        }
    }

    /// The rotors' steady speeds and rates at the commands `u ∈ [0, 1]`
    /// from the speeds `speeds` (rad/s), the motors seeing `supply = V/V_ref`
    /// of their reference voltage (`None`: all of it):
    ///
    /// - eq. (6): `Ω_ss = Ω_idle U (V/V_ref)`, rate `1/t_c`;
    /// - a thrust curve: `Ω_ss = √(s₀ + s₁u + s₂u²) (V/V_ref)`, rate
    ///   `1/τ_rise` where `Ω_ss > Ω` at the step's start, `1/τ_fall`
    ///   elsewhere (the exact lag never crosses its target within a step,
    ///   so the direction at the start holds over it).
    #[must_use]
    #[inline(always)]
    pub fn drive(&self, u: &Vector4<T>, speeds: &Vector4<T>, supply: Option<T>) -> Drive<T> {
        let dc = crate::math::real::matrix(|i, _| self.idle * u[i]);
        let mut target = if self.curve.any() {
            let curve = crate::math::real::matrix(|i, _| curve_speed(&self.squares, u[i]));
            select(self.curve, curve, dc)
        } else {
            dc
        };
        if let Some(r) = supply {
            target = crate::math::real::matrix(|i, _| target[i] * r);
        }
        let rise = self.inverse_rise;
        let mut rate = Vector4::new(rise, rise, rise, rise);
        if self.curve.any() {
            let rising = crate::math::real::matrix(|i, _| {
                T::select(target[i].gt(speeds[i]), rise, self.inverse_fall)
            });
            rate = select(self.curve, rising, rate);
        }
        Drive { target, rate }
    }
}
