//! The batch engine flies the world as `Simulation::run` does, bit for bit.
//!
//! Nine different vehicles (three airframes and motors, the paper's and
//! other gains, circles, hovers, waypoints, the loop's attitude schedule, a
//! velocity setpoint, tilted and moving starts) fly 10 s at dt = 1 ms in one
//! batch and, one at a time, through `Simulation::run` (the run
//! [`VehicleSpec::simulation`] gives), with each feature of the world on
//! its own and all of them together: constant wind, 1 − cos gusts, Dryden
//! turbulence, body and rotor drag (with the rotor inertia terms), the
//! ground with landings, disturbances, the sensors and the EKF (the
//! vehicles on different schedules), take-off and landing missions. Every
//! vehicle's state every 0.5 s, its status and its whole outcome are its
//! single run's, bit for bit (the batch runs the single run's code over its
//! lanes, with the same operations); the requirement, 1e-9 m, holds a
//! fortiori. Each feature is checked to act (the flights differ from calm
//! ones, the ground is touched, the estimate is used).

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use quatcopter_core::batch::{Batch, BatchError, Kernel, VehicleSpec};
use quatcopter_core::control::{Allocation, CascadeConfig, Gains};
use quatcopter_core::dynamics::{Aero, State};
use quatcopter_core::environment::wind::{
    DrydenAltitude, DrydenConfig, Gust, GustShape, WindConfig,
};
use quatcopter_core::environment::{
    Disturbance, DisturbanceFrame, DisturbanceKind, Environment, Ground,
};
use quatcopter_core::estimation::EstimatorConfig;
use quatcopter_core::sensors::{
    BarometerParams, MagnetometerParams, PositionParams, SensorsConfig,
};
use quatcopter_core::sim::{Clock, Outcome, Sample, Sensing};
use quatcopter_core::trajectory::{
    Circle, Hover, Landing, LoopManeuver, Mission, Reference, Trajectory, VelocityPoint, Waypoint,
    Waypoints, Yaw,
};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

const DT: f64 = 0.001;
/// 10 s of flight.
const STEPS: u64 = 10_000;
/// The states are compared every this many steps (every 0.5 s).
const EVERY: u64 = 500;

/// What the world of a fleet has.
#[derive(Debug, Clone, Copy, Default)]
struct World {
    wind: bool,
    gust: bool,
    dryden: bool,
    drag: bool,
    ground: bool,
    disturbance: bool,
    sensors: bool,
    mission: bool,
}

const NONE: World = World {
    wind: false,
    gust: false,
    dryden: false,
    drag: false,
    ground: false,
    disturbance: false,
    sensors: false,
    mission: false,
};

const ALL: World = World {
    wind: true,
    gust: true,
    dryden: true,
    drag: true,
    ground: true,
    disturbance: true,
    sensors: true,
    mission: true,
};

fn vehicle(i: usize) -> Vehicle {
    let (mass, inertia, arm, k, b, motor) = match i % 3 {
        0 => (
            1.0,
            [0.025, 0.025, 0.030],
            [0.17, 0.17],
            5.0e-6,
            1.0e-7,
            Motor::from_time_constant(1000.0, 0.05).unwrap(),
        ),
        1 => (
            0.6,
            [0.006, 0.007, 0.011],
            [0.11, 0.09],
            3.1e-6,
            6.0e-8,
            Motor::from_time_constant(1500.0, 0.03).unwrap(),
        ),
        _ => (
            2.4,
            [0.06, 0.07, 0.11],
            [0.25, 0.22],
            1.6e-5,
            2.2e-7,
            Motor::from_passport(4.0e-5, 0.6, 900.0)
                .unwrap()
                .with_max_speed(880.0)
                .unwrap(),
        ),
    };
    Vehicle::new(
        mass,
        Vector3::from(inertia),
        RotorGeometry::new(arm[0], arm[1], k, b).unwrap(),
        motor,
    )
    .unwrap()
}

fn gains(kp: [f64; 3], kv: [f64; 3]) -> Gains {
    Gains::new("test", Vector3::from(kp), Vector3::from(kv)).unwrap()
}

fn hover(p: [f64; 3], yaw: f64) -> Trajectory {
    Trajectory::Hover(Hover {
        position: Vector3::from(p),
        yaw,
    })
}

