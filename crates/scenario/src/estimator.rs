//! `[estimator]`: the EKF's initial uncertainty (needs `[sensors]`).

use quatcopter_core::estimation::EstimatorConfig;
use serde::{Deserialize, Serialize};

/// `estimator.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EstimatorKind {
    /// The 15-state error-state EKF.
    #[default]
    Ekf,
}

/// `[estimator]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawEstimator {
    /// `"ekf"` (the only one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<EstimatorKind>,
    /// m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_position_std: Option<f64>,
    /// m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_velocity_std: Option<f64>,
    /// rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_attitude_std: Option<f64>,
    /// rad/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_gyro_bias_std: Option<f64>,
    /// m/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_accelerometer_bias_std: Option<f64>,
}

/// `[estimator]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimator {
    /// The EKF.
    pub kind: EstimatorKind,
    /// m.
    pub initial_position_std: f64,
    /// m/s.
    pub initial_velocity_std: f64,
    /// rad.
    pub initial_attitude_std: f64,
    /// rad/s.
    pub initial_gyro_bias_std: f64,
    /// m/s².
    pub initial_accelerometer_bias_std: f64,
}

/// `[estimator]` resolved (the core checks the figures), and its core
/// configuration.
pub(crate) fn resolve(e: Option<&RawEstimator>) -> (Estimator, EstimatorConfig) {
    let d = EstimatorConfig::default();
    let e = e.cloned().unwrap_or_default();
    let resolved = Estimator {
        kind: e.kind.unwrap_or_default(),
        initial_position_std: e.initial_position_std.unwrap_or(d.initial_position_std),
        initial_velocity_std: e.initial_velocity_std.unwrap_or(d.initial_velocity_std),
        initial_attitude_std: e.initial_attitude_std.unwrap_or(d.initial_attitude_std),
        initial_gyro_bias_std: e.initial_gyro_bias_std.unwrap_or(d.initial_gyro_bias_std),
        initial_accelerometer_bias_std: e
            .initial_accelerometer_bias_std
            .unwrap_or(d.initial_accelerometer_bias_std),
    };
    let config = EstimatorConfig {
        initial_position_std: resolved.initial_position_std,
        initial_velocity_std: resolved.initial_velocity_std,
        initial_attitude_std: resolved.initial_attitude_std,
        initial_gyro_bias_std: resolved.initial_gyro_bias_std,
        initial_accelerometer_bias_std: resolved.initial_accelerometer_bias_std,
    };
    (resolved, config)
}
