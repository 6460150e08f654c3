//! Block-diagram schemes from the command line: the scheme scenarios' logs
//! equal the presets', probes are columns, `quatcopter scheme` draws, and a
//! rejected scheme writes nothing.

use std::path::PathBuf;

use crate::common::{quatcopter, run_ok, scenario};

/// A fresh folder for this file's tests.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("scheme", name)
}

/// Runs `name` into a fresh folder; its log's header and rows.
fn run(name: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let dir = scratch(name);
    run_ok(&scenario(name), &dir);
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let mut lines = log
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect::<Vec<_>>());
    let header = lines.next().unwrap();
    (header, lines.collect())
}

/// The preset's and the scheme's logs agree to 1e-12 on every column of
/// the preset (empty fields included), relative to the value where it is
/// larger than 1 (rotor speeds are ~700 rad/s: 1e-12 there is a few ulp; the
/// preset computes eq. (7) from the sines the equations already hold, the
/// scheme through the angles, so they differ in the last digits); returns
/// the scheme's extra columns.
fn compare(preset: &str, scheme: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let (ha, ra) = run(preset);
    let (hb, rb) = run(scheme);
    assert_eq!(
        &hb[..ha.len()],
        &ha[..],
        "the scheme keeps the preset's columns"
    );
    assert_eq!(ra.len(), rb.len());
    let mut worst: f64 = 0.0;
    for (x, y) in ra.iter().zip(&rb) {
        for (c, (u, v)) in x.iter().zip(&y[..ha.len()]).enumerate() {
            assert_eq!(u.is_empty(), v.is_empty(), "{} at t = {}", ha[c], x[0]);
            if !u.is_empty() {
                let (u, v) = (u.parse::<f64>().unwrap(), v.parse::<f64>().unwrap());
                worst = worst.max((u - v).abs() / u.abs().max(1.0));
            }
        }
    }
    assert!(worst <= 1e-12, "{scheme}: largest difference {worst}");
    (hb[ha.len()..].to_vec(), rb)
}

#[test]
fn paper_circle_scheme_logs_the_presets_values_and_its_probes() {
    let (extra, rows) = compare("paper-circle", "paper-circle-scheme");
    assert_eq!(
        extra,
        [
            "tilt.roll",
            "position.acceleration.x",
            "position.acceleration.y",
            "position.acceleration.z"
        ]
    );
    // The probe of tilt.roll is the logged roll_d; the acceleration, ax_d.
    let (header, _) = run("paper-circle-scheme");
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    for r in rows.iter().step_by(250) {
        assert_eq!(r[col("tilt.roll")], r[col("roll_d")]);
        assert_eq!(r[col("position.acceleration.x")], r[col("ax_d")]);
    }
}

#[test]
fn paper_loop_scheme_logs_the_presets_values() {
    let (extra, _) = compare("paper-loop", "paper-loop-scheme");
    assert_eq!(extra, ["thrust.out"]);
}

#[test]
fn scheme_prints_and_draws_the_diagram() {
    let dir = scratch("draw");
    let out = quatcopter(&[
        "scheme",
        "paper-circle-scheme",
        "--out",
        dir.to_str().unwrap(),
    ]);
    crate::common::assert_ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("position (position_control, eq. 9)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("in  attitude_d       ← q_d.attitude"),
        "{stdout}"
    );
    let dot = std::fs::read_to_string(dir.join("scheme.dot")).unwrap();
    assert!(dot.contains("digraph scheme"));
    let md = std::fs::read_to_string(dir.join("scheme.md")).unwrap();
    assert!(md.contains("```mermaid\nflowchart LR\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scheme_of_a_preset_scenario_draws_the_equivalent_scheme() {
    let dir = scratch("preset");
    let out = quatcopter(&["scheme", "paper-loop", "--out", dir.to_str().unwrap()]);
    crate::common::assert_ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("the preset cascade, drawn as the scheme"),
        "{stdout}"
    );
    // The switches that pick the schedule when the trajectory gives one.
    assert!(
        stdout.contains("in  control          ← trajectory.is_path"),
        "{stdout}"
    );
    assert!(dir.join("scheme.dot").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_rejected_scheme_writes_no_output() {
    let dir = scratch("rejected");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(scenario("paper-circle-scheme"))
        .unwrap()
        .replacen(
            "yaw = \"trajectory.yaw\" }",
            "yaw = \"trajectory.yaw\", extra = \"tilt.roll\" }",
            1,
        );
    let file = dir.join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let out_dir = dir.join("out");
    let out = quatcopter(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("bad.toml:"), "{stderr}");
    assert!(
        stderr.contains("block `tilt` (thrust_tilt) has no input `extra`"),
        "{stderr}"
    );
    assert!(!out_dir.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_readme_and_docs_show_the_diagram_the_command_draws() {
    let dir = scratch("readme");
    let out = quatcopter(&[
        "scheme",
        "paper-circle-scheme",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let md = std::fs::read_to_string(dir.join("scheme.md")).unwrap();
    let mermaid = &md[md.find("```mermaid").unwrap()..];
    let readme = std::fs::read_to_string(format!("{root}/README.md")).unwrap();
    assert!(
        readme.contains(mermaid),
        "README.md's diagram is stale: run `quatcopter scheme paper-circle-scheme`"
    );
    let dot = std::fs::read_to_string(dir.join("scheme.dot")).unwrap();
    let docs = std::fs::read_to_string(format!("{root}/docs/paper-circle-scheme.dot")).unwrap();
    assert_eq!(dot, docs, "docs/paper-circle-scheme.dot is stale");
    let out = quatcopter(&[
        "scheme",
        "paper-loop-scheme",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let dot = std::fs::read_to_string(dir.join("scheme.dot")).unwrap();
    let docs = std::fs::read_to_string(format!("{root}/docs/paper-loop-scheme.dot")).unwrap();
    assert_eq!(dot, docs, "docs/paper-loop-scheme.dot is stale");
    let _ = std::fs::remove_dir_all(&dir);
}
