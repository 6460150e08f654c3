//! `Run`, the simulation stepped by its caller: the same bits as
//! `Simulation::run`, and the setters a live front end steers it with.

use nalgebra::{Vector2, Vector3, Vector4};
use quatcopter_core::control::{CascadeConfig, Gains};
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::{Disturbance, DisturbanceFrame, DisturbanceKind};
use quatcopter_core::sim::{Clock, Sample, Simulation, Status};
use quatcopter_core::trajectory::{Circle, Hover, Trajectory, Yaw};

use crate::common::{earth, vehicle};

const DT: f64 = 1e-3;

fn simulation(trajectory: Trajectory, duration: f64) -> Simulation {
    let (v, env) = (vehicle(), earth());
    Simulation::new(
        v,
        env,
        CascadeConfig::paper(),
        trajectory,
        Clock::new(DT, duration, 100.0, None).unwrap(),
        50.0,
        None,
    )
    .unwrap()
}

fn hover_at(p: Vector3<f64>) -> Trajectory {
    Trajectory::Hover(Hover {
        position: p,
        yaw: 0.0,
    })
}

fn at(p: Vector3<f64>) -> State {
    State::at_rest(p, vehicle().hover_speed(earth().gravity()))
}

#[test]
fn stepping_to_the_end_gives_the_samples_and_outcome_of_run() {
    let circle = Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).unwrap();
    let sim = simulation(Trajectory::Circle(circle), 2.0);
    let initial = at(Vector3::new(3.0, 0.0, 2.0));
    let mut whole = Vec::new();
    let outcome = sim.run(initial, &mut |s: &Sample<'_>| {
        whole.push((s.tick, *s.state))
    });
    let mut stepped = Vec::new();
    let mut run = sim.start(initial);
    let status = loop {
        if let Some(s) = run.step(&mut |s: &Sample<'_>| stepped.push((s.tick, *s.state))) {
            break s;
        }
    };
    assert_eq!(status, Status::Completed);
    assert_eq!(whole, stepped);
    assert_eq!(run.outcome(), outcome);
    assert_eq!(run.tick(), 2000);
    // Once ended, a step does nothing.
    assert_eq!(run.step(&mut ()), Some(Status::Completed));
    assert_eq!(run.tick(), 2000);
}

#[test]
fn a_new_trajectory_is_flown_from_the_next_control_tick_and_the_end_can_move() {
    let start = Vector3::new(0.0, 0.0, 2.0);
    let mut run = simulation(hover_at(start), 1.0).start(at(start));
    run.set_end(None);
    let goal = Vector3::new(1.0, -0.5, 2.5);
    run.set_trajectory(hover_at(goal));
    // The paper's soft position gains (K_pt = 0.2) take about 25 s to settle.
    while run.time() < 40.0 {
        assert_eq!(run.step(&mut ()), None);
    }
    let miss = (run.state().position_i - goal).norm();
    assert!(miss < 0.01, "{miss} m from the new goal after 40 s");
    assert!(
        !run.has_ended(),
        "an open end flies on past the clock's 1 s"
    );
}

#[test]
fn stiffer_gains_take_effect_at_once() {
    let start = Vector3::new(0.0, 0.0, 2.0);
    let goal = Vector3::new(1.0, 0.0, 2.0);
    let fly = |gains: Option<Gains>| {
        let mut run = simulation(hover_at(goal), 5.0).start(at(start));
        if let Some(g) = gains {
            let config = CascadeConfig {
                position_gains: g,
                ..CascadeConfig::paper()
            };
            run.set_cascade(config).unwrap();
        }
        while run.step(&mut ()).is_none() {}
        (run.state().position_i - goal).norm()
    };
    let (paper, stiff) = (fly(None), fly(Some(Gains::uniform(4.0, 4.0))));
    // Eq. (9) alone with K_pt = 0.2, K_vt = 0.75 from 1 m: e(5 s) = 0.268 m.
    assert!(
        (paper - 0.268).abs() < 0.02,
        "paper gains: {paper} m after 5 s"
    );
    assert!(stiff < 0.01, "K_pt = K_vt = 4: {stiff} m after 5 s");
}

