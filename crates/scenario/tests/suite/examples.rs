//! The shipped scenarios fly as the paper's examples must.

use core::f64::consts::{PI, TAU};

use quatcopter_core::math::quaternion::body_z_up_component;
use quatcopter_core::sim::{Outcome, Sample, Status};
use quatcopter_scenario::{Scenario, parse};

fn scenario(name: &str) -> (String, Scenario) {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let s = parse(&text, &path).unwrap();
    (text, s)
}

/// A flat copy of what the tests look at in each log sample.
#[derive(Debug, Clone, Copy)]
struct Row {
    t: f64,
    position: [f64; 3],
    error: Option<f64>,
    up: f64,
    yaw_d: Option<f64>,
}

fn fly(s: &Scenario) -> (Outcome, Vec<Row>) {
    let mut rows = Vec::new();
    let outcome = s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        rows.push(Row {
            t: x.time,
            position: x.state.position_i.into(),
            error: x
                .reference
                .position()
                .map(|p| (x.state.position_i - p).norm()),
            up: body_z_up_component(&x.state.attitude_ib),
            yaw_d: x.control.euler_d.map(|e| e.yaw),
        });
    });
    (outcome, rows)
}

#[test]
fn paper_circle_flies_the_full_circle_yaw_included() {
    let (_, s) = scenario("paper-circle");
    let (outcome, rows) = fly(&s);
    assert_eq!(outcome.status, Status::Completed);
    let duration = rows.last().unwrap().t;
    assert!((duration - 60.0).abs() < 1e-9);
    let settled = rows.iter().filter(|r| r.t >= 0.1 * duration);
    let max_error = settled.filter_map(|r| r.error).fold(0.0, f64::max);
    assert!(
        max_error < 0.5,
        "max position error after the first tenth: {max_error} m"
    );
    // Steady lag of this loop: |ω² / (K_pt − ω² + j K_vt ω)| R at ω = 2π/T.
    let w = TAU / 60.0;
    let lag = 3.0 * w * w / ((0.2 - w * w).powi(2) + (0.75 * w).powi(2)).sqrt();
    let late: Vec<f64> = rows
        .iter()
        .filter(|r| r.t > 30.0)
        .filter_map(|r| r.error)
        .collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!(
        (mean - lag).abs() < 0.01,
        "mean error {mean} m vs analytic lag {lag} m"
    );
    // Yaw reference 0 → 2π, and the vehicle turned once about its z axis.
    assert_eq!(rows[0].yaw_d, Some(0.0));
    assert!((rows.last().unwrap().yaw_d.unwrap() - TAU).abs() < 1e-9);
    let turned = outcome.summary.total_rotation.z;
    assert!((turned - TAU).abs() < 0.05, "turned {turned} rad about z");
    // It went all the way round: positions in all four quadrants.
    for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
        assert!(
            rows.iter()
                .any(|r| r.position[0] * sx > 1.5 && r.position[1] * sy > 1.5)
        );
    }
}

#[test]
fn paper_loop_turns_a_full_circle_about_body_x_and_recovers() {
    let (_, s) = scenario("paper-loop");
    let (outcome, rows) = fly(&s);
    assert_eq!(outcome.status, Status::Completed);
    let sum = &outcome.summary;
    // A full turn about body x, none about the others.
    assert!(
        (sum.total_rotation.x - TAU).abs() < 0.02,
        "{:?}",
        sum.total_rotation
    );
    assert!(sum.total_rotation.y.abs() < 0.02 && sum.total_rotation.z.abs() < 0.02);
    // Through 90° (where Euler angles lose a degree of freedom) and inverted.
    assert!(rows.iter().any(|r| r.up.abs() < 0.05), "never on its side");
    assert!(rows.iter().any(|r| r.up < -0.99), "never inverted");
    assert!(
        (sum.max_tilt - PI).abs() < 0.05,
        "max tilt {}",
        sum.max_tilt
    );
    // Never touches the ground (checked at every physics step).
    assert!(sum.min_altitude > 0.0, "min altitude {}", sum.min_altitude);
    // Ends level and still.
    assert!(
        sum.final_tilt < 3f64.to_radians(),
        "final tilt {}",
        sum.final_tilt
    );
    assert!(sum.final_speed < 0.2, "final speed {}", sum.final_speed);
    let last = rows.last().unwrap();
    assert!(last.error.unwrap() < 0.05, "final error {:?}", last.error);
}

