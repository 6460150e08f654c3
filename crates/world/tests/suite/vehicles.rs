//! The world's vehicles: one flown from outside (its motor inputs set each
//! tick, as a Python policy or a flight firmware sets them) to known
//! answers, several vehicles in one world addressed by index and name, and
//! a front end that steps the world in its own loop with the world's
//! [`Pacer`] (the firmware bridge's shape), which flies the same flight as
//! the engine's thread.

use nalgebra::Vector3;
use quatcopter_world::{
    Command, Engine, FlightMode, Options, Pacer, Pacing, PilotKind, Reply, Startup, VehicleKey,
    World,
};

const HOVER: &str = include_str!("../../../../scenarios/hover.toml");
const NOISY: &str = include_str!("../../../../scenarios/paper-circle-noisy.toml");

fn scenario(text: &str) -> quatcopter_scenario::Scenario {
    quatcopter_scenario::parse(text, "test.toml").unwrap()
}

/// `U = Ω_hover / Ω_idle` for hover.toml's vehicle: √(m g / 4k) / 1000.
fn hover_input() -> f64 {
    (1.0_f64 * 9.81 / (4.0 * 5.0e-6)).sqrt() / 1000.0
}

#[test]
fn a_vehicle_flown_from_outside_flies_the_inputs_it_is_given() {
    let mut w = World::new("hover", scenario(HOVER)).flown_from_outside();
    assert_eq!(w.vehicle(0).pilot(), PilotKind::Outside);
    assert_eq!(*w.mode(), FlightMode::Outside);
    // The hover inputs hold the vehicle where it starts (at rest at the
    // hover speed): an equilibrium of eqs. (4)–(6).
    let u = hover_input();
    w.set_motor_inputs(0, [u; 4]).unwrap();
    for _ in 0..2000 {
        assert!(w.tick());
    }
    let s = w.state(0);
    assert!(
        (s.position_i - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-9,
        "{s:?}"
    );
    assert_eq!(w.run().control().voltages, nalgebra::Vector4::repeat(u));
    // Inputs cut: the rotors spin down (t_c = 0.05 s) and it falls; more
    // than ½ g t² would give is never lost, and after 0.5 s it has lost
    // most of it (the thrust gone within a few t_c).
    w.set_motor_inputs(0, [0.0; 4]).unwrap();
    let z0 = w.state(0).position_i.z;
    for _ in 0..500 {
        assert!(w.tick());
    }
    let fell = z0 - w.state(0).position_i.z;
    let free = 0.5 * 9.81 * 0.25;
    assert!(
        fell < free && fell > 0.5 * free,
        "fell {fell} m, free fall {free} m"
    );
    // Ω decays as e^(−t/t_c): after 0.5 s = 10 t_c, from 700 rad/s.
    assert!(w.state(0).rotor_speeds.max() < 700.5 * (-10.0_f64).exp() * 1.01);
    // Out of range: refused, naming the input; nothing changes.
    let e = w.set_motor_inputs(0, [0.5, 0.5, 1.5, 0.5]).unwrap_err();
    assert_eq!(e.field, "inputs[2]");
    assert_eq!(
        w.vehicle(0).run().motor_inputs(),
        Some(&nalgebra::Vector4::zeros())
    );
    // The autopilot's commands do not apply; the world's do.
    let e = w.apply(Command::Hold).unwrap_err();
    assert!(e.message.contains("flown from outside"), "{e}");
    w.apply(Command::RotorHealth {
        rotor: 2,
        health: 0.5,
    })
    .unwrap();
    w.apply(Command::MotorInputs { inputs: [u; 4] }).unwrap();
    // The snapshot says who flies it.
    let snap = w.snapshot(1, Pacing::Lockstep, false, None);
    assert_eq!(snap.mode, FlightMode::Outside);
    assert_eq!(snap.vehicles[0].pilot, PilotKind::Outside);
    let json = serde_json::to_value(&snap).unwrap();
    assert_eq!(json["mode"]["mode"], "outside");
    assert_eq!(json["vehicles"][0]["pilot"], "outside");
}

#[test]
fn an_autopilot_vehicle_refuses_motor_inputs() {
    let mut w = World::new("hover", scenario(HOVER));
    let e = w
        .apply(Command::MotorInputs { inputs: [0.5; 4] })
        .unwrap_err();
    assert_eq!(e.command, "motor_inputs");
    assert!(e.message.contains("autopilot"), "{e}");
}

#[test]
fn a_front_end_reads_the_sensors_of_the_vehicle_it_flies() {
    let mut w = World::new("noisy", scenario(NOISY)).flown_from_outside();
    assert!(World::new("hover", scenario(HOVER)).readings(0).is_none());
    w.set_motor_inputs(0, [0.6; 4]).unwrap();
    for _ in 0..100 {
        assert!(w.tick());
    }
    let r = w.readings(0).expect("the scenario has [sensors]");
    // At rest-ish near level, the accelerometer reads about the specific
    // force along body z (thrust/mass), a few m/s².
    let f = r.specific_force_b.expect("an accelerometer");
    assert!(f.z > 5.0 && f.z < 15.0 && f.xy().norm() < 2.0, "{f}");
    assert!(r.gyro_b.is_some());
}

#[test]
fn several_vehicles_fly_in_one_world_each_addressed_by_index_or_name() {
    let mut w = World::new("first", scenario(HOVER));
    let i = w
        .add_vehicle("second", scenario(HOVER), Startup::Outside)
        .unwrap();
    assert_eq!(i, 1);
    let e = w
        .add_vehicle("second", scenario(HOVER), Startup::Armed)
        .unwrap_err();
    assert_eq!(e.field, "name");
    let other_dt = scenario(&HOVER.replacen("dt = 0.001", "dt = 0.002", 1));
    let e = w
        .add_vehicle("third", other_dt, Startup::Armed)
        .unwrap_err();
    assert_eq!(e.field, "scenario");
    assert_eq!(w.find(&VehicleKey::Name("second".into())).unwrap(), 1);
    assert_eq!(w.find(&VehicleKey::Index(0)).unwrap(), 0);
    let e = w.find(&VehicleKey::Name("nope".into())).unwrap_err();
    assert!(
        e.message.contains("`first`") && e.message.contains("`second`"),
        "{e}"
    );
    // Each flies its own: the first goes to a point, the second hovers on
    // its inputs.
    w.apply_to(
        0,
        Command::GoTo {
            position: [2.0, 0.0, 2.0],
            yaw: None,
            speed: None,
        },
    )
    .unwrap();
    w.set_motor_inputs(1, [hover_input(); 4]).unwrap();
    // (hover.toml flies the paper's slow position gains: 20 s to settle.)
    for _ in 0..20_000 {
        assert!(w.tick());
    }
    let d = (w.state(0).position_i - Vector3::new(2.0, 0.0, 2.0)).norm();
    assert!(d < 0.05, "{d} m from the go-to's target");
    assert!((w.state(1).position_i - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-9);
    assert_eq!(w.tick_count(), 20_000);
    let s = w.snapshot_of(1, 1, Pacing::Lockstep, false, None);
    assert_eq!(s.vehicles.len(), 2);
    assert_eq!(s.vehicles[1].name, "second");
    assert_eq!(s.mode, FlightMode::Outside);
    // A vehicle joins at the start only.
    assert!(
        w.add_vehicle("late", scenario(HOVER), Startup::Armed)
            .unwrap_err()
            .message
            .contains("start")
    );
    // A reset starts both again.
    w.reset();
    assert_eq!(w.tick_count(), 0);
    assert_eq!(w.vehicles().len(), 2);
    assert_eq!(w.vehicle(1).pilot(), PilotKind::Outside);
}

/// The firmware bridge's shape: its own loop — read the state, compute the
/// motor inputs (here a fixed law), set them, step — paced by the world's
/// [`Pacer`] (here as fast as it computes, so the test takes no wall time).
/// The same inputs at the same ticks through the engine's thread, in
/// lockstep, fly the same flight bit for bit.
#[test]
fn a_front_end_with_its_own_loop_flies_as_the_engine_does() {
    let law = |z: f64| [(hover_input() + 0.2 * (2.5 - z)).clamp(0.0, 1.0); 4];
    let mut w = World::new("hover", scenario(HOVER)).flown_from_outside();
    let mut pacer = Pacer::new(Pacing::Fastest).unwrap();
    for _ in 0..300 {
        let inputs = law(w.state(0).position_i.z);
        w.set_motor_inputs(0, inputs).unwrap();
        if let Some(at) = pacer.deadline(std::time::Instant::now(), w.tick_count(), w.dt()) {
            std::thread::sleep(at.saturating_duration_since(std::time::Instant::now()));
        }
        assert!(w.tick());
    }
    let engine = Engine::spawn(
        World::new("hover", scenario(HOVER)).flown_from_outside(),
        Options {
            pacing: Pacing::Lockstep,
            ..Options::default()
        },
    )
    .unwrap();
    let live = engine.handle();
    for _ in 0..300 {
        let z = live.latest().vehicle.position_i[2];
        live.request(Command::MotorInputs { inputs: law(z) })
            .unwrap();
        let Reply::Stepped { .. } = live.request(Command::Step { ticks: 1 }).unwrap() else {
            panic!("a step answers stepped")
        };
    }
    let there = live.latest();
    let p: [f64; 3] = w.state(0).position_i.into();
    assert_eq!(
        there.vehicle.position_i.map(f64::to_bits),
        p.map(f64::to_bits)
    );
    assert_eq!(there.tick, 300);
    // It climbed towards 2.5 m.
    assert!(p[2] > 2.0, "{p:?}");
    let e = live
        .request_to(VehicleKey::Name("nope".into()), Command::Hold)
        .unwrap_err();
    assert_eq!((e.command.as_str(), e.field.as_str()), ("hold", "vehicle"));
}
