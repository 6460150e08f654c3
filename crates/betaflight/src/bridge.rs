//! The bridge: a firmware flying a vehicle of quatcopter's world, as the
//! world's pilot outside ([`quatcopter_world::OutsidePilot`]). There is no
//! second clock and no second physics loop: the world ticks, paced by its
//! own [`Pacer`](quatcopter_world::Pacer) (on the engine's thread, or a
//! front end's loop through [`quatcopter_world::fly_tick`]), and before
//! each tick the bridge
//!
//! 1. sends the vehicle's state as the firmware senses it (the true state
//!    and the specific force, [`Sensed`]) and the pilot's RC channels;
//! 2. takes the firmware's actuator commands: in real time the freshest
//!    that arrived by the tick's end; as fast as possible and in lockstep,
//!    the answer to this state (waited for, bounded by
//!    [`BridgeOptions::answer_timeout`]), so every tick is flown with
//!    commands computed from the state before it;
//! 3. maps them through the ESC model to the vehicle's motor inputs
//!    ([`quatcopter_world::World::set_motor_inputs`]).
//!
//! It never sends a state sooner than half the usual gap after the last
//! one: a late, doubled answer, or a world catching up after a stall,
//! would otherwise send two back to back, and two packets close together
//! make Betaflight's clock rate spike (below). A
//! [`FirmwareClock::Lockstep`] firmware is always waited for.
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

use nalgebra::{Vector3, Vector4};
use quatcopter_world::{
    Command, CommandError, OutsidePilot, OutsideView, PilotError, Reply, World,
};
use thiserror::Error;

use crate::adapter::{Actuators, AdapterError, FirmwareAdapter, FirmwareClock};
use crate::esc::Esc;
use crate::rc::RcChannels;
use crate::sensing::Sensed;
use crate::wire::RC_CHANNELS;

/// Bridge settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeOptions {
    /// The world's vehicle the firmware flies (0: the first).
    pub vehicle: usize,
    /// Wall time without any answer after which the firmware is taken as
    /// gone ([`BridgeError::NoAnswer`]).
    pub answer_timeout: Duration,
}

impl Default for BridgeOptions {
    /// The first vehicle; 2 s without an answer is an error.
    fn default() -> Self {
        Self {
            vehicle: 0,
            answer_timeout: Duration::from_secs(2),
        }
    }
}

/// What can stop the bridge.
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
    /// The world refused the motor inputs (the vehicle is not flown from
    /// outside, or is not there).
    #[error("the world's vehicle {vehicle}: {source}")]
    World {
        /// Its index.
        vehicle: usize,
        /// The world's refusal.
        source: CommandError,
    },
}

/// How the two clocks kept together, as the bridge saw them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SyncStats {
    /// Ticks flown.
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

/// A firmware flying a vehicle of the world (module docs).
#[derive(Debug)]
pub struct Bridge<F> {
    firmware: F,
    esc: Esc,
    options: BridgeOptions,
    rc: RcChannels,
    commands: Vector4<f64>,
    /// The vehicle's velocity at a tick, for the accelerometer.
    last_velocity: Option<(u64, Vector3<f64>)>,
    acceleration_i: Vector3<f64>,
    mean_gap: Option<f64>,
    last_answer: Option<Instant>,
    first: Option<Instant>,
    last_send: Option<Instant>,
    answer_sum: f64,
    stats: SyncStats,
}

