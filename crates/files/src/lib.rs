//! # quatcopter-files
//!
//! What quatcopter reads and writes, shared by every front end (the CLI,
//! the live server, Python):
//!
//! - [`source`]: a scenario's text from a file or a built-in name
//!   ([`builtin`] holds the scenarios shipped in `scenarios/`);
//! - [`log`]: `log.csv`, its columns for a simulation, streamed to any
//!   writer on its own thread ([`log::LogWriter`]), to a run folder
//!   ([`log::LogFile`]) or kept in memory ([`log::LogColumns`]);
//! - [`summary`]: `summary.json` ([`summary::SummaryFile`]), with the
//!   run told [`phases`] by phase where its reference changes kind;
//! - [`replay`]: the collector behind `replay.html`;
//! - [`formats`]: the run as PX4's ULog and as MCAP for Foxglove, written in
//!   flight or exported from a run folder later (the same bytes);
//! - [`atomic`]: files written under a temporary name and renamed into place;
//! - [`folder`]: a folder written whole, in a fresh hidden folder that
//!   takes its place when complete (so it always holds one run);
//! - [`fly()`]: a scenario flown into a run folder, as `quatcopter run` does.
//!
//! The file formats are documented in `docs/files.md`.
//!
//! ```no_run
//! use std::path::Path;
//! use quatcopter_files::{FlyOptions, fly, source};
//!
//! let src = source::load("paper-circle")?;
//! let scenario = quatcopter_scenario::parse(&src.text, &src.label)?;
//! let flight = fly(
//!     &scenario,
//!     &src.label,
//!     &src.name,
//!     Path::new("runs/paper-circle"),
//!     &FlyOptions::default(),
//!     &mut |_tick| {},
//! )?;
//! println!("{}", flight.outcome.status.name());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod atomic;
pub mod builtin;
mod error;
mod fly;
pub mod folder;
pub mod formats;
pub mod log;
pub mod phases;
pub mod plots;
pub mod replay;
pub mod source;
pub mod summary;

pub use crate::error::FilesError;
pub use crate::fly::{FlyOptions, MemoryFlight, RunFiles, fly, fly_in_memory};
pub use crate::source::{Source, SourceError, SourceOrigin};
pub use crate::summary::SummaryFile;
