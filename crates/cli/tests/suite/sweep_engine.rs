//! `quatcopter sweep --engine`: the batch engine writes the table the
//! simulation engine writes, to rounding, and is used only where it applies.

use std::path::{Path, PathBuf};

use crate::common::{quatcopter, scenario, text};

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("sweep-engine", name)
}

/// `quatcopter sweep SCENARIO --engine ENGINE ARGS... --out DIR`: its output.
fn sweep(scenario: &str, engine: &str, args: &[&str], dir: &Path) -> std::process::Output {
    let mut all = vec![
        "sweep",
        scenario,
        "--engine",
        engine,
        "--out",
        dir.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    quatcopter(&all)
}

/// The engine `sweep.json` names.
fn engine_of(dir: &Path) -> String {
    let stats: serde_json::Value = serde_json::from_str(&text(&dir.join("sweep.json"))).unwrap();
    stats["engine"].as_str().unwrap().to_owned()
}

/// `|a − b| ≤ 1e-9 max(|a|, |b|)`.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

#[test]
fn the_batch_engine_writes_the_simulation_engines_table() {
    // 12 runs (one full block of lanes and a partial one) of 3 s of the
    // paper's circle with drawn masses and divergence limits: the limits
    // below the ~0.3 m the circle's error grows to stop some runs as
    // diverged, each at its own time.
    let args = [
        "--runs",
        "12",
        "--vary",
        "vehicle.mass=0.9..1.1",
        "--vary",
        "sim.divergence_distance=0.1..0.4",
        "--vary",
        "sim.duration=3..3",
    ];
    let circle = scenario("paper-circle");
    let (b, s, a) = (scratch("batch"), scratch("simulation"), scratch("auto"));
    for (engine, dir) in [("batch", &b), ("simulation", &s), ("auto", &a)] {
        let out = sweep(&circle, engine, &args, dir);
        assert!(
            out.status.success(),
            "{engine}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let said = String::from_utf8_lossy(&out.stdout);
        let expected = if engine == "simulation" {
            "simulation engine"
        } else {
            "batch engine"
        };
        assert!(said.contains(expected), "{engine}: {said}");
    }
    assert_eq!(engine_of(&b), "batch");
    assert_eq!(engine_of(&s), "simulation");
    assert_eq!(
        engine_of(&a),
        "batch",
        "auto takes the batch when it applies"
    );
    // auto is the batch engine, so the same bytes.
    assert_eq!(text(&a.join("sweep.csv")), text(&b.join("sweep.csv")));

    let (batch, simulation) = (text(&b.join("sweep.csv")), text(&s.join("sweep.csv")));
    let (batch, simulation): (Vec<&str>, Vec<&str>) =
        (batch.lines().collect(), simulation.lines().collect());
    assert_eq!(batch[0], simulation[0], "the header");
    assert_eq!(batch.len(), 13);
    assert_eq!(batch.len(), simulation.len());
    let header: Vec<&str> = batch[0].split(',').collect();
    let status = header.iter().position(|h| *h == "status").unwrap();
    let mut statuses = Vec::new();
    for (row_b, row_s) in batch[1..].iter().zip(&simulation[1..]) {
        let (cb, cs): (Vec<&str>, Vec<&str>) =
            (row_b.split(',').collect(), row_s.split(',').collect());
        assert_eq!(cb.len(), header.len(), "{row_b}");
        assert_eq!(cb.len(), cs.len(), "{row_b} vs {row_s}");
        // Run, seed and the drawn values are the same bytes.
        assert_eq!(cb[..status], cs[..status], "{row_b} vs {row_s}");
        assert_eq!(cb[status], cs[status], "status: {row_b} vs {row_s}");
        statuses.push(cb[status]);
        for k in status + 1..header.len() {
            let (x, y): (f64, f64) = (cb[k].parse().unwrap(), cs[k].parse().unwrap());
            assert!(
                close(x, y),
                "{}: {x} vs {y} ({row_b} vs {row_s})",
                header[k]
            );
        }
    }
    // Both kinds of run are there: the comparison covers where runs stop.
    assert!(
        statuses.contains(&"ok") && statuses.contains(&"diverged"),
        "{statuses:?}"
    );
    for d in [b, s, a] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn the_world_scenarios_fly_in_the_batch_with_the_simulation_engines_table() {
    // Turbulence, drag, sensors and the EKF; a take-off and a landing on the
    // ground. Each vehicle of the batch runs its single run's code, so the
    // tables are the same bytes (the requirement is 1e-9).
    for (name, duration) in [
        ("paper-circle-turbulence-noisy", "4..4"),
        ("takeoff-circle-land", "80..80"),
    ] {
        let path = scenario(name);
        let vary = format!("sim.duration={duration}");
        let args = [
            "--runs",
            "9",
            "--vary",
            "vehicle.mass=0.95..1.05",
            "--vary",
            &vary,
            "--quiet",
        ];
        let (b, s, a) = (
            scratch(&format!("{name}-batch")),
            scratch(&format!("{name}-simulation")),
            scratch(&format!("{name}-auto")),
        );
        for (engine, dir) in [("batch", &b), ("simulation", &s), ("auto", &a)] {
            crate::common::assert_ok(&sweep(&path, engine, &args, dir));
        }
        assert_eq!(engine_of(&a), "batch", "{name}: auto takes the batch");
        assert_eq!(engine_of(&b), "batch");
        assert_eq!(engine_of(&s), "simulation");
        let (batch, simulation) = (text(&b.join("sweep.csv")), text(&s.join("sweep.csv")));
        assert_eq!(batch, text(&a.join("sweep.csv")));
        let rows: Vec<(&str, &str)> = batch.lines().zip(simulation.lines()).collect();
        assert_eq!(rows.len(), 10, "{name}: header and 9 runs");
        assert_eq!(batch.lines().count(), simulation.lines().count());
        let header: Vec<&str> = rows[0].0.split(',').collect();
        let status = header.iter().position(|h| *h == "status").unwrap();
        for (rb, rs) in &rows[1..] {
            let (cb, cs): (Vec<&str>, Vec<&str>) =
                (rb.split(',').collect(), rs.split(',').collect());
            assert_eq!(cb[..=status], cs[..=status], "{name}: {rb} vs {rs}");
            for k in status + 1..header.len() {
                let (x, y): (f64, f64) = (cb[k].parse().unwrap(), cs[k].parse().unwrap());
                assert!(close(x, y), "{name}: {}: {x} vs {y}", header[k]);
            }
        }
        assert_eq!(batch, simulation, "{name}: bit for bit, the same bytes");
        if name.contains("noisy") {
            assert!(batch.contains("rms_position_estimate_error"));
        }
        for d in [b, s, a] {
            let _ = std::fs::remove_dir_all(d);
        }
    }
}

#[test]
fn a_scheme_falls_back_to_simulation_and_the_batch_engine_refuses_it() {
    let scheme = scenario("paper-circle-scheme");
    let args = ["--runs", "2", "--vary", "sim.duration=1..1", "--quiet"];
    let dir = scratch("scheme-auto");
    let out = sweep(&scheme, "auto", &args, &dir);
    crate::common::assert_ok(&out);
    assert_eq!(engine_of(&dir), "simulation");
    let _ = std::fs::remove_dir_all(&dir);

    let dir = scratch("scheme-batch");
    let out = sweep(&scheme, "batch", &args, &dir);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("scheme") && err.contains("batch engine") && err.contains("run 0"),
        "{err}"
    );
    assert!(!dir.exists(), "a refused sweep wrote {}", dir.display());
}
