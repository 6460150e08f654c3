//! A mission's progress: the items uploaded, the one flown now, those
//! reached; and how watchers see it ([`MissionView`]). The mission mode
//! (`mission.rs`) moves it on.

use std::collections::VecDeque;

use serde::Serialize;

use crate::command::MissionItem;

/// How many of the last reached items a snapshot lists.
pub const REACHED_LOG: usize = 32;

/// How far a mission has come, as watchers see it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct MissionView {
    /// Items in the mission.
    pub count: usize,
    /// The item flown now (or next, when the mission is not flown).
    pub current: usize,
    /// Items reached since the session started, counted (a watcher that
    /// remembers the count it last saw knows which of `reached` are new).
    pub reached_total: u64,
    /// The last [`REACHED_LOG`] items reached, oldest first.
    pub reached: Vec<usize>,
    /// Whether the last item has been reached (cleared by a new mission or
    /// a new current item).
    pub finished: bool,
}

/// A mission and how far it has come.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct MissionProgress {
    pub(crate) items: Vec<MissionItem>,
    pub(crate) current: usize,
    pub(crate) reached_total: u64,
    pub(crate) reached: VecDeque<usize>,
    pub(crate) finished: bool,
}

impl MissionProgress {
    /// Marks item `i` reached.
    pub(crate) fn reach(&mut self, i: usize) {
        self.reached_total += 1;
        if self.reached.len() == REACHED_LOG {
            self.reached.pop_front();
        }
        self.reached.push_back(i);
        if i + 1 >= self.items.len() {
            self.finished = true;
        }
    }

    pub(crate) fn view(&self) -> MissionView {
        MissionView {
            count: self.items.len(),
            current: self.current,
            reached_total: self.reached_total,
            reached: self.reached.iter().copied().collect(),
            finished: self.finished,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reached_log_is_bounded_and_counts() {
        let mut m = MissionProgress {
            items: vec![MissionItem::Delay { time: 0.0 }; 100],
            ..MissionProgress::default()
        };
        for i in 0..100 {
            m.reach(i);
        }
        let v = m.view();
        assert_eq!(v.reached_total, 100);
        assert_eq!(v.reached.len(), REACHED_LOG);
        assert_eq!(*v.reached.last().unwrap(), 99);
        assert!(v.finished);
    }
}
