//! One live flight, stepped by its caller: the scenario's [`Run`], the
//! [`Autopilot`] that steers it, the world's live settings and the
//! recording. No threads and no clock: [`crate::Engine`] paces it; tests
//! and lockstep clients may drive it directly. The same commands at the
//! same ticks give the same flight, bit for bit.

use std::sync::Arc;

use nalgebra::{Vector3, Vector4};
use quatcopter_core::environment::wind::{
    DrydenAltitude, DrydenConfig, Gust, GustShape, WindConfig,
};
use quatcopter_core::environment::{Disturbance, DisturbanceFrame, DisturbanceKind};
use quatcopter_core::sim::Run;
use quatcopter_scenario::Scenario;

use crate::autopilot::{Autopilot, Mode};
use crate::command::{
    Command, CommandError, MAX_PULSE, MAX_PUSH, MAX_TURBULENCE, MAX_WIND, Pacing, PushFrame,
    PushKind, Reply, check_range, check_vector,
};
use crate::params;
use crate::recording::{DEFAULT_CAPACITY, Recorder};
use crate::settings::FlightSettings;
use crate::snapshot::{RecordingView, Snapshot, views};

/// The wind as a client last set it.
#[derive(Debug, Clone, PartialEq)]
struct WindSettings {
    enabled: bool,
    mean_i: Vector3<f64>,
    /// Dryden `W20`, m/s (0: none).
    turbulence: f64,
    /// The scenario's gusts (no end: kept) and those added live (with the
    /// time they are over: dropped after).
    gusts: Vec<(Option<f64>, Gust)>,
}

impl WindSettings {
    fn of(scenario: &Scenario) -> Self {
        match scenario.simulation().environment().wind() {
            None => Self {
                enabled: false,
                mean_i: Vector3::zeros(),
                turbulence: 0.0,
                gusts: Vec::new(),
            },
            Some(w) => Self {
                enabled: true,
                mean_i: *w.constant_i(),
                turbulence: w.dryden().map_or(0.0, DrydenConfig::wind_speed_6m),
                gusts: w.gusts().iter().map(|g| (None, *g)).collect(),
            },
        }
    }
}

/// A live flight.
#[derive(Debug, Clone)]
pub struct Session {
    name: String,
    scenario: Arc<Scenario>,
    run: Run,
    autopilot: Autopilot,
    recorder: Recorder,
    wind: WindSettings,
    generation: u64,
    /// The rotors' health as clients set it (the run gets it × armed).
    health: Vector4<f64>,
    /// Whether the run's rotors get `health` (armed) or nothing.
    powered: bool,
    /// Starts (and restarts) disarmed, idle on the ground.
    start_disarmed: bool,
}

impl Session {
    /// Flies `scenario` (named `name`) from its initial state, open-ended,
    /// recording at most [`DEFAULT_CAPACITY`] samples.
    #[must_use]
    pub fn new(name: &str, scenario: Scenario) -> Self {
        Self::with_capacity(name, scenario, DEFAULT_CAPACITY)
    }

    /// As [`Session::new`], keeping at most `capacity` samples (at least 2).
    #[must_use]
    pub fn with_capacity(name: &str, scenario: Scenario, capacity: usize) -> Self {
        let scenario = Arc::new(scenario);
        let mut run = scenario.simulation().start(scenario.initial());
        run.set_end(None);
        Self {
            name: name.to_owned(),
            autopilot: Autopilot::new(scenario.simulation().trajectory().clone()),
            recorder: Recorder::new(name.to_owned(), Arc::clone(&scenario), capacity),
            wind: WindSettings::of(&scenario),
            scenario,
            run,
            generation: 1,
            health: Vector4::repeat(1.0),
            powered: true,
            start_disarmed: false,
        }
    }

