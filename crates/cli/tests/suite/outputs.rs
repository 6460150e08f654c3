//! What a run leaves in its folder: every file complete, one run per folder,
//! and a word on anything it could not write.

use std::path::{Path, PathBuf};

use crate::common::{quatcopter, scenario, text};

fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("outputs", name)
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// `hover` with its target and start moved to altitude `z`, flown for 1 s.
fn hover_at(z: &str, path: &Path) {
    let t = text(Path::new(&scenario("hover")))
        .replace("duration = 30.0", "duration = 1.0")
        .replace(
            "position = [1.0, -0.5, 2.5]",
            &format!("position = [1.0, -0.5, {z}]"),
        )
        .replace(
            "position = [0.0, 0.0, 2.0]",
            &format!("position = [0.0, 0.0, {z}]"),
        );
    std::fs::write(path, t).unwrap();
}

#[test]
fn a_hover_at_1_7e308_m_is_refused_before_anything_is_written() {
    // Once it was flown, and the plots hung on it (plotters' tick search) and
    // the float32 replay could not draw it. Now no number beyond ±1e9 SI
    // validates; `plot` of such a log is crates/plot/tests/extreme.rs's.
    let dir = scratch("huge");
    let input = scratch("huge.toml");
    hover_at("1.7e308", &input);
    let out = quatcopter(&[
        "run",
        input.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
        "--plots",
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("`initial.position[2]`") && err.contains("1.7e308") && err.contains(":33:"),
        "{err}"
    );
    assert!(
        !dir.exists(),
        "nothing is written for a scenario that does not validate"
    );
    let _ = std::fs::remove_file(input);
}

/// The figures `--plots` writes.
fn quatcopter_plot_figures() -> [&'static str; 7] {
    [
        "position",
        "tracking_error",
        "attitude",
        "rates",
        "thrust_torque",
        "rotors",
        "path3d",
    ]
}

/// Runs `quatcopter args` as an unprivileged user, so that a folder without
/// write permission is really read-only (root writes anywhere): as `nobody`
/// when the tests run as root, else as the user running them.
fn quatcopter_unprivileged(args: &[&str]) -> std::process::Output {
    use std::os::unix::fs::MetadataExt;
    use std::os::unix::process::CommandExt;
    let probe = scratch("whoami");
    std::fs::write(&probe, b"").unwrap();
    let root = std::fs::metadata(&probe).unwrap().uid() == 0;
    let _ = std::fs::remove_file(&probe);
    let mut cmd = if root {
        // A copy `nobody` can run wherever the build tree is (a checkout
        // under a private folder).
        use std::os::unix::fs::PermissionsExt;
        let bin = scratch("bin-as-nobody");
        std::fs::create_dir_all(&bin).unwrap();
        std::fs::set_permissions(&bin, std::fs::Permissions::from_mode(0o755)).unwrap();
        let exe = bin.join("quatcopter");
        if !exe.exists() {
            std::fs::copy(env!("CARGO_BIN_EXE_quatcopter"), &exe).unwrap();
        }
        std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
        let mut cmd = std::process::Command::new(exe);
        cmd.uid(65534).gid(65534).current_dir("/");
        cmd
    } else {
        std::process::Command::new(env!("CARGO_BIN_EXE_quatcopter"))
    };
    cmd.args(args);
    cmd.output().unwrap()
}

/// Every entry under `dir` whose name marks a temporary file or folder.
fn leftovers(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.contains("partial") {
            out.push(p.clone());
        }
        if p.is_dir() {
            out.extend(leftovers(&p));
        }
    }
    out
}

fn run_args<'a>(scenario: &'a str, dir: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec!["run", scenario, "--out", dir.to_str().unwrap(), "--quiet"];
    v.extend(extra);
    v
}

/// `hover`, flown for `seconds`.
fn short_hover(seconds: &str, path: &Path) {
    let t = text(Path::new(&scenario("hover")))
        .replace("duration = 30.0", &format!("duration = {seconds}"));
    std::fs::write(path, t).unwrap();
}

