//! The flight loop: quatcopter's physics flown by a firmware, one physics
//! tick at a time.
//!
//! Each [`Bridge::step`]: send the state (timestamped with the bridge's
//! simulated time, `ticks · dt`) and the RC channels, take the firmware's
//! latest actuator commands, map them through the ESC model and step the
//! physics by `dt` with them held. The physics is one call
//! ([`Physics::step`]), so the world engine's vehicle-from-outside step
//! replaces [`crate::physics::BatchPhysics`] without touching this loop.
//!
//! **Pacing.** [`Pace::Scaled`] runs the simulated clock at `speed` × the
//! wall clock (sleeping to each tick's deadline, taking the freshest
//! commands that arrived by then); [`Pace::Answered`] runs as fast as the
//! firmware answers: each tick waits (bounded) for a motor packet sent
//! after its state, so every physics tick is flown with commands computed
//! from the state before it, and never sends its state sooner than half
//! the usual gap after the last one (a late, doubled answer would
//! otherwise let two states go out back to back). A
//! [`FirmwareClock::Lockstep`] firmware is always answered.
//!
//! A paced loop that falls behind does not send a burst of packets to
//! catch up (each packet closer than half a period to the last; more than
//! five periods behind, the lost time is given up): two packets close
//! together make Betaflight's clock rate spike (below).
//!
//! **How the clocks relate (Betaflight).** Betaflight does not step with
//! the bridge: its scheduler runs on its own clock, `micros64()`, which
//! advances with the *wall* clock times `simRate`, and `simRate` is reset
//! at each state packet to Δtimestamp / Δwall of the last two packets
//! (`updateState` and `micros64`, `sitl.c` 136–226 and 419–429). So:
//!
//! - it follows the *rate* of the timestamps, not their value: its clock
//!   is the integral of `simRate` over wall time, and every irregular gap
//!   between packets (a pause of the bridge, a descheduled process on a
//!   loaded machine) is integrated at the previous gap's rate: a long gap
//!   after short ones runs the firmware's clock ahead, and nothing pulls
//!   it back. [`SyncStats`] and the firmware tests measure the drift (the
//!   firmware's RTC, read over MSP, against the bridge's time);
//! - over 500 ms of wall time without a packet restarts the pairing (the
//!   firmware keeps its last `simRate` meanwhile); a Δtimestamp of 20 ms
//!   or more is not used for the rate: `dt` must be under 20 ms;
//! - one motor packet is sent per state packet at most (`updateLock`,
//!   `sitl.c` 226, 608), at the firmware's next motor update after it.

use std::time::{Duration, Instant};

use nalgebra::Vector4;
use thiserror::Error;

use crate::adapter::{Actuators, AdapterError, FirmwareAdapter, FirmwareClock};
use crate::esc::Esc;
use crate::physics::Physics;
use crate::rc::RcChannels;

/// Ticks a paced loop may fall behind before it gives up the lost time
/// (module docs: catching up in a burst would spike the firmware's clock).
const CATCH_UP_TICKS: u32 = 5;

/// How the loop is paced against the wall clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pace {
    /// Simulated time runs at `speed` × real time (1: real time).
    Scaled {
        /// Simulated seconds per wall second, > 0.
        speed: f64,
    },
    /// Each tick waits for the firmware's answer to its state.
    Answered,
}

/// Loop settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeOptions {
    /// Pacing.
    pub pace: Pace,
    /// Wall time without any answer after which the firmware is taken as
    /// gone ([`BridgeError::NoAnswer`]).
    pub answer_timeout: Duration,
}

impl Default for BridgeOptions {
    /// Real time, 2 s without an answer is an error.
    fn default() -> Self {
        Self {
            pace: Pace::Scaled { speed: 1.0 },
            answer_timeout: Duration::from_secs(2),
        }
    }
}

