//! Virtual sensors: what the flight computer would read instead of the true
//! state (the paper's Fig. 2 feeds the controller from them).
//!
//! Each sensor is a small value type that corrupts the truth with noise
//! drawn from its own random stream:
//!
//! | sensor | measures | noise model |
//! |---|---|---|
//! | [`Gyro`] | body rates `ω_b`, rad/s | white noise + random-walk bias (Allan: angle random walk, rate random walk) |
//! | [`Accelerometer`] | specific force `f_b = Rᵀ(a_i − g_i)`, m/s² | white noise + random-walk bias (velocity random walk, acceleration random walk) |
//! | [`PositionSensor`] | position `r_i`, m (GNSS-like or motion capture) | white noise per axis; rate and latency set by [`SensorsConfig`] |
//! | [`Barometer`] | altitude `z`, m | white noise |
//! | [`Magnetometer`] | heading (ZYX yaw) ψ, rad | white noise |
//!
//! ## Discretisation
//! A datasheet gives white noise as a density `N` [unit/√Hz]; sampled at
//! `f_s` (Hz) (one sample per `Δ = 1/f_s`) its per-sample standard deviation
//! is `σ_d = N √f_s` (so that the variance of its integral over `Δ`,
//! `σ_d² Δ²`, is `N² Δ`). A bias random walk of density `K`
//! [unit/s/√Hz = unit/√s] steps as `b_{k+1} = b_k + K √Δ n_k`, `n_k ~ N(0, 1)`,
//! so `Var b(t) = K² t`. (The flicker "bias instability" floor of an Allan
//! plot is not modelled: it is bounded, below the random walk at long times.)
//!
//! ## Random streams
//! Every source is a `ChaCha8Rng::seed_from_u64(sim.seed)` switched to its
//! own stream ([`streams`]), so the sources are independent, each depends
//! only on the seed, and adding a source never changes another's numbers.

mod accelerometer;
mod barometer;
mod config;
mod gyro;
mod magnetometer;
mod noise;
mod position;

pub use accelerometer::{Accelerometer, AccelerometerParams, specific_force_b};
pub use barometer::{Barometer, BarometerParams};
pub use config::{SensorTicks, SensorsConfig};
pub use gyro::{Gyro, GyroParams};
pub use magnetometer::{Magnetometer, MagnetometerParams, heading, wrap_angle};
pub use noise::{ImuNoise, NoiseSource, discrete_std};
pub use position::{PositionParams, PositionSensor};

/// The stream id of each noise source (`ChaCha8Rng::set_stream`). The high
/// 32 bits spell `SENS`; other subsystems (wind, disturbances) use other
/// prefixes.
pub mod streams {
    /// Gyroscope white noise.
    pub const GYRO_NOISE: u64 = 0x5345_4E53_0000_0001;
    /// Gyroscope bias random walk.
    pub const GYRO_BIAS: u64 = 0x5345_4E53_0000_0002;
    /// Accelerometer white noise.
    pub const ACCELEROMETER_NOISE: u64 = 0x5345_4E53_0000_0003;
    /// Accelerometer bias random walk.
    pub const ACCELEROMETER_BIAS: u64 = 0x5345_4E53_0000_0004;
    /// Position sensor white noise.
    pub const POSITION_NOISE: u64 = 0x5345_4E53_0000_0005;
    /// Barometer white noise.
    pub const BAROMETER_NOISE: u64 = 0x5345_4E53_0000_0006;
    /// Magnetometer (heading) white noise.
    pub const MAGNETOMETER_NOISE: u64 = 0x5345_4E53_0000_0007;
}
