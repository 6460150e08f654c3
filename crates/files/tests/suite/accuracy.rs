//! The estimator's accuracy over a fixed sweep, against the figures of the
//! estimator it replaced: a faster filter must not be a worse one.
//!
//! Each noisy built-in is flown [`RUNS`] times for [`SECONDS`] s (seeds
//! `sim.seed + i`, all in one batch: the same flights as `Simulation::run`,
//! bit for bit), and the sweep's mean of each run's RMS position, velocity
//! and attitude estimate error is compared with the mean the previous
//! filter gave on the same sweep (quatcopter before 2026-12-22: the
//! covariance predicted at every 1 ms IMU sample), pinned below with its
//! standard deviation over the runs.
//!
//! The sensors' random streams did not change, so each run meets the same
//! noise as before and only the filter moves its figures. A figure may be
//! at most [`TOLERANCE`] above the pinned mean (one-sided: better is always
//! fine); the test prints each change, in per cent and in standard errors
//! of a sweep mean (`σ/√RUNS`: the scale a change of the noise streams
//! would move the means on, for which three of them would be the bound).

use quatcopter_core::batch::{Batch, VehicleSpec};

/// Runs per scenario.
const RUNS: usize = 128;
/// Flight time of each run, s.
const SECONDS: f64 = 30.0;
/// How much worse a mean may be, as a fraction of it.
const TOLERANCE: f64 = 0.01;

/// A figure of the previous filter: `(what, mean, std over the runs)`.
type Figure = (&'static str, f64, f64);

/// `(scenario, its figures)` of the previous filter.
const BEFORE: [(&str, [Figure; 3]); 2] = [
    (
        "paper-circle-noisy",
        [
            ("rms position estimate error, m", 1.941912e-02, 1.443e-03),
            ("rms velocity estimate error, m/s", 3.306100e-02, 4.547e-03),
            ("rms attitude estimate error, rad", 4.477715e-03, 7.302e-04),
        ],
    ),
    (
        "paper-circle-turbulence-noisy",
        [
            ("rms position estimate error, m", 1.942272e-02, 1.443e-03),
            ("rms velocity estimate error, m/s", 3.306824e-02, 4.550e-03),
            ("rms attitude estimate error, rad", 4.492703e-03, 7.299e-04),
        ],
    ),
];

/// Mean and standard deviation (over the runs) of each figure of `name`'s sweep.
fn sweep(name: &str) -> [(f64, f64); 3] {
    let text = quatcopter_files::builtin::get(name).unwrap();
    let s = quatcopter_scenario::parse(text, name).unwrap();
    let dt = s.simulation().clock().dt();
    let specs: Vec<_> = (0..RUNS)
        .map(|i| {
            VehicleSpec::from_simulation(s.simulation(), s.initial(), s.seed() + i as u64).unwrap()
        })
        .collect();
    let mut batch = Batch::new(dt, &specs).unwrap();
    batch.run((SECONDS / dt).round() as u64);
    let mut figures = [[0.0; RUNS]; 3];
    for v in 0..RUNS {
        let o = batch.outcome(v);
        assert!(o.status.is_ok(), "{name} run {v}: {:?}", o.status);
        let e = o
            .summary
            .estimation
            .expect("the noisy built-ins fly on the EKF");
        let run = [
            e.rms_position_estimate_error,
            e.rms_velocity_estimate_error,
            e.rms_attitude_estimate_error,
        ];
        for (f, x) in figures.iter_mut().zip(run) {
            f[v] = x;
        }
    }
    figures.map(|x| {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
        (mean, var.sqrt())
    })
}

#[test]
fn the_estimator_is_no_less_accurate_than_before() {
    let mut worse = Vec::new();
    for (name, before) in BEFORE {
        let now = sweep(name);
        for ((figure, mean, std), (got, got_std)) in before.iter().zip(now) {
            let tolerance = TOLERANCE * mean;
            println!(
                "{name}: {figure}: {got:.6e} (σ {got_std:.3e}), before {mean:.6e} (σ {std:.3e}); \
                 {:+.3} % (allowed {:+.1} %), {:+.2} standard errors of a sweep mean",
                100.0 * (got / mean - 1.0),
                100.0 * TOLERANCE,
                (got - mean) / (std / (RUNS as f64).sqrt())
            );
            if got > mean + tolerance {
                worse.push(format!(
                    "{name}: {figure} {got:.6e} is worse than before: {mean:.6e} + {tolerance:.3e}"
                ));
            }
        }
    }
    assert!(worse.is_empty(), "{worse:#?}");
}
