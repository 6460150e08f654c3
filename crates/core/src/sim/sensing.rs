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

use nalgebra::{Vector3, Vector4};

use super::faults::{FailingSensor, Outage, SensorFailure};
use super::flight::every;
use crate::dynamics::{Drive, Exogenous, Input, Plant, State};
use crate::environment::Environment;
use crate::estimation::{Ekf, EstimatorConfig, ImuNoiseModel};
use crate::math::lanes::{LANES, Lanes, V, lanes_fields};
use crate::math::quaternion::geodesic_error;
use crate::math::real::{Mask, PerLane, Real, select};
use crate::math::vector::{norm, norm_squared};
use crate::params::ParamError;
use crate::sensors::{
    Accelerometer, Barometer, Gyro, Magnetometer, PositionSensor, SensorTicks, SensorsConfig,
};
use crate::time::Clock;
use crate::vehicle::Vehicle;

/// The sensing of a run: sensors, estimator, seed and schedule, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensing {
    sensors: SensorsConfig,
    estimator: EstimatorConfig,
    seed: u64,
    ticks: SensorTicks,
    dt: f64,
    /// Scheduled sensor failures, in ticks (`faults.rs`).
    outages: Vec<Outage>,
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
            outages: Vec::new(),
        })
    }

    /// The same sensing with these sensor failures (in ticks of its clock).
    #[must_use]
    pub(crate) fn with_outages(mut self, outages: Vec<Outage>) -> Self {
        self.outages = outages;
        self
    }

    /// The same sensing on the ticks of `clock`.
    ///
    /// # Errors
    /// As [`Sensing::new`].
    pub fn for_clock(&self, clock: &Clock) -> Result<Self, ParamError> {
        Self::new(self.sensors, self.estimator, self.seed, clock)
    }

    /// The seed every noise is drawn from.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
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

    /// The step its schedule is in ticks of, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The same sensing with every noise drawn from `seed`.
    #[must_use]
    pub fn with_seed(&self, seed: u64) -> Self {
        Self {
            seed,
            ..self.clone()
        }
    }

    /// The running sensors and filter of one run from `initial` (allocates
    /// the latency queue once; nothing per step).
    #[must_use]
    pub fn start(&self, initial: &State, gravity: f64) -> SensingRun {
        let (lane, ekf) = self.lane(initial, gravity);
        SensingRun {
            on: true,
            estimate: ekf.state(initial.rotor_speeds),
            ekf,
            stats: EstimationAccumulator::new(),
            lanes: [Some(lane)],
        }
    }

    /// One vehicle's sensors and filter, from `initial`.
    pub(crate) fn lane(&self, initial: &State, gravity: f64) -> (SensorLane, Ekf) {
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
        let lane = SensorLane {
            gyro: Gyro::new(&s.gyro, imu_rate, self.seed),
            accelerometer: Accelerometer::new(&s.accelerometer, imu_rate, self.seed),
            position: s.position.map(|p| PositionSensor::new(&p, self.seed)),
            barometer: s.barometer.map(|b| Barometer::new(&b, self.seed)),
            magnetometer: s.magnetometer.map(|m| Magnetometer::new(&m, self.seed)),
            in_flight: VecDeque::with_capacity(in_flight),
            room: in_flight,
            next: [0; 3],
            config: self.clone(),
            gravity,
            readings: Readings::default(),
            last_fix: None,
        };
        let imu_period = self.ticks.imu_every as f64 * self.dt;
        // Whole samples per period (10 at 1 kHz), at least 1.
        let samples = (crate::estimation::COVARIANCE_PERIOD / imu_period + 1e-9).floor();
        let ekf = Ekf::new(initial, &self.estimator, noise, gravity)
            .with_covariance_every(samples.clamp(1.0, 1e6) as u32);
        (lane, ekf)
    }
}

/// A position fix on its way to the estimator.
#[derive(Debug, Clone, Copy)]
struct Fix {
    due: u64,
    measured: Vector3<f64>,
    estimate_then: Vector3<f64>,
}

