//! The world around the vehicle, each section off when absent:
//! `[environment]` (gravity), `[wind]`, `[aero]`, `[ground]`,
//! `[[disturbance]]` and the `[mission]` around the trajectory.

pub mod aero;
pub mod disturbance;
pub mod environment;
pub mod ground;
pub mod mission;
pub mod wind;

pub use aero::{Aero, RawAero};
pub use disturbance::{Disturbance, DisturbanceFrameName, DisturbanceKindName, RawDisturbance};
pub use environment::{Environment, RawEnvironment};
pub use ground::{Ground, RawGround};
pub use mission::{Mission, RawMission};
pub use wind::{Dryden, Gust, RawDryden, RawGust, RawWind, Wind};
