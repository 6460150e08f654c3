//! `quatcopter run` with sensors: the estimate columns and statistics, the
//! same bytes for the same seed, and no trace of them without sensors.

use std::path::PathBuf;
use std::process::Command;

/// Runs `scenario` into a fresh folder named `name`.
fn run(scenario: &str, name: &str) -> PathBuf {
    let dir = crate::common::scratch("sensing", name);
    crate::common::run_ok(scenario, &dir);
    dir
}

#[test]
fn a_noisy_run_logs_the_estimate_and_its_error_deterministically() {
    let text = include_str!("../../../../scenarios/paper-circle-noisy.toml")
        .replace("duration = 60.0", "duration = 2.0");
    let file = std::env::temp_dir().join(format!("quatcopter-sensing-{}.toml", std::process::id()));
    std::fs::write(&file, text).unwrap();
    let (a, b) = (
        run(file.to_str().unwrap(), "a"),
        run(file.to_str().unwrap(), "b"),
    );
    let log = std::fs::read_to_string(a.join("log.csv")).unwrap();
    assert_eq!(log, std::fs::read_to_string(b.join("log.csv")).unwrap());
    let header = log.lines().next().unwrap();
    assert!(header.ends_with(
        ",saturated,x_est,y_est,z_est,vx_est,vy_est,vz_est,qw_est,qx_est,qy_est,qz_est,wx_est,wy_est,wz_est"
    ), "{header}");
    let columns = header.split(',').count();
    assert!(log.lines().skip(1).all(|l| l.split(',').count() == columns));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    for key in [
        "rms_position_estimate_error",
        "max_position_estimate_error",
        "rms_velocity_estimate_error",
        "rms_attitude_estimate_error",
        "max_attitude_estimate_error",
    ] {
        let v = summary[key].as_f64().unwrap_or_else(|| panic!("{key}"));
        assert!(v.is_finite() && v > 0.0 && v < 0.5, "{key} = {v}");
    }
    let scenario = std::fs::read_to_string(a.join("scenario.toml")).unwrap();
    assert!(scenario.contains("[sensors.position]") && scenario.contains("[estimator]"));
}

#[test]
fn without_sensors_there_are_no_estimate_columns_or_keys() {
    let dir = run("hover", "hover");
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    assert!(log.lines().next().unwrap().ends_with(",saturated"));
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(!summary.contains("estimate"));
}

#[test]
fn a_sweep_of_the_noisy_circle_reports_the_estimate_error_per_seed() {
    let text = include_str!("../../../../scenarios/paper-circle-noisy.toml")
        .replace("duration = 60.0", "duration = 1.0");
    let file = std::env::temp_dir().join(format!(
        "quatcopter-sensing-sweep-{}.toml",
        std::process::id()
    ));
    std::fs::write(&file, text).unwrap();
    let dir = std::env::temp_dir().join(format!("quatcopter-sensing-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_quatcopter"))
        .args(["sweep", file.to_str().unwrap(), "--runs", "3", "--out"])
        .arg(&dir)
        .arg("--quiet")
        .output()
        .unwrap();
    crate::common::assert_ok(&out);
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.ends_with(",rms_position_estimate_error,max_attitude_estimate_error"));
    let est: Vec<String> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').nth(1).unwrap().to_owned())
        .collect();
    assert_eq!(est.len(), 3);
    // Each seed has its own noise.
    assert!(est[0] != est[1] && est[1] != est[2], "{est:?}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(json["metrics"]["rms_position_estimate_error"]["runs"], 3);
}
