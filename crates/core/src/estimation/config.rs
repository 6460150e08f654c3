//! The estimator's settings.

use crate::params::{ParamError, positive};

/// The initial uncertainty of the [`super::Ekf`] (the scenario's
/// `[estimator]`): one standard deviation per error state group, applied on
/// every axis. The filter starts at the true initial state (as after a
/// ground alignment) with zero bias estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorConfig {
    /// m.
    pub initial_position_std: f64,
    /// m/s.
    pub initial_velocity_std: f64,
    /// rad: small, as the filter starts at the true attitude; a large value
    /// lets position noise leak into tilt (tilt and horizontal accelerometer
    /// bias are told apart only by this prior while the specific force stays
    /// near `g`).
    pub initial_attitude_std: f64,
    /// rad/s: the gyroscope's bias left after a stationary calibration
    /// (the ICM-20602's uncalibrated turn-on spread is ±1 °/s).
    pub initial_gyro_bias_std: f64,
    /// m/s²: the accelerometer's turn-on bias spread (ICM-20602: ±25 mg
    /// = 0.25 m/s²).
    pub initial_accelerometer_bias_std: f64,
}

impl Default for EstimatorConfig {
    /// 0.1 m, 0.1 m/s, 0.002 rad, 0.005 rad/s, 0.2 m/s².
    fn default() -> Self {
        Self {
            initial_position_std: 0.1,
            initial_velocity_std: 0.1,
            initial_attitude_std: 0.002,
            initial_gyro_bias_std: 0.005,
            initial_accelerometer_bias_std: 0.2,
        }
    }
}

impl EstimatorConfig {
    /// Checks that every deviation is finite and positive.
    ///
    /// # Errors
    /// A [`ParamError`] naming the `estimator.*` key.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("estimator.initial_position_std", self.initial_position_std)?;
        positive("estimator.initial_velocity_std", self.initial_velocity_std)?;
        positive("estimator.initial_attitude_std", self.initial_attitude_std)?;
        positive(
            "estimator.initial_gyro_bias_std",
            self.initial_gyro_bias_std,
        )?;
        positive(
            "estimator.initial_accelerometer_bias_std",
            self.initial_accelerometer_bias_std,
        )?;
        Ok(())
    }
}
