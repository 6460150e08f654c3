//! The simulation loop and what it reports.

use nalgebra::Vector3;

use super::summary::Summary;
use super::{Controller, ControllerChoice};
use super::{Run, Sensing};
use crate::control::{Cascade, ControlOutput};
use crate::dynamics::{Plant, State};
use crate::environment::Environment;
use crate::params::{ParamError, positive};
use crate::time::Clock;
use crate::trajectory::{Reference, Trajectory};
use crate::vehicle::{BatteryState, Vehicle};

use super::faults::{Fault, FaultKind};

/// How a run ended, or, for a run still flying (a vehicle of a
/// [`Batch`](crate::batch::Batch), a stepped run), how it stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// It reached the end of its duration (still flying: no problem so
    /// far).
    Completed,
    /// The state went non-finite in the step ending at `time` (s), or the
    /// controller's output at the control step at `time` (never applied);
    /// the run stopped at the last finite state, its last sample showing
    /// the control last applied.
    NonFinite {
        /// s.
        time: f64,
    },
    /// The distance from the desired position exceeded the divergence limit
    /// at `time` (s); the run stopped there.
    Diverged {
        /// s.
        time: f64,
        /// `‖r − r_d‖` then, m.
        position_error: f64,
    },
    /// The vehicle hit the ground too fast or too tilted at `time` (s)
    /// (limits in [`Ground`](crate::dynamics::Ground)); the run stopped there.
    Crashed {
        /// s.
        time: f64,
        /// Touchdown speed, m/s (`None`: it was already on the ground).
        speed: Option<f64>,
        /// Tilt at contact, rad.
        tilt: f64,
    },
    /// The vehicle touched another vehicle or an obstacle at `time` (s)
    /// and the world stopped it there (who and what: the world's record,
    /// `crates/world`'s airspace); the run stopped there.
    Collided {
        /// s.
        time: f64,
    },
    /// The battery was empty at the step starting at `time` (s): its
    /// charge gone, its loaded voltage below `battery.empty_voltage` per
    /// cell, or unable to deliver the motors' power at all; the run stopped
    /// there ([`Battery`](crate::vehicle::Battery)).
    BatteryEmpty {
        /// s.
        time: f64,
        /// The pack's terminal voltage then, V.
        voltage: f64,
        /// Its state of charge then.
        soc: f64,
    },
}

impl Status {
    /// The names of the statuses as the files and front ends give them,
    /// indexed by [`Status::code`].
    pub const NAMES: [&'static str; 6] = [
        "ok",
        "nonfinite",
        "diverged",
        "crashed",
        "collided",
        "battery_empty",
    ];

    /// The status as a small code: its index into [`Status::NAMES`] (0
    /// completed, 1 non-finite, 2 diverged, 3 crashed, 4 collided, 5
    /// battery empty).
    #[must_use]
    pub fn code(&self) -> u8 {
        match self {
            Self::Completed => 0,
            Self::NonFinite { .. } => 1,
            Self::Diverged { .. } => 2,
            Self::Crashed { .. } => 3,
            Self::Collided { .. } => 4,
            Self::BatteryEmpty { .. } => 5,
        }
    }

    /// The status as the files name it: `ok`, `nonfinite`, `diverged`,
    /// `crashed`, `collided`, `battery_empty` ([`Status::NAMES`]).
    #[must_use]
    pub fn name(&self) -> &'static str {
        Self::NAMES[usize::from(self.code())]
    }

    /// Whether the run completed.
    #[must_use]
    pub fn is_ok(&self) -> bool {
        matches!(self, Self::Completed)
    }
}

/// One logged instant: the state and everything the controller computed from
/// it (the control output applied over the step that starts here).
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Tick index.
    pub tick: u64,
    /// s.
    pub time: f64,
    /// The true state.
    pub state: &'a State,
    /// The estimated state the controller read, when sensors fly.
    pub estimate: Option<&'a State>,
    /// The reference the controller last read.
    pub reference: &'a Reference,
    /// The controller's signals, held over this step.
    pub control: &'a ControlOutput,
    /// The values of the scheme's probes (`Controller::probe_names`), held
    /// like `control`; empty for the preset.
    pub probes: &'a [f64],
    /// The wind at the vehicle, held over this step, m/s, inertial; `None`
    /// when the run has no wind.
    pub wind_i: Option<Vector3<f64>>,
    /// The battery over this step (its voltage, current, state of charge),
    /// when the vehicle has one.
    pub battery: Option<BatteryState>,
}

