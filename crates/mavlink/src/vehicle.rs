//! The vehicle: its links opened and its router thread started, over a
//! running world engine ([`quatcopter_world::Engine`]).

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use quatcopter_core::environment::geodetic::Origin;

use crate::link::Endpoint;
use crate::link::inbox::Inbox;
use crate::link::transport;
use crate::router::Router;
use crate::services::{Answered, Identity};
use crate::world::Handle;

/// How the vehicle presents itself and where it listens.
#[derive(Debug, Clone)]
pub struct VehicleConfig {
    /// The links, at least one.
    pub endpoints: Vec<Endpoint>,
    /// MAVLink system id (1–255; PX4's default 1).
    pub system_id: u8,
    /// MAVLink component id (PX4's autopilot: 1).
    pub component_id: u8,
    /// The geodetic point of the local origin (until the world carries
    /// its own: see the crate's `site` module).
    pub origin: Origin,
}

/// A MAVLink vehicle over a world; stops when dropped.
pub struct MavlinkVehicle {
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
    addrs: Vec<SocketAddr>,
    inbox: Inbox<Answered>,
}

impl std::fmt::Debug for MavlinkVehicle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MavlinkVehicle")
            .field("addrs", &self.addrs)
            .finish_non_exhaustive()
    }
}

impl MavlinkVehicle {
    /// Opens `config`'s endpoints and starts talking MAVLink for the
    /// session behind `world`.
    ///
    /// # Errors
    /// No endpoint, a system id of 0, or an endpoint that cannot be bound
    /// (named, with the system's reason).
    pub fn start(world: Handle, config: VehicleConfig) -> Result<Self, String> {
        if config.endpoints.is_empty() {
            return Err(
                "give at least one MAVLink endpoint (udpout://…, udpin://… or tcpin://…)".into(),
            );
        }
        if config.system_id == 0 {
            return Err("the MAVLink system id must be in 1..=255 (0 is broadcast), got 0".into());
        }
        let stop = Arc::new(AtomicBool::new(false));
        let next_id = Arc::new(AtomicUsize::new(0));
        let (inbox, rx) = Inbox::new();
        let opened = transport::open(&config.endpoints, &inbox, &stop, &next_id)?;
        let mut threads = opened.threads;
        let identity = Identity {
            system: config.system_id,
            component: config.component_id,
            origin: config.origin,
            start_unix_us: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_micros() as u64),
        };
        let router = Router::new(identity, world, inbox.clone(), opened.outs);
        let stop2 = Arc::clone(&stop);
        threads.push(
            std::thread::Builder::new()
                .name("mavlink".into())
                .spawn(move || router.serve(&rx, &stop2))
                .map_err(|e| format!("cannot start the MAVLink thread: {e}"))?,
        );
        Ok(Self {
            stop,
            threads,
            addrs: opened.addrs,
            inbox,
        })
    }

    /// The addresses bound, in the endpoints' order (for a udpout, the
    /// vehicle's own port).
    #[must_use]
    pub fn local_addrs(&self) -> &[SocketAddr] {
        &self.addrs
    }

    /// Frames dropped because the router thread's queue was full.
    #[must_use]
    pub fn dropped(&self) -> usize {
        self.inbox.dropped()
    }

    /// Stops every thread and waits for them.
    pub fn stop(mut self) {
        self.halt();
    }

    fn halt(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

impl Drop for MavlinkVehicle {
    fn drop(&mut self) {
        self.halt();
    }
}
