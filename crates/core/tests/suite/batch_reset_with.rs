//! `Batch::reset_with`: a vehicle given a new spec at a reset flies as the
//! vehicle of a fresh batch of that spec, bit for bit, and the others fly
//! on as if nothing happened.
//!
//! Eleven vehicles (over more than one block whatever the lane width) fly
//! the hover and the circle in Dryden turbulence, some on sensors and the
//! EKF, for 0.7 s; then four of them (the first, one mid-block, one of the
//! second block, the last: the lane that the filler lanes of a partial
//! block repeat) get a new spec: another mass, inertia and motor time
//! constant, another seed, start and trajectory. Over the next 2 s every
//! state (every 0.1 s), status and outcome of a replaced vehicle is that
//! of the same spec alone in a fresh batch, and every other vehicle's is
//! that of the batch never touched.

use nalgebra::{Vector2, Vector3};
use quatcopter_core::batch::{Batch, BatchError, VehicleSpec};
use quatcopter_core::control::CascadeConfig;
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment;
use quatcopter_core::environment::wind::{DrydenAltitude, DrydenConfig, WindConfig};
use quatcopter_core::estimation::EstimatorConfig;
use quatcopter_core::sensors::SensorsConfig;
use quatcopter_core::sim::{Clock, Sensing};
use quatcopter_core::trajectory::{Circle, Hover, Trajectory, Yaw};
use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};

const DT: f64 = 0.001;
const BEFORE: u64 = 700;
const AFTER: u64 = 2000;
const EVERY: u64 = 100;

/// A 1 kg quad-X scaled: mass ×`m`, inertia ×`j`, motor time constant `tc`.
fn vehicle(m: f64, j: f64, tc: f64) -> Vehicle {
    Vehicle::new(
        m,
        Vector3::new(0.025, 0.025, 0.030) * j,
        RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).unwrap(),
        Motor::from_time_constant(1000.0, tc).unwrap(),
    )
    .unwrap()
}

fn sensing() -> Sensing {
    let clock = Clock::new(DT, 1.0, 10.0, None).unwrap();
    Sensing::new(
        SensorsConfig::default(),
        EstimatorConfig::default(),
        0,
        &clock,
    )
    .unwrap()
}

/// Vehicle `i`'s spec; `variant` changes its parameters, seed, start and
/// trajectory (keeping whether it senses).
fn spec(i: usize, variant: bool) -> VehicleSpec {
    let k = i as f64 + if variant { 0.5 } else { 0.0 };
    let v = if variant {
        vehicle(1.0 + 0.03 * k, 0.9 + 0.02 * k, 0.04 + 0.002 * k)
    } else {
        vehicle(1.0, 1.0, 0.05)
    };
    let dryden = DrydenConfig::new(6.0 + k, DrydenAltitude::Vehicle, 0.3 * k, 3.0, 0).unwrap();
    let environment = Environment::default().with_wind(
        WindConfig::new(Vector3::new(2.0, -0.5 * k, 0.0), vec![], Some(dryden)).unwrap(),
    );
    let g = environment.gravity();
    let circling = (i + usize::from(variant)).is_multiple_of(2);
    let trajectory = if circling {
        Trajectory::Circle(
            Circle::new(
                Vector2::new(0.0, 0.0),
                2.0 + 0.1 * k,
                2.0,
                20.0,
                Yaw::Follow,
            )
            .unwrap(),
        )
    } else {
        Trajectory::Hover(Hover {
            position: Vector3::new(0.1 * k, -0.2, 2.5),
            yaw: 0.1 * k,
        })
    };
    let start = if circling {
        Vector3::new(2.0 + 0.1 * k, 0.0, 2.0)
    } else {
        Vector3::new(0.0, 0.1 * k, 2.0)
    };
    VehicleSpec {
        initial: State::at_rest(start, v.hover_speed(g)),
        vehicle: v,
        environment,
        controller: CascadeConfig::paper(),
        trajectory,
        seed: 7 + 13 * i as u64 + u64::from(variant) * 1000,
        divergence_distance: 50.0,
        control_every: 1,
        sensing: (i % 3 == 1).then(sensing),
        faults: Vec::new(),
    }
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

#[test]
fn a_new_spec_at_a_reset_flies_as_a_fresh_batch_of_it() {
    const N: usize = 11;
    let replaced = [0usize, 2, 9, N - 1];
    let specs: Vec<VehicleSpec> = (0..N).map(|i| spec(i, false)).collect();
    let mut batch = Batch::new(DT, &specs).unwrap();
    let mut untouched = batch.clone();
    batch.run(BEFORE);
    untouched.run(BEFORE);
    for &v in &replaced {
        batch.reset_with(v, spec(v, true)).unwrap();
        assert_eq!(batch.time(v), 0.0);
        assert_eq!(batch.seed(v), spec(v, true).seed);
        assert_eq!(batch.spec(v).vehicle.mass(), spec(v, true).vehicle.mass());
    }
    let mut fresh: Vec<Batch> = replaced
        .iter()
        .map(|&v| Batch::new(DT, &[spec(v, true)]).unwrap())
        .collect();
    for _ in 0..AFTER / EVERY {
        batch.run(EVERY);
        untouched.run(EVERY);
        for f in &mut fresh {
            f.run(EVERY);
        }
        for v in 0..N {
            let want = match replaced.iter().position(|&r| r == v) {
                Some(k) => (fresh[k].state(0), fresh[k].status(0), fresh[k].time(0)),
                None => (untouched.state(v), untouched.status(v), untouched.time(v)),
            };
            assert_eq!(bits(&batch.state(v)), bits(&want.0), "vehicle {v}");
            assert_eq!(batch.status(v), want.1, "vehicle {v}");
            assert_eq!(batch.time(v).to_bits(), want.2.to_bits(), "vehicle {v}");
        }
    }
    for v in 0..N {
        let want = match replaced.iter().position(|&r| r == v) {
            Some(k) => fresh[k].outcome(0),
            None => untouched.outcome(v),
        };
        assert_eq!(batch.outcome(v), want, "vehicle {v}");
        assert!(batch.status(v).is_ok(), "vehicle {v} still flies");
    }
    // The replaced vehicles do fly their new specs: they differ from the
    // untouched ones.
    for &v in &replaced {
        assert_ne!(
            bits(&batch.state(v)),
            bits(&untouched.state(v)),
            "vehicle {v}"
        );
    }
}

#[test]
fn a_refused_spec_changes_nothing() {
    let specs: Vec<VehicleSpec> = (0..3).map(|i| spec(i, false)).collect();
    let mut batch = Batch::new(DT, &specs).unwrap();
    batch.run(50);
    let before = batch.clone();
    // Vehicle 0 flies on the truth; vehicle 1 on sensors.
    let mut sensing = spec(0, true);
    sensing.sensing = Some(self::sensing());
    let mut truth = spec(1, true);
    truth.sensing = None;
    let mut no_control = spec(2, true);
    no_control.control_every = 0;
    let mut bad_distance = spec(2, true);
    bad_distance.divergence_distance = -1.0;
    for (v, s) in [(0, sensing), (1, truth), (2, no_control), (2, bad_distance)] {
        let e = batch.reset_with(v, s).unwrap_err();
        assert!(
            matches!(e, BatchError::Unsupported { vehicle, .. } if vehicle == v)
                || matches!(e, BatchError::Param(_)),
            "{e}"
        );
    }
    for v in 0..3 {
        assert_eq!(bits(&batch.state(v)), bits(&before.state(v)));
        assert_eq!(batch.time(v), before.time(v));
        assert_eq!(batch.seed(v), before.seed(v));
    }
}
