//! What the scenario tests share: a good scenario made bad by one edit, and
//! the check that its error names the key, the file and the line.

#![allow(dead_code)] // each test file uses its own share

use quatcopter_scenario::{ScenarioError, parse};

/// Line (1-based) of the first line of `text` containing `needle`.
pub fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle}"))
        + 1
}

/// The error of `good` with its first `from` replaced by `to`, read as
/// `bad.toml`.
pub fn fails(good: &str, from: &str, to: &str) -> ScenarioError {
    assert!(good.contains(from), "{from}");
    parse(&good.replacen(from, to, 1), "bad.toml").expect_err("should be rejected")
}

/// `e` is about `key` at `line` of `bad.toml`, says `says`, and shows both.
pub fn check(e: &ScenarioError, key: &str, line: usize, says: &str) {
    assert_eq!(e.file, "bad.toml");
    assert_eq!(e.key.as_deref(), Some(key), "{e}");
    assert_eq!(e.line, Some(line), "{e}");
    assert!(e.message.contains(says), "{e} should say {says:?}");
    let shown = e.to_string();
    assert!(shown.starts_with(&format!("bad.toml:{line}:")), "{shown}");
    assert!(shown.contains(key), "{shown}");
}
