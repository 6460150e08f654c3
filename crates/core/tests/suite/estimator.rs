//! The estimator: it converges on what its sensors observe, handles fix
//! latency, and stays close to the truth.
//!
//! The truth here is analytic (constant velocity, level, rotors at hover so
//! that the plant's acceleration is zero), fed through
//! [`SensingRun::update`] exactly as the simulation loop does.

use quatcopter_core::dynamics::{Input, State};
use quatcopter_core::estimation::{Ekf, EstimatorConfig, ImuNoiseModel};
use quatcopter_core::math::quaternion::geodesic_error;
use quatcopter_core::nalgebra::{UnitQuaternion, Vector3, Vector4};
use quatcopter_core::sensors::{MagnetometerParams, PositionParams, SensorsConfig, heading};
use quatcopter_core::sim::{Clock, Sensing};

const DT: f64 = 0.001;

/// The truth at time `t`: level, at `(0, 0, 2) + v t`, rotors at hover.
fn cruising(t: f64, v: &Vector3<f64>, hover: f64) -> State {
    State {
        position_i: Vector3::new(0.0, 0.0, 2.0) + v * t,
        velocity_i: *v,
        attitude_ib: UnitQuaternion::identity(),
        rates_b: Vector3::zeros(),
        rotor_speeds: Vector4::repeat(hover),
    }
}

/// Flies the truth `cruising(v)` for `duration` s through `sensors`;
/// returns the position errors after `settle` s and the largest attitude
/// error.
fn fly(
    sensors: SensorsConfig,
    v: Vector3<f64>,
    duration: f64,
    settle: f64,
) -> (Vec<Vector3<f64>>, f64) {
    let vehicle = crate::common::vehicle();
    let env = crate::common::earth();
    let hover = vehicle.hover_speed(env.gravity());
    let clock = Clock::new(DT, duration, 100.0, None).unwrap();
    let sensing = Sensing::new(sensors, EstimatorConfig::default(), 42, &clock).unwrap();
    let input = Input {
        voltages: Vector4::repeat(hover / vehicle.motor().idle_speed()),
    };
    let mut run = sensing.start(&cruising(0.0, &v, hover), env.gravity());
    let mut errors = Vec::new();
    let mut max_attitude: f64 = 0.0;
    for tick in 0..=clock.steps() {
        let t = clock.time(tick);
        let truth = cruising(t, &v, hover);
        run.update(tick, &truth, &input, &vehicle, &env, None);
        let e = run.estimate();
        if t >= settle {
            errors.push(e.position_i - truth.position_i);
            let a = geodesic_error(&e.attitude_ib, &truth.attitude_ib);
            max_attitude = max_attitude.max(a.norm());
        }
    }
    (errors, max_attitude)
}

fn rms(errors: &[Vector3<f64>], axis: usize) -> f64 {
    (errors.iter().map(|e| e[axis] * e[axis]).sum::<f64>() / errors.len() as f64).sqrt()
}

fn mean(errors: &[Vector3<f64>], axis: usize) -> f64 {
    errors.iter().map(|e| e[axis]).sum::<f64>() / errors.len() as f64
}

fn gnss(std: f64, latency: f64) -> SensorsConfig {
    SensorsConfig {
        position: Some(PositionParams {
            noise_std: Vector3::repeat(std),
            rate: 10.0,
            latency,
        }),
        magnetometer: Some(MagnetometerParams::default()),
        ..SensorsConfig::default()
    }
}

#[test]
fn position_estimate_is_better_than_the_fixes_it_is_built_from() {
    let std = 0.1;
    let (errors, max_attitude) = fly(gnss(std, 0.0), Vector3::zeros(), 30.0, 10.0);
    for axis in 0..3 {
        let r = rms(&errors, axis);
        // The IMU carries the estimate between fixes: the fixes' noise is
        // averaged down, well below σ = 0.1 m.
        assert!(r < 0.5 * std, "axis {axis}: rms {r:.4} m");
    }
    // Once the filter has settled, tilt and heading stay within 10 mrad
    // (0.6°; tilt is seen only through the fixes, so their noise leaks in).
    assert!(max_attitude < 1e-2, "attitude error {max_attitude:.5} rad");
}

