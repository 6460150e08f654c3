//! The plant: typed state, the derivative of eqs. (4)–(6), and RK4.

mod derivative;
mod integrator;
mod state;

pub use derivative::{Input, derivative};
pub use integrator::{OdeState, rk4_step};
pub use state::{State, StateDot};