/// One vehicle's sensors (each drawing from its own streams) and the fixes
/// on their way: the per-vehicle part of sensing, stepped lane by lane.
#[derive(Debug, Clone)]
pub(crate) struct SensorLane {
    config: Sensing,
    gravity: f64,
    gyro: Gyro,
    accelerometer: Accelerometer,
    position: Option<PositionSensor>,
    barometer: Option<Barometer>,
    magnetometer: Option<Magnetometer>,
    in_flight: VecDeque<Fix>,
    /// The most fixes in flight at once (a clone of the queue may hold less
    /// capacity).
    room: usize,
    /// The next tick each aiding sensor (position, barometer, magnetometer)
    /// samples at.
    next: [u64; 3],
    readings: Readings,
    /// The last position fix measured (what a frozen sensor repeats).
    last_fix: Option<Vector3<f64>>,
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

impl SensorLane {
    /// Whether aiding sensor `aid` (sampling every `n` ticks, 0: none)
    /// samples at `tick`, a multiple of `n`: a comparison with the next
    /// multiple, kept in [`SensorLane::next`] ([`multiple`]: no 64-bit
    /// division at each tick).
    #[inline(always)]
    fn due(&mut self, aid: usize, tick: u64) -> bool {
        let t = &self.config.ticks;
        let n = [t.position_every, t.barometer_every, t.magnetometer_every][aid];
        n > 0 && multiple(&mut self.next[aid], n, tick)
    }

    /// A correction of the position estimate moves the past estimates the
    /// fixes in flight will be compared with by as much.
    fn shift_in_flight(&mut self, dp: &Vector3<f64>) {
        for f in &mut self.in_flight {
            f.estimate_then += dp;
        }
    }

    /// How `sensor` has failed at `tick`, if it has.
    #[inline(always)]
    fn failed(&self, sensor: FailingSensor, tick: u64) -> Option<SensorFailure> {
        let o = &self.config.outages;
        if o.is_empty() {
            None
        } else {
            Outage::at(o, sensor, tick)
        }
    }
}

/// The sensors and the filter while a run flies: one vehicle (`f64`), or
/// the lanes of a batch block (each lane's sensors its own, the filter over
/// the lanes).
#[derive(Debug, Clone)]
pub struct SensingRun<T: Real = f64> {
    /// The lanes that fly on sensors.
    on: T::Mask,
    ekf: Ekf<T>,
    estimate: State<T>,
    stats: EstimationAccumulator<T>,
    lanes: T::Each<Option<SensorLane>>,
}

impl SensingRun {
    /// Senses the true `state` at `tick` and updates the estimate. `input`
    /// is the input last applied; the accelerometer reads the plant
    /// derivative's acceleration at `state` (eq. 4 takes the thrust from the
    /// rotor speeds, so the input does not change it), with the wind and
    /// loads `exogenous` when the run has them, so it feels drag and pushes.
    pub fn update(
        &mut self,
        tick: u64,
        state: &State,
        _input: &Input,
        vehicle: &Vehicle,
        environment: &Environment,
        exogenous: Option<&Exogenous>,
    ) {
        let plant = Plant::new(vehicle, environment);
        self.update_in(
            true,
            &[tick],
            state,
            None,
            &plant,
            exogenous.map(|x| (x, true)),
        );
    }

    /// The estimated state the controller reads.
    #[must_use]
    pub fn estimate(&self) -> &State {
        &self.estimate
    }

    /// The sensors' latest readings.
    #[must_use]
    pub fn readings(&self) -> &Readings {
        &self.lane().readings
    }

    /// The filter.
    #[must_use]
    pub fn ekf(&self) -> &Ekf {
        &self.ekf
    }

    fn lane(&self) -> &SensorLane {
        self.lanes[0]
            .as_ref()
            .expect("a run's sensing has its sensors")
    }

    /// The true gyroscope bias (for tests and logs), rad/s.
    #[must_use]
    pub fn gyro(&self) -> &Gyro {
        &self.lane().gyro
    }

    /// The true accelerometer bias (for tests and logs), m/s².
    #[must_use]
    pub fn accelerometer(&self) -> &Accelerometer {
        &self.lane().accelerometer
    }

