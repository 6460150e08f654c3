//! `[sensors]` and `[estimator]` as serde reads them. Every key is optional;
//! the defaults are the core's datasheet figures
//! (`quatcopter_core::sensors::*Params::default`, documented in
//! `docs/files.md`).

use quatcopter_core::estimation::EstimatorConfig;
use quatcopter_core::sensors::{
    AccelerometerParams, BarometerParams, GyroParams, MagnetometerParams, PositionParams,
    SensorsConfig,
};
use serde::{Deserialize, Serialize};

use crate::raw::Axes;

/// `[sensors]`: present means the controller flies on the estimate.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSensors {
    /// IMU samples per second, Hz.
    #[serde(default = "default_imu_rate")]
    pub imu_rate: f64,
    /// `[sensors.gyro]`.
    #[serde(default, deserialize_with = "gyro")]
    pub gyro: RawImuAxes,
    /// `[sensors.accelerometer]`.
    #[serde(
        default = "RawImuAxes::accelerometer",
        deserialize_with = "accelerometer"
    )]
    pub accelerometer: RawImuAxes,
    /// `[sensors.position]`; absent: no position sensor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<RawPosition>,
    /// `[sensors.barometer]`; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub barometer: Option<RawBarometer>,
    /// `[sensors.magnetometer]`; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnetometer: Option<RawMagnetometer>,
}

fn default_imu_rate() -> f64 {
    SensorsConfig::default().imu_rate
}

/// `[sensors.gyro]` or `[sensors.accelerometer]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawImuAxes {
    /// White noise density: (rad/s)/√Hz or (m/s²)/√Hz.
    pub noise_density: f64,
    /// Bias random walk: rad/s²/√Hz or m/s³/√Hz.
    pub bias_random_walk: f64,
    /// Bias at t = 0: rad/s or m/s², body frame.
    pub initial_bias: Axes,
}

impl Default for RawImuAxes {
    /// The gyroscope's defaults (serde fills missing keys from here).
    fn default() -> Self {
        let g = GyroParams::default();
        Self {
            noise_density: g.noise_density,
            bias_random_walk: g.bias_random_walk,
            initial_bias: Axes(g.initial_bias.into()),
        }
    }
}

impl RawImuAxes {
    fn accelerometer() -> Self {
        let a = AccelerometerParams::default();
        Self {
            noise_density: a.noise_density,
            bias_random_walk: a.bias_random_walk,
            initial_bias: Axes(a.initial_bias.into()),
        }
    }
}

/// The two IMU tables differ in their defaults only; missing keys of
/// `[sensors.accelerometer]` take the accelerometer's.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartialImu {
    noise_density: Option<f64>,
    bias_random_walk: Option<f64>,
    initial_bias: Option<Axes>,
}

impl PartialImu {
    fn fill(self, d: RawImuAxes) -> RawImuAxes {
        RawImuAxes {
            noise_density: self.noise_density.unwrap_or(d.noise_density),
            bias_random_walk: self.bias_random_walk.unwrap_or(d.bias_random_walk),
            initial_bias: self.initial_bias.unwrap_or(d.initial_bias),
        }
    }
}

/// Reads `[sensors.gyro]` with the gyroscope's defaults.
fn gyro<'de, D: serde::Deserializer<'de>>(d: D) -> Result<RawImuAxes, D::Error> {
    Ok(PartialImu::deserialize(d)?.fill(RawImuAxes::default()))
}

/// Reads `[sensors.accelerometer]` with the accelerometer's defaults.
fn accelerometer<'de, D: serde::Deserializer<'de>>(d: D) -> Result<RawImuAxes, D::Error> {
    Ok(PartialImu::deserialize(d)?.fill(RawImuAxes::accelerometer()))
}

/// `[sensors.position]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawPosition {
    /// m, per axis.
    #[serde(default = "default_position_std")]
    pub noise_std: Axes,
    /// Hz.
    #[serde(default = "default_position_rate")]
    pub rate: f64,
    /// s.
    #[serde(default)]
    pub latency: f64,
}

fn default_position_std() -> Axes {
    Axes(PositionParams::default().noise_std.into())
}
fn default_position_rate() -> f64 {
    PositionParams::default().rate
}

/// `[sensors.barometer]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBarometer {
    /// m.
    #[serde(default = "default_baro_std")]
    pub noise_std: f64,
    /// Hz.
    #[serde(default = "default_baro_rate")]
    pub rate: f64,
}

fn default_baro_std() -> f64 {
    BarometerParams::default().noise_std
}
fn default_baro_rate() -> f64 {
    BarometerParams::default().rate
}

/// `[sensors.magnetometer]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMagnetometer {
    /// rad.
    #[serde(default = "default_heading_std")]
    pub heading_std: f64,
    /// Hz.
    #[serde(default = "default_mag_rate")]
    pub rate: f64,
}

fn default_heading_std() -> f64 {
    MagnetometerParams::default().heading_std
}
fn default_mag_rate() -> f64 {
    MagnetometerParams::default().rate
}

/// `[estimator]`: the EKF's initial uncertainty.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawEstimator {
    /// `"ekf"` (the only one).
    #[serde(default)]
    pub kind: EstimatorKind,
    /// m.
    #[serde(default = "d_pos")]
    pub initial_position_std: f64,
    /// m/s.
    #[serde(default = "d_vel")]
    pub initial_velocity_std: f64,
    /// rad.
    #[serde(default = "d_att")]
    pub initial_attitude_std: f64,
    /// rad/s.
    #[serde(default = "d_bg")]
    pub initial_gyro_bias_std: f64,
    /// m/s².
    #[serde(default = "d_ba")]
    pub initial_accelerometer_bias_std: f64,
}

impl Default for RawEstimator {
    fn default() -> Self {
        Self {
            kind: EstimatorKind::Ekf,
            initial_position_std: d_pos(),
            initial_velocity_std: d_vel(),
            initial_attitude_std: d_att(),
            initial_gyro_bias_std: d_bg(),
            initial_accelerometer_bias_std: d_ba(),
        }
    }
}

fn d_pos() -> f64 {
    EstimatorConfig::default().initial_position_std
}
fn d_vel() -> f64 {
    EstimatorConfig::default().initial_velocity_std
}
fn d_att() -> f64 {
    EstimatorConfig::default().initial_attitude_std
}
fn d_bg() -> f64 {
    EstimatorConfig::default().initial_gyro_bias_std
}
fn d_ba() -> f64 {
    EstimatorConfig::default().initial_accelerometer_bias_std
}

/// `estimator.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EstimatorKind {
    /// The 15-state error-state EKF.
    #[default]
    Ekf,
}
