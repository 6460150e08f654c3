//! The command line end to end: files written, exit codes, errors.

use std::path::{Path, PathBuf};

use crate::common::{quatcopter, run_ok, scenario, text};

/// A fresh folder for this file's tests.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("cli", name)
}

#[test]
fn run_writes_log_summary_and_replay_deterministically() {
    let (a, b) = (scratch("det-a"), scratch("det-b"));
    for dir in [&a, &b] {
        run_ok(&scenario("paper-loop"), dir);
    }
    let log = std::fs::read(a.join("log.csv")).unwrap();
    assert_eq!(
        log,
        std::fs::read(b.join("log.csv")).unwrap(),
        "log.csv differs between runs"
    );
    let log = String::from_utf8(log).unwrap();
    let header = log.lines().next().unwrap();
    assert!(header.starts_with(
        "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,omega1,omega2,omega3,omega4,u1,u2,u3,u4,x_d,y_d,z_d,yaw_d,"
    ));
    // 30 s at 100 rows/s, t = 0 and the end inclusive.
    assert_eq!(log.lines().count(), 1 + 3001);
    assert!(log.lines().nth(1).unwrap().starts_with("0.0,"));
    assert!(log.lines().last().unwrap().starts_with("30.0,"));
    // Every row is whole and in order (the rows cross many writer chunks).
    let width = header.split(',').count();
    for (i, line) in log.lines().skip(1).enumerate() {
        assert_eq!(line.split(',').count(), width, "row {i}");
        let t: f64 = line.split(',').next().unwrap().parse().unwrap();
        assert!((t - i as f64 * 0.01).abs() < 1e-9, "row {i} has t = {t}");
    }
    let summary: serde_json::Value = serde_json::from_str(&text(&a.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "ok");
    assert_eq!(summary["nonfinite"], false);
    for key in [
        "rms_position_error",
        "max_position_error",
        "max_tilt",
        "wall_time",
    ] {
        assert!(summary[key].is_number(), "{key}");
    }
    assert_eq!(summary["total_rotation"].as_array().unwrap().len(), 3);
    let html = text(&a.join("replay.html"));
    assert!(html.contains("<canvas") && !html.contains("https://"));
    // The resolved scenario reads back.
    let again = quatcopter(&["check", a.join("scenario.toml").to_str().unwrap()]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_rejected_scenario_writes_nothing_and_names_the_key() {
    let dir = scratch("rejected");
    let bad = scratch("rejected-input.toml");
    let good = text(Path::new(&scenario("hover")));
    let line = good
        .lines()
        .position(|l| l.starts_with("mass = 1.0"))
        .unwrap()
        + 1;
    std::fs::write(&bad, good.replace("mass = 1.0", "mass = -2.0")).unwrap();
    let out = quatcopter(&["run", bad.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("vehicle.mass") && err.contains("> 0"), "{err}");
    assert!(
        err.contains(&format!(".toml:{line}:")),
        "line {line} missing: {err}"
    );
    assert!(
        !dir.exists(),
        "output folder created for a rejected scenario"
    );
    let _ = std::fs::remove_file(bad);
}

#[test]
fn a_run_that_goes_non_finite_keeps_its_log_and_says_so() {
    // A body torque of 1e9 N m from t = 1 s on a 0.025 kg m² airframe: the
    // body rates reach 1e11 rad/s within a step and the attitude goes
    // non-finite a few steps later (a step too long for the model is refused
    // before flight, so the blow-up has to come from the world).
    let dir = scratch("nonfinite");
    let input = scratch("nonfinite-input.toml");
    let t = text(Path::new(&scenario("hover")))
        .replace("duration = 30.0", "duration = 200.0")
        .replace(
            "log_rate = 100",
            "log_rate = 2\ndivergence_distance = 1e300",
        )
        + "\n[[disturbance]]\nkind = \"torque\"\nframe = \"body\"\nstart = 1.0\nvalue = [1e9, 3e8, 1e9]\n";
    std::fs::write(&input, t).unwrap();
    let out = quatcopter(&[
        "run",
        input.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nonfinite"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&text(&dir.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "nonfinite");
    assert_eq!(summary["nonfinite"], true);
    let log = text(&dir.join("log.csv"));
    let rows = log.lines().count() - 1;
    assert!(rows > 1 && rows < 10_001, "{rows} rows");
    assert_eq!(summary["log_rows"], rows as u64);
    // Every row written is finite: the run ends at the last finite state,
    // and a non-finite controller output is never applied nor logged (its
    // last row shows the control last applied).
    assert!(!log.contains("NaN") && !log.contains("inf"));
    assert!(!dir.join(".log.csv.partial").exists());
    let _ = std::fs::remove_dir_all(dir);
    let _ = std::fs::remove_file(input);
}

#[test]
fn check_prints_every_default() {
    let out = quatcopter(&["check", &scenario("hover")]);
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "motor_gain = 100.0",
        "attitude_error = \"geodesic\"",
        "gravity = 9.81",
        "rotor_speeds",
        "hover rotor speed",
    ] {
        assert!(s.contains(needle), "missing {needle:?} in\n{s}");
    }
}

#[test]
fn builtin_scenarios_run_by_name_and_unknown_names_fail_clearly() {
    let list = quatcopter(&["scenarios"]);
    assert!(String::from_utf8_lossy(&list.stdout).contains("paper-circle"));
    let out = quatcopter(&["check", "paper-loop"]);
    assert!(out.status.success());
    let out = quatcopter(&["run", "no-such-scenario"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no-such-scenario") && err.contains("built-in"),
        "{err}"
    );
}

#[test]
fn vehicles_lists_the_presets_and_prints_one_to_paste() {
    let out = quatcopter(&["vehicles"]);
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    for p in quatcopter_scenario::vehicle::PRESETS {
        let line = s
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{} ", p.name)))
            .unwrap_or_else(|| panic!("{} missing in\n{s}", p.name));
        assert!(line.contains(p.source()), "{line}");
    }
    // The Crazyflie: 30.6 g, 79 mm across, T/W 1.47, hover at u = 0.806.
    let cf = s.lines().find(|l| l.contains("crazyflie-2.1")).unwrap();
    for figure in ["30.6 g", "79 mm", "1.47", "0.806"] {
        assert!(cf.contains(figure), "{figure} missing in {cf}");
    }
    // --print gives the file: pasted into a scenario, it flies.
    let out = quatcopter(&["vehicles", "--print", "crazyflie-2.1"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let scenario = format!(
        "[sim]\ndt = 0.001\nduration = 0.5\n\n{text}\n[trajectory]\nkind = \"hover\"\nposition = [0.0, 0.0, 1.0]\n"
    );
    let s = quatcopter_scenario::parse(&scenario, "pasted.toml").unwrap();
    assert_eq!(s.simulation().vehicle().mass(), 0.0306);
    // A bad name lists the presets, with a non-zero exit.
    let out = quatcopter(&["vehicles", "--print", "crazyflie"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("\"crazyflie-2.1\"") && err.contains("\"fpv-5in\""),
        "{err}"
    );
}

#[test]
fn no_arguments_prints_help() {
    let out = quatcopter(&[]);
    assert_eq!(out.status.code(), Some(2));
    let s = String::from_utf8_lossy(&out.stderr);
    assert!(
        s.contains("Getting started") && s.contains("quatcopter run"),
        "{s}"
    );
}

#[test]
fn run_with_plots_writes_every_figure_and_plot_redraws_them() {
    let dir = scratch("plots");
    let out = quatcopter(&[
        "run",
        "hover",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
        "--plots",
    ]);
    crate::common::assert_ok(&out);
    for name in [
        "position",
        "tracking_error",
        "attitude",
        "rates",
        "thrust_torque",
        "rotors",
        "path3d",
    ] {
        let png = std::fs::read(dir.join("plots").join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png");
        let svg = text(&dir.join("plots").join(format!("{name}.svg")));
        assert!(svg.contains("</svg>"), "{name}.svg");
    }
    let again = dir.join("again");
    let out = quatcopter(&[
        "plot",
        dir.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    crate::common::assert_ok(&out);
    assert_eq!(
        std::fs::read(again.join("path3d.svg")).unwrap(),
        std::fs::read(dir.join("plots").join("path3d.svg")).unwrap()
    );
    let missing = quatcopter(&["plot", dir.join("nope").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("log.csv"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn sweep_writes_the_same_table_twice_and_rejects_bad_specs_before_writing() {
    let (a, b) = (scratch("sweep-a"), scratch("sweep-b"));
    for dir in [&a, &b] {
        let out = quatcopter(&[
            "sweep",
            "hover",
            "--runs",
            "6",
            "--vary",
            "sim.duration=1..1",
            "--vary",
            "vehicle.mass=0.9..1.1",
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
        ]);
        crate::common::assert_ok(&out);
    }
    let table = text(&a.join("sweep.csv"));
    assert_eq!(
        table,
        text(&b.join("sweep.csv")),
        "sweep.csv differs between runs"
    );
    let rows: Vec<Vec<&str>> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 6);
    let masses: Vec<f64> = rows.iter().map(|r| r[3].parse().unwrap()).collect();
    assert!(masses.iter().all(|m| (0.9..=1.1).contains(m)), "{masses:?}");
    assert!(masses.windows(2).all(|w| w[0] != w[1]), "{masses:?}");
    let stats: serde_json::Value = serde_json::from_str(&text(&a.join("sweep.json"))).unwrap();
    let base = stats["base_seed"].as_u64().unwrap();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[1], (base + i as u64).to_string(), "run {i} seed");
        assert_eq!(r[4], "ok");
        assert_eq!(r[r.len() - 1], "1.0", "simulated time");
    }
    assert_eq!(stats["completed"], 6);
    assert_eq!(stats["failures"]["total"], 0);
    assert!(stats["metrics"]["max_position_error"]["p95"].is_number());

    for (spec, needle) in [
        (
            "vehicle.mass=2..1",
            "--vary `vehicle.mass=2..1`: the low end 2 is above the high end 1",
        ),
        ("vehicle.mass=-1..-0.5", "vehicle.mass"),
        ("vehicle.nope*=1..2", "vehicle.nope"),
    ] {
        let dir = scratch("sweep-bad");
        let out = quatcopter(&[
            "sweep",
            "hover",
            "--runs",
            "2",
            "--vary",
            spec,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(1), "{spec}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{spec}: {err}");
        assert!(
            !dir.exists(),
            "{spec}: a rejected sweep wrote {}",
            dir.display()
        );
    }
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
#[cfg(not(any(feature = "serve", feature = "mavlink")))]
fn the_front_ends_left_out_say_how_to_build_them() {
    for (args, feature) in [
        (&["serve", "hover"][..], "cargo build --release"),
        (
            &["mavlink", "udpout://127.0.0.1:14550", "--speed", "2"][..],
            "cargo build --release",
        ),
    ] {
        let out = quatcopter(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(feature), "{args:?}: {err}");
    }
}