    /// The estimation error statistics so far.
    #[must_use]
    pub fn summary(&self) -> EstimationSummary {
        self.stats.finish()
    }
}

impl SensingRun<V> {
    /// The lanes' sensing side by side: a lane with `None` flies on the true
    /// state (its filter is `filler`'s, never read).
    pub(crate) fn pack(lanes: [Option<(SensorLane, Ekf, State)>; LANES], filler: &Ekf) -> Self {
        let ekfs: [&Ekf; LANES] =
            core::array::from_fn(|i| lanes[i].as_ref().map_or(filler, |(_, e, _)| e));
        let ekf = Lanes::pack(ekfs);
        let on = crate::math::lanes::M::of(core::array::from_fn(|i| lanes[i].is_some()));
        let states: [State; LANES] = core::array::from_fn(|i| {
            lanes[i].as_ref().map_or_else(
                || filler.state(Vector4::zeros()),
                |(_, e, s)| e.state(s.rotor_speeds),
            )
        });
        let estimate = Lanes::pack(states.each_ref());
        let lanes = lanes.map(|l| l.map(|(s, _, _)| s));
        Self {
            on,
            ekf,
            estimate,
            stats: EstimationAccumulator::new(),
            lanes,
        }
    }

    /// Puts lane `i` back at its start (`lane`, its filter `ekf` at `state`),
    /// its statistics cleared.
    pub(crate) fn reset_lane(&mut self, i: usize, lane: Option<(SensorLane, Ekf, State)>) {
        if let Some((mut sensors, ekf, state)) = lane {
            if let Some(old) = self.lanes[i].take() {
                // Keep the queue's allocation.
                let mut queue = old.in_flight;
                queue.clear();
                sensors.in_flight = queue;
            }
            Lanes::repack(&mut self.ekf, i, &ekf);
            Lanes::repack(&mut self.estimate, i, &ekf.state(state.rotor_speeds));
            self.lanes[i] = Some(sensors);
        }
        let fresh = EstimationAccumulator::<f64>::new();
        Lanes::repack(&mut self.stats, i, &fresh);
    }

    /// Lane `i` as one vehicle's sensing (clones its sensors).
    pub(crate) fn unpack(&self, i: usize) -> Option<SensingRun> {
        let lane = self.lanes[i].clone()?;
        Some(SensingRun {
            on: true,
            ekf: Lanes::unpack(&self.ekf, i),
            estimate: Lanes::unpack(&self.estimate, i),
            stats: Lanes::unpack(&self.stats, i),
            lanes: [Some(lane)],
        })
    }
}

impl<T: Real> SensingRun<T> {
    /// The lanes that fly on sensors.
    #[inline(always)]
    pub(crate) fn on(&self) -> T::Mask {
        self.on
    }

    /// The estimate of each lane.
    #[inline(always)]
    pub(crate) fn estimates(&self) -> &State<T> {
        &self.estimate
    }

