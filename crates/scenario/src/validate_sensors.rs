//! `[sensors]` and `[estimator]` into the core's [`Sensing`].

use quatcopter_core::estimation::EstimatorConfig;
use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::sensors::{
    AccelerometerParams, BarometerParams, GyroParams, MagnetometerParams, PositionParams,
    SensorsConfig,
};
use quatcopter_core::sim::{Clock, Sensing};

use crate::error::ScenarioError;
use crate::raw::RawScenario;
use crate::validate::Ctx;

/// The sensing of the scenario: `None` without `[sensors]`.
pub(crate) fn sensing(
    raw: &RawScenario,
    cx: &Ctx<'_>,
    clock: &Clock,
) -> Result<Option<Sensing>, ScenarioError> {
    let Some(s) = &raw.sensors else {
        if raw.estimator.is_some() {
            return Err(cx.error(
                "estimator".into(),
                "an estimator needs sensors: add a [sensors] section (or remove [estimator])",
            ));
        }
        return Ok(None);
    };
    let sensors = SensorsConfig {
        imu_rate: s.imu_rate,
        gyro: GyroParams {
            noise_density: s.gyro.noise_density,
            bias_random_walk: s.gyro.bias_random_walk,
            initial_bias: Vector3::from(s.gyro.initial_bias.0),
        },
        accelerometer: AccelerometerParams {
            noise_density: s.accelerometer.noise_density,
            bias_random_walk: s.accelerometer.bias_random_walk,
            initial_bias: Vector3::from(s.accelerometer.initial_bias.0),
        },
        position: s.position.as_ref().map(|p| PositionParams {
            noise_std: Vector3::from(p.noise_std.0),
            rate: p.rate,
            latency: p.latency,
        }),
        barometer: s.barometer.as_ref().map(|b| BarometerParams {
            noise_std: b.noise_std,
            rate: b.rate,
        }),
        magnetometer: s.magnetometer.as_ref().map(|m| MagnetometerParams {
            heading_std: m.heading_std,
            rate: m.rate,
        }),
    };
    let e = raw.estimator.clone().unwrap_or_default();
    let estimator = EstimatorConfig {
        initial_position_std: e.initial_position_std,
        initial_velocity_std: e.initial_velocity_std,
        initial_attitude_std: e.initial_attitude_std,
        initial_gyro_bias_std: e.initial_gyro_bias_std,
        initial_accelerometer_bias_std: e.initial_accelerometer_bias_std,
    };
    Sensing::new(sensors, estimator, raw.sim.seed, clock)
        .map(Some)
        .map_err(|err| cx.err("", err))
}
