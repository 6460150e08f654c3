//! Errors a newcomer can act on: each names the user's own key and line,
//! says what would be valid in the format's words, and echoes numbers
//! short. Each case was a confusing message before (quoted in its test).

use crate::common::{check, fails, line_of};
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
position_gains = { kp = 0.2, kv = 0.75 }
attitude_error = "geodesic"

[trajectory]
kind = "waypoints"
points = [
  { time = 0.0, position = [0.0, 0.0, 2.0] },
  { time = 1.0, position = [1.0, 0.0, 2.0], yaw = 0.5 },
  { time = 2.0, position = [1.0, 1.0, 2.0] },
]
"#;

fn bad(from: &str, to: &str) -> ScenarioError {
    fails(GOOD, from, to)
}

fn line(needle: &str) -> usize {
    line_of(GOOD, needle)
}

/// No Rust type or serde word reaches the user.
fn plain(e: &ScenarioError) {
    for word in [
        "f64", "u64", "i64", "usize", "boolean", "sequence", " map", "field", "variant",
    ] {
        assert!(!e.message.contains(word), "{e} says {word:?}");
    }
}

#[test]
fn the_good_scenario_parses() {
    parse(GOOD, "good.toml").unwrap();
}

#[test]
fn a_mistyped_table_is_named_with_the_closest_and_every_top_level_table() {
    // Before: "`vehicle`: missing field `mass`", naming neither the typo
    // nor [trajectory] among the valid tables.
    let e = bad("[vehicle]\n", "[vehicel]\n");
    check(
        &e,
        "vehicel",
        line("[vehicle]"),
        "unknown table [vehicel]; did you mean [vehicle]?",
    );
    for table in [
        "[sim]",
        "[vehicle]",
        "[controller]",
        "[trajectory]",
        "[initial]",
        "[sensors]",
        "[wind]",
        "[mission]",
    ] {
        assert!(e.message.contains(table), "{e} lists {table}");
    }
    // `[vehicles]` is the fleet's name, as an array of tables.
    let v = bad("[vehicle]\n", "[vehicles]\n");
    check(
        &v,
        "vehicles",
        line("[vehicle]"),
        "write [[vehicles]] once per vehicle (a vehicle's figures are [vehicle])",
    );
    // A key of a table written at the top names its table.
    let e = parse(&format!("mass = 1.0\n{GOOD}"), "bad.toml").unwrap_err();
    check(&e, "mass", 1, "`mass` is a key of [vehicle]");
}

#[test]
fn a_missing_value_says_what_the_key_takes() {
    // Before: "string values must be quoted, expected literal string".
    let e = bad("duration = 2.0", "duration = ");
    check(
        &e,
        "sim.duration",
        line("duration"),
        "missing value after `duration =`: expected a number",
    );
    let e = bad(
        "attitude_error = \"geodesic\"",
        "attitude_error =   # which?",
    );
    check(
        &e,
        "controller.attitude_error",
        line("attitude_error"),
        "missing value after `attitude_error =`: expected \"geodesic\" or \"paper\"",
    );
    // A word without quotes says what the key takes, and how to quote.
    let e = bad("attitude_error = \"geodesic\"", "attitude_error = geodesic");
    check(
        &e,
        "controller.attitude_error",
        line("attitude_error"),
        "`geodesic` is not a value: expected \"geodesic\" or \"paper\" (text goes in quotes: \"geodesic\")",
    );
    let e = bad("kind = \"waypoints\"", "kind =");
    check(
        &e,
        "trajectory.kind",
        line("kind"),
        "missing value after `kind =`: expected a string in quotes",
    );
}

#[test]
fn a_duplicate_key_is_named_with_both_lines() {
    // Before: "duplicate key", naming neither.
    let e = bad("mass = 1.0\n", "mass = 1.0\nmass = 2.0\n");
    check(
        &e,
        "vehicle.mass",
        line("mass = 1.0") + 1,
        &format!(
            "duplicate key `mass`: it is already set on line {}",
            line("mass = 1.0")
        ),
    );
    let e = bad("[controller]\n", "[sim]\nseed = 3\n\n[controller]\n");
    check(
        &e,
        "sim",
        line("[controller]"),
        "duplicate table [sim]: it is already opened on line 1",
    );
    // Inside an inline table, on the waypoint's own line.
    let e = bad(
        "{ time = 2.0, position",
        "{ time = 2.0, time = 3.0, position",
    );
    check(
        &e,
        "trajectory.points[2].time",
        line("time = 2.0"),
        &format!(
            "duplicate key `time`: it is already set on line {}",
            line("time = 2.0")
        ),
    );
}