#[test]
fn a_cut_rotor_brings_the_vehicle_down_and_its_voltage_is_logged_as_zero() {
    let p = Vector3::new(0.0, 0.0, 20.0);
    let mut run = simulation(hover_at(p), 3.0).start(at(p));
    assert!(
        run.set_rotor_health(Vector4::new(1.0, 1.5, 1.0, 1.0))
            .is_err()
    );
    run.set_rotor_health(Vector4::new(1.0, 0.0, 1.0, 1.0))
        .unwrap();
    let mut u2 = Vec::new();
    while run
        .step(&mut |s: &Sample<'_>| u2.push(s.control.voltages[1]))
        .is_none()
    {}
    assert!(
        u2[1..].iter().all(|&u| u == 0.0),
        "rotor 2's voltage is cut"
    );
    assert!(run.state().rotor_speeds[1] < 1.0, "rotor 2 has spun down");
    assert!(run.state().position_i.z < 19.0, "it cannot hold its height");
}

#[test]
fn a_push_added_while_flying_moves_the_vehicle_by_its_impulse() {
    let p = Vector3::new(0.0, 0.0, 5.0);
    let mut run = simulation(hover_at(p), 10.0).start(at(p));
    while run.time() < 1.0 {
        run.step(&mut ());
    }
    // 2 N for 0.1 s on 1 kg: 0.2 m/s, against a controller that brings it
    // back (K_vt = 0.75 1/s takes ~0.01 m/s of it over the pulse).
    let push = Disturbance::new(
        DisturbanceKind::Force,
        DisturbanceFrame::Inertial,
        run.time(),
        Some(0.1),
        Vector3::new(2.0, 0.0, 0.0),
    )
    .unwrap();
    run.add_disturbance(push);
    while run.time() < 1.1 - 1e-9 {
        run.step(&mut ());
    }
    let vx = run.state().velocity_i.x;
    assert!((0.18..0.2).contains(&vx), "vx = {vx} m/s after the push");
}

#[test]
fn a_velocity_setpoint_is_flown_at_the_rate_of_eq_9s_velocity_term() {
    use quatcopter_core::trajectory::{Reference, VelocityPoint};
    let p = Vector3::new(0.0, 0.0, 5.0);
    let mut run = simulation(hover_at(p), 10.0).start(at(p));
    let wanted = Vector3::new(1.0, -0.5, 0.2);
    run.set_trajectory(Trajectory::Setpoint(Reference::Velocity(VelocityPoint {
        velocity: wanted,
        acceleration: Vector3::zeros(),
        yaw: 0.3,
    })));
    let mut errors = Vec::new();
    while run
        .step(&mut |s: &Sample<'_>| {
            assert!(s.reference.position().is_none());
            errors.push((s.state.velocity_i - wanted).norm());
        })
        .is_none()
    {}
    // ė = −K_vt e with K_vt = 0.75 1/s: e(10 s) = e(0) e^(−7.5) = 6.7e-4 m/s
    // (the inner loops lag it slightly).
    let last = *errors.last().unwrap();
    assert!(last < 1.5e-3, "{last} m/s off after 10 s");
    assert!(last > 3e-4, "faster than eq. (9) allows: {last}");
    let yaw = quatcopter_core::math::EulerZyx::from_quaternion(&run.state().attitude_ib)
        .unwrap()
        .yaw;
    assert!((yaw - 0.3).abs() < 1e-3, "yaw {yaw}");
    // Tracking statistics count only references with a position.
    assert_eq!(run.outcome().summary.rms_position_error, None);
}

#[test]
fn a_rates_setpoint_spins_the_vehicle_with_no_attitude_error() {
    use quatcopter_core::trajectory::{RatesPoint, Reference};
    let p = Vector3::new(0.0, 0.0, 5.0);
    let mut run = simulation(hover_at(p), 2.0).start(at(p));
    run.set_trajectory(Trajectory::Setpoint(Reference::Rates(RatesPoint {
        // Within the mixer's yaw authority (b = 1e-7): no rotor saturates.
        rates_b: Vector3::new(0.0, 0.0, 0.2),
        thrust_to_weight: 1.0,
    })));
    while run
        .step(&mut |s: &Sample<'_>| assert_eq!(s.control.attitude_error, Vector3::zeros()))
        .is_none()
    {}
    let w = run.state().rates_b;
    assert!(
        (w.z - 0.2).abs() < 1e-4 && w.xy().norm() < 1e-9,
        "rates {w}"
    );
    assert_eq!(run.outcome().summary.saturated_fraction, 0.0);
    // Hover thrust, level: it neither climbs nor sinks much in 2 s.
    let z = run.state().position_i.z;
    assert!((z - 5.0).abs() < 0.05, "z = {z}");
}
