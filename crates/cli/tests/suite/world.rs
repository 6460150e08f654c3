//! Wind, ground and crashes through the command line: wind columns, the
//! touchdown keys, the crashed exit code, byte-identical turbulent logs.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::{quatcopter, scenario};

/// A fresh folder for this file's tests.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("world", name)
}

fn run(file: &str, dir: &Path) -> Output {
    quatcopter(&["run", file, "--out", dir.to_str().unwrap(), "--quiet"])
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn turbulence_logs_wind_columns_and_is_byte_identical_per_seed() {
    let (a, b) = (scratch("turb-a"), scratch("turb-b"));
    let text = std::fs::read_to_string(scenario("paper-circle-turbulence"))
        .unwrap()
        .replace("duration = 60.0", "duration = 5.0");
    let file = scratch("turb.toml");
    std::fs::write(&file, &text).unwrap();
    let other = scratch("turb-seed2.toml");
    std::fs::write(&other, text.replace("seed = 1 ", "seed = 2 ")).unwrap();
    for dir in [&a, &b] {
        let out = run(file.to_str().unwrap(), dir);
        crate::common::assert_ok(&out);
    }
    let log = std::fs::read_to_string(a.join("log.csv")).unwrap();
    assert_eq!(log, std::fs::read_to_string(b.join("log.csv")).unwrap());
    assert!(
        log.lines()
            .next()
            .unwrap()
            .ends_with(",saturated,wind_x,wind_y,wind_z")
    );
    let c = scratch("turb-c");
    assert!(run(other.to_str().unwrap(), &c).status.success());
    let log_c = std::fs::read_to_string(c.join("log.csv")).unwrap();
    let wind = |log: &str| -> Vec<String> {
        log.lines()
            .skip(1)
            .map(|l| l.rsplitn(4, ',').take(3).collect::<Vec<_>>().join(","))
            .collect()
    };
    let (wa, wc) = (wind(&log), wind(&log_c));
    assert_eq!(wa.len(), 501);
    assert!(
        wa.iter().zip(&wc).all(|(x, y)| x != y),
        "seeds 1 and 2 share a wind row"
    );
    // The replay draws the wind.
    let html = std::fs::read_to_string(a.join("replay.html")).unwrap();
    assert!(html.contains("\"wind\":\""), "no wind column in the replay");
    assert!(summary(&a)["touchdown_speed"].is_null());
    for d in [a, b, c, file, other] {
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_file(&d);
    }
}

#[test]
fn without_wind_there_are_no_wind_columns() {
    let dir = scratch("nowind");
    let text = std::fs::read_to_string(scenario("hover"))
        .unwrap()
        .replace("duration = 30.0", "duration = 1.0");
    let file = scratch("nowind.toml");
    std::fs::write(&file, text).unwrap();
    assert!(run(file.to_str().unwrap(), &dir).status.success());
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    assert!(log.lines().next().unwrap().ends_with(",saturated"));
    let html = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert!(!html.contains("\"wind\":\""));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&file);
}

#[test]
fn takeoff_circle_land_reports_its_touchdown() {
    let dir = scratch("tcl");
    let out = run("takeoff-circle-land", &dir);
    crate::common::assert_ok(&out);
    let s = summary(&dir);
    assert_eq!(s["status"], "ok");
    let v = s["touchdown_speed"].as_f64().unwrap();
    let t = s["touchdown_time"].as_f64().unwrap();
    // A gentle landing near the end of the 65–71 s descent.
    assert!(v > 0.0 && v < 1.0, "touchdown at {v} m/s");
    assert!(t > 65.0 && t < 72.0, "touchdown at t = {t} s");
    assert_eq!(s["min_altitude"], 0.0);
    // It flew the circle: one turn about z.
    let turn = s["total_rotation"][2].as_f64().unwrap();
    assert!((turn - std::f64::consts::TAU).abs() < 0.05, "{turn}");
    // Resting on the ground at the end: the last rows do not move.
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    let rows: Vec<&str> = log.lines().collect();
    let xyz = |r: &str| {
        r.split(',')
            .skip(1)
            .take(3)
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    assert_eq!(xyz(rows[rows.len() - 1]), xyz(rows[rows.len() - 500]));
    assert_eq!(xyz(rows[rows.len() - 1])[2], "0.0");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_crash_stops_the_run_with_exit_code_4() {
    let dir = scratch("crash");
    // A drop from 1 m with the motors stopped and nothing to catch it in
    // time: touchdown at sqrt(2 g h) = 4.43 m/s, above the 3 m/s limit.
    let text = std::fs::read_to_string(scenario("hover"))
        .unwrap()
        .replace("duration = 30.0", "duration = 5.0")
        .replace(
            "position = [0.0, 0.0, 2.0]",
            "position = [0.0, 0.0, 1.0]\nrotor_speeds = [0.0, 0.0, 0.0, 0.0]",
        )
        + "\n[controller]\nmotor_gain = 0.001\n\n[ground]\n";
    let file = scratch("crash.toml");
    std::fs::write(&file, text).unwrap();
    let out = run(file.to_str().unwrap(), &dir);
    assert_eq!(
        out.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("crashed"));
    let s = summary(&dir);
    assert_eq!(s["status"], "crashed");
    let v = s["touchdown_speed"].as_f64().unwrap();
    assert!(v > 3.0 && v < (2.0f64 * 9.81).sqrt() + 1e-3, "{v}");
    assert!(dir.join("log.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&file);
}

#[test]
fn gust_rejection_is_pushed_and_returns() {
    let dir = scratch("gust");
    let out = run("gust-rejection", &dir);
    crate::common::assert_ok(&out);
    let s = summary(&dir);
    let max = s["max_position_error"].as_f64().unwrap();
    let end = s["final_position_error"].as_f64().unwrap();
    assert!(max > 0.1 && max < 1.0, "max error {max} m");
    assert!(end < 1e-6, "final error {end} m");
    let _ = std::fs::remove_dir_all(&dir);
}
