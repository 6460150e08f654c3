//! The mission transfers:
//!
//! - **upload**: MISSION_COUNT → the vehicle asks MISSION_REQUEST_INT for
//!   each item in turn (again after 0.5 s without it, up to 10 times) →
//!   MISSION_ITEM_INT (or MISSION_ITEM) → once all are in, they become the
//!   world mission ([`items`](crate::services::mission::items)) and
//!   MISSION_ACK says ACCEPTED, or why not (`UNSUPPORTED`,
//!   `UNSUPPORTED_FRAME`, `INVALID_PARAMn`, `INVALID` with a STATUSTEXT);
//! - **download**: MISSION_REQUEST_LIST → MISSION_COUNT → MISSION_REQUEST_INT
//!   (or MISSION_REQUEST) → the items as uploaded, `current` set on the
//!   current one;
//! - **clear**: MISSION_CLEAR_ALL → MISSION_ACK.

use std::time::Instant;

use mavlink::dialects::common::{
    MISSION_COUNT_DATA, MISSION_ITEM_INT_DATA, MavMessage, MavMissionResult, MavMissionType,
};

use crate::services::mission::items;
use crate::services::mission::upload::{Upload, ack, ask_item};
use crate::services::mission::{MissionService, Then};
use crate::services::{Client, Io};
use crate::world::{Command, MAX_MISSION_ITEMS, MissionItem};

const MISSION: MavMissionType = MavMissionType::MAV_MISSION_TYPE_MISSION;

impl MissionService {
    /// Makes `items` (as uploaded) the world mission; acknowledged once the
    /// world has it.
    fn store(
        &mut self,
        to: Client,
        items: Vec<MISSION_ITEM_INT_DATA>,
        world: Vec<MissionItem>,
        mission_type: MavMissionType,
        io: &mut Io<'_>,
    ) {
        let then = Then::Store {
            to,
            items,
            mission_type,
        };
        self.waiting
            .ask(io, Command::Mission { items: world }, then);
    }

    /// MISSION_COUNT: an upload begins (0 items: a clear).
    pub(crate) fn count(&mut self, from: Client, m: &MISSION_COUNT_DATA, io: &mut Io<'_>) {
        if m.mission_type != MISSION {
            ack(
                io,
                from,
                MavMissionResult::MAV_MISSION_UNSUPPORTED,
                m.mission_type,
            );
            return;
        }
        if usize::from(m.count) > MAX_MISSION_ITEMS {
            ack(
                io,
                from,
                MavMissionResult::MAV_MISSION_NO_SPACE,
                m.mission_type,
            );
            return;
        }
        if m.count == 0 {
            self.upload = None;
            self.store(from, Vec::new(), Vec::new(), m.mission_type, io);
            return;
        }
        self.upload = Some((from, Upload::new(m.count)));
        ask_item(io, from, 0);
    }

    /// MISSION_ITEM_INT (MISSION_ITEM converted by
    /// [`items::from_float`]).
    pub(crate) fn item(&mut self, from: Client, item: MISSION_ITEM_INT_DATA, io: &mut Io<'_>) {
        if item.mission_type != MISSION {
            ack(
                io,
                from,
                MavMissionResult::MAV_MISSION_UNSUPPORTED,
                item.mission_type,
            );
            return;
        }
        // No upload running, or another client's: PX4 answers a stray
        // item with an error.
        let Some((to, up)) = self.upload.as_mut().filter(|(to, _)| to.peer == from.peer) else {
            ack(
                io,
                from,
                MavMissionResult::MAV_MISSION_DENIED,
                item.mission_type,
            );
            return;
        };
        let next = up.next();
        if item.seq != next {
            // A repeat of one already here is ignored; a jump asks again.
            if item.seq > next {
                let to = *to;
                ask_item(io, to, next);
            }
            return;
        }
        up.items.push(item);
        up.asked = Instant::now();
        up.retries = 0;
        if !up.done() {
            let (to, next) = (*to, up.next());
            ask_item(io, to, next);
            return;
        }
        let (to, up) = self.upload.take().expect("an upload");
        let site = io.site();
        match items::to_world(&up.items, site.origin(), &site.home_i()) {
            Ok(world) => self.store(to, up.items, world, MISSION, io),
            Err(refused) => {
                io.warn(&format!("Mission refused: {}", refused.reason));
                ack(io, to, refused.result, MISSION);
            }
        }
    }

    /// Asks again for an item that did not come; gives up after
    /// [`Upload::MAX_RETRIES`].
    pub(crate) fn upload_retry(&mut self, io: &mut Io<'_>) {
        let Some((to, up)) = self.upload.as_mut() else {
            return;
        };
        if up.asked.elapsed().as_secs_f64() < Upload::RETRY {
            return;
        }
        let to = *to;
        if up.retries >= Upload::MAX_RETRIES {
            self.upload = None;
            ack(
                io,
                to,
                MavMissionResult::MAV_MISSION_OPERATION_CANCELLED,
                MISSION,
            );
            return;
        }
        up.retries += 1;
        up.asked = Instant::now();
        let next = up.next();
        ask_item(io, to, next);
    }

    /// MISSION_REQUEST_LIST: the count of the mission as uploaded (fence
    /// and rally: 0).
    pub(crate) fn request_list(
        &mut self,
        from: Client,
        mission_type: MavMissionType,
        io: &mut Io<'_>,
    ) {
        let count = if mission_type == MISSION {
            self.stored.len() as u16
        } else {
            0
        };
        io.reply(
            from,
            &MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
                count,
                target_system: from.system,
                target_component: from.component,
                mission_type,
                opaque_id: 0,
            }),
        );
    }

    /// MISSION_REQUEST_INT (`int`) or MISSION_REQUEST: item `seq` as
    /// uploaded.
    pub(crate) fn request(
        &mut self,
        from: Client,
        seq: u16,
        mission_type: MavMissionType,
        int: bool,
        io: &mut Io<'_>,
    ) {
        let item = (mission_type == MISSION)
            .then(|| self.stored.get(usize::from(seq)).cloned())
            .flatten();
        let Some(mut item) = item else {
            ack(
                io,
                from,
                MavMissionResult::MAV_MISSION_INVALID_SEQUENCE,
                mission_type,
            );
            return;
        };
        item.target_system = from.system;
        item.target_component = from.component;
        item.current = u8::from(usize::from(seq) == io.snap.flight.mission.current);
        let message = if int {
            MavMessage::MISSION_ITEM_INT(item)
        } else {
            MavMessage::MISSION_ITEM(items::to_float(&item))
        };
        io.reply(from, &message);
    }

    /// MISSION_CLEAR_ALL (fence and rally: nothing to clear).
    pub(crate) fn clear(&mut self, from: Client, mission_type: MavMissionType, io: &mut Io<'_>) {
        if mission_type != MISSION {
            ack(
                io,
                from,
                MavMissionResult::MAV_MISSION_ACCEPTED,
                mission_type,
            );
            return;
        }
        self.upload = None;
        self.store(from, Vec::new(), Vec::new(), mission_type, io);
    }
}
