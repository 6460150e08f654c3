//! Aerodynamic loads against known answers: terminal velocity, rotor drag,
//! gyroscopic and reaction torques.

use nalgebra::{Vector3, Vector4};
use quatcopter_core::dynamics::{Aero, Exogenous, Input, State, derivative_with, rk4_step};
use quatcopter_core::vehicle::RotorGeometry;

use crate::common::{earth, rel, vehicle};

const DT: f64 = 1e-3;

fn aero() -> Aero {
    Aero {
        body_drag_linear: Vector3::zeros(),
        body_drag_quadratic: Vector3::zeros(),
        rotor_drag: 0.0,
        rotor_drag_axial: 0.0,
        gyroscopic_inertia: None,
        reaction_inertia: None,
    }
}

#[test]
fn free_fall_reaches_the_terminal_velocity() {
    // m g = c1 v + c2 v² along body z (level, rotors stopped).
    let (c1, c2) = (0.15, 0.08);
    let v = vehicle().with_aero(
        Aero {
            body_drag_linear: Vector3::new(0.1, 0.1, c1),
            body_drag_quadratic: Vector3::new(0.05, 0.05, c2),
            ..aero()
        }
        .validated()
        .unwrap(),
    );
    let env = earth();
    let mg = v.mass() * env.gravity();
    let terminal = (-c1 + (c1 * c1 + 4.0 * c2 * mg).sqrt()) / (2.0 * c2);
    let input = Input {
        voltages: Vector4::zeros(),
    };
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 1000.0), 0.0);
    for _ in 0..30_000 {
        s = rk4_step(&s, DT, |x| {
            derivative_with(x, &input, &v, &env, &Exogenous::default())
        });
    }
    assert!(
        rel(-s.velocity_i.z, terminal) < 1e-9,
        "{} vs {terminal}",
        -s.velocity_i.z
    );
    assert!(s.velocity_i.xy().norm() < 1e-12);
}

#[test]
fn drag_acts_on_the_air_relative_velocity() {
    // Falling at the terminal velocity in a wind blowing down at the same
    // speed: no drag at all, so the acceleration is −g.
    let v = vehicle().with_aero(
        Aero {
            body_drag_quadratic: Vector3::repeat(0.1),
            ..aero()
        }
        .validated()
        .unwrap(),
    );
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 10.0), 0.0);
    s.velocity_i = Vector3::new(2.0, -1.0, -3.0);
    let exo = Exogenous {
        wind_i: s.velocity_i,
        ..Exogenous::default()
    };
    let input = Input {
        voltages: Vector4::zeros(),
    };
    let d = derivative_with(&s, &input, &v, &earth(), &exo);
    assert!((d.acceleration_i - Vector3::new(0.0, 0.0, -9.81)).norm() < 1e-12);
}

#[test]
fn rotor_drag_is_minus_kd_sum_omega_times_the_in_plane_air_velocity() {
    let kd = 1.19e-4;
    let v = vehicle().with_aero(
        Aero {
            rotor_drag: kd,
            ..aero()
        }
        .validated()
        .unwrap(),
    );
    let env = earth();
    let hover = v.hover_speed(env.gravity());
    let s = State::at_rest(Vector3::new(0.0, 0.0, 2.0), hover);
    let wind = Vector3::new(3.0, -1.0, 0.5);
    let exo = Exogenous {
        wind_i: wind,
        ..Exogenous::default()
    };
    let input = Input {
        voltages: Vector4::repeat(hover / v.motor().idle_speed()),
    };
    let d = derivative_with(&s, &input, &v, &env, &exo);
    // At rest, level: air velocity −w; H = k_d ΣΩ (w_x, w_y, 0), no moment
    // (equal forces at rotors symmetric about the centre).
    let expected = Vector3::new(wind.x, wind.y, 0.0) * (kd * 4.0 * hover / v.mass());
    assert!(
        (d.acceleration_i - expected).norm() < 1e-12,
        "{:?}",
        d.acceleration_i
    );
    assert!(d.angular_acceleration_b.norm() < 1e-12);
}

#[test]
fn gyroscopic_and_reaction_torques() {
    let j = 2.0e-5;
    let v = vehicle().with_aero(
        Aero {
            gyroscopic_inertia: Some(j),
            reaction_inertia: Some(j),
            ..aero()
        }
        .validated()
        .unwrap(),
    );
    let env = earth();
    // Rotors (a, b, a, b): eq. (3) gives no roll or pitch torque.
    let (a, b) = (700.0, 600.0);
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 2.0), 0.0);
    s.rotor_speeds = Vector4::new(a, b, a, b);
    s.rates_b = Vector3::new(1.0, 0.0, 0.0);
    let voltages = Vector4::new(0.8, 0.5, 0.8, 0.5);
    let input = Input { voltages };
    let d = derivative_with(&s, &input, &v, &env, &Exogenous::default());
    // −ω × (0, 0, J Σ s_i Ω_i) with ω = x: +y J (2a − 2b).
    let iyy = v.inertia().y;
    assert!(rel(d.angular_acceleration_b.y, j * 2.0 * (a - b) / iyy) < 1e-12);
    // Reaction: −J Σ s_i Ω̇_i about z, on top of eq. (3)'s b(−Ω1²+Ω2²−Ω3²+Ω4²).
    let motor = v.motor();
    let spin = Vector4::from(RotorGeometry::SPIN);
    let accel = Vector4::from_fn(|i, _| motor.acceleration(voltages[i], s.rotor_speeds[i]));
    let drag = v.rotors().drag_coefficient() * 2.0 * (b * b - a * a);
    let expected = (drag - j * spin.dot(&accel)) / v.inertia().z;
    assert!(rel(d.angular_acceleration_b.z, expected) < 1e-12);
}

#[test]
fn negative_coefficients_are_rejected() {
    let e = Aero {
        rotor_drag: -1.0,
        ..aero()
    }
    .validated()
    .unwrap_err();
    assert_eq!(e.field, "rotor_drag");
}