/// Vehicle `i`'s reference and start (before the world changes them).
fn flight(i: usize, v: &Vehicle, g: f64) -> (Trajectory, State) {
    let rest = |p: [f64; 3]| State::at_rest(Vector3::from(p), v.hover_speed(g));
    let circle = |r: f64, h: f64, period: f64, yaw: Yaw| {
        Trajectory::Circle(Circle::new(Vector2::new(0.5, -1.0), r, h, period, yaw).unwrap())
    };
    let waypoints = || {
        let w = |time: f64, p: [f64; 3], yaw: f64| Waypoint {
            time,
            position: Vector3::from(p),
            yaw,
        };
        Trajectory::Waypoints(
            Waypoints::new(vec![
                w(0.5, [0.0, 0.0, 1.5], 0.0),
                w(3.0, [2.0, 1.0, 2.5], 1.5),
                w(6.0, [-1.0, 3.0, 1.5], 4.0),
                w(9.0, [0.0, 0.0, 2.0], -0.5),
            ])
            .unwrap(),
        )
    };
    match i {
        0 => (circle(3.0, 2.0, 60.0, Yaw::Follow), rest([3.5, -1.0, 2.0])),
        1 => (
            circle(1.2, 1.5, 6.0, Yaw::Fixed(0.4)),
            rest([1.7, -1.0, 1.5]),
        ),
        2 => {
            let mut s = rest([-1.0, 2.0, 3.0]);
            s.velocity_i = Vector3::new(0.8, -0.3, 0.4);
            s.attitude_ib = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.3);
            s.rates_b = Vector3::new(0.5, -0.7, 1.1);
            (hover([0.0, 0.0, 2.0], 1.0), s)
        }
        3 => (waypoints(), rest([0.0, 0.0, 1.5])),
        4 => (
            Trajectory::Loop(
                LoopManeuver::new(
                    -core::f64::consts::PI / 9.0,
                    1.0,
                    1.6,
                    2.0,
                    1.0,
                    Vector3::new(0.0, 14.0, 12.0),
                    0.0,
                )
                .unwrap(),
            ),
            rest([0.0, 0.0, 10.0]),
        ),
        5 => {
            let mut s = rest([0.2, 0.1, 5.0]);
            s.attitude_ib = UnitQuaternion::from_euler_angles(0.2, 0.1, 0.0);
            (hover([0.0, 0.0, 5.0], 0.3), s)
        }
        6 => (waypoints(), rest([0.3, -0.2, 1.5])),
        7 => {
            let mut s = rest([0.0, 0.0, 1.0]);
            s.velocity_i = Vector3::new(0.0, 0.5, 0.0);
            (circle(2.0, 1.0, 12.0, Yaw::Follow), s)
        }
        _ => (
            Trajectory::Setpoint(Reference::Velocity(VelocityPoint {
                velocity: Vector3::new(0.6, -0.2, 0.1),
                acceleration: Vector3::zeros(),
                yaw: 0.7,
            })),
            rest([0.0, 1.0, 3.0]),
        ),
    }
}

/// The wind of vehicle `i` in `world` (`None`: calm).
fn wind(world: World, i: usize) -> Option<WindConfig> {
    let k = i as f64;
    let constant = if world.wind {
        Vector3::new(2.0 + 0.3 * k, -1.0 + 0.2 * k, 0.1)
    } else {
        Vector3::zeros()
    };
    let gusts = if world.gust {
        let shape = if i.is_multiple_of(2) {
            GustShape::Pulse
        } else {
            GustShape::RiseAndHold
        };
        vec![
            Gust::new(
                1.0 + 0.2 * k,
                1.5,
                Vector3::new(3.0, -1.0 + 0.3 * k, 0.5),
                shape,
            )
            .unwrap(),
            Gust::new(6.0, 0.8, Vector3::new(-2.0, 1.0, -0.3), GustShape::Pulse).unwrap(),
        ]
    } else {
        vec![]
    };
    let dryden = world.dryden.then(|| {
        let altitude = if i.is_multiple_of(3) {
            DrydenAltitude::Fixed(20.0)
        } else {
            DrydenAltitude::Vehicle
        };
        DrydenConfig::new(8.0 + k, altitude, 0.2 * k, 3.0, 0).unwrap()
    });
    (world.wind || world.gust || world.dryden)
        .then(|| WindConfig::new(constant, gusts, dryden).unwrap())
}

