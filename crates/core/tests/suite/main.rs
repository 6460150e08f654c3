//! The crate's integration tests as one test binary (each file a module;
//! `no_alloc.rs`, whose counting allocator is global, stays apart),
//! so the crate and its dependencies are linked, and its generic code
//! instantiated and optimised, once rather than once per file.

mod aero;
mod batch;
mod batch_reset_with;
mod batch_vehicles;
mod batch_world;
mod common;
mod control;
mod environment;
mod estimator;
mod ground;
mod physics;
mod quaternion;
mod scheme;
mod sensors;
mod stepper;
