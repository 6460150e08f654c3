//! The batch engine against `Simulation::run`, vehicle by vehicle.
//!
//! A fleet of different vehicles (masses, inertias, arms, motors, gains,
//! gravity, initial states, and hover, circle, waypoint and loop
//! trajectories) flies 10 s at dt = 1 ms in one batch and, one at a time,
//! through `Simulation::run`. The plant step alone is the scalar arithmetic
//! and must agree bit for bit; the closed loop computes the desired
//! quaternion without trigonometry and the geodesic angle with a rational
//! atan, so it agrees to rounding: within 1e-9 m over the 10 s.

use nalgebra::{UnitQuaternion, Vector2, Vector3, Vector4};
use quatcopter_core::batch::{Batch, BatchError, LANES, VehicleSpec, VehicleStatus};
use quatcopter_core::control::{Allocation, AttitudeError, CascadeConfig, Gains};
use quatcopter_core::dynamics::{Input, State, derivative, rk4_step};
use quatcopter_core::environment::Environment;
use quatcopter_core::sim::{Clock, Outcome, Sample, Simulation, Status};
use quatcopter_core::trajectory::{
    Circle, Hover, LoopManeuver, Trajectory, Waypoint, Waypoints, Yaw,
};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

const DT: f64 = 0.001;
/// 10 s of flight.
const STEPS: u64 = 10_000;
/// The states are compared every this many steps (every 0.5 s).
const EVERY: u64 = 500;

