//! A run stepped by its caller: the loop of [`Simulation::run`] one tick at
//! a time, for front ends that fly a vehicle live (a server, a MAVLink
//! vehicle, a Gymnasium environment) and change what it flies while it flies.

use nalgebra::{Vector3, Vector4};

use super::SensingRun;
use super::run::{Observer, Outcome, Sample, Simulation, Status};
use super::summary::Accumulator;
use crate::control::{Cascade, CascadeConfig, ControlOutput, Controller};
use crate::dynamics::{Exogenous, Input, State, derivative, derivative_with, rk4_step};
use crate::environment::wind::{Wind, WindConfig};
use crate::environment::{Disturbance, Loads};
use crate::math::quaternion::body_z_up_component;
use crate::trajectory::{Reference, Trajectory};
use crate::vehicle::ParamError;

/// One run in progress: [`Simulation::start`] makes it, [`Run::step`]
/// advances it one tick, and the setters change what it flies from the next
/// tick on. Stepping it to its end gives exactly [`Simulation::run`]'s
/// samples and outcome, bit for bit (that function is this loop).
///
/// Per tick, as [`Simulation::run`] documents: the wind and loads at the
/// tick's start; the sensors and estimator; on control ticks the reference,
/// the controller (its voltages scaled by the rotors' health,
/// [`Run::set_rotor_health`]) and the divergence check; the sample to the
/// observer on log ticks and at the end; then RK4 with the inputs held, the
/// ground contact, and the finiteness check.
#[derive(Debug, Clone)]
pub struct Run {
    sim: Simulation,
    acc: Accumulator,
    state: State,
    reference: Reference,
    control: ControlOutput,
    status: Status,
    tick: u64,
    end: Option<u64>,
    ended: bool,
    sensing: Option<SensingRun>,
    wind: Option<Wind>,
    wind_i: Option<Vector3<f64>>,
    plain: bool,
    health: Vector4<f64>,
}

impl Run {
    /// A run of `sim` from `initial` at tick 0; it ends at the clock's last
    /// tick unless [`Run::set_end`] says otherwise.
    #[must_use]
    pub fn new(sim: Simulation, initial: State) -> Self {
        let reference = sim.trajectory.reference(0.0);
        let sensing = sim
            .sensing
            .as_ref()
            .map(|s| s.start(&initial, sim.environment.gravity()));
        let wind = sim.environment.wind().map(Wind::new);
        let end = Some(sim.clock.steps());
        let mut run = Self {
            sim,
            acc: Accumulator::new(),
            state: initial,
            reference,
            control: ControlOutput::default(),
            status: Status::Completed,
            tick: 0,
            end,
            ended: false,
            sensing,
            wind,
            wind_i: None,
            plain: true,
            health: Vector4::repeat(1.0),
        };
        run.plain = run.is_plain();
        run
    }

    /// The paper's plant alone: no air-relative term, no external load.
    fn is_plain(&self) -> bool {
        self.wind.is_none()
            && self.sim.vehicle.aero().is_none()
            && self.sim.environment.disturbances().is_empty()
    }