impl<F: FirmwareAdapter> Bridge<F> {
    /// `firmware` flying the world's vehicle `options.vehicle` through
    /// `esc`, RC at rest (sticks centred, throttle low, switches off).
    #[must_use]
    pub fn new(firmware: F, esc: Esc, options: BridgeOptions) -> Self {
        Self {
            firmware,
            esc,
            options,
            rc: RcChannels::default(),
            commands: Vector4::zeros(),
            last_velocity: None,
            acceleration_i: Vector3::zeros(),
            mean_gap: None,
            last_answer: None,
            first: None,
            last_send: None,
            answer_sum: 0.0,
            stats: SyncStats::default(),
        }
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

    /// What the firmware senses of the world's vehicle now: the true state
    /// and the specific force `f = R(q)ᵀ (a + g e_z)`, with the
    /// acceleration `a` the change of velocity over the last tick divided
    /// by `dt` (a backward difference: it lags the true acceleration by
    /// half a tick); at rest (`a = 0`) before the first tick and after a
    /// reset.
    #[must_use]
    pub fn sensed(&mut self, world: &World) -> Sensed {
        let i = self.options.vehicle;
        let s = world.state(i);
        let tick = world.tick_count();
        self.acceleration_i = match self.last_velocity {
            Some((t, v)) if t + 1 == tick => (s.velocity_i - v) / world.dt(),
            Some((t, _)) if t == tick => self.acceleration_i,
            _ => Vector3::zeros(),
        };
        self.last_velocity = Some((tick, s.velocity_i));
        let gravity = world
            .vehicle(i)
            .scenario()
            .simulation()
            .environment()
            .gravity();
        let f_i = self.acceleration_i + Vector3::new(0.0, 0.0, gravity);
        Sensed {
            position_i: s.position_i,
            velocity_i: s.velocity_i,
            attitude_ib: s.attitude_ib,
            rates_b: s.rates_b,
            specific_force_b: s.attitude_ib.inverse_transform_vector(&f_i),
        }
    }

    /// The bridge's turn before a tick of `world` (module docs); `until`:
    /// the tick's end in real time, `None` to wait for the answer.
    ///
    /// # Errors
    /// [`BridgeError::Adapter`]; [`BridgeError::NoAnswer`] when the
    /// firmware has not answered for the answer timeout;
    /// [`BridgeError::World`].
    pub fn step(&mut self, world: &mut World, until: Option<Instant>) -> Result<(), BridgeError> {
        let name = self.firmware.name();
        let wrap = |source| BridgeError::Adapter {
            firmware: name,
            source,
        };
        let t = world.time();
        let sensed = self.sensed(world);
        let mut now = Instant::now();
        if let (Some(prev), Some(mean)) = (self.last_send, self.mean_gap) {
            // Never closer than half the usual gap to the last packet: a
            // burst would make the firmware's clock rate spike.
            let earliest = prev + Duration::from_secs_f64(0.5 * mean);
            if earliest > now {
                std::thread::sleep(earliest - now);
                now = Instant::now();
            }
        }
        let first = *self.first.get_or_insert(now);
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
        self.firmware.send_state(t, &sensed).map_err(wrap)?;
        self.firmware.send_rc(t, &self.rc).map_err(wrap)?;
        let until = until.filter(|_| self.firmware.clock() == FirmwareClock::FollowsTimestamps);
        let wait = match until {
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
        let inputs = self.esc.inputs(&self.commands);
        world
            .set_motor_inputs(self.options.vehicle, inputs.into())
            .map_err(|source| BridgeError::World {
                vehicle: self.options.vehicle,
                source,
            })?;
        self.stats.ticks += 1;
        self.stats.wall_s = first.elapsed().as_secs_f64();
        Ok(())
    }

    /// RC channels from a front end (the JSON API's `rc_channels`): up to
    /// 16, each 0 (no pulse) or 800–2200 µs; the rest stay as they were.
    ///
    /// # Errors
    /// Too many channels, or one out of range (`channels[i]`).
    pub fn set_channels(&mut self, channels: &[u16]) -> Result<(), CommandError> {
        const C: &str = "rc_channels";
        if channels.len() > RC_CHANNELS {
            return Err(CommandError::new(
                C,
                "channels",
                format!("at most {RC_CHANNELS} channels, got {}", channels.len()),
            ));
        }
        if let Some((i, v)) = channels
            .iter()
            .enumerate()
            .find(|(_, v)| **v != 0 && !(800..=2200).contains(*v))
        {
            return Err(CommandError::new(
                C,
                format!("channels[{i}]"),
                format!("must be 0 (no pulse) or in [800, 2200] µs, got {v}"),
            ));
        }
        let mut all = self.rc.channels();
        all[..channels.len()].copy_from_slice(channels);
        self.rc = RcChannels::from_raw(all);
        Ok(())
    }

    /// What watchers see of the firmware without asking it (no MSP): its
    /// name, the RC sent, the outputs flown, its clock's estimated error.
    #[must_use]
    pub fn view(&self) -> OutsideView {
        OutsideView {
            pilot: self.firmware.name().to_owned(),
            outputs: self.commands.into(),
            rc: self.rc.channels().to_vec(),
            clock_error: self.firmware.clock_error(),
            ..OutsideView::default()
        }
    }
}

impl<F: FirmwareAdapter + Send> OutsidePilot for Bridge<F> {
    fn before_tick(&mut self, world: &mut World, until: Option<Instant>) -> Result<(), PilotError> {
        Ok(self.step(world, until)?)
    }

    fn command(
        &mut self,
        vehicle: usize,
        command: &Command,
    ) -> Option<Result<Reply, CommandError>> {
        if vehicle != self.options.vehicle {
            return None;
        }
        match command {
            Command::RcChannels { channels } => {
                Some(self.set_channels(channels).map(|()| Reply::Ok))
            }
            Command::Reset => {
                // The world starts again at rest: so do the sticks.
                self.rc = RcChannels::default();
                self.last_velocity = None;
                None
            }
            _ => None,
        }
    }

    fn view(&self) -> Option<OutsideView> {
        Some(Bridge::view(self))
    }
}
