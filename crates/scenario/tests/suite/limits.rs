//! Bounded work and physical plausibility: a scenario that would ask for
//! more than the limits, or whose parameters make the derived quantities
//! overflow, is refused at validation with the key, its line and the
//! limit; a raised limit lets it through.

use crate::common::{check, fails, line_of};
use quatcopter_scenario::{EXAMPLE, Limit, Limits, parse, parse_with};

fn line(needle: &str) -> usize {
    line_of(EXAMPLE, needle)
}

#[test]
fn a_run_of_too_many_steps_is_refused_and_a_raised_limit_lets_it_through() {
    // Before: `duration = 1e9` passed `check`, then `run` aborted allocating
    // 800 GB; `dt = 1e-9, duration = 1e6` (1e15 steps) was accepted.
    let e = fails(EXAMPLE, "duration = 1.0", "duration = 1e9");
    check(
        &e,
        "sim.duration",
        line("duration"),
        "1e9 s at sim.dt = 0.001 s is 1e12 physics steps, above the limit of 100000000 steps (`Limits::steps` raises it)",
    );
    assert_eq!(e.limit, Some(Limit::Steps));
    let e = fails(
        EXAMPLE,
        "dt = 0.001\nduration = 1.0",
        "dt = 1e-9\nduration = 1e6",
    );
    check(&e, "sim.duration", line("duration"), "1e15 physics steps");
    let text = EXAMPLE.replace("duration = 1.0", "duration = 1e6");
    let more = Limits {
        steps: 2_000_000_000,
        log_rows: 200_000_000,
        ..Limits::default()
    };
    let s = parse_with(&text, "long.toml", &more).unwrap();
    assert_eq!(s.simulation().clock().steps(), 1_000_000_000);
    assert_eq!(s.limits(), &more);
}

#[test]
fn a_log_of_too_many_rows_is_refused_at_the_key_that_sets_it() {
    // 2e6 steps (within the step limit) logged at the default 100 Hz.
    let e = fails(
        EXAMPLE,
        "dt = 0.001\nduration = 1.0",
        "dt = 0.01\nduration = 20000.0",
    );
    check(
        &e,
        "sim.duration",
        line("duration"),
        "2000001 log rows, above the limit of 1000000 rows (a lower sim.log_rate writes fewer; `Limits::log_rows` raises it)",
    );
    assert_eq!(e.limit, Some(Limit::LogRows));
    let e = fails(
        EXAMPLE,
        "dt = 0.001\nduration = 1.0",
        "dt = 0.01\nduration = 20000.0\nlog_rate = 100",
    );
    check(&e, "sim.log_rate", line("duration") + 1, "2000001 log rows");
    let slow = EXAMPLE.replace("duration = 1.0", "duration = 20000.0\nlog_rate = 10");
    parse(&slow.replace("dt = 0.001", "dt = 0.01"), "slow.toml").unwrap();
}

/// `n` waypoints, one a second, as a scenario.
fn waypoints(n: usize) -> String {
    let points: Vec<String> = (0..n)
        .map(|i| format!("  {{ time = {i}.0, position = [0.0, 0.0, 2.0] }},"))
        .collect();
    EXAMPLE.replace(
        "kind = \"hover\"\nposition = [0.0, 0.0, 2.0]",
        &format!("kind = \"waypoints\"\npoints = [\n{}\n]", points.join("\n")),
    )
}

#[test]
fn too_many_waypoints_are_refused_within_their_limit() {
    let text = waypoints(101);
    let few = Limits {
        waypoints: 100,
        ..Limits::default()
    };
    let e = parse_with(&text, "bad.toml", &few).unwrap_err();
    check(
        &e,
        "trajectory.points",
        line_of(&text, "points = ["),
        "101 waypoints, above the limit of 100 (`Limits::waypoints` raises it)",
    );
    assert_eq!(e.limit, Some(Limit::Waypoints));
    parse(&text, "ok.toml").unwrap();
    assert_eq!(Limits::default().waypoints, 100_000);
}

/// A scheme of `n` gain blocks in a ring (an algebraic loop through all).
fn ring(n: usize) -> String {
    let mut s = EXAMPLE.to_owned();
    s.push_str("\n[controller.scheme]\n\n[controller.scheme.output]\nvoltages = \"g0.out\"\n");
    for i in 0..n {
        s.push_str(&format!(
            "\n[[controller.scheme.block]]\nname = \"g{i}\"\nkind = \"gain\"\nk = 1.0\ninputs = {{ in = \"g{}.out\" }}\n",
            (i + 1) % n
        ));
    }
    s
}

#[test]
fn too_many_scheme_blocks_are_refused_and_a_long_cycle_is_reported_short() {
    let text = ring(1001);
    let e = parse(&text, "bad.toml").unwrap_err();
    check(
        &e,
        "controller.scheme.block",
        line_of(&text, "[[controller.scheme.block]]"),
        "1001 blocks, above the limit of 1000 (`Limits::scheme_blocks` raises it)",
    );
    assert_eq!(e.limit, Some(Limit::SchemeBlocks));
    // Before: a 64 000-block cycle was reported as one 2.4 MB line.
    let text = ring(64_000);
    let many = Limits {
        scheme_blocks: 100_000,
        ..Limits::default()
    };
    let e = parse_with(&text, "ring.toml", &many).unwrap_err();
    assert!(
        e.message
            .starts_with("algebraic loop through `g0` → `g63999` → "),
        "{e}"
    );
    assert!(e.message.contains("no unit_delay"), "{e}");
    assert!(e.to_string().len() < 1000, "{} bytes", e.to_string().len());
}

