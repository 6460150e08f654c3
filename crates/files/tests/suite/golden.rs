//! Every built-in scenario's `log.csv` and `summary.json`, byte for byte, as
//! SHA-1 digests stored below. A change that moves any number of a built-in
//! run fails here; one that does so on purpose updates the digest in the
//! same commit and says why in the README (the determinism guarantee of
//! `docs/guarantees.md`: same scenario and seed, same bytes).
//!
//! `summary.json`'s two wall-clock keys (`wall_time`, `real_time_factor`)
//! are the only bytes of a run that are not deterministic; they are left out
//! of its digest.

use std::fmt::Write as _;
use std::path::Path;

use quatcopter_files::{FlyOptions, builtin, fly};
use sha1::{Digest, Sha1};

/// `(scenario, SHA-1 of log.csv, SHA-1 of summary.json without its wall-clock keys)`.
const GOLDEN: &[(&str, &str, &str)] = &[
    (
        "paper-circle",
        "ce0c747f5cb3b0a3855a4e3086a7b8d78ae5df60",
        "32d16a289fbf28482c7e306f5a2eb9b33bfd7e19",
    ),
    (
        "paper-circle-noisy",
        "773db3a522c41ef55e03e0cc0f5511d687607017",
        "cb5b11862dc3c28d3b32ab273d83ad39c9c76296",
    ),
    (
        "paper-loop",
        "cb6ac1fce6d6453463de1c431ac51174bb6dbc2c",
        "261af169e84f63c71f0d07a68d1ab1b879381740",
    ),
    (
        "paper-circle-scheme",
        "6349c0904821de66bf4e21c6a4b2e976e42551ba",
        "054bda4c01057e26e83f11eb192a67e8e84aa791",
    ),
    (
        "paper-loop-scheme",
        "f45882234327fdde706b1183cf988769ad4ad86c",
        "0c0517fe5663976897405fb2162c31d6c6ed947d",
    ),
    (
        "hover",
        "b1d6a580b85ab3e07f007d34f0ed72d0a6f150b0",
        "c53459a2a7c02dc131dc349ccd75eeb0781f5b19",
    ),
    (
        "waypoints",
        "d5807011a7da23bb943a9f1fabcbad32ee38253a",
        "710abb0e2376a4c9ba18240eab79d93b011c1ef2",
    ),
    (
        "gust-rejection",
        "26861a9f2b0289fe948ad99f5e69513da216e935",
        "1d3063aa4d7cc8f72c85738fea672f0b6fab7a31",
    ),
    (
        "takeoff-circle-land",
        "a70d69f278588fc2dbbe8887e122ef8dd349a55d",
        "13c2b6fe6879c8d6d3801a43324993b7e7b44193",
    ),
    (
        "paper-circle-turbulence",
        "a65832fa9d4fbdbff0f3687c4783f7776a218ca3",
        "7d5eb9c1d57f7cac862eb178094afa16e2805ad3",
    ),
    (
        "paper-circle-turbulence-noisy",
        "d026d4390cc562d5a11b22caef0c2e48885870c9",
        "93c8dc2d06926fda78a6d5c452826cd0d4c5c7b8",
    ),
];

fn hex(bytes: &[u8]) -> String {
    Sha1::digest(bytes).iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// `summary.json` without the lines of its wall-clock keys.
fn deterministic_summary(text: &str) -> String {
    text.lines()
        .filter(|l| {
            let key = l.trim_start();
            !(key.starts_with("\"wall_time\"") || key.starts_with("\"real_time_factor\""))
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn digests(name: &str, dir: &Path) -> (String, String) {
    let text = builtin::get(name).expect("a built-in");
    let label = format!("{name} (built-in)");
    let scenario = quatcopter_scenario::parse(text, &label).expect("a built-in parses");
    fly(
        &scenario,
        &label,
        name,
        dir,
        &FlyOptions::default(),
        &mut |_| {},
    )
    .expect("it flies");
    let log = std::fs::read(dir.join("log.csv")).expect("log.csv");
    let summary = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    (hex(&log), hex(deterministic_summary(&summary).as_bytes()))
}

#[test]
fn every_builtin_writes_the_stored_bytes() {
    let scratch = tempfile::tempdir().expect("a scratch folder");
    let mut table = String::new();
    let mut wrong = Vec::new();
    for name in builtin::names() {
        let (log, summary) = digests(name, &scratch.path().join(name));
        let _ = writeln!(table, "    (\"{name}\", \"{log}\", \"{summary}\"),");
        match GOLDEN.iter().find(|(n, ..)| *n == name) {
            Some((_, l, s)) if *l == log && *s == summary => {}
            Some(_) => wrong.push(format!("{name}: bytes differ")),
            None => wrong.push(format!("{name}: no stored digest")),
        }
    }
    for (n, ..) in GOLDEN {
        if builtin::get(n).is_none() {
            wrong.push(format!("{n}: stored but no longer a built-in"));
        }
    }
    assert!(
        wrong.is_empty(),
        "{}\nthe digests of this build:\n{table}",
        wrong.join("\n")
    );
}
