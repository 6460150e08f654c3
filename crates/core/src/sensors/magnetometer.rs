//! The magnetometer, as the heading it gives.

use nalgebra::UnitQuaternion;

use super::noise::NoiseSource;
use super::streams;
use crate::math::real::Real;
use crate::math::trig::atan2;
use crate::math::vector::parts;

/// A compass heading (the scenario's `[sensors.magnetometer]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetometerParams {
    /// White noise standard deviation of the heading, rad.
    pub heading_std: f64,
    /// Samples per second, Hz.
    pub rate: f64,
}

impl Default for MagnetometerParams {
    /// 0.03 rad (1.7°): the 1–2° heading accuracy that tilt-compensated
    /// MEMS compasses (Honeywell HMC5883L application notes) quote; 50 Hz.
    fn default() -> Self {
        Self {
            heading_std: 0.03,
            rate: 50.0,
        }
    }
}

/// Heading: the ZYX yaw of `q`, `ψ = atan2(R₂₁, R₁₁)`, rad in `(−π, π]`
/// (the direction of the body x axis projected on the horizontal plane).
#[must_use]
#[inline(always)]
pub fn heading<T: Real>(attitude_ib: &UnitQuaternion<T>) -> T {
    let (w, x, y, z) = parts(attitude_ib.as_ref());
    let two = T::splat(2.0);
    let r11 = T::splat(1.0) - two * (y * y + z * z);
    let r21 = two * (x * y + w * z);
    atan2(r21, r11)
}

/// A compass: `ψ_m = ψ + σ n`, wrapped to `(−π, π]`.
#[derive(Debug, Clone)]
pub struct Magnetometer {
    std: f64,
    noise: NoiseSource,
}

impl Magnetometer {
    /// Its noise drawn from `seed` on stream [`streams::MAGNETOMETER_NOISE`].
    #[must_use]
    pub fn new(params: &MagnetometerParams, seed: u64) -> Self {
        Self {
            std: params.heading_std,
            noise: NoiseSource::new(seed, streams::MAGNETOMETER_NOISE),
        }
    }

    /// One heading sample of the true attitude.
    #[inline]
    pub fn measure(&mut self, attitude_ib: &UnitQuaternion<f64>) -> f64 {
        wrap_angle(heading(attitude_ib) + self.std * self.noise.normal())
    }
}

/// `a` wrapped to `(−π, π]`, rad: `a − 2π ⌊(a + π)/2π⌋`, moved up by
/// `2π` when rounding leaves it at or below `−π`.
///
/// ```
/// # use quatcopter_core::sensors::wrap_angle;
/// use core::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
/// assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
/// assert_eq!(wrap_angle(0.5), 0.5);
/// ```
#[must_use]
#[inline(always)]
pub fn wrap_angle<T: Real>(a: T) -> T {
    use core::f64::consts::{PI, TAU};
    let (pi, tau) = (T::splat(PI), T::splat(TAU));
    let turns = ((a + pi) / tau).floor();
    let w = a - turns * tau;
    T::select(w.le(-pi), w + tau, T::select(w.gt(pi), w - tau, w))
}
