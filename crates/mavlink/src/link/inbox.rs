//! The router thread's inbox: frames from the receiving threads, links
//! opening and closing, and what the vehicle posts to itself, in one queue
//! in arrival order. At most [`MAX_QUEUED`] frames wait; further frames
//! are dropped, as a saturated radio drops them (nothing else is ever
//! dropped).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, SyncSender};

use mavlink::MavHeader;
use mavlink::dialects::common::MavMessage;

/// Frames waiting for the router thread, at most.
pub const MAX_QUEUED: usize = 4096;

/// Who sent a frame: the link, and on UDP the address.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Peer {
    /// The link.
    pub link: usize,
    /// The sender's address (UDP).
    pub addr: Option<std::net::SocketAddr>,
}

/// What the router thread is told; `P` is what the vehicle posts to
/// itself, carried unopened.
pub enum Event<P> {
    /// A frame arrived.
    Frame {
        /// From whom.
        peer: Peer,
        /// Its header.
        header: MavHeader,
        /// The message.
        message: Box<MavMessage>,
    },
    /// A TCP connection opened: its link and writer.
    Opened {
        /// The new link.
        link: usize,
        /// Its writer's queue.
        writer: SyncSender<Vec<u8>>,
    },
    /// A TCP connection closed.
    Closed {
        /// The link.
        link: usize,
    },
    /// Something the vehicle posted to itself.
    Posted(P),
}

/// The router thread's inbox, shared with the receiving threads.
pub struct Inbox<P> {
    tx: Sender<Event<P>>,
    queued: Arc<AtomicUsize>,
    dropped: Arc<AtomicUsize>,
}

impl<P> Clone for Inbox<P> {
    fn clone(&self) -> Self {
        Self {
            tx: self.tx.clone(),
            queued: Arc::clone(&self.queued),
            dropped: Arc::clone(&self.dropped),
        }
    }
}

impl<P> Inbox<P> {
    /// An inbox and its receiving end.
    pub fn new() -> (Self, Receiver<Event<P>>) {
        let (tx, rx) = std::sync::mpsc::channel();
        (
            Self {
                tx,
                queued: Arc::new(AtomicUsize::new(0)),
                dropped: Arc::new(AtomicUsize::new(0)),
            },
            rx,
        )
    }

    /// Queues a frame unless [`MAX_QUEUED`] wait already.
    pub fn frame(&self, peer: Peer, header: MavHeader, message: MavMessage) {
        if self.queued.load(Ordering::Relaxed) >= MAX_QUEUED {
            self.dropped.fetch_add(1, Ordering::Relaxed);
            return;
        }
        self.queued.fetch_add(1, Ordering::Relaxed);
        if self
            .tx
            .send(Event::Frame {
                peer,
                header,
                message: Box::new(message),
            })
            .is_err()
        {
            self.queued.fetch_sub(1, Ordering::Relaxed);
        }
    }

    /// The router thread took a frame.
    pub fn took_frame(&self) {
        self.queued.fetch_sub(1, Ordering::Relaxed);
    }

    /// Frames dropped because the queue was full.
    #[must_use]
    pub fn dropped(&self) -> usize {
        self.dropped.load(Ordering::Relaxed)
    }

    /// Queues anything else (never dropped).
    pub fn send(&self, event: Event<P>) {
        let _ = self.tx.send(event);
    }

    /// Posts `p` to the router thread, behind what is queued.
    pub fn post(&self, p: P) {
        self.send(Event::Posted(p));
    }
}