    /// [`SensingRun::update`] in the lanes `m`, lane `i` at tick `ticks[i]`,
    /// each rotor's share of thrust `effectiveness` (when a fault damaged
    /// one), the plant and the world's loads as the step's. A failed sensor (`faults.rs`) reports its last reading when
    /// frozen and nothing when it dropped out (the IMU then gives the
    /// filter no prediction).
    #[inline(always)]
    pub(crate) fn update_in(
        &mut self,
        m: T::Mask,
        ticks: &[u64],
        state: &State<T>,
        effectiveness: Option<&Vector4<T>>,
        plant: &Plant<T>,
        exogenous: Option<(&Exogenous<T>, T::Mask)>,
    ) {
        let on = m & self.on;
        if !on.any() {
            return;
        }
        let lanes = self.lanes.as_mut();
        // The IMU, and the prediction.
        let mut imu =
            due::<T>(on, lanes, ticks, |t| t.imu_every) & T::Mask::from_fn(|i| ticks[i] > 0);
        if imu.any() {
            // Eq. (4) reads the rotors' speeds, not their commands.
            let idle = Drive::idle(plant);
            let a_i = plant
                .derivative_driven(state, &idle, effectiveness, exogenous)
                .acceleration_i;
            let zero = T::splat(0.0);
            let mut gyro = Vector3::new(zero, zero, zero);
            let mut accelerometer = gyro;
            let mut dt = zero;
            let mut dropped = 0_u64;
            for (i, lane) in lanes.iter_mut().enumerate() {
                if let Some(l) = lane
                    && imu.lane(i)
                {
                    let truth: State = state.pick(i);
                    let tick = ticks[i];
                    let failed = l.failed(FailingSensor::Gyro, tick);
                    let w = reading(failed, l.readings.gyro_b, || l.gyro.measure(&truth.rates_b));
                    let failed = l.failed(FailingSensor::Accelerometer, tick);
                    let gravity = l.gravity;
                    let f = reading(failed, l.readings.specific_force_b, || {
                        l.accelerometer
                            .measure(&truth.attitude_ib, &a_i.pick(i), gravity)
                    });
                    let (Some(w), Some(f)) = (w, f) else {
                        dropped |= 1 << i;
                        continue;
                    };
                    gyro.place(i, &w);
                    accelerometer.place(i, &f);
                    l.readings.gyro_b = Some(w);
                    l.readings.specific_force_b = Some(f);
                    l.readings.imu_tick = tick;
                    dt.place(i, &(l.config.ticks.imu_every as f64 * l.config.dt));
                }
            }
            imu = imu & T::Mask::from_fn(|i| dropped & (1 << i) == 0);
            if imu.any() {
                self.ekf.predict_in(imu, &gyro, &accelerometer, dt);
            }
        }
        // Position fixes: measured on their ticks, fused `latency` later.
        let fixes = aid_due::<T>(on, lanes, ticks, POSITION);
        if fixes.any() {
            for (i, lane) in lanes.iter_mut().enumerate() {
                if let Some(l) = lane
                    && fixes.lane(i)
                    && l.position.is_some()
                    && l.in_flight.len() < l.room
                {
                    let truth: State = state.pick(i);
                    let failed = l.failed(FailingSensor::Position, ticks[i]);
                    let last = l.last_fix;
                    let Some(sensor) = l.position.as_mut() else {
                        continue;
                    };
                    let Some(measured) =
                        reading(failed, last, || sensor.measure(&truth.position_i))
                    else {
                        continue;
                    };
                    l.last_fix = Some(measured);
                    l.in_flight.push_back(Fix {
                        due: ticks[i] + l.config.ticks.position_latency,
                        measured,
                        estimate_then: self.ekf.position_i.pick(i),
                    });
                }
            }
        }
        let arrived = |lanes: &[Option<SensorLane>]| {
            T::Mask::from_fn(|i| {
                on.lane(i)
                    && lanes_ref(lanes, i)
                        .and_then(|l| l.in_flight.front())
                        .is_some_and(|f| f.due <= ticks[i])
            })
        };
        let mut baro = aid_due::<T>(on, lanes, ticks, BAROMETER);
        let mut compass = aid_due::<T>(on, lanes, ticks, MAGNETOMETER);
        // The covariance, where its period is up and before any fusion: once.
        let fusing = arrived(lanes) | baro | compass;
        self.ekf
            .predict_covariance_in(on & (self.ekf.covariance_due() | fusing));
        loop {
            let arrived = arrived(lanes);
            if !arrived.any() {
                break;
            }
            let zero = T::splat(0.0);
            let (mut z, mut then, mut std) = (
                Vector3::new(zero, zero, zero),
                Vector3::new(zero, zero, zero),
                Vector3::new(zero, zero, zero),
            );
            for (i, lane) in lanes.iter_mut().enumerate() {
                if let Some(l) = lane
                    && arrived.lane(i)
                    && let Some(fix) = l.in_flight.pop_front()
                {
                    z.place(i, &fix.measured);
                    then.place(i, &fix.estimate_then);
                    let p = l
                        .config
                        .sensors
                        .position
                        .expect("fixes come from a position sensor");
                    std.place(i, &p.noise_std);
                }
            }
            let dp = self.ekf.fuse_position_in(arrived, &z, &then, &std);
            shift(lanes, arrived, &dp);
        }
        // Barometer and magnetometer, on their ticks.
        if baro.any() {
            let (mut z, mut std) = (T::splat(0.0), T::splat(0.0));
            let mut dropped = 0_u64;
            for (i, lane) in lanes.iter_mut().enumerate() {
                if let Some(l) = lane
                    && baro.lane(i)
                    && let Some(b) = l.config.sensors.barometer
                {
                    let failed = l.failed(FailingSensor::Barometer, ticks[i]);
                    let last = l.readings.barometer_z;
                    let Some(sensor) = l.barometer.as_mut() else {
                        continue;
                    };
                    let Some(zi) =
                        reading(failed, last, || sensor.measure(state.position_i.z.pick(i)))
                    else {
                        dropped |= 1 << i;
                        continue;
                    };
                    l.readings.barometer_z = Some(zi);
                    z.place(i, &zi);
                    std.place(i, &b.noise_std);
                }
            }
            baro = baro & T::Mask::from_fn(|i| dropped & (1 << i) == 0);
            if baro.any() {
                let dp = self.ekf.fuse_altitude_in(baro, z, std);
                shift(lanes, baro, &dp);
            }
        }
        if compass.any() {
            let (mut psi, mut std) = (T::splat(0.0), T::splat(0.0));
            let mut dropped = 0_u64;
            for (i, lane) in lanes.iter_mut().enumerate() {
                if let Some(l) = lane
                    && compass.lane(i)
                    && let Some(mag) = l.config.sensors.magnetometer
                {
                    let failed = l.failed(FailingSensor::Magnetometer, ticks[i]);
                    let last = l.readings.heading;
                    let Some(sensor) = l.magnetometer.as_mut() else {
                        continue;
                    };
                    let Some(heading) =
                        reading(failed, last, || sensor.measure(&state.attitude_ib.pick(i)))
                    else {
                        dropped |= 1 << i;
                        continue;
                    };
                    l.readings.heading = Some(heading);
                    psi.place(i, &heading);
                    std.place(i, &mag.heading_std);
                }
            }
            compass = compass & T::Mask::from_fn(|i| dropped & (1 << i) == 0);
            if compass.any() {
                let dp = self.ekf.fuse_heading_in(compass, psi, std);
                shift(lanes, compass, &dp);
            }
        }
        self.estimate = select(on, self.ekf.state(state.rotor_speeds), self.estimate);
        self.stats.add(on, state, &self.estimate);
    }
}

/// A reading `measure()` gives, or what a sensor that has `failed`
/// reports instead: its `last` reading when frozen (a fresh one until it
/// has one), nothing when it dropped out.
#[inline(always)]
fn reading<X: Copy>(
    failed: Option<SensorFailure>,
    last: Option<X>,
    measure: impl FnOnce() -> X,
) -> Option<X> {
    match failed {
        None => Some(measure()),
        Some(SensorFailure::Dropout) => None,
        Some(SensorFailure::Freeze) => last.or_else(|| Some(measure())),
    }
}

fn lanes_ref(lanes: &[Option<SensorLane>], i: usize) -> Option<&SensorLane> {
    lanes[i].as_ref()
}

/// The lanes of `on` whose sensor, sampling every `period` ticks (0: none),
/// samples at their tick.
#[inline(always)]
fn due<T: Real>(
    on: T::Mask,
    lanes: &[Option<SensorLane>],
    ticks: &[u64],
    period: fn(&SensorTicks) -> u64,
) -> T::Mask {
    T::Mask::from_fn(|i| {
        on.lane(i)
            && lanes[i].as_ref().is_some_and(|l| {
                let e = period(&l.config.ticks);
                // `every`: no division for the sensors sampled at each tick.
                e > 0 && every(ticks[i], e)
            })
    })
}

/// Whether `tick` is a multiple of `n > 0`, `next` being the next multiple
/// at or after the last tick asked about (moved on when `tick` is one, set
/// again by a division only when the ticks jump ahead or back).
#[inline(always)]
fn multiple(next: &mut u64, n: u64, tick: u64) -> bool {
    if tick != *next && (tick > *next || tick + n <= *next) {
        resync(next, n, tick);
    }
    if tick == *next {
        *next += n;
        true
    } else {
        false
    }
}

/// The first multiple of `n` at or after `tick`, into `next`: out of line
/// (a jump of the ticks is rare), so that [`multiple`] inlines small.
#[cold]
#[inline(never)]
fn resync(next: &mut u64, n: u64, tick: u64) {
    *next = tick.div_ceil(n) * n;
}

/// The aiding sensors, by their index in [`SensorLane::next`].
const POSITION: usize = 0;
const BAROMETER: usize = 1;
const MAGNETOMETER: usize = 2;

/// The lanes of `on` whose aiding sensor `aid` samples at their tick
/// ([`SensorLane::due`]).
#[inline(always)]
fn aid_due<T: Real>(
    on: T::Mask,
    lanes: &mut [Option<SensorLane>],
    ticks: &[u64],
    aid: usize,
) -> T::Mask {
    // A plain loop, then a trivial `from_fn`: a closure this size inside
    // `from_fn` is left out of line (and so out of the batch's CPU build).
    let mut due = T::each(|_| false);
    for (i, (d, lane)) in due.as_mut().iter_mut().zip(lanes.iter_mut()).enumerate() {
        if let Some(l) = lane
            && on.lane(i)
        {
            *d = l.due(aid, ticks[i]);
        }
    }
    let due = due.as_ref();
    T::Mask::from_fn(|i| due[i])
}

/// Moves the fixes in flight of the lanes `m` by their correction `dp`.
#[inline(always)]
fn shift<T: Real>(lanes: &mut [Option<SensorLane>], m: T::Mask, dp: &Vector3<T>) {
    for (i, lane) in lanes.iter_mut().enumerate() {
        if let Some(l) = lane
            && m.lane(i)
        {
            l.shift_in_flight(&dp.pick(i));
        }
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

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EstimationAccumulator<T: Real> {
    n: T,
    position_sq: T,
    position_max: T,
    velocity_sq: T,
    attitude_sq: T,
    attitude_max: T,
}

lanes_fields!(EstimationAccumulator {
    n,
    position_sq,
    position_max,
    velocity_sq,
    attitude_sq,
    attitude_max
});

impl<T: Real> EstimationAccumulator<T> {
    fn new() -> Self {
        let zero = T::splat(0.0);
        Self {
            n: zero,
            position_sq: zero,
            position_max: zero,
            velocity_sq: zero,
            attitude_sq: zero,
            attitude_max: zero,
        }
    }

    #[inline(always)]
    fn add(&mut self, m: T::Mask, truth: &State<T>, estimate: &State<T>) {
        let dp = norm(&(estimate.position_i - truth.position_i));
        let dv = norm_squared(&(estimate.velocity_i - truth.velocity_i));
        let da = norm(&geodesic_error(&estimate.attitude_ib, &truth.attitude_ib));
        let s = |old: T, new: T| T::select(m, new, old);
        self.n = s(self.n, self.n + T::splat(1.0));
        self.position_sq = s(self.position_sq, self.position_sq + dp * dp);
        self.position_max = s(self.position_max, self.position_max.max(dp));
        self.velocity_sq = s(self.velocity_sq, self.velocity_sq + dv);
        self.attitude_sq = s(self.attitude_sq, self.attitude_sq + da * da);
        self.attitude_max = s(self.attitude_max, self.attitude_max.max(da));
    }
}

impl EstimationAccumulator<f64> {
    fn finish(&self) -> EstimationSummary {
        let n = self.n.max(1.0);
        EstimationSummary {
            rms_position_estimate_error: (self.position_sq / n).sqrt(),
            max_position_estimate_error: self.position_max,
            rms_velocity_estimate_error: (self.velocity_sq / n).sqrt(),
            rms_attitude_estimate_error: (self.attitude_sq / n).sqrt(),
            max_attitude_estimate_error: self.attitude_max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::multiple;

    #[test]
    fn the_next_multiple_says_what_the_remainder_says() {
        for n in 1..8u64 {
            let mut next = 0;
            let mut ticks: Vec<u64> = (0..40).collect();
            // Jumps ahead, back (a reset), back by exactly n, and repeats.
            ticks.extend([100, 101, 3, 4, 4, 57, 57 - n, 60, 0, 1, 2, 999, 1000]);
            for t in ticks {
                assert_eq!(multiple(&mut next, n, t), t % n == 0, "n {n} tick {t}");
            }
        }
    }
}
