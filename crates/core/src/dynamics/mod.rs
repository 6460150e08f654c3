//! The plant: typed state, the derivative of eqs. (3)–(6) with the world's
//! loads on it (aerodynamics, disturbances), RK4, and the ground contact:
//! each written once over a [`Real`](crate::math::Real).

mod aero;
mod contact;
mod derivative;
mod drive;
mod integrator;
mod plant;
mod row;
mod state;

/// Also reachable here: the plane is world data ([`crate::environment::Ground`]).
pub use crate::environment::Ground;
/// Also reachable here: the coefficients are vehicle data ([`crate::vehicle::Aero`]).
pub use crate::vehicle::Aero;
pub use contact::Contact;
pub(crate) use derivative::Held;
pub use derivative::{Exogenous, Input, derivative, derivative_with};
pub use drive::Drive;
pub use integrator::{OdeState, VectorField, rk4, rk4_step};
pub use plant::Plant;
pub use row::{RowError, STATE_ROW, join_columns};
pub use state::{State, StateDot};