    /// One tick: shows `observer` the sample when the tick is a log tick or
    /// the last, then advances the state by one step. Returns `None` while
    /// the run goes on, and its [`Status`] once it has ended (from then on
    /// `step` does nothing).
    #[inline]
    pub fn step(&mut self, observer: &mut impl Observer) -> Option<Status> {
        if self.ended {
            return Some(self.status);
        }
        let clock = self.sim.clock;
        let dt = clock.dt();
        let tick = self.tick;
        let t = clock.time(tick);
        let environment = &self.sim.environment;
        self.wind_i = self
            .wind
            .as_ref()
            .map(|w| w.velocity(t, self.state.position_i.z));
        // Wind and loads, held over the step that starts here.
        let exogenous = (!self.plain).then(|| Exogenous {
            wind_i: self.wind_i.unwrap_or_else(Vector3::zeros),
            loads: Loads::at(environment.disturbances(), t, dt),
        });
        if let Some(s) = self.sensing.as_mut() {
            let applied = Input {
                voltages: self.control.voltages,
            };
            s.update(
                tick,
                &self.state,
                &applied,
                &self.sim.vehicle,
                environment,
                exogenous.as_ref(),
            );
        }
        if self.status.is_ok() && tick.is_multiple_of(clock.control_every()) {
            self.reference = self.sim.trajectory.reference(t);
            let sensed = self
                .sensing
                .as_ref()
                .map_or(&self.state, SensingRun::estimate);
            self.control = self.sim.controller.compute(t, &self.reference, sensed);
            if self.health != Vector4::repeat(1.0) {
                self.control.voltages.component_mul_assign(&self.health);
            }
            let error = self
                .reference
                .position()
                .map(|p| (self.state.position_i - p).norm());
            self.acc.control(error, self.control.saturated);
            if let Some(e) = error
                && e > self.sim.divergence_distance
            {
                self.status = Status::Diverged {
                    time: t,
                    position_error: e,
                };
            }
        }
        let state = &self.state;
        self.acc.state(
            body_z_up_component(&state.attitude_ib),
            state.position_i.z,
            state.velocity_i.norm_squared(),
            state.rotor_speeds.max(),
        );
        let last = Some(tick) == self.end || !self.status.is_ok();
        if tick.is_multiple_of(clock.log_every()) || last {
            observer.sample(&Sample {
                tick,
                time: t,
                state,
                estimate: self.sensing.as_ref().map(SensingRun::estimate),
                reference: &self.reference,
                control: &self.control,
                probes: self.sim.controller.probe_values(),
                wind_i: self.wind_i,
            });
        }
        if last {
            self.ended = true;
            return Some(self.status);
        }
        let input = Input {
            voltages: self.control.voltages,
        };
        let vehicle = &self.sim.vehicle;
        let mut next = match &exogenous {
            None => rk4_step(state, dt, |s| derivative(s, &input, vehicle, environment)),
            Some(x) => rk4_step(state, dt, |s| {
                derivative_with(s, &input, vehicle, environment, x)
            }),
        };
        if let Some(w) = &mut self.wind {
            w.advance(dt, state.position_i.z);
        }
        if let Some(g) = environment.ground()
            && let Some(contact) = g.constrain(state, &mut next)
        {
            if let Some(speed) = contact.touchdown_speed {
                self.acc.touchdown(speed, clock.time(tick + 1));
            }
            if g.crashed(&contact) {
                self.status = Status::Crashed {
                    time: clock.time(tick + 1),
                    speed: contact.touchdown_speed,
                    tilt: contact.tilt,
                };
            }
        }
        if !next.is_finite() {
            self.status = Status::NonFinite {
                time: clock.time(tick + 1),
            };
            self.ended = true;
            return Some(self.status);
        }
        self.acc.rotate(&state.rates_b, &next.rates_b, dt);
        self.state = next;
        self.tick = tick + 1;
        None
    }

    /// The outcome so far: the status (`Completed` while it flies well),
    /// the statistics up to the current tick, the current state.
    #[must_use]
    pub fn outcome(&self) -> Outcome {
        let mut summary = self.acc.finish(
            self.tick,
            self.time(),
            body_z_up_component(&self.state.attitude_ib),
            self.state.velocity_i.norm(),
        );
        summary.estimation = self.sensing.as_ref().map(SensingRun::summary);
        Outcome {
            status: self.status,
            summary,
            final_state: self.state,
        }
    }

