//! A run stepped by its caller: the loop of [`Simulation::run`] one tick at
//! a time, for front ends that fly a vehicle live (a server, a MAVLink
//! vehicle, a Gymnasium environment) and change what it flies while it flies.

use std::sync::OnceLock;

use nalgebra::{Vector3, Vector4};

use super::Controller;
use super::faults::{Fault, FaultSchedule};
use super::flight::{
    Book, Everything, Flight, Paper, Pilot, Setup, Steering, every, given_steering, outputs_finite,
};
use super::run::{Observer, Outcome, Sample, Simulation, Status};
use super::sensing::SensingRun;
use super::summary::BatterySummary;
use crate::control::{CascadeConfig, CascadeOutput, ControlOutput};
use crate::dynamics::State;
use crate::environment::wind::{Wind, WindConfig};
use crate::environment::{Disturbance, Ground};
use crate::math::real::Mask;
use crate::math::vector::up_component;
use crate::params::ParamError;
use crate::trajectory::{Reference, Target, Trajectory};
use crate::vehicle::BatteryState;

/// One run in progress: [`Simulation::start`] makes it, [`Run::step`]
/// advances it one tick, and the setters change what it flies from the next
/// tick on. Stepping it to its end gives exactly [`Simulation::run`]'s
/// samples and outcome, bit for bit (that function is this loop).
///
/// Per tick, as [`Simulation::run`] documents: the failures due; the wind
/// and loads at the tick's start; the battery; the sensors and estimator; on control ticks the reference,
/// the controller (its voltages clamped to `[0, 1]` and scaled by the
/// rotors' health, [`Run::set_rotor_health`]) and the stop checks (a
/// non-finite controller output, the divergence); the sample to the
/// observer on log ticks and at the end; then RK4 with the inputs held, the
/// ground contact, and the finiteness check. The tick is the batch
/// engine's, for one vehicle (`sim/flight.rs`).
#[derive(Debug, Clone)]
pub struct Run {
    sim: Simulation,
    setup: Setup<f64>,
    flight: Flight<f64>,
    reference: Reference,
    signals: Signals,
    control: OnceLock<ControlOutput>,
    /// Whether the paper's tick flies it ([`Flight::plain`]).
    plain: bool,
    /// Motor inputs given from outside ([`Run::set_motor_inputs`]).
    inputs: Option<Vector4<f64>>,
}

/// The controller's signals of the last control step, as it gave them.
#[derive(Debug, Clone)]
enum Signals {
    /// The preset's law (the tilt angles for the logs computed on demand).
    Cascade(CascadeOutput<f64>),
    /// A scheme's (or nothing yet).
    Output(ControlOutput),
}

impl Signals {
    /// The [`ControlOutput`] for `reference`, with the voltages as applied.
    fn output(&self, reference: &Reference, applied: &Vector4<f64>) -> ControlOutput {
        let mut c = match self {
            Self::Cascade(o) => o.output(reference),
            Self::Output(c) => *c,
        };
        c.voltages = *applied;
        c
    }
}

/// What `Run` flies with: the controller, and the observer of the samples.
struct Flyer<'a, O: Observer> {
    sim: &'a mut Simulation,
    inputs: Option<&'a Vector4<f64>>,
    reference: &'a mut Reference,
    signals: &'a mut Signals,
    control: &'a mut OnceLock<ControlOutput>,
    observer: &'a mut O,
}

