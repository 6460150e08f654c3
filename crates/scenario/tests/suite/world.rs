//! The world sections: they parse, resolve their defaults, and bad values
//! name the key, the file and the line.

use crate::common::check;
use quatcopter_core::environment::wind::DrydenAltitude;
use quatcopter_scenario::{ScenarioError, parse};

const GOOD: &str = r#"[sim]
dt = 0.001
duration = 2.0
seed = 9

[vehicle]
mass = 1.0
inertia = [0.025, 0.025, 0.030]
arm = [0.17, 0.17]
thrust_coefficient = 5.0e-6
drag_coefficient = 1.0e-7

[vehicle.motor]
idle_speed = 1000.0
inertia = 2.0e-5
starting_torque = 0.4

[trajectory]
kind = "circle"
radius = 3.0
altitude = 2.0
period = 60.0

[mission]
takeoff = 1.0
land_at = 1.5
landing = 0.5

[wind]
constant = [0.0, 4.0, 0.0]

[wind.dryden]
wind_speed_6m = 7.5

[[wind.gust]]
start = 0.5
duration = 0.5
amplitude = [1.0, 0.0, 0.0]

[[wind.gust]]
start = 1.0
duration = 0.25
amplitude = [0.0, 1.0, 0.0]
hold = true

[aero]
body_drag_quadratic = [0.01, 0.01, 0.02]
rotor_drag = 1.19e-4
gyroscopic = true

[ground]
friction = 0.5

[[disturbance]]
kind = "force"
start = 0.2
duration = 0.1
value = [1.0, 0.0, 0.0]

[[disturbance]]
kind = "torque"
frame = "body"
start = 0.3
value = [0.0, 0.0, 0.01]
"#;

/// Line (1-based) of the first line of GOOD containing `needle`.
fn line_of(needle: &str) -> usize {
    crate::common::line_of(GOOD, needle)
}

fn fails(from: &str, to: &str) -> ScenarioError {
    crate::common::fails(GOOD, from, to)
}

#[test]
fn the_world_parses_and_resolves_its_defaults() {
    let s = parse(GOOD, "good.toml").unwrap();
    let env = &s.simulation().environment();
    let wind = env.wind().unwrap();
    assert_eq!(wind.gusts().len(), 2);
    let d = wind.dryden().unwrap();
    // Direction and advection speed from the mean wind (+y, 4 m/s), the
    // altitude following the vehicle.
    assert!((d.direction() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(d.advection_speed(), 4.0);
    assert_eq!(d.altitude(), DrydenAltitude::Vehicle);
    assert_eq!(env.ground().unwrap().friction(), 0.5);
    assert_eq!(env.disturbances().len(), 2);
    let aero = s.simulation().vehicle().aero().unwrap();
    // The rotor inertia defaults to the motor's passport value.
    assert_eq!(aero.gyroscopic_inertia, Some(2.0e-5));
    assert_eq!(aero.reaction_inertia, None);
    // Starting on the ground below the circle's start.
    assert_eq!(s.initial().position_i.z, 0.0);
    // `check` prints the resolved file, and it reads back the same.
    let printed = s.to_toml();
    assert!(printed.contains("airspeed = 4.0"), "{printed}");
    let again = parse(&printed, "printed.toml").unwrap();
    assert_eq!(again.resolved(), s.resolved());
}

#[test]
fn bad_world_values_name_key_and_line() {
    let e = fails("wind_speed_6m = 7.5", "wind_speed_6m = -1.0");
    check(
        &e,
        "wind.dryden.wind_speed_6m",
        line_of("wind_speed_6m"),
        ">= 0",
    );
    let e = fails("duration = 0.25", "duration = 0.0");
    check(
        &e,
        "wind.gust[1].duration",
        line_of("duration = 0.25"),
        "> 0",
    );
    let e = fails("rotor_drag = 1.19e-4", "rotor_drag = -1.0");
    check(&e, "aero.rotor_drag", line_of("rotor_drag"), ">= 0");
    let e = fails("friction = 0.5", "friction = -0.5");
    check(&e, "ground.friction", line_of("friction"), ">= 0");
    let e = fails("kind = \"torque\"", "kind = \"push\"");
    check(
        &e,
        "disturbance[1].kind",
        line_of("kind = \"torque\""),
        "unknown value \"push\"",
    );
    let e = fails("frame = \"body\"", "frame = \"wing\"");
    check(
        &e,
        "disturbance[1].frame",
        line_of("frame = \"body\""),
        "unknown value \"wing\": expected \"inertial\" or \"body\"",
    );
    let e = fails("start = 0.3", "start = -0.3");
    check(&e, "disturbance[1].start", line_of("start = 0.3"), ">= 0");
    let e = fails("landing = 0.5", "landing_depth = 0.1");
    check(&e, "mission", line_of("[mission]"), "missing key `landing`");
    let e = fails("land_at = 1.5", "land_at = 0.5");
    check(
        &e,
        "mission.land_at",
        line_of("land_at"),
        "after the take-off",
    );
    let e = fails("gyroscopic = true", "gyroscpic = true");
    check(
        &e,
        "aero.gyroscpic",
        line_of("gyroscopic"),
        "unknown key `gyroscpic` in [aero]; did you mean `gyroscopic`?",
    );
    let e = fails("[wind.dryden]", "[wind.turbulence]");
    check(
        &e,
        "wind.turbulence",
        line_of("[wind.dryden]"),
        "unknown key `turbulence` in [wind]",
    );
}

#[test]
fn rotor_inertia_is_needed_for_the_gyroscopic_torque() {
    let text = GOOD.replace(
        "inertia = 2.0e-5\nstarting_torque = 0.4",
        "time_constant = 0.05",
    );
    let e = parse(&text, "bad.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("aero"), "{e}");
    assert!(e.message.contains("rotor_inertia"), "{e}");
    let ok = text.replace(
        "gyroscopic = true",
        "gyroscopic = true\nrotor_inertia = 3.0e-5",
    );
    let s = parse(&ok, "ok.toml").unwrap();
    assert_eq!(
        s.simulation().vehicle().aero().unwrap().gyroscopic_inertia,
        Some(3.0e-5)
    );
}

#[test]
fn starting_below_the_ground_is_an_error() {
    let text = GOOD.replace("[wind]", "[initial]\nposition = [3.0, 0.0, -0.1]\n\n[wind]");
    let e = parse(&text, "bad.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("initial.position"), "{e}");
    assert!(e.message.contains("below the ground"), "{e}");
}

#[test]
fn a_mission_needs_a_path() {
    let text = GOOD.replace(
        "kind = \"circle\"\nradius = 3.0\naltitude = 2.0\nperiod = 60.0",
        "kind = \"loop\"\napproach_time = 1.0\nturn_end = 2.0\nrecovery = [0.0, 0.0, 10.0]",
    );
    let e = parse(&text, "bad.toml").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("trajectory.kind"), "{e}");
    assert!(e.message.contains("path"), "{e}");
}
