//! The world, stepped by its caller: its vehicles ([`Craft`]s: a list, one
//! today), each flown by quatcopter's autopilot or from outside, the air
//! they fly in (`weather.rs`) and the tick. No threads and no clock:
//! [`crate::Engine`] paces it, and a front end with its own loop (tests,
//! lockstep clients, a firmware bridge) steps it directly, pacing it with a
//! [`crate::Pacer`] if it wants. The same commands at the same ticks give
//! the same flight, bit for bit.

use std::sync::Arc;

use quatcopter_core::dynamics::State;
use quatcopter_core::sim::{Readings, Run};
use quatcopter_scenario::Scenario;

use crate::autopilot::FlightMode;
use crate::command::{Command, Reply, VehicleKey};
use crate::craft::{Craft, Startup};
use crate::error::CommandError;
use crate::pacing::Pacing;
use crate::recording::DEFAULT_CAPACITY;
use crate::snapshot::{Snapshot, VehicleEntry, controller_name, pilot_view, recording_view, views};
use crate::start::{DEFAULT_VEHICLE_NAME, default_vehicle};
use crate::weather::Weather;

/// The world.
#[derive(Debug, Clone)]
pub struct World {
    crafts: Vec<Craft>,
    weather: Weather,
    tick: u64,
    generation: u64,
}

impl World {
    /// One vehicle flying `scenario` (named `name`, as is the vehicle) from
    /// its initial state, armed as the scenario says, open-ended, recording
    /// at most [`DEFAULT_CAPACITY`] samples.
    #[must_use]
    pub fn new(name: &str, scenario: Scenario) -> Self {
        Self::with_capacity(name, scenario, DEFAULT_CAPACITY)
    }

    /// As [`World::new`], keeping at most `capacity` samples (at least 2).
    #[must_use]
    pub fn with_capacity(name: &str, scenario: Scenario, capacity: usize) -> Self {
        Self::starting(name, scenario, Startup::Armed, capacity)
    }

    /// One vehicle flying `scenario`, started as `start`.
    #[must_use]
    pub fn starting(name: &str, scenario: Scenario, start: Startup, capacity: usize) -> Self {
        let weather = Weather::of(&scenario);
        let craft = Craft::new(name, name, Arc::new(scenario), start, capacity);
        Self {
            crafts: vec![craft],
            weather,
            tick: 0,
            generation: 1,
        }
    }

    /// The vehicle a MAVLink front end flies when no scenario is named
    /// (`vehicle.toml`, [`crate::start`]): PX4 SIH's generic quad at rest
    /// on the ground at home, disarmed, its cascade with PX4's
    /// position-control limits.
    #[must_use]
    pub fn default_vehicle() -> Self {
        Self::starting(
            DEFAULT_VEHICLE_NAME,
            default_vehicle(),
            Startup::Disarmed,
            DEFAULT_CAPACITY,
        )
    }

    /// The same world, its first vehicle starting (and starting again
    /// after a reset) disarmed: at rest on the ground it waits to be armed.
    #[must_use]
    pub fn disarmed(self) -> Self {
        self.restart_first_as(Startup::Disarmed)
    }

    /// The same world, its first vehicle flown from outside
    /// ([`World::set_motor_inputs`]), its inputs 0 until set.
    #[must_use]
    pub fn flown_from_outside(self) -> Self {
        self.restart_first_as(Startup::Outside)
    }

    fn restart_first_as(mut self, start: Startup) -> Self {
        let c = &self.crafts[0];
        self.crafts[0] = Craft::new(
            c.name(),
            c.scenario_name(),
            Arc::clone(c.scenario()),
            start,
            c.recorder().capacity(),
        );
        self
    }

