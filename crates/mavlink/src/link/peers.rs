//! A link's way out, and its peers: a UDP socket sends to a fixed target
//! (udpout) and to the [`MAX_UDP_PEERS`] most recently heard senders; a TCP
//! connection has one peer, behind a bounded writer queue that drops when
//! the client stalls. Writing never blocks the router thread.

use std::net::{SocketAddr, UdpSocket};
use std::sync::mpsc::{SyncSender, TrySendError};
use std::time::Instant;

/// A `udpin` endpoint streams to at most this many peers (the most recently
/// heard are kept).
pub const MAX_UDP_PEERS: usize = 8;

/// A link's way out.
pub enum Out {
    /// A UDP socket: to a fixed target (udpout) and to the peers heard.
    Udp {
        /// Its socket.
        socket: UdpSocket,
        /// Where udpout sends from the start.
        fixed: Option<SocketAddr>,
        /// Peers heard, with when (most recent last).
        peers: Vec<(SocketAddr, Instant)>,
    },
    /// A TCP connection's writer queue.
    Tcp(SyncSender<Vec<u8>>),
}

impl Out {
    /// Sends `bytes` to every peer of the link.
    pub fn send_all(&mut self, bytes: &[u8]) {
        match self {
            Self::Udp {
                socket,
                fixed,
                peers,
            } => {
                if let Some(f) = fixed
                    && !peers.iter().any(|(p, _)| p == f)
                {
                    let _ = socket.send_to(bytes, *f);
                }
                for (p, _) in peers.iter() {
                    let _ = socket.send_to(bytes, p);
                }
            }
            Self::Tcp(w) => Self::tcp(w, bytes),
        }
    }

    /// Sends `bytes` to one peer (`addr` on UDP).
    pub fn send_to(&mut self, addr: Option<SocketAddr>, bytes: &[u8]) {
        match (self, addr) {
            (Self::Udp { socket, .. }, Some(a)) => {
                let _ = socket.send_to(bytes, a);
            }
            (Self::Udp { .. }, None) => {}
            (Self::Tcp(w), _) => Self::tcp(w, bytes),
        }
    }

    fn tcp(w: &SyncSender<Vec<u8>>, bytes: &[u8]) {
        match w.try_send(bytes.to_vec()) {
            Ok(()) | Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => {}
        }
    }

    /// Remembers a UDP peer heard now (keeping the [`MAX_UDP_PEERS`] most
    /// recent).
    pub fn heard(&mut self, addr: SocketAddr) {
        if let Self::Udp { peers, .. } = self {
            let now = Instant::now();
            if let Some(i) = peers.iter().position(|(p, _)| *p == addr) {
                peers.remove(i);
            } else if peers.len() >= MAX_UDP_PEERS {
                peers.remove(0);
            }
            peers.push((addr, now));
        }
    }
}
