//! The sensor suite of a run, validated against the physics step.

use super::{AccelerometerParams, BarometerParams, GyroParams, MagnetometerParams, PositionParams};
use crate::params::{ParamError, non_negative};
use crate::time::{Clock, steps_per_sample, whole_ticks};

/// Which sensors fly and their figures (the scenario's `[sensors]`), with
/// each rate and latency checked to be a whole number of physics steps.
///
/// The IMU (gyroscope and accelerometer, one chip) always flies; the aiding
/// sensors are optional: without `position` the position estimate dead-
/// reckons, without `magnetometer` the heading is observed only through
/// horizontal acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorsConfig {
    /// IMU samples per second, Hz.
    pub imu_rate: f64,
    /// The gyroscope.
    pub gyro: GyroParams,
    /// The accelerometer.
    pub accelerometer: AccelerometerParams,
    /// The position sensor, if any.
    pub position: Option<PositionParams>,
    /// The barometer, if any.
    pub barometer: Option<BarometerParams>,
    /// The magnetometer, if any.
    pub magnetometer: Option<MagnetometerParams>,
}

impl Default for SensorsConfig {
    /// A 1 kHz IMU with the default figures, no aiding sensor.
    fn default() -> Self {
        Self {
            imu_rate: 1000.0,
            gyro: GyroParams::default(),
            accelerometer: AccelerometerParams::default(),
            position: None,
            barometer: None,
            magnetometer: None,
        }
    }
}

/// The schedule of a [`SensorsConfig`] in ticks of the physics step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SensorTicks {
    /// An IMU sample every this many ticks.
    pub imu_every: u64,
    /// A position fix every this many ticks.
    pub position_every: u64,
    /// A fix reaches the estimator this many ticks after it is measured.
    pub position_latency: u64,
    /// A barometer sample every this many ticks.
    pub barometer_every: u64,
    /// A heading sample every this many ticks.
    pub magnetometer_every: u64,
}

impl SensorsConfig {
    /// Checks every figure and turns the rates and latency into ticks of
    /// `clock`.
    ///
    /// # Errors
    /// A [`ParamError`] naming the key (`sensors.gyro.noise_density`, ...):
    /// noise figures must be finite and ≥ 0, rates must divide the step rate
    /// `1/dt` into whole steps, the latency must be ≥ 0 and a whole number of
    /// steps.
    pub fn ticks(&self, clock: &Clock) -> Result<SensorTicks, ParamError> {
        let dt = clock.dt();
        non_negative("sensors.gyro.noise_density", self.gyro.noise_density)?;
        non_negative("sensors.gyro.bias_random_walk", self.gyro.bias_random_walk)?;
        finite3("sensors.gyro.initial_bias", &self.gyro.initial_bias)?;
        let a = &self.accelerometer;
        non_negative("sensors.accelerometer.noise_density", a.noise_density)?;
        non_negative("sensors.accelerometer.bias_random_walk", a.bias_random_walk)?;
        finite3("sensors.accelerometer.initial_bias", &a.initial_bias)?;
        let imu_every = steps_per_sample("sensors.imu_rate", self.imu_rate, dt)?;
        let (position_every, position_latency) = match &self.position {
            None => (0, 0),
            Some(p) => {
                for i in 0..3 {
                    non_negative("sensors.position.noise_std", p.noise_std[i])?;
                }
                let n = steps_per_sample("sensors.position.rate", p.rate, dt)?;
                non_negative("sensors.position.latency", p.latency)?;
                let latency = if p.latency == 0.0 {
                    0
                } else {
                    whole_ticks(p.latency / dt).ok_or_else(|| {
                        ParamError::new(
                            "sensors.position.latency",
                            format!(
                                "{} s is not a whole number of steps of dt = {dt} s",
                                p.latency
                            ),
                        )
                    })?
                };
                (n, latency)
            }
        };
        let barometer_every = match &self.barometer {
            None => 0,
            Some(b) => {
                non_negative("sensors.barometer.noise_std", b.noise_std)?;
                steps_per_sample("sensors.barometer.rate", b.rate, dt)?
            }
        };
        let magnetometer_every = match &self.magnetometer {
            None => 0,
            Some(m) => {
                non_negative("sensors.magnetometer.heading_std", m.heading_std)?;
                steps_per_sample("sensors.magnetometer.rate", m.rate, dt)?
            }
        };
        Ok(SensorTicks {
            imu_every,
            position_every,
            position_latency,
            barometer_every,
            magnetometer_every,
        })
    }
}

fn finite3(field: &'static str, v: &nalgebra::Vector3<f64>) -> Result<(), ParamError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("must be finite, got [{}, {}, {}]", v.x, v.y, v.z),
        ))
    }
}
