//! The paper's circle flown through sensors and the estimator
//! (`scenarios/paper-circle-noisy.toml`), and the `[sensors]` schema.

use quatcopter_core::math::quaternion::geodesic_error;
use quatcopter_core::sim::{Outcome, Sample};
use quatcopter_scenario::{Scenario, parse};

const NOISY: &str = include_str!("../../../../scenarios/paper-circle-noisy.toml");
const CIRCLE: &str = include_str!("../../../../scenarios/paper-circle.toml");

/// Per log row: t, tracking error, position and attitude estimate errors,
/// and the bits of the estimate.
struct Row {
    t: f64,
    tracking: f64,
    position_estimate: f64,
    attitude_estimate: f64,
    bits: [u64; 7],
}

fn fly(s: &Scenario) -> (Outcome, Vec<Row>) {
    let mut rows = Vec::new();
    let outcome = s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        let e = x
            .estimate
            .expect("sensors fly: the sample carries the estimate");
        let q = e.attitude_ib.quaternion();
        rows.push(Row {
            t: x.time,
            tracking: (x.state.position_i - x.reference.position().unwrap()).norm(),
            position_estimate: (e.position_i - x.state.position_i).norm(),
            attitude_estimate: geodesic_error(&e.attitude_ib, &x.state.attitude_ib).norm(),
            bits: [
                e.position_i.x.to_bits(),
                e.position_i.y.to_bits(),
                e.position_i.z.to_bits(),
                q.w.to_bits(),
                q.i.to_bits(),
                q.j.to_bits(),
                q.k.to_bits(),
            ],
        });
    });
    (outcome, rows)
}

#[test]
fn the_noisy_circle_flies_on_the_estimate_and_the_estimate_tracks_the_truth() {
    let s = parse(NOISY, "paper-circle-noisy.toml").unwrap();
    assert!(s.simulation().sensing().is_some());
    let (outcome, rows) = fly(&s);
    assert!(outcome.status.is_ok(), "{:?}", outcome.status);
    let tenth = s.simulation().clock().duration() / 10.0;
    let max_after = rows
        .iter()
        .filter(|r| r.t >= tenth)
        .map(|r| r.tracking)
        .fold(0.0, f64::max);
    let sm = &outcome.summary;
    let est = sm.estimation.expect("estimation statistics");
    eprintln!(
        "noisy circle: tracking rms {:.3} m, max after T/10 {max_after:.3} m; estimate: position rms {:.4} m (max {:.4}), velocity rms {:.4} m/s, attitude rms {:.4} rad (max {:.4})",
        sm.rms_position_error.unwrap(),
        est.rms_position_estimate_error,
        est.max_position_estimate_error,
        est.rms_velocity_estimate_error,
        est.rms_attitude_estimate_error,
        est.max_attitude_estimate_error,
    );
    // It flies the circle: the noiseless run trails it by 0.16 m; through the
    // sensors it stays within half a metre.
    assert!(
        max_after < 0.5,
        "max tracking error after T/10 {max_after} m"
    );
    assert!(sm.rms_position_error.unwrap() < 0.35);
    // It turns once about z, as the noiseless circle does (6.262 rad).
    assert!(
        (sm.total_rotation.z - 6.262).abs() < 0.05,
        "{}",
        sm.total_rotation.z
    );
    // The position estimate is better than one fix: the fixes have
    // σ = (0.02, 0.02, 0.03) m, i.e. an rms 3-D error of 0.041 m.
    let fix_rms = (0.02f64.powi(2) * 2.0 + 0.03f64.powi(2)).sqrt();
    assert!(est.rms_position_estimate_error < 0.6 * fix_rms, "{est:?}");
    // The attitude estimate stays within 1.7° and is mostly within 0.6°.
    assert!(est.max_attitude_estimate_error < 0.03, "{est:?}");
    assert!(est.rms_attitude_estimate_error < 0.01, "{est:?}");
    // The summary's statistics are those of the rows (every tick vs every
    // log row: the same order of magnitude).
    let row_max = rows.iter().map(|r| r.position_estimate).fold(0.0, f64::max);
    assert!(row_max <= est.max_position_estimate_error + 1e-12);
    let att_max = rows.iter().map(|r| r.attitude_estimate).fold(0.0, f64::max);
    assert!(att_max <= est.max_attitude_estimate_error + 1e-12);
}

#[test]
fn same_seed_same_estimate_bits_other_seed_other_noise() {
    let short = |seed| {
        let text = NOISY
            .replace("duration = 60.0", "duration = 3.0")
            .replace("seed = 1", &format!("seed = {seed}"));
        let s = parse(&text, "noisy.toml").unwrap();
        fly(&s).1.into_iter().map(|r| r.bits).collect::<Vec<_>>()
    };
    let a = short(1);
    assert_eq!(a, short(1));
    assert_ne!(a, short(2));
}

