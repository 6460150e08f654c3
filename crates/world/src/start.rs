//! One description of how a vehicle starts when the front end names no
//! scenario: the default vehicle ([`DEFAULT_VEHICLE`], `vehicle.toml`), at
//! rest on the ground at home, disarmed ([`crate::World::default_vehicle`]).
//! `quatcopter mavlink` and `quatcopter serve --mavlink` both start it from
//! here, so the same vehicle starts the same way whichever command a user
//! typed.

use quatcopter_scenario::Scenario;

/// The default vehicle's scenario (`crates/world/vehicle.toml`): PX4 SIH's
/// generic 1 kg quad-X at rest on the ground at the origin, ground contact
/// on, position gains critically damped at 1 rad/s, PX4's position-control
/// limits and mixer priorities.
pub const DEFAULT_VEHICLE: &str = include_str!("../vehicle.toml");

/// The default vehicle's name (and its scenario's).
pub const DEFAULT_VEHICLE_NAME: &str = "vehicle";

/// [`DEFAULT_VEHICLE`], parsed.
///
/// # Panics
/// Never: a test parses it.
#[must_use]
pub fn default_vehicle() -> Scenario {
    quatcopter_scenario::parse(DEFAULT_VEHICLE, "vehicle.toml").expect("the default vehicle parses")
}
