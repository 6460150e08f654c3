//! Wind against known answers: Dryden intensities and spectra, the gust's
//! shape and its rejection, determinism across seeds.

use core::f64::consts::PI;

use nalgebra::Vector3;
use quatcopter_core::control::{Cascade, CascadeConfig, Gains};
use quatcopter_core::dynamics::{Aero, State};
use quatcopter_core::environment::Environment;
use quatcopter_core::environment::wind::{
    Dryden, DrydenAltitude, DrydenConfig, DrydenScales, Gust, GustShape, Wind, WindConfig,
};
use quatcopter_core::sim::{Clock, Sample, Simulation};
use quatcopter_core::trajectory::{Hover, Trajectory};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use crate::common::{earth, vehicle};

/// Sampling step of the spectral test, s.
const H: f64 = 0.01;
/// Fixed evaluation altitude, m (20 ft is about 6 m).
const ALTITUDE: f64 = 6.0;
/// `W20`, m/s (15 kt: MIL-F-8785C's "light" low-altitude turbulence).
const W20: f64 = 7.5;
/// Advection speed, m/s.
const V: f64 = 5.0;

fn config(seed: u64) -> DrydenConfig {
    DrydenConfig::new(W20, DrydenAltitude::Fixed(ALTITUDE), 0.6, V, seed).unwrap()
}

/// `n` samples of the turbulence, rotated back into the (u, v, w) frame.
fn series(seed: u64, n: usize) -> [Vec<f64>; 3] {
    let cfg = config(seed);
    let mut d = Dryden::new(&cfg);
    let (s, c) = cfg.direction().sin_cos();
    let mut out = [
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    ];
    for _ in 0..n {
        let w = d.velocity(ALTITUDE);
        out[0].push(w.x * c + w.y * s);
        out[1].push(-w.x * s + w.y * c);
        out[2].push(w.z);
        d.advance(H, ALTITUDE);
    }
    out
}

#[test]
fn scale_lengths_meet_the_medium_altitude_model_at_1000_ft() {
    // At h = 1000 ft, 0.177 + 0.000823 h = 1: L_u = L_v = L_w = h and
    // σ_u = σ_v = σ_w = 0.1 W20.
    let s = DrydenScales::low_altitude(304.8, 10.0);
    for i in 0..3 {
        assert!((s.length[i] - 304.8).abs() < 1e-9, "{s:?}");
        assert!((s.sigma[i] - 1.0).abs() < 1e-12, "{s:?}");
    }
    // Below 10 ft the 10 ft values hold.
    assert_eq!(
        DrydenScales::low_altitude(1.0, 10.0),
        DrydenScales::low_altitude(10.0 * 0.3048, 10.0)
    );
}

