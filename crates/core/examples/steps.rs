//! One vehicle flown by `Simulation::run` for a given number of steps: the
//! paper circle (the PX4 SIH quad of `scenarios/paper-circle.toml`, the
//! paper's gains, R = 3 m, H = 2 m, T = 60 s, yaw following, dt = 1 ms).
//! For instruction counts, against the straight-line kernel of
//! `shared/bench/plain-kernel`:
//!
//! ```text
//! cargo build --release -p quatcopter-core --example steps
//! valgrind --tool=callgrind target/release/examples/steps 100000
//! valgrind --tool=callgrind target/release/examples/steps 200000
//! ```
//!
//! The difference of the two counts over 100 000 is the cost of one step
//! (the set-up cancels).
//!
//! `steps N world` flies the built-in `paper-circle-turbulence-noisy`'s
//! world instead (Dryden turbulence in a 3 m/s mean wind, body drag, the
//! ICM-20602 IMU, RTK fixes at 10 Hz 0.1 s late, barometer, compass, the
//! EKF), `steps N world batch M` a batch of `M` of them (seeds 1..=M): the
//! world's cost per vehicle-step, without building the command line.

use quatcopter_core::control::CascadeConfig;
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::{Vector2, Vector3};
use quatcopter_core::sim::{Clock, Simulation};
use quatcopter_core::trajectory::{Circle, Trajectory, Yaw};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

fn main() {
    let steps: u64 = std::env::args()
        .nth(1)
        .map_or(100_000, |a| a.parse().expect("a number of steps"));
    let vehicle = Vehicle::new(
        1.0,
        Vector3::new(0.025, 0.025, 0.030),
        RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).expect("rotors"),
        Motor::from_time_constant(1000.0, 0.05).expect("motor"),
    )
    .expect("vehicle");
    let environment = Environment::default();
    let trajectory = Trajectory::Circle(
        Circle::new(Vector2::zeros(), 3.0, 2.0, 60.0, Yaw::Follow).expect("circle"),
    );
    let initial = State::at_rest(
        Vector3::new(3.0, 0.0, 2.0),
        vehicle.hover_speed(environment.gravity()),
    );
    let simulation = Simulation::new(
        vehicle,
        environment,
        CascadeConfig::paper(),
        trajectory,
        Clock::new(0.001, steps as f64 * 0.001, 100.0, None).expect("clock"),
        50.0,
        None,
    )
    .unwrap();
    let world = std::env::args().nth(2).as_deref() == Some("world");
    let (simulation, rest) = if world {
        (world_of(&simulation, steps), 3)
    } else {
        (simulation, 2)
    };
    let arg = |k: usize| std::env::args().nth(rest + k - 2);
    // N steps of a batch of M of these vehicles: `steps N batch M`.
    if arg(2).as_deref() == Some("batch") {
        let n: usize = arg(3).map_or(1000, |a| a.parse().expect("a number of vehicles"));
        let spec = quatcopter_core::batch::VehicleSpec::from_simulation(&simulation, initial, 1)
            .expect("spec");
        let specs: Vec<_> = (0..n)
            .map(|i| {
                let mut s = spec.clone();
                s.initial.position_i.x += 1e-3 * i as f64;
                s.seed = 1 + i as u64;
                s
            })
            .collect();
        let mut batch = quatcopter_core::batch::Batch::new(0.001, &specs).expect("batch");
        let start = std::time::Instant::now();
        batch.run(steps);
        let seconds = start.elapsed().as_secs_f64();
        println!(
            "{n} vehicles x {steps} steps in {seconds:.3} s = {:.2} M vehicle-steps/s ({} kernel); {:?}",
            (n as u64 * steps) as f64 / seconds / 1e6,
            quatcopter_core::batch::Batch::kernel(),
            batch.state(0).position_i
        );
        return;
    }
    // Parts alone, for instruction counts: `steps N rk4|cascade|reference`.
    if let Some(part) = arg(2) {
        use std::hint::black_box;
        let plant =
            quatcopter_core::dynamics::Plant::new(simulation.vehicle(), simulation.environment());
        let mut acc = 0.0;
        let mut state = initial;
        let cascade = quatcopter_core::control::Cascade::new(
            CascadeConfig::paper(),
            simulation.vehicle(),
            simulation.environment(),
        );
        let start = std::time::Instant::now();
        for k in 0..steps {
            let t = k as f64 * 0.001;
            match part.as_str() {
                "rk4" => {
                    let u = quatcopter_core::nalgebra::Vector4::repeat(0.7);
                    state = quatcopter_core::dynamics::rk4_step(black_box(&state), 0.001, |x| {
                        plant.derivative(x, &u, None)
                    });
                }
                "cascade" => {
                    let r = simulation.trajectory().reference(1.0);
                    acc += cascade.compute(black_box(&r), black_box(&state)).voltages[0];
                }
                "bare" => {
                    let r = simulation.trajectory().reference(t);
                    let o = cascade.compute(&r, &state);
                    state = quatcopter_core::dynamics::rk4_step(&state, 0.001, |x| {
                        plant.derivative(x, &o.voltages, None)
                    });
                }
                "sincos" => acc += probe_sin_cos(black_box(t)).0,
                "atan2" => acc += quatcopter_core::math::trig::atan2(black_box(t), black_box(0.3)),
                "tt" => {
                    let a = quatcopter_core::nalgebra::Vector3::new(black_box(0.1), 0.2, 0.3);
                    acc +=
                        quatcopter_core::control::thrust_tilt_attitude(&a, black_box(t), 1.0, 9.81)
                            .1
                            .w;
                }
                "geo" => {
                    let q = black_box(state.attitude_ib);
                    acc += quatcopter_core::math::quaternion::geodesic_error(&q, black_box(&q)).x;
                }
                _ => {
                    acc += simulation
                        .trajectory()
                        .reference(black_box(t))
                        .yaw()
                        .unwrap()
                }
            }
        }
        let seconds = start.elapsed().as_secs_f64();
        println!(
            "{part}: {:.2} M/s; {acc} {:?}",
            steps as f64 / seconds / 1e6,
            state.position_i
        );
        return;
    }
    let start = std::time::Instant::now();
    let outcome = simulation.run(initial, &mut ());
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{steps} steps in {seconds:.3} s = {:.2} M steps/s; {}, final r {:?}",
        steps as f64 / seconds / 1e6,
        outcome.status.name(),
        outcome.final_state.position_i
    );
}

