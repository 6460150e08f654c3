//! The vehicle: its links opened, its protocol thread started, over a
//! running live session ([`quatcopter_world::Engine`]).

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use quatcopter_world::Handle;

use crate::link::{self, Inbox};
use crate::protocol::{Config, Protocol};

/// A MAVLink vehicle over a live session; stops when dropped.
pub struct Vehicle {
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
    addrs: Vec<SocketAddr>,
    inbox: Inbox,
}

impl std::fmt::Debug for Vehicle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Vehicle")
            .field("addrs", &self.addrs)
            .finish_non_exhaustive()
    }
}

impl Vehicle {
    /// Opens `config`'s endpoints and starts talking MAVLink for the
    /// session behind `live`.
    ///
    /// # Errors
    /// No endpoint, a system id of 0, or an endpoint that cannot be bound
    /// (named, with the system's reason).
    pub fn start(live: Handle, config: Config) -> Result<Self, String> {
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
        let opened = link::open(&config.endpoints, &inbox, &stop, &next_id)?;
        let mut threads = opened.threads;
        let protocol = Protocol::new(config, live, inbox.clone(), opened.outs);
        let stop2 = Arc::clone(&stop);
        threads.push(
            std::thread::Builder::new()
                .name("mavlink".into())
                .spawn(move || protocol.serve(&rx, &stop2))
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

    /// Frames dropped because the protocol thread's queue was full.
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

impl Drop for Vehicle {
    fn drop(&mut self) {
        self.halt();
    }
}