impl<O: Observer> Pilot<f64> for Flyer<'_, O> {
    #[inline(always)]
    fn every_tick(&self) -> bool {
        self.inputs.is_some()
    }

    #[inline(always)]
    fn steer(&mut self, _: bool, t: f64, sensed: &State, flight: &Flight<f64>) -> Steering<f64> {
        *self.control = OnceLock::new();
        if let Some(u) = self.inputs {
            // Flown from outside: the inputs as given, no controller.
            let steering = given_steering(*u);
            if steering.finite {
                *self.signals = Signals::Output(ControlOutput {
                    voltages: *u,
                    ..ControlOutput::default()
                });
            }
            return steering;
        }
        *self.reference = self.sim.trajectory.reference(t);
        let bounded = matches!(self.sim.controller, Controller::Preset(_));
        let (voltages, saturated, finite) = match &mut self.sim.controller {
            Controller::Preset(c) => {
                let o = c
                    .law()
                    .compute(&Target::from(&*self.reference), sensed, flight.supply);
                let finite =
                    outputs_finite(o.tilt.thrust, &o.torque_d, &o.rotor_speeds_d, &o.voltages);
                // A non-finite output ends the run unapplied: the last
                // sample keeps the signals last applied.
                if finite {
                    *self.signals = Signals::Cascade(o);
                }
                (o.voltages, o.saturated, finite)
            }
            Controller::Scheme(s) => {
                let c = s.compute(t, self.reference, sensed);
                let finite =
                    outputs_finite(c.thrust_d, &c.torque_d, &c.rotor_speeds_d, &c.voltages);
                if finite {
                    *self.signals = Signals::Output(c);
                }
                (c.voltages, c.saturated, finite)
            }
        };
        let position_d = self.reference.position().copied();
        Steering {
            voltages,
            saturated,
            finite,
            position_d: position_d.unwrap_or_else(Vector3::zeros),
            tracked: position_d.is_some(),
            bounded,
        }
    }

    #[inline(always)]
    fn show(&mut self, flight: &Flight<f64>, last: bool) {
        let book = &flight.books[0];
        let clock = self.sim.clock;
        if !(self.observer.observes() && (last || every(book.tick, clock.log_every()))) {
            return;
        }
        // The voltages as applied (clamped, and scaled by the rotors' health).
        let control = self
            .control
            .get_or_init(|| self.signals.output(self.reference, &flight.voltages));
        self.observer.sample(&Sample {
            tick: book.tick,
            time: clock.time(book.tick),
            state: &flight.state,
            estimate: flight.sensing.as_ref().map(SensingRun::estimate),
            reference: self.reference,
            control,
            probes: self.sim.controller.probe_values(),
            wind_i: flight.windy.then_some(flight.wind_i),
            battery: book.battery.as_ref().map(|(_, s)| *s),
        });
    }
}

impl Run {
    /// A run of `sim` from `initial` at tick 0; it ends at the clock's last
    /// tick unless [`Run::set_end`] says otherwise.
    #[must_use]
    pub fn new(sim: Simulation, initial: State) -> Self {
        let reference = sim.trajectory.reference(0.0);
        let environment = &sim.environment;
        let sensing = sim
            .sensing
            .as_ref()
            .map(|s| s.start(&initial, environment.gravity()));
        let mut book = Book::new(
            Some(sim.clock.steps()),
            sim.clock.control_every(),
            environment.wind().map(Wind::new),
            environment.disturbances().to_vec(),
        );
        book.faults = FaultSchedule::new(&sim.faults, sim.clock.dt());
        book.battery = sim.vehicle.battery().map(|b| (*b, BatteryState::new(b)));
        let setup = setup_of(&sim);
        let mut flight = Flight::new(initial, [book], sensing);
        flight.refresh();
        Self {
            plain: flight.plain(&setup),
            setup,
            sim,
            flight,
            reference,
            signals: Signals::Output(ControlOutput::default()),
            control: OnceLock::new(),
            inputs: None,
        }
    }

    fn book(&self) -> &Book {
        &self.flight.books[0]
    }

    fn book_mut(&mut self) -> &mut Book {
        &mut self.flight.books[0]
    }

    /// One tick: shows `observer` the sample when the tick is a log tick or
    /// the last, then advances the state by one step. Returns `None` while
    /// the run goes on, and its [`Status`] once it has ended (from then on
    /// `step` does nothing).
    #[inline(always)]
    pub fn step(&mut self, observer: &mut impl Observer) -> Option<Status> {
        if self.book().ended {
            return Some(self.book().status);
        }
        let mut flyer = Flyer {
            sim: &mut self.sim,
            inputs: self.inputs.as_ref(),
            reference: &mut self.reference,
            signals: &mut self.signals,
            control: &mut self.control,
            observer,
        };
        let dt = flyer.sim.clock.dt();
        let ended = if self.plain {
            self.flight.tick::<Paper>(&self.setup, dt, &mut flyer)
        } else {
            self.flight.tick::<Everything>(&self.setup, dt, &mut flyer)
        };
        ended.any().then(|| self.book().status)
    }

