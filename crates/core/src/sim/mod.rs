//! The fixed-step simulation loop.
//!
//! Time is kept in integer ticks of `dt`; the control and log rates are
//! integer divisions of the step rate. Per tick: the controller (on its ticks)
//! reads the state and the reference, the observer (on log ticks) sees the
//! sample, then RK4 advances the plant with the voltages (and the wind and
//! disturbances, when there are any) held, and the ground contact, when
//! there is one, projects the result.

mod controller;
pub(crate) mod faults;
pub(crate) mod flight;
mod halving;
mod run;
pub(crate) mod sensing;
mod stepper;
mod summary;

/// Also reachable here: the clock lives in [`crate::time`], the bottom layer.
pub use crate::time::Clock;
pub use controller::{Controller, ControllerChoice};
pub use faults::{FailingSensor, Fault, FaultKind, SensorFailure};
pub use halving::Halving;
pub use run::{Observer, Outcome, Sample, Simulation, Status};
pub use sensing::{EstimationSummary, Readings, Sensing, SensingRun};
pub use stepper::Run;
pub(crate) use summary::Accumulator;
pub use summary::BatterySummary;
pub use summary::Summary;
