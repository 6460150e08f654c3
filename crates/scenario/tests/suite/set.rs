//! `Scenario::set`: a key of the file format changed on a typed scenario,
//! validated exactly as the file with that value would be.

use quatcopter_scenario::{EXAMPLE, Scenario, Setting, parse, schema::schema};

fn example() -> Scenario {
    parse(EXAMPLE, "hover.toml").unwrap()
}

/// The scenario and a short run of it are those of the edited file.
fn same_as_file(set: &Scenario, text: &str) {
    let file = parse(text, "hover.toml").unwrap();
    assert_eq!(set.resolved(), file.resolved());
    assert_eq!(set.to_toml(), file.to_toml());
    let a = set.simulation().run(set.initial(), &mut ());
    let b = file.simulation().run(file.initial(), &mut ());
    assert_eq!(a, b);
}

#[test]
fn a_set_key_gives_the_scenario_of_the_file_with_that_value() {
    let mut s = example();
    s.set("vehicle.mass", 1.2).unwrap();
    same_as_file(&s, &EXAMPLE.replace("mass = 1.0", "mass = 1.2"));
    // The default rotor speeds follow the mass: the hover speed √(m g / 4k).
    let hover = (1.2 * 9.81 / (4.0 * 5.0e-6_f64)).sqrt();
    assert_eq!(s.initial().rotor_speeds.x, hover);

    let mut s = example();
    s.set("vehicle.inertia", [0.03, 0.03, 0.05]).unwrap();
    s.set("controller.attitude_error", "paper").unwrap();
    s.set("controller.acceleration_feedforward", true).unwrap();
    s.set("sim.seed", 7_i64).unwrap();
    let text = EXAMPLE
        .replace("[0.025, 0.025, 0.030]", "[0.03, 0.03, 0.05]")
        .replace("duration = 1.0", "duration = 1.0\nseed = 7")
        .replace(
            "[trajectory]",
            "[controller]\nattitude_error = \"paper\"\nacceleration_feedforward = true\n\n[trajectory]",
        );
    same_as_file(&s, &text);
    assert_eq!(s.seed(), 7);
}

#[test]
fn a_key_of_an_absent_table_makes_the_table() {
    let mut s = example();
    assert!(s.simulation().environment().wind().is_none());
    s.set("wind.constant", [3.0, 0.0, 0.0]).unwrap();
    same_as_file(
        &s,
        &format!("{EXAMPLE}\n[wind]\nconstant = [3.0, 0.0, 0.0]\n"),
    );
    assert!(s.simulation().environment().wind().is_some());
}

#[test]
fn array_elements_are_set_by_index() {
    let text = EXAMPLE.replace(
        "kind = \"hover\"\nposition = [0.0, 0.0, 2.0]",
        "kind = \"waypoints\"\npoints = [\n  { time = 0.0, position = [0.0, 0.0, 2.0] },\n  { time = 1.0, position = [1.0, 0.0, 2.0] },\n]",
    );
    let mut s = parse(&text, "w.toml").unwrap();
    s.set("trajectory.points[1].time", 0.5).unwrap();
    s.set("trajectory.points[1].position[2]", 3.0).unwrap();
    let edited = text.replace(
        "{ time = 1.0, position = [1.0, 0.0, 2.0] }",
        "{ time = 0.5, position = [1.0, 0.0, 3.0] }",
    );
    let file = parse(&edited, "w.toml").unwrap();
    assert_eq!(s.resolved(), file.resolved());
    let e = s.set("trajectory.points[5].time", 2.0).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("trajectory.points[5].time"));
    assert!(
        e.message
            .contains("past the end (the array has 2 elements)"),
        "{e}"
    );
    let e = s.set("trajectory.points[1].time", 0.0).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("trajectory.points[1].time"));
    assert!(e.message.contains("not after waypoint 1"), "{e}");
}

