//! The clock: how simulated time follows wall time ([`Pacing`]), and the
//! [`Pacer`] that keeps it — one implementation, used by the world's own
//! thread ([`crate::Engine`]) and by any front end that runs its own loop
//! (a firmware bridge that sends the state, waits for the motor outputs,
//! then steps the world: [`Pacer::deadline`] says when the next tick is
//! due).
//!
//! Real time × speed: simulated time = the time at the anchor (the last
//! (re)start of the clock) + wall time since × speed, so it does not drift.
//! When the machine cannot keep up, more than [`MAX_LAG`] behind, the clock
//! is anchored again where it is rather than run behind. Pacing never
//! changes a flight: the world is stepped tick by tick whatever the pace,
//! and every timeout and failsafe counts simulated time.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::error::{CommandError, check_range};

/// Speeds a real-time clock may run at: ×0.1 … ×10.
pub const SPEED_RANGE: (f64, f64) = (0.1, 10.0);
/// A real-time clock more than this far behind is anchored again, s (wall).
pub const MAX_LAG: f64 = 0.25;
/// The real-time factor is measured over about this long, s (wall).
pub const RTF_WINDOW: f64 = 1.0;

/// How the world's clock advances.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum Pacing {
    /// Simulated time follows wall time × `speed` (in [`SPEED_RANGE`]).
    RealTime {
        /// Simulated seconds per wall second.
        speed: f64,
    },
    /// As fast as the machine computes.
    Fastest,
    /// Only when a client asks (`step`): for tests and clients that keep
    /// their own clock (MAVLink lockstep).
    Lockstep,
}

impl Pacing {
    /// Real time, × 1.
    pub const REAL_TIME: Self = Self::RealTime { speed: 1.0 };

    /// The pacing, checked: a speed in [`SPEED_RANGE`].
    ///
    /// # Errors
    /// A speed outside it, as `field` of `command` (`speed`).
    pub fn checked(self, command: &str, field: &str) -> Result<Self, CommandError> {
        if let Self::RealTime { speed } = self {
            check_range(command, field, speed, SPEED_RANGE.0, SPEED_RANGE.1)?;
        }
        Ok(self)
    }
}

/// Where a real-time clock started: wall instant, tick.
#[derive(Debug, Clone, Copy)]
struct Anchor {
    wall: Instant,
    tick: u64,
}

/// Keeps a [`Pacing`]: which tick is due at a wall instant, when a tick is
/// due, and the real-time factor achieved.
///
/// ```
/// use std::time::{Duration, Instant};
/// use quatcopter_world::{Pacer, Pacing};
/// let mut pacer = Pacer::new(Pacing::RealTime { speed: 2.0 }).unwrap();
/// let t0 = Instant::now();
/// // Anchored at tick 100: 0.1 s of wall time later, at × 2 and dt = 1 ms,
/// // 200 more ticks are due.
/// assert_eq!(pacer.due_tick(t0, 100, 0.001), 100);
/// assert_eq!(pacer.due_tick(t0 + Duration::from_millis(100), 100, 0.001), 300);
/// // And tick 300 is due at that instant.
/// assert_eq!(pacer.deadline(t0, 300, 0.001), Some(t0 + Duration::from_millis(100)));
/// ```
#[derive(Debug, Clone)]
pub struct Pacer {
    pacing: Pacing,
    anchor: Option<Anchor>,
    rtf: Option<f64>,
    mark: Option<(Instant, f64)>,
}

impl Pacer {
    /// A pacer for `pacing`, anchored at its first use.
    ///
    /// # Errors
    /// A speed outside [`SPEED_RANGE`] (`speed`).
    pub fn new(pacing: Pacing) -> Result<Self, CommandError> {
        Ok(Self {
            pacing: pacing.checked("speed", "speed")?,
            anchor: None,
            rtf: None,
            mark: None,
        })
    }

    /// The pacing kept.
    #[must_use]
    pub fn pacing(&self) -> Pacing {
        self.pacing
    }

    /// Keeps `pacing` from now (the clock is anchored again).
    ///
    /// # Errors
    /// A speed outside [`SPEED_RANGE`], as `field` of `command`; nothing
    /// changes then.
    pub fn set_pacing(
        &mut self,
        pacing: Pacing,
        command: &str,
        field: &str,
    ) -> Result<(), CommandError> {
        self.pacing = pacing.checked(command, field)?;
        self.restart();
        Ok(())
    }

    /// The clock starts again at its next use (after a pause, a play, a
    /// step, a reset): nothing is owed for the time it stood.
    pub fn restart(&mut self) {
        self.anchor = None;
        self.mark = None;
        self.rtf = None;
    }

