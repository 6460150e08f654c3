//! A run told phase by phase, where its reference changes kind: the loop's
//! approach and turn (an attitude schedule, no desired position) and its
//! recovery (a hover at a point the turn does not end at). One tracking
//! error over the whole loop mixes them and reads as a failure ("rms 1.92 m,
//! max 8.86 m": the recovery starts 8.9 m from its hover point).

use quatcopter_core::sim::Sample;
use quatcopter_core::trajectory::Trajectory;
use serde::Serialize;

/// Within this distance of the desired position a phase counts as settled, m.
pub const SETTLED_WITHIN: f64 = 0.1;

/// One phase of a run, over its log rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phase {
    /// `approach`, `turn`, `recovery`.
    pub name: &'static str,
    /// Start, s.
    pub from: f64,
    /// End (the run's end for the last phase reached), s.
    pub to: f64,
    /// `"attitude"` (an attitude schedule: no desired position) or
    /// `"position"`.
    pub reference: &'static str,
    /// ‖r − r_d‖ at the phase's first row, m (`null` without a desired position).
    pub initial_position_error: Option<f64>,
    /// RMS of ‖r − r_d‖ over the phase's rows, m.
    pub rms_position_error: Option<f64>,
    /// Largest ‖r − r_d‖, m.
    pub max_position_error: Option<f64>,
    /// ‖r − r_d‖ at the phase's last row, m.
    pub final_position_error: Option<f64>,
    /// Time from the phase's start after which ‖r − r_d‖ stays below
    /// [`SETTLED_WITHIN`] (0.1 m), s; `null` when it never does.
    pub settle_time: Option<f64>,
}

#[derive(Debug, Clone)]
struct Acc {
    name: &'static str,
    from: f64,
    to: f64,
    rows: u64,
    sum_sq: f64,
    max: f64,
    first: Option<f64>,
    last: Option<f64>,
    last_time: f64,
    /// Time of the first row of the current run of rows within the bound.
    settled_since: Option<f64>,
    attitude: bool,
}

/// Accumulates [`Phase`]s from a run's log samples.
#[derive(Debug, Clone)]
pub struct PhaseStats {
    phases: Vec<Acc>,
}

impl PhaseStats {
    /// The phases of `trajectory` (none for a trajectory of one kind of
    /// reference throughout: its tracking error is the summary's).
    #[must_use]
    pub fn new(trajectory: &Trajectory) -> Self {
        let bounds: Vec<(&'static str, f64, f64)> = match trajectory {
            Trajectory::Loop(l) => vec![
                ("approach", 0.0, l.approach_time()),
                ("turn", l.approach_time(), l.turn_end()),
                ("recovery", l.turn_end(), f64::INFINITY),
            ],
            _ => Vec::new(),
        };
        let phases = bounds
            .into_iter()
            .map(|(name, from, to)| Acc {
                name,
                from,
                to,
                rows: 0,
                sum_sq: 0.0,
                max: 0.0,
                first: None,
                last: None,
                last_time: from,
                settled_since: None,
                attitude: true,
            })
            .collect();
        Self { phases }
    }

    /// Takes one log sample.
    pub fn push(&mut self, s: &Sample<'_>) {
        // The loop's reference changes at T1 (t < T1 approach) and after T2
        // (t > T2 recovery), as `LoopManeuver::sample` does.
        let Some(p) = self.phases.iter_mut().rev().find(|p| {
            if p.name == "recovery" {
                s.time > p.from
            } else {
                s.time >= p.from
            }
        }) else {
            return;
        };
        p.last_time = s.time;
        let Some(d) = s.reference.position() else {
            return;
        };
        p.attitude = false;
        let e = (s.state.position_i - d).norm();
        p.rows += 1;
        p.sum_sq += e * e;
        p.max = p.max.max(e);
        p.first.get_or_insert(e);
        p.last = Some(e);
        if e < SETTLED_WITHIN {
            p.settled_since.get_or_insert(s.time);
        } else {
            p.settled_since = None;
        }
    }

    /// The phases the run reached.
    #[must_use]
    pub fn finish(self) -> Vec<Phase> {
        let end = self.phases.iter().map(|p| p.last_time).fold(0.0, f64::max);
        self.phases
            .into_iter()
            .filter(|p| p.from <= end)
            .map(|p| {
                let tracked = p.rows > 0;
                Phase {
                    name: p.name,
                    from: p.from,
                    to: p.to.min(end),
                    reference: if p.attitude { "attitude" } else { "position" },
                    initial_position_error: p.first,
                    rms_position_error: tracked.then(|| (p.sum_sq / p.rows as f64).sqrt()),
                    max_position_error: tracked.then_some(p.max),
                    final_position_error: p.last,
                    settle_time: p.settled_since.map(|t| t - p.from),
                }
            })
            .collect()
    }
}
