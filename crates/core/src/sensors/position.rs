//! The position sensor: GNSS-like or motion capture.

use nalgebra::Vector3;

use super::noise::NoiseSource;
use super::streams;

/// Position fixes (the scenario's `[sensors.position]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionParams {
    /// White noise standard deviation per inertial axis, m.
    pub noise_std: Vector3<f64>,
    /// Fixes per second, Hz.
    pub rate: f64,
    /// Time from measuring a fix to its reaching the estimator, s (a whole
    /// number of physics steps).
    pub latency: f64,
}

impl Default for PositionParams {
    /// An RTK GNSS fix: the u-blox ZED-F9P specifies 0.01 m + 1 ppm CEP
    /// horizontally (σ = CEP/1.177 ≈ 0.01 m per axis) and about twice that
    /// vertically; 10 Hz; no latency (a motion-capture system such as Vicon
    /// is sub-millimetre at 100 Hz and more).
    fn default() -> Self {
        Self {
            noise_std: Vector3::new(0.01, 0.01, 0.02),
            rate: 10.0,
            latency: 0.0,
        }
    }
}

/// A position sensor: `r_m = r_i + σ ∘ n` per axis.
#[derive(Debug, Clone)]
pub struct PositionSensor {
    std: Vector3<f64>,
    noise: NoiseSource,
}

impl PositionSensor {
    /// Its noise drawn from `seed` on stream [`streams::POSITION_NOISE`].
    #[must_use]
    pub fn new(params: &PositionParams, seed: u64) -> Self {
        Self {
            std: params.noise_std,
            noise: NoiseSource::new(seed, streams::POSITION_NOISE),
        }
    }

    /// One fix of the true position `position_i` [m, inertial].
    #[inline]
    pub fn measure(&mut self, position_i: &Vector3<f64>) -> Vector3<f64> {
        position_i + self.noise.normal3().component_mul(&self.std)
    }
}
