//! Many vehicles stepped together: the batch engine.
//!
//! A [`Batch`] flies `N` independent vehicles, each with its own vehicle
//! and motor parameters, gains, world, trajectory, initial state, sensors
//! and seed ([`VehicleSpec`]), with the physics and control of
//! [`Simulation::run`](crate::sim::Simulation::run) — not a copy of them:
//! the one flight tick of `sim/flight.rs` (the plant, RK4, the cascade,
//! the trajectories, the wind and turbulence, drag, the ground, the
//! disturbances, the sensors and the EKF, the stop checks), written once
//! over a [`Real`](crate::math::Real) scalar and run here over the lane
//! type [`V`](crate::math::V), [`LANES`] vehicles at a time. What flies in
//! the batch is what [`flies`] accepts: everything but a block-diagram
//! scheme.
//!
//! What this module adds is only the batch's own:
//!
//! - **gather and scatter** (`block.rs`): vehicles grouped in blocks of
//!   [`LANES`], each vehicle's parameters derived as `Simulation::new`
//!   derives them and packed into its lane; a circle trajectory sampled
//!   over the lanes, every other reference (waypoints, missions, the loop,
//!   given references) and every per-vehicle random stream (turbulence,
//!   sensor noise: ChaCha streams as in the single run) drawn lane by lane
//!   through the `f64` code;
//! - **masks**: each lane takes its own branch (its reference kind, its
//!   sensor schedule — the filter predicts where a lane's IMU samples, so
//!   vehicles of different schedules share a block —, its contact, its
//!   stop); a lane that has stopped is no longer stepped;
//! - **the CPU dispatch** (`kernel.rs`): the same code compiled for
//!   AVX-512, AVX2 and the baseline, chosen at run time ([`Kernel`]);
//! - **threads**: with the `parallel` feature (default) the blocks are
//!   shared out over rayon's threads, each running all the steps of a call
//!   while its data is in cache.
//!
//! Agreement with `Simulation::run`: the lanes and the `f64` run execute
//! the same operations (IEEE, no fused multiply-add, no reassociation; the
//! project's own `sin_cos` and `atan2` in both), so each vehicle's states,
//! statuses and statistics are its single run's bit for bit
//! (`tests/batch.rs`, `tests/batch_world.rs`), in every kernel build.
//!
//! The API is the one a Python or RL front end needs: build with
//! [`Batch::new`], advance with [`Batch::run`] (trajectories),
//! [`Batch::step_with_references`] or [`Batch::step_with_voltages`], put
//! vehicles back with [`Batch::reset`], [`Batch::reset_to`],
//! [`Batch::reset_to_rows`], read with [`Batch::state`],
//! [`Batch::state_rows`] (one contiguous `N × 18` array, columns
//! [`State::TIMED_COLUMNS`](crate::dynamics::State::TIMED_COLUMNS)),
//! [`Batch::status`] (the run's [`Status`](crate::sim::Status)), [`Batch::time`], and
//! [`Batch::outcome`] / [`Batch::summary`]: per vehicle the
//! `Simulation::run` outcome. Nothing is allocated per step.

mod api;
mod block;
mod kernel;
mod spec;

pub use crate::math::LANES;
pub use api::{Batch, BatchError};
pub use kernel::Kernel;
pub use spec::{VehicleSpec, flies};
