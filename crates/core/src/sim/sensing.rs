//! Sensors and estimator in the loop: what the controller sees when
//! `[sensors]` is on.
//!
//! At every tick, before the controller runs: the IMU (on its ticks) samples
//! the true state (the accelerometer the plant derivative's acceleration, so
//! every force the plant has) and the filter predicts; a position fix is
//! measured on its ticks and fused `latency` ticks later against the
//! estimate of the instant it was measured; barometer and magnetometer fuse
//! on theirs. The controller then reads the estimate.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::Clock;
use crate::dynamics::{Exogenous, Input, State, derivative, derivative_with};
use crate::environment::Environment;
use crate::estimation::{Ekf, EstimatorConfig, ImuNoiseModel};
use crate::math::quaternion::geodesic_error;
use crate::sensors::{
    Accelerometer, Barometer, Gyro, Magnetometer, PositionSensor, SensorTicks, SensorsConfig,
};
use crate::vehicle::{ParamError, Vehicle};

/// The sensing of a run: sensors, estimator, seed and schedule, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensing {
    sensors: SensorsConfig,
    estimator: EstimatorConfig,
    seed: u64,
    ticks: SensorTicks,
    dt: f64,
}

impl Sensing {
    /// Sensing with `sensors` and `estimator`, every noise drawn from `seed`
    /// (`sim.seed`), on the ticks of `clock`.
    ///
    /// # Errors
    /// A [`ParamError`] naming the `sensors.*` or `estimator.*` key.
    pub fn new(
        sensors: SensorsConfig,
        estimator: EstimatorConfig,
        seed: u64,
        clock: &Clock,
    ) -> Result<Self, ParamError> {
        let ticks = sensors.ticks(clock)?;
        estimator.validate()?;
        Ok(Self {
            sensors,
            estimator,
            seed,
            ticks,
            dt: clock.dt(),
        })
    }

    /// The sensors.
    #[must_use]
    pub fn sensors(&self) -> &SensorsConfig {
        &self.sensors
    }

    /// The estimator's settings.
    #[must_use]
    pub fn estimator(&self) -> &EstimatorConfig {
        &self.estimator
    }

    /// The schedule, in ticks.
    #[must_use]
    pub fn ticks(&self) -> &SensorTicks {
        &self.ticks
    }

    /// The running sensors and filter of one run from `initial` (allocates
    /// the latency queue once; nothing per step).
    #[must_use]
    pub fn start(&self, initial: &State, gravity: f64) -> SensingRun {
        let s = &self.sensors;
        let imu_rate = 1.0 / (self.ticks.imu_every as f64 * self.dt);
        let noise = ImuNoiseModel {
            gyro_noise_density: s.gyro.noise_density,
            gyro_bias_random_walk: s.gyro.bias_random_walk,
            accelerometer_noise_density: s.accelerometer.noise_density,
            accelerometer_bias_random_walk: s.accelerometer.bias_random_walk,
        };
        let in_flight = match self.ticks.position_every {
            0 => 0,
            every => (self.ticks.position_latency / every + 1) as usize,
        };
        let ekf = Ekf::new(initial, &self.estimator, noise, gravity);
        SensingRun {
            gyro: Gyro::new(&s.gyro, imu_rate, self.seed),
            accelerometer: Accelerometer::new(&s.accelerometer, imu_rate, self.seed),
            position: s.position.map(|p| PositionSensor::new(&p, self.seed)),
            barometer: s.barometer.map(|b| Barometer::new(&b, self.seed)),
            magnetometer: s.magnetometer.map(|m| Magnetometer::new(&m, self.seed)),
            in_flight: VecDeque::with_capacity(in_flight),
            estimate: ekf.state(initial.rotor_speeds),
            ekf,
            config: self.clone(),
            gravity,
            stats: EstimationAccumulator::default(),
            readings: Readings::default(),
        }
    }
}

/// A position fix on its way to the estimator.
#[derive(Debug, Clone, Copy)]
struct Fix {
    due: u64,
    measured: Vector3<f64>,
    estimate_then: Vector3<f64>,
}

/// The sensors and the filter while a run flies.
#[derive(Debug, Clone)]
pub struct SensingRun {
    config: Sensing,
    gravity: f64,
    gyro: Gyro,
    accelerometer: Accelerometer,
    position: Option<PositionSensor>,
    barometer: Option<Barometer>,
    magnetometer: Option<Magnetometer>,
    in_flight: VecDeque<Fix>,
    ekf: Ekf,
    estimate: State,
    stats: EstimationAccumulator,
    readings: Readings,
}

/// The sensors' latest readings (for front ends that show them: MAVLink's
/// HIGHRES_IMU); `None` until a sensor has sampled.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Readings {
    /// Gyroscope `ω_m`, rad/s, body frame.
    pub gyro_b: Option<Vector3<f64>>,
    /// Accelerometer specific force `f_m`, m/s², body frame.
    pub specific_force_b: Option<Vector3<f64>>,
    /// Barometric altitude, m (inertial z).
    pub barometer_z: Option<f64>,
    /// Magnetometer heading, rad.
    pub heading: Option<f64>,
    /// The tick of the last IMU sample.
    pub imu_tick: u64,
}

