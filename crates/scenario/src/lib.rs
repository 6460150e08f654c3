//! # quatcopter-scenario
//!
//! Scenario files: the TOML format documented in `docs/scenario.md`, read
//! and validated into a ready-to-run [`Scenario`]. Every error names the
//! key, and the file, line and column where it can ([`ScenarioError`]).
//! Parsing is a pure function of the text: reading the file is the
//! caller's business.
//!
//! The crate is organised by section; each module holds the section's raw
//! (serde) form, `Raw*`, and its validation into a resolved value with
//! every default filled in: [`sim`], [`vehicle`] (with its motor),
//! [`controller`] (the preset keys, and the block-diagram
//! [`controller::scheme`]), [`trajectory`] (each kind), [`world`]
//! (environment, wind, aero, ground, disturbances, mission), [`sensors`],
//! [`estimator`] and [`initial`]. [`Scenario`] holds the raw sections, the
//! [`Resolved`] ones ([`Scenario::to_toml`] prints them) and the core's
//! simulation built from them; [`Scenario::set`] changes a key, validated as
//! the file would be. [`schema`] gives the keys the parser accepts, read off
//! the raw structs; [`Limits`] bounds the work a scenario may ask for.
//!
//! ```
//! let scenario = quatcopter_scenario::parse(quatcopter_scenario::EXAMPLE, "hover.toml").unwrap();
//! assert_eq!(scenario.simulation().clock().steps(), 1000);
//!
//! let bad = quatcopter_scenario::EXAMPLE.replace("mass = 1.0", "mass = -1.0");
//! let err = quatcopter_scenario::parse(&bad, "hover.toml").unwrap_err();
//! assert_eq!(err.key.as_deref(), Some("vehicle.mass"));
//! assert_eq!(err.line, Some(6));
//! assert_eq!(err.to_string(), "hover.toml:6:8: `vehicle.mass`: must be a finite number > 0, got -1");
//! ```

mod context;
mod document;
mod error;
mod limits;
pub mod number;
mod read;
mod scenario;
mod scene;
pub mod schema;
mod set;
mod stability;
mod trace;
mod values;

pub mod airspace;
pub mod betaflight;
pub mod controller;
pub mod estimator;
pub mod fault;
pub mod initial;
pub mod sensors;
pub mod sim;
pub mod trajectory;
pub mod vehicle;
pub mod world;

pub use error::ScenarioError;
pub use limits::{Limit, Limits};
pub use read::MAX_MAGNITUDE;
pub use scenario::{RawScenario, Resolved, Scenario};
pub use scene::SceneObject;
pub use set::Setting;
pub use values::Axes;

/// A complete, minimal scenario: one second of hover at 2 m.
pub const EXAMPLE: &str = r#"[sim]
dt = 0.001
duration = 1.0

[vehicle]
mass = 1.0
inertia = [0.025, 0.025, 0.030]
arm = [0.17, 0.17]
thrust_coefficient = 5.0e-6
drag_coefficient = 1.0e-7

[vehicle.motor]
idle_speed = 1000.0
time_constant = 0.05

[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
"#;

/// Parses and validates a scenario within the default [`Limits`]. `file`
/// names the source in errors.
///
/// # Errors
/// A [`ScenarioError`] for TOML syntax errors, unknown keys, wrong types,
/// missing required keys, unknown enum values, values out of their
/// physical range and work beyond the limits.
pub fn parse(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    parse_with(text, file, &Limits::default())
}

/// Parses and validates a scenario within `limits`.
///
/// # Errors
/// As [`parse`].
pub fn parse_with(text: &str, file: &str, limits: &Limits) -> Result<Scenario, ScenarioError> {
    let table = document::read(text, file, limits, schema::schema())?;
    Scenario::from_table(table, Some(text.into()), file, limits, &[])
}
