//! # quatcopter-mavlink
//!
//! The simulated quadcopter as a MAVLink 2 vehicle: the project's dynamics
//! flown by the paper's cascade as its autopilot, introducing itself as PX4
//! does (HEARTBEAT autopilot PX4, type quadrotor, PX4's custom modes), so
//! QGroundControl, MAVSDK apps and pymavlink scripts written for PX4 fly it
//! unchanged — faster than real time if asked, with nothing else installed.
//!
//! It is an adapter over the world engine ([`quatcopter_world`]): what
//! each mode flies is the world's autopilot's; here MAVLink is
//! translated, in three layers that point one way:
//!
//! - the **link layer** (`link`): endpoints ([`Endpoint`]), UDP sockets
//!   and TCP connections, the inbox, the open links and their peers — it
//!   moves frames and knows nothing of what a message means;
//! - the **router** (`router`): one thread that takes each frame (after
//!   the target check) to the service that owns it, and each answer of
//!   the world back to the service that asked;
//! - the **services** (`services`), one per protocol as MAVSDK's server
//!   plugins and PX4's mavlink streams are: telemetry, command, mission,
//!   param, offboard, time, data link — each owns its messages and what it
//!   waits for from the world.
//!
//! Beside them, the pure conversions they share: the snapshot in NED /
//! FRD (`ned`, over core's frames), where the world is on Earth (`site`,
//! over core's geodetic projection), STATUSTEXT chunks (`statustext`) and
//! PX4's modes ([`px4`]). `docs/mavlink.md` is the user's guide.
//!
//! ```no_run
//! use quatcopter_world::{Engine, Options, World};
//! use quatcopter_core::environment::geodetic::Origin;
//! use quatcopter_mavlink::{VehicleConfig, Endpoint, MavlinkVehicle};
//! let engine = Engine::spawn(World::default_vehicle(), Options::default()).unwrap();
//! let home = Origin::PX4_SITL;
//! let vehicle = MavlinkVehicle::start(
//!     engine.handle(),
//!     VehicleConfig {
//!         endpoints: vec!["udpout://127.0.0.1:14540".parse::<Endpoint>().unwrap()],
//!         system_id: 1,
//!         component_id: 1,
//!         origin: Origin::new(home.latitude, home.longitude, home.altitude).unwrap(),
//!     },
//! )
//! .unwrap();
//! # drop(vehicle);
//! ```

// Clients still speak MAVLink's legacy messages (SET_MODE, MISSION_ITEM,
// MISSION_REQUEST, MISSION_SET_CURRENT, the *_INT frame names): answering
// them is part of the job.
#![allow(deprecated)]

mod link;
mod ned;
pub mod px4;
mod router;
mod services;
mod site;
mod statustext;
mod vehicle;
mod world;

pub use link::Endpoint;
pub use vehicle::{MavlinkVehicle, VehicleConfig};