fn vehicle(mass: f64, inertia: [f64; 3], arm: [f64; 2], k: f64, b: f64, motor: Motor) -> Vehicle {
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

fn simulation(
    vehicle: Vehicle,
    environment: Environment,
    config: CascadeConfig,
    trajectory: Trajectory,
) -> Simulation {
    Simulation::new(
        vehicle,
        environment,
        config,
        trajectory,
        Clock::new(DT, STEPS as f64 * DT, 1.0 / (EVERY as f64 * DT), None).unwrap(),
        50.0,
        None,
    )
    .unwrap()
}

/// Nine different vehicles, each with its own trajectory and start.
fn fleet() -> Vec<(Simulation, State)> {
    let px4 = || {
        vehicle(
            1.0,
            [0.025, 0.025, 0.030],
            [0.17, 0.17],
            5.0e-6,
            1.0e-7,
            Motor::from_time_constant(1000.0, 0.05).unwrap(),
        )
    };
    let small = || {
        vehicle(
            0.6,
            [0.006, 0.007, 0.011],
            [0.11, 0.09],
            3.1e-6,
            6.0e-8,
            Motor::from_time_constant(1500.0, 0.03).unwrap(),
        )
    };
    let heavy = || {
        vehicle(
            2.4,
            [0.06, 0.07, 0.11],
            [0.25, 0.22],
            1.6e-5,
            2.2e-7,
            Motor::from_passport(4.0e-5, 0.6, 900.0)
                .unwrap()
                .with_max_speed(880.0)
                .unwrap(),
        )
    };
    let earth = Environment::default();
    let paper = CascadeConfig::paper();
    let custom = CascadeConfig {
        position_gains: gains([0.5, 0.4, 1.0], [1.2, 1.0, 1.8]),
        attitude_gains: gains([120.0, 90.0, 60.0], [22.0, 19.0, 15.0]),
        motor_gain: 80.0,
        acceleration_feedforward: true,
        ..paper
    };
    let circle = |r: f64, h: f64, period: f64, yaw: Yaw| {
        Trajectory::Circle(Circle::new(Vector2::new(0.5, -1.0), r, h, period, yaw).unwrap())
    };
    let waypoints = Trajectory::Waypoints(
        Waypoints::new(vec![
            Waypoint {
                time: 0.5,
                position: Vector3::new(0.0, 0.0, 1.0),
                yaw: 0.0,
            },
            Waypoint {
                time: 3.0,
                position: Vector3::new(2.0, 1.0, 2.5),
                yaw: 1.5,
            },
            Waypoint {
                time: 6.0,
                position: Vector3::new(-1.0, 3.0, 1.5),
                yaw: 4.0,
            },
            Waypoint {
                time: 9.0,
                position: Vector3::new(0.0, 0.0, 2.0),
                yaw: -0.5,
            },
        ])
        .unwrap(),
    );
    let looped = Trajectory::Loop(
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
    );
    let hover = |p: [f64; 3], yaw: f64| {
        Trajectory::Hover(Hover {
            position: Vector3::from(p),
            yaw,
        })
    };
    let rest = |v: &Vehicle, env: &Environment, p: [f64; 3]| {
        State::at_rest(Vector3::from(p), v.hover_speed(env.gravity()))
    };

    let mut out = Vec::new();
    // 0: the paper's circle.
    let v = px4();
    let s0 = rest(&v, &earth, [3.5, -1.0, 2.0]);
    out.push((
        simulation(v, earth.clone(), paper, circle(3.0, 2.0, 60.0, Yaw::Follow)),
        s0,
    ));
    // 1: a fast circle with a fixed heading, small vehicle, own gains.
    let v = small();
    let s1 = rest(&v, &earth, [1.5, -0.5, 1.0]);
    out.push((
        simulation(
            v,
            earth.clone(),
            custom,
            circle(1.2, 1.5, 6.0, Yaw::Fixed(0.4)),
        ),
        s1,
    ));
    // 2: heavy vehicle hovering after a tilted, spinning, moving start.
    let v = heavy();
    let mut s2 = rest(&v, &earth, [-1.0, 2.0, 3.0]);
    s2.velocity_i = Vector3::new(0.8, -0.3, 0.4);
    s2.attitude_ib = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.3);
    s2.rates_b = Vector3::new(0.5, -0.7, 1.1);
    s2.rotor_speeds = Vector4::new(600.0, 650.0, 700.0, 620.0);
    out.push((
        simulation(v, earth.clone(), paper, hover([0.0, 0.0, 2.0], 1.0)),
        s2,
    ));
    // 3: waypoints, PX4 vehicle, on the Moon-ish gravity of another world.
    let v = px4();
    let low_g = Environment::new(3.7).unwrap();
    let s3 = rest(&v, &low_g, [0.0, 0.0, 1.0]);
    out.push((simulation(v, low_g.clone(), custom, waypoints.clone()), s3));
    // 4: the paper's loop (attitude schedule, flips through inverted).
    let v = px4();
    let s4 = rest(&v, &earth, [0.0, 0.0, 10.0]);
    out.push((simulation(v, earth.clone(), paper, looped), s4));
    // 5: hover at a yaw past π from upside down.
    let v = small();
    let mut s5 = rest(&v, &earth, [0.2, 0.1, 5.0]);
    s5.attitude_ib = UnitQuaternion::from_euler_angles(3.0, 0.1, 0.0);
    out.push((
        simulation(v, earth.clone(), paper, hover([0.0, 0.0, 5.0], 3.6)),
        s5,
    ));
    // 6: waypoints on the heavy vehicle with the paper's gains.
    let v = heavy();
    let s6 = rest(&v, &earth, [0.3, -0.2, 1.2]);
    out.push((simulation(v, earth.clone(), paper, waypoints), s6));
    // 7: a circle entered from off the path, yaw following, heavy vehicle.
    let v = heavy();
    let mut s7 = rest(&v, &earth, [0.0, 0.0, 0.5]);
    s7.velocity_i = Vector3::new(0.0, 0.5, 0.0);
    out.push((
        simulation(
            v,
            earth.clone(),
            custom,
            circle(2.0, 1.0, 12.0, Yaw::Follow),
        ),
        s7,
    ));
    // 8: the PX4 vehicle at the paper's circle's start (a plain copy of 0
    // with another start).
    let v = px4();
    let s8 = rest(&v, &earth, [3.5, -1.0, 2.0]);
    out.push((
        simulation(v, earth.clone(), paper, circle(3.0, 2.0, 60.0, Yaw::Follow)),
        s8,
    ));
    out
}

fn specs(fleet: &[(Simulation, State)]) -> Vec<VehicleSpec> {
    fleet
        .iter()
        .enumerate()
        .map(|(i, (sim, s))| VehicleSpec::from_simulation(sim, *s, 100 + i as u64).unwrap())
        .collect()
}

