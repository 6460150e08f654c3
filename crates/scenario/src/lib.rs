//! # quatcopter-scenario
//!
//! Scenario files: the TOML schema of `DESIGN.md`, parsed and validated into
//! a ready-to-run [`Scenario`]. Every error names the key, and the file, line
//! and column where it can ([`ScenarioError`]). Parsing is a pure function of
//! the text: reading the file is the caller's business.
//!
//! ```
//! let text = r#"
//! [sim]
//! dt = 0.001
//! duration = 1.0
//! [vehicle]
//! mass = 1.0
//! inertia = [0.025, 0.025, 0.030]
//! arm = [0.17, 0.17]
//! thrust_coefficient = 5.0e-6
//! drag_coefficient = 1.0e-7
//! [vehicle.motor]
//! idle_speed = 1000.0
//! time_constant = 0.05
//! [trajectory]
//! kind = "hover"
//! position = [0.0, 0.0, 2.0]
//! "#;
//! let scenario = quatcopter_scenario::parse(text, "hover.toml").unwrap();
//! assert_eq!(scenario.simulation.clock().steps(), 1000);
//!
//! let bad = text.replace("mass = 1.0", "mass = -1.0");
//! let err = quatcopter_scenario::parse(&bad, "hover.toml").unwrap_err();
//! assert_eq!(err.key.as_deref(), Some("vehicle.mass"));
//! assert_eq!(err.line, Some(6));
//! ```

mod error;
mod locate;
mod raw;
mod raw_sensors;
mod raw_world;
mod scheme;
mod validate;
mod validate_sensors;
mod validate_world;

pub use error::ScenarioError;
pub use raw::RawScenario;
pub use raw_sensors::{RawEstimator, RawSensors};
pub use raw_world::{RawAero, RawDisturbance, RawDryden, RawGround, RawGust, RawMission, RawWind};
pub use scheme::{KINDS as SCHEME_BLOCK_KINDS, RawBlock, RawScheme, RawWire};
pub use validate::{Scenario, SceneObject};

/// Parses and validates a scenario. `file` names the source in errors.
///
/// # Errors
/// A [`ScenarioError`] for TOML syntax errors, unknown keys, wrong types,
/// missing required keys, unknown enum values and values out of their
/// physical range.
pub fn parse(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let raw = raw::RawScenario::from_toml(text, file)?;
    validate::validate(raw, text, file)
}
