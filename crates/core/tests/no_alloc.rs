//! The step loop does not touch the heap.
//!
//! A counting global allocator wraps the system allocator. It counts only
//! the allocations made on a thread that has switched counting on (a
//! thread-local flag), so the other tests of this binary, which the harness
//! runs on parallel threads, do not disturb the count.
//!
//! - `Simulation::run` with a `()` observer, and with a closure observer
//!   that only reads the sample: the count for 1 000 steps equals the count
//!   for 10 000 steps (nothing scales with the number of steps), and is in
//!   fact zero.
//! - `Cascade::compute` and `rk4_step` of the plant: zero allocations over
//!   10 000 calls.
//! - With sensors and estimator on: one allocation per run (the fix latency
//!   queue, at the start), the same for 1 000 and 10 000 steps.
//! - The batch kernel (`Batch::run_with_kernel`, on this thread): zero
//!   allocations over 1 000 steps of 20 vehicles.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use quatcopter_core::batch::Batch;
use quatcopter_core::control::{Cascade, CascadeConfig};
use quatcopter_core::dynamics::{Input, State, derivative, rk4_step};
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::{UnitQuaternion, Vector2, Vector3, Vector4};
use quatcopter_core::sim::{Clock, Sample, Simulation};
use quatcopter_core::trajectory::{Circle, Trajectory, Yaw};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

/// The system allocator, counting this thread's allocations while
/// [`count_allocations`] runs.
struct Counting;

thread_local! {
    /// Whether this thread is being counted.
    static ACTIVE: Cell<bool> = const { Cell::new(false) };
    /// Allocations (alloc, alloc_zeroed, realloc) on this thread while active.
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

fn note_allocation() {
    // `try_with`: the thread-locals may already be gone while a thread exits.
    let _ = ACTIVE.try_with(|active| {
        if active.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded unchanged to `System`; the bookkeeping
// touches only const-initialised thread-locals, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        // SAFETY: the caller's contract is passed on as is.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note_allocation();
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Runs `f` and returns how many heap allocations it made on this thread.
fn count_allocations<R>(f: impl FnOnce() -> R) -> u64 {
    COUNT.with(|c| c.set(0));
    ACTIVE.with(|a| a.set(true));
    let result = f();
    ACTIVE.with(|a| a.set(false));
    black_box(result);
    COUNT.with(Cell::get)
}

/// The PX4 SIH generic quad-X of `scenarios/paper-circle.toml`.
fn vehicle() -> Vehicle {
    Vehicle::new(
        1.0,
        Vector3::new(0.025, 0.025, 0.030),
        RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).unwrap(),
        Motor::from_time_constant(1000.0, 0.05).unwrap(),
    )
    .unwrap()
}

fn circle() -> Trajectory {
    Trajectory::Circle(Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).unwrap())
}

/// The paper circle for `steps` steps of 1 ms, logging at 100 Hz, and its
/// initial state.
fn paper_circle(steps: u64) -> (Simulation, State) {
    let vehicle = vehicle();
    let environment = Environment::default();
    let trajectory = circle();
    let cascade = Cascade::new(CascadeConfig::paper(), &vehicle, &environment);
    let initial = State::at_rest(
        *trajectory.reference(0.0).position().unwrap(),
        vehicle.hover_speed(environment.gravity()),
    );
    let simulation = Simulation::new(
        vehicle,
        environment,
        cascade,
        trajectory,
        Clock::new(0.001, steps as f64 * 0.001, 100.0, None).unwrap(),
        50.0,
        None,
    )
    .unwrap();
    assert_eq!(simulation.clock().steps(), steps);
    (simulation, initial)
}

/// Allocations of a whole run of `steps` steps with the `()` observer.
fn run_unit_observer(steps: u64) -> u64 {
    let (simulation, initial) = paper_circle(steps);
    count_allocations(|| {
        let outcome = simulation.run(black_box(initial), &mut ());
        assert!(outcome.status.is_ok());
        outcome
    })
}

/// Allocations of a whole run of `steps` steps with an observer that reads
/// every field a log row reads.
fn run_reading_observer(steps: u64) -> u64 {
    let (simulation, initial) = paper_circle(steps);
    let mut checksum = 0.0;
    let mut samples = 0_u64;
    let count = count_allocations(|| {
        let mut observer = |s: &Sample<'_>| {
            samples += 1;
            checksum += s.time
                + s.state.position_i.sum()
                + s.state.attitude_ib.w
                + s.control.voltages.sum()
                + s.reference.position().map_or(0.0, |p| p.z);
        };
        simulation.run(black_box(initial), &mut observer)
    });
    black_box(checksum);
    assert_eq!(samples, simulation.clock().log_rows());
    count
}

#[test]
fn simulation_run_with_unit_observer_does_not_allocate_per_step() {
    let short = run_unit_observer(1_000);
    let long = run_unit_observer(10_000);
    assert_eq!(
        short, long,
        "allocations grow with the number of steps: {short} for 1 000 steps, {long} for 10 000"
    );
    assert_eq!(long, 0, "a run with a () observer allocated {long} times");
}

#[test]
fn simulation_run_with_reading_closure_does_not_allocate_per_step() {
    let short = run_reading_observer(1_000);
    let long = run_reading_observer(10_000);
    assert_eq!(
        short, long,
        "allocations grow with the number of steps: {short} for 1 000 steps, {long} for 10 000"
    );
    assert_eq!(
        long, 0,
        "a run with a reading observer allocated {long} times"
    );
}

/// Allocations of a run of `steps` steps with sensors and estimator on.
fn run_with_sensing(steps: u64) -> u64 {
    use quatcopter_core::estimation::EstimatorConfig;
    use quatcopter_core::sensors::{MagnetometerParams, PositionParams, SensorsConfig};
    use quatcopter_core::sim::Sensing;
    let (mut simulation, initial) = paper_circle(steps);
    let sensors = SensorsConfig {
        position: Some(PositionParams {
            latency: 0.1,
            ..PositionParams::default()
        }),
        magnetometer: Some(MagnetometerParams::default()),
        ..SensorsConfig::default()
    };
    let sensing =
        Sensing::new(sensors, EstimatorConfig::default(), 1, &simulation.clock()).unwrap();
    simulation.set_sensing(Some(sensing)).unwrap();
    count_allocations(|| {
        let outcome = simulation.run(black_box(initial), &mut ());
        assert!(outcome.status.is_ok());
        outcome
    })
}

#[test]
fn sensing_allocates_once_per_run_not_per_step() {
    // The fix latency queue is allocated when the run starts.
    let short = run_with_sensing(1_000);
    let long = run_with_sensing(10_000);
    assert_eq!(short, long, "allocations grow with the number of steps");
    assert!(short <= 1, "{short} allocations");
}

/// At the circle's start, hovering, a little tilted.
fn tilted_on_the_circle(vehicle: &Vehicle, environment: &Environment) -> State {
    let mut state = State::at_rest(
        Vector3::new(3.0, 0.0, 2.0),
        vehicle.hover_speed(environment.gravity()),
    );
    state.attitude_ib = UnitQuaternion::from_euler_angles(0.05, -0.03, 0.2);
    state
}

#[test]
fn cascade_compute_does_not_allocate() {
    let vehicle = vehicle();
    let environment = Environment::default();
    let cascade = Cascade::new(CascadeConfig::paper(), &vehicle, &environment);
    let trajectory = circle();
    let state = tilted_on_the_circle(&vehicle, &environment);
    let count = count_allocations(|| {
        let mut acc = 0.0;
        for i in 0..10_000 {
            let reference = trajectory.reference(f64::from(i) * 0.001);
            let out = cascade.compute(black_box(&reference), black_box(&state));
            acc += out.voltages.sum();
        }
        acc
    });
    assert_eq!(count, 0, "10 000 cascade steps allocated {count} times");
}

#[test]
fn rk4_plant_step_does_not_allocate() {
    let vehicle = vehicle();
    let environment = Environment::default();
    let hover = vehicle.hover_speed(environment.gravity());
    let input = Input {
        voltages: Vector4::new(0.72, 0.69, 0.71, 0.68),
    };
    let initial = State::at_rest(Vector3::new(0.0, 0.0, 2.0), hover);
    let count = count_allocations(|| {
        let mut state = initial;
        for _ in 0..10_000 {
            state = rk4_step(black_box(&state), 0.001, |s| {
                derivative(s, black_box(&input), &vehicle, &environment)
            });
        }
        state
    });
    assert_eq!(count, 0, "10 000 RK4 steps allocated {count} times");
}

/// The counter itself works: a `Vec` on this thread is seen.
#[test]
fn the_counter_sees_allocations() {
    let count = count_allocations(|| {
        let v: Vec<u64> = black_box(Vec::with_capacity(16));
        v
    });
    assert!(count >= 1, "the counting allocator missed a Vec");
}

/// The comparison would catch a per-sample allocation: an observer that
/// formats every sample makes the long run allocate more.
#[test]
fn a_per_sample_allocation_is_caught() {
    let count = |steps: u64| {
        let (simulation, initial) = paper_circle(steps);
        count_allocations(|| {
            let mut observer = |s: &Sample<'_>| {
                black_box(format!("{}", s.time));
            };
            simulation.run(initial, &mut observer)
        })
    };
    let (short, long) = (count(1_000), count(10_000));
    assert!(long > short, "{short} vs {long}: the counter missed them");
}

