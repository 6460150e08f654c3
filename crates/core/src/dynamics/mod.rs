//! The plant: typed state, the derivative of eqs. (4)–(6), and RK4; the
//! world's loads on it (aerodynamics, disturbances) and the ground contact.

mod aero;
mod derivative;
mod external;
mod ground;
mod integrator;
mod state;

pub use aero::Aero;
pub use derivative::{Input, derivative};
pub use external::{Exogenous, derivative_with};
pub use ground::{Contact, Ground};
pub use integrator::{OdeState, rk4_step};
pub use state::{State, StateDot};
