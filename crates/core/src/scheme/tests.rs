//! Building and evaluating small schemes.

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use super::library::dynamic::UnitDelay;
use super::*;
use crate::dynamics::State;
use crate::trajectory::{PathPoint, Reference};

fn block(name: &str, block: Block) -> BlockSpec {
    BlockSpec {
        name: name.into(),
        block,
    }
}

fn wire(from: &str, to: &str) -> Wire {
    Wire {
        from: WireEnd::parse(from).unwrap(),
        to: WireEnd::parse(to).unwrap(),
    }
}

fn hold() -> Reference {
    Reference::Path(PathPoint::hold(Vector3::new(1.0, 2.0, 3.0), 0.5))
}

fn state() -> State {
    State::at_rest(Vector3::new(0.5, 0.0, 3.0), 700.0)
}

/// A scheme whose voltages are `k · (position_d − position)` in the first
/// three components (a toy, to test the plumbing).
fn toy(k: f64) -> SchemeSpec {
    SchemeSpec {
        blocks: vec![
            block("err", Block::Sum(vec![1.0, -1.0].into())),
            block("k", Block::Gain(k)),
            block("zero", Block::Constant(Value::scalar(0.0))),
            block("split", Block::Demux(3)),
            block("mux", Block::Mux(PortType::Vector4)),
            block("output", Block::Output),
        ],
        wires: vec![
            wire("trajectory.position", "err.in1"),
            wire("sensor.position", "err.in2"),
            wire("err.out", "k.in"),
            wire("k.out", "split.in"),
            wire("split.out1", "mux.in1"),
            wire("split.out2", "mux.in2"),
            wire("split.out3", "mux.in3"),
            wire("zero.out", "mux.in4"),
            wire("mux.out", "output.voltages"),
        ],
        probes: vec![WireEnd::parse("err.out").unwrap()],
    }
}

#[test]
fn a_toy_scheme_computes_and_probes() {
    let mut s = Scheme::build(&toy(2.0)).unwrap();
    let out = s.compute(0.0, &hold(), &state());
    assert_eq!(out.voltages, Vector4::new(1.0, 4.0, 0.0, 0.0));
    assert_eq!(s.probe_names(), ["err.out.x", "err.out.y", "err.out.z"]);
    assert_eq!(s.probe_values(), [0.5, 2.0, 0.0]);
    // Unconnected telemetry: zero, identity, None.
    assert_eq!(out.thrust_d, 0.0);
    assert_eq!(out.acceleration_d, None);
    assert_eq!(out.euler_d, None);
    assert_eq!(out.attitude_d, UnitQuaternion::identity());
}

#[test]
fn the_order_puts_every_block_after_its_sources() {
    let mut spec = toy(1.0);
    spec.blocks.reverse();
    let s = Scheme::build(&spec).unwrap();
    let names: Vec<&str> = s.blocks().iter().map(|b| b.name).collect();
    let pos = |n: &str| names.iter().position(|x| *x == n).unwrap();
    assert!(pos("sensor") < pos("err"));
    assert!(pos("err") < pos("k"));
    assert!(pos("k") < pos("split"));
    assert!(pos("split") < pos("mux"));
    assert!(pos("mux") < pos("output"));
}

#[test]
fn a_loop_through_a_delay_integrates() {
    // acc = delay + 1 each step: an accumulator counting steps.
    let spec = SchemeSpec {
        blocks: vec![
            block("one", Block::Constant(Value::scalar(1.0))),
            block("acc", Block::Sum(vec![1.0, 1.0].into())),
            block(
                "z",
                Block::UnitDelay(UnitDelay::new([10.0, 0.0, 0.0, 0.0]), PortType::Scalar),
            ),
            block("v", Block::Mux(PortType::Vector4)),
            block("output", Block::Output),
        ],
        wires: vec![
            wire("one.out", "acc.in1"),
            wire("z.out", "acc.in2"),
            wire("acc.out", "z.in"),
            wire("acc.out", "v.in1"),
            wire("z.out", "v.in2"),
            wire("one.out", "v.in3"),
            wire("one.out", "v.in4"),
            wire("v.out", "output.voltages"),
        ],
        probes: vec![],
    };
    let mut s = Scheme::build(&spec).unwrap();
    let first = s.compute(0.0, &hold(), &state()).voltages;
    assert_eq!(
        (first[0], first[1]),
        (11.0, 10.0),
        "the delay's initial value"
    );
    let second = s.compute(0.001, &hold(), &state()).voltages;
    assert_eq!((second[0], second[1]), (12.0, 11.0));
}