#[test]
fn a_rerun_into_a_used_folder_holds_one_run() {
    let base = scratch("rerun");
    std::fs::create_dir_all(&base).unwrap();
    let dir = base.join("run");
    let first = base.join("first.toml");
    short_hover("2.0", &first);
    let out = quatcopter(&run_args(first.to_str().unwrap(), &dir, &["--plots"]));
    crate::common::assert_ok(&out);
    assert!(dir.join("replay.html").exists() && dir.join("plots/position.svg").exists());
    // Again, without plots: the old plots/ may not stay beside the new log,
    // and every file is the second run's.
    let second = base.join("second.toml");
    short_hover("3.0", &second);
    let out = quatcopter(&run_args(second.to_str().unwrap(), &dir, &[]));
    crate::common::assert_ok(&out);
    let summary = text(&dir.join("summary.json"));
    assert!(summary.contains("second.toml"), "{summary}");
    let replay = text(&dir.join("replay.html"));
    assert!(
        replay.contains("\"title\":\"second\"") && !replay.contains("\"title\":\"first\""),
        "the replay is the second run's"
    );
    assert!(!dir.join("plots").exists(), "the first run's plots/ stayed");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["log.csv", "replay.html", "scenario.toml", "summary.json"]
    );
    assert!(leftovers(&base).is_empty(), "{:?}", leftovers(&base));
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn an_out_that_is_a_file_says_so() {
    let base = scratch("out-file");
    std::fs::create_dir_all(&base).unwrap();
    let file = base.join("results");
    std::fs::write(&file, b"mine").unwrap();
    let (input, run) = (base.join("hover.toml"), base.join("run"));
    short_hover("0.5", &input);
    crate::common::run_ok(input.to_str().unwrap(), &run);
    for args in [
        run_args("hover", &file, &[]),
        vec![
            "plot",
            run.to_str().unwrap(),
            "--out",
            file.to_str().unwrap(),
        ],
    ] {
        let out = quatcopter(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(&format!("`{}`", file.display()))
                && err.contains("is a file, not a folder"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("os error 17"), "{err}");
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"mine");
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn a_folder_holding_other_files_is_not_replaced() {
    let base = scratch("foreign");
    let dir = base.join("mine");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), b"keep me").unwrap();
    let out = quatcopter(&run_args("hover", &dir, &[]));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("`notes.txt`") && err.contains("new or empty folder"),
        "{err}"
    );
    assert_eq!(std::fs::read(dir.join("notes.txt")).unwrap(), b"keep me");
    assert!(!dir.join("log.csv").exists());
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn a_read_only_folder_is_named_and_nothing_is_left_behind() {
    use std::os::unix::fs::PermissionsExt;
    let base = scratch("read-only");
    let parent = base.join("locked");
    std::fs::create_dir_all(&parent).unwrap();
    std::fs::set_permissions(&base, std::fs::Permissions::from_mode(0o755)).unwrap();
    let input = base.join("hover.toml");
    short_hover("1.0", &input);
    std::fs::set_permissions(&input, std::fs::Permissions::from_mode(0o644)).unwrap();
    // An existing, empty, read-only --out; and a new --out in a read-only folder.
    let existing = parent.join("existing");
    std::fs::create_dir_all(&existing).unwrap();
    std::fs::set_permissions(&existing, std::fs::Permissions::from_mode(0o555)).unwrap();
    std::fs::set_permissions(&parent, std::fs::Permissions::from_mode(0o555)).unwrap();
    for dir in [existing.clone(), parent.join("new")] {
        let out = quatcopter_unprivileged(&run_args(input.to_str().unwrap(), &dir, &[]));
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{}: {err}", dir.display());
        assert!(err.contains(&format!("`{}`", dir.display())), "{err}");
        assert!(err.contains("not writable"), "{err}");
        assert!(!err.contains("partial"), "an internal name: {err}");
    }
    std::fs::set_permissions(&parent, std::fs::Permissions::from_mode(0o755)).unwrap();
    assert!(leftovers(&base).is_empty(), "{:?}", leftovers(&base));
    assert_eq!(std::fs::read_dir(&existing).unwrap().count(), 0);
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn plot_replaces_its_figures_whole() {
    let base = scratch("replot");
    let dir = base.join("run");
    let input = base.join("hover.toml");
    std::fs::create_dir_all(&base).unwrap();
    short_hover("1.0", &input);
    crate::common::run_ok(input.to_str().unwrap(), &dir);
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).unwrap();
    // A figure of an earlier, windy run, not drawn for this one.
    std::fs::write(plots.join("wind.svg"), b"<svg/>").unwrap();
    let out = quatcopter(&["plot", dir.to_str().unwrap()]);
    crate::common::assert_ok(&out);
    assert!(plots.join("position.svg").exists());
    assert!(
        !plots.join("wind.svg").exists(),
        "a figure not drawn again stayed"
    );
    // A folder of other things is not replaced by figures.
    std::fs::write(plots.join("notes.txt"), b"keep me").unwrap();
    let out = quatcopter(&["plot", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("`notes.txt`"), "{}", stderr(&out));
    assert!(plots.join("notes.txt").exists());
    assert!(leftovers(&base).is_empty(), "{:?}", leftovers(&base));
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn a_killed_run_leaves_the_previous_run_whole() {
    use std::time::{Duration, Instant};
    let base = scratch("killed");
    let dir = base.join("run");
    std::fs::create_dir_all(&base).unwrap();
    let first = base.join("first.toml");
    short_hover("1.0", &first);
    let out = quatcopter(&run_args(first.to_str().unwrap(), &dir, &["--plots"]));
    crate::common::assert_ok(&out);
    let before: Vec<(String, Vec<u8>)> = [
        "log.csv",
        "summary.json",
        "scenario.toml",
        "replay.html",
        "plots/path3d.svg",
    ]
    .iter()
    .map(|n| ((*n).to_owned(), std::fs::read(dir.join(n)).unwrap()))
    .collect();
    // A long run into the same folder, killed once it has written a good
    // part of its log (or after 10 s whatever it wrote).
    let long = base.join("long.toml");
    short_hover("3000.0", &long);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_quatcopter"))
        .args(run_args(long.to_str().unwrap(), &dir, &["--plots"]))
        .spawn()
        .unwrap();
    let start = Instant::now();
    // Bytes of the log being written (wherever it is being written).
    let written = || -> u64 {
        leftovers(&base)
            .iter()
            .flat_map(|p| [p.clone(), p.join("log.csv")])
            .filter(|p| p.to_string_lossy().contains("log.csv"))
            .filter_map(|p| std::fs::metadata(p).ok())
            .map(|m| m.len())
            .sum()
    };
    while written() < 2_000_000 && start.elapsed() < Duration::from_secs(10) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the long run ended before it was killed"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(written() > 0, "killed before it wrote anything");
    for (name, bytes) in &before {
        assert_eq!(
            &std::fs::read(dir.join(name)).unwrap(),
            bytes,
            "{name} changed"
        );
    }
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // The killed run's hidden folder, next to the run folder, is removed by
    // the next run into it.
    assert_eq!(leftovers(&base).len(), 1, "{:?}", leftovers(&base));
    let out = quatcopter(&run_args(first.to_str().unwrap(), &dir, &[]));
    crate::common::assert_ok(&out);
    assert!(leftovers(&base).is_empty(), "{:?}", leftovers(&base));
    let _ = std::fs::remove_dir_all(base);
}

fn svg(dir: &Path, name: &str) -> String {
    text(&dir.join("plots").join(format!("{name}.svg")))
}

#[test]
fn the_loop_is_told_phase_by_phase_and_its_figures_agree_with_its_summary() {
    let dir = scratch("loop-numbers");
    let out = quatcopter(&[
        "run",
        "paper-loop",
        "--out",
        dir.to_str().unwrap(),
        "--plots",
    ]);
    crate::common::assert_ok(&out);
    let said = String::from_utf8_lossy(&out.stdout).into_owned();
    let summary: serde_json::Value =
        serde_json::from_str(&text(&dir.join("summary.json"))).unwrap();
    // The recovery starts far from its hover point: said so, phase by phase.
    let phases = summary["phases"].as_array().unwrap();
    let names: Vec<&str> = phases.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["approach", "turn", "recovery"]);
    assert_eq!(phases[1]["reference"], "attitude");
    assert!(phases[1]["rms_position_error"].is_null());
    let recovery = &phases[2];
    let first = recovery["initial_position_error"].as_f64().unwrap();
    assert!((8.0..9.5).contains(&first), "{recovery}");
    assert!(recovery["final_position_error"].as_f64().unwrap() < 0.01);
    assert!(recovery["settle_time"].as_f64().unwrap() > 0.0);
    assert!(
        said.contains("turn 1.00–2.00 s: an attitude schedule, no desired position"),
        "{said}"
    );
    assert!(
        said.contains(&format!(
            "recovery 2.00–30.00 s: starts {first:.3} m from its desired position"
        )),
        "{said}"
    );
    // The tracking-error figure's title has summary.json's numbers.
    let (rms, max) = (
        summary["rms_position_error"].as_f64().unwrap(),
        summary["max_position_error"].as_f64().unwrap(),
    );
    let title = format!("RMS {rms:.3} m, max {max:.3} m");
    assert!(svg(&dir, "tracking_error").contains(&title), "{title}");
    // The quaternion turns through −q in the loop: the figure says q and −q
    // are the same attitude.
    assert!(svg(&dir, "attitude").contains("q ↔ −q (same attitude)"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_figures_of_a_diverged_run_say_so() {
    let dir = scratch("diverged-figures");
    let input = scratch("diverged.toml");
    let t = text(Path::new(&scenario("paper-circle"))).replace(
        "attitude_error = \"geodesic\"",
        "attitude_error = \"paper\"",
    );
    std::fs::write(&input, t).unwrap();
    let out = quatcopter(&run_args(input.to_str().unwrap(), &dir, &["--plots"]));
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&text(&dir.join("summary.json"))).unwrap();
    assert_eq!(summary["status"], "diverged");
    let at = format!(
        "DIVERGED at t = {:.2} s",
        summary["simulated_time"].as_f64().unwrap()
    );
    for name in quatcopter_plot_figures() {
        assert!(svg(&dir, name).contains(&at), "{name}: {at}");
    }
    let _ = std::fs::remove_dir_all(dir);
    let _ = std::fs::remove_file(input);
}

#[test]
fn rotor_speeds_are_scaled_to_what_was_flown() {
    // The hover's rotors stay near 700 rad/s: the panel fits them and says
    // the 1000 rad/s limit is above it, instead of squeezing them between 0
    // and the limit.
    let base = scratch("rotor-scale");
    let (input, dir) = (base.join("hover.toml"), base.join("run"));
    std::fs::create_dir_all(&base).unwrap();
    short_hover("5.0", &input);
    let out = quatcopter(&run_args(input.to_str().unwrap(), &dir, &["--plots"]));
    crate::common::assert_ok(&out);
    assert!(svg(&dir, "rotors").contains("max 1000 rad/s (above)"));
    let _ = std::fs::remove_dir_all(base);
}
