//! `run --format ulog,mcap` and `export --to`: the same bytes either way,
//! and bad input refused with what would do (issue 25).

use std::path::Path;

use crate::common::{assert_ok, quatcopter, scratch, text};

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The files of a folder, sorted (hidden ones included).
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A short copy of a built-in (a few seconds of it), as a file.
fn short(name: &str, seconds: &str, dir: &Path) -> String {
    let text = String::from_utf8(quatcopter(&["scenarios", "--print", name]).stdout).unwrap();
    // `[sim]` comes first in the built-ins: its `duration` is the first.
    let at = text.find("\nduration = ").unwrap() + 1;
    let end = at + text[at..].find('\n').unwrap();
    let text = format!("{}duration = {seconds}{}", &text[..at], &text[end..]);
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn export_of_a_run_equals_the_flights_own_files_byte_for_byte() {
    let base = scratch("formats", "same-bytes");
    // Sensors and wind (the estimate and wind columns, sensor_combined),
    // and the loop (an attitude schedule: empty desired positions).
    for (name, seconds) in [
        ("paper-circle-turbulence-noisy", "3.0"),
        ("paper-loop", "30.0"),
    ] {
        let scenario = short(name, seconds, &base);
        let flown = base.join(format!("{name}-flown"));
        let out = quatcopter(&[
            "run",
            &scenario,
            "--out",
            flown.to_str().unwrap(),
            "--quiet",
            "--format",
            "csv,ulog",
            "--format",
            "mcap",
        ]);
        assert_ok(&out);
        assert!(files(&flown).contains(&"log.ulg".to_owned()));
        // A plain run of the same scenario, exported afterwards.
        let plain = base.join(format!("{name}-plain"));
        assert_ok(&quatcopter(&[
            "run",
            &scenario,
            "--out",
            plain.to_str().unwrap(),
            "--quiet",
        ]));
        assert!(
            !files(&plain).contains(&"log.ulg".to_owned()),
            "csv is the default"
        );
        let out = quatcopter(&["export", plain.to_str().unwrap(), "--to", "ulog,mcap"]);
        assert_ok(&out);
        assert!(String::from_utf8_lossy(&out.stdout).contains("log.mcap"));
        for f in ["log.csv", "log.ulg", "log.mcap"] {
            let (a, b) = (
                std::fs::read(flown.join(f)).unwrap(),
                std::fs::read(plain.join(f)).unwrap(),
            );
            assert!(
                a == b,
                "{name}: {f} differs ({} vs {} bytes)",
                a.len(),
                b.len()
            );
        }
        assert_eq!(files(&flown), files(&plain), "no temporary file left");
    }
    let _ = std::fs::remove_dir_all(base);
}

#[test]
fn an_unknown_format_lists_the_valid_ones() {
    let dir = scratch("formats", "unknown");
    let out = quatcopter(&[
        "run",
        "hover",
        "--out",
        dir.to_str().unwrap(),
        "--format",
        "ulg",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("unknown format `ulg`: the formats are csv, ulog, mcap"),
        "{e}"
    );
    assert!(!dir.exists(), "nothing written");
    let out = quatcopter(&["export", dir.to_str().unwrap(), "--to", "rosbag"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("unknown format `rosbag`: the formats are csv, ulog, mcap"));
}

#[test]
fn exporting_a_folder_that_is_not_a_run_says_what_is_missing() {
    let dir = scratch("formats", "not-a-run");
    let out = quatcopter(&["export", dir.to_str().unwrap(), "--to", "ulog"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("there is no such folder"),
        "{}",
        stderr(&out)
    );
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("log.csv"), "t,x\n0,1\n").unwrap();
    let out = quatcopter(&["export", dir.to_str().unwrap(), "--to", "ulog"]);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("it has no scenario.toml, summary.json"), "{e}");
    assert!(e.contains(&dir.display().to_string()), "{e}");
    let out = quatcopter(&["export", dir.to_str().unwrap(), "--to", "csv"]);
    assert!(
        stderr(&out).contains("csv is the run's own log.csv"),
        "{}",
        stderr(&out)
    );
    assert_eq!(files(&dir), ["log.csv"]);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_failed_export_leaves_no_half_written_file() {
    let base = scratch("formats", "failed");
    let scenario = short("paper-circle", "2.0", &base);
    let dir = base.join("run");
    assert_ok(&quatcopter(&[
        "run",
        &scenario,
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]));
    let before = files(&dir);
    // A cell that is not a number near the end of the log: the files were
    // being written when it is read.
    let log = text(&dir.join("log.csv"));
    let mut lines: Vec<String> = log.lines().map(str::to_owned).collect();
    let n = lines.len();
    lines[n - 2] = lines[n - 2].replacen(',', ",oops", 1);
    std::fs::write(dir.join("log.csv"), lines.join("\n") + "\n").unwrap();
    let out = quatcopter(&["export", dir.to_str().unwrap(), "--to", "ulog,mcap"]);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains(&format!("line {}, column `x`", n - 1)), "{e}");
    assert!(e.contains("is not a number"), "{e}");
    assert_eq!(
        files(&dir),
        before,
        "no log.ulg, log.mcap or temporary file"
    );
    // A scenario.toml that does not read is named.
    std::fs::write(dir.join("scenario.toml"), "[vehicle]\nmass = -1\n").unwrap();
    let out = quatcopter(&["export", dir.to_str().unwrap(), "--to", "mcap"]);
    assert!(
        stderr(&out).contains("its scenario.toml is not a valid scenario"),
        "{}",
        stderr(&out)
    );
    assert_eq!(files(&dir), before);
    let _ = std::fs::remove_dir_all(base);
}
