//! The paper's control cascade (its Fig. 2), one pure law per block.
//!
//! ```text
//! r_d, ṙ_d ─► trajectory control (9) ─► a ─► thrust & tilt (10–12) ─► F, φ_d, θ_d
//!                                                    ψ_d ─┐        │
//!              desired quaternion (7) ◄── φ_d, θ_d, ψ_d ─┘        │
//!                    │ q_d                                          │
//!                    ▼                                              ▼
//!   q, ω ─► attitude control (8) ─► τ ─────────────► mixer (3⁻¹) ─► Ω_d ─► actuator control (13) ─► U
//! ```
//!
//! Each stage is a free function (or a small value type with one method) with
//! its own tests; [`Cascade`] composes them and returns every intermediate
//! signal in a [`ControlOutput`] so that each can be logged.

mod actuator;
mod attitude;
mod cascade;
mod gains;
pub mod limits;
mod mixer;
mod position;
mod thrust_tilt;

pub use actuator::actuator_voltages;
pub use attitude::{AttitudeError, attitude_error, attitude_torque};
pub use cascade::{Cascade, CascadeConfig, ControlOutput};
pub(crate) use cascade::{CascadeLaw, CascadeOutput};
pub use gains::Gains;
pub use limits::{PositionLimits, SpeedLimits, ThrustLimits, limit_thrust, velocity_setpoint};
pub use mixer::{Allocation, Mixer, MixerOutput};
pub use position::{acceleration_command, velocity_command};
pub use thrust_tilt::{ThrustTilt, desired_attitude, thrust_and_tilt, thrust_tilt_attitude};
pub(crate) use thrust_tilt::{Tilt, tilt_attitude};