#[test]
fn a_late_fix_is_compared_with_the_estimate_of_its_own_instant() {
    // At 2 m/s a fix 0.2 s late is 0.4 m behind the vehicle; fused as if it
    // were current it would drag the estimate back by about that much.
    let v = Vector3::new(2.0, -1.0, 0.0);
    let (errors, _) = fly(gnss(0.02, 0.2), v, 20.0, 3.0);
    for axis in 0..3 {
        let m = mean(&errors, axis);
        let r = rms(&errors, axis);
        assert!(m.abs() < 0.01, "axis {axis}: mean error {m:.4} m");
        assert!(r < 0.02, "axis {axis}: rms error {r:.4} m");
    }
}

#[test]
fn without_aiding_the_position_dead_reckons_and_drifts() {
    // No position sensor: nothing bounds the error, and the IMU's noise and
    // bias walk make it grow (this checks that fixes are what holds it).
    let sensors = SensorsConfig::default();
    let (errors, _) = fly(sensors, Vector3::zeros(), 30.0, 0.0);
    let last = errors.last().unwrap().norm();
    let (aided, _) = fly(gnss(0.1, 0.0), Vector3::zeros(), 30.0, 0.0);
    assert!(last > 10.0 * aided.last().unwrap().norm(), "drift {last} m");
}

#[test]
fn compass_corrects_a_heading_error_at_any_tilt() {
    // Start 0.3 rad off in heading, rolled and pitched; perfect gyro and
    // accelerometer; perfect compass: the heading converges to the truth
    // (a wrong sign or axis in the heading Jacobian would not).
    let truth = UnitQuaternion::from_euler_angles(0.4, -0.3, 1.0);
    let start = State {
        attitude_ib: UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3) * truth,
        ..State::at_rest(Vector3::zeros(), 0.0)
    };
    let config = EstimatorConfig {
        initial_attitude_std: 0.5,
        ..EstimatorConfig::default()
    };
    let noise = ImuNoiseModel {
        gyro_noise_density: 1e-4,
        gyro_bias_random_walk: 0.0,
        accelerometer_noise_density: 1e-3,
        accelerometer_bias_random_walk: 0.0,
    };
    let mut ekf = Ekf::new(&start, &config, noise, 9.81);
    let f = truth.inverse_transform_vector(&Vector3::new(0.0, 0.0, 9.81));
    for k in 0..2000 {
        ekf.predict(&Vector3::zeros(), &f, DT);
        if k % 20 == 0 {
            ekf.fuse_heading(heading(&truth), 0.01);
        }
    }
    let est = ekf.state(Vector4::zeros()).attitude_ib;
    let yaw_error = (heading(&est) - heading(&truth)).abs();
    assert!(yaw_error < 2e-3, "heading error {yaw_error}");
}

#[test]
fn gyro_bias_is_learned() {
    let sensors = SensorsConfig {
        gyro: quatcopter_core::sensors::GyroParams {
            initial_bias: Vector3::new(0.004, -0.003, 0.005),
            ..Default::default()
        },
        ..gnss(0.02, 0.0)
    };
    let vehicle = crate::common::vehicle();
    let env = crate::common::earth();
    let hover = vehicle.hover_speed(env.gravity());
    let clock = Clock::new(DT, 60.0, 100.0, None).unwrap();
    let sensing = Sensing::new(sensors, EstimatorConfig::default(), 9, &clock).unwrap();
    let input = Input {
        voltages: Vector4::repeat(hover / vehicle.motor().idle_speed()),
    };
    let truth = cruising(0.0, &Vector3::zeros(), hover);
    let mut run = sensing.start(&truth, env.gravity());
    for tick in 0..=clock.steps() {
        run.update(tick, &truth, &input, &vehicle, &env, None);
    }
    let error = run.ekf().gyro_bias_b() - run.gyro().noise().bias();
    // Roll/pitch rate bias through the tilt it causes, yaw through the compass.
    assert!(error.norm() < 5e-4, "bias error {error} rad/s");
}