#[test]
fn scheme_compute_does_not_allocate() {
    use quatcopter_core::scheme::Scheme;
    use quatcopter_core::scheme::preset::{References, cascade_spec};
    let vehicle = vehicle();
    let environment = Environment::default();
    let spec = cascade_spec(
        &CascadeConfig::paper(),
        &vehicle,
        &environment,
        References::PathsAndSchedules,
    );
    let mut scheme = Scheme::build(&spec).unwrap();
    let trajectory = circle();
    let state = tilted_on_the_circle(&vehicle, &environment);
    let count = count_allocations(|| {
        let mut acc = 0.0;
        for i in 0..10_000 {
            let t = f64::from(i) * 0.001;
            let reference = trajectory.reference(t);
            let out = scheme.compute(t, black_box(&reference), black_box(&state));
            acc += out.voltages.sum();
        }
        acc
    });
    assert_eq!(count, 0, "10 000 scheme steps allocated {count} times");
}

/// The batch kernel's step loop (one thread) does not allocate either.
#[test]
fn batch_steps_do_not_allocate() {
    let (simulation, initial) = paper_circle(1_000);
    let specs: Vec<_> = (0..20)
        .map(|i| {
            let mut start = initial;
            start.position_i.x += 0.01 * f64::from(i);
            quatcopter_core::batch::VehicleSpec::from_simulation(&simulation, start, 1).unwrap()
        })
        .collect();
    let mut batch = Batch::new(0.001, &specs).unwrap();
    let count = count_allocations(|| batch.run_with_kernel(Batch::kernel(), 1_000).unwrap());
    assert_eq!(
        count, 0,
        "1 000 steps of 20 vehicles allocated {count} times"
    );
    assert!(batch.status(19).is_ok());
}