#[test]
fn paper_attitude_error_diverges_on_the_circle_once_yaw_passes_pi() {
    let (text, _) = scenario("paper-circle");
    let text = text.replace(
        r#"attitude_error = "geodesic""#,
        r#"attitude_error = "paper""#,
    );
    let s = parse(&text, "paper-mode.toml").unwrap();
    let (outcome, rows) = fly(&s);
    let Status::Diverged { time, .. } = outcome.status else {
        panic!("paper mode did not diverge: {:?}", outcome.status);
    };
    // Up to ψ_d = π (t = 30 s) it flies like the geodesic law ...
    let before = rows.iter().filter(|r| r.t > 6.0 && r.t < 30.0);
    assert!(before.filter_map(|r| r.error).fold(0.0, f64::max) < 0.5);
    // ... after it, the loop is unstable and the vehicle tumbles.
    assert!(time > 30.0 && time < 50.0, "diverged at {time} s");
    assert!(outcome.summary.max_tilt > 1.5);
}

#[test]
fn hover_at_the_target_is_an_equilibrium_of_the_closed_loop() {
    let (text, _) = scenario("hover");
    // Start exactly at the hover point, at the target heading (0 rad).
    let (s, c) = (0.0f64.sin(), 0.0f64.cos());
    let text = text.replace(
        "position = [0.0, 0.0, 2.0]",
        &format!("position = [1.0, -0.5, 2.5]\nattitude = [{c}, 0.0, 0.0, {s}]"),
    );
    let s = parse(&text, "hover-eq.toml").unwrap();
    let (outcome, rows) = fly(&s);
    assert_eq!(outcome.status, Status::Completed);
    let max_error = rows.iter().filter_map(|r| r.error).fold(0.0, f64::max);
    assert!(max_error < 1e-9, "drifted {max_error} m");
    let hover = (1.0f64 * 9.81 / (4.0 * 5.0e-6)).sqrt();
    for w in outcome.final_state.rotor_speeds.iter() {
        assert!((w - hover).abs() < 1e-6, "rotor {w} vs {hover}");
    }
}

#[test]
fn waypoints_are_tracked_closely_with_feedforward() {
    let (_, s) = scenario("waypoints");
    let (outcome, _) = fly(&s);
    assert_eq!(outcome.status, Status::Completed);
    let max = outcome.summary.max_position_error.unwrap();
    assert!(max < 0.05, "max error {max} m");
    assert!((outcome.summary.total_rotation.z - TAU).abs() < 0.01);
    assert!(outcome.summary.final_position_error.unwrap() < 1e-3);
}

#[test]
fn passport_and_time_constant_motors_give_the_same_run() {
    let (text, a) = scenario("paper-circle");
    // I_m Ω_idle / M_S = 2e-5 · 1000 / 0.4 = 0.05 s, the same t_c.
    let passport = text.replace(
        "time_constant = 0.05",
        "inertia = 2.0e-5\nstarting_torque = 0.4",
    );
    assert_ne!(passport, text);
    let b = parse(&passport, "passport.toml").unwrap();
    let (oa, ra) = fly(&a);
    let (ob, rb) = fly(&b);
    assert_eq!(ra.len(), rb.len());
    for (x, y) in ra.iter().zip(&rb) {
        for k in 0..3 {
            assert!((x.position[k] - y.position[k]).abs() < 1e-12);
        }
    }
    assert!(
        (oa.final_state
            .attitude_ib
            .angle_to(&ob.final_state.attitude_ib))
            < 1e-12
    );
}

#[test]
fn the_same_scenario_gives_the_same_run_bit_for_bit() {
    let (_, s) = scenario("paper-loop");
    let (_, a) = fly(&s);
    let (_, b) = fly(&s);
    for (x, y) in a.iter().zip(&b) {
        for k in 0..3 {
            assert_eq!(x.position[k].to_bits(), y.position[k].to_bits());
        }
    }
}

/// The paper's future work at once: the circle in moderate Dryden
/// turbulence with body drag, flown on the EKF's estimate through sensor
/// noise. The paper's soft position gains (K_pt = 0.2) let the gusts push it
/// about a metre off the path; the estimate stays within centimetres of the
/// truth, so the estimator costs little next to the wind.
#[test]
fn paper_circle_flies_in_turbulence_on_the_estimate() {
    let (_, s) = scenario("paper-circle-turbulence-noisy");
    let (outcome, _) = fly(&s);
    assert_eq!(outcome.status, Status::Completed);
    let sm = &outcome.summary;
    assert!(
        (sm.total_rotation.z - TAU).abs() < 0.05,
        "{}",
        sm.total_rotation.z
    );
    let rms = sm.rms_position_error.unwrap();
    assert!(rms < 1.5, "rms error {rms} m");
    let est = sm.estimation.as_ref().unwrap();
    assert!(est.rms_position_estimate_error < 0.05, "{est:?}");
    assert!(est.max_attitude_estimate_error < 0.03, "{est:?}");
    // The same wind with the true state: the estimator adds little.
    let (_, truth) = scenario("paper-circle-turbulence");
    let (clean, _) = fly(&truth);
    let clean_rms = clean.summary.rms_position_error.unwrap();
    assert!(
        (rms - clean_rms).abs() < 0.2 * clean_rms,
        "{rms} vs {clean_rms}"
    );
}