#[test]
fn dryden_matches_its_intensities_and_spectrum() {
    const SEGMENT: usize = 1 << 15;
    let n = SEGMENT * 128;
    let x = series(7, n);
    let scales = DrydenScales::low_altitude(ALTITUDE, W20);

    // Standard deviations over 41 943 s (4800 times T_u).
    for (axis, s) in x.iter().enumerate() {
        let mean = s.iter().sum::<f64>() / n as f64;
        let var = s.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
        let ratio = var.sqrt() / scales.sigma[axis];
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "axis {axis}: std {} vs sigma {} (ratio {ratio})",
            var.sqrt(),
            scales.sigma[axis]
        );
        eprintln!("axis {axis}: std/sigma = {ratio:.4}");
    }

    // Welch: Hann-windowed segments, half overlapping, one-sided PSD in
    // (m/s)²/Hz, averaged; compared in third-octave bands with the analytic
    // spectrum S(f) = 2π Φ(2πf) (within 4.5 % from 0.3 Hz up, where the bands
    // hold hundreds of bins; about 20 % in the lowest, two-bin bands).
    let window: Vec<f64> = (0..SEGMENT)
        .map(|k| 0.5 * (1.0 - (2.0 * PI * k as f64 / SEGMENT as f64).cos()))
        .collect();
    let norm = 2.0 * H / window.iter().map(|w| w * w).sum::<f64>();
    let fft = FftPlanner::new().plan_fft_forward(SEGMENT);
    let df = 1.0 / (SEGMENT as f64 * H);
    for (axis, xs) in x.iter().enumerate() {
        let mut psd = vec![0.0; SEGMENT / 2];
        let mut count = 0;
        let mut buf = vec![Complex::new(0.0, 0.0); SEGMENT];
        let mut start = 0;
        while start + SEGMENT <= n {
            for (k, b) in buf.iter_mut().enumerate() {
                *b = Complex::new(xs[start + k] * window[k], 0.0);
            }
            fft.process(&mut buf);
            for (p, b) in psd.iter_mut().zip(&buf) {
                *p += b.norm_sqr() * norm;
            }
            count += 1;
            start += SEGMENT / 2;
        }
        let mut f = 0.02;
        let mut bands = 0;
        let mut worst = 0.0f64;
        while f < 5.0 {
            let (lo, hi) = (f / 2f64.powf(1.0 / 6.0), f * 2f64.powf(1.0 / 6.0));
            let bins = ((lo / df).ceil() as usize)..=((hi / df).floor() as usize);
            let width = bins.clone().count() as f64;
            let (mut est, mut ana) = (0.0, 0.0);
            for k in bins {
                est += psd[k] / f64::from(count);
                ana += 2.0 * PI * scales.spectrum(axis, 2.0 * PI * k as f64 * df, V);
            }
            let ratio = est / ana;
            // Three standard errors of a Welch average over `count` half-
            // overlapping Hann segments and `width` bins (adjacent Hann bins
            // are correlated: count them as half), plus 3 % for leakage.
            let tolerance = 0.03 + 3.0 / (f64::from(count) * (0.5 * width).max(1.0)).sqrt();
            assert!(
                (ratio - 1.0).abs() < tolerance,
                "axis {axis}, band around {f:.3} Hz ({width} bins): estimate/analytic = {ratio:.3}, tolerance {tolerance:.3}"
            );
            worst = worst.max((ratio - 1.0).abs());
            if std::env::var_os("DRYDEN_BANDS").is_some() {
                eprintln!("  axis {axis} {f:.3} Hz: {ratio:.3}");
            }
            bands += 1;
            f *= 2f64.powf(1.0 / 3.0);
        }
        eprintln!("axis {axis}: {bands} bands 0.02–5 Hz, worst |Welch/analytic − 1| = {worst:.4}");
        assert!(bands >= 20);
    }
}

#[test]
fn same_seed_same_wind_other_seed_other_wind() {
    let a = series(3, 2000);
    let b = series(3, 2000);
    let c = series(4, 2000);
    for axis in 0..3 {
        let bits = |s: &[f64]| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a[axis]), bits(&b[axis]));
        let differ = a[axis].iter().zip(&c[axis]).filter(|(x, y)| x != y).count();
        assert_eq!(differ, 2000, "axis {axis}");
    }
}

#[test]
fn one_minus_cosine_gust_shapes() {
    let a = Vector3::new(4.0, -2.0, 1.0);
    let pulse = Gust::new(1.0, 2.0, a, GustShape::Pulse).unwrap();
    assert_eq!(pulse.velocity(0.999), Vector3::zeros());
    assert!((pulse.velocity(2.0) - a).norm() < 1e-12); // peak at mid-length
    assert!((pulse.velocity(1.5) - a * 0.5).norm() < 1e-12);
    assert!(pulse.velocity(3.0).norm() < 1e-12);
    assert_eq!(pulse.velocity(3.001), Vector3::zeros());
    let hold = Gust::new(1.0, 2.0, a, GustShape::RiseAndHold).unwrap();
    assert!((hold.velocity(2.0) - a * 0.5).norm() < 1e-12);
    assert!((hold.velocity(3.0) - a).norm() < 1e-12);
    assert_eq!(hold.velocity(10.0), a);
    let wind = WindConfig::new(Vector3::new(1.0, 0.0, 0.0), vec![pulse, hold], None).unwrap();
    let w = Wind::new(&wind);
    assert!((w.velocity(2.0, 5.0) - (Vector3::x() + a * 1.5)).norm() < 1e-12);
}

/// One logged instant: time, position error, wind.
type Row = (f64, Vector3<f64>, Option<Vector3<f64>>);

