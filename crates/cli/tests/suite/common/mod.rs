//! What the command-line tests share: the binary, scratch folders, the
//! shipped scenarios.

#![allow(dead_code)] // each test file uses its own share

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `quatcopter` with `args`.
pub fn quatcopter(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quatcopter"))
        .args(args)
        .output()
        .unwrap()
}

/// A fresh (removed) folder under the temporary directory, named after the
/// test file's `group`, this process and `name`.
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("quatcopter-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The path of `scenarios/<name>.toml`.
pub fn scenario(name: &str) -> String {
    format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// The text of a file.
pub fn text(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// Asserts that `out` exited with 0, showing its stderr if not.
pub fn assert_ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `scenario` into `dir`, quietly, and asserts it succeeded.
pub fn run_ok(scenario: &str, dir: &Path) {
    let out = quatcopter(&["run", scenario, "--out", dir.to_str().unwrap(), "--quiet"]);
    assert!(
        out.status.success(),
        "{scenario}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