/// `simulation`'s vehicle and circle for `steps` steps in the world of the
/// built-in `paper-circle-turbulence-noisy` (its figures, as its file
/// gives them).
fn world_of(simulation: &Simulation, steps: u64) -> Simulation {
    use quatcopter_core::environment::wind::{DrydenAltitude, DrydenConfig, WindConfig};
    use quatcopter_core::estimation::EstimatorConfig;
    use quatcopter_core::sensors::{
        AccelerometerParams, BarometerParams, GyroParams, MagnetometerParams, PositionParams,
        SensorsConfig,
    };
    use quatcopter_core::sim::Sensing;
    use quatcopter_core::vehicle::Aero;
    let clock = Clock::new(0.001, steps as f64 * 0.001, 100.0, None).expect("clock");
    let vehicle = simulation.vehicle().clone().with_aero(Aero {
        body_drag_linear: Vector3::zeros(),
        body_drag_quadratic: Vector3::repeat(0.01),
        rotor_drag: 0.0,
        rotor_drag_axial: 0.0,
        gyroscopic_inertia: None,
        reaction_inertia: None,
    });
    let dryden = DrydenConfig::new(15.4, DrydenAltitude::Vehicle, 0.0, 3.0, 1).expect("dryden");
    let wind = WindConfig::new(Vector3::new(3.0, 0.0, 0.0), vec![], Some(dryden)).expect("wind");
    let environment = simulation.environment().clone().with_wind(wind);
    let sensors = SensorsConfig {
        imu_rate: 1000.0,
        gyro: GyroParams {
            noise_density: 6.98e-5,
            bias_random_walk: 1.94e-5,
            initial_bias: Vector3::new(0.002, -0.0015, 0.001),
        },
        accelerometer: AccelerometerParams {
            noise_density: 9.81e-4,
            bias_random_walk: 3.0e-3,
            initial_bias: Vector3::new(0.02, -0.015, 0.05),
        },
        position: Some(PositionParams {
            noise_std: Vector3::new(0.02, 0.02, 0.03),
            rate: 10.0,
            latency: 0.1,
        }),
        barometer: Some(BarometerParams {
            noise_std: 0.1,
            rate: 50.0,
        }),
        magnetometer: Some(MagnetometerParams {
            heading_std: 0.03,
            rate: 50.0,
        }),
    };
    let sensing =
        Sensing::new(sensors, EstimatorConfig::default(), 1, &clock).expect("the sensing");
    Simulation::new(
        vehicle,
        environment,
        CascadeConfig::paper(),
        simulation.trajectory().clone(),
        clock,
        50.0,
        Some(sensing),
    )
    .expect("the world")
}

/// For reading the machine code of the project's `sin_cos` on `f64`.
#[inline(never)]
#[must_use]
pub fn probe_sin_cos(x: f64) -> (f64, f64) {
    quatcopter_core::math::trig::sin_cos(x)
}

/// For reading the machine code of the project's `atan2` on `f64`.
#[inline(never)]
#[must_use]
pub fn probe_atan2(y: f64, x: f64) -> f64 {
    quatcopter_core::math::trig::atan2(y, x)
}
