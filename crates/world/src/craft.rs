//! One vehicle of the world ([`Craft`]): its name, its scenario's
//! [`Run`], who flies it ([`FlownBy`]: quatcopter's autopilot, or motor
//! inputs set from outside each tick), its rotors' health and power, and
//! the recording of what it flew. The world steps every craft each tick and
//! hands each its commands.

use std::sync::Arc;

use nalgebra::{Vector3, Vector4};
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::{Disturbance, DisturbanceFrame, DisturbanceKind};
use quatcopter_core::sim::{Readings, Run, Sample};
use quatcopter_scenario::Scenario;

use crate::autopilot::{Autopilot, FlightMode};
use crate::command::{Command, PushFrame, PushKind, Reply};
use crate::error::{CommandError, MAX_PULSE, MAX_PUSH, check_positive, check_range, check_vector};
use crate::params;
use crate::recording::Recorder;

/// Who flies a vehicle.
#[derive(Debug, Clone)]
pub enum FlownBy {
    /// Quatcopter's autopilot: the cascade (or the scenario's scheme)
    /// steered by flight modes, missions and offboard setpoints.
    Autopilot(Box<Autopilot>),
    /// A front end outside (a Python policy, a flight firmware in the
    /// loop): it sets the motor inputs `U1..U4` (normalised voltages, each
    /// in [0, 1]) each tick ([`crate::World::set_motor_inputs`]); they are
    /// held until it sets others.
    Outside {
        /// The inputs flown now.
        inputs: [f64; 4],
    },
}

/// Which pilot a vehicle has, as snapshots name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PilotKind {
    /// [`FlownBy::Autopilot`].
    Autopilot,
    /// [`FlownBy::Outside`].
    Outside,
}

/// How a vehicle starts, and starts again after a reset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Startup {
    /// As the scenario says: armed, flying its trajectory.
    #[default]
    Armed,
    /// Disarmed, at rest: a vehicle on the ground waits to be armed
    /// (MAVLink's default vehicle).
    Disarmed,
    /// Flown from outside, its motor inputs 0 until the front end sets
    /// them.
    Outside,
}

/// One vehicle of the world.
#[derive(Debug, Clone)]
pub struct Craft {
    name: String,
    scenario_name: String,
    scenario: Arc<Scenario>,
    run: Run,
    flown_by: FlownBy,
    recorder: Recorder,
    start: Startup,
    /// The rotors' health as clients set it (the run gets it × armed).
    health: Vector4<f64>,
    /// Whether the run's rotors get `health` (armed) or nothing.
    powered: bool,
}

impl Craft {
    /// The vehicle `name` flying `scenario` (named `scenario_name`) from its
    /// initial state, open-ended, started as `start`, recording at most
    /// `capacity` samples.
    #[must_use]
    pub fn new(
        name: &str,
        scenario_name: &str,
        scenario: Arc<Scenario>,
        start: Startup,
        capacity: usize,
    ) -> Self {
        let mut run = scenario.simulation().start(scenario.initial());
        run.set_end(None);
        let autopilot = Autopilot::new(scenario.simulation().trajectory().clone());
        let mut craft = Self {
            name: name.to_owned(),
            scenario_name: scenario_name.to_owned(),
            recorder: Recorder::new(scenario_name.to_owned(), Arc::clone(&scenario), capacity),
            scenario,
            run,
            flown_by: FlownBy::Autopilot(Box::new(autopilot)),
            start,
            health: Vector4::repeat(1.0),
            powered: true,
        };
        match start {
            Startup::Armed => {}
            Startup::Disarmed => {
                if let FlownBy::Autopilot(a) = &mut craft.flown_by {
                    // Disarming may be refused only in the air, which
                    // `force` allows.
                    let _ = a.disarm(&mut craft.run, true);
                }
                craft.power();
            }
            Startup::Outside => {
                craft.flown_by = FlownBy::Outside { inputs: [0.0; 4] };
                craft.run.set_motor_inputs(Some(Vector4::zeros()));
            }
        }
        craft
    }

    /// The same vehicle from its start again (the recording too).
    #[must_use]
    pub(crate) fn restarted(&self) -> Self {
        Self::new(
            &self.name,
            &self.scenario_name,
            Arc::clone(&self.scenario),
            self.start,
            self.recorder.capacity(),
        )
    }

    /// Its name in the world.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The name of the scenario it flies.
    #[must_use]
    pub fn scenario_name(&self) -> &str {
        &self.scenario_name
    }

    /// The scenario it flies.
    #[must_use]
    pub fn scenario(&self) -> &Arc<Scenario> {
        &self.scenario
    }

