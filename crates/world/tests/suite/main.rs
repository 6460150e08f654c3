//! The world engine's tests, one binary (one link for all of them): a
//! file per concern over the shared helpers in `common`.

mod airspace;
mod common;
mod engine;
mod flight;
mod offboard_step;
mod outside;
mod parameters;
mod vehicles;
mod world;
