//! Bad scenarios give errors that name the key, the file and the line.

use crate::common::check;
use quatcopter_scenario::{ScenarioError, parse};

const GOOD: &str = r#"[sim]
dt = 0.001
duration = 2.0

[vehicle]
mass = 1.0
inertia = [0.025, 0.025, 0.030]
arm = [0.17, 0.17]
thrust_coefficient = 5.0e-6
drag_coefficient = 1.0e-7

[vehicle.motor]
idle_speed = 1000.0
time_constant = 0.05

[controller]
attitude_error = "geodesic"

[trajectory]
kind = "circle"
radius = 3.0
altitude = 2.0
period = 60.0

[initial]
attitude = [1.0, 0.0, 0.0, 0.0]
"#;

/// Line (1-based) of the first line of GOOD containing `needle`.
fn line_of(needle: &str) -> usize {
    crate::common::line_of(GOOD, needle)
}

fn fails(from: &str, to: &str) -> ScenarioError {
    crate::common::fails(GOOD, from, to)
}

#[test]
fn the_good_scenario_parses() {
    parse(GOOD, "good.toml").unwrap();
}

#[test]
fn unknown_keys() {
    let e = fails("mass = 1.0", "mass = 1.0\nmas = 2.0");
    check(
        &e,
        "vehicle.mas",
        line_of("mass = 1.0") + 1,
        "unknown key `mas` in [vehicle]; did you mean `mass`?",
    );
    let e = fails("radius = 3.0", "radius = 3.0\nradios = 2.0");
    check(
        &e,
        "trajectory.radios",
        line_of("radius") + 1,
        "unknown key `radios` in [trajectory] (kind = \"circle\"); did you mean `radius`?",
    );
    let e = fails("[initial]", "[inital]");
    check(
        &e,
        "inital",
        line_of("[initial]"),
        "unknown table [inital]; did you mean [initial]?",
    );
}

#[test]
fn wrong_types() {
    let e = fails("mass = 1.0", r#"mass = "heavy""#);
    check(
        &e,
        "vehicle.mass",
        line_of("mass = 1.0"),
        "expected a number, got the text \"heavy\"",
    );
    let e = fails(
        "inertia = [0.025, 0.025, 0.030]",
        "inertia = [0.025, 0.025]",
    );
    check(
        &e,
        "vehicle.inertia",
        line_of("inertia"),
        "expected an array of 3 numbers, got 2 values",
    );
    let e = fails("period = 60.0", "period = [60.0]");
    check(
        &e,
        "trajectory.period",
        line_of("period"),
        "expected a number, got an array",
    );
}

#[test]
fn missing_required_keys() {
    let e = fails("mass = 1.0\n", "");
    check(
        &e,
        "vehicle",
        line_of("[vehicle]"),
        "missing key `mass` (a number)",
    );
    let e = fails("radius = 3.0\n", "");
    check(
        &e,
        "trajectory",
        line_of("[trajectory]"),
        "missing key `radius` (a number)",
    );
    let e = fails("kind = \"circle\"\n", "");
    check(
        &e,
        "trajectory.kind",
        line_of("[trajectory]"),
        "missing key `kind`",
    );
    let e = fails("time_constant = 0.05\n", "");
    check(
        &e,
        "vehicle.motor",
        line_of("[vehicle.motor]"),
        "time_constant",
    );
}

#[test]
fn non_finite_and_non_physical_values() {
    for (from, to, key, says) in [
        ("mass = 1.0", "mass = 0.0", "vehicle.mass", "> 0"),
        ("mass = 1.0", "mass = -1.0", "vehicle.mass", "> 0"),
        ("mass = 1.0", "mass = nan", "vehicle.mass", "finite"),
        ("mass = 1.0", "mass = inf", "vehicle.mass", "finite"),
        (
            "[0.025, 0.025, 0.030]",
            "[0.025, -0.025, 0.030]",
            "vehicle.inertia[1]",
            "> 0",
        ),
        (
            "[0.025, 0.025, 0.030]",
            "[0.025, 0.025, 0.3]",
            "vehicle.inertia",
            "triangle",
        ),
        (
            "arm = [0.17, 0.17]",
            "arm = [0.17, 0.0]",
            "vehicle.arm[1]",
            "> 0",
        ),
        (
            "thrust_coefficient = 5.0e-6",
            "thrust_coefficient = -5.0e-6",
            "vehicle.thrust_coefficient",
            "> 0",
        ),
        (
            "drag_coefficient = 1.0e-7",
            "drag_coefficient = 0.0",
            "vehicle.drag_coefficient",
            "> 0",
        ),
        (
            "idle_speed = 1000.0",
            "idle_speed = 0.0",
            "vehicle.motor.idle_speed",
            "> 0",
        ),
        (
            "time_constant = 0.05",
            "time_constant = -0.05",
            "vehicle.motor.time_constant",
            "> 0",
        ),
        ("dt = 0.001", "dt = 0.0", "sim.dt", "> 0"),
        ("dt = 0.001", "dt = -0.001", "sim.dt", "> 0"),
        (
            "dt = 0.001",
            "dt = 5.0",
            "sim.dt",
            "larger than sim.duration",
        ),
        (
            "duration = 2.0",
            "duration = 2.0005",
            "sim.duration",
            "whole number",
        ),
        ("radius = 3.0", "radius = 0.0", "trajectory.radius", "> 0"),
        (
            "period = 60.0",
            "period = nan",
            "trajectory.period",
            "finite",
        ),
        (
            "attitude = [1.0, 0.0, 0.0, 0.0]",
            "attitude = [0.0, 0.0, 0.0, 0.0]",
            "initial.attitude",
            "zero norm",
        ),
    ] {
        let e = fails(from, to);
        let line = line_of(from);
        check(&e, key, line, says);
    }
}

#[test]
fn log_rate_must_divide_the_step_rate() {
    let e = fails("duration = 2.0", "duration = 2.0\nlog_rate = 300");
    check(&e, "sim.log_rate", line_of("duration") + 1, "whole steps");
}

#[test]
fn unknown_enum_values() {
    let e = fails(
        r#"attitude_error = "geodesic""#,
        r#"attitude_error = "shortest""#,
    );
    check(
        &e,
        "controller.attitude_error",
        line_of("attitude_error"),
        "unknown value \"shortest\": expected \"geodesic\" or \"paper\"",
    );
    let e = fails(r#"kind = "circle""#, r#"kind = "spiral""#);
    check(
        &e,
        "trajectory.kind",
        line_of("kind"),
        "unknown trajectory kind \"spiral\": expected \"hover\", \"circle\", \"loop\" or \"waypoints\"",
    );
}

#[test]
fn toml_syntax_errors_give_the_line() {
    let e = fails("mass = 1.0", "mass = = 1.0");
    assert_eq!(e.line, Some(line_of("mass = 1.0")), "{e}");
    assert_eq!(e.key, None);
    assert!(e.to_string().starts_with("bad.toml:"));
}

#[test]
fn both_motor_forms_at_once_is_an_error() {
    let e = fails(
        "time_constant = 0.05",
        "time_constant = 0.05\ninertia = 2e-5\nstarting_torque = 0.4",
    );
    check(
        &e,
        "vehicle.motor.time_constant",
        line_of("time_constant"),
        "not both",
    );
}