/// The disturbances of vehicle `i`.
fn disturbances(i: usize) -> Vec<Disturbance> {
    let k = i as f64;
    vec![
        Disturbance::new(
            DisturbanceKind::Force,
            DisturbanceFrame::Inertial,
            1.0 + 0.1 * k,
            Some(0.5),
            Vector3::new(2.0, -1.0, 0.5),
        )
        .unwrap(),
        Disturbance::new(
            DisturbanceKind::Torque,
            DisturbanceFrame::Body,
            3.0,
            Some(0.02 + 0.01 * k),
            Vector3::new(0.05, -0.03, 0.02),
        )
        .unwrap(),
        Disturbance::new(
            DisturbanceKind::Force,
            DisturbanceFrame::Body,
            5.0 + 0.2 * k,
            None,
            Vector3::new(0.0, 0.3, 0.0),
        )
        .unwrap(),
        Disturbance::new(
            DisturbanceKind::Torque,
            DisturbanceFrame::Inertial,
            7.0,
            Some(0.3),
            Vector3::new(0.0, 0.0, 0.01),
        )
        .unwrap(),
    ]
}

/// The sensors of vehicle `i` (different schedules and suites).
fn sensing(i: usize) -> Sensing {
    let sensors = SensorsConfig {
        imu_rate: if i.is_multiple_of(2) { 1000.0 } else { 500.0 },
        position: (i != 5).then(|| PositionParams {
            rate: if i.is_multiple_of(3) { 10.0 } else { 20.0 },
            latency: [0.0, 0.05, 0.1][i % 3],
            ..PositionParams::default()
        }),
        barometer: (i % 4 != 1).then(BarometerParams::default),
        magnetometer: (i % 3 != 2).then(MagnetometerParams::default),
        ..SensorsConfig::default()
    };
    let clock = Clock::new(DT, 1.0, 10.0, None).unwrap();
    Sensing::new(sensors, EstimatorConfig::default(), 0, &clock).unwrap()
}

/// The nine vehicles in `world`.
fn fleet(world: World) -> Vec<VehicleSpec> {
    (0..9)
        .map(|i| {
            let v = vehicle(i);
            let v = if world.drag {
                v.with_aero(
                    Aero {
                        body_drag_linear: Vector3::new(0.01, 0.01, 0.02),
                        body_drag_quadratic: Vector3::new(0.01, 0.012, 0.02),
                        rotor_drag: if i.is_multiple_of(2) { 1.19e-4 } else { 0.0 },
                        rotor_drag_axial: 2.32e-4,
                        gyroscopic_inertia: (i % 3 != 0).then_some(3e-5),
                        reaction_inertia: (i % 3 != 1).then_some(3e-5),
                    }
                    .validated()
                    .unwrap(),
                )
            } else {
                v
            };
            let mut environment = Environment::default();
            if let Some(w) = wind(world, i) {
                environment = environment.with_wind(w);
            }
            if world.ground {
                environment = environment.with_ground(Ground::default());
            }
            if world.disturbance {
                environment = environment.with_disturbances(disturbances(i));
            }
            let g = environment.gravity();
            let (mut trajectory, mut initial) = flight(i, &v, g);
            let is_path = matches!(trajectory.reference(0.0), Reference::Path(_));
            let landing = Landing {
                at: 4.0 + 0.1 * i as f64,
                duration: 2.0,
                depth: 0.1,
            };
            if world.mission && is_path {
                // Take off from the ground below the path's start, fly it,
                // land.
                let start = *trajectory.reference(0.0).position().unwrap();
                trajectory = Trajectory::Mission(Box::new(
                    Mission::new(trajectory, Some(1.5), Some(landing)).unwrap(),
                ));
                initial = State::at_rest(Vector3::new(start.x, start.y, 0.0), 0.0);
            } else if world.ground && is_path {
                // Fly, then land on the plane.
                trajectory = Trajectory::Mission(Box::new(
                    Mission::new(trajectory, None, Some(landing)).unwrap(),
                ));
            }
            if world.ground && i == 4 {
                // The loop over the ground: start higher.
                initial.position_i.z = 20.0;
            }
            let custom = CascadeConfig {
                position_gains: gains([0.5, 0.4, 1.0], [1.2, 1.0, 1.8]),
                attitude_gains: gains([120.0, 90.0, 60.0], [22.0, 19.0, 15.0]),
                motor_gain: 80.0,
                acceleration_feedforward: true,
                allocation: if i == 6 {
                    Allocation::Prioritized
                } else {
                    Allocation::Clamp
                },
                ..CascadeConfig::paper()
            };
            VehicleSpec {
                vehicle: v,
                environment,
                controller: if i.is_multiple_of(2) {
                    CascadeConfig::paper()
                } else {
                    custom
                },
                trajectory,
                initial,
                seed: 40 + i as u64,
                divergence_distance: 50.0,
                control_every: if i == 3 { 2 } else { 1 },
                sensing: world.sensors.then(|| sensing(i)),
                faults: Vec::new(),
            }
        })
        .collect()
}