/// `Simulation::run`'s state every [`EVERY`] steps, and its outcome.
fn scalar_samples(sim: &Simulation, initial: State) -> (Vec<State>, Status) {
    let mut samples = Vec::new();
    let outcome = sim.run(initial, &mut |s: &Sample<'_>| samples.push(*s.state));
    (samples, outcome.status)
}

/// The largest differences between two states: position [m], velocity
/// [m/s], attitude (quaternion components), rates [rad/s], rotor speeds
/// [rad/s].
fn diff(a: &State, b: &State) -> [f64; 5] {
    [
        (a.position_i - b.position_i).amax(),
        (a.velocity_i - b.velocity_i).amax(),
        (a.attitude_ib.coords - b.attitude_ib.coords).amax(),
        (a.rates_b - b.rates_b).amax(),
        (a.rotor_speeds - b.rotor_speeds).amax(),
    ]
}

/// Tolerances for [`diff`] over a 10 s closed-loop flight.
const TOL: [f64; 5] = [1e-9, 1e-9, 1e-9, 1e-8, 1e-7];

fn assert_close(a: &State, b: &State, what: &str) {
    let d = diff(a, b);
    for (k, (d, t)) in d.iter().zip(TOL).enumerate() {
        assert!(
            d <= &t,
            "{what}: component {k} differs by {d:e} (tolerance {t:e}): {a:?} vs {b:?}"
        );
    }
}

#[test]
fn every_vehicle_flies_as_it_does_alone() {
    let fleet = fleet();
    let mut batch = Batch::new(DT, &specs(&fleet)).unwrap();
    assert_eq!(batch.len(), fleet.len());
    let alone: Vec<_> = fleet.iter().map(|(s, x)| scalar_samples(s, *x)).collect();
    let mut worst = [0.0f64; 5];
    for k in 0..=(STEPS / EVERY) as usize {
        for (v, (samples, _)) in alone.iter().enumerate() {
            let b = batch.state(v);
            assert_close(
                &b,
                &samples[k],
                &format!("vehicle {v} at t = {} s", k as f64 * 0.5),
            );
            let d = diff(&b, &samples[k]);
            for i in 0..5 {
                worst[i] = worst[i].max(d[i]);
            }
            assert!(
                (batch.time(v) - k as f64 * EVERY as f64 * DT).abs() < 1e-12,
                "vehicle {v}: {:?} at {}",
                batch.status(v),
                batch.time(v)
            );
        }
        if k < (STEPS / EVERY) as usize {
            batch.run(EVERY);
        }
    }
    for (v, (_, status)) in alone.iter().enumerate() {
        assert_eq!(*status, Status::Completed, "vehicle {v} alone");
        assert_eq!(
            batch.status(v),
            VehicleStatus::Flying,
            "vehicle {v} in the batch"
        );
        assert_eq!(batch.seed(v), 100 + v as u64);
    }
    // The differences are rounding, not zero everywhere nor near the bound.
    eprintln!("worst differences over the fleet: {worst:?}");
    // They are also real flights: the circle vehicle went a sixth of the way round.
    let p = batch.state(0).position_i;
    assert!(
        (p - Vector3::new(
            0.5 + 3.0 * (core::f64::consts::TAU / 6.0).cos(),
            -1.0 + 3.0 * (core::f64::consts::TAU / 6.0).sin(),
            2.0
        ))
        .norm()
            < 0.5,
        "{p:?}"
    );
}

#[test]
fn the_open_loop_plant_step_is_the_scalar_one_bit_for_bit() {
    let fleet = fleet();
    let mut batch = Batch::new(DT, &specs(&fleet)).unwrap();
    let mut alone: Vec<State> = fleet.iter().map(|(_, s)| *s).collect();
    // Voltages that change every step and differ per vehicle and rotor.
    let volts = |step: u64, v: usize| {
        Vector4::from_fn(|r, _| 0.4 + 0.25 * ((step as f64) * 0.003 + (v * 4 + r) as f64).sin())
    };
    for step in 0..2_000 {
        let u: Vec<_> = (0..fleet.len()).map(|v| volts(step, v)).collect();
        batch.step_with_voltages(&u);
        for (v, ((sim, _), s)) in fleet.iter().zip(alone.iter_mut()).enumerate() {
            let input = Input { voltages: u[v] };
            *s = rk4_step(s, DT, |x| {
                derivative(x, &input, sim.vehicle(), sim.environment())
            });
        }
    }
    for (v, s) in alone.iter().enumerate() {
        let b = batch.state(v);
        let bits = |s: &State| -> Vec<u64> {
            s.position_i
                .iter()
                .chain(s.velocity_i.iter())
                .chain(s.attitude_ib.coords.iter())
                .chain(s.rates_b.iter())
                .chain(s.rotor_speeds.iter())
                .map(|x| x.to_bits())
                .collect()
        };
        assert_eq!(bits(&b), bits(s), "vehicle {v}: {b:?} vs {s:?}");
        assert!((batch.time(v) - 2.0).abs() < 1e-12);
    }
}

#[test]
fn every_kernel_build_and_the_thread_split_agree_bit_for_bit() {
    let fleet = fleet();
    let specs = specs(&fleet);
    let mut threaded = Batch::new(DT, &specs).unwrap();
    threaded.run(1500);
    let mut stepped = Batch::new(DT, &specs).unwrap();
    for _ in 0..1500 {
        stepped.step();
    }
    for kernel in ["avx512f", "avx2", "baseline"] {
        let mut b = Batch::new(DT, &specs).unwrap();
        let used = b.run_with_kernel(kernel, 1500);
        eprintln!("{kernel}: ran {used}");
        for v in 0..fleet.len() {
            assert_eq!(
                b.state(v),
                threaded.state(v),
                "vehicle {v}: {used} and Batch::run"
            );
        }
    }
    for v in 0..fleet.len() {
        assert_eq!(
            stepped.state(v),
            threaded.state(v),
            "vehicle {v}: run(n) and n steps"
        );
    }
}

#[test]
fn reset_puts_some_vehicles_back_and_leaves_the_others() {
    let fleet = fleet();
    let specs = specs(&fleet);
    let mut batch = Batch::new(DT, &specs).unwrap();
    let mut untouched = Batch::new(DT, &specs).unwrap();
    batch.run(2_000);
    untouched.run(2_000);
    // Vehicle 1 back to its start, vehicle 5 to a new state.
    batch.reset(&[1]);
    let mut elsewhere = fleet[5].1;
    elsewhere.position_i = Vector3::new(1.0, 1.0, 4.0);
    batch.reset_to(5, &elsewhere);
    assert_eq!(batch.state(1), fleet[1].1);
    assert_eq!(batch.time(1), 0.0);
    assert_eq!(batch.time(5), 0.0);
    assert_eq!(batch.state(5), elsewhere);
    batch.run(3_000);
    untouched.run(3_000);
    // The others went on as if nothing happened.
    for v in [0, 2, 3, 4, 6, 7, 8] {
        assert_eq!(batch.state(v), untouched.state(v), "vehicle {v}");
        assert!((batch.time(v) - 5.0).abs() < 1e-12);
    }
    // The reset ones flew 3 s from where they were put, as alone.
    let three = |sim: &Simulation| {
        let mut s = sim.clone();
        s.set_clock(Clock::new(DT, 3.0, 1.0, None).unwrap())
            .unwrap();
        s
    };
    let alone1 = three(&fleet[1].0).run(fleet[1].1, &mut ()).final_state;
    let alone5 = three(&fleet[5].0).run(elsewhere, &mut ()).final_state;
    assert_close(&batch.state(1), &alone1, "vehicle 1 after its reset");
    assert_close(&batch.state(5), &alone5, "vehicle 5 after its reset");
    assert!((batch.time(1) - 3.0).abs() < 1e-12);
    // A reset of all gives a batch that flies as a fresh one, bit for bit.
    let all: Vec<usize> = (0..batch.len()).collect();
    batch.reset(&all);
    let mut fresh = Batch::new(DT, &specs).unwrap();
    batch.run(700);
    fresh.run(700);
    for v in all {
        assert_eq!(batch.state(v), fresh.state(v), "vehicle {v}");
    }
}

#[test]
fn a_diverging_vehicle_stops_as_it_does_alone_and_the_others_fly_on() {
    let fleet = fleet();
    let mut specs = specs(&fleet);
    // Vehicle 7 starts 2 m off its circle: with a 1.5 m limit it stops at once.
    specs[7].divergence_distance = 1.5;
    let mut sim7 = fleet[7].0.clone();
    sim7.set_divergence_distance(1.5).unwrap();
    let alone = sim7.run(fleet[7].1, &mut ());
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(1_000);
    let Status::Diverged {
        time,
        position_error,
    } = alone.status
    else {
        panic!("alone it should diverge: {:?}", alone.status);
    };
    match batch.status(7) {
        VehicleStatus::Diverged {
            time: t,
            position_error: e,
        } => {
            assert_eq!(t, time);
            assert!(
                (e - position_error).abs() < 1e-12,
                "{e} vs {position_error}"
            );
        }
        other => panic!("vehicle 7: {other:?}"),
    }
    assert_eq!(batch.state(7), alone.final_state);
    assert_eq!(batch.status(6), VehicleStatus::Flying);
    assert!((batch.time(6) - 1.0).abs() < 1e-12);
    // A reset flies it again (and it diverges again at once).
    batch.reset(&[7]);
    assert_eq!(batch.status(7), VehicleStatus::Flying);
}

#[test]
fn settings_the_kernel_lacks_are_refused() {
    let fleet = fleet();
    let mut specs = specs(&fleet);
    assert_eq!(Batch::new(DT, &[]).unwrap_err(), BatchError::Empty);
    assert!(matches!(
        Batch::new(-1.0, &specs),
        Err(BatchError::Param(_))
    ));
    specs[3].controller.attitude_error = AttitudeError::Paper;
    assert_eq!(
        Batch::new(DT, &specs).unwrap_err(),
        BatchError::Unsupported {
            vehicle: 3,
            what: "attitude_error = \"paper\""
        }
    );
    specs[3].controller.attitude_error = AttitudeError::Geodesic;
    specs[4].controller.allocation = Allocation::Prioritized;
    assert!(matches!(
        Batch::new(DT, &specs),
        Err(BatchError::Unsupported { vehicle: 4, .. })
    ));
    // The batch flies the paper's plant: a world beyond it is refused.
    specs[4].controller.allocation = Allocation::Clamp;
    specs[5].environment = specs[5]
        .environment
        .clone()
        .with_ground(quatcopter_core::dynamics::Ground::default());
    assert_eq!(
        Batch::new(DT, &specs).unwrap_err(),
        BatchError::Unsupported {
            vehicle: 5,
            what: "[ground]"
        }
    );
}

#[test]
fn many_vehicles_in_partial_blocks_read_back_in_order() {
    // 2·LANES + 1 vehicles: the last block is mostly padding.
    let fleet = fleet();
    let n = 2 * LANES + 1;
    let specs: Vec<_> = (0..n)
        .map(|i| {
            let (sim, s) = &fleet[i % fleet.len()];
            VehicleSpec::from_simulation(sim, *s, i as u64).unwrap()
        })
        .collect();
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(300);
    let mut states = vec![fleet[0].1; n];
    batch.write_states(&mut states);
    for (i, s) in states.iter().enumerate() {
        let (sim, x) = &fleet[i % fleet.len()];
        let short = {
            let mut s = sim.clone();
            s.set_clock(Clock::new(DT, 0.3, 10.0, None).unwrap())
                .unwrap();
            s
        };
        assert_close(
            s,
            &short.run(*x, &mut ()).final_state,
            &format!("vehicle {i}"),
        );
    }
}

/// `|a − b| ≤ 1e-9 max(|a|, |b|)`.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The batch's outcome of a vehicle against `Simulation::run`'s: the same
/// status (name, time, error), steps and time, and the statistics the sweep
/// writes to 1e-9 relative.
fn assert_outcome_matches(batch: &Outcome, alone: &Outcome, what: &str) {
    let (b, a) = (&batch.summary, &alone.summary);
    assert_eq!(batch.status.name(), alone.status.name(), "{what}: status");
    match (batch.status, alone.status) {
        (
            Status::Diverged {
                time: tb,
                position_error: eb,
            },
            Status::Diverged {
                time: ta,
                position_error: ea,
            },
        ) => assert!(tb == ta && close(eb, ea), "{what}: {batch:?} vs {alone:?}"),
        (Status::NonFinite { time: tb }, Status::NonFinite { time: ta }) => {
            assert_eq!(tb, ta, "{what}");
        }
        _ => {}
    }
    assert_eq!(
        (b.steps, b.simulated_time),
        (a.steps, a.simulated_time),
        "{what}"
    );
    let opt = [
        (
            "rms_position_error",
            b.rms_position_error,
            a.rms_position_error,
        ),
        (
            "max_position_error",
            b.max_position_error,
            a.max_position_error,
        ),
        (
            "final_position_error",
            b.final_position_error,
            a.final_position_error,
        ),
    ];
    for (name, x, y) in opt {
        assert_eq!(x.is_some(), y.is_some(), "{what}: {name} {x:?} vs {y:?}");
        if let (Some(x), Some(y)) = (x, y) {
            assert!(close(x, y), "{what}: {name} {x:e} vs {y:e}");
        }
    }
    for (name, x, y) in [
        ("max_tilt", b.max_tilt, a.max_tilt),
        ("min_altitude", b.min_altitude, a.min_altitude),
        ("final_tilt", b.final_tilt, a.final_tilt),
        ("final_speed", b.final_speed, a.final_speed),
    ] {
        assert!(close(x, y), "{what}: {name} {x:e} vs {y:e}");
    }
}

#[test]
fn every_vehicles_statistics_are_those_of_its_run_alone() {
    let fleet = fleet();
    let mut batch = Batch::new(DT, &specs(&fleet)).unwrap();
    batch.run(STEPS);
    for (v, (sim, x)) in fleet.iter().enumerate() {
        let alone = sim.run(*x, &mut ());
        let got = batch.outcome(v);
        assert_outcome_matches(&got, &alone, &format!("vehicle {v}"));
        assert_eq!(batch.summary(v), got.summary);
        assert_eq!(batch.status(v).name(), "ok");
        assert_eq!(got.final_state, batch.state(v));
    }
    // The loop's attitude phases have no desired position: its error is
    // over fewer steps than its time, and it is not the hover's zero.
    let looped = batch.summary(4);
    assert!(looped.rms_position_error.is_some_and(|e| e > 0.0));
    assert!(looped.max_tilt > 3.0, "the loop flies inverted: {looped:?}");
}

#[test]
fn a_diverged_vehicles_statistics_stop_where_it_stopped() {
    let fleet = fleet();
    // Vehicle 7 starts 2.74 m off its circle: with a 1.5 m limit it stops
    // at t = 0. Vehicle 2 starts 2.45 m off its hover point and swings out
    // to 4.7 m: with a 3 m limit it stops some steps later.
    for (v, limit) in [(7, 1.5), (2, 3.0)] {
        let mut specs = specs(&fleet);
        specs[v].divergence_distance = limit;
        let mut sim = fleet[v].0.clone();
        sim.set_divergence_distance(limit).unwrap();
        let alone = sim.run(fleet[v].1, &mut ());
        let Status::Diverged { time, .. } = alone.status else {
            panic!("vehicle {v}: alone it should diverge: {:?}", alone.status);
        };
        assert_eq!(time > 0.0, v == 2, "vehicle {v}: diverged at {time} s");
        let mut batch = Batch::new(DT, &specs).unwrap();
        // Before any step the batch has not checked it yet, and the outcome
        // does the check `Simulation::run` does at its last tick.
        if v == 7 {
            assert!(batch.status(v).is_flying());
            assert_outcome_matches(&batch.outcome(v), &alone, "vehicle 7 before a step");
        }
        batch.run(STEPS);
        assert_eq!(batch.status(v).name(), "diverged");
        assert_outcome_matches(&batch.outcome(v), &alone, &format!("vehicle {v}"));
        // The others flew on to the end.
        assert_eq!(batch.outcome(8).summary.steps, STEPS);
    }
}

#[test]
fn reset_clears_the_statistics() {
    let fleet = fleet();
    let specs = specs(&fleet);
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(2_000);
    batch.reset(&[1, 4]);
    batch.run(3_000);
    let three = |sim: &Simulation| {
        let mut s = sim.clone();
        s.set_clock(Clock::new(DT, 3.0, 1.0, None).unwrap())
            .unwrap();
        s
    };
    for v in [1, 4] {
        let alone = three(&fleet[v].0).run(fleet[v].1, &mut ());
        assert_outcome_matches(
            &batch.outcome(v),
            &alone,
            &format!("vehicle {v} after its reset"),
        );
    }
    let mut fresh = Batch::new(DT, &specs).unwrap();
    fresh.run(3_000);
    for v in [1, 4] {
        assert_eq!(batch.summary(v), fresh.summary(v), "vehicle {v}");
    }
}