#[test]
fn a_product_broadcasts_a_scalar() {
    let spec = SchemeSpec {
        blocks: vec![
            block("two", Block::Constant(Value::scalar(2.0))),
            block(
                "v",
                Block::Constant(Value {
                    ty: PortType::Vector4,
                    data: [1.0, 2.0, 3.0, 4.0],
                }),
            ),
            block("p", Block::Product),
            block("output", Block::Output),
        ],
        wires: vec![
            wire("two.out", "p.in1"),
            wire("v.out", "p.in2"),
            wire("p.out", "output.voltages"),
        ],
        probes: vec![],
    };
    let mut s = Scheme::build(&spec).unwrap();
    assert_eq!(
        s.compute(0.0, &hold(), &state()).voltages,
        Vector4::new(2.0, 4.0, 6.0, 8.0)
    );
}

fn err(spec: &SchemeSpec) -> SchemeError {
    Scheme::build(spec).expect_err("should be rejected")
}

#[test]
fn unknown_ports_and_blocks_are_named() {
    let mut spec = toy(1.0);
    spec.wires[2] = wire("err.out", "k.input");
    let e = err(&spec);
    assert_eq!(e.place, Place::Wire(2));
    assert!(
        e.message.contains("block `k` (gain) has no input `input`"),
        "{e}"
    );
    let mut spec = toy(1.0);
    spec.wires[2] = wire("err.output", "k.in");
    let e = err(&spec);
    assert!(
        e.message
            .contains("block `err` (sum) has no output `output`"),
        "{e}"
    );
    let mut spec = toy(1.0);
    spec.wires[2] = wire("eror.out", "k.in");
    assert!(err(&spec).message.contains("no block named `eror`"));
}

#[test]
fn two_wires_into_one_input_are_rejected() {
    let mut spec = toy(1.0);
    spec.wires.push(wire("sensor.velocity", "k.in"));
    let e = err(&spec);
    assert_eq!(e.place, Place::Wire(9));
    assert!(
        e.message.contains(
            "input `in` of block `k` has two wires: from `err.out` and from `sensor.velocity`"
        ),
        "{e}"
    );
}

#[test]
fn unconnected_inputs_are_rejected() {
    let mut spec = toy(1.0);
    spec.wires.remove(1);
    let e = err(&spec);
    assert_eq!(e.place, Place::Block(0));
    assert!(
        e.message
            .contains("input `in2` of block `err` (sum) is not connected"),
        "{e}"
    );
}

#[test]
fn type_mismatches_name_both_ends() {
    let mut spec = toy(1.0);
    spec.wires[1] = wire("sensor.attitude", "err.in2");
    let e = err(&spec);
    assert_eq!(e.place, Place::Wire(1));
    assert!(
        e.message
            .contains("input `in2` of block `err` (sum) takes a scalar, vector3 or vector4, but `sensor.attitude` is a quaternion"),
        "{e}"
    );
}

#[test]
fn algebraic_loops_are_rejected_and_delays_break_them() {
    let mut spec = toy(1.0);
    // err.in2 ← k.out: err → k → err with no delay.
    spec.wires[1] = wire("k.out", "err.in2");
    let e = err(&spec);
    assert!(
        e.message
            .contains("algebraic loop through `err` → `k` → `err`"),
        "{e}"
    );
    assert!(
        e.message.contains("(err.out → k.in, k.out → err.in2)"),
        "{e}"
    );
    assert_eq!(e.place, Place::Block(0), "the block declared first");
    // The same loop through a unit delay builds.
    spec.blocks.push(block(
        "z",
        Block::UnitDelay(UnitDelay::new([0.0; 4]), PortType::Vector3),
    ));
    spec.wires[1] = wire("z.out", "err.in2");
    spec.wires.push(wire("k.out", "z.in"));
    Scheme::build(&spec).unwrap();
}