    /// The tick the state is at.
    #[must_use]
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// The simulated time of the state, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.sim.clock.time(self.tick)
    }

    /// The true state.
    #[must_use]
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The estimate the controller reads, when sensors fly.
    #[must_use]
    pub fn estimate(&self) -> Option<&State> {
        self.sensing.as_ref().map(SensingRun::estimate)
    }

    /// The sensors and filter, when the run has them.
    #[must_use]
    pub fn sensing(&self) -> Option<&SensingRun> {
        self.sensing.as_ref()
    }

    /// The reference of the last control tick.
    #[must_use]
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The controller's signals of the last control tick (voltages as
    /// applied, after the rotors' health).
    #[must_use]
    pub fn control(&self) -> &ControlOutput {
        &self.control
    }

    /// The wind at the vehicle at the last tick, m/s, inertial; `None`
    /// without wind.
    #[must_use]
    pub fn wind_i(&self) -> Option<Vector3<f64>> {
        self.wind_i
    }

    /// How the run stands: `Completed` while it flies well.
    #[must_use]
    pub fn status(&self) -> Status {
        self.status
    }

    /// Whether it has ended (completed, diverged, crashed, non-finite).
    #[must_use]
    pub fn has_ended(&self) -> bool {
        self.ended
    }

    /// The simulation it flies, as changed by the setters.
    #[must_use]
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The controller, for a front end that changes a scheme's parameters.
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.sim.controller
    }

    /// The rotors' health: each rotor's voltage is multiplied by its entry
    /// (1: healthy, 0: cut).
    #[must_use]
    pub fn rotor_health(&self) -> &Vector4<f64> {
        &self.health
    }

    /// The last tick: `Some(tick)` ends the run there (the clock's last
    /// tick to begin with), `None` flies until a stop condition. A run that
    /// ended at its last tick as `Completed` goes on when the end moves
    /// past it.
    pub fn set_end(&mut self, end: Option<u64>) {
        self.end = end;
        if self.status.is_ok() && end.is_none_or(|e| e > self.tick) {
            self.ended = false;
        }
    }

    /// Flies `trajectory` from the next control tick (it is sampled at the
    /// run's own time: a trajectory that starts now is built with times
    /// from [`Run::time`] on).
    pub fn set_trajectory(&mut self, trajectory: Trajectory) {
        self.sim.trajectory = trajectory;
    }

    /// Flies the preset cascade with `config` from the next control tick.
    ///
    /// # Errors
    /// `controller` when the run flies a scheme (its parameters are the
    /// scheme's own: [`Run::controller_mut`]).
    pub fn set_cascade(&mut self, config: CascadeConfig) -> Result<(), ParamError> {
        let Controller::Preset(_) = self.sim.controller else {
            return Err(ParamError::new(
                "controller",
                "the run flies a scheme: its parameters are the scheme's blocks'",
            ));
        };
        let cascade = Cascade::new(config, &self.sim.vehicle, &self.sim.environment);
        self.sim.controller = Controller::Preset(cascade);
        Ok(())
    }

    /// Replaces the wind from the next tick (`None`: calm). The turbulence
    /// starts again from its stationary state, seeded as the scenario's.
    pub fn set_wind(&mut self, wind: Option<WindConfig>) {
        self.wind = wind.as_ref().map(Wind::new);
        self.sim.environment.set_wind(wind);
        self.plain = self.is_plain();
    }

    /// Adds a disturbance (a force or torque pulse, say: its times are the
    /// run's); those that ended before now are dropped.
    pub fn add_disturbance(&mut self, disturbance: Disturbance) {
        let now = self.time();
        self.sim.environment.add_disturbance(disturbance, now);
        self.plain = self.is_plain();
    }

    /// Sets the rotors' health (each in `[0, 1]`): a motor failure is a 0.
    ///
    /// # Errors
    /// `rotor_health` unless every entry is in `[0, 1]`.
    pub fn set_rotor_health(&mut self, health: Vector4<f64>) -> Result<(), ParamError> {
        if !health.iter().all(|h| (0.0..=1.0).contains(h)) {
            return Err(ParamError::new(
                "rotor_health",
                "each rotor's health must be in [0, 1]",
            ));
        }
        self.health = health;
        Ok(())
    }
}