    /// The same session, starting (and starting again after a reset)
    /// disarmed: a vehicle at rest on the ground waits to be armed
    /// (MAVLink's default vehicle).
    #[must_use]
    pub fn disarmed(mut self) -> Self {
        self.start_disarmed = true;
        // Disarming may be refused only in the air, which `force` allows.
        let _ = self.autopilot.disarm(&mut self.run, true);
        self.power();
        self
    }

    /// Gives the run the rotors' health when armed, nothing when not.
    fn power(&mut self) {
        let armed = self.autopilot.armed();
        if armed != self.powered {
            let h = if armed { self.health } else { Vector4::zeros() };
            // Entries in [0, 1]: never refused.
            let _ = self.run.set_rotor_health(h);
            self.powered = armed;
        }
    }

    /// Starts the scenario again (the recording too).
    pub fn reset(&mut self) {
        let scenario = Arc::clone(&self.scenario);
        let generation = self.generation + 1;
        let mut fresh = Self::with_capacity(
            &self.name,
            Arc::unwrap_or_clone(scenario),
            self.recorder.capacity(),
        );
        if self.start_disarmed {
            fresh = fresh.disarmed();
        }
        fresh.generation = generation;
        *self = fresh;
    }

    /// The scenario's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The scenario flown.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The run.
    #[must_use]
    pub fn run(&self) -> &Run {
        &self.run
    }

    /// The autopilot's mode.
    #[must_use]
    pub fn mode(&self) -> &Mode {
        self.autopilot.mode()
    }

