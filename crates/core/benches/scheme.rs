//! The paper's cascade as a block-diagram scheme against the built-in
//! preset, per control step (divan).
//!
//! `cargo bench -p quatcopter-core --bench scheme`
//!
//! Both see the same reference (the paper circle one second in) and the
//! same hovering state, as `cascade_compute` of `benches/step.rs`:
//!
//! - `preset_cascade`: `Cascade::compute`;
//! - `scheme_fig2`: the scheme of `scenarios/paper-circle-scheme.toml`
//!   (Fig. 2 for paths: 8 blocks and the three inputs), built by
//!   `cascade_spec(.., References::Paths)`;
//! - `scheme_preset_equivalent`: the scheme that also flies attitude
//!   schedules (five switches on `trajectory.is_path` more).
//!
//! The budget: the scheme at most 2× the preset per control step.

use divan::Bencher;
use quatcopter_core::control::{Cascade, CascadeConfig};
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::{Vector2, Vector3};
use quatcopter_core::scheme::Scheme;
use quatcopter_core::scheme::preset::{References, cascade_spec};
use quatcopter_core::trajectory::{Circle, Reference, Trajectory, Yaw};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

fn main() {
    divan::main();
}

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

fn inputs(vehicle: &Vehicle, environment: &Environment) -> (Reference, State) {
    let circle = Trajectory::Circle(
        Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).expect("circle"),
    );
    let state = State::at_rest(
        Vector3::new(3.0, 0.0, 2.0),
        vehicle.hover_speed(environment.gravity()),
    );
    (circle.reference(1.0), state)
}

#[divan::bench(sample_size = 1024)]
fn preset_cascade(bencher: Bencher<'_, '_>) {
    let (vehicle, environment) = (vehicle(), Environment::default());
    let cascade = Cascade::new(CascadeConfig::paper(), &vehicle, &environment);
    let (reference, state) = inputs(&vehicle, &environment);
    bencher.bench_local(|| cascade.compute(divan::black_box(&reference), divan::black_box(&state)));
}

fn scheme(references: References, bencher: Bencher<'_, '_>) {
    let (vehicle, environment) = (vehicle(), Environment::default());
    let spec = cascade_spec(&CascadeConfig::paper(), &vehicle, &environment, references);
    let mut scheme = Scheme::build(&spec).expect("the paper's scheme builds");
    let (reference, state) = inputs(&vehicle, &environment);
    bencher.bench_local(move || {
        scheme.compute(
            divan::black_box(1.0),
            divan::black_box(&reference),
            divan::black_box(&state),
        )
    });
}

#[divan::bench(sample_size = 1024)]
fn scheme_fig2(bencher: Bencher<'_, '_>) {
    scheme(References::Paths, bencher);
}

#[divan::bench(sample_size = 1024)]
fn scheme_preset_equivalent(bencher: Bencher<'_, '_>) {
    scheme(References::PathsAndSchedules, bencher);
}
