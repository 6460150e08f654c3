//! What a run leaves in its folder: every file complete, one run per folder,
//! and a word on anything it could not write.

use std::path::{Path, PathBuf};

mod common;

use common::{quatcopter, scenario, text};

fn scratch(name: &str) -> PathBuf {
    common::scratch("outputs", name)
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
fn a_hover_at_1_7e308_m_plots_and_says_why_there_is_no_replay() {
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
    assert_eq!(out.status.code(), Some(0), "{err}");
    for name in quatcopter_plot_figures() {
        assert!(
            dir.join("plots").join(format!("{name}.svg")).exists(),
            "{name}"
        );
    }
    // The replay draws in float32: it says so, even with --quiet.
    assert!(!dir.join("replay.html").exists());
    assert!(
        err.contains("no replay.html") && err.contains("`z`") && err.contains("1.7e308"),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&text(&dir.join("summary.json"))).unwrap();
    let why = summary["replay_error"].as_str().unwrap_or_default();
    assert!(why.contains("1.7e308"), "{summary}");
    let _ = std::fs::remove_dir_all(dir);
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
