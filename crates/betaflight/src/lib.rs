//! # quatcopter-betaflight
//!
//! Real Betaflight firmware in the loop: Betaflight 4.6's SITL build flies
//! quatcopter's vehicle. The crate is the firmware side, each concern in
//! its own file:
//!
//! - the SITL's wire protocol: the packets' bytes ([`wire`]) and what each
//!   field means, frame and sign, filled from quatcopter's state
//!   ([`sensing`]); RC channels ([`rc`]); what a stick commands in acro and
//!   angle mode ([`rates`]);
//! - MSP v1: framing ([`msp`]), the messages ([`messages`]), a client
//!   ([`msp_client`]); the arming-disable flags and modes ([`arming`]);
//! - the CLI ([`configurator`]) and a configuration that arms and flies
//!   ([`setup`]);
//! - the firmware process: scratch folder, fixed ports, bounded waits,
//!   always reaped ([`sitl`]), on a machine with its ports free
//!   ([`machine`]);
//! - an ESC model ([`esc`]);
//! - the seam any firmware's simulator protocol plugs into
//!   ([`adapter::FirmwareAdapter`]) and Betaflight's adapter
//!   ([`betaflight`]), which steers the firmware's clock with the
//!   timestamps it sends ([`clock`]);
//! - the flight loop ([`bridge`]) over a small physics interface
//!   ([`physics`]), flown today on the batch engine.
//!
//! No printing, no flag parsing: a front end (the CLI, the live page,
//! Python) drives it. `docs/betaflight.md` is the user's guide; the tests
//! under `tests/firmware.rs` fly the real firmware (`crates/betaflight/
//! firmware-tests.sh`).

pub mod adapter;
pub mod arming;
pub mod betaflight;
pub mod bridge;
pub mod clock;
pub mod configurator;
pub mod esc;
pub mod machine;
pub mod messages;
pub mod msp;
pub mod msp_client;
pub mod physics;
pub mod rates;
pub mod rc;
pub mod sensing;
pub mod setup;
pub mod sitl;
pub mod sitl_error;
pub mod wire;
