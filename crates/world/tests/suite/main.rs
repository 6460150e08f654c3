//! The world engine's tests, one binary (one link for all of them): a
//! file per concern over the shared helpers in `common`.

mod common;
mod engine;
mod flight;
mod offboard_step;
mod parameters;
mod vehicles;
mod world;
