//! The crate's integration tests as one test binary (each file a module),
//! so the crate and its dependencies are linked, and its generic code
//! instantiated and optimised, once rather than once per file.

mod airspace;
mod betaflight;
mod common;
mod docs;
mod errors;
mod examples;
mod limits;
mod newcomer;
mod scheme;
mod sensing;
mod set;
mod vehicles;
mod world;