    /// Adds a vehicle flying `scenario` (named `name`), started as `start`,
    /// at the world's tick; returns its index.
    ///
    /// # Errors
    /// A name another vehicle has, a scenario of another physics step, or
    /// a world that has already ticked (vehicles join at the start).
    pub fn add_vehicle(
        &mut self,
        name: &str,
        scenario: Scenario,
        start: Startup,
    ) -> Result<usize, CommandError> {
        const C: &str = "add_vehicle";
        if self.crafts.iter().any(|c| c.name() == name) {
            return Err(CommandError::new(
                C,
                "name",
                format!("`{name}` is taken: vehicle names are unique"),
            ));
        }
        let dt = self.dt();
        let theirs = scenario.simulation().clock().dt();
        if theirs.to_bits() != dt.to_bits() {
            return Err(CommandError::new(
                C,
                "scenario",
                format!("steps at dt = {theirs} s; the world steps at {dt} s"),
            ));
        }
        if self.tick != 0 {
            return Err(CommandError::refused(
                C,
                "vehicles join a world at its start (reset it first)",
            ));
        }
        let capacity = self.crafts[0].recorder().capacity();
        self.crafts
            .push(Craft::new(name, name, Arc::new(scenario), start, capacity));
        Ok(self.crafts.len() - 1)
    }

    /// The vehicles, in order.
    #[must_use]
    pub fn vehicles(&self) -> &[Craft] {
        &self.crafts
    }

    /// The index of the vehicle `key` names.
    ///
    /// # Errors
    /// No such vehicle (`vehicle`, listing those there are).
    pub fn find(&self, key: &VehicleKey) -> Result<usize, CommandError> {
        let found = match key {
            VehicleKey::Index(i) => (*i < self.crafts.len()).then_some(*i),
            VehicleKey::Name(n) => self.crafts.iter().position(|c| c.name() == n),
        };
        found.ok_or_else(|| {
            CommandError::new(
                "",
                "vehicle",
                format!(
                    "no vehicle {key:?}; the world has {}: {}",
                    self.crafts.len(),
                    self.crafts
                        .iter()
                        .enumerate()
                        .map(|(i, c)| format!("{i} `{}`", c.name()))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// Vehicle `i` (0: the first).
    ///
    /// # Panics
    /// `i` past the last vehicle ([`World::find`] checks a key).
    #[must_use]
    pub fn vehicle(&self, i: usize) -> &Craft {
        &self.crafts[i]
    }

    /// The first vehicle's scenario name.
    #[must_use]
    pub fn name(&self) -> &str {
        self.crafts[0].scenario_name()
    }

    /// The first vehicle's scenario.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        self.crafts[0].scenario()
    }

    /// The first vehicle's run.
    #[must_use]
    pub fn run(&self) -> &Run {
        self.crafts[0].run()
    }

    /// The first vehicle's flight mode ([`FlightMode::Outside`] when flown
    /// from outside).
    #[must_use]
    pub fn mode(&self) -> &FlightMode {
        self.crafts[0].mode()
    }

    /// Vehicle `i`'s true state.
    #[must_use]
    pub fn state(&self, i: usize) -> &State {
        self.crafts[i].state()
    }

    /// Vehicle `i`'s sensor readings, when its scenario has `[sensors]`.
    #[must_use]
    pub fn readings(&self, i: usize) -> Option<&Readings> {
        self.crafts[i].readings()
    }

    /// The physics step, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.crafts[0].scenario().simulation().clock().dt()
    }

    /// Ticks run since the last reset.
    #[must_use]
    pub fn tick_count(&self) -> u64 {
        self.tick
    }

    /// The simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.crafts[0]
            .scenario()
            .simulation()
            .clock()
            .time(self.tick)
    }

    /// Counts resets and loads.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Whether every vehicle's run has ended (the world then stands).
    #[must_use]
    pub fn has_ended(&self) -> bool {
        self.crafts.iter().all(|c| c.run().has_ended())
    }

    /// One physics tick of every vehicle (each autopilot moves on first).
    /// Returns whether the world goes on (false once every run has ended:
    /// diverged, crashed, non-finite).
    pub fn tick(&mut self) -> bool {
        let mut advanced = false;
        for c in &mut self.crafts {
            advanced |= c.tick();
        }
        if advanced {
            self.tick += 1;
        }
        !self.has_ended()
    }

    /// Sets vehicle `i`'s motor inputs `U1..U4` (normalised voltages, each
    /// in [0, 1]), flown from the next tick on and held until the next.
    ///
    /// # Errors
    /// An input out of range, or a vehicle the autopilot flies.
    pub fn set_motor_inputs(&mut self, i: usize, inputs: [f64; 4]) -> Result<(), CommandError> {
        self.crafts[i].set_motor_inputs(inputs)
    }

    /// Starts the world again (every vehicle from its start; the
    /// recordings cleared).
    pub fn reset(&mut self) {
        self.crafts = self.crafts.iter().map(Craft::restarted).collect();
        self.weather = Weather::of(self.crafts[0].scenario());
        self.tick = 0;
        self.generation += 1;
    }

    /// Does what `command` asks of the first vehicle (or of the world),
    /// from the next tick on.
    ///
    /// # Errors
    /// What is wrong with the command; nothing changes then.
    pub fn apply(&mut self, command: Command) -> Result<Reply, CommandError> {
        self.apply_to(0, command)
    }

    /// Does what `command` asks of vehicle `i` (or of the world), from the
    /// next tick on. Clock commands (play, pause, step, speed, fastest,
    /// lockstep) are the engine's and are refused here.
    ///
    /// # Errors
    /// What is wrong with the command; nothing changes then.
    pub fn apply_to(&mut self, i: usize, command: Command) -> Result<Reply, CommandError> {
        let name = command.name();
        if i >= self.crafts.len() {
            return Err(CommandError::new(
                name,
                "vehicle",
                format!("no vehicle {i}: the world has {}", self.crafts.len()),
            ));
        }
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
                let c = &self.crafts[i];
                self.crafts[i] = Craft::new(
                    c.name(),
                    &loaded.name,
                    Arc::new(loaded.scenario),
                    Startup::Armed,
                    c.recorder().capacity(),
                );
                self.reset();
                Ok(Reply::Ok)
            }
            Command::Wind {
                enabled,
                mean,
                turbulence,
            } => {
                if self.has_ended() {
                    return Err(CommandError::ended(name));
                }
                let weather = self.weather.with_wind(enabled, mean, turbulence)?;
                self.set_weather(weather, name)?;
                Ok(Reply::Ok)
            }
            Command::Gust {
                amplitude,
                duration,
            } => {
                if self.has_ended() {
                    return Err(CommandError::ended(name));
                }
                let weather = self.weather.with_gust(self.time(), amplitude, duration)?;
                self.set_weather(weather, name)?;
                Ok(Reply::Ok)
            }
            other => self.crafts[i].apply(other),
        }
    }

