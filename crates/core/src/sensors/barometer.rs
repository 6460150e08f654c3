//! The barometric altimeter.

use super::noise::NoiseSource;
use super::streams;

/// A barometer (the scenario's `[sensors.barometer]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarometerParams {
    /// White noise standard deviation of the altitude, m.
    pub noise_std: f64,
    /// Samples per second, Hz.
    pub rate: f64,
}

impl Default for BarometerParams {
    /// The TE MS5611-01BA03 datasheet gives a resolution of 0.012 mbar
    /// (≈ 0.10 m of altitude) at its highest oversampling; 50 Hz.
    fn default() -> Self {
        Self {
            noise_std: 0.1,
            rate: 50.0,
        }
    }
}

/// A barometer: `z_m = z + σ n`.
#[derive(Debug, Clone)]
pub struct Barometer {
    std: f64,
    noise: NoiseSource,
}

impl Barometer {
    /// Its noise drawn from `seed` on stream [`streams::BAROMETER_NOISE`].
    #[must_use]
    pub fn new(params: &BarometerParams, seed: u64) -> Self {
        Self {
            std: params.noise_std,
            noise: NoiseSource::new(seed, streams::BAROMETER_NOISE),
        }
    }

    /// One sample of the true altitude `z` (m).
    #[inline]
    pub fn measure(&mut self, z: f64) -> f64 {
        z + self.std * self.noise.normal()
    }
}
