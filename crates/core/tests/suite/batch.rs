//! The batch engine against `Simulation::run`, vehicle by vehicle.
//!
//! A fleet of different vehicles (masses, inertias, arms, motors, gains,
//! gravity, initial states, and hover, circle, waypoint and loop
//! trajectories) flies 10 s at dt = 1 ms in one batch and, one at a time,
//! through `Simulation::run`. The batch runs the single run's code over its
//! lanes (the same operations, the same `sin_cos` and `atan2`), so every
//! state, status and summary agrees bit for bit. The world's features (wind,
//! turbulence, drag, ground, disturbances, sensors, missions) are checked
//! the same way in `batch_world.rs`.

use nalgebra::{UnitQuaternion, Vector2, Vector3, Vector4};
use quatcopter_core::batch::{Batch, BatchError, Kernel, LANES, VehicleSpec};
use quatcopter_core::control::{Allocation, AttitudeError, CascadeConfig, Gains};
use quatcopter_core::dynamics::{Input, State, derivative, rk4_step};
use quatcopter_core::environment::Environment;
use quatcopter_core::sim::{Clock, Controller, Outcome, Sample, Simulation, Status};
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

/// The same state, bit for bit (the differences printed when not).
fn assert_close(a: &State, b: &State, what: &str) {
    assert_eq!(
        bits(a),
        bits(b),
        "{what}: differences {:?}: {a:?} vs {b:?}",
        diff(a, b)
    );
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
            Status::Completed,
            "vehicle {v} in the batch"
        );
        assert_eq!(batch.seed(v), 100 + v as u64);
    }
    assert_eq!(worst, [0.0; 5], "bit for bit");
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
        batch.step_with_voltages(&u).unwrap();
        for (v, ((sim, _), s)) in fleet.iter().zip(alone.iter_mut()).enumerate() {
            let input = Input { voltages: u[v] };
            *s = rk4_step(s, DT, |x| {
                derivative(x, &input, sim.vehicle(), sim.environment())
            });
        }
    }
    for (v, s) in alone.iter().enumerate() {
        let b = batch.state(v);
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
    let mut ran = Vec::new();
    for kernel in Kernel::ALL {
        let mut b = Batch::new(DT, &specs).unwrap();
        match b.run_with_kernel(kernel, 1500) {
            Ok(()) => ran.push(kernel),
            Err(e) => {
                assert_eq!(e, BatchError::Unavailable(kernel));
                assert!(!kernel.is_available());
                // Not a silent pass: the run says what it could not check.
                eprintln!("SKIPPED: the {kernel} build (this CPU lacks it)");
                continue;
            }
        }
        for v in 0..fleet.len() {
            assert_eq!(
                bits(&b.state(v)),
                bits(&threaded.state(v)),
                "vehicle {v}: the {kernel} build and Batch::run"
            );
        }
    }
    eprintln!(
        "kernel builds compared: {ran:?} (Batch::run used {})",
        Batch::kernel()
    );
    assert!(ran.contains(&Kernel::Baseline) && ran.contains(&Batch::kernel()));
    assert_eq!(
        ran.len(),
        Kernel::ALL.iter().filter(|k| k.is_available()).count()
    );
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
        Status::Diverged {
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
    assert_eq!(batch.status(6), Status::Completed);
    assert!((batch.time(6) - 1.0).abs() < 1e-12);
    // A reset flies it again (and it diverges again at once).
    batch.reset(&[7]);
    assert_eq!(batch.status(7), Status::Completed);
}

#[test]
fn bad_settings_are_refused_and_the_paper_error_and_prioritized_mixer_fly() {
    let fleet = fleet();
    let mut specs = specs(&fleet);
    assert_eq!(Batch::new(DT, &[]).unwrap_err(), BatchError::Empty);
    assert!(matches!(
        Batch::new(-1.0, &specs),
        Err(BatchError::Param(_))
    ));
    specs[2].control_every = 0;
    assert!(matches!(Batch::new(DT, &specs), Err(BatchError::Param(_))));
    specs[2].control_every = 1;
    // What the old kernel refused, the one implementation flies.
    specs[3].controller.attitude_error = AttitudeError::Paper;
    specs[4].controller.allocation = Allocation::Prioritized;
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(2_000);
    for v in [3, 4] {
        let s = &specs[v];
        let alone = s
            .simulation(Clock::new(DT, 2.0, 10.0, None).unwrap())
            .unwrap()
            .run(s.initial, &mut ());
        assert_eq!(batch.outcome(v), alone, "vehicle {v}");
    }
    let wrong = batch
        .step_with_voltages(&[Vector4::zeros(); 2])
        .unwrap_err();
    assert_eq!(
        wrong,
        BatchError::Length {
            what: "voltages",
            got: 2,
            vehicles: 9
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
    batch.write_states(&mut states).unwrap();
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

#[test]
fn state_rows_put_back_by_reset_to_rows_are_the_same_states_and_bad_rows_are_refused() {
    let fleet = fleet();
    let specs = specs(&fleet);
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(300);
    let width = State::TIMED_COLUMNS.len();
    let mut rows = vec![0.0; batch.len() * width];
    batch.state_rows(&mut rows).unwrap();
    for (v, row) in rows.chunks(width).enumerate() {
        assert_eq!(row[0], batch.time(v));
        assert_eq!(&row[1..], &batch.state(v).to_row()[..], "vehicle {v}");
    }
    let mut fresh = Batch::new(DT, &specs).unwrap();
    fresh.reset_to_rows(&rows).unwrap();
    let mut back = vec![0.0; rows.len()];
    fresh.state_rows(&mut back).unwrap();
    for (c, (a, b)) in rows.iter().zip(&back).enumerate() {
        let column = State::TIMED_COLUMNS[c % width];
        // The quaternion is normalised again: within an ulp or two.
        let tolerance = if column.starts_with('q') { 1e-15 } else { 0.0 };
        assert!((a - b).abs() <= tolerance, "{column}: {a} then {b}");
    }
    // Refused, naming the vehicle and the column, and nothing changed.
    let mut bad = |edit: &dyn Fn(&mut [f64])| {
        let mut r = rows.clone();
        edit(&mut r[2 * width..3 * width]);
        let e = fresh.reset_to_rows(&r).unwrap_err().to_string();
        let mut now = vec![0.0; rows.len()];
        fresh.state_rows(&mut now).unwrap();
        assert_eq!(now, back, "{e}: a refused reset changed the batch");
        e
    };
    assert_eq!(
        bad(&|r| r[14] = -1.0),
        "state row of vehicle 2: rotor speed omega1 = -1 must be >= 0 rad/s"
    );
    assert!(bad(&|r| r[7..11].fill(0.0)).contains("vehicle 2: the attitude"));
    assert!(bad(&|r| r[3] = f64::INFINITY).contains("vehicle 2: z = inf"));
    assert!(bad(&|r| r[0] = 0.5 * DT).contains("state.t"));
    assert!(matches!(
        fresh.reset_to_rows(&rows[1..]),
        Err(BatchError::Length { .. })
    ));
}

/// The batch's outcome of a vehicle is `Simulation::run`'s, bit for bit.
fn assert_outcome_matches(batch: &Outcome, alone: &Outcome, what: &str) {
    assert_eq!(batch, alone, "{what}");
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
            assert!(batch.status(v).is_ok());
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

/// The position-control limits ([`CascadeConfig::limits`]) are the same law
/// in the batch's lanes as alone: some vehicles with them, some without, far
/// setpoints (the speed bound), steep ones (the tilt limit) and a climb at
/// the thrust limit, every state bit for bit.
#[test]
fn position_limits_fly_in_the_batch_as_they_do_alone() {
    use quatcopter_core::control::PositionLimits;
    let fleet = fleet();
    let limits = PositionLimits {
        tilt: 0.5,
        speed_horizontal: 3.0,
        speed_up: 2.0,
        speed_down: 1.0,
        thrust_max: 0.8,
        thrust_min: 0.1,
    };
    let mut flown = Vec::new();
    for (i, (sim, s)) in fleet.into_iter().enumerate() {
        // Far from every start: 20 m across, 8 m up or down.
        let far = Trajectory::Hover(Hover {
            position: s.position_i + Vector3::new(20.0, -15.0, if i % 2 == 0 { 8.0 } else { -1.5 }),
            yaw: 0.3,
        });
        let Controller::Preset(c) = sim.controller() else {
            unreachable!("the fleet flies the preset")
        };
        let mut config = *c.config();
        // Every other vehicle with limits; the loop (4) keeps its schedule.
        if i % 2 == 1 || i == 8 {
            config.limits = Some(limits);
        }
        let trajectory = if i == 4 {
            sim.trajectory().clone()
        } else {
            far
        };
        flown.push((
            simulation(
                sim.vehicle().clone(),
                sim.environment().clone(),
                config,
                trajectory,
            ),
            s,
        ));
    }
    let mut batch = Batch::new(DT, &specs(&flown)).unwrap();
    let alone: Vec<_> = flown.iter().map(|(s, x)| scalar_samples(s, *x)).collect();
    for k in 0..=(STEPS / EVERY) as usize {
        for (v, (samples, _)) in alone.iter().enumerate() {
            assert_close(
                &batch.state(v),
                &samples[k],
                &format!("vehicle {v} at step {k}"),
            );
        }
        if k < (STEPS / EVERY) as usize {
            batch.run(EVERY);
        }
    }
    // And the limits flew: a limited vehicle's speed stayed near its bound
    // (the velocity loop's overshoot), an unlimited one's did not.
    let mut peak = [0.0_f64; 2];
    let mut b = Batch::new(DT, &specs(&flown)).unwrap();
    for _ in 0..(STEPS / 10) {
        b.run(10);
        peak[0] = peak[0].max(b.state(1).velocity_i.xy().norm());
        peak[1] = peak[1].max(b.state(0).velocity_i.xy().norm());
    }
    assert!(peak[0] < 3.3, "limited: {}", peak[0]);
    assert!(peak[1] > 3.5, "unlimited: {}", peak[1]);
}
