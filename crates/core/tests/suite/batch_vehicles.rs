//! Real vehicles in the batch engine, bit for bit as `Simulation::run`
//! flies each: the paper's DC motors and thrust curves with asymmetric lags
//! side by side in one block, batteries (one running empty), and failures
//! (motor stops, thrust losses, a failed cell, frozen and dropped sensors).
//! And an open-loop check of the battery's sag on the paper's motor: a held
//! command settles at `Ω_idle U · V/V_ref`.

use nalgebra::{Vector2, Vector3, Vector4};
use quatcopter_core::batch::{Batch, VehicleSpec};
use quatcopter_core::control::CascadeConfig;
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment;
use quatcopter_core::estimation::EstimatorConfig;
use quatcopter_core::sensors::{PositionParams, SensorsConfig};
use quatcopter_core::sim::{
    Clock, FailingSensor, Fault, FaultKind, Outcome, Sample, Sensing, SensorFailure, Status,
};
use quatcopter_core::trajectory::{Circle, Hover, Trajectory, Yaw};
use quatcopter_core::vehicle::{
    Battery, BatterySpec, LIPO_CELL_CURVE, Motor, RotorGeometry, ThrustCurve, Vehicle,
};

const DT: f64 = 0.001;
const STEPS: u64 = 6_000;
const EVERY: u64 = 250;

fn pack(capacity_mah: f64) -> Battery {
    Battery::new(BatterySpec {
        cells: 4,
        capacity_mah,
        cell_resistance: 0.02,
        curve: LIPO_CELL_CURVE,
        reference_voltage: 14.8,
        initial_soc: 1.0,
        empty_voltage: 3.3,
        motor_efficiency: 0.7,
        avionics_power: 3.0,
    })
    .unwrap()
}

/// Vehicle `i`: the paper's DC motor (even) or a thrust curve with a fast
/// rise and a slow fall (odd), some with a battery.
fn vehicle(i: usize) -> Vehicle {
    let k = 5.0e-6;
    let rotors = RotorGeometry::new(0.17, 0.17, k, 1.0e-7).unwrap();
    let motor = if i.is_multiple_of(2) {
        Motor::from_time_constant(1000.0, 0.05).unwrap()
    } else {
        // 5.2 N per rotor at full command, a little idle thrust.
        let curve = ThrustCurve::new([0.05, 0.6, 4.55], k, 0.02, 0.08).unwrap();
        Motor::from_thrust_curve(curve)
    };
    let v = Vehicle::new(1.0, Vector3::new(0.025, 0.025, 0.03), rotors, motor).unwrap();
    match i {
        2 | 3 | 7 => v.with_battery(pack(5000.0)),
        // Empty within the flight.
        5 => v.with_battery(pack(10.0)),
        _ => v,
    }
}

fn faults(i: usize) -> Vec<Fault> {
    let f = |kind, at| Fault::new(kind, at).unwrap();
    match i {
        1 => vec![f(
            FaultKind::ThrustLoss {
                motor: 2,
                fraction: 0.25,
            },
            1.5,
        )],
        3 => vec![f(FaultKind::BatteryCell, 2.0)],
        4 => vec![f(FaultKind::MotorStop { motor: 0 }, 3.0)],
        6 => vec![
            f(
                FaultKind::Sensor {
                    sensor: FailingSensor::Position,
                    failure: SensorFailure::Freeze,
                    duration: Some(1.0),
                },
                1.0,
            ),
            f(
                FaultKind::Sensor {
                    sensor: FailingSensor::Gyro,
                    failure: SensorFailure::Dropout,
                    duration: Some(0.05),
                },
                3.0,
            ),
        ],
        8 => vec![f(
            FaultKind::ThrustLoss {
                motor: 0,
                fraction: 0.1,
            },
            0.7,
        )],
        _ => Vec::new(),
    }
}