    /// Flies every vehicle in `weather` from the next tick on.
    fn set_weather(&mut self, weather: Weather, command: &str) -> Result<(), CommandError> {
        let configs = self
            .crafts
            .iter()
            .map(|c| weather.config(c.scenario(), command))
            .collect::<Result<Vec<_>, _>>()?;
        for (c, config) in self.crafts.iter_mut().zip(configs) {
            c.run_mut().set_wind(config);
        }
        self.weather = weather;
        Ok(())
    }

    /// The world now, as watchers see it: its clock, and the first vehicle
    /// (the JSON API's fields) with the list of every vehicle.
    #[must_use]
    pub fn snapshot(
        &self,
        version: u64,
        pacing: Pacing,
        running: bool,
        real_time_factor: Option<f64>,
    ) -> Snapshot {
        self.snapshot_of(0, version, pacing, running, real_time_factor)
    }

    /// As [`World::snapshot`], of vehicle `i`.
    #[must_use]
    pub fn snapshot_of(
        &self,
        i: usize,
        version: u64,
        pacing: Pacing,
        running: bool,
        real_time_factor: Option<f64>,
    ) -> Snapshot {
        let craft = &self.crafts[i];
        let (vehicle, reference, wind_i, status) = views(craft.run());
        Snapshot {
            version,
            session: self.generation,
            scenario: craft.scenario_name().to_owned(),
            tick: self.tick,
            time: self.time(),
            dt: self.dt(),
            pacing,
            running,
            real_time_factor,
            status,
            mode: craft.mode().clone(),
            controller: controller_name(craft.run()),
            flight: pilot_view(craft),
            vehicle,
            reference,
            wind_i,
            recording: recording_view(craft),
            vehicles: self
                .crafts
                .iter()
                .map(|c| VehicleEntry {
                    name: c.name().to_owned(),
                    pilot: c.pilot(),
                })
                .collect(),
        }
    }
}