    /// In real time, the tick due at `now` for a world at `tick` (of step
    /// `dt`, s): the anchor's tick plus the wall time since × speed, in
    /// whole ticks. The first call anchors the clock at (`now`, `tick`);
    /// a world more than [`MAX_LAG`] behind is anchored again there (and
    /// `tick` is due). Fastest: `u64::MAX` (every tick is due). Lockstep:
    /// `tick` (none is).
    pub fn due_tick(&mut self, now: Instant, tick: u64, dt: f64) -> u64 {
        let speed = match self.pacing {
            Pacing::RealTime { speed } => speed,
            Pacing::Fastest => return u64::MAX,
            Pacing::Lockstep => return tick,
        };
        let anchor = *self.anchor.get_or_insert(Anchor { wall: now, tick });
        let elapsed = now.saturating_duration_since(anchor.wall).as_secs_f64();
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "a non-negative number of ticks, far below 2⁶⁴"
        )]
        let due = anchor.tick + (elapsed * speed / dt).floor() as u64;
        #[expect(clippy::cast_precision_loss, reason = "ticks behind, far below 2⁵²")]
        if due > tick && (due - tick) as f64 * dt / speed > MAX_LAG {
            // Too far behind: fly on from here.
            self.anchor = Some(Anchor { wall: now, tick });
            return tick;
        }
        due
    }

    /// In real time, the wall instant at which `tick` is due (for a front
    /// end that waits for it: sleep until then, then step). The first call
    /// anchors the clock at (`now`, `tick`); a deadline more than
    /// [`MAX_LAG`] past is moved to `now` (the clock anchored again there).
    /// Fastest and lockstep: `None` (no wait).
    pub fn deadline(&mut self, now: Instant, tick: u64, dt: f64) -> Option<Instant> {
        let Pacing::RealTime { speed } = self.pacing else {
            return None;
        };
        let anchor = *self.anchor.get_or_insert(Anchor { wall: now, tick });
        #[expect(clippy::cast_precision_loss, reason = "ticks, far below 2⁵²")]
        let ahead = tick.saturating_sub(anchor.tick) as f64 * dt / speed;
        let at = anchor.wall + Duration::from_secs_f64(ahead);
        if now.saturating_duration_since(at).as_secs_f64() > MAX_LAG {
            self.anchor = Some(Anchor { wall: now, tick });
            return Some(now);
        }
        Some(at)
    }

    /// Updates the real-time factor over the last [`RTF_WINDOW`] from the
    /// simulated time `sim` (s) at `now`; a clock that does not run
    /// (`running` false) has none.
    pub fn measure(&mut self, now: Instant, sim: f64, running: bool) {
        if !running {
            self.rtf = None;
            self.mark = None;
            return;
        }
        match self.mark {
            None => self.mark = Some((now, sim)),
            Some((wall, t)) => {
                let span = now.saturating_duration_since(wall).as_secs_f64();
                if span >= RTF_WINDOW {
                    self.rtf = Some((sim - t) / span);
                    self.mark = Some((now, sim));
                }
            }
        }
    }

    /// Simulated seconds per wall second over the last [`RTF_WINDOW`]
    /// (`None` until measured, and while the clock stands).
    #[must_use]
    pub fn real_time_factor(&self) -> Option<f64> {
        self.rtf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clock_far_behind_is_anchored_again_where_it_is() {
        let mut p = Pacer::new(Pacing::RealTime { speed: 1.0 }).unwrap();
        let t0 = Instant::now();
        assert_eq!(p.due_tick(t0, 0, 0.001), 0);
        // 0.2 s behind: still owed.
        assert_eq!(p.due_tick(t0 + Duration::from_millis(200), 0, 0.001), 200);
        // 0.3 s behind: anchored again at tick 0 now, then paced from there.
        let t1 = t0 + Duration::from_millis(300);
        assert_eq!(p.due_tick(t1, 0, 0.001), 0);
        assert_eq!(p.due_tick(t1 + Duration::from_millis(10), 0, 0.001), 10);
        // The same for a waiting front end.
        let mut q = Pacer::new(Pacing::RealTime { speed: 1.0 }).unwrap();
        assert_eq!(q.deadline(t0, 5, 0.001), Some(t0));
        let late = t0 + Duration::from_secs(1);
        assert_eq!(q.deadline(late, 6, 0.001), Some(late));
        assert_eq!(
            q.deadline(late, 16, 0.001),
            Some(late + Duration::from_millis(10))
        );
    }

    #[test]
    fn fastest_owes_everything_and_lockstep_nothing() {
        let now = Instant::now();
        let mut f = Pacer::new(Pacing::Fastest).unwrap();
        assert_eq!(f.due_tick(now, 7, 0.001), u64::MAX);
        assert_eq!(f.deadline(now, 7, 0.001), None);
        let mut l = Pacer::new(Pacing::Lockstep).unwrap();
        assert_eq!(l.due_tick(now, 7, 0.001), 7);
        assert_eq!(l.deadline(now, 7, 0.001), None);
    }

    #[test]
    fn a_speed_out_of_range_is_refused_and_changes_nothing() {
        let e = Pacer::new(Pacing::RealTime { speed: 50.0 }).unwrap_err();
        assert_eq!(e.field, "speed");
        let mut p = Pacer::new(Pacing::Fastest).unwrap();
        let e = p
            .set_pacing(Pacing::RealTime { speed: 0.0 }, "speed", "speed")
            .unwrap_err();
        assert!(e.message.contains("[0.1, 10]"), "{e}");
        assert_eq!(p.pacing(), Pacing::Fastest);
    }

    #[test]
    fn the_real_time_factor_is_measured_over_a_window() {
        let mut p = Pacer::new(Pacing::RealTime { speed: 2.0 }).unwrap();
        let t0 = Instant::now();
        p.measure(t0, 10.0, true);
        p.measure(t0 + Duration::from_millis(500), 11.0, true);
        assert_eq!(p.real_time_factor(), None, "not a window yet");
        p.measure(t0 + Duration::from_secs(1), 12.0, true);
        assert_eq!(p.real_time_factor(), Some(2.0));
        p.measure(t0 + Duration::from_secs(2), 12.0, false);
        assert_eq!(p.real_time_factor(), None);
    }
}