#[test]
fn other_seeds_fly_the_circle_too() {
    for seed in [2, 3] {
        let text = NOISY
            .replace("duration = 60.0", "duration = 30.0")
            .replace("seed = 1", &format!("seed = {seed}"));
        let s = parse(&text, "noisy.toml").unwrap();
        let (outcome, rows) = fly(&s);
        assert!(outcome.status.is_ok());
        let max_after = rows
            .iter()
            .filter(|r| r.t >= 3.0)
            .map(|r| r.tracking)
            .fold(0.0, f64::max);
        assert!(max_after < 0.5, "seed {seed}: {max_after} m");
    }
}

#[test]
fn without_sensors_the_controller_reads_the_truth() {
    let s = parse(CIRCLE, "paper-circle.toml").unwrap();
    assert!(s.simulation().sensing().is_none());
    let mut saw_estimate = false;
    let short = CIRCLE.replace("duration = 60.0", "duration = 0.5");
    let s2 = parse(&short, "c.toml").unwrap();
    let outcome = s2.simulation().run(s2.initial(), &mut |x: &Sample<'_>| {
        saw_estimate |= x.estimate.is_some();
    });
    assert!(!saw_estimate);
    assert!(outcome.summary.estimation.is_none());
    assert!(!s.to_toml().contains("[sensors"));
}

#[test]
fn every_sensor_key_defaults_and_check_prints_them() {
    let base = CIRCLE.to_owned() + "\n[sensors]\n[sensors.position]\n";
    let s = parse(&base, "c.toml").unwrap();
    let printed = s.to_toml();
    for key in [
        "imu_rate = 1000.0",
        "[sensors.gyro]",
        "[sensors.accelerometer]",
        "[sensors.position]",
        "noise_density",
        "bias_random_walk",
        "latency = 0.0",
    ] {
        assert!(printed.contains(key), "{key} missing from\n{printed}");
    }
    // The printed file parses back to the same scenario.
    let again = parse(&printed, "printed.toml").unwrap();
    assert_eq!(again.resolved(), s.resolved());
    assert_eq!(again.simulation().sensing(), s.simulation().sensing());
    // The accelerometer's defaults are its own, not the gyro's.
    let cfg = s.simulation().sensing().unwrap();
    assert!(cfg.sensors().accelerometer.noise_density > 5.0 * cfg.sensors().gyro.noise_density);
}

fn error_of(extra: &str) -> quatcopter_scenario::ScenarioError {
    let text = CIRCLE.to_owned() + extra;
    parse(&text, "bad.toml").unwrap_err()
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn bad_sensor_input_names_key_file_and_line() {
    let cases = [
        (
            "\n[sensors.gyro]\nnoise_densty = 1e-4\n",
            "noise_densty",
            "sensors.gyro",
        ),
        (
            "\n[sensors]\nimu_rate = 300.0\n",
            "imu_rate = 300.0",
            "sensors.imu_rate",
        ),
        (
            "\n[sensors.accelerometer]\nnoise_density = -1.0\n",
            "noise_density = -1.0",
            "sensors.accelerometer.noise_density",
        ),
        (
            "\n[sensors.position]\nlatency = 0.0005\n",
            "latency = 0.0005",
            "sensors.position.latency",
        ),
        (
            "\n[sensors.position]\nnoise_std = [0.1, -0.1, 0.1]\n",
            "noise_std = [0.1, -0.1, 0.1]",
            "sensors.position.noise_std",
        ),
        (
            "\n[sensors.barometer]\nrate = 0.0\n",
            "rate = 0.0",
            "sensors.barometer.rate",
        ),
        (
            "\n[sensors.magnetometer]\nheading_std = inf\n",
            "heading_std = inf",
            "sensors.magnetometer.heading_std",
        ),
        (
            "\n[sensors]\n[estimator]\ninitial_attitude_std = 0.0\n",
            "initial_attitude_std = 0.0",
            "estimator.initial_attitude_std",
        ),
        (
            "\n[estimator]\nkind = \"ekf\"\n",
            "[estimator]",
            "estimator",
        ),
        (
            "\n[sensors]\n[estimator]\nkind = \"ukf\"\n",
            "kind = \"ukf\"",
            "estimator.kind",
        ),
    ];
    for (extra, needle, key) in cases {
        let text = CIRCLE.to_owned() + extra;
        let e = error_of(extra);
        assert_eq!(e.file, "bad.toml");
        assert!(
            e.key.as_deref().is_some_and(|k| k.starts_with(key)),
            "{extra}: key {:?}, message {}",
            e.key,
            e.message
        );
        assert_eq!(e.line, Some(line_of(&text, needle)), "{extra}: {e}");
    }
}
