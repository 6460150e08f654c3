//! `[sensors]`: the virtual sensors the controller flies on (through the
//! `[estimator]`). Every key is optional; the defaults are the core's
//! datasheet figures (`quatcopter_core::sensors::*Params::default`).

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::sensors::{
    AccelerometerParams, BarometerParams, GyroParams, MagnetometerParams, PositionParams,
    SensorsConfig,
};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::values::Axes;

/// `[sensors]` as the file gives it: present means the controller flies on
/// the estimate.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSensors {
    /// IMU samples per second, Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imu_rate: Option<f64>,
    /// `[sensors.gyro]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyro: Option<RawImu>,
    /// `[sensors.accelerometer]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accelerometer: Option<RawImu>,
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

/// `[sensors.gyro]` or `[sensors.accelerometer]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawImu {
    /// White noise density: (rad/s)/√Hz or (m/s²)/√Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_density: Option<f64>,
    /// Bias random walk: rad/s²/√Hz or m/s³/√Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_random_walk: Option<f64>,
    /// Bias at t = 0: rad/s or m/s², body frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_bias: Option<Axes>,
}

/// `[sensors.position]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawPosition {
    /// m, per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_std: Option<Axes>,
    /// Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub latency: Option<f64>,
}

/// `[sensors.barometer]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBarometer {
    /// m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_std: Option<f64>,
    /// Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
}

/// `[sensors.magnetometer]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMagnetometer {
    /// rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_std: Option<f64>,
    /// Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
}

/// `[sensors]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensors {
    /// Hz.
    pub imu_rate: f64,
    /// The gyroscope.
    pub gyro: Imu,
    /// The accelerometer.
    pub accelerometer: Imu,
    /// The position sensor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<Position>,
    /// The barometer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub barometer: Option<Barometer>,
    /// The magnetometer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub magnetometer: Option<Magnetometer>,
}

/// An IMU axis triad, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Imu {
    /// Per √Hz.
    pub noise_density: f64,
    /// Per √Hz.
    pub bias_random_walk: f64,
    /// Body frame.
    pub initial_bias: Axes,
}

/// The position sensor, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Position {
    /// m.
    pub noise_std: Axes,
    /// Hz.
    pub rate: f64,
    /// s.
    pub latency: f64,
}

/// The barometer, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Barometer {
    /// m.
    pub noise_std: f64,
    /// Hz.
    pub rate: f64,
}

/// The magnetometer, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Magnetometer {
    /// rad.
    pub heading_std: f64,
    /// Hz.
    pub rate: f64,
}

fn imu(
    raw: Option<&RawImu>,
    key: &str,
    d: (f64, f64, Vector3<f64>),
    cx: &Ctx<'_>,
) -> Result<Imu, ScenarioError> {
    let r = raw.cloned().unwrap_or_default();
    Ok(Imu {
        noise_density: r.noise_density.unwrap_or(d.0),
        bias_random_walk: r.bias_random_walk.unwrap_or(d.1),
        initial_bias: Axes(cx.each(
            &format!("{key}.initial_bias"),
            r.initial_bias.map_or(d.2.into(), |a| a.0),
            Ctx::finite,
        )?),
    })
}

/// `[sensors]` resolved, and the core's configuration of it (whose rates
/// and figures [`quatcopter_core::sim::Sensing::new`] checks).
pub(crate) fn resolve(
    s: &RawSensors,
    cx: &Ctx<'_>,
) -> Result<(Sensors, SensorsConfig), ScenarioError> {
    let g = GyroParams::default();
    let a = AccelerometerParams::default();
    let p = PositionParams::default();
    let b = BarometerParams::default();
    let m = MagnetometerParams::default();
    let sensors = Sensors {
        imu_rate: s.imu_rate.unwrap_or(SensorsConfig::default().imu_rate),
        gyro: imu(
            s.gyro.as_ref(),
            "sensors.gyro",
            (g.noise_density, g.bias_random_walk, g.initial_bias),
            cx,
        )?,
        accelerometer: imu(
            s.accelerometer.as_ref(),
            "sensors.accelerometer",
            (a.noise_density, a.bias_random_walk, a.initial_bias),
            cx,
        )?,
        position: s.position.as_ref().map(|r| Position {
            noise_std: r.noise_std.unwrap_or(Axes(p.noise_std.into())),
            rate: r.rate.unwrap_or(p.rate),
            latency: r.latency.unwrap_or(p.latency),
        }),
        barometer: s.barometer.as_ref().map(|r| Barometer {
            noise_std: r.noise_std.unwrap_or(b.noise_std),
            rate: r.rate.unwrap_or(b.rate),
        }),
        magnetometer: s.magnetometer.as_ref().map(|r| Magnetometer {
            heading_std: r.heading_std.unwrap_or(m.heading_std),
            rate: r.rate.unwrap_or(m.rate),
        }),
    };
    let config = SensorsConfig {
        imu_rate: sensors.imu_rate,
        gyro: GyroParams {
            noise_density: sensors.gyro.noise_density,
            bias_random_walk: sensors.gyro.bias_random_walk,
            initial_bias: Vector3::from(sensors.gyro.initial_bias.0),
        },
        accelerometer: AccelerometerParams {
            noise_density: sensors.accelerometer.noise_density,
            bias_random_walk: sensors.accelerometer.bias_random_walk,
            initial_bias: Vector3::from(sensors.accelerometer.initial_bias.0),
        },
        position: sensors.position.as_ref().map(|p| PositionParams {
            noise_std: Vector3::from(p.noise_std.0),
            rate: p.rate,
            latency: p.latency,
        }),
        barometer: sensors.barometer.as_ref().map(|b| BarometerParams {
            noise_std: b.noise_std,
            rate: b.rate,
        }),
        magnetometer: sensors.magnetometer.as_ref().map(|m| MagnetometerParams {
            heading_std: m.heading_std,
            rate: m.rate,
        }),
    };
    Ok((sensors, config))
}