/// Sees every logged sample of a run (the log writer, a test, a plot).
pub trait Observer {
    /// Called at each log tick, in order, from `t = 0` to the last tick.
    fn sample(&mut self, sample: &Sample<'_>);

    /// Whether [`sample`](Self::sample) looks at its samples at all; `false`
    /// (the `()` observer) lets the run skip assembling them.
    fn observes(&self) -> bool {
        true
    }
}

impl<F: FnMut(&Sample<'_>)> Observer for F {
    fn sample(&mut self, sample: &Sample<'_>) {
        self(sample);
    }
}

/// An observer that records nothing.
impl Observer for () {
    fn sample(&mut self, _: &Sample<'_>) {}

    fn observes(&self) -> bool {
        false
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// How it ended.
    pub status: Status,
    /// Its statistics.
    pub summary: Summary,
    /// The last (finite) state.
    pub final_state: State,
}

/// Everything one run needs: vehicle, world, controller, reference, clock.
///
/// Built by [`Simulation::new`], which derives what the parts imply (the
/// preset cascade's vehicle and gravity terms, the sensors' schedule in
/// ticks of the clock); the parts are read through accessors named as they
/// are, and replaced through setters that derive again, so nothing cached
/// goes stale.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub(super) vehicle: Vehicle,
    pub(super) environment: Environment,
    pub(super) controller: Controller,
    pub(super) trajectory: Trajectory,
    pub(super) clock: Clock,
    pub(super) divergence_distance: f64,
    pub(super) sensing: Option<Sensing>,
    /// The failures scheduled.
    pub(super) faults: Vec<Fault>,
    /// The plant of `vehicle` in `environment`, derived.
    pub(super) plant: Plant,
}

impl Simulation {
    /// A simulation of `vehicle` in `environment`, flown by `controller`
    /// along `trajectory` on `clock`, stopped as diverged beyond
    /// `divergence_distance` (m, from the desired position), on the true state
    /// or (`sensing`) on the estimate.
    ///
    /// Derived here: the preset cascade from its settings
    /// ([`ControllerChoice`]) for this vehicle and environment, and the
    /// sensing's schedule for this clock. A scheme is kept as given (its
    /// blocks hold their own parameters).
    ///
    /// # Errors
    /// `sim.divergence_distance` unless finite and positive; a `sensors.*`
    /// key whose rate or latency is not a whole number of this clock's steps.
    pub fn new(
        vehicle: Vehicle,
        environment: Environment,
        controller: impl Into<ControllerChoice>,
        trajectory: Trajectory,
        clock: Clock,
        divergence_distance: f64,
        sensing: Option<Sensing>,
    ) -> Result<Self, ParamError> {
        positive("sim.divergence_distance", divergence_distance)?;
        let sensing = sensing.map(|s| s.for_clock(&clock)).transpose()?;
        let controller = controller.into().derive(&vehicle, &environment);
        Ok(Self {
            plant: Plant::new(&vehicle, &environment),
            vehicle,
            environment,
            controller,
            trajectory,
            clock,
            divergence_distance,
            sensing,
            faults: Vec::new(),
        })
    }