#[test]
fn reserved_and_duplicate_names_and_a_missing_output() {
    let mut spec = toy(1.0);
    spec.blocks[1].name = "sensor".into();
    assert!(err(&spec).message.contains("reserved"));
    let mut spec = toy(1.0);
    spec.blocks[1].name = "err".into();
    assert_eq!(err(&spec).place, Place::Block(1));
    let mut spec = toy(1.0);
    spec.blocks.pop();
    assert!(err(&spec).message.contains("no output block"));
}

#[test]
fn probes_of_unknown_outputs_are_rejected() {
    let mut spec = toy(1.0);
    spec.probes = vec![WireEnd::parse("k.y").unwrap()];
    let e = err(&spec);
    assert_eq!(e.place, Place::Probe(0));
    assert!(
        e.message.contains("block `k` (gain) has no output `y`"),
        "{e}"
    );
}

/// Builds `blocks` with `wires`, the output's voltages from `mux.out`, and
/// evaluates once at `t` on `reference`; returns the scheme.
fn eval_at(
    mut blocks: Vec<BlockSpec>,
    mut wires: Vec<Wire>,
    probes: &[&str],
    t: f64,
    reference: &Reference,
) -> Scheme {
    blocks.push(block(
        "fill",
        Block::Constant(Value {
            ty: PortType::Vector4,
            data: [0.0; 4],
        }),
    ));
    blocks.push(block("output", Block::Output));
    wires.push(wire("fill.out", "output.voltages"));
    let spec = SchemeSpec {
        blocks,
        wires,
        probes: probes.iter().map(|p| WireEnd::parse(p).unwrap()).collect(),
    };
    let mut s = Scheme::build(&spec).unwrap();
    let _ = s.compute(t, reference, &state());
    s
}

#[test]
fn gain_constant_mux_and_demux() {
    let s = eval_at(
        vec![
            block(
                "c",
                Block::Constant(Value {
                    ty: PortType::Vector3,
                    data: [1.0, -2.0, 3.0, 0.0],
                }),
            ),
            block("g", Block::Gain(-0.5)),
            block("d", Block::Demux(3)),
            block("m", Block::Mux(PortType::Vector4)),
        ],
        vec![
            wire("c.out", "g.in"),
            wire("g.out", "d.in"),
            wire("d.out3", "m.in1"),
            wire("d.out2", "m.in2"),
            wire("d.out1", "m.in3"),
            wire("clock.time", "m.in4"),
        ],
        &["m.out"],
        0.25,
        &hold(),
    );
    assert_eq!(s.probe_values(), [-1.5, 1.0, -0.5, 0.25]);
    assert_eq!(
        s.probe_names(),
        ["m.out.1", "m.out.2", "m.out.3", "m.out.4"]
    );
}

#[test]
fn quaternion_from_euler_and_quaternion_error() {
    let yaw = Block::Constant(Value::scalar(0.4));
    let zero = Block::Constant(Value::scalar(0.0));
    let s = eval_at(
        vec![
            block("yaw", yaw),
            block("zero", zero),
            block("q", Block::DesiredAttitude),
            block(
                "q0",
                Block::Constant(Value {
                    ty: PortType::Quaternion,
                    data: [(0.05f64).cos(), 0.0, 0.0, (0.05f64).sin()],
                }),
            ),
            block(
                "e",
                Block::QuaternionError(crate::control::AttitudeError::Geodesic),
            ),
            block("demux", Block::Demux(4)),
        ],
        vec![
            wire("zero.out", "q.roll"),
            wire("zero.out", "q.pitch"),
            wire("yaw.out", "q.yaw"),
            wire("q.attitude", "e.attitude"),
            wire("q0.out", "e.attitude_d"),
            wire("q.attitude", "demux.in"),
        ],
        &["q.attitude", "e.error", "demux.out4"],
        0.0,
        &hold(),
    );
    let v = s.probe_values();
    assert_eq!(
        s.probe_names()[..4],
        [
            "q.attitude.w",
            "q.attitude.x",
            "q.attitude.y",
            "q.attitude.z"
        ]
    );
    assert!((v[0] - 0.2f64.cos()).abs() < 1e-15 && (v[3] - 0.2f64.sin()).abs() < 1e-15);
    assert_eq!((v[1], v[2]), (0.0, 0.0));
    // Yaw 0.4 measured from yaw 0.1: 0.3 about z.
    assert!((v[4]).abs() < 1e-15 && (v[5]).abs() < 1e-15 && (v[6] - 0.3).abs() < 1e-12);
    assert_eq!(v[7], v[3], "demux of a quaternion: out4 is z");
}

