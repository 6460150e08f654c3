//! `[controller.scheme]`: bad schemes give errors that name the block and
//! the port, with the file and line. (That the scheme scenarios fly as the
//! presets is `crates/cli/tests/suite/scheme.rs`, on the logs.)

use quatcopter_core::sim::Sample;
use quatcopter_scenario::{ScenarioError, parse};

const GOOD: &str = r#"[sim]
dt = 0.001
duration = 0.5

[vehicle]
mass = 1.0
inertia = [0.025, 0.025, 0.030]
arm = [0.17, 0.17]
thrust_coefficient = 5.0e-6
drag_coefficient = 1.0e-7

[vehicle.motor]
idle_speed = 1000.0
time_constant = 0.05

[controller.scheme]
probes = ["hover.out"]

[[controller.scheme.block]]
name = "hover"
kind = "constant"
value = [0.7, 0.7, 0.7, 0.7]

[[controller.scheme.block]]
name = "trim"
kind = "gain"
k = 1.0
inputs = { in = "hover.out" }

[[controller.scheme.block]]
name = "limit"
kind = "saturation"
lower = 0.0
upper = 1.0
inputs = { in = "trim.out" }

[controller.scheme.output]
voltages = "limit.out"

[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
"#;

/// `GOOD` with `from` replaced by `to`: its error, which must be at the
/// line of `at` (in the changed text), under `key`, and say every `says`.
fn fails(from: &str, to: &str, key: &str, at: &str, says: &[&str]) -> ScenarioError {
    assert!(!says.is_empty());
    let e = crate::common::fails(GOOD, from, to);
    let line = crate::common::line_of(&GOOD.replacen(from, to, 1), at);
    for s in says {
        crate::common::check(&e, key, line, s);
    }
    e
}

#[test]
fn the_good_scheme_flies_its_constant_voltages_and_probes() {
    let s = parse(GOOD, "good.toml").unwrap();
    let mut seen = Vec::new();
    s.simulation().run(s.initial(), &mut |x: &Sample<'_>| {
        seen.push((x.control.voltages, x.probes.to_vec()));
    });
    assert_eq!(
        s.simulation().controller().probe_names(),
        ["hover.out.1", "hover.out.2", "hover.out.3", "hover.out.4"]
    );
    assert_eq!(seen.len(), 51);
    for (u, p) in seen {
        assert_eq!(u.as_slice(), [0.7; 4]);
        assert_eq!(p, [0.7; 4]);
    }
}

#[test]
fn unknown_block_kind() {
    fails(
        r#"kind = "gain""#,
        r#"kind = "gian""#,
        "controller.scheme.block[1].kind",
        "gian",
        &[
            "block `trim`",
            "unknown block kind `gian`",
            "expected one of",
            "gain",
        ],
    );
}

#[test]
fn unknown_input_port() {
    fails(
        r#"inputs = { in = "hover.out" }"#,
        r#"inputs = { input = "hover.out" }"#,
        "controller.scheme.block[1].inputs.input",
        "input = ",
        &["block `trim` (gain) has no input `input`", "its inputs: in"],
    );
}

#[test]
fn unknown_output_port() {
    fails(
        r#"inputs = { in = "trim.out" }"#,
        r#"inputs = { in = "trim.output" }"#,
        "controller.scheme.block[2].inputs.in",
        "trim.output",
        &[
            "block `trim` (gain) has no output `output`",
            "its outputs: out",
        ],
    );
}

#[test]
fn unknown_block_in_a_wire() {
    fails(
        r#"voltages = "limit.out""#,
        r#"voltages = "limt.out""#,
        "controller.scheme.output.voltages",
        "limt.out",
        &["no block named `limt`"],
    );
}

#[test]
fn type_mismatch() {
    fails(
        r#"inputs = { in = "hover.out" }"#,
        r#"inputs = { in = "sensor.attitude" }"#,
        "controller.scheme.block[1].inputs.in",
        "sensor.attitude",
        &[
            "input `in` of block `trim` (gain)",
            "but `sensor.attitude` is a quaternion",
        ],
    );
    fails(
        r#"voltages = "limit.out""#,
        r#"voltages = "sensor.velocity""#,
        "controller.scheme.output.voltages",
        "sensor.velocity",
        &[
            "input `voltages` of block `output`",
            "takes a vector4",
            "`sensor.velocity` is a vector3",
        ],
    );
}

#[test]
fn unconnected_input() {
    fails(
        r#"inputs = { in = "trim.out" }"#,
        "",
        "controller.scheme.block[2].inputs",
        r#"name = "limit""#,
        &["input `in` of block `limit` (saturation) is not connected"],
    );
}

#[test]
fn two_wires_into_one_input() {
    let e = fails(
        "[trajectory]",
        "[[controller.scheme.wire]]\nfrom = \"sensor.rotor_speeds\"\nto = \"trim.in\"\n\n[trajectory]",
        "controller.scheme.wire[0]",
        "[[controller.scheme.wire]]",
        &[
            "input `in` of block `trim` has two wires: from `hover.out` and from `sensor.rotor_speeds`",
        ],
    );
    assert!(e.to_string().contains("controller.scheme.wire[0]"));
}

#[test]
fn algebraic_loop() {
    fails(
        r#"inputs = { in = "hover.out" }"#,
        r#"inputs = { in = "limit.out" }"#,
        "controller.scheme.block[1].name",
        r#"name = "trim""#,
        &[
            "algebraic loop through `trim` → `limit` → `trim`",
            "limit.out → trim.in",
            "no unit_delay",
        ],
    );
}

#[test]
fn a_loop_through_a_unit_delay_is_fine() {
    let text = GOOD.replacen(r#"inputs = { in = "hover.out" }"#, r#"inputs = { in = "z.out" }"#, 1).replacen(
        "[controller.scheme.output]",
        "[[controller.scheme.block]]\nname = \"z\"\nkind = \"unit_delay\"\ninitial = [0.7, 0.7, 0.7, 0.7]\ninputs = { in = \"limit.out\" }\n\n[controller.scheme.output]",
        1,
    );
    parse(&text, "ok.toml").unwrap();
}

#[test]
fn bad_parameters_name_the_parameter() {
    fails(
        "upper = 1.0",
        "upper = -1.0",
        "controller.scheme.block[2].upper",
        "upper = -1.0",
        &[
            "block `limit` (saturation)",
            "`upper` (-1) must be >= `lower` (0)",
        ],
    );
    fails(
        "k = 1.0",
        "k = 1.0\nkk = 2.0",
        "controller.scheme.block[1].kk",
        "kk = 2.0",
        &["unknown parameter `kk` of a gain block (it takes: k)"],
    );
    fails(
        "k = 1.0\n",
        "",
        "controller.scheme.block[1].kind",
        r#"kind = "gain""#,
        &["missing parameter `k` of a gain block"],
    );
}

#[test]
fn bad_endpoints_and_probes() {
    fails(
        r#"voltages = "limit.out""#,
        r#"voltages = "limit""#,
        "controller.scheme.output.voltages",
        r#"voltages = "limit""#,
        &["expected \"block.port\""],
    );
    fails(
        r#"probes = ["hover.out"]"#,
        r#"probes = ["hover.value"]"#,
        "controller.scheme.probes[0]",
        "probes",
        &[
            "probe `hover.value`",
            "block `hover` (constant) has no output `value`",
        ],
    );
    fails(
        "[controller.scheme.output]\nvoltages = \"limit.out\"\n",
        "",
        "controller.scheme",
        "[controller.scheme]",
        &["missing table [controller.scheme.output]"],
    );
}