    /// With `faults` scheduled (`faults.rs`).
    ///
    /// # Errors
    /// `fault` for a battery cell failure on a vehicle without a battery,
    /// or a sensor failure of a sensor the simulation does not fly (every
    /// sensor failure needs `sensing`; the position, barometer and
    /// magnetometer failures, that sensor).
    pub fn with_faults(mut self, faults: Vec<Fault>) -> Result<Self, ParamError> {
        for f in &faults {
            match f.kind() {
                FaultKind::BatteryCell if self.vehicle.battery().is_none() => {
                    return Err(ParamError::new(
                        "fault",
                        "a battery cell cannot fail: the vehicle has no battery ([vehicle.battery])",
                    ));
                }
                FaultKind::Sensor { sensor, .. } => {
                    let flies = self.sensing.as_ref().is_some_and(|s| {
                        let c = s.sensors();
                        match sensor {
                            super::FailingSensor::Gyro | super::FailingSensor::Accelerometer => {
                                true
                            }
                            super::FailingSensor::Position => c.position.is_some(),
                            super::FailingSensor::Barometer => c.barometer.is_some(),
                            super::FailingSensor::Magnetometer => c.magnetometer.is_some(),
                        }
                    });
                    if !flies {
                        return Err(ParamError::new(
                            "fault",
                            format!(
                                "the {} cannot fail: the run does not fly it ([sensors]{})",
                                sensor.name(),
                                match sensor {
                                    super::FailingSensor::Gyro
                                    | super::FailingSensor::Accelerometer => String::new(),
                                    s => format!(" with [sensors.{}]", s.name()),
                                }
                            ),
                        ));
                    }
                }
                _ => {}
            }
        }
        self.faults = faults;
        self.sensing = self.sensing.take().map(|s| self.with_outages(s));
        Ok(self)
    }

    /// The failures scheduled.
    #[must_use]
    pub fn faults(&self) -> &[Fault] {
        &self.faults
    }

    /// The plant's parameters.
    #[must_use]
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The world.
    #[must_use]
    pub fn environment(&self) -> &Environment {
        &self.environment
    }

    /// The controller (the preset cascade or a scheme).
    #[must_use]
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The reference.
    #[must_use]
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }

    /// Step, duration and rates.
    #[must_use]
    pub fn clock(&self) -> Clock {
        self.clock
    }

    /// A run stops as diverged when `‖r − r_d‖` exceeds this, m.
    #[must_use]
    pub fn divergence_distance(&self) -> f64 {
        self.divergence_distance
    }

    /// Sensors and estimator; `None`: the controller reads the true state.
    #[must_use]
    pub fn sensing(&self) -> Option<&Sensing> {
        self.sensing.as_ref()
    }

    /// Replaces the vehicle (a preset cascade is derived again for it).
    pub fn set_vehicle(&mut self, vehicle: Vehicle) {
        self.vehicle = vehicle;
        self.rederive();
    }

    /// Replaces the world (a preset cascade is derived again for its gravity).
    pub fn set_environment(&mut self, environment: Environment) {
        self.environment = environment;
        self.rederive();
    }

    /// Replaces the controller (a preset's cascade derived for this vehicle).
    pub fn set_controller(&mut self, controller: impl Into<ControllerChoice>) {
        self.controller = controller.into().derive(&self.vehicle, &self.environment);
    }

    /// A preset cascade derived again for the current vehicle and world.
    fn rederive(&mut self) {
        self.plant = Plant::new(&self.vehicle, &self.environment);
        if let Controller::Preset(c) = &self.controller {
            self.controller =
                Controller::Preset(Cascade::new(*c.config(), &self.vehicle, &self.environment));
        }
    }

    /// The controller, for a front end that changes a scheme's parameters.
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// Replaces the reference.
    pub fn set_trajectory(&mut self, trajectory: Trajectory) {
        self.trajectory = trajectory;
    }

    /// Replaces the clock (the sensing's schedule derived again for it).
    ///
    /// # Errors
    /// As [`Simulation::new`]; the simulation is unchanged then.
    pub fn set_clock(&mut self, clock: Clock) -> Result<(), ParamError> {
        let sensing = self
            .sensing
            .as_ref()
            .map(|s| s.for_clock(&clock))
            .transpose()?;
        self.clock = clock;
        self.sensing = sensing.map(|s| self.with_outages(s));
        Ok(())
    }

    /// `sensing` with the sensor failures scheduled, on this clock.
    fn with_outages(&self, sensing: Sensing) -> Sensing {
        sensing.with_outages(super::faults::Outage::of(&self.faults, self.clock.dt()))
    }