fn fleet() -> Vec<VehicleSpec> {
    let env = Environment::default();
    (0..10)
        .map(|i| {
            let v = vehicle(i);
            let g = env.gravity();
            let (trajectory, start) = if i % 3 == 0 {
                let c = Circle::new(Vector2::zeros(), 2.0, 3.0, 10.0, Yaw::Follow).unwrap();
                (Trajectory::Circle(c), Vector3::new(2.0, 0.0, 3.0))
            } else {
                let p = Vector3::new(0.1 * i as f64, 0.0, 3.0);
                (
                    Trajectory::Hover(Hover {
                        position: p,
                        yaw: 0.2,
                    }),
                    p - Vector3::new(0.0, 0.2, 0.3),
                )
            };
            let sensing = (i == 6).then(|| {
                let sensors = SensorsConfig {
                    position: Some(PositionParams::default()),
                    ..SensorsConfig::default()
                };
                let clock = Clock::new(DT, 1.0, 100.0, None).unwrap();
                Sensing::new(sensors, EstimatorConfig::default(), 3, &clock).unwrap()
            });
            VehicleSpec {
                initial: State::at_rest(start, v.hover_speed(g)),
                vehicle: v,
                environment: env.clone(),
                controller: CascadeConfig::paper(),
                trajectory,
                seed: 11 + i as u64,
                divergence_distance: 50.0,
                control_every: 1,
                sensing,
                faults: faults(i),
            }
        })
        .collect()
}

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

#[test]
fn curves_batteries_and_failures_fly_in_the_batch_as_alone() {
    let specs = fleet();
    let runs = alone(&specs);
    let mut batch = Batch::new(DT, &specs).unwrap();
    for k in 0..=(STEPS / EVERY) as usize {
        for (v, (states, outcome)) in runs.iter().enumerate() {
            let want = states.get(k).unwrap_or(&outcome.final_state);
            assert_eq!(
                bits(&batch.state(v)),
                bits(want),
                "vehicle {v} at t = {} s",
                k as f64 * EVERY as f64 * DT
            );
        }
        if k < (STEPS / EVERY) as usize {
            batch.run(EVERY);
        }
    }
    for (v, (_, outcome)) in runs.iter().enumerate() {
        assert_eq!(&batch.outcome(v), outcome, "vehicle {v}");
    }
    // Each feature acted: the small pack emptied (its own status, in the
    // batch too), the stopped motor lost the vehicle, the others flew.
    let status = |v: usize| runs[v].1.status;
    assert!(
        matches!(status(5), Status::BatteryEmpty { .. }),
        "{:?}",
        status(5)
    );
    assert!(matches!(batch.status(5), Status::BatteryEmpty { .. }));
    // The stopped motor lost the vehicle: 3 s after the stop it has fallen
    // tens of metres, tumbling (this test has no ground, and the run's
    // divergence check does not fire within that time), while every
    // healthy vehicle holds within centimetres.
    let (start, end) = (runs[4].0[0], *runs[4].0.last().unwrap());
    assert!(
        start.position_i.z - end.position_i.z > 20.0 && end.rates_b.norm() > 10.0,
        "a stopped motor: fell {} m, rates {} rad/s",
        start.position_i.z - end.position_i.z,
        end.rates_b.norm()
    );
    for v in [0, 1, 2, 3, 6, 7, 8, 9] {
        assert!(status(v).is_ok(), "vehicle {v}: {:?}", status(v));
    }
    let b = runs[3].1.summary.battery.unwrap();
    assert!(b.battery_energy_used_wh > 0.0 && b.battery_final_soc < 1.0);
}

#[test]
fn a_held_command_on_a_sagging_pack_settles_at_its_share_of_the_speed() {
    // Open loop, no cascade: eq. (6) with U held sees V/V_ref of the
    // reference voltage, so Ω → Ω_idle U V / V_ref.
    let v = vehicle(2);
    let spec = VehicleSpec {
        initial: State::at_rest(Vector3::new(0.0, 0.0, 100.0), 0.0),
        vehicle: v,
        environment: Environment::default(),
        controller: CascadeConfig::paper(),
        trajectory: Trajectory::Hover(Hover {
            position: Vector3::new(0.0, 0.0, 100.0),
            yaw: 0.0,
        }),
        seed: 1,
        divergence_distance: 1e9,
        control_every: 1,
        sensing: None,
        faults: Vec::new(),
    };
    let mut batch = Batch::new(DT, &[spec]).unwrap();
    let u = 0.6;
    for _ in 0..2000 {
        batch.step_with_voltages(&[Vector4::repeat(u)]).unwrap();
    }
    let o = batch.outcome(0);
    let b = o.summary.battery.unwrap();
    let ratio = b.battery_final_voltage / 14.8;
    let w = batch.state(0).rotor_speeds[0];
    // 2 s = 40 time constants: settled to the held ratio (it drifts by the
    // voltage's own slow sag, ~1e-4 over a time constant).
    assert!(
        (w - 1000.0 * u * ratio).abs() < 1e-3 * w,
        "Ω = {w}, Ω_idle U V/V_ref = {}",
        1000.0 * u * ratio
    );
    assert!(
        (ratio - 1.0).abs() > 0.02,
        "the pack is not at its reference: {ratio}"
    );
}
