//! The fixed-step simulation loop.
//!
//! Time is kept in integer ticks of `dt`; the control and log rates are
//! integer divisions of the step rate. Per tick: the controller (on its ticks)
//! reads the state and the reference, the observer (on log ticks) sees the
//! sample, then RK4 advances the plant with the voltages (and the wind and
//! disturbances, when there are any) held, and the ground contact, when
//! there is one, projects the result.

mod clock;
mod run;
mod sensing;
mod stepper;
mod summary;

pub use clock::Clock;
pub(crate) use clock::{steps_per_sample, whole as whole_ticks};
pub use run::{Observer, Outcome, Sample, Simulation, Status};
pub use sensing::{EstimationSummary, Readings, Sensing, SensingRun};
pub use stepper::Run;
pub(crate) use summary::Accumulator;
pub use summary::Summary;
