//! `quatcopter sweep` refuses what it cannot do with a message naming the
//! user's own input, exit code 1 and nothing written; its limits are raised
//! by flags.

use crate::common::quatcopter;

/// `quatcopter sweep hover ARGS... --out DIR`: exit code and stderr, and
/// whether DIR was written.
fn sweep(name: &str, args: &[&str]) -> (Option<i32>, String, bool) {
    let dir = crate::common::scratch("sweep-errors", name);
    let mut all = vec!["sweep", "hover", "--out", dir.to_str().unwrap(), "--quiet"];
    all.extend_from_slice(args);
    let out = quatcopter(&all);
    let written = dir.exists();
    let _ = std::fs::remove_dir_all(&dir);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        written,
    )
}

#[test]
fn a_mistyped_vary_key_names_the_spec_and_the_closest_key() {
    // Before: "... (resolved, sweep run 0):84:1: `vehicle.mas`: unknown
    // field `mas`", a line of a file the user never sees.
    let (code, err, written) = sweep("mas", &["--runs", "2", "--vary", "vehicle.mas=1..2"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(!written);
    assert!(
        err.starts_with("error: --vary `vehicle.mas=1..2`: `vehicle.mas`: the scenario format has no such key; did you mean `vehicle.mass`?"),
        "{err}"
    );
    assert!(!err.contains("resolved") && !err.contains(":84"), "{err}");
    // A drawn value out of range names the run, the key and the spec, and
    // no line of the file (which holds the old value).
    let (code, err, written) = sweep("neg", &["--runs", "2", "--vary", "vehicle.mass=-1..-0.5"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(!written);
    assert!(err.contains("run 0 (seed "), "{err}");
    assert!(
        err.contains("hover (built-in): `vehicle.mass`: drawn by --vary `vehicle.mass=-1..-0.5`: must be a finite number > 0"),
        "{err}"
    );
}

#[test]
fn too_many_runs_are_refused_before_anything_is_held_and_a_flag_raises_the_limit() {
    // Before: 18446744073709551615 panicked ("capacity overflow", exit 101),
    // 100000000000 aborted allocating 239 TB.
    for runs in ["18446744073709551615", "100000000000", "1000001"] {
        let (code, err, written) = sweep("many", &["--runs", runs]);
        assert_eq!(code, Some(1), "{runs}: {err}");
        assert!(!written);
        assert_eq!(
            err.trim_end(),
            format!(
                "error: --runs {runs} is above the limit of 1000000 runs (`--max-runs` raises it)"
            )
        );
    }
    let (code, err, _) = sweep("few", &["--runs", "3", "--max-runs", "2"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("above the limit of 2 runs"), "{err}");
    let (code, err, written) = sweep(
        "ok",
        &[
            "--runs",
            "3",
            "--max-runs",
            "3",
            "--vary",
            "sim.duration=0.1..0.1",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(written);
}

#[test]
fn a_run_beyond_the_step_limit_is_refused_and_max_steps_raises_it() {
    // hover flies 30 s at dt = 1 ms: 30 000 steps.
    let (code, err, written) = sweep("steps", &["--runs", "2", "--max-steps", "1000"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(!written);
    assert!(err.contains("`sim.duration`"), "{err}");
    assert!(
        err.contains(
            "30000 physics steps, above the limit of 1000 steps (`--max-steps` raises it)"
        ),
        "{err}"
    );
    let (code, err, _) = sweep(
        "steps-ok",
        &[
            "--runs",
            "2",
            "--max-steps",
            "1000",
            "--vary",
            "sim.duration=0.5..0.5",
        ],
    );
    // The file's own duration is checked first: still refused.
    assert_eq!(code, Some(1), "{err}");
    let (code, err, _) = sweep(
        "steps-raised",
        &[
            "--runs",
            "2",
            "--max-steps",
            "30000",
            "--vary",
            "sim.duration=0.5..0.5",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
}