/// What can stop the loop.
#[derive(Debug, Error)]
pub enum BridgeError {
    /// The adapter failed.
    #[error("{firmware}: {source}")]
    Adapter {
        /// The firmware.
        firmware: &'static str,
        /// Its error.
        source: AdapterError,
    },
    /// The firmware stopped answering.
    #[error(
        "{firmware} sent no actuator commands for {after:?} (at simulated t = {time:.3} s): it has exited or hangs"
    )]
    NoAnswer {
        /// The firmware.
        firmware: &'static str,
        /// The wait.
        after: Duration,
        /// Simulated time, s.
        time: f64,
    },
    /// A bad setting.
    #[error("{what}: {why}")]
    Options {
        /// The field.
        what: &'static str,
        /// Why.
        why: String,
    },
}

/// How the two clocks kept together, as the bridge saw them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SyncStats {
    /// Physics ticks flown.
    pub ticks: u64,
    /// Ticks flown with a fresh answer (one sent after the tick's state).
    pub fresh: u64,
    /// Ticks flown with an older command (or zeros before the first).
    pub stale: u64,
    /// Wall time from the first tick's start to the last tick's end, s
    /// (the caller's time between ticks included).
    pub wall_s: f64,
    /// Largest wall gap between two consecutive state packets, s.
    pub max_gap_s: f64,
    /// Mean wall time from a state packet to the fresh answer, s (over the
    /// fresh ticks).
    pub mean_answer_s: f64,
}

impl SyncStats {
    /// Simulated seconds per wall second so far.
    #[must_use]
    pub fn real_time_factor(&self, dt: f64) -> f64 {
        if self.wall_s > 0.0 {
            self.ticks as f64 * dt / self.wall_s
        } else {
            0.0
        }
    }
}

/// A firmware flying a simulated vehicle.
#[derive(Debug)]
pub struct Bridge<F, P> {
    firmware: F,
    physics: P,
    esc: Esc,
    options: BridgeOptions,
    rc: RcChannels,
    commands: Vector4<f64>,
    mean_gap: Option<f64>,
    last_answer: Option<Instant>,
    first: Option<Instant>,
    pace_start: Option<(Instant, u64)>,
    last_send: Option<Instant>,
    answer_sum: f64,
    stats: SyncStats,
}

impl<F: FirmwareAdapter, P: Physics> Bridge<F, P> {
    /// `firmware` flying `physics` through `esc`, RC at rest (sticks
    /// centred, throttle low, switches off).
    ///
    /// # Errors
    /// [`BridgeError::Options`] for a speed that is not finite and
    /// positive, or a physics step of 20 ms or more (Betaflight ignores
    /// such timestamp steps).
    pub fn new(
        firmware: F,
        physics: P,
        esc: Esc,
        options: BridgeOptions,
    ) -> Result<Self, BridgeError> {
        if let Pace::Scaled { speed } = options.pace
            && !(speed.is_finite() && speed > 0.0)
        {
            return Err(BridgeError::Options {
                what: "pace.speed",
                why: format!(
                    "must be a positive number of simulated seconds per second, got {speed}"
                ),
            });
        }
        let dt = physics.dt();
        if !(dt > 0.0 && dt < 0.02) {
            return Err(BridgeError::Options {
                what: "physics dt",
                why: format!(
                    "must be in (0, 0.02) s: Betaflight's SITL ignores state timestamps 20 ms or more apart; got {dt}"
                ),
            });
        }
        Ok(Self {
            firmware,
            physics,
            esc,
            options,
            rc: RcChannels::default(),
            commands: Vector4::zeros(),
            mean_gap: None,
            last_answer: None,
            first: None,
            pace_start: None,
            last_send: None,
            answer_sum: 0.0,
            stats: SyncStats::default(),
        })
    }

    /// The RC channels sent from the next tick on.
    pub fn set_rc(&mut self, rc: RcChannels) {
        self.rc = rc;
    }

    /// The RC channels being sent.
    #[must_use]
    pub fn rc(&self) -> RcChannels {
        self.rc
    }

