//! The MAVLink mission protocol (mission type 0; fence and rally lists are
//! empty and cannot be uploaded):
//!
//! - **upload**: MISSION_COUNT → the vehicle asks MISSION_REQUEST_INT for
//!   each item in turn (again after 0.5 s without it, up to 10 times) →
//!   MISSION_ITEM_INT (or MISSION_ITEM) → once all are in, they become the
//!   live mission ([`crate::mission`]) and MISSION_ACK says ACCEPTED, or why
//!   not (`UNSUPPORTED`, `UNSUPPORTED_FRAME`, `INVALID_PARAMn`, `INVALID`
//!   with a STATUSTEXT);
//! - **download**: MISSION_REQUEST_LIST → MISSION_COUNT → MISSION_REQUEST_INT
//!   (or MISSION_REQUEST) → the items as uploaded, `current` set on the
//!   current one;
//! - **clear**: MISSION_CLEAR_ALL → MISSION_ACK;
//! - **set current**: MISSION_SET_CURRENT → MISSION_CURRENT;
//! - while flying: MISSION_CURRENT on every change (and at 1 Hz), and
//!   MISSION_ITEM_REACHED for every item reached, in order.

use std::time::Instant;

use mavlink::dialects::common::{
    MISSION_ACK_DATA, MISSION_COUNT_DATA, MISSION_ITEM_INT_DATA, MISSION_REQUEST_INT_DATA,
    MISSION_REQUEST_LIST_DATA, MavMessage, MavMissionResult, MavMissionType, MavSeverity,
};
use nalgebra::Vector3;
use quatcopter_world::{Command, CommandError, Reply, mission::MAX_ITEMS};

use crate::mission::{self, Upload};
use crate::protocol::{Ctx, From, Protocol};

impl Protocol {
    fn mission_ack(&mut self, to: From, result: MavMissionResult, mission_type: MavMissionType) {
        self.reply(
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

    fn ask_item(&mut self, to: From, seq: u16) {
        self.reply(
            to,
            &MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
                seq,
                target_system: to.system,
                target_component: to.component,
                mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
            }),
        );
    }

    pub(crate) fn mission_count(&mut self, from: From, m: &MISSION_COUNT_DATA) {
        if m.mission_type != MavMissionType::MAV_MISSION_TYPE_MISSION {
            self.mission_ack(
                from,
                MavMissionResult::MAV_MISSION_UNSUPPORTED,
                m.mission_type,
            );
            return;
        }
        if usize::from(m.count) > MAX_ITEMS {
            self.mission_ack(from, MavMissionResult::MAV_MISSION_NO_SPACE, m.mission_type);
            return;
        }
        if m.count == 0 {
            self.upload = None;
            self.submit(
                Command::Mission { items: Vec::new() },
                Ctx::Mission {
                    to: from,
                    items: Vec::new(),
                    mission_type: m.mission_type,
                },
            );
            return;
        }
        self.upload = Some((
            from,
            Upload {
                count: m.count,
                items: Vec::with_capacity(usize::from(m.count)),
                asked: Instant::now(),
                retries: 0,
            },
        ));
        self.ask_item(from, 0);
    }