    /// Replaces the divergence distance, m.
    ///
    /// # Errors
    /// `sim.divergence_distance` unless finite and positive.
    pub fn set_divergence_distance(&mut self, distance: f64) -> Result<(), ParamError> {
        self.divergence_distance = positive("sim.divergence_distance", distance)?;
        Ok(())
    }

    /// Replaces the sensing (its schedule derived for this clock).
    ///
    /// # Errors
    /// As [`Simulation::new`]; the simulation is unchanged then.
    pub fn set_sensing(&mut self, sensing: Option<Sensing>) -> Result<(), ParamError> {
        let sensing = sensing.map(|s| s.for_clock(&self.clock)).transpose()?;
        self.sensing = sensing.map(|s| self.with_outages(s));
        Ok(())
    }

    /// Runs from `initial` to the end of the clock (or until the state goes
    /// non-finite, diverges or crashes on the ground), showing each log
    /// sample to `observer`: [`Run::step`] until it ends.
    ///
    /// Each step the wind is evaluated once at the step's start and held,
    /// with the disturbances, over the RK4 step; the ground contact
    /// projects the state after it ([`Ground`](crate::dynamics::Ground)).
    /// Without wind, aerodynamics and disturbances the step is the paper's
    /// plant alone, [`derivative`](crate::dynamics::derivative).
    ///
    /// Deterministic: the same simulation and initial state give the same
    /// samples, bit for bit.
    ///
    /// Hover is an equilibrium of the plant and the cascade: a vehicle at
    /// rest on the hover point with every rotor at `Ω = √(m g / 4k)` stays
    /// there (eqs. 3–6 balance, the errors of eqs. 8–9 are zero):
    ///
    /// ```
    /// use quatcopter_core::control::CascadeConfig;
    /// use quatcopter_core::dynamics::State;
    /// use quatcopter_core::environment::Environment;
    /// use quatcopter_core::sim::{Clock, Sample, Simulation, Status};
    /// use quatcopter_core::trajectory::{Hover, Trajectory};
    /// use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};
    /// use nalgebra::Vector3;
    ///
    /// let vehicle = Vehicle::new(1.0, Vector3::new(0.025, 0.025, 0.03),
    ///     RotorGeometry::new(0.17, 0.17, 5e-6, 1e-7).unwrap(),
    ///     Motor::from_time_constant(1000.0, 0.05).unwrap()).unwrap();
    /// let earth = Environment::default();
    /// let point = Vector3::new(1.0, -0.5, 2.0);
    /// let hover = Trajectory::Hover(Hover { position: point, yaw: 0.0 });
    /// let clock = Clock::new(0.001, 10.0, 100.0, None).unwrap(); // 1 ms, 10 s, 100 Hz log
    /// let sim = Simulation::new(vehicle.clone(), earth.clone(), CascadeConfig::paper(),
    ///     hover, clock, 50.0, None).unwrap();
    ///
    /// let omega = (1.0 * earth.gravity() / (4.0 * 5e-6)).sqrt(); // 700.4 rad/s
    /// assert_eq!(omega, vehicle.hover_speed(earth.gravity()));
    /// let mut worst: f64 = 0.0;
    /// let mut rows = 0;
    /// let outcome = sim.run(State::at_rest(point, omega), &mut |s: &Sample<'_>| {
    ///     worst = worst.max((s.state.position_i - point).norm());
    ///     rows += 1;
    /// });
    /// assert_eq!(outcome.status, Status::Completed);
    /// assert_eq!(rows, 1001); // t = 0 to 10 s inclusive
    /// assert!(worst < 1e-9, "drifted {worst} m");
    /// assert!((outcome.summary.max_rotor_speed - omega).abs() < 1e-9 * omega);
    /// ```
    pub fn run(&self, initial: State, observer: &mut impl Observer) -> Outcome {
        let mut run = Run::new(self.clone(), initial);
        while run.step(observer).is_none() {}
        run.outcome()
    }

    /// A run from `initial`, stepped by the caller ([`Run`]).
    #[must_use]
    pub fn start(&self, initial: State) -> Run {
        Run::new(self.clone(), initial)
    }
}