    /// The bridge's simulated time, s (`ticks · dt`, also after a crash
    /// stops the physics).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.stats.ticks as f64 * self.physics.dt()
    }

    /// The physics.
    #[must_use]
    pub fn physics(&self) -> &P {
        &self.physics
    }

    /// The firmware adapter.
    pub fn firmware(&mut self) -> &mut F {
        &mut self.firmware
    }

    /// The actuator commands the last tick flew with (rotor order, before
    /// the ESC).
    #[must_use]
    pub fn commands(&self) -> Vector4<f64> {
        self.commands
    }

    /// The synchronisation so far.
    #[must_use]
    pub fn stats(&self) -> SyncStats {
        self.stats
    }

    /// Forgets the wall-clock pairing: the next tick starts a new paced
    /// stretch (after the loop was paused on purpose).
    pub fn repace(&mut self) {
        self.pace_start = None;
    }

    /// One physics tick (module docs).
    ///
    /// # Errors
    /// [`BridgeError::Adapter`]; [`BridgeError::NoAnswer`] when the
    /// firmware has not answered for the answer timeout.
    pub fn step(&mut self) -> Result<(), BridgeError> {
        let name = self.firmware.name();
        let wrap = |source| BridgeError::Adapter {
            firmware: name,
            source,
        };
        let dt = self.physics.dt();
        let t = self.time();
        let mut now = Instant::now();
        if matches!(self.options.pace, Pace::Answered)
            && let (Some(prev), Some(mean)) = (self.last_send, self.mean_gap)
        {
            // Never closer than half the usual gap to the last packet: an
            // early answer would make the firmware's clock rate spike.
            let earliest = prev + Duration::from_secs_f64(0.5 * mean);
            if earliest > now {
                std::thread::sleep(earliest - now);
                now = Instant::now();
            }
        }
        let first = *self.first.get_or_insert(now);
        let (pace_wall, pace_tick) = *self.pace_start.get_or_insert((now, self.stats.ticks));
        if let Some(prev) = self.last_send {
            let gap = now.duration_since(prev).as_secs_f64();
            self.stats.max_gap_s = self.stats.max_gap_s.max(gap);
            // A slow average of the gaps (pauses between ticks excluded).
            if gap < 0.1 {
                let m = self.mean_gap.get_or_insert(gap);
                *m += 0.01 * (gap - *m);
            }
        }
        self.last_send = Some(now);
        self.firmware
            .send_state(t, &self.physics.sensed())
            .map_err(wrap)?;
        self.firmware.send_rc(t, &self.rc).map_err(wrap)?;
        let deadline = match self.options.pace {
            Pace::Scaled { speed } if self.firmware.clock() == FirmwareClock::FollowsTimestamps => {
                let sim = (self.stats.ticks + 1 - pace_tick) as f64 * dt;
                let due = pace_wall + Duration::from_secs_f64(sim / speed);
                let period = Duration::from_secs_f64(dt / speed);
                if now > due + period * CATCH_UP_TICKS {
                    // Far behind: start a new paced stretch rather than
                    // send a burst (bursts spike the firmware's clock).
                    self.pace_start = Some((now, self.stats.ticks));
                    Some(now + period)
                } else {
                    // Never closer than half a period to the last packet.
                    Some(due.max(now + period / 2))
                }
            }
            _ => None,
        };
        let wait = match deadline {
            Some(d) => d.saturating_duration_since(now),
            None => self.options.answer_timeout,
        };
        let got = self.firmware.actuators(wait).map_err(wrap)?;
        if let Some(a) = got {
            // The freshest commands the firmware has sent, answer or not.
            self.commands = a.motors;
        }
        match got.filter(|a: &Actuators| a.fresh) {
            Some(_) => {
                let answered_at = Instant::now();
                self.last_answer = Some(answered_at);
                self.stats.fresh += 1;
                self.answer_sum += answered_at.duration_since(now).as_secs_f64();
                self.stats.mean_answer_s = self.answer_sum / self.stats.fresh as f64;
            }
            None => {
                self.stats.stale += 1;
                if self.last_answer.unwrap_or(first).elapsed() > self.options.answer_timeout {
                    return Err(BridgeError::NoAnswer {
                        firmware: name,
                        after: self.options.answer_timeout,
                        time: t,
                    });
                }
            }
        }
        if let Some(d) = deadline {
            let left = d.saturating_duration_since(Instant::now());
            if !left.is_zero() {
                std::thread::sleep(left);
            }
        }
        let inputs = self.esc.inputs(&self.commands);
        self.physics.step(&inputs);
        self.stats.ticks += 1;
        self.stats.wall_s = first.elapsed().as_secs_f64();
        Ok(())
    }
}
