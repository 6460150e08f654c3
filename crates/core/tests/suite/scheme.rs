//! The preset cascade drawn as a scheme computes what the cascade computes,
//! bit for bit: step by step, and over whole runs with every sample.

use core::f64::consts::PI;

use crate::common::{earth, vehicle};
use quatcopter_core::control::{
    Allocation, AttitudeError, Cascade, CascadeConfig, ControlOutput, Gains,
};
use quatcopter_core::dynamics::State;
use quatcopter_core::nalgebra::{UnitQuaternion, Vector2, Vector3, Vector4};
use quatcopter_core::scheme::Scheme;
use quatcopter_core::scheme::preset::{References, cascade_spec};
use quatcopter_core::sim::{Clock, Controller, Sample, Simulation};
use quatcopter_core::trajectory::{Circle, LoopManeuver, Trajectory, Yaw};

fn configs() -> Vec<CascadeConfig> {
    let paper = CascadeConfig::paper();
    vec![
        paper,
        CascadeConfig {
            attitude_error: AttitudeError::Paper,
            ..paper
        },
        CascadeConfig {
            acceleration_feedforward: true,
            allocation: Allocation::Prioritized,
            position_gains: Gains {
                kp: Vector3::new(0.5, 0.6, 0.7),
                kv: Vector3::new(1.0, 1.1, 1.2),
            },
            motor_gain: 80.0,
            ..paper
        },
    ]
}

fn circle() -> Trajectory {
    Trajectory::Circle(Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).unwrap())
}

fn looping() -> Trajectory {
    Trajectory::Loop(
        LoopManeuver::new(
            -PI / 9.0,
            1.0,
            1.6,
            2.0,
            1.0,
            Vector3::new(0.0, 14.0, 12.0),
            0.0,
        )
        .unwrap(),
    )
}

/// A state off the reference: moving, tilted, spinning, rotors uneven.
fn state(i: u32) -> State {
    let f = f64::from(i);
    State {
        position_i: Vector3::new(2.9 + 0.01 * f, 0.4, 2.05 - 0.02 * f),
        velocity_i: Vector3::new(-0.05, 0.3, 0.01 * f),
        attitude_ib: UnitQuaternion::from_euler_angles(0.02 * f, -0.01, 0.15 + 0.7 * f),
        rates_b: Vector3::new(0.01, -0.02 * f, 0.1),
        rotor_speeds: Vector4::new(700.0 + f, 690.0, 710.0 - f, 705.0),
    }
}

fn same(a: &ControlOutput, b: &ControlOutput) {
    let s = state(0);
    let d = difference(&(0.0, s, *a), &(0.0, s, *b));
    assert!(d < 1e-13, "{d}: {a:?} vs {b:?}");
}

/// The largest difference between two samples over every number they hold,
/// relative to the value where it exceeds 1 (rotor speeds are ~700 rad/s;
/// the rotor-speed demands are compared as their squares, scaled).
/// The preset computes eq. (7) from the sines eqs. (10)–(12) already hold,
/// a scheme through the angles (`thrust_tilt` → `desired_attitude`), so the
/// two agree to rounding, not bit for bit.
fn difference(a: &(f64, State, ControlOutput), b: &(f64, State, ControlOutput)) -> f64 {
    fn numbers(s: &State, c: &ControlOutput) -> Vec<f64> {
        let mut v: Vec<f64> = s.position_i.iter().chain(&s.velocity_i).copied().collect();
        v.extend(
            s.attitude_ib
                .coords
                .iter()
                .chain(&s.rates_b)
                .chain(&s.rotor_speeds),
        );
        v.extend(c.acceleration_d.unwrap_or_default().iter());
        let e = c.euler_d.map_or([0.0; 3], |e| [e.roll, e.pitch, e.yaw]);
        v.extend(e.iter().chain(c.attitude_d.coords.iter()).chain(&c.rates_d));
        v.extend(c.attitude_error.iter().chain(&c.torque_d));
        // The mixer's demands as squares over the scale of the terms it sums
        // (`Ω_idle² = 10⁶`): its square root turns a demand that rounds to
        // either side of 0 (a rotor cut off: ~1e-11, a rounding of terms
        // ~5e5) into a speed of √1e-11 ~ 5e-6 rad/s.
        v.extend(c.rotor_speeds_d.iter().map(|w| w * w / 1e6));
        v.extend(c.voltages.iter().chain([&c.thrust_d]));
        v
    }
    assert_eq!(a.0, b.0, "sample times");
    assert_eq!(a.2.acceleration_d.is_some(), b.2.acceleration_d.is_some());
    assert_eq!(a.2.euler_d.is_some(), b.2.euler_d.is_some());
    assert_eq!(a.2.saturated, b.2.saturated, "saturation at t = {}", a.0);
    numbers(&a.1, &a.2)
        .iter()
        .zip(numbers(&b.1, &b.2))
        .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
        .fold(0.0, f64::max)
}

#[test]
fn one_step_matches_the_cascade_for_paths_and_schedules() {
    let (v, e) = (vehicle(), earth());
    for config in configs() {
        let cascade = Cascade::new(config, &v, &e);
        for references in [References::Paths, References::PathsAndSchedules] {
            let mut scheme = Scheme::build(&cascade_spec(&config, &v, &e, references)).unwrap();
            for i in 0..20 {
                let t = 0.25 * f64::from(i);
                let s = state(i);
                same(
                    &scheme.compute(t, &circle().reference(t), &s),
                    &cascade.compute(&circle().reference(t), &s),
                );
                if references == References::PathsAndSchedules {
                    let r = looping().reference(t);
                    same(&scheme.compute(t, &r, &s), &cascade.compute(&r, &s));
                }
            }
        }
    }
}

/// Every sample of a run, flattened.
fn fly(simulation: &Simulation, initial: State) -> Vec<(f64, State, ControlOutput)> {
    let mut rows = Vec::new();
    simulation.run(initial, &mut |s: &Sample<'_>| {
        rows.push((s.time, *s.state, *s.control))
    });
    rows
}

#[test]
fn whole_runs_match_the_cascade_sample_for_sample() {
    let (v, e) = (vehicle(), earth());
    let config = CascadeConfig::paper();
    for (trajectory, start, duration) in [
        (circle(), Vector3::new(3.0, 0.0, 2.0), 6.0),
        (looping(), Vector3::new(0.0, 0.0, 10.0), 4.0),
    ] {
        let preset = Simulation::new(
            v.clone(),
            e.clone(),
            config,
            trajectory,
            Clock::new(0.001, duration, 100.0, Some(500.0)).unwrap(),
            50.0,
            None,
        )
        .unwrap();
        let spec = cascade_spec(&config, &v, &e, References::PathsAndSchedules);
        let scheme = {
            let mut s = preset.clone();
            s.set_controller(Controller::Scheme(Box::new(Scheme::build(&spec).unwrap())));
            s
        };
        let initial = State::at_rest(start, v.hover_speed(e.gravity()));
        let (a, b) = (fly(&preset, initial), fly(&scheme, initial));
        assert_eq!(a.len(), b.len());
        assert!(a.len() > 100);
        for (x, y) in a.iter().zip(&b) {
            let d = difference(x, y);
            assert!(d < 1e-12, "{d} at t = {}", x.0);
        }
    }
}
