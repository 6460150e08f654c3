//! The accelerometer: specific force in the body frame.

use nalgebra::{UnitQuaternion, Vector3};

use super::noise::{ImuNoise, NoiseSource};
use super::streams;

/// A three-axis accelerometer's datasheet figures (the scenario's
/// `[sensors.accelerometer]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerometerParams {
    /// Noise density `N_a` (Allan velocity random walk), (m/s²)/√Hz.
    pub noise_density: f64,
    /// Bias random walk `K_a`, (m/s²)/√s = m/s³/√Hz.
    pub bias_random_walk: f64,
    /// Bias at `t = 0`, m/s², body frame.
    pub initial_bias: Vector3<f64>,
}

impl Default for AccelerometerParams {
    /// `N_a` of the TDK InvenSense ICM-20602 datasheet (DS-000176, table 2:
    /// noise power spectral density 100 µg/√Hz = 9.81e-4 (m/s²)/√Hz);
    /// `K_a` = 3.0e-3 m/s³/√Hz, the accelerometer random walk of the EuRoC MAV
    /// dataset's IMU (ADIS16448, `imu0/sensor.yaml`); no turn-on bias.
    fn default() -> Self {
        Self {
            noise_density: 100e-6 * 9.81,
            bias_random_walk: 3.0e-3,
            initial_bias: Vector3::zeros(),
        }
    }
}

/// The specific force an ideal accelerometer reads, body frame, m/s²:
/// `f_b = Rᵀ (a_i − g_i)` with `g_i = (0, 0, −g)`, `a_i` the true
/// acceleration of the centre of mass (inertial frame, m/s²) and
/// `R = R(q_ib)`. At rest and level it reads `(0, 0, +g)`; in free fall, 0.
///
/// ```
/// # use quatcopter_core::sensors::specific_force_b;
/// # use nalgebra::{UnitQuaternion, Vector3};
/// let f = specific_force_b(&UnitQuaternion::identity(), &Vector3::zeros(), 9.81);
/// assert_eq!(f, Vector3::new(0.0, 0.0, 9.81));
/// ```
#[must_use]
#[inline]
pub fn specific_force_b(
    attitude_ib: &UnitQuaternion<f64>,
    acceleration_i: &Vector3<f64>,
    gravity: f64,
) -> Vector3<f64> {
    attitude_ib.inverse_transform_vector(&(acceleration_i + Vector3::new(0.0, 0.0, gravity)))
}

/// An accelerometer sampled at a fixed rate: `f_m = f_b + b_a + σ_d n`.
#[derive(Debug, Clone)]
pub struct Accelerometer {
    noise: ImuNoise,
}

impl Accelerometer {
    /// An accelerometer sampled at `rate` (Hz), its noise drawn from `seed`
    /// on streams [`streams::ACCELEROMETER_NOISE`] and
    /// [`streams::ACCELEROMETER_BIAS`].
    #[must_use]
    pub fn new(params: &AccelerometerParams, rate: f64, seed: u64) -> Self {
        Self {
            noise: ImuNoise::new(
                params.noise_density,
                params.bias_random_walk,
                params.initial_bias,
                rate,
                NoiseSource::new(seed, streams::ACCELEROMETER_NOISE),
                NoiseSource::new(seed, streams::ACCELEROMETER_BIAS),
            ),
        }
    }

    /// One sample, given the attitude, the true acceleration `a_i` [m/s²,
    /// inertial] (the plant derivative's, so it carries every force the plant
    /// has) and `g` [m/s²].
    #[inline]
    pub fn measure(
        &mut self,
        attitude_ib: &UnitQuaternion<f64>,
        acceleration_i: &Vector3<f64>,
        gravity: f64,
    ) -> Vector3<f64> {
        self.noise
            .corrupt(&specific_force_b(attitude_ib, acceleration_i, gravity))
    }

    /// The error model (its current bias, its per-sample deviations).
    #[must_use]
    pub fn noise(&self) -> &ImuNoise {
        &self.noise
    }
}