/// Every component of a state, as bits.
fn bits(s: &State) -> Vec<u64> {
    s.position_i
        .iter()
        .chain(s.velocity_i.iter())
        .chain(s.attitude_ib.coords.iter())
        .chain(s.rates_b.iter())
        .chain(s.rotor_speeds.iter())
        .map(|x| x.to_bits())
        .collect()
}

/// Each vehicle alone: its state every [`EVERY`] steps and its outcome.
fn alone(specs: &[VehicleSpec]) -> Vec<(Vec<State>, Outcome)> {
    let clock = Clock::new(DT, STEPS as f64 * DT, 1.0 / (EVERY as f64 * DT), None).unwrap();
    specs
        .iter()
        .map(|s| {
            let mut states = Vec::new();
            let sim = s.simulation(clock).unwrap();
            let outcome = sim.run(s.initial, &mut |x: &Sample<'_>| states.push(*x.state));
            (states, outcome)
        })
        .collect()
}

/// The batch of `specs` against each vehicle alone, bit for bit; the
/// outcomes.
fn assert_as_alone(what: &str, specs: &[VehicleSpec]) -> Vec<Outcome> {
    let runs = alone(specs);
    let mut batch = Batch::new(DT, specs).unwrap();
    for k in 0..=(STEPS / EVERY) as usize {
        for (v, (states, outcome)) in runs.iter().enumerate() {
            // A vehicle that stopped alone logged its last state and no more;
            // in the batch it keeps it.
            let want = states.get(k).unwrap_or(&outcome.final_state);
            let got = batch.state(v);
            assert_eq!(
                bits(&got),
                bits(want),
                "{what}: vehicle {v} at t = {} s: {got:?} vs {want:?}",
                k as f64 * EVERY as f64 * DT
            );
        }
        if k < (STEPS / EVERY) as usize {
            batch.run(EVERY);
        }
    }
    for (v, (_, outcome)) in runs.iter().enumerate() {
        assert_eq!(&batch.outcome(v), outcome, "{what}: vehicle {v}");
        assert_eq!(batch.status(v).name(), outcome.status.name(), "{what}: {v}");
    }
    runs.into_iter().map(|(_, o)| o).collect()
}

/// How far the flights of `a` end from those of `b`, per vehicle, m.
fn moved(a: &[Outcome], b: &[Outcome]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x.final_state.position_i - y.final_state.position_i).norm())
        .collect()
}

fn calm() -> Vec<Outcome> {
    alone(&fleet(NONE)).into_iter().map(|(_, o)| o).collect()
}

#[test]
fn calm_air() {
    let o = assert_as_alone("calm", &fleet(NONE));
    let s: Vec<_> = o
        .iter()
        .map(|o| (o.status.name(), o.final_state.position_i.z))
        .collect();
    assert!(o.iter().all(|o| o.status.is_ok()), "{s:?}");
}

#[test]
fn constant_wind() {
    let o = assert_as_alone(
        "wind",
        &fleet(World {
            wind: true,
            drag: true,
            ..NONE
        }),
    );
    let drag_only = assert_as_alone("drag", &fleet(World { drag: true, ..NONE }));
    assert!(
        moved(&o, &drag_only).iter().all(|d| *d > 1e-3),
        "the wind pushes"
    );
}

#[test]
fn gusts() {
    let o = assert_as_alone(
        "gusts",
        &fleet(World {
            gust: true,
            drag: true,
            ..NONE
        }),
    );
    let drag_only: Vec<_> = alone(&fleet(World { drag: true, ..NONE }))
        .into_iter()
        .map(|(_, o)| o)
        .collect();
    assert!(moved(&o, &drag_only).iter().all(|d| *d > 1e-4));
}

#[test]
fn dryden_turbulence() {
    let specs = fleet(World {
        dryden: true,
        drag: true,
        ..NONE
    });
    let o = assert_as_alone("dryden", &specs);
    let drag_only: Vec<_> = alone(&fleet(World { drag: true, ..NONE }))
        .into_iter()
        .map(|(_, o)| o)
        .collect();
    assert!(moved(&o, &drag_only).iter().all(|d| *d > 1e-4));
    // Each vehicle its own stream: another seed, another flight.
    let mut reseeded = specs.clone();
    reseeded[0].seed += 1;
    let other = alone(&reseeded[..1]);
    assert!(moved(&[other[0].1.clone()], &o[..1])[0] > 1e-6);
}

