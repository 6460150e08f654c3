//! # quatcopter-mavlink
//!
//! The simulated quadcopter as a MAVLink 2 vehicle: the project's dynamics
//! flown by the paper's cascade as its autopilot, introducing itself as PX4
//! does (HEARTBEAT autopilot PX4, type quadrotor, PX4's custom modes), so
//! QGroundControl, MAVSDK apps and pymavlink scripts written for PX4 fly it
//! unchanged — faster than real time if asked, with nothing else installed.
//!
//! It is a protocol layer over the live session engine
//! ([`quatcopter_world`]): what each mode flies is the live autopilot's; here
//! are the transports ([`link`]), telemetry ([`telemetry`]), commands and modes
//! ([`commands`], [`px4`]), the mission ([`mission`], [`mission_service`])
//! and parameter ([`params`], [`param_service`]) protocols, offboard
//! setpoints ([`offboard`]). `docs/mavlink.md` is the user's guide.
//!
//! ```no_run
//! use quatcopter_world::{Engine, Options, World};
//! use quatcopter_core::environment::geodetic::Origin;
//! use quatcopter_mavlink::{Config, Endpoint, Vehicle};
//! let engine = Engine::spawn(World::default_vehicle(), Options::default()).unwrap();
//! let home = Origin::PX4_SITL;
//! let vehicle = Vehicle::start(
//!     engine.handle(),
//!     Config {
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

pub mod commands;
pub mod endpoint;
pub mod link;
pub mod mission;
pub mod mission_service;
pub mod offboard;
pub mod param_service;
pub mod params;
pub mod protocol;
pub mod px4;
pub mod telemetry;
pub mod vehicle;

pub use endpoint::Endpoint;
pub use protocol::Config;
pub use vehicle::Vehicle;

/// The vehicle flown when no scenario is given: the world's default vehicle
/// (`quatcopter_world::start`), by its former name here.
pub use quatcopter_world::start::{
    DEFAULT_VEHICLE as DEFAULT_SCENARIO, default_vehicle as default_scenario,
};
