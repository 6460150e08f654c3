//! The crate's integration tests as one test binary (each file a module),
//! so the crate and its dependencies are linked, and its generic code
//! instantiated and optimised, once rather than once per file.

mod accuracy;
mod battery;
mod builtins;
mod faults;
mod golden;
mod log;
mod property;
mod recorded;
mod replay;
mod vehicles;