    /// The outcome so far: the status (`Completed` while it flies well),
    /// the statistics up to the current tick, the current state.
    #[must_use]
    pub fn outcome(&self) -> Outcome {
        let state = &self.flight.state;
        let mut summary = self.flight.acc.finish(
            self.tick(),
            self.time(),
            up_component(&state.attitude_ib),
            crate::math::vector::norm(&state.velocity_i),
        );
        summary.estimation = self.flight.sensing.as_ref().map(SensingRun::summary);
        summary.battery = self
            .book()
            .battery
            .as_ref()
            .map(|(b, s)| BatterySummary::new(b, s, self.time()));
        Outcome {
            status: self.status(),
            summary,
            final_state: *state,
        }
    }

    /// The tick the state is at.
    #[must_use]
    pub fn tick(&self) -> u64 {
        self.book().tick
    }

    /// The simulated time of the state, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.sim.clock.time(self.tick())
    }

    /// The true state.
    #[must_use]
    pub fn state(&self) -> &State {
        &self.flight.state
    }

    /// The estimate the controller reads, when sensors fly.
    #[must_use]
    pub fn estimate(&self) -> Option<&State> {
        self.flight.sensing.as_ref().map(SensingRun::estimate)
    }

    /// The sensors and filter, when the run has them.
    #[must_use]
    pub fn sensing(&self) -> Option<&SensingRun> {
        self.flight.sensing.as_ref()
    }

    /// The reference of the last control tick.
    #[must_use]
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The controller's signals of the last control tick (voltages as
    /// applied: clamped to `[0, 1]`, after the rotors' health).
    #[must_use]
    pub fn control(&self) -> &ControlOutput {
        self.control
            .get_or_init(|| self.signals.output(&self.reference, &self.flight.voltages))
    }

    /// The battery at the last tick (its voltage and current over the
    /// step, its state of charge), when the vehicle has one.
    #[must_use]
    pub fn battery(&self) -> Option<&BatteryState> {
        self.book().battery.as_ref().map(|(_, s)| s)
    }

    /// The scheduled failures in effect at the current tick (a sensor's
    /// only for its duration), in the scenario's order.
    pub fn failures(&self) -> impl Iterator<Item = &Fault> {
        let (tick, dt) = (self.tick(), self.sim.clock.dt());
        self.sim
            .faults()
            .iter()
            .filter(move |f| f.active_at(tick, dt))
    }

    /// The wind at the vehicle at the last tick, m/s, inertial; `None`
    /// without wind.
    #[must_use]
    pub fn wind_i(&self) -> Option<Vector3<f64>> {
        self.flight.windy.then_some(self.flight.wind_i)
    }

    /// How the run stands: `Completed` while it flies well.
    #[must_use]
    pub fn status(&self) -> Status {
        self.book().status
    }

    /// Whether it has ended (completed, diverged, crashed, non-finite).
    #[must_use]
    pub fn has_ended(&self) -> bool {
        self.book().ended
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
        &self.flight.health
    }

    /// The last tick: `Some(tick)` ends the run there (the clock's last
    /// tick to begin with), `None` flies until a stop condition. A run that
    /// ended at its last tick as `Completed` goes on when the end moves
    /// past it.
    pub fn set_end(&mut self, end: Option<u64>) {
        let book = self.book_mut();
        book.end = end;
        if book.status.is_ok() && end.is_none_or(|e| e > book.tick) {
            book.ended = false;
        }
    }

    /// Flies `trajectory` from the next control tick (it is sampled at the
    /// run's own time: a trajectory that starts now is built with times
    /// from [`Run::time`] on).
    pub fn set_trajectory(&mut self, trajectory: Trajectory) {
        self.sim.trajectory = trajectory;
    }

    /// Flies the motor inputs `U1..U4` (normalised voltages) given from
    /// outside — a Python policy, a flight firmware in the loop — from the
    /// next tick on, at every tick and held until the next call, instead of
    /// the controller (which stays, for when `None` hands the vehicle back
    /// to it). As a controller's voltages they are clamped to `[0, 1]` and
    /// scaled by the rotors' health; a non-finite one ends the run
    /// (`nonfinite`). The reference is not flown meanwhile (nothing is
    /// tracked, so nothing diverges).
    ///
    /// ```
    /// # use quatcopter_core::control::CascadeConfig;
    /// # use quatcopter_core::dynamics::State;
    /// # use quatcopter_core::environment::Environment;
    /// # use quatcopter_core::sim::{Clock, Simulation};
    /// # use quatcopter_core::trajectory::{Hover, Trajectory};
    /// # use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};
    /// # use nalgebra::{Vector3, Vector4};
    /// # let vehicle = Vehicle::new(1.0, Vector3::new(0.025, 0.025, 0.03),
    /// #     RotorGeometry::new(0.17, 0.17, 5e-6, 1e-7).unwrap(),
    /// #     Motor::from_time_constant(1000.0, 0.05).unwrap()).unwrap();
    /// # let hover = Trajectory::Hover(Hover { position: Vector3::new(0.0, 0.0, 10.0), yaw: 0.0 });
    /// # let sim = Simulation::new(vehicle.clone(), Environment::default(), CascadeConfig::paper(),
    /// #     hover, Clock::new(0.001, 1.0, 100.0, None).unwrap(), 50.0, None).unwrap();
    /// let mut run = sim.start(State::at_rest(Vector3::new(0.0, 0.0, 10.0), 0.0));
    /// run.set_motor_inputs(Some(Vector4::zeros()));
    /// for _ in 0..500 {
    ///     run.step(&mut ());
    /// }
    /// // Motors off (and at rest to begin with): free fall, ½ g t² in 0.5 s.
    /// let z = run.state().position_i.z;
    /// assert!((z - (10.0 - 0.5 * 9.81 * 0.25)).abs() < 1e-6, "{z}");
    /// assert_eq!(run.control().voltages, Vector4::zeros());
    /// ```
    pub fn set_motor_inputs(&mut self, inputs: Option<Vector4<f64>>) {
        self.inputs = inputs;
    }

    /// The motor inputs given from outside, when the run flies them.
    #[must_use]
    pub fn motor_inputs(&self) -> Option<&Vector4<f64>> {
        self.inputs.as_ref()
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
        self.sim.set_controller(config);
        Ok(())
    }

    /// Replaces the wind from the next tick (`None`: calm). The turbulence
    /// starts again from its stationary state, seeded as the scenario's.
    pub fn set_wind(&mut self, wind: Option<WindConfig>) {
        self.book_mut().wind = wind.as_ref().map(Wind::new);
        self.sim.environment.set_wind(wind);
    }

    /// Adds a disturbance (a force or torque pulse, say: its times are the
    /// run's); those that ended before now are dropped.
    pub fn add_disturbance(&mut self, disturbance: Disturbance) {
        let now = self.time();
        self.sim.environment.add_disturbance(disturbance, now);
        self.book_mut().disturbances = self.sim.environment.disturbances().to_vec();
    }

    /// An inertial force (N) held over every step from the next on, added
    /// to the disturbances' (`None`: none): what the world's laws between
    /// vehicles push with (another vehicle's downwash), set each tick.
    pub fn set_external_force(&mut self, force_i: Option<Vector3<f64>>) {
        self.book_mut().external_i = force_i;
    }

    /// Replaces the state the last step ended in by `state`: a contact of
    /// the world's (an obstacle's top, another vehicle) projecting it, as
    /// the ground's contact projects it within the step. The estimator
    /// and the sensors read it from the next tick on.
    pub fn project(&mut self, state: State) {
        self.flight.state = state;
    }

    /// Ends the run with `status` (a collision or a crash the world found
    /// after the step): the next tick shows its last sample and the run
    /// ends, as when the run's own checks stop it. A run already stopped
    /// keeps its first status.
    pub fn stop(&mut self, status: Status) {
        let book = self.book_mut();
        if book.status.is_ok() && !status.is_ok() {
            book.status = status;
        }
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
        self.flight.health = health;
        Ok(())
    }
}

/// What the flight of `sim` reads that does not change as it flies.
pub(crate) fn setup_of(sim: &Simulation) -> Setup<f64> {
    let ground = sim.environment.ground();
    Setup {
        plant: sim.plant,
        ground: ground.copied().unwrap_or_else(Ground::default),
        ground_on: ground.is_some(),
        divergence: sim.divergence_distance,
    }
}