#[test]
fn type_errors_say_what_the_key_takes_in_words() {
    // Before: "invalid type: string \"heavy\", expected f64", "expected a
    // boolean", "expected u64".
    for (from, to, key, says) in [
        (
            "mass = 1.0",
            "mass = \"heavy\"",
            "vehicle.mass",
            "expected a number, got the text \"heavy\"",
        ),
        (
            "duration = 2.0",
            "duration = 2.0\nseed = -1",
            "sim.seed",
            "expected a whole number >= 0, got the whole number -1",
        ),
        (
            "duration = 2.0",
            "duration = 2.0\nseed = 1.5",
            "sim.seed",
            "expected a whole number, got the number 1.5",
        ),
        (
            "attitude_error = \"geodesic\"",
            "acceleration_feedforward = 1",
            "controller.acceleration_feedforward",
            "expected true or false, got the whole number 1",
        ),
        (
            "arm = [0.17, 0.17]",
            "arm = 0.17",
            "vehicle.arm",
            "expected an array of 2 numbers, got the number 0.17",
        ),
        (
            "[vehicle.motor]",
            "[vehicle.motor]\nmax_speed = [900.0]",
            "vehicle.motor.max_speed",
            "expected a number, got an array",
        ),
        (
            "kp = 0.2",
            "kp = \"high\"",
            "controller.position_gains.kp",
            "expected a number or an array of 3 numbers [x, y, z]",
        ),
    ] {
        let e = bad(from, to);
        let at = if to.contains('\n') {
            line(from) + 1
        } else {
            line(from)
        };
        check(&e, key, at, says);
        plain(&e);
    }
}

#[test]
fn a_derived_value_error_names_the_key_the_user_wrote() {
    // Before: "`initial.rotor_speeds`: must be finite, got [inf, inf, inf,
    // inf]", a key the file does not contain, without a line.
    let e = bad("mass = 1.0", "mass = 1e308");
    check(&e, "vehicle.mass", line("mass = 1.0"), "1e308");
    assert!(e.message.len() < 200, "short numbers: {e}");
    // A thrust coefficient too small to lift the vehicle at a finite speed.
    let e = bad("thrust_coefficient = 5.0e-6", "thrust_coefficient = 1e-300");
    check(
        &e,
        "vehicle.thrust_coefficient",
        line("thrust_coefficient"),
        "hover rotor speed",
    );
    // The start the trajectory gives, below the ground.
    let e = parse(
        &GOOD
            .replace("[0.0, 0.0, 2.0] }", "[0.0, 0.0, -1.0] }")
            .replace("[trajectory]", "[ground]\n\n[trajectory]"),
        "bad.toml",
    )
    .unwrap_err();
    check(
        &e,
        "trajectory.points[0].position",
        line("time = 0.0") + 2,
        "below the ground",
    );
}

#[test]
fn a_waypoint_error_points_at_the_waypoint() {
    // Before: every waypoint error pointed at `points = [`.
    let e = bad("{ time = 2.0", "{ time = 0.5");
    check(
        &e,
        "trajectory.points[2].time",
        line("time = 2.0"),
        "waypoint 3 is at 0.5 s, not after waypoint 2 at 1 s",
    );
    let e = bad("[1.0, 1.0, 2.0]", "[1.0, 1.0, nan]");
    check(
        &e,
        "trajectory.points[2].position[2]",
        line("time = 2.0"),
        "must be a finite number",
    );
    let e = bad("yaw = 0.5", "yaw = inf");
    check(
        &e,
        "trajectory.points[1].yaw",
        line("yaw = 0.5"),
        "must be a finite number, got inf",
    );
    let e = bad("{ time = 1.0, position", "{ tme = 1.0, position");
    check(
        &e,
        "trajectory.points[1].tme",
        line("time = 1.0"),
        "did you mean `time`?",
    );
}

#[test]
fn a_gain_error_names_the_component() {
    // Before: "`controller.position_gains`: must be a finite number > 0,
    // got inf".
    let e = bad("kp = 0.2", "kp = inf");
    check(
        &e,
        "controller.position_gains.kp",
        line("kp = 0.2"),
        "must be a finite number > 0, got inf",
    );
    let e = bad("kv = 0.75", "kv = [0.75, -1.0, 0.75]");
    check(
        &e,
        "controller.position_gains.kv[1]",
        line("kv = 0.75"),
        "must be a finite number > 0, got -1",
    );
}

#[test]
fn numbers_are_echoed_short() {
    // Before: 1e300 was printed with its 301 digits.
    let e = bad("mass = 1.0", "mass = -1e300");
    check(&e, "vehicle.mass", line("mass = 1.0"), "-1e300");
    assert!(e.to_string().len() < 250, "{e}");
    let e = bad("dt = 0.001", "dt = 1e-300");
    assert_eq!(e.key.as_deref(), Some("sim.duration"), "{e}");
    assert!(
        e.message.contains("1e-300") && e.message.contains("2e300"),
        "{e}"
    );
}
