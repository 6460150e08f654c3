//! Benchmarks of the batch engine (divan).
//!
//! `cargo bench -p quatcopter-core --bench batch`
//!
//! `N` copies of the paper circle (the PX4 SIH quad-X, the paper's gains
//! with `CascadeConfig::paper()`, a circle of R = 3 m at H = 2 m once a
//! minute, yaw following, dt = 1 ms), each vehicle starting a little
//! elsewhere so that no two lanes are alike, stepped [`STEPS`] times per
//! iteration by `Batch::run` on every core rayon finds. The `items/s`
//! throughput is vehicle-steps per second.

use divan::Bencher;
use divan::counter::ItemsCount;
use quatcopter_core::batch::{Batch, VehicleSpec};
use quatcopter_core::control::CascadeConfig;
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::{Vector2, Vector3};
use quatcopter_core::sim::{Clock, Simulation};
use quatcopter_core::trajectory::{Circle, Trajectory, Yaw};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

fn main() {
    divan::main();
}

/// Steps per iteration (0.1 s of flight at 1 ms).
const STEPS: u64 = 100;

/// `n` paper-circle vehicles, vehicle `i` starting `i` mm further out.
fn specs(n: usize) -> Vec<VehicleSpec> {
    let vehicle = Vehicle::new(
        1.0,
        Vector3::new(0.025, 0.025, 0.030),
        RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).expect("rotor geometry"),
        Motor::from_time_constant(1000.0, 0.05).expect("motor"),
    )
    .expect("vehicle");
    let environment = Environment::default();
    let trajectory = Trajectory::Circle(
        Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).expect("circle"),
    );
    let simulation = Simulation::new(
        vehicle.clone(),
        environment.clone(),
        CascadeConfig::paper(),
        trajectory,
        Clock::new(0.001, 60.0, 100.0, None).expect("clock"),
        50.0,
        None,
    )
    .unwrap();
    let hover = vehicle.hover_speed(environment.gravity());
    (0..n)
        .map(|i| {
            let start = State::at_rest(
                Vector3::new(3.0 + 1e-3 * (i % 1000) as f64, 0.0, 2.0),
                hover,
            );
            VehicleSpec::from_simulation(&simulation, start, i as u64).expect("spec")
        })
        .collect()
}

#[divan::bench(args = [1, 10, 100, 1_000, 10_000, 100_000], sample_count = 10, sample_size = 1)]
fn paper_circle_run(bencher: Bencher<'_, '_>, n: usize) {
    let mut batch = Batch::new(0.001, &specs(n)).expect("batch");
    bencher
        .counter(ItemsCount::new(n as u64 * STEPS))
        .bench_local(|| batch.run(STEPS));
}
