//! Where a scenario comes from: a path that exists is read (or its error
//! reported), never replaced by a built-in of the same name; reads are bounded.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `quatcopter args` in `dir`.
fn quatcopter_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quatcopter"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn a_file_named_like_a_builtin_that_is_not_text_is_reported_not_replaced() {
    let dir = crate::common::scratch("sources", "not-utf8");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("hover"), b"[sim]\ndt = 0.001 # \xff\xfe\n").unwrap();
    for verb in ["run", "check"] {
        let out = quatcopter_in(&dir, &[verb, "hover"]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{verb}: {err}");
        assert!(
            err.contains("`hover`") && err.contains("UTF-8") && err.contains("line 2"),
            "{verb}: {err}"
        );
        assert!(
            err.contains("built-in") && err.contains("`quatcopter scenarios --print hover`"),
            "says the built-in is not used, and how to copy it: {err}"
        );
    }
    assert!(!dir.join("runs").exists(), "the built-in hover was flown");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_folder_named_like_a_builtin_is_reported_not_replaced() {
    let dir = crate::common::scratch("sources", "folder");
    std::fs::create_dir_all(dir.join("paper-loop")).unwrap();
    let out = quatcopter_in(&dir, &["run", "paper-loop"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("`paper-loop`") && err.contains("folder"),
        "{err}"
    );
    assert!(
        !dir.join("runs").exists(),
        "the built-in paper-loop was flown"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_dangling_link_named_like_a_builtin_is_reported_not_replaced() {
    let dir = crate::common::scratch("sources", "dangling");
    std::fs::create_dir_all(&dir).unwrap();
    std::os::unix::fs::symlink(dir.join("gone.toml"), dir.join("hover")).unwrap();
    let out = quatcopter_in(&dir, &["check", "hover"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("`hover`"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_builtin_name_with_no_such_file_flies_the_builtin() {
    let dir = crate::common::scratch("sources", "builtin");
    std::fs::create_dir_all(&dir).unwrap();
    let out = quatcopter_in(&dir, &["check", "hover"]);
    crate::common::assert_ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("hover (built-in)"));
    let _ = std::fs::remove_dir_all(dir);
}

/// Waits for `child` at most `limit`; kills it and fails after that.
fn finish_within(mut child: std::process::Child, limit: Duration, what: &str) -> Output {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn reading_a_scenario_is_bounded() {
    // An endless device: refused at the limit, at once, not read forever
    // (under a 1 GB address-space limit, so a regression fails here rather
    // than filling the machine's memory).
    let child = Command::new("sh")
        .args(["-c", "ulimit -v 1000000 && exec \"$0\" check /dev/zero"])
        .arg(env!("CARGO_BIN_EXE_quatcopter"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let out = finish_within(child, Duration::from_secs(20), "check /dev/zero");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("/dev/zero")
            && err.contains("larger than 10000000 bytes")
            && err.contains("`--max-file-size` raises it"),
        "{err}"
    );
    // A regular file over the limit names its size and the limit.
    let dir = crate::common::scratch("sources", "big");
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.toml");
    let mut text = crate::common::text(Path::new(&crate::common::scenario("hover")));
    while text.len() <= quatcopter_files::source::MAX_SCENARIO_BYTES {
        text.push_str("# padding padding padding padding padding padding padding\n");
    }
    std::fs::write(&big, &text).unwrap();
    let out = quatcopter_in(&dir, &["check", "big.toml"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("big.toml") && err.contains("larger than"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn help_says_how_paths_and_builtin_names_are_told_apart() {
    let out = crate::common::quatcopter(&["--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("a path that exists") && help.contains("is always read"),
        "{help}"
    );
    let limit = format!(
        "read up to {} MB",
        quatcopter_files::source::MAX_SCENARIO_BYTES / 1_000_000
    );
    assert!(help.contains(&limit), "{limit} missing from {help}");
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    // `quatcopter check FILE | head` with head already gone: the reading end
    // of the pipe is closed before quatcopter writes.
    use std::os::unix::process::ExitStatusExt;
    for args in [
        vec!["check", "paper-circle"],
        vec!["scenarios"],
        vec!["scenarios", "--print", "hover"],
        vec!["vehicles"],
        vec!["vehicles", "--print", "x500"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_quatcopter"))
            .args(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = stderr(&out);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(
            out.status.success() || out.status.signal() == Some(13),
            "{args:?}: {:?} {err}",
            out.status
        );
    }
}

#[test]
fn help_names_the_four_files_a_run_writes() {
    let out = crate::common::quatcopter(&["--help"]);
    let help = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        help.contains("writes four files")
            && help.contains("log.csv, summary.json, scenario.toml and replay.html"),
        "{help}"
    );
    let dir = crate::common::scratch("sources", "four");
    crate::common::run_ok("hover", &dir);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["log.csv", "replay.html", "scenario.toml", "summary.json"]
    );
    let _ = std::fs::remove_dir_all(dir);
}
