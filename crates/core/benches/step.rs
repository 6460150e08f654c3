//! Micro-benchmarks of one simulation step and its parts (divan).
//!
//! `cargo bench -p quatcopter-core --bench step`
//!
//! The vehicle, controller and reference are those of
//! `scenarios/paper-circle.toml` (the PX4 SIH quad-X, the paper's gains, a
//! circle of R = 3 m at H = 2 m once a minute, yaw following), built here
//! from the core's constructors: the core cannot depend on the scenario
//! crate.
//!
//! - `derivative`: the plant derivative `f(x, u)` alone (eqs. 3–6).
//! - `rk4_plant_step`: one RK4 step of the plant (four derivatives) with the
//!   voltages held.
//! - `derivative_loaded`: the derivative with wind, body and rotor drag,
//!   rotor gyroscopic and reaction torques and a disturbance (every term of
//!   `derivative_with` on), for comparison with `derivative_alone`.
//! - `reference`: the circle reference at one instant.
//! - `cascade_compute`: the whole cascade (eqs. 7–13) for one control step.
//! - `simulation_run_1s`: `Simulation::run` with a `()` observer over 1 s
//!   of simulated time (1000 steps of 1 ms): the full step (reference,
//!   cascade, RK4, summary accumulation). The per-step time is the reported
//!   time over 1000; the `items/s` throughput is steps per second.

use divan::Bencher;
use divan::counter::ItemsCount;
use quatcopter_core::control::{Cascade, CascadeConfig};
use quatcopter_core::dynamics::{Input, State, derivative, rk4_step};
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::{Vector2, Vector3, Vector4};
use quatcopter_core::sim::{Clock, Simulation};
use quatcopter_core::trajectory::{Circle, Trajectory, Yaw};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

fn main() {
    divan::main();
}

/// Physics step, s (`sim.dt` of paper-circle.toml).
const DT: f64 = 0.001;
/// Steps in the `simulation_run_1s` benchmark.
const RUN_STEPS: u64 = 1000;

/// The PX4 SIH generic quad-X of paper-circle.toml.
fn vehicle() -> Vehicle {
    Vehicle::new(
        1.0,
        Vector3::new(0.025, 0.025, 0.030),
        RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).expect("rotor geometry"),
        Motor::from_time_constant(1000.0, 0.05).expect("motor"),
    )
    .expect("vehicle")
}

/// The paper's circle: R = 3 m about the origin at H = 2 m, T = 60 s, yaw
/// following the bearing.
fn circle() -> Trajectory {
    Trajectory::Circle(Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).expect("circle"))
}

/// The paper circle as a simulation of `duration` seconds, and its initial
/// state (at rest on the circle's start, rotors at hover speed).
fn paper_circle(duration: f64) -> (Simulation, State) {
    let vehicle = vehicle();
    let environment = Environment::default();
    let trajectory = circle();
    let cascade = Cascade::new(CascadeConfig::paper(), &vehicle, &environment);
    let start = trajectory
        .reference(0.0)
        .position()
        .copied()
        .expect("a path");
    let initial = State::at_rest(start, vehicle.hover_speed(environment.gravity()));
    let simulation = Simulation::new(
        vehicle,
        environment,
        cascade,
        trajectory,
        Clock::new(DT, duration, 100.0, None).expect("clock"),
        50.0,
        None,
    )
    .unwrap();
    (simulation, initial)
}

/// A state in flight: moving, slightly tilted and rotating, rotors near
/// hover, so that no branch is trivially zero.
fn flying_state(vehicle: &Vehicle, environment: &Environment) -> State {
    let hover = vehicle.hover_speed(environment.gravity());
    State {
        position_i: Vector3::new(2.9, 0.4, 2.05),
        velocity_i: Vector3::new(-0.05, 0.3, 0.01),
        attitude_ib: quatcopter_core::nalgebra::UnitQuaternion::from_euler_angles(
            0.02, -0.01, 0.15,
        ),
        rates_b: Vector3::new(0.01, -0.02, 0.1),
        rotor_speeds: Vector4::new(hover + 3.0, hover - 2.0, hover + 1.0, hover - 1.5),
    }
}