    /// Its run.
    #[must_use]
    pub fn run(&self) -> &Run {
        &self.run
    }

    /// Who flies it.
    #[must_use]
    pub fn flown_by(&self) -> &FlownBy {
        &self.flown_by
    }

    /// Which pilot it has.
    #[must_use]
    pub fn pilot(&self) -> PilotKind {
        match self.flown_by {
            FlownBy::Autopilot(_) => PilotKind::Autopilot,
            FlownBy::Outside { .. } => PilotKind::Outside,
        }
    }

    /// Its autopilot, when the autopilot flies it.
    #[must_use]
    pub fn autopilot(&self) -> Option<&Autopilot> {
        match &self.flown_by {
            FlownBy::Autopilot(a) => Some(a),
            FlownBy::Outside { .. } => None,
        }
    }

    /// The mode flown now: the autopilot's, or [`FlightMode::Outside`].
    #[must_use]
    pub fn mode(&self) -> &FlightMode {
        const OUTSIDE: &FlightMode = &FlightMode::Outside;
        self.autopilot().map_or(OUTSIDE, Autopilot::mode)
    }

    /// The true state.
    #[must_use]
    pub fn state(&self) -> &State {
        self.run.state()
    }

    /// The virtual sensors' latest readings, when the scenario has
    /// `[sensors]`.
    #[must_use]
    pub fn readings(&self) -> Option<&Readings> {
        self.run.sensing().map(|s| s.readings())
    }

    /// The rotors' health as set (1 healthy, 0 cut).
    #[must_use]
    pub fn health(&self) -> &Vector4<f64> {
        &self.health
    }

    pub(crate) fn recorder(&self) -> &Recorder {
        &self.recorder
    }

    pub(crate) fn run_mut(&mut self) -> &mut Run {
        &mut self.run
    }

    /// Whether the rotors get voltage: armed, or flown from outside.
    fn armed(&self) -> bool {
        self.autopilot().is_none_or(Autopilot::armed)
    }

    /// Gives the run the rotors' health when armed, nothing when not.
    fn power(&mut self) {
        let armed = self.armed();
        if armed != self.powered {
            let h = if armed { self.health } else { Vector4::zeros() };
            // Entries in [0, 1]: never refused.
            let _ = self.run.set_rotor_health(h);
            self.powered = armed;
        }
    }

