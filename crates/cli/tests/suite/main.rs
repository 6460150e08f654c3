//! The crate's integration tests as one test binary (each file a module),
//! so the crate and its dependencies are linked, and its generic code
//! instantiated and optimised, once rather than once per file.

mod cli;
mod common;
mod formats;
mod links;
mod outputs;
mod readme;
mod scheme;
mod sensing;
mod sources;
mod sweep_engine;
mod sweep_errors;
mod world;
