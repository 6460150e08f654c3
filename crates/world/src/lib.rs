//! # quatcopter-world
//!
//! The live session engine: one quatcopter simulation flown while clients
//! watch and steer it — the browser page of `quatcopter serve`, scripts
//! through its JSON API, and (issue 14) a MAVLink vehicle. No HTTP here,
//! no async runtime: std threads and channels.
//!
//! - [`Session`]: the flight itself, stepped by its caller — the
//!   scenario's [`Run`](quatcopter_core::sim::Run) (the same step as
//!   `quatcopter run`), the [`Autopilot`] that turns intents into the
//!   trajectory the cascade flies, the world's live settings (wind, gusts,
//!   pushes, rotor health) and a bounded [`Recording`].
//! - [`Engine`]: a session on its own thread, paced ([`Pacing`]: real time
//!   × speed, as fast as possible, or lockstep), steered by [`Command`]s
//!   (each answered with a [`Reply`] or a [`CommandError`] naming what is
//!   wrong), watched through the latest [`Snapshot`] (latest-value
//!   semantics: a slow watcher drops frames, nothing queues up).
//!
//! ```
//! use quatcopter_world::{Command, Engine, Options, Pacing, Reply, Session};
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
//! let engine = Engine::spawn(Session::new("hover", scenario), options).unwrap();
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
pub mod engine;
pub mod flight;
pub mod mission;
pub mod params;
pub mod recording;
pub mod session;
pub mod settings;
pub mod snapshot;

pub use autopilot::{Autopilot, Mode};
pub use command::{Command, CommandError, Loaded, Pacing, PushFrame, PushKind, Reply, StickFrame};
pub use engine::{Answer, Engine, Handle, Options, Subscriber};
pub use flight::{FlightView, LandedState, Setpoint};
pub use mission::{MissionItem, MissionView};
pub use params::{ParamValue, Parameter};
pub use recording::{RecordedSample, Recording};
pub use session::Session;
pub use settings::FlightSettings;
pub use snapshot::Snapshot;