impl SensingRun {
    /// Senses the true `state` at `tick` and updates the estimate. `input`
    /// is the input last applied (the plant derivative's acceleration is
    /// taken at `state` with it, and with the wind and loads `exogenous`
    /// when the run has them, so the accelerometer feels drag and pushes).
    pub fn update(
        &mut self,
        tick: u64,
        state: &State,
        input: &Input,
        vehicle: &Vehicle,
        environment: &Environment,
        exogenous: Option<&Exogenous>,
    ) {
        let t = self.config.ticks;
        let dt = self.config.dt;
        if tick.is_multiple_of(t.imu_every) && tick > 0 {
            let a_i = match exogenous {
                None => derivative(state, input, vehicle, environment),
                Some(x) => derivative_with(state, input, vehicle, environment, x),
            }
            .acceleration_i;
            let w = self.gyro.measure(&state.rates_b);
            let f = self
                .accelerometer
                .measure(&state.attitude_ib, &a_i, self.gravity);
            self.ekf.predict(&w, &f, t.imu_every as f64 * dt);
            self.readings.gyro_b = Some(w);
            self.readings.specific_force_b = Some(f);
            self.readings.imu_tick = tick;
        }
        if let (Some(sensor), Some(p)) = (self.position.as_mut(), self.config.sensors.position) {
            if tick.is_multiple_of(t.position_every)
                && self.in_flight.len() < self.in_flight.capacity()
            {
                self.in_flight.push_back(Fix {
                    due: tick + t.position_latency,
                    measured: sensor.measure(&state.position_i),
                    estimate_then: *self.ekf.position_i(),
                });
            }
            while let Some(fix) = self.in_flight.front().copied()
                && fix.due <= tick
            {
                self.in_flight.pop_front();
                let dp = self
                    .ekf
                    .fuse_position(&fix.measured, &fix.estimate_then, &p.noise_std);
                self.shift_in_flight(&dp);
            }
        }
        if let (Some(sensor), Some(b)) = (self.barometer.as_mut(), self.config.sensors.barometer)
            && tick.is_multiple_of(t.barometer_every)
        {
            let z = sensor.measure(state.position_i.z);
            self.readings.barometer_z = Some(z);
            let dp = self.ekf.fuse_altitude(z, b.noise_std);
            self.shift_in_flight(&dp);
        }
        if let (Some(sensor), Some(m)) =
            (self.magnetometer.as_mut(), self.config.sensors.magnetometer)
            && tick.is_multiple_of(t.magnetometer_every)
        {
            let psi = sensor.measure(&state.attitude_ib);
            self.readings.heading = Some(psi);
            let dp = self.ekf.fuse_heading(psi, m.heading_std);
            self.shift_in_flight(&dp);
        }
        self.estimate = self.ekf.state(state.rotor_speeds);
        self.stats.add(state, &self.estimate);
    }

    /// A correction of the position estimate moves the past estimates the
    /// fixes in flight will be compared with by as much.
    fn shift_in_flight(&mut self, dp: &Vector3<f64>) {
        for f in &mut self.in_flight {
            f.estimate_then += dp;
        }
    }

    /// The sensors' latest readings.
    #[must_use]
    pub fn readings(&self) -> &Readings {
        &self.readings
    }

    /// The estimated state the controller reads.
    #[must_use]
    pub fn estimate(&self) -> &State {
        &self.estimate
    }

    /// The filter.
    #[must_use]
    pub fn ekf(&self) -> &Ekf {
        &self.ekf
    }

    /// The true gyroscope bias (for tests and logs), rad/s.
    #[must_use]
    pub fn gyro(&self) -> &Gyro {
        &self.gyro
    }

    /// The true accelerometer bias (for tests and logs), m/s².
    #[must_use]
    pub fn accelerometer(&self) -> &Accelerometer {
        &self.accelerometer
    }

    /// The estimation error statistics so far.
    #[must_use]
    pub fn summary(&self) -> EstimationSummary {
        self.stats.finish()
    }
}

/// How far the estimate was from the truth over a run (every tick). With the
/// `serde` feature, these are keys of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EstimationSummary {
    /// RMS of `‖r̂ − r‖`, m.
    pub rms_position_estimate_error: f64,
    /// Largest `‖r̂ − r‖`, m.
    pub max_position_estimate_error: f64,
    /// RMS of `‖v̂ − v‖`, m/s.
    pub rms_velocity_estimate_error: f64,
    /// RMS of the attitude error angle `‖2 ln(q⁻¹ ⊗ q̂)‖`, rad.
    pub rms_attitude_estimate_error: f64,
    /// Largest attitude error angle, rad.
    pub max_attitude_estimate_error: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct EstimationAccumulator {
    n: u64,
    position_sq: f64,
    position_max: f64,
    velocity_sq: f64,
    attitude_sq: f64,
    attitude_max: f64,
}

impl EstimationAccumulator {
    fn add(&mut self, truth: &State, estimate: &State) {
        let dp = (estimate.position_i - truth.position_i).norm();
        let dv = (estimate.velocity_i - truth.velocity_i).norm_squared();
        let da = geodesic_error(&estimate.attitude_ib, &truth.attitude_ib).norm();
        self.n += 1;
        self.position_sq += dp * dp;
        self.position_max = self.position_max.max(dp);
        self.velocity_sq += dv;
        self.attitude_sq += da * da;
        self.attitude_max = self.attitude_max.max(da);
    }

    fn finish(&self) -> EstimationSummary {
        let n = self.n.max(1) as f64;
        EstimationSummary {
            rms_position_estimate_error: (self.position_sq / n).sqrt(),
            max_position_estimate_error: self.position_max,
            rms_velocity_estimate_error: (self.velocity_sq / n).sqrt(),
            rms_attitude_estimate_error: (self.attitude_sq / n).sqrt(),
            max_attitude_estimate_error: self.attitude_max,
        }
    }
}