#[test]
fn a_bad_set_names_the_key_says_what_is_valid_and_changes_nothing() {
    let mut s = example();
    let before = s.resolved().clone();
    for (key, value, says) in [
        (
            "vehicle.mas",
            Setting::from(1.2),
            "did you mean `vehicle.mass`?",
        ),
        (
            "vehicle.mass",
            Setting::from(-1.0),
            "must be a finite number > 0, got -1",
        ),
        (
            "vehicle.mass",
            Setting::from("heavy"),
            "expected a number, got the text \"heavy\"",
        ),
        (
            "vehicle.inertia",
            Setting::from(2.0),
            "expected an array of 3 numbers, got the number 2",
        ),
        (
            "vehicle.inertia",
            Setting::from(vec![1.0, 2.0]),
            "expected an array of 3 numbers, got 2 values",
        ),
        (
            "controller.attitude_error",
            Setting::from("shortest"),
            "expected \"geodesic\" or \"paper\"",
        ),
        (
            "controller.acceleration_feedforward",
            Setting::from(1.0),
            "expected true or false",
        ),
        (
            "trajectory.radius",
            Setting::from(3.0),
            "is a key of a trajectory of kind = \"circle\", not of this one (kind = \"hover\")",
        ),
        (
            "sim.duration",
            Setting::from(1e9),
            "above the limit of 100000000 steps",
        ),
        (
            "vehicle.mass",
            Setting::from(1e300),
            "beyond any physical value",
        ),
        ("vehicle..mass", Setting::from(1.0), "is not a key path"),
    ] {
        let e = s.set(key, value).unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        assert!(e.message.contains(says), "{key}: {e} should say {says:?}");
        // The value set is not in the text: no line of the file is cited.
        assert_eq!(e.line, None, "{e}");
        assert_eq!(s.resolved(), &before);
    }
}

#[test]
fn an_error_elsewhere_caused_by_a_set_points_at_the_files_line() {
    let mut s = example();
    // A step that no longer divides the duration: the duration's line.
    let e = s.set("sim.dt", 0.3).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("sim.duration"), "{e}");
    assert_eq!(e.line, Some(3), "{e}");
}

#[test]
fn get_gives_the_resolved_value_defaults_included() {
    let s = example();
    assert_eq!(s.get("sim.log_rate").unwrap().as_float(), Some(100.0));
    assert_eq!(
        s.get("controller.position_gains.kp").unwrap().as_float(),
        Some(0.2)
    );
    assert_eq!(
        s.get("vehicle.inertia").unwrap().as_array().map(Vec::len),
        Some(3)
    );
    assert!(
        s.get("wind.constant")
            .unwrap_err()
            .message
            .contains("does not use")
    );
    assert!(
        s.get("vehicle.mas")
            .unwrap_err()
            .message
            .contains("vehicle.mass")
    );
}

#[test]
fn a_seed_beyond_tomls_integers_is_set_typed() {
    let s = example()
        .with_seed(u64::MAX, &[("vehicle.mass", 1.1.into())])
        .unwrap();
    assert_eq!(s.seed(), u64::MAX);
    assert_eq!(s.simulation().vehicle().mass(), 1.1);
    // And survives a later set.
    let mut t = s.clone();
    t.set("vehicle.mass", 1.2).unwrap();
    assert_eq!(t.seed(), u64::MAX);
}

#[test]
fn every_key_of_the_schema_can_be_found_and_every_section_is_traced() {
    let leaves = schema().leaves();
    for (kind, key) in &leaves {
        assert!(schema().find(key, *kind).is_some(), "{key}");
    }
    let keys: Vec<&str> = leaves.iter().map(|(_, k)| k.as_str()).collect();
    for key in [
        "sim.dt",
        "sim.divergence_distance",
        "environment.gravity",
        "vehicle.motor.idle_speed",
        "vehicle.motor.max_speed",
        "controller.position_gains.kp",
        "controller.scheme.block",
        "controller.scheme.wire.from",
        "controller.scheme.output",
        "trajectory.radius",
        "trajectory.points.time",
        "trajectory.approach_thrust",
        "initial.rotor_speeds",
        "sensors.gyro.noise_density",
        "sensors.magnetometer.rate",
        "estimator.initial_accelerometer_bias_std",
        "wind.dryden.w20",
        "wind.gust.hold",
        "aero.rotor_inertia",
        "ground.crash_tilt",
        "disturbance.frame",
        "mission.landing_depth",
    ] {
        assert!(keys.contains(&key), "{key} missing from {keys:?}");
    }
}

#[test]
fn a_gain_table_with_one_key_keeps_the_papers_other() {
    let text = EXAMPLE.replace(
        "[trajectory]",
        "[controller]\nposition_gains = { kp = 2.0 }\n\n[trajectory]",
    );
    let s = parse(&text, "gains.toml").unwrap();
    assert_eq!(
        s.get("controller.position_gains.kp").unwrap().as_float(),
        Some(2.0)
    );
    assert_eq!(
        s.get("controller.position_gains.kv").unwrap().as_float(),
        Some(0.75)
    );
}
