//! The open links, by id, as the services send on them: each with its way
//! out and its own MAVLink sequence number; every frame goes out with the
//! vehicle's system and component ids.

use std::collections::BTreeMap;

use mavlink::MavHeader;
use mavlink::dialects::common::MavMessage;

use crate::link::inbox::Peer;
use crate::link::peers::Out;

struct Link {
    out: Out,
    seq: u8,
}

/// The open links.
pub struct Links {
    system: u8,
    component: u8,
    open: BTreeMap<usize, Link>,
}

impl Links {
    /// The links `outs`, sending as `system`/`component`.
    #[must_use]
    pub fn new(system: u8, component: u8, outs: Vec<(usize, Out)>) -> Self {
        Self {
            system,
            component,
            open: outs
                .into_iter()
                .map(|(id, out)| (id, Link { out, seq: 0 }))
                .collect(),
        }
    }

    /// A link opened (a TCP connection).
    pub fn open(&mut self, id: usize, out: Out) {
        self.open.insert(id, Link { out, seq: 0 });
    }

    /// A link closed.
    pub fn close(&mut self, id: usize) {
        self.open.remove(&id);
    }

    /// The open links' ids, in order.
    #[must_use]
    pub fn ids(&self) -> Vec<usize> {
        self.open.keys().copied().collect()
    }

    /// `peer` was heard: on UDP, it is streamed to from now on.
    pub fn heard(&mut self, peer: Peer) {
        if let (Some(addr), Some(l)) = (peer.addr, self.open.get_mut(&peer.link)) {
            l.out.heard(addr);
        }
    }

    fn encode(&mut self, link: usize, message: &MavMessage) -> Option<(&mut Out, Vec<u8>)> {
        let l = self.open.get_mut(&link)?;
        let header = MavHeader {
            system_id: u32::from(self.system),
            component_id: self.component,
            sequence: l.seq,
        };
        l.seq = l.seq.wrapping_add(1);
        let mut bytes = Vec::with_capacity(64);
        mavlink::write_v2_msg(&mut bytes, header, message).ok()?;
        Some((&mut l.out, bytes))
    }

    /// Sends `message` to one peer.
    pub fn send_to(&mut self, peer: Peer, message: &MavMessage) {
        if let Some((out, bytes)) = self.encode(peer.link, message) {
            out.send_to(peer.addr, &bytes);
        }
    }

    /// Sends `message` to every peer of `link`.
    pub fn send_on(&mut self, link: usize, message: &MavMessage) {
        if let Some((out, bytes)) = self.encode(link, message) {
            out.send_all(&bytes);
        }
    }

    /// Sends `message` on every link, to every peer.
    pub fn broadcast(&mut self, message: &MavMessage) {
        for id in self.ids() {
            self.send_on(id, message);
        }
    }
}
