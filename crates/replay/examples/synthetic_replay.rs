//! Writes a replay of a synthetic 60 s run logged at 100 Hz (6001 frames):
//! the paper's circle around a robot (radius 3 m, altitude 2 m, yaw
//! following the circle) with a full flip about the body x axis at
//! t = 30 s, plus wind. Also writes the matching log as CSV, so the browser
//! test can run before the real simulator exists.
//!
//! ```text
//! cargo run -p quatcopter-replay --example synthetic_replay -- replay.html log.csv
//! ```
//!
//! The CSV has the simulator's column names: `t, x, y, z, qw, qx, qy, qz,
//! omega1..omega4, x_d, y_d, z_d, yaw_d`.

use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;
use std::process::ExitCode;

use quatcopter_replay::{Replay, SceneObject, VehicleGeometry, render_html};

const DURATION: f64 = 60.0;
const RATE: f64 = 100.0;
const RADIUS: f64 = 3.0;
const ALTITUDE: f64 = 2.0;
const FLIP_START: f64 = 30.0;
const FLIP_LENGTH: f64 = 1.5;
const HOVER_SPEED: f64 = 452.0;

/// Hamilton product a ⊗ b of quaternions `[w, x, y, z]`.
fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// Rotation by `angle` about the unit axis `axis`.
fn quat_axis_angle(axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (0.5 * angle).sin_cos();
    [c, axis[0] * s, axis[1] * s, axis[2] * s]
}

/// Roll angle of the flip and its second derivative at time t: a smooth
/// (cosine-ramped) full turn 0 → 2π over FLIP_LENGTH seconds.
fn flip(t: f64) -> (f64, f64) {
    let s = (t - FLIP_START) / FLIP_LENGTH;
    if !(0.0..=1.0).contains(&s) {
        return (if s > 1.0 { TAU } else { 0.0 }, 0.0);
    }
    // φ = 2π (s − sin(2πs)/(2π)): zero rate at both ends.
    let phi = TAU * (s - (TAU * s).sin() / TAU);
    let accel = TAU * TAU * (TAU * s).sin() / (FLIP_LENGTH * FLIP_LENGTH);
    (phi, accel)
}

/// One synthetic sample at time t.
struct Sample {
    position: [f64; 3],
    attitude: [f64; 4],
    rotors: [f64; 4],
    desired: [f64; 3],
    yaw_d: f64,
    wind: [f64; 3],
}

fn sample(t: f64) -> Sample {
    let yaw_d = TAU * t / DURATION;
    let desired = [RADIUS * yaw_d.cos(), RADIUS * yaw_d.sin(), ALTITUDE];
    // The "flown" path lags the reference a little and drifts with the wind.
    let lag = TAU * (t - 0.35).max(0.0) / DURATION;
    let wobble = 0.04 * (1.3 * t).sin();
    let (phi, roll_accel) = flip(t);
    let s = ((t - FLIP_START) / FLIP_LENGTH).clamp(0.0, 1.0);
    // Climb before the flip, sag during it, recover after.
    let flip_z = 0.6 * (PI * s).sin() - 0.25 * (TAU * s).sin().max(0.0);
    let position = [
        (RADIUS + wobble) * lag.cos(),
        (RADIUS + wobble) * lag.sin(),
        ALTITUDE + 0.03 * (0.7 * t).sin() + flip_z,
    ];
    // Attitude: yaw along the circle, a slight bank, then the flip about body x.
    let yaw = quat_axis_angle([0.0, 0.0, 1.0], lag);
    let bank = quat_axis_angle([1.0, 0.0, 0.0], -0.03 + 0.02 * (0.9 * t).sin());
    let pitch = quat_axis_angle([0.0, 1.0, 0.0], 0.02 * (0.5 * t).cos());
    let roll = quat_axis_angle([1.0, 0.0, 0.0], phi);
    let attitude = quat_mul(quat_mul(quat_mul(yaw, pitch), bank), roll);
    // Rotor speeds: hover, small yaw differential, roll differential in the flip.
    let yaw_trim = 6.0 * (0.2 * t).sin();
    let roll_diff = 2.5 * roll_accel;
    let thrust = if s > 0.0 && s < 1.0 {
        -60.0 * (PI * s).sin()
    } else {
        0.0
    };
    let base = HOVER_SPEED + thrust + 4.0 * (2.1 * t).sin();
    let rotors = [
        base + roll_diff - yaw_trim,
        base + roll_diff + yaw_trim,
        base - roll_diff - yaw_trim,
        base - roll_diff + yaw_trim,
    ];
    let wind = [
        1.2 + 0.4 * (0.3 * t).sin(),
        0.5 * (0.17 * t).cos(),
        0.05 * (1.1 * t).sin(),
    ];
    Sample {
        position,
        attitude,
        rotors,
        desired,
        yaw_d,
        wind,
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: synthetic_replay REPLAY_HTML LOG_CSV");
        return ExitCode::from(2);
    }
    let frames = (DURATION * RATE).round() as usize + 1;
    let time: Vec<f64> = (0..frames).map(|i| i as f64 / RATE).collect();
    let samples: Vec<Sample> = time.iter().map(|&t| sample(t)).collect();

    let mut replay = Replay {
        title: "synthetic: circle around a robot + flip at t = 30 s".into(),
        position: samples.iter().map(|s| s.position).collect(),
        attitude: samples.iter().map(|s| s.attitude).collect(),
        rotor_speeds: samples.iter().map(|s| s.rotors).collect(),
        desired_position: samples.iter().map(|s| Some(s.desired)).collect(),
        wind: Some(samples.iter().map(|s| s.wind).collect()),
        vehicle: VehicleGeometry {
            arm: [0.15, 0.15],
            rotor_radius: 0.1,
        },
        objects: vec![
            SceneObject::Robot {
                position: [0.0, 0.0, 0.0],
                height: 0.9,
            },
            SceneObject::Marker {
                position: [-RADIUS - 0.6, 0.0, 0.0],
                label: "flip".into(),
            },
        ],
        ghost_times: Vec::new(),
        time,
    };
    replay.ghost_times = replay.evenly_spaced_ghost_times(8);

    let html = match render_html(&replay) {
        Ok(html) => html,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };

    let mut csv =
        String::from("t,x,y,z,qw,qx,qy,qz,omega1,omega2,omega3,omega4,x_d,y_d,z_d,yaw_d\n");
    for (t, s) in replay.time.iter().zip(&samples) {
        let mut row = vec![*t];
        row.extend(s.position);
        row.extend(s.attitude);
        row.extend(s.rotors);
        row.extend(s.desired);
        row.push(s.yaw_d);
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(csv, "{}", cells.join(","));
    }

    for (path, text) in [(&args[1], &html), (&args[2], &csv)] {
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("error: cannot write {path}: {e}");
            return ExitCode::FAILURE;
        }
    }
    println!(
        "wrote {} ({} bytes, {} frames) and {}",
        args[1],
        html.len(),
        frames,
        args[2]
    );
    ExitCode::SUCCESS
}
