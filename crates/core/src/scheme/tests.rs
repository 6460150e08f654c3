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
        from: Endpoint::parse(from).unwrap(),
        to: Endpoint::parse(to).unwrap(),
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
        probes: vec![Endpoint::parse("err.out").unwrap()],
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
    assert_eq!((first[0], first[1]), (11.0, 10.0), "the delay's initial value");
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
    assert!(e.message.contains("block `k` (gain) has no input `input`"), "{e}");
    let mut spec = toy(1.0);
    spec.wires[2] = wire("err.output", "k.in");
    let e = err(&spec);
    assert!(e.message.contains("block `err` (sum) has no output `output`"), "{e}");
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
        e.message
            .contains("input `in` of block `k` has two wires: from `err.out` and from `sensor.velocity`"),
        "{e}"
    );
}

#[test]
fn unconnected_inputs_are_rejected() {
    let mut spec = toy(1.0);
    spec.wires.remove(1);
    let e = err(&spec);
    assert_eq!(e.place, Place::Block(0));
    assert!(e.message.contains("input `in2` of block `err` (sum) is not connected"), "{e}");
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
    assert!(e.message.contains("algebraic loop through `err` → `k` → `err`"), "{e}");
    assert!(e.message.contains("(err.out → k.in, k.out → err.in2)"), "{e}");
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
    spec.probes = vec![Endpoint::parse("k.y").unwrap()];
    let e = err(&spec);
    assert_eq!(e.place, Place::Probe(0));
    assert!(e.message.contains("block `k` (gain) has no output `y`"), "{e}");
}