#[test]
fn mixer_block_at_hover_gives_the_hover_speed() {
    use crate::control::{Allocation, Mixer};
    use crate::vehicle::RotorGeometry;
    let geometry = RotorGeometry::new(0.17, 0.17, 5.0e-6, 1.0e-7).unwrap();
    let s = eval_at(
        vec![
            block("f", Block::Constant(Value::scalar(9.8))),
            block(
                "tau",
                Block::Constant(Value {
                    ty: PortType::Vector3,
                    data: [0.0; 4],
                }),
            ),
            block(
                "mix",
                Block::Mixer(Mixer::new(geometry, 1000.0, Allocation::Clamp)),
            ),
        ],
        vec![wire("f.out", "mix.thrust"), wire("tau.out", "mix.torque")],
        &["mix.rotor_speeds", "mix.saturated"],
        0.0,
        &hold(),
    );
    let hover = (9.8f64 / (4.0 * 5.0e-6)).sqrt();
    for v in &s.probe_values()[..4] {
        assert!((v - hover).abs() < 1e-9, "{v}");
    }
    assert_eq!(s.probe_values()[4], 0.0, "not saturated");
}

#[test]
fn switches_in_a_scheme_by_condition_and_at_the_exact_tick() {
    use super::library::routing::{Criterion, Switch, Tie, TimeSwitch};
    let blocks = || {
        vec![
            block("a", Block::Constant(Value::scalar(1.0))),
            block("b", Block::Constant(Value::scalar(2.0))),
            block(
                "path",
                Block::Switch(Switch {
                    criterion: Criterion::NonZero,
                }),
            ),
            block(
                "ts",
                Block::TimeSwitch(TimeSwitch {
                    at: 2.0,
                    tie: Tie::Before,
                }),
            ),
        ]
    };
    let wires = || {
        vec![
            wire("a.out", "path.on"),
            wire("b.out", "path.off"),
            wire("trajectory.is_path", "path.control"),
            wire("a.out", "ts.before"),
            wire("b.out", "ts.after"),
        ]
    };
    let schedule = Reference::Attitude(crate::trajectory::AttitudePoint {
        attitude: UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0),
        rates_b: Vector3::new(1.0, 0.0, 0.0),
        thrust_to_weight: 1.2,
        euler: None,
    });
    let at = |t: f64, r: &Reference| {
        eval_at(blocks(), wires(), &["path.out", "ts.out"], t, r)
            .probe_values()
            .to_vec()
    };
    assert_eq!(
        at(2000.0 * 0.001, &hold()),
        [1.0, 1.0],
        "a path; the tick at t = 2 still before"
    );
    assert_eq!(
        at(2001.0 * 0.001, &schedule),
        [2.0, 2.0],
        "a schedule; after t = 2"
    );
}

#[test]
fn the_trajectory_block_exposes_paths_and_schedules() {
    let names = [
        "trajectory.yaw",
        "trajectory.is_path",
        "trajectory.thrust_ratio",
        "trajectory.rates",
        "trajectory.position",
    ];
    let s = eval_at(vec![], vec![], &names, 0.0, &hold());
    assert_eq!(
        s.probe_values(),
        [0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0]
    );
    let schedule = Reference::Attitude(crate::trajectory::AttitudePoint {
        attitude: UnitQuaternion::identity(),
        rates_b: Vector3::new(1.0, 0.0, 0.0),
        thrust_to_weight: 1.2,
        euler: Some(crate::math::EulerZyx {
            roll: 0.1,
            pitch: 0.0,
            yaw: 0.7,
        }),
    });
    let s = eval_at(vec![], vec![], &names, 0.0, &schedule);
    assert_eq!(
        s.probe_values(),
        [0.7, 0.0, 1.2, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    );
}