    /// Counts resets and loads.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// One physics tick (the autopilot moves on first). Returns whether the
    /// run goes on (false once it ended: diverged, crashed, non-finite).
    pub fn tick(&mut self) -> bool {
        if self.run.has_ended() {
            return false;
        }
        self.autopilot.update(&mut self.run);
        self.power();
        let recorder = &mut self.recorder;
        self.run
            .step(&mut |s: &quatcopter_core::sim::Sample<'_>| recorder.push(s));
        !self.run.has_ended()
    }

    /// Does what `command` asks, from the next tick on. Clock commands
    /// (play, pause, step, speed, fastest, lockstep) are the engine's and
    /// are refused here.
    ///
    /// # Errors
    /// What is wrong with the command; nothing changes then.
    pub fn apply(&mut self, command: Command) -> Result<Reply, CommandError> {
        let name = command.name();
        let ended = || {
            CommandError::refused(
                name,
                "the run has ended (see the status); reset to fly again",
            )
        };
        let flying = !self.run.has_ended();
        match command {
            Command::Play
            | Command::Pause
            | Command::Step { .. }
            | Command::Speed { .. }
            | Command::Fastest
            | Command::Lockstep => Err(CommandError::refused(
                name,
                "is a clock command: the engine runs it",
            )),
            Command::Reset => {
                self.reset();
                Ok(Reply::Ok)
            }
            Command::Load(loaded) => {
                let capacity = self.recorder.capacity();
                let generation = self.generation + 1;
                *self = Self::with_capacity(&loaded.name, loaded.scenario, capacity);
                self.generation = generation;
                Ok(Reply::Ok)
            }
            Command::Recording => Ok(Reply::Recording(Box::new(
                self.recorder.recording().clone(),
            ))),
            Command::Parameters => {
                let mut parameters = params::parameters(&self.run);
                parameters.extend(self.autopilot.settings().parameters());
                Ok(Reply::Parameters { parameters })
            }
            Command::SetParameter { name, value } if FlightSettings::has(&name) => {
                Ok(Reply::Parameters {
                    parameters: vec![self.autopilot.settings_mut().set(&name, &value)?],
                })
            }
            Command::SetParameter { name, value } => Ok(Reply::Parameters {
                parameters: params::set_parameter(&mut self.run, &name, &value)?,
            }),
            Command::Mission { items } => {
                self.autopilot.set_mission(&mut self.run, items)?;
                Ok(Reply::Ok)
            }
            Command::SetMissionCurrent { index } => {
                self.autopilot.set_mission_current(&mut self.run, index)?;
                Ok(Reply::Ok)
            }
            _ if !flying => Err(ended()),
            Command::GoTo { .. } | Command::Velocity { .. } | Command::Loop | Command::Scenario
                if !self.autopilot.armed() =>
            {
                Err(CommandError::refused(
                    name,
                    "the vehicle is disarmed: arm it first",
                ))
            }
            Command::Arm => {
                self.autopilot.arm(&mut self.run)?;
                self.power();
                Ok(Reply::Ok)
            }
            Command::Disarm { force } => {
                self.autopilot.disarm(&mut self.run, force)?;
                self.power();
                Ok(Reply::Ok)
            }
            Command::Takeoff { altitude } => {
                self.autopilot.takeoff(&mut self.run, altitude)?;
                Ok(Reply::Ok)
            }
            Command::Land { position } => {
                self.autopilot.land(&mut self.run, position)?;
                Ok(Reply::Ok)
            }
            Command::ReturnToLaunch => {
                self.autopilot.return_to_launch(&mut self.run)?;
                Ok(Reply::Ok)
            }
            Command::StartMission => {
                self.autopilot.start_mission(&mut self.run)?;
                Ok(Reply::Ok)
            }
            Command::Setpoint { setpoint, timeout } => {
                self.autopilot.setpoint(&mut self.run, setpoint, timeout)?;
                Ok(Reply::Ok)
            }
            Command::Hold => {
                self.autopilot.hold(&mut self.run);
                Ok(Reply::Ok)
            }
            Command::Scenario => {
                self.autopilot.scenario(&mut self.run);
                Ok(Reply::Ok)
            }
            Command::GoTo {
                position,
                yaw,
                speed,
            } => {
                self.autopilot.go_to(&mut self.run, position, yaw, speed)?;
                Ok(Reply::Ok)
            }
            Command::Velocity {
                velocity,
                frame,
                yaw_rate,
                timeout,
            } => {
                self.autopilot
                    .velocity(&mut self.run, velocity, frame, yaw_rate, timeout)?;
                Ok(Reply::Ok)
            }
            Command::Loop => {
                self.autopilot.start_loop(&mut self.run)?;
                Ok(Reply::Ok)
            }
            Command::Wind {
                enabled,
                mean,
                turbulence,
            } => {
                let mean_i = check_vector(name, "mean", mean, MAX_WIND)?;
                let turbulence = check_range(name, "turbulence", turbulence, 0.0, MAX_TURBULENCE)?;
                let mut wind = self.wind.clone();
                wind.enabled = enabled;
                wind.mean_i = mean_i;
                wind.turbulence = turbulence;
                self.set_wind(wind, name)?;
                Ok(Reply::Ok)
            }
            Command::Gust {
                amplitude,
                duration,
            } => {
                let amplitude = check_vector(name, "amplitude", amplitude, MAX_WIND)?;
                let duration = positive_pulse(name, duration)?;
                let now = self.run.time();
                let gust = Gust::new(now, duration, amplitude, GustShape::Pulse)
                    .map_err(|e| CommandError::new(name, e.field, e.reason))?;
                let mut wind = self.wind.clone();
                wind.gusts.retain(|(end, _)| end.is_none_or(|e| e >= now));
                wind.gusts.push((Some(now + duration), gust));
                self.set_wind(wind, name)?;
                Ok(Reply::Ok)
            }
            Command::Push {
                kind,
                frame,
                value,
                duration,
            } => {
                let (limit, kind) = match kind {
                    PushKind::Force => (MAX_PUSH.0, DisturbanceKind::Force),
                    PushKind::Torque => (MAX_PUSH.1, DisturbanceKind::Torque),
                };
                let value = check_vector(name, "value", value, limit)?;
                let duration = positive_pulse(name, duration)?;
                let frame = match frame {
                    PushFrame::Inertial => DisturbanceFrame::Inertial,
                    PushFrame::Body => DisturbanceFrame::Body,
                };
                let d = Disturbance::new(kind, frame, self.run.time(), Some(duration), value)
                    .map_err(|e| CommandError::new(name, e.field, e.reason))?;
                self.run.add_disturbance(d);
                Ok(Reply::Ok)
            }
            Command::RotorHealth { rotor, health } => {
                if !(1..=4).contains(&rotor) {
                    return Err(CommandError::new(
                        name,
                        "rotor",
                        format!("must be 1, 2, 3 or 4, got {rotor}"),
                    ));
                }
                let health = check_range(name, "health", health, 0.0, 1.0)?;
                let mut h = self.health;
                h[usize::from(rotor - 1)] = health;
                if self.powered {
                    self.run
                        .set_rotor_health(h)
                        .map_err(|e| CommandError::new(name, "health", e.reason))?;
                }
                self.health = h;
                Ok(Reply::Ok)
            }
        }
    }

    /// Applies wind settings: calm when disabled (a gust still blows).
    fn set_wind(&mut self, wind: WindSettings, command: &str) -> Result<(), CommandError> {
        let scenario_dryden = self
            .scenario
            .simulation()
            .environment()
            .wind()
            .and_then(|w| w.dryden().copied());
        let dryden = if wind.enabled && wind.turbulence > 0.0 {
            let horizontal = wind.mean_i.xy();
            let (altitude, direction, speed) = match scenario_dryden {
                Some(d) => (d.altitude(), d.direction(), d.advection_speed()),
                None => (
                    DrydenAltitude::Vehicle,
                    if horizontal.norm() > 0.0 {
                        horizontal.y.atan2(horizontal.x)
                    } else {
                        0.0
                    },
                    wind.mean_i.norm().max(wind.turbulence).max(1.0),
                ),
            };
            Some(
                DrydenConfig::new(
                    wind.turbulence,
                    altitude,
                    direction,
                    speed,
                    self.scenario.seed(),
                )
                .map_err(|e| CommandError::new(command, "turbulence", e.reason))?,
            )
        } else {
            None
        };
        let mean = if wind.enabled {
            wind.mean_i
        } else {
            Vector3::zeros()
        };
        let config = if wind.enabled || !wind.gusts.is_empty() {
            Some(
                WindConfig::new(mean, wind.gusts.iter().map(|(_, g)| *g).collect(), dryden)
                    .map_err(|e| CommandError::new(command, "mean", e.reason))?,
            )
        } else {
            None
        };
        self.run.set_wind(config);
        self.wind = wind;
        Ok(())
    }

    /// The session now, as watchers see it.
    #[must_use]
    pub fn snapshot(
        &self,
        version: u64,
        pacing: Pacing,
        running: bool,
        real_time_factor: Option<f64>,
    ) -> Snapshot {
        let (vehicle, reference, wind_i, status) = views(&self.run);
        let recording = self.recorder.recording();
        Snapshot {
            version,
            session: self.generation,
            scenario: self.name.clone(),
            tick: self.run.tick(),
            time: self.run.time(),
            dt: self.scenario.simulation().clock().dt(),
            pacing,
            running,
            real_time_factor,
            status,
            mode: self.autopilot.mode().clone(),
            controller: match self.run.simulation().controller() {
                quatcopter_core::sim::Controller::Preset(_) => "cascade",
                quatcopter_core::sim::Controller::Scheme(_) => "scheme",
            },
            flight: self.autopilot.flight_view(&self.run),
            vehicle,
            reference,
            wind_i,
            recording: RecordingView {
                samples: recording.samples.len(),
                capacity: self.recorder.capacity(),
                stride: recording.stride,
            },
        }
    }
}

fn positive_pulse(command: &str, duration: f64) -> Result<f64, CommandError> {
    if duration.is_finite() && duration > 0.0 && duration <= MAX_PULSE {
        Ok(duration)
    } else {
        Err(CommandError::new(
            command,
            "duration",
            format!("must be a number in (0, {MAX_PULSE}] s, got {duration}"),
        ))
    }
}
