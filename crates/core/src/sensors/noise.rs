//! Seeded Gaussian noise and the white-noise-plus-random-walk model of an
//! inertial sensor axis triad.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Per-sample standard deviation of white noise of density `density`
/// (unit/√Hz) sampled at `rate` (Hz): `σ_d = N √f_s`.
///
/// ```
/// # use quatcopter_core::sensors::discrete_std;
/// // ICM-20602 gyro, 0.004 °/s/√Hz, at 1 kHz: 0.126 °/s per sample.
/// assert!((discrete_std(0.004, 1000.0) - 0.1265).abs() < 1e-4);
/// ```
#[must_use]
pub fn discrete_std(density: f64, rate: f64) -> f64 {
    density * rate.sqrt()
}

/// A stream of independent standard normal numbers: `ChaCha8Rng` seeded
/// with `seed_from_u64(seed)` on stream `stream`.
#[derive(Debug, Clone)]
pub struct NoiseSource {
    rng: ChaCha8Rng,
}

impl NoiseSource {
    /// The source for `seed` (the scenario's `sim.seed`) on stream `stream`
    /// (one of [`super::streams`]).
    #[must_use]
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self { rng }
    }

    /// One draw of `N(0, 1)`.
    #[inline]
    pub fn normal(&mut self) -> f64 {
        self.rng.sample(StandardNormal)
    }

    /// Three independent draws of `N(0, 1)` (x, then y, then z).
    #[inline]
    pub fn normal3(&mut self) -> Vector3<f64> {
        let x = self.normal();
        let y = self.normal();
        let z = self.normal();
        Vector3::new(x, y, z)
    }
}

/// The error of a three-axis inertial sensor sampled at a fixed rate:
/// `m_k = truth_k + b_k + σ_d n_k`, then `b_{k+1} = b_k + σ_b √Δ w_k`, with
/// `σ_d = N √f_s` ([`discrete_std`]), `n, w ~ N(0, 1)` from two separate
/// streams.
#[derive(Debug, Clone)]
pub struct ImuNoise {
    white_std: f64,
    bias_step_std: f64,
    bias: Vector3<f64>,
    white: NoiseSource,
    walk: NoiseSource,
}

impl ImuNoise {
    /// Noise of density `density` [unit/√Hz] and bias random walk
    /// `random_walk` [unit/s/√Hz], starting at `initial_bias` [unit],
    /// sampled at `rate` (Hz), drawn from the two sources given.
    #[must_use]
    pub fn new(
        density: f64,
        random_walk: f64,
        initial_bias: Vector3<f64>,
        rate: f64,
        white: NoiseSource,
        walk: NoiseSource,
    ) -> Self {
        Self {
            white_std: discrete_std(density, rate),
            bias_step_std: random_walk / rate.sqrt(),
            bias: initial_bias,
            white,
            walk,
        }
    }

    /// One sample: `truth + b + σ_d n`; then the bias takes its step.
    #[inline]
    pub fn corrupt(&mut self, truth: &Vector3<f64>) -> Vector3<f64> {
        let m = truth + self.bias + self.white.normal3() * self.white_std;
        self.bias += self.walk.normal3() * self.bias_step_std;
        m
    }

    /// The bias the next sample will carry, unit of the measurement.
    #[must_use]
    pub fn bias(&self) -> &Vector3<f64> {
        &self.bias
    }

    /// `σ_d`, per sample.
    #[must_use]
    pub fn white_std(&self) -> f64 {
        self.white_std
    }

    /// `σ_b √Δ`, the standard deviation of one bias step.
    #[must_use]
    pub fn bias_step_std(&self) -> f64 {
        self.bias_step_std
    }
}
