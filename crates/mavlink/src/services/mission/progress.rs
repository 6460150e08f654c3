//! MISSION_CURRENT: the mission's progress as the world shows it (the
//! current item, the count, the mission's state), for the mission
//! service's announcements and the telemetry stream alike.

use mavlink::dialects::common::{MISSION_CURRENT_DATA, MavMessage, MissionState};

use crate::world::{Mode, Snapshot};

/// What a MISSION_CURRENT says that can change: the item, the count, the
/// state.
pub(crate) type Progress = (u16, u16, MissionState);

/// MISSION_CURRENT's data for snapshot `s`.
pub(crate) fn current_data(s: &Snapshot) -> MISSION_CURRENT_DATA {
    let m = &s.flight.mission;
    let in_mission = matches!(s.mode, Mode::Mission { .. });
    let state = if m.count == 0 {
        MissionState::MISSION_STATE_NO_MISSION
    } else if m.finished {
        MissionState::MISSION_STATE_COMPLETE
    } else if in_mission {
        MissionState::MISSION_STATE_ACTIVE
    } else if m.reached_total > 0 || m.current > 0 {
        MissionState::MISSION_STATE_PAUSED
    } else {
        MissionState::MISSION_STATE_NOT_STARTED
    };
    MISSION_CURRENT_DATA {
        seq: m.current as u16,
        total: m.count as u16,
        mission_state: state,
        mission_mode: u8::from(in_mission),
        mission_id: 0,
        fence_id: 0,
        rally_points_id: 0,
    }
}

/// MISSION_CURRENT for snapshot `s`.
pub(crate) fn current(s: &Snapshot) -> MavMessage {
    MavMessage::MISSION_CURRENT(current_data(s))
}

/// What of `c` can change.
pub(crate) fn progress(c: &MISSION_CURRENT_DATA) -> Progress {
    (c.seq, c.total, c.mission_state)
}
