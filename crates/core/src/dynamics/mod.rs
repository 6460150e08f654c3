//! The plant: typed state, the derivative of eqs. (4)–(6), and RK4; the
//! world's loads on it (aerodynamics, disturbances) and the ground contact.

mod aero;
mod derivative;
mod external;
mod ground;
mod integrator;
mod state;

/// Also reachable here: the plane is world data ([`crate::environment::Ground`]).
pub use crate::environment::Ground;
/// Also reachable here: the coefficients are vehicle data ([`crate::vehicle::Aero`]).
pub use crate::vehicle::Aero;
pub use aero::AeroLoads;
pub use derivative::{Input, derivative};
pub use external::{Exogenous, derivative_with};
pub use ground::{Contact, Contacts};
pub use integrator::{OdeState, rk4_step};
pub use state::{State, StateDot};
