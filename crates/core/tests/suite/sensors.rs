//! The virtual sensors: their noise has the statistics their parameters
//! say, is deterministic in the seed, and the physics they measure is right.
//!
//! Tolerances come from the sample count: the sample variance of `n`
//! Gaussian draws has a relative standard error `√(2/(n−1))`; every check
//! allows 5 of those (a false failure once in ~1.7 million runs), so a
//! variance off by a factor `√rate` or 2 cannot pass.

use core::f64::consts::PI;

use quatcopter_core::nalgebra::{UnitQuaternion, Vector3};
use quatcopter_core::sensors::{
    Accelerometer, AccelerometerParams, Barometer, BarometerParams, Gyro, GyroParams, Magnetometer,
    MagnetometerParams, NoiseSource, PositionParams, PositionSensor, discrete_std, heading,
    specific_force_b, streams, wrap_angle,
};

/// Relative tolerance on a sample variance of `n` draws: 5 standard errors.
fn variance_tolerance(n: usize) -> f64 {
    5.0 * (2.0 / (n as f64 - 1.0)).sqrt()
}

/// Mean and (unbiased) variance.
fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, v)
}

fn assert_variance(samples: &[f64], expected: f64, what: &str) {
    let (m, v) = mean_var(samples);
    let tol = variance_tolerance(samples.len());
    assert!(
        (v / expected - 1.0).abs() < tol,
        "{what}: variance {v:.6e}, expected {expected:.6e} (tolerance {:.2} %)",
        tol * 100.0
    );
    // The mean of n draws has standard error σ/√n.
    let se = (expected / samples.len() as f64).sqrt();
    assert!(
        m.abs() < 5.0 * se,
        "{what}: mean {m:e}, standard error {se:e}"
    );
}

const N: usize = 200_000;
const RATE: f64 = 1000.0;

#[test]
fn gyro_white_noise_has_variance_density_squared_times_rate() {
    let p = GyroParams {
        bias_random_walk: 0.0,
        ..GyroParams::default()
    };
    let mut g = Gyro::new(&p, RATE, 7);
    let truth = Vector3::new(0.3, -0.2, 1.0);
    let m: Vec<Vector3<f64>> = (0..N).map(|_| g.measure(&truth) - truth).collect();
    let expected = p.noise_density * p.noise_density * RATE;
    assert!((discrete_std(p.noise_density, RATE).powi(2) - expected).abs() < 1e-18);
    for axis in 0..3 {
        let x: Vec<f64> = m.iter().map(|v| v[axis]).collect();
        assert_variance(&x, expected, &format!("gyro axis {axis}"));
    }
}

#[test]
fn accelerometer_white_noise_has_variance_density_squared_times_rate() {
    let p = AccelerometerParams {
        bias_random_walk: 0.0,
        ..AccelerometerParams::default()
    };
    let rate = 400.0;
    let mut a = Accelerometer::new(&p, rate, 3);
    let q = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let acc = Vector3::new(1.0, 0.5, -2.0);
    let truth = specific_force_b(&q, &acc, 9.81);
    let m: Vec<Vector3<f64>> = (0..N).map(|_| a.measure(&q, &acc, 9.81) - truth).collect();
    for axis in 0..3 {
        let x: Vec<f64> = m.iter().map(|v| v[axis]).collect();
        assert_variance(
            &x,
            p.noise_density * p.noise_density * rate,
            &format!("accelerometer axis {axis}"),
        );
    }
}

#[test]
fn position_barometer_and_compass_noise_have_their_deviations() {
    let p = PositionParams {
        noise_std: Vector3::new(0.02, 0.5, 1.5),
        ..PositionParams::default()
    };
    let mut s = PositionSensor::new(&p, 11);
    let r = Vector3::new(3.0, -1.0, 2.0);
    let m: Vec<Vector3<f64>> = (0..N).map(|_| s.measure(&r) - r).collect();
    for axis in 0..3 {
        let x: Vec<f64> = m.iter().map(|v| v[axis]).collect();
        assert_variance(
            &x,
            p.noise_std[axis].powi(2),
            &format!("position axis {axis}"),
        );
    }

    let b = BarometerParams::default();
    let mut baro = Barometer::new(&b, 11);
    let x: Vec<f64> = (0..N).map(|_| baro.measure(2.0) - 2.0).collect();
    assert_variance(&x, b.noise_std.powi(2), "barometer");

    let mp = MagnetometerParams::default();
    let mut mag = Magnetometer::new(&mp, 11);
    let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.7);
    let x: Vec<f64> = (0..N).map(|_| mag.measure(&q) - 0.7).collect();
    assert_variance(&x, mp.heading_std.powi(2), "magnetometer heading");
}

/// The bias of each of `seeds` gyros after `steps` samples at `rate`.
fn gyro_biases(params: &GyroParams, rate: f64, seeds: u64, steps: usize) -> Vec<Vec<f64>> {
    let checkpoints = [steps / 4, steps];
    let mut out = vec![Vec::new(); checkpoints.len()];
    for seed in 0..seeds {
        let mut g = Gyro::new(params, rate, seed);
        for k in 1..=steps {
            g.measure(&Vector3::zeros());
            for (c, &at) in checkpoints.iter().enumerate() {
                if k == at {
                    out[c].extend(g.noise().bias().iter());
                }
            }
        }
    }
    out
}

