//! Failures with a known outcome (docs/vehicles.md, "Failures"): a quad-X
//! that loses a motor cannot hold yaw (it spins up, and the log shows it);
//! a partial loss of thrust the cascade survives, within the bound it holds.

use quatcopter_files::fly_in_memory;
use quatcopter_scenario::parse;

const HOVER: &str = r#"[sim]
dt = 0.001
duration = 12.0
log_rate = 100

[vehicle]
preset = "px4-sih-quadx"

[controller]
position_gains = { kp = 4.0, kv = 4.0 }

[trajectory]
kind = "hover"
position = [0.0, 0.0, 10.0]

[[fault]]
kind = "KIND"
motor = 1
at = 2.0
"#;

fn column(f: &quatcopter_files::MemoryFlight, name: &str) -> Vec<f64> {
    f.columns.column(name).unwrap().to_vec()
}

#[test]
fn a_quad_x_losing_a_motor_cannot_hold_yaw_and_spins_up() {
    let text = HOVER.replace("KIND", "motor_stop");
    let f = fly_in_memory(&parse(&text, "stop.toml").unwrap(), "stop");
    let (t, wz, omega1) = (column(&f, "t"), column(&f, "wz"), column(&f, "omega1"));
    let z = column(&f, "z");
    let at = |time: f64| t.iter().position(|x| *x >= time).unwrap();
    // Before the failure: still.
    assert!(wz[..at(2.0)].iter().all(|w| w.abs() < 1e-9));
    // The motor runs down with eq. (6)'s time constant: e^(−1) of its
    // speed after t_c = 0.05 s, the rotor stopped within 0.5 s.
    let w0 = omega1[at(2.0)];
    let after = omega1[at(2.05)];
    assert!(
        (after / w0 - (-1.0_f64).exp()).abs() < 0.02,
        "{after} of {w0}"
    );
    assert!(omega1[at(2.5)] < 1e-3 * w0);
    // It spins up about z, the way the three rotors left turn it (rotor 1
    // turned counter-clockwise, so its reaction torque −bΩ² is gone and the
    // clockwise pair's +bΩ² wins): past 3 rad/s within 2 s, still growing
    // (the log's wz column).
    let (w4, w5) = (wz[at(4.0)], wz[at(5.0)]);
    println!("yaw rate 2 s after motor 1 stopped: {w4} rad/s, 3 s after: {w5} rad/s");
    assert!(w4 > 3.0 && w5 > w4, "{w4}, {w5} rad/s");
    // And it cannot hold its altitude either: the clamping mixer still
    // asks the dead rotor for its share, the attitude loop takes the rest
    // from the other three, and it falls until the run stops as diverged.
    assert!(z[at(4.0)] < 0.0, "z = {}", z[at(4.0)]);
    let quatcopter_core::sim::Status::Diverged { time, .. } = f.outcome.status else {
        panic!("{:?}", f.outcome.status);
    };
    assert!((5.0..6.0).contains(&time), "diverged at {time} s");
}

#[test]
fn a_partial_loss_of_thrust_is_survived_within_its_bound() {
    let text = HOVER
        .replace("KIND", "thrust_loss")
        .replace("motor = 1", "motor = 1\nfraction = 0.3");
    let f = fly_in_memory(&parse(&text, "loss.toml").unwrap(), "loss");
    assert!(f.outcome.status.is_ok(), "{:?}", f.outcome.status);
    let (t, x, y, z) = (
        column(&f, "t"),
        column(&f, "x"),
        column(&f, "y"),
        column(&f, "z"),
    );
    let error: Vec<f64> = (0..t.len())
        .map(|i| (x[i] * x[i] + y[i] * y[i] + (z[i] - 10.0) * (z[i] - 10.0)).sqrt())
        .collect();
    let worst = error.iter().cloned().fold(0.0, f64::max);
    let settled = error[t.iter().position(|x| *x >= 8.0).unwrap()..]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    let end = *error.last().unwrap();
    println!(
        "30 % thrust lost on motor 1: worst {worst} m, after 6 s at most {settled} m, at the end {end} m"
    );
    // The loops have no integrator: the lost rotor's torque is balanced by
    // a held attitude error, and the position by a held offset. It settles
    // there, within the bound this test states.
    assert!(worst < 0.4, "{worst} m");
    assert!(
        settled < 0.4 && (settled - end).abs() < 0.01,
        "{settled} m, {end} m"
    );
    // It holds its heading too (three rotors and a weak one can).
    let wz = column(&f, "wz");
    let spin = wz.iter().cloned().fold(0.0, |a: f64, w| a.max(w.abs()));
    println!("largest yaw rate {spin} rad/s");
    assert!(spin < 0.5, "{spin} rad/s");
}
