//! The ground plane: resting stays put, drops report sqrt(2 g h), crashes
//! end the run, friction holds.

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use quatcopter_core::control::{Cascade, CascadeConfig};
use quatcopter_core::dynamics::{
    Exogenous, Ground, Input, State, derivative, derivative_with, rk4_step,
};
use quatcopter_core::environment::{Disturbance, DisturbanceFrame, DisturbanceKind, Loads};
use quatcopter_core::sim::{Clock, Simulation, Status};
use quatcopter_core::trajectory::{Hover, Trajectory};

use crate::common::{earth, vehicle};

const DT: f64 = 1e-3;

/// Steps the plant with the ground for `n` steps; the touchdown speeds seen.
fn fly(mut s: State, voltage: f64, ground: &Ground, loads: &Loads, n: usize) -> (State, Vec<f64>) {
    let v = vehicle();
    let env = earth();
    let input = Input {
        voltages: Vector4::repeat(voltage),
    };
    let exo = Exogenous {
        wind_i: Vector3::zeros(),
        loads: *loads,
    };
    let mut touchdowns = Vec::new();
    for _ in 0..n {
        let mut next = rk4_step(&s, DT, |x| derivative_with(x, &input, &v, &env, &exo));
        if let Some(c) = ground.constrain(&s, &mut next) {
            touchdowns.extend(c.touchdown_speed);
        }
        s = next;
    }
    (s, touchdowns)
}

#[test]
fn a_landed_vehicle_at_rest_stays_put_for_60_s() {
    let start = Vector3::new(1.5, -0.5, 0.0);
    let q = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7);
    let s = State {
        attitude_ib: q,
        ..State::at_rest(start, 0.0)
    };
    let (end, touchdowns) = fly(s, 0.0, &Ground::default(), &Loads::default(), 60_000);
    let moved = (end.position_i - start).norm();
    assert!(moved < 1e-3, "moved {moved} m");
    assert_eq!(end.position_i, start, "not even by rounding");
    assert_eq!(end.velocity_i, Vector3::zeros());
    assert!(end.attitude_ib.angle_to(&q) < 1e-12);
    assert!(touchdowns.is_empty());
}

#[test]
fn friction_holds_against_a_push_below_mu_n_and_yields_above() {
    // Rotors at 80 % of hover speed: thrust 0.64 m g, normal force 0.36 m g
    // = 3.53 N; μ N = 2.12 N with μ = 0.6.
    let v = vehicle();
    let hover = v.hover_speed(earth().gravity());
    let u = 0.8 * hover / v.motor().idle_speed();
    let s = State::at_rest(Vector3::zeros(), 0.8 * hover);
    let push = |f: f64| {
        Loads::at(
            &[Disturbance::new(
                DisturbanceKind::Force,
                DisturbanceFrame::Inertial,
                0.0,
                None,
                Vector3::new(f, 0.0, 0.0),
            )
            .unwrap()],
            0.0,
            DT,
        )
    };
    let (held, _) = fly(s, u, &Ground::default(), &push(2.0), 10_000);
    assert_eq!(held.position_i, Vector3::zeros());
    // Above μ N it slides with a = (F − μ N)/m.
    let (slid, _) = fly(s, u, &Ground::default(), &push(3.0), 1000);
    let normal = 1.0 * earth().gravity() * (1.0 - 0.64);
    let a = 3.0 - 0.6 * normal;
    assert!(
        (slid.velocity_i.x - a * 1.0).abs() < 2e-3 * a,
        "after 1 s: {} m/s, expected {a}",
        slid.velocity_i.x
    );
}

#[test]
fn a_drop_from_1_m_touches_down_at_sqrt_2gh() {
    let s = State::at_rest(Vector3::new(0.0, 0.0, 1.0), 0.0);
    let (end, touchdowns) = fly(s, 0.0, &Ground::default(), &Loads::default(), 1000);
    let expected = (2.0 * earth().gravity() * 1.0).sqrt();
    assert_eq!(touchdowns.len(), 1);
    assert!(
        (touchdowns[0] - expected).abs() < 1e-6 * expected,
        "{} vs {expected}",
        touchdowns[0]
    );
    // Inelastic: at rest on the ground afterwards.
    assert_eq!(end.position_i.z, 0.0);
    assert_eq!(end.velocity_i, Vector3::zeros());
}

/// A hover at 2 m from `initial`, on the ground plane.
fn with_ground(initial: State, ground: Ground) -> (Status, quatcopter_core::sim::Summary) {
    let vehicle = vehicle();
    let environment = earth().with_ground(ground);
    let cascade = Cascade::new(CascadeConfig::paper(), &vehicle, &environment);
    let sim = Simulation::new(
        vehicle,
        environment,
        cascade,
        Trajectory::Hover(Hover {
            position: Vector3::new(0.0, 0.0, 2.0),
            yaw: 0.0,
        }),
        Clock::new(DT, 10.0, 100.0, None).unwrap(),
        50.0,
        None,
    )
    .unwrap();
    let outcome = sim.run(initial, &mut ());
    (outcome.status, outcome.summary)
}

#[test]
fn a_hard_landing_is_a_crash_and_ends_the_run() {
    // Thrown at the ground at 8 m/s from 0.5 m: the controller cannot stop
    // it in time.
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 0.5), 0.0);
    s.velocity_i.z = -8.0;
    let (status, summary) = with_ground(s, Ground::default());
    let Status::Crashed { time, speed, tilt } = status else {
        panic!("{status:?}");
    };
    assert_eq!(status.name(), "crashed");
    let v = speed.unwrap();
    // Falling 0.5 m from 8 m/s under at most g: between 8 and sqrt(64 + g).
    assert!(v > 8.0 && v < (64.0 + 9.81f64).sqrt(), "{v}");
    assert!(tilt < 1e-9);
    assert!(time < 0.1);
    assert_eq!(summary.touchdown_speed, Some(v));
    assert!(summary.simulated_time < 0.1);
    // With the limit above it, the same landing is survived and the vehicle
    // takes off again to its hover point.
    let (status, summary) = with_ground(s, Ground::new(0.6, 20.0, 0.5).unwrap());
    assert!(status.is_ok(), "{status:?}");
    assert_eq!(summary.touchdown_speed, Some(v));
    assert!(summary.final_position_error.unwrap() < 0.05);
}

#[test]
fn tilt_at_contact_beyond_the_limit_is_a_crash() {
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 0.02), 0.0);
    s.attitude_ib = UnitQuaternion::from_euler_angles(0.8, 0.0, 0.0);
    s.velocity_i.z = -1.0;
    let (status, _) = with_ground(s, Ground::default());
    let Status::Crashed { tilt, .. } = status else {
        panic!("{status:?}");
    };
    assert!(tilt > Ground::DEFAULT_CRASH_TILT);
}

#[test]
fn without_ground_nothing_changes() {
    // The plain derivative and the loaded one with nothing in it agree.
    let v = vehicle();
    let env = earth();
    let s = State::at_rest(Vector3::new(0.0, 0.0, 1.0), 650.0);
    let input = Input {
        voltages: Vector4::new(0.6, 0.7, 0.65, 0.72),
    };
    let a = derivative(&s, &input, &v, &env);
    let b = derivative_with(&s, &input, &v, &env, &Exogenous::default());
    assert_eq!(a, b);
}
