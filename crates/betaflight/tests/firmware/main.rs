//! Real Betaflight 4.6 firmware in the loop with quatcopter's physics.
//!
//! Ignored by default (they need the firmware and fly for tens of seconds
//! of wall time each); `crates/betaflight/firmware-tests.sh` installs the
//! firmware under `target/` and runs them one at a time:
//!
//! ```text
//! bash crates/betaflight/firmware-tests.sh
//! ```
//!
//! Each test prints the figures it saw (`[name] …` lines).

mod flight;
mod process;
mod rig;
