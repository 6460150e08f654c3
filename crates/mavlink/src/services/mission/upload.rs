//! An upload in progress, and the two messages the protocol answers with:
//! MISSION_ACK and MISSION_REQUEST_INT.

use std::time::Instant;

use mavlink::dialects::common::{
    MISSION_ACK_DATA, MISSION_ITEM_INT_DATA, MISSION_REQUEST_INT_DATA, MavMessage,
    MavMissionResult, MavMissionType,
};

use crate::services::{Client, Io};

/// An upload in progress: the items received, the next one asked for.
#[derive(Debug, Clone)]
pub(crate) struct Upload {
    /// Items expected.
    pub(crate) count: u16,
    /// Items received, in order.
    pub(crate) items: Vec<MISSION_ITEM_INT_DATA>,
    /// When the last request went out (wall time: a transport retry,
    /// which a lockstep clock standing still must not hold up).
    pub(crate) asked: Instant,
    /// Requests of the current item sent again.
    pub(crate) retries: u8,
}

impl Upload {
    /// Asks again after this long without the item, s (wall).
    pub(crate) const RETRY: f64 = 0.5;
    /// Gives up after this many requests again.
    pub(crate) const MAX_RETRIES: u8 = 10;

    /// An upload of `count` items, the first asked for now.
    pub(crate) fn new(count: u16) -> Self {
        Self {
            count,
            items: Vec::with_capacity(usize::from(count)),
            asked: Instant::now(),
            retries: 0,
        }
    }

    /// The next item's `seq`.
    pub(crate) fn next(&self) -> u16 {
        self.items.len() as u16
    }

    /// Whether every item has arrived.
    pub(crate) fn done(&self) -> bool {
        self.items.len() == usize::from(self.count)
    }
}

/// MISSION_ACK to `to`.
pub(crate) fn ack(
    io: &mut Io<'_>,
    to: Client,
    result: MavMissionResult,
    mission_type: MavMissionType,
) {
    io.reply(
        to,
        &MavMessage::MISSION_ACK(MISSION_ACK_DATA {
            target_system: to.system,
            target_component: to.component,
            mavtype: result,
            mission_type,
            opaque_id: 0,
        }),
    );
}

/// MISSION_REQUEST_INT for item `seq` of the mission.
pub(crate) fn ask_item(io: &mut Io<'_>, to: Client, seq: u16) {
    io.reply(
        to,
        &MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
            seq,
            target_system: to.system,
            target_component: to.component,
            mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
        }),
    );
}
