//! Many vehicles stepped together: the batch engine.
//!
//! A [`Batch`] flies `N` independent vehicles, each with its own vehicle and
//! motor parameters, gains, environment, trajectory, initial state and seed
//! ([`VehicleSpec`]), with the physics and control of
//! [`crate::sim::Simulation::run`]: eqs. (3)–(6) with the motors, RK4 at the
//! batch's `dt` with the voltages held and the quaternion renormalised, and
//! the paper's cascade (eqs. 9, 10–12, 7, 8 geodesic, mixer clamp, 13) at
//! every step. Vehicles stop as `Simulation::run` stops them (diverged,
//! non-finite) and keep their last state.
//!
//! Layout and speed:
//!
//! - **Structure of arrays**: vehicles (`spec.rs`) are grouped in blocks of
//!   [`LANES`] (`soa.rs`); each state and parameter field of a block is
//!   `[f64; LANES]`, so one vector instruction serves four vehicles.
//! - **Lanes** (`lanes.rs`, `kernel.rs`): the kernel is plain element-wise
//!   loops, compiled twice, for the baseline CPU and with AVX2, and chosen at
//!   run time (`is_x86_feature_detected!`): a portable binary, no
//!   `target-cpu` flag. Both builds compute the same bits (no FMA).
//! - **Cores**: with the `parallel` feature (default) the blocks are shared
//!   out over rayon's threads; each block runs all the steps of a call
//!   while its data is in cache, so the cost is linear in `N` and in the
//!   number of steps.
//!
//! Agreement with `Simulation::run` (`tests/batch.rs`): the plant step is the
//! scalar arithmetic operation for operation and agrees bit for bit; the
//! cascade computes the desired quaternion from the thrust direction by
//! half-angle formulas (no `asin`/`atan2`/`sin_cos` of roll and pitch) and
//! the geodesic angle with a rational `atan`, so it agrees to rounding, and a
//! 10 s flight to well under 1e-9 m.
//!
//! Memory: [`Batch::bytes_per_vehicle`] (about 1 KB: the state, the
//! parameters, the current reference and voltages, the initial state and the
//! trajectory of each lane), plus the waypoints of waypoint trajectories.
//!
//! The API is the one a Python or RL front end needs: build with
//! [`Batch::new`], advance with [`Batch::step`] or [`Batch::run`], put some
//! vehicles back with [`Batch::reset`] / [`Batch::reset_to`], read with
//! [`Batch::state`], [`Batch::write_states`], [`Batch::status`],
//! [`Batch::time`], and [`Batch::outcome`] / [`Batch::summary`]: per vehicle
//! the `Simulation::run` outcome and the statistics a Monte Carlo sweep
//! reports (RMS, largest and last position error, largest tilt, lowest
//! altitude), accumulated in the kernel per lane (`stats.rs`).
//!
//! Not supported (a [`BatchError`] says so): the `paper` attitude error, the
//! prioritised mixer, a control rate below the step rate.

mod api;
mod kernel;
mod lanes;
mod soa;
mod spec;
mod stats;

pub use api::{Batch, BatchError, VehicleStatus};
pub use lanes::LANES;
pub use spec::VehicleSpec;