#[test]
fn drag() {
    let o = assert_as_alone("drag", &fleet(World { drag: true, ..NONE }));
    assert!(moved(&o, &calm()).iter().all(|d| *d > 1e-6));
}

#[test]
fn ground_with_landings() {
    let o = assert_as_alone(
        "ground",
        &fleet(World {
            ground: true,
            ..NONE
        }),
    );
    // Every path lands (not the loop, vehicle 4, nor the velocity setpoint,
    // vehicle 8): a touchdown, at rest on the plane.
    for (v, o) in o.iter().enumerate().filter(|(v, _)| ![4, 8].contains(v)) {
        assert!(o.summary.touchdown_speed.is_some(), "vehicle {v}: {o:?}");
        let z = o.final_state.position_i.z;
        assert!((0.0..0.1).contains(&z), "vehicle {v}: z = {z}");
    }
}

#[test]
fn disturbances_push() {
    let o = assert_as_alone(
        "disturbances",
        &fleet(World {
            disturbance: true,
            ..NONE
        }),
    );
    assert!(moved(&o, &calm()).iter().all(|d| *d > 1e-4));
}

#[test]
fn sensors_and_the_ekf() {
    let o = assert_as_alone(
        "sensors",
        &fleet(World {
            sensors: true,
            ..NONE
        }),
    );
    for (v, o) in o.iter().enumerate() {
        let e = o.summary.estimation.expect("an estimate");
        assert!(e.rms_position_estimate_error > 0.0, "vehicle {v}: {e:?}");
    }
    assert!(moved(&o, &calm()).iter().all(|d| *d > 1e-6));
}

#[test]
fn missions() {
    let o = assert_as_alone(
        "missions",
        &fleet(World {
            mission: true,
            ..NONE
        }),
    );
    // Taken off from z = 0 (the loop, vehicle 4, and the velocity setpoint,
    // vehicle 8, have no mission).
    for (v, o) in o.iter().enumerate().filter(|(v, _)| ![4, 8].contains(v)) {
        assert!(o.summary.min_altitude <= 0.0, "vehicle {v}: {o:?}");
    }
}

#[test]
fn the_whole_world_at_once() {
    let o = assert_as_alone("all", &fleet(ALL));
    let landed = o
        .iter()
        .filter(|o| o.summary.touchdown_speed.is_some())
        .count();
    let s: Vec<_> = o
        .iter()
        .map(|o| {
            (
                o.status,
                o.summary.touchdown_speed,
                o.final_state.position_i.z,
            )
        })
        .collect();
    // In the wind and the turbulence the paper's soft position gains lag:
    // some are still coming down at 10 s.
    assert!(landed >= 2, "{landed} landed: {s:?}");
    assert!(o.iter().all(|o| o.summary.estimation.is_some()));
}

#[test]
fn every_kernel_build_flies_the_world_bit_for_bit() {
    let specs = fleet(ALL);
    let mut reference = Batch::new(DT, &specs).unwrap();
    reference.run(3_000);
    let mut ran = Vec::new();
    for kernel in Kernel::ALL {
        let mut b = Batch::new(DT, &specs).unwrap();
        match b.run_with_kernel(kernel, 3_000) {
            Ok(()) => ran.push(kernel),
            Err(e) => {
                assert_eq!(e, BatchError::Unavailable(kernel));
                eprintln!("SKIPPED: the {kernel} build (this CPU lacks it)");
                continue;
            }
        }
        for v in 0..specs.len() {
            assert_eq!(
                bits(&b.state(v)),
                bits(&reference.state(v)),
                "vehicle {v}: the {kernel} build"
            );
            assert_eq!(b.outcome(v), reference.outcome(v), "vehicle {v}: {kernel}");
        }
    }
    eprintln!("kernel builds compared on the whole world: {ran:?}");
    assert!(ran.contains(&Kernel::Baseline));
}

#[test]
fn a_reset_restarts_the_wind_and_the_sensors_from_the_seed() {
    let specs = fleet(ALL);
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(2_000);
    batch.reset(&[3, 7]);
    batch.run(2_000);
    let mut fresh = Batch::new(DT, &specs).unwrap();
    fresh.run(2_000);
    for v in [3, 7] {
        assert_eq!(bits(&batch.state(v)), bits(&fresh.state(v)), "vehicle {v}");
        assert_eq!(batch.outcome(v), fresh.outcome(v), "vehicle {v}");
    }
}
