//! The rate gyroscope.

use nalgebra::Vector3;

use super::noise::{ImuNoise, NoiseSource};
use super::streams;

/// A three-axis rate gyroscope's datasheet figures (the scenario's
/// `[sensors.gyro]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroParams {
    /// Rate noise density `N_g` (Allan angle random walk), (rad/s)/√Hz.
    pub noise_density: f64,
    /// Bias random walk `K_g` (Allan rate random walk), (rad/s)/√s = rad/s²/√Hz.
    pub bias_random_walk: f64,
    /// Bias at `t = 0` (turn-on bias), rad/s, body frame.
    pub initial_bias: Vector3<f64>,
}

impl Default for GyroParams {
    /// `N_g` of the TDK InvenSense ICM-20602 datasheet (DS-000176, table 1:
    /// rate noise spectral density 0.004 °/s/√Hz = 6.98e-5 (rad/s)/√Hz);
    /// `K_g` = 1.94e-5 rad/s²/√Hz, the Kalibr-identified gyroscope random
    /// walk of the EuRoC MAV dataset's IMU (ADIS16448, `imu0/sensor.yaml`);
    /// no turn-on bias.
    fn default() -> Self {
        Self {
            noise_density: 0.004_f64.to_radians(),
            bias_random_walk: 1.9393e-5,
            initial_bias: Vector3::zeros(),
        }
    }
}

/// A gyroscope sampled at a fixed rate: `ω_m = ω_b + b_g + σ_d n`.
#[derive(Debug, Clone)]
pub struct Gyro {
    noise: ImuNoise,
}

impl Gyro {
    /// A gyroscope sampled at `rate` (Hz), its noise drawn from `seed` on
    /// streams [`streams::GYRO_NOISE`] and [`streams::GYRO_BIAS`].
    #[must_use]
    pub fn new(params: &GyroParams, rate: f64, seed: u64) -> Self {
        Self {
            noise: ImuNoise::new(
                params.noise_density,
                params.bias_random_walk,
                params.initial_bias,
                rate,
                NoiseSource::new(seed, streams::GYRO_NOISE),
                NoiseSource::new(seed, streams::GYRO_BIAS),
            ),
        }
    }

    /// One sample of the body rates `rates_b` [rad/s], body frame.
    #[inline]
    pub fn measure(&mut self, rates_b: &Vector3<f64>) -> Vector3<f64> {
        self.noise.corrupt(rates_b)
    }

    /// The error model (its current bias, its per-sample deviations).
    #[must_use]
    pub fn noise(&self) -> &ImuNoise {
        &self.noise
    }
}