#[test]
fn text_beyond_the_size_limit_is_refused_before_it_is_parsed() {
    let small = Limits {
        text_bytes: 100,
        ..Limits::default()
    };
    let e = parse_with(EXAMPLE, "big.toml", &small).unwrap_err();
    assert_eq!((e.key.as_deref(), e.line), (None, None));
    assert_eq!(e.limit, Some(Limit::TextBytes));
    assert!(
        e.message.ends_with("(`Limits::text_bytes` raises it)"),
        "{e}"
    );
    assert!(
        e.message.contains(&format!(
            "is {} bytes, above the limit of 100 bytes",
            EXAMPLE.len()
        )),
        "{e}"
    );
    assert_eq!(Limits::default().text_bytes, 10_000_000);
}

#[test]
fn parameters_whose_derived_quantities_overflow_are_refused_at_their_key() {
    // Before: each of these validated and ran with `thrust_d = inf` in the
    // log and status ok.
    let circle = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-circle-noisy.toml"
    ))
    .unwrap();
    for (from, to, key) in [
        (
            "position_gains = { kp = 0.2,",
            "position_gains = { kp = 1e308,",
            "controller.position_gains.kp",
        ),
        (
            "attitude_gains = { kp = 100.0,",
            "attitude_gains = { kp = 1e308,",
            "controller.attitude_gains.kp",
        ),
        ("mass = 1.0 ", "mass = 1e308 ", "vehicle.mass"),
        (
            "initial_bias = [0.02, -0.015, 0.05]",
            "initial_bias = [0.02, 1e308, 0.05]",
            "sensors.accelerometer.initial_bias[1]",
        ),
    ] {
        let e = fails(&circle, from, to);
        check(
            &e,
            key,
            line_of(&circle, from),
            "1e308 is beyond any physical value",
        );
    }
    let looping = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-loop.toml"
    ))
    .unwrap();
    let e = fails(&looping, "approach_thrust = 1.6", "approach_thrust = 1e308");
    check(
        &e,
        "trajectory.approach_thrust",
        line_of(&looping, "approach_thrust"),
        "beyond any physical value",
    );
    // A level approach at a roll the vehicle cannot hold level (1/cos φ
    // above its thrust-to-weight ratio, 2.04 here): named at the roll, the
    // key the default thrust comes from.
    let text = looping
        .replace("approach_thrust = 1.6", "# no approach thrust")
        .replace("approach_roll = -0.3490658503988659", "approach_roll = 1.2");
    let e = parse(&text, "bad.toml").unwrap_err();
    check_roll(&e, &text);
    let e = parse(
        &text.replace("approach_roll = 1.2", "approach_roll = -1.5707963"),
        "bad.toml",
    )
    .unwrap_err();
    check_roll(&e, &text);
    parse(
        &text.replace("approach_roll = 1.2", "approach_roll = 1.0"),
        "ok.toml",
    )
    .unwrap();
}

fn check_roll(e: &quatcopter_scenario::ScenarioError, text: &str) {
    assert_eq!(e.file, "bad.toml");
    assert_eq!(e.key.as_deref(), Some("trajectory.approach_roll"), "{e}");
    assert_eq!(e.line, Some(line_of(text, "approach_roll")), "{e}");
    assert!(e.message.contains("times the weight"), "{e}");
}

#[test]
fn a_step_the_motor_lag_is_unstable_at_is_refused_at_sim_dt() {
    // Found by the property test: dt = 5 ms with t_c = 0.59 ms flew on as
    // `ok` while the rotors reached 1e88 rad/s (RK4 on Ω̇ = −Ω/t_c is stable
    // only for dt < 2.785 t_c).
    let e = fails(EXAMPLE, "time_constant = 0.05", "time_constant = 0.0003");
    check(
        &e,
        "sim.dt",
        line("dt = "),
        "0.001 s is too long a step for the motor lag of eq. (6) with t_c = 0.0003 s: RK4 is unstable beyond dt = 2.785 t_c",
    );
    // Just inside the edge it validates (the run is then the user's choice).
    let ok = EXAMPLE.replace("time_constant = 0.05", "time_constant = 0.00036");
    assert!(parse(&ok, "edge.toml").is_ok());
}

#[test]
fn an_actuator_loop_unstable_at_the_control_period_is_refused_at_motor_gain() {
    // (1 − e^(−T/t_c)) t_c k_m < 2: with t_c = 0.05 s and T = 1 ms, k_m = 2 000
    // gives 1.98 (stable) and k_m = 2 100 gives 2.08 (the voltage overshoots
    // more every period).
    let with = |km: &str| format!("{EXAMPLE}\n[controller]\nmotor_gain = {km}\n");
    assert!(parse(&with("2000.0"), "km.toml").is_ok());
    let text = with("2100.0");
    let e = parse(&text, "bad.toml").unwrap_err();
    check(
        &e,
        "controller.motor_gain",
        line_of(&text, "motor_gain"),
        "k_m = 2100 1/s makes the actuator loop of eq. (13) unstable at a control period of 0.001 s with t_c = 0.05 s",
    );
}