/// Hover at 2 m with body and rotor drag (RotorPy's Hummingbird figures) in
/// `wind`, position gains `kp, kv`; the run's samples.
fn hover_in(wind: WindConfig, duration: f64, gains: (f64, f64)) -> Vec<Row> {
    let aero = Aero {
        body_drag_linear: Vector3::zeros(),
        body_drag_quadratic: Vector3::new(0.05, 0.05, 0.1),
        rotor_drag: 1.19e-4,
        rotor_drag_axial: 0.0,
        gyroscopic_inertia: None,
        reaction_inertia: None,
    };
    let vehicle = vehicle().with_aero(aero.validated().unwrap());
    let environment = earth().with_wind(wind);
    let config = CascadeConfig {
        position_gains: Gains::uniform(gains.0, gains.1),
        ..CascadeConfig::paper()
    };
    let cascade = Cascade::new(config, &vehicle, &environment);
    let target = Vector3::new(0.0, 0.0, 2.0);
    let initial = State::at_rest(target, vehicle.hover_speed(environment.gravity()));
    let sim = Simulation::new(
        vehicle,
        environment,
        cascade,
        Trajectory::Hover(Hover {
            position: target,
            yaw: 0.0,
        }),
        Clock::new(0.001, duration, 100.0, None).unwrap(),
        50.0,
        None,
    )
    .unwrap();
    let mut rows = Vec::new();
    let outcome = sim.run(initial, &mut |s: &Sample<'_>| {
        rows.push((s.time, s.state.position_i - target, s.wind_i));
    });
    assert!(outcome.status.is_ok(), "{:?}", outcome.status);
    rows
}

#[test]
fn hover_rejects_a_gust() {
    // A 4 m/s 1 − cos gust along +x lasting 3 s, from t = 2 s; position
    // gains K_pt = 4, K_vt = 4 (critically damped at 2 rad/s: the paper's
    // 0.2, 0.75 let a 2 N push carry the vehicle metres away).
    let gust = Gust::new(2.0, 3.0, Vector3::new(4.0, 0.0, 0.0), GustShape::Pulse).unwrap();
    let rows = hover_in(
        WindConfig::new(Vector3::zeros(), vec![gust], None).unwrap(),
        20.0,
        (4.0, 4.0),
    );
    let peak_wind = rows.iter().map(|r| r.2.unwrap().x).fold(0.0f64, f64::max);
    assert!((peak_wind - 4.0).abs() < 1e-6);
    let before = rows
        .iter()
        .filter(|r| r.0 < 2.0)
        .map(|r| r.1.norm())
        .fold(0.0, f64::max);
    assert!(before < 1e-9, "still before the gust: {before}");
    let max = rows.iter().map(|r| r.1.norm()).fold(0.0, f64::max);
    let pushed = rows.iter().map(|r| r.1.x).fold(0.0, f64::max);
    // Pushed downwind (the drag is real), bounded, and back at the end.
    assert!(pushed > 0.05, "the gust moved it by {pushed} m");
    assert!(max < 0.5, "max error {max} m");
    eprintln!("gust: pushed {pushed:.4} m, max error {max:.4} m");
    let end = rows.last().unwrap().1.norm();
    assert!(end < 0.01 * max, "error at the end {end} m (max {max} m)");
}

#[test]
fn turbulent_runs_are_deterministic_per_seed() {
    let run = |seed| {
        let d = DrydenConfig::new(7.5, DrydenAltitude::Vehicle, 0.0, 5.0, seed).unwrap();
        hover_in(
            WindConfig::new(Vector3::new(5.0, 0.0, 0.0), vec![], Some(d)).unwrap(),
            3.0,
            (0.2, 0.75),
        )
    };
    let bits = |rows: &[Row]| {
        rows.iter()
            .flat_map(|r| {
                r.1.iter()
                    .chain(r.2.as_ref().unwrap().iter())
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>()
    };
    let (a, b, c) = (run(1), run(1), run(2));
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
    // The wind differs from the first row on.
    assert_ne!(a[0].2, c[0].2);
}

#[test]
fn without_wind_the_environment_is_the_paper_one() {
    assert!(Environment::default().wind().is_none());
    assert!(Environment::default().ground().is_none());
    assert!(Environment::default().disturbances().is_empty());
}
