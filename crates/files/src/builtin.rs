//! The scenarios shipped in `scenarios/`, built into the library.

/// `(name, file text)` of each built-in scenario, in the order
/// `quatcopter scenarios` lists them.
pub const SCENARIOS: &[(&str, &str)] = &[
    (
        "paper-circle",
        include_str!("../../../scenarios/paper-circle.toml"),
    ),
    (
        "paper-circle-noisy",
        include_str!("../../../scenarios/paper-circle-noisy.toml"),
    ),
    (
        "paper-loop",
        include_str!("../../../scenarios/paper-loop.toml"),
    ),
    (
        "paper-circle-scheme",
        include_str!("../../../scenarios/paper-circle-scheme.toml"),
    ),
    (
        "paper-loop-scheme",
        include_str!("../../../scenarios/paper-loop-scheme.toml"),
    ),
    ("hover", include_str!("../../../scenarios/hover.toml")),
    (
        "waypoints",
        include_str!("../../../scenarios/waypoints.toml"),
    ),
    (
        "gust-rejection",
        include_str!("../../../scenarios/gust-rejection.toml"),
    ),
    (
        "takeoff-circle-land",
        include_str!("../../../scenarios/takeoff-circle-land.toml"),
    ),
    (
        "paper-circle-turbulence",
        include_str!("../../../scenarios/paper-circle-turbulence.toml"),
    ),
    (
        "paper-circle-turbulence-noisy",
        include_str!("../../../scenarios/paper-circle-turbulence-noisy.toml"),
    ),
];

/// The text of built-in scenario `name`.
///
/// ```
/// assert!(quatcopter_files::builtin::get("paper-circle").is_some());
/// assert!(quatcopter_files::builtin::get("no-such").is_none());
/// ```
#[must_use]
pub fn get(name: &str) -> Option<&'static str> {
    SCENARIOS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of the built-in scenarios, in order.
pub fn names() -> impl Iterator<Item = &'static str> {
    SCENARIOS.iter().map(|(n, _)| *n)
}

/// A scenario's one-line description: the first line of its header comment
/// (for the built-ins a whole sentence; the lines after it say more).
#[must_use]
pub fn description(text: &str) -> &str {
    text.lines()
        .take_while(|l| l.starts_with('#'))
        .find_map(|l| l.strip_prefix("# "))
        .unwrap_or("")
}