    /// One physics tick (the autopilot moves on first). Returns whether the
    /// run advanced (false once it has ended: diverged, crashed,
    /// non-finite).
    pub(crate) fn tick(&mut self) -> bool {
        if self.run.has_ended() {
            return false;
        }
        if let FlownBy::Autopilot(a) = &mut self.flown_by {
            a.update(&mut self.run);
        }
        self.power();
        let recorder = &mut self.recorder;
        let before = self.run.tick();
        self.run.step(&mut |s: &Sample<'_>| recorder.push(s));
        self.run.tick() > before
    }

    /// Flies `inputs` from the next tick on.
    ///
    /// # Errors
    /// An input not in [0, 1] (`inputs[i]`), or a vehicle the autopilot
    /// flies (`motor_inputs`).
    pub fn set_motor_inputs(&mut self, inputs: [f64; 4]) -> Result<(), CommandError> {
        const C: &str = "motor_inputs";
        let FlownBy::Outside { inputs: held } = &mut self.flown_by else {
            return Err(CommandError::refused(
                C,
                "the autopilot flies this vehicle; motor inputs are for a vehicle flown from outside",
            ));
        };
        for (i, u) in inputs.iter().enumerate() {
            check_range(C, &format!("inputs[{i}]"), *u, 0.0, 1.0)?;
        }
        *held = inputs;
        self.run.set_motor_inputs(Some(Vector4::from(inputs)));
        Ok(())
    }

    /// Does what `command` asks of this vehicle, from the next tick on.
    /// World commands (the clock, reset, load, wind, gust) are the world's.
    ///
    /// # Errors
    /// What is wrong with the command; nothing changes then.
    pub(crate) fn apply(&mut self, command: Command) -> Result<Reply, CommandError> {
        let name = command.name();
        match command {
            Command::Recording => Ok(Reply::Recording(Box::new(self.recorder.recording()))),
            Command::Parameters => {
                let mut parameters = params::parameters(&self.run);
                if let Some(a) = self.autopilot() {
                    parameters.extend(a.settings().parameters());
                }
                Ok(Reply::Parameters { parameters })
            }
            Command::SetParameter { name, value } => {
                if let FlownBy::Autopilot(a) = &mut self.flown_by
                    && crate::autopilot::AutopilotSettings::has(&name)
                {
                    return Ok(Reply::Parameters {
                        parameters: vec![a.settings_mut().set(&name, &value)?],
                    });
                }
                Ok(Reply::Parameters {
                    parameters: params::set_parameter(&mut self.run, &name, &value)?,
                })
            }
            Command::MotorInputs { inputs } => {
                if self.run.has_ended() {
                    return Err(CommandError::ended(name));
                }
                self.set_motor_inputs(inputs)?;
                Ok(Reply::Ok)
            }
            Command::Push {
                kind,
                frame,
                value,
                duration,
            } => {
                if self.run.has_ended() {
                    return Err(CommandError::ended(name));
                }
                self.push(kind, frame, value, duration)?;
                Ok(Reply::Ok)
            }
            Command::RotorHealth { rotor, health } => {
                if self.run.has_ended() {
                    return Err(CommandError::ended(name));
                }
                self.set_health(rotor, health)?;
                Ok(Reply::Ok)
            }
            other => {
                let FlownBy::Autopilot(a) = &mut self.flown_by else {
                    return Err(CommandError::refused(
                        name,
                        "the vehicle is flown from outside (its motor inputs are set each tick); the autopilot's commands do not apply",
                    ));
                };
                let reply = fly(a, &mut self.run, other);
                self.power();
                reply
            }
        }
    }

    /// A force or torque pulse from now.
    fn push(
        &mut self,
        kind: PushKind,
        frame: PushFrame,
        value: [f64; 3],
        duration: f64,
    ) -> Result<(), CommandError> {
        const C: &str = "push";
        let (limit, kind) = match kind {
            PushKind::Force => (MAX_PUSH.0, DisturbanceKind::Force),
            PushKind::Torque => (MAX_PUSH.1, DisturbanceKind::Torque),
        };
        let value: Vector3<f64> = check_vector(C, "value", value, limit)?;
        let duration = check_positive(C, "duration", duration, MAX_PULSE, "s")?;
        let frame = match frame {
            PushFrame::Inertial => DisturbanceFrame::Inertial,
            PushFrame::Body => DisturbanceFrame::Body,
        };
        let d = Disturbance::new(kind, frame, self.run.time(), Some(duration), value)
            .map_err(|e| CommandError::new(C, e.field, e.reason))?;
        self.run.add_disturbance(d);
        Ok(())
    }

    /// One rotor's health (1 healthy, 0 its voltage cut).
    fn set_health(&mut self, rotor: u8, health: f64) -> Result<(), CommandError> {
        const C: &str = "rotor_health";
        if !(1..=4).contains(&rotor) {
            return Err(CommandError::new(
                C,
                "rotor",
                format!("must be 1, 2, 3 or 4, got {rotor}"),
            ));
        }
        let health = check_range(C, "health", health, 0.0, 1.0)?;
        let mut h = self.health;
        h[usize::from(rotor - 1)] = health;
        if self.powered {
            self.run
                .set_rotor_health(h)
                .map_err(|e| CommandError::new(C, "health", e.reason))?;
        }
        self.health = h;
        Ok(())
    }
}

/// An autopilot command, flown by `autopilot` on `run`.
fn fly(autopilot: &mut Autopilot, run: &mut Run, command: Command) -> Result<Reply, CommandError> {
    let name = command.name();
    match command {
        Command::Mission { items } => autopilot.set_mission(run, items)?,
        Command::SetMissionCurrent { index } => autopilot.set_mission_current(run, index)?,
        _ if run.has_ended() => return Err(CommandError::ended(name)),
        Command::Arm => autopilot.arm(run)?,
        Command::Disarm { force } => autopilot.disarm(run, force)?,
        Command::Takeoff { altitude } => autopilot.takeoff(run, altitude)?,
        Command::Land { position } => autopilot.land(run, position)?,
        Command::ReturnToLaunch => autopilot.return_to_launch(run)?,
        Command::StartMission => autopilot.start_mission(run)?,
        Command::Setpoint { setpoint, timeout } => autopilot.setpoint(run, setpoint, timeout)?,
        Command::Hold => autopilot.hold(run),
        Command::Scenario => autopilot.scenario(run)?,
        Command::GoTo {
            position,
            yaw,
            speed,
        } => autopilot.go_to(run, position, yaw, speed)?,
        Command::Velocity {
            velocity,
            frame,
            yaw_rate,
            timeout,
        } => autopilot.velocity(run, velocity, frame, yaw_rate, timeout)?,
        Command::Loop => autopilot.start_loop(run)?,
        _ => {
            return Err(CommandError::refused(
                name,
                "is not a vehicle's command: the world (or its clock) does it",
            ));
        }
    }
    Ok(Reply::Ok)
}
