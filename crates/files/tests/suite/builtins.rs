//! The headline figures of every built-in scenario, pinned (as
//! `quatcopter run NAME` prints them and summary.json holds them), and what
//! their header comments claim.

use quatcopter_core::sim::Sample;

/// `(name, rms, max position error m, max tilt rad, saturated fraction,
/// min altitude m)`, every one `ok`.
const PINNED: [(&str, f64, f64, f64, f64, f64); 11] = [
    (
        "paper-circle",
        1.691839e-01,
        3.104313e-01,
        2.227547e-02,
        0.0,
        1.999986e+00,
    ),
    (
        "paper-circle-noisy",
        1.959431e-01,
        3.039388e-01,
        3.143787e-02,
        0.0,
        1.957954e+00,
    ),
    (
        "paper-loop",
        1.921070e+00,
        8.861188e+00,
        3.138227e+00,
        9.699677e-03,
        8.972033e+00,
    ),
    (
        "paper-circle-scheme",
        1.691839e-01,
        3.104313e-01,
        2.227547e-02,
        0.0,
        1.999986e+00,
    ),
    (
        "paper-loop-scheme",
        1.921070e+00,
        8.861188e+00,
        3.138227e+00,
        9.699677e-03,
        8.972033e+00,
    ),
    (
        "hover",
        3.587144e-01,
        1.224745e+00,
        1.937249e-02,
        0.0,
        2.000000e+00,
    ),
    (
        "waypoints",
        1.324520e-02,
        2.209181e-02,
        3.992991e-02,
        0.0,
        1.999748e+00,
    ),
    (
        "gust-rejection",
        1.197940e-01,
        5.704031e-01,
        3.681686e-01,
        0.0,
        2.000000e+00,
    ),
    (
        "takeoff-circle-land",
        2.308342e-01,
        6.346492e-01,
        2.283277e-02,
        0.0,
        0.0,
    ),
    (
        "paper-circle-turbulence",
        1.095005e+00,
        2.184939e+00,
        7.079441e-02,
        0.0,
        1.584409e+00,
    ),
    (
        "paper-circle-turbulence-noisy",
        1.122159e+00,
        2.221907e+00,
        7.110763e-02,
        0.0,
        1.566643e+00,
    ),
];

/// `got` against the pinned `want` (2e-6 relative); a mismatch is noted in
/// `wrong`.
fn close(wrong: &mut Vec<String>, what: &str, got: f64, want: f64) {
    let tol = 2e-6 * want.abs().max(1e-9);
    if (got - want).abs() > tol {
        wrong.push(format!("{what}: {got:.6e}, pinned {want:.6e}"));
    }
}

#[test]
fn every_builtin_flies_as_pinned() {
    assert_eq!(PINNED.len(), quatcopter_files::builtin::SCENARIOS.len());
    let mut wrong = Vec::new();
    for (name, rms, max, tilt, saturated, min_z) in PINNED {
        let text = quatcopter_files::builtin::get(name).unwrap();
        let s = quatcopter_scenario::parse(text, name).unwrap();
        let out = s.simulation().run(s.initial(), &mut ());
        let sm = &out.summary;
        assert!(out.status.is_ok(), "{name}: {:?}", out.status);
        let w = &mut wrong;
        close(
            w,
            &format!("{name} rms"),
            sm.rms_position_error.unwrap(),
            rms,
        );
        close(
            w,
            &format!("{name} max"),
            sm.max_position_error.unwrap(),
            max,
        );
        close(w, &format!("{name} max tilt"), sm.max_tilt, tilt);
        close(
            w,
            &format!("{name} saturated"),
            sm.saturated_fraction,
            saturated,
        );
        close(w, &format!("{name} min altitude"), sm.min_altitude, min_z);
        // Only the loop saturates, in its turn (the point of the demo).
        if !name.starts_with("paper-loop") {
            assert_eq!(sm.saturated_fraction, 0.0, "{name} saturates");
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn every_builtin_says_what_it_shows_in_one_sentence() {
    for (name, text) in quatcopter_files::builtin::SCENARIOS {
        let first = quatcopter_files::builtin::description(text);
        assert!(
            first.ends_with('.') && first.len() <= 100,
            "{name}: {first:?}"
        );
        // The header goes on after a blank comment line.
        assert_eq!(text.lines().nth(1), Some("#"), "{name}");
    }
}

#[test]
fn the_hover_claims_hold() {
    // "within 0.1 m of it from t = 7.2 s on", "every rotor well inside its
    // range" (below 80 % of the 1000 rad/s limit).
    let text = quatcopter_files::builtin::get("hover").unwrap();
    assert!(text.contains("within 0.1 m of it from t = 7.2 s on"));
    let s = quatcopter_scenario::parse(text, "hover").unwrap();
    let mut last_far = 0.0;
    let out = s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        let d = x.reference.position().unwrap();
        if (x.state.position_i - d).norm() >= 0.1 {
            last_far = x.time;
        }
    });
    assert!((last_far - 7.2_f64).abs() < 0.005, "{last_far}");
    assert!(
        out.summary.max_rotor_speed < 0.8 * 1000.0,
        "{}",
        out.summary.max_rotor_speed
    );
}

#[test]
fn the_circle_trails_by_the_papers_lag() {
    // "a steady lag of 0.054 R": |ω² / (K_pt − ω² + j K_vt ω)| R at ω = 2π/60.
    let text = quatcopter_files::builtin::get("paper-circle").unwrap();
    assert!(text.contains("0.054 R"));
    let w = std::f64::consts::TAU / 60.0;
    let (kp, kv) = (0.2, 0.75);
    let lag = w * w / ((kp - w * w).powi(2) + (kv * w).powi(2)).sqrt();
    assert!((lag - 0.054).abs() < 5e-4, "{lag}");
    let s = quatcopter_scenario::parse(text, "paper-circle").unwrap();
    let out = s.simulation().run(s.initial(), &mut ());
    let trail = out.summary.final_position_error.unwrap() / 3.0;
    assert!((trail - lag).abs() < 0.01 * lag, "{trail} vs {lag}");
}