#[test]
fn gyro_bias_random_walk_variance_grows_as_k_squared_t() {
    let p = GyroParams {
        noise_density: 0.0,
        initial_bias: Vector3::zeros(),
        ..GyroParams::default()
    };
    let rate = 200.0;
    let steps = 400; // 2 s
    let biases = gyro_biases(&p, rate, 3000, steps);
    for (samples, t) in biases.iter().zip([0.5, 2.0]) {
        assert_variance(
            samples,
            p.bias_random_walk * p.bias_random_walk * t,
            &format!("gyro bias at t = {t} s"),
        );
    }
}

#[test]
fn accelerometer_bias_random_walk_variance_grows_as_k_squared_t() {
    let p = AccelerometerParams {
        noise_density: 0.0,
        initial_bias: Vector3::new(0.1, 0.0, 0.0),
        ..AccelerometerParams::default()
    };
    let rate = 100.0;
    let t = 3.0;
    let mut samples = Vec::new();
    for seed in 0..3000 {
        let mut a = Accelerometer::new(&p, rate, seed);
        for _ in 0..(t * rate) as usize {
            a.measure(&UnitQuaternion::identity(), &Vector3::zeros(), 9.81);
        }
        let b = a.noise().bias() - p.initial_bias;
        samples.extend(b.iter());
    }
    assert_variance(
        &samples,
        p.bias_random_walk.powi(2) * t,
        "accelerometer bias",
    );
}

#[test]
fn same_seed_same_numbers_other_seed_or_stream_other_numbers() {
    let draw = |seed, stream| {
        let mut s = NoiseSource::new(seed, stream);
        (0..1000)
            .map(|_| s.normal().to_bits())
            .collect::<Vec<u64>>()
    };
    assert_eq!(draw(5, streams::GYRO_NOISE), draw(5, streams::GYRO_NOISE));
    assert_ne!(draw(5, streams::GYRO_NOISE), draw(6, streams::GYRO_NOISE));
    assert_ne!(draw(5, streams::GYRO_NOISE), draw(5, streams::GYRO_BIAS));

    // Two streams of one seed are uncorrelated: |ρ| < 5/√n.
    let a: Vec<f64> = draw(5, streams::GYRO_NOISE)
        .into_iter()
        .map(f64::from_bits)
        .collect();
    let b: Vec<f64> = draw(5, streams::ACCELEROMETER_NOISE)
        .into_iter()
        .map(f64::from_bits)
        .collect();
    let rho = a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>() / a.len() as f64;
    assert!(rho.abs() < 5.0 / (a.len() as f64).sqrt(), "ρ = {rho}");

    let ids = [
        streams::GYRO_NOISE,
        streams::GYRO_BIAS,
        streams::ACCELEROMETER_NOISE,
        streams::ACCELEROMETER_BIAS,
        streams::POSITION_NOISE,
        streams::BAROMETER_NOISE,
        streams::MAGNETOMETER_NOISE,
    ];
    for (i, a) in ids.iter().enumerate() {
        for b in &ids[i + 1..] {
            assert_ne!(a, b, "stream ids must be distinct");
        }
    }
}

#[test]
fn gyro_samples_are_bit_identical_for_the_same_seed() {
    let p = GyroParams {
        initial_bias: Vector3::new(0.01, 0.0, -0.01),
        ..GyroParams::default()
    };
    let run = |seed| {
        let mut g = Gyro::new(&p, RATE, seed);
        (0..500)
            .flat_map(|k| {
                let m = g.measure(&Vector3::new(k as f64 * 1e-3, 0.0, 0.0));
                [m.x.to_bits(), m.y.to_bits(), m.z.to_bits()]
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1), run(2));
}

#[test]
fn accelerometer_reads_specific_force_in_the_body_frame() {
    let g = 9.81;
    // At rest and level: +g along body z.
    let f = specific_force_b(&UnitQuaternion::identity(), &Vector3::zeros(), g);
    assert_eq!(f, Vector3::new(0.0, 0.0, g));
    // In free fall: nothing.
    let q = UnitQuaternion::from_euler_angles(0.4, -1.0, 2.0);
    let f = specific_force_b(&q, &Vector3::new(0.0, 0.0, -g), g);
    assert!(f.norm() < 1e-15);
    // At rest rolled by 90° about x: gravity's reaction along body +y.
    let q = UnitQuaternion::from_euler_angles(PI / 2.0, 0.0, 0.0);
    let f = specific_force_b(&q, &Vector3::zeros(), g);
    assert!((f - Vector3::new(0.0, g, 0.0)).norm() < 1e-12, "{f}");
    // Accelerating at 2 m/s² along inertial x, yawed by 90°: along body −y.
    let q = UnitQuaternion::from_euler_angles(0.0, 0.0, PI / 2.0);
    let f = specific_force_b(&q, &Vector3::new(2.0, 0.0, 0.0), g);
    assert!((f - Vector3::new(0.0, -2.0, g)).norm() < 1e-12, "{f}");
}

#[test]
fn heading_is_the_zyx_yaw_and_wraps() {
    for yaw in [-3.0, -1.0, 0.0, 0.7, 3.1] {
        let q = UnitQuaternion::from_euler_angles(0.3, -0.4, yaw);
        assert!((heading(&q) - yaw).abs() < 1e-12);
    }
    assert!((wrap_angle(2.0 * PI + 0.5) - 0.5).abs() < 1e-12);
    assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
    assert!((wrap_angle(-3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-12);
}
