//! The magnetometer, as the heading it gives.

use nalgebra::UnitQuaternion;

use super::noise::NoiseSource;
use super::streams;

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
#[inline]
pub fn heading(attitude_ib: &UnitQuaternion<f64>) -> f64 {
    let q = attitude_ib.quaternion();
    let r11 = 1.0 - 2.0 * (q.j * q.j + q.k * q.k);
    let r21 = 2.0 * (q.i * q.j + q.w * q.k);
    r21.atan2(r11)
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

/// `a` wrapped to `(−π, π]`, rad.
///
/// ```
/// # use quatcopter_core::sensors::wrap_angle;
/// assert!((wrap_angle(3.0 * core::f64::consts::PI) - core::f64::consts::PI).abs() < 1e-12);
/// ```
#[must_use]
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI { w + TAU } else { w }
}
