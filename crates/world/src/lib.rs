//! # quatcopter-world
//!
//! The world engine every live front end steps — the browser page of
//! `quatcopter serve` and scripts through its JSON API, the MAVLink
//! vehicle, a flight firmware in the loop, Python: the vehicles (a list;
//! one today), who flies each (quatcopter's [`Autopilot`], or motor inputs
//! set from outside), the air they fly in, the clock and its pacing, the
//! snapshots watchers see and the recording of what was flown. No HTTP
//! here, no async runtime: std threads and channels.
//!
//! - [`World`]: stepped by its caller, deterministic — the same commands at
//!   the same ticks give the same flight, bit for bit. Each vehicle is a
//!   [`Craft`]: its scenario's [`Run`](quatcopter_core::sim::Run) (the same
//!   step as `quatcopter run`) and its pilot ([`FlownBy`]).
//! - [`Autopilot`] ([`autopilot`]): flight modes, missions, offboard
//!   setpoints, each mode in its own file over a shared state.
//! - [`Pacer`] ([`pacing`]): the one clock ([`Pacing`]: real time × speed,
//!   as fast as possible, lockstep), for the engine's thread and for a
//!   front end with its own loop.
//! - [`Engine`]: a world on its own thread, paced, steered by
//!   [`Command`]s (each answered with a [`Reply`] or a [`CommandError`]
//!   naming what is wrong), watched through the latest [`Snapshot`]
//!   (latest-value semantics: a slow watcher drops frames, nothing queues
//!   up).
//!
//! The files, bottom up (each imports only those above it in this list):
//! `error.rs` (refusals, range checks, limits), `pacing.rs`, `params.rs`,
//! `recording.rs`, `command/` (the vocabulary), `autopilot/`, `start.rs`,
//! `weather.rs`, `craft.rs`, `snapshot.rs`, `world.rs`, `handle.rs`,
//! `engine.rs`.
//!
//! ```
//! use quatcopter_world::{Command, Engine, Options, Pacing, Reply, World};
//! # let text = r#"
//! # [sim]
//! # dt = 0.001
//! # duration = 1.0
//! # [vehicle]
//! # mass = 1.0
//! # inertia = [0.025, 0.025, 0.030]
//! # arm = [0.17, 0.17]
//! # thrust_coefficient = 5.0e-6
//! # drag_coefficient = 1.0e-7
//! # [vehicle.motor]
//! # idle_speed = 1000.0
//! # time_constant = 0.05
//! # [trajectory]
//! # kind = "hover"
//! # position = [0.0, 0.0, 2.0]
//! # [initial]
//! # position = [0.0, 0.0, 2.0]
//! # "#;
//! let scenario = quatcopter_scenario::parse(text, "hover.toml").unwrap();
//! let options = Options { pacing: Pacing::Lockstep, ..Options::default() };
//! let engine = Engine::spawn(World::new("hover", scenario), options).unwrap();
//! let live = engine.handle();
//! let Reply::Stepped { tick, .. } = live.request(Command::Step { ticks: 500 }).unwrap() else {
//!     panic!("a step answers with the tick reached")
//! };
//! assert_eq!(tick, 500);
//! let err = live.request(Command::Speed { speed: 50.0 }).unwrap_err();
//! assert_eq!(err.field, "speed");
//! assert!((live.latest().time - 0.5).abs() < 1e-12);
//! ```

pub mod autopilot;
pub mod command;
pub mod craft;
pub mod engine;
pub mod error;
pub mod handle;
pub mod pacing;
pub mod params;
pub mod recording;
pub mod snapshot;
pub mod start;
mod weather;
pub mod world;

/// The mission items and their checks (`command::mission`), by their
/// former path.
pub use command::mission;

pub use autopilot::{
    Autopilot, AutopilotSettings, AutopilotView, FlightMode, LandedState, MissionView,
};
pub use command::{
    Command, Loaded, MissionItem, PushFrame, PushKind, Reply, Setpoint, StickFrame, VehicleKey,
};
pub use craft::{Craft, FlownBy, PilotKind, Startup};
pub use engine::{Engine, Options};
pub use error::CommandError;
pub use handle::{Answer, Handle, Subscriber};
pub use pacing::{Pacer, Pacing, SPEED_RANGE};
pub use params::{ParamValue, Parameter};
pub use recording::{RecordedSample, Recording};
pub use snapshot::{Snapshot, VehicleEntry};
pub use world::World;