/// Voltages that hold hover speed (`U = Ω_hover / Ω_idle`).
fn hover_input(vehicle: &Vehicle, environment: &Environment) -> Input {
    let u = vehicle.hover_speed(environment.gravity()) / vehicle.motor().idle_speed();
    Input {
        voltages: Vector4::repeat(u),
    }
}

#[divan::bench]
fn derivative_alone(bencher: Bencher<'_, '_>) {
    let vehicle = vehicle();
    let environment = Environment::default();
    let state = flying_state(&vehicle, &environment);
    let input = hover_input(&vehicle, &environment);
    bencher.bench_local(|| {
        derivative(
            divan::black_box(&state),
            divan::black_box(&input),
            &vehicle,
            &environment,
        )
    });
}

#[divan::bench]
fn derivative_loaded(bencher: Bencher<'_, '_>) {
    use quatcopter_core::dynamics::{Aero, Exogenous, derivative_with};
    use quatcopter_core::environment::Loads;
    let vehicle = vehicle().with_aero(Aero {
        body_drag_linear: Vector3::repeat(0.01),
        body_drag_quadratic: Vector3::repeat(0.01),
        rotor_drag: 1.19e-4,
        rotor_drag_axial: 2.32e-4,
        gyroscopic_inertia: Some(2.0e-5),
        reaction_inertia: Some(2.0e-5),
    });
    let environment = Environment::default();
    let state = flying_state(&vehicle, &environment);
    let input = hover_input(&vehicle, &environment);
    let exogenous = Exogenous {
        wind_i: Vector3::new(3.0, -1.0, 0.2),
        loads: Loads {
            force_b: Vector3::new(0.1, 0.0, 0.0),
            ..Loads::default()
        },
    };
    bencher.bench_local(|| {
        derivative_with(
            divan::black_box(&state),
            divan::black_box(&input),
            &vehicle,
            &environment,
            divan::black_box(&exogenous),
        )
    });
}

#[divan::bench]
fn rk4_plant_step(bencher: Bencher<'_, '_>) {
    let vehicle = vehicle();
    let environment = Environment::default();
    let state = flying_state(&vehicle, &environment);
    let input = hover_input(&vehicle, &environment);
    bencher.bench_local(|| {
        let input = divan::black_box(&input);
        rk4_step(divan::black_box(&state), DT, |s| {
            derivative(s, input, &vehicle, &environment)
        })
    });
}

#[divan::bench]
fn reference(bencher: Bencher<'_, '_>) {
    let trajectory = circle();
    bencher.bench_local(|| trajectory.reference(divan::black_box(12.345)));
}

// Without a fixed sample size divan may settle on one call per sample, and
// then times the timer as much as the cascade.
#[divan::bench(sample_size = 1024)]
fn cascade_compute(bencher: Bencher<'_, '_>) {
    let vehicle = vehicle();
    let environment = Environment::default();
    let cascade = Cascade::new(CascadeConfig::paper(), &vehicle, &environment);
    let reference = circle().reference(1.0);
    // Hovering at the circle's start while the reference has moved on.
    let state = State::at_rest(
        Vector3::new(3.0, 0.0, 2.0),
        vehicle.hover_speed(environment.gravity()),
    );
    bencher.bench_local(|| cascade.compute(divan::black_box(&reference), divan::black_box(&state)));
}

/// 1000 full steps; divide the time by 1000 for one step.
#[divan::bench(counters = [ItemsCount::new(RUN_STEPS)])]
fn simulation_run_1s(bencher: Bencher<'_, '_>) {
    let (simulation, initial) = paper_circle(RUN_STEPS as f64 * DT);
    assert_eq!(simulation.clock().steps(), RUN_STEPS);
    bencher.bench_local(|| divan::black_box(&simulation).run(divan::black_box(initial), &mut ()));
}