    pub(crate) fn mission_item(&mut self, from: From, item: MISSION_ITEM_INT_DATA) {
        if item.mission_type != MavMissionType::MAV_MISSION_TYPE_MISSION {
            self.mission_ack(
                from,
                MavMissionResult::MAV_MISSION_UNSUPPORTED,
                item.mission_type,
            );
            return;
        }
        let Some((to, up)) = self.upload.as_mut() else {
            // No upload running: PX4 answers a stray item with an error.
            self.mission_ack(
                from,
                MavMissionResult::MAV_MISSION_DENIED,
                item.mission_type,
            );
            return;
        };
        if to.peer != from.peer {
            self.mission_ack(
                from,
                MavMissionResult::MAV_MISSION_DENIED,
                item.mission_type,
            );
            return;
        }
        let next = up.next();
        if item.seq != next {
            // A repeat of one already here is ignored; a jump asks again.
            if item.seq > next {
                let to = *to;
                self.ask_item(to, next);
            }
            return;
        }
        up.items.push(item);
        up.asked = Instant::now();
        up.retries = 0;
        if !up.done() {
            let (to, next) = (*to, up.next());
            self.ask_item(to, next);
            return;
        }
        let (to, up) = self.upload.take().expect("an upload");
        let home = Vector3::from(self.snap.flight.home_i);
        match mission::to_live(&up.items, &self.cfg.origin, &home) {
            Ok(items) => self.submit(
                Command::Mission { items },
                Ctx::Mission {
                    to,
                    items: up.items,
                    mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
                },
            ),
            Err(refused) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    &format!("Mission refused: {}", refused.reason),
                );
                self.mission_ack(to, refused.result, MavMissionType::MAV_MISSION_TYPE_MISSION);
            }
        }
    }

    pub(crate) fn mission_answered(
        &mut self,
        to: From,
        items: Vec<MISSION_ITEM_INT_DATA>,
        mission_type: MavMissionType,
        result: Result<Reply, CommandError>,
    ) {
        match result {
            Ok(_) => {
                self.stored = items;
                self.mission_ack(to, MavMissionResult::MAV_MISSION_ACCEPTED, mission_type);
            }
            Err(e) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    &format!("Mission refused: {e}"),
                );
                self.mission_ack(to, MavMissionResult::MAV_MISSION_INVALID, mission_type);
            }
        }
    }

    /// Asks again for an item that did not come; gives up after
    /// [`Upload::MAX_RETRIES`].
    pub(crate) fn upload_retry(&mut self) {
        let Some((to, up)) = self.upload.as_mut() else {
            return;
        };
        if up.asked.elapsed().as_secs_f64() < Upload::RETRY {
            return;
        }
        if up.retries >= Upload::MAX_RETRIES {
            let to = *to;
            self.upload = None;
            self.mission_ack(
                to,
                MavMissionResult::MAV_MISSION_OPERATION_CANCELLED,
                MavMissionType::MAV_MISSION_TYPE_MISSION,
            );
            return;
        }
        up.retries += 1;
        up.asked = Instant::now();
        let (to, next) = (*to, up.next());
        self.ask_item(to, next);
    }

    pub(crate) fn mission_request_list(&mut self, from: From, m: &MISSION_REQUEST_LIST_DATA) {
        let count = if m.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION {
            self.stored.len() as u16
        } else {
            0
        };
        self.reply(
            from,
            &MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
                count,
                target_system: from.system,
                target_component: from.component,
                mission_type: m.mission_type,
                opaque_id: 0,
            }),
        );
    }

    pub(crate) fn mission_request(
        &mut self,
        from: From,
        seq: u16,
        mission_type: MavMissionType,
        int: bool,
    ) {
        let item = (mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION)
            .then(|| self.stored.get(usize::from(seq)).cloned())
            .flatten();
        let Some(mut item) = item else {
            self.mission_ack(
                from,
                MavMissionResult::MAV_MISSION_INVALID_SEQUENCE,
                mission_type,
            );
            return;
        };
        item.target_system = from.system;
        item.target_component = from.component;
        item.current = u8::from(usize::from(seq) == self.snap.flight.mission.current);
        let message = if int {
            MavMessage::MISSION_ITEM_INT(item)
        } else {
            MavMessage::MISSION_ITEM(mission::to_float(&item))
        };
        self.reply(from, &message);
    }

    pub(crate) fn mission_clear(&mut self, from: From, mission_type: MavMissionType) {
        if mission_type != MavMissionType::MAV_MISSION_TYPE_MISSION {
            self.mission_ack(from, MavMissionResult::MAV_MISSION_ACCEPTED, mission_type);
            return;
        }
        self.upload = None;
        self.submit(
            Command::Mission { items: Vec::new() },
            Ctx::Mission {
                to: from,
                items: Vec::new(),
                mission_type,
            },
        );
    }

    pub(crate) fn mission_set_current(&mut self, from: From, seq: u16) {
        self.submit(
            Command::SetMissionCurrent {
                index: usize::from(seq),
            },
            Ctx::MissionCurrent { to: from },
        );
    }

    pub(crate) fn mission_current_answered(
        &mut self,
        to: From,
        result: Result<Reply, CommandError>,
    ) {
        match result {
            Ok(_) => {
                let m = crate::telemetry::mission_current(&self.latest());
                self.broadcast(&m);
            }
            Err(e) => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    &format!("MISSION_SET_CURRENT refused: {e}"),
                );
                self.mission_ack(
                    to,
                    MavMissionResult::MAV_MISSION_INVALID_SEQUENCE,
                    MavMissionType::MAV_MISSION_TYPE_MISSION,
                );
            }
        }
    }
}
