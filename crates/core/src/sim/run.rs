//! The simulation loop and what it reports.

use nalgebra::Vector3;

use super::summary::{Accumulator, Summary};
use super::{Clock, Sensing, SensingRun};
use crate::control::{ControlOutput, Controller};
use crate::dynamics::{Exogenous, Input, State, derivative, derivative_with, rk4_step};
use crate::environment::wind::Wind;
use crate::environment::{Environment, Loads};
use crate::math::quaternion::body_z_up_component;
use crate::trajectory::{Reference, Trajectory};
use crate::vehicle::Vehicle;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// It reached the end of its duration.
    Completed,
    /// The state went non-finite in the step ending at `time` [s]; the run
    /// stopped at the last finite state.
    NonFinite {
        /// s.
        time: f64,
    },
    /// The distance from the desired position exceeded the divergence limit
    /// at `time` [s]; the run stopped there.
    Diverged {
        /// s.
        time: f64,
        /// `‖r − r_d‖` then, m.
        position_error: f64,
    },
    /// The vehicle hit the ground too fast or too tilted at `time` [s]
    /// (limits in [`Ground`](crate::dynamics::Ground)); the run stopped there.
    Crashed {
        /// s.
        time: f64,
        /// Touchdown speed, m/s (`None`: it was already on the ground).
        speed: Option<f64>,
        /// Tilt at contact, rad.
        tilt: f64,
    },
}

impl Status {
    /// The status as the files name it: `ok`, `nonfinite`, `diverged`,
    /// `crashed`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Completed => "ok",
            Self::NonFinite { .. } => "nonfinite",
            Self::Diverged { .. } => "diverged",
            Self::Crashed { .. } => "crashed",
        }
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
}

/// Sees every logged sample of a run (the log writer, a test, a plot).
pub trait Observer {
    /// Called at each log tick, in order, from `t = 0` to the last tick.
    fn sample(&mut self, sample: &Sample<'_>);
}

impl<F: FnMut(&Sample<'_>)> Observer for F {
    fn sample(&mut self, sample: &Sample<'_>) {
        self(sample);
    }
}

/// An observer that records nothing.
impl Observer for () {
    fn sample(&mut self, _: &Sample<'_>) {}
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
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The plant's parameters.
    pub vehicle: Vehicle,
    /// The world.
    pub environment: Environment,
    /// The controller (the preset cascade or a scheme).
    pub controller: Controller,
    /// The reference.
    pub trajectory: Trajectory,
    /// Step, duration and rates.
    pub clock: Clock,
    /// A run stops as diverged when `‖r − r_d‖` exceeds this, m.
    pub divergence_distance: f64,
    /// Sensors and estimator; `None`: the controller reads the true state.
    pub sensing: Option<Sensing>,
}

impl Simulation {
    /// Runs from `initial` to the end of the clock (or until the state goes
    /// non-finite, diverges or crashes on the ground), showing each log
    /// sample to `observer`.
    ///
    /// Each step the wind is evaluated once at the step's start and held,
    /// with the disturbances, over the RK4 step; the ground contact
    /// projects the state after it ([`Ground`](crate::dynamics::Ground)).
    /// Without wind, aerodynamics and disturbances the step is the paper's
    /// plant alone, [`derivative`].
    ///
    /// Deterministic: the same simulation and initial state give the same
    /// samples, bit for bit.
    pub fn run(&self, initial: State, observer: &mut impl Observer) -> Outcome {
        let clock = &self.clock;
        let dt = clock.dt();
        let mut acc = Accumulator::new();
        let mut state = initial;
        let mut reference = self.trajectory.reference(0.0);
        // A scheme's dynamic blocks carry state: each run starts from a copy.
        let mut controller = self.controller.clone();
        let mut control = ControlOutput::default();
        let mut status = Status::Completed;
        let mut tick: u64 = 0;
        let mut sensing = self
            .sensing
            .as_ref()
            .map(|s| s.start(&initial, self.environment.gravity()));
        let environment = &self.environment;
        let mut wind = environment.wind().map(Wind::new);
        let ground = environment.ground();
        // The paper's plant alone: no air-relative term, no external load.
        let plain = wind.is_none()
            && self.vehicle.aero().is_none()
            && environment.disturbances().is_empty();
        loop {
            let wind_i = wind
                .as_ref()
                .map(|w| w.velocity(clock.time(tick), state.position_i.z));
            // Wind and loads, held over the step that starts here.
            let exogenous = (!plain).then(|| Exogenous {
                wind_i: wind_i.unwrap_or_else(Vector3::zeros),
                loads: Loads::at(environment.disturbances(), clock.time(tick), dt),
            });
            if let Some(s) = sensing.as_mut() {
                let applied = Input {
                    voltages: control.voltages,
                };
                s.update(
                    tick,
                    &state,
                    &applied,
                    &self.vehicle,
                    environment,
                    exogenous.as_ref(),
                );
            }
            if status.is_ok() && tick.is_multiple_of(clock.control_every()) {
                reference = self.trajectory.reference(clock.time(tick));
                let sensed = sensing.as_ref().map_or(&state, SensingRun::estimate);
                control = controller.compute(clock.time(tick), &reference, sensed);
                let error = reference.position().map(|p| (state.position_i - p).norm());
                acc.control(error, control.saturated);
                if let Some(e) = error
                    && e > self.divergence_distance
                {
                    status = Status::Diverged {
                        time: clock.time(tick),
                        position_error: e,
                    };
                }
            }
            acc.state(
                body_z_up_component(&state.attitude_ib),
                state.position_i.z,
                state.velocity_i.norm_squared(),
                state.rotor_speeds.max(),
            );
            let last = tick == clock.steps() || !status.is_ok();
            if tick.is_multiple_of(clock.log_every()) || last {
                observer.sample(&Sample {
                    tick,
                    time: clock.time(tick),
                    state: &state,
                    estimate: sensing.as_ref().map(SensingRun::estimate),
                    reference: &reference,
                    control: &control,
                    probes: controller.probe_values(),
                    wind_i,
                });
            }
            if last {
                break;
            }
            let input = Input {
                voltages: control.voltages,
            };
            let mut next = match &exogenous {
                None => rk4_step(&state, dt, |s| {
                    derivative(s, &input, &self.vehicle, environment)
                }),
                Some(x) => rk4_step(&state, dt, |s| {
                    derivative_with(s, &input, &self.vehicle, environment, x)
                }),
            };
            if let Some(w) = &mut wind {
                w.advance(dt, state.position_i.z);
            }
            if let Some(g) = ground
                && let Some(contact) = g.constrain(&state, &mut next)
            {
                if let Some(speed) = contact.touchdown_speed {
                    acc.touchdown(speed, clock.time(tick + 1));
                }
                if g.crashed(&contact) {
                    status = Status::Crashed {
                        time: clock.time(tick + 1),
                        speed: contact.touchdown_speed,
                        tilt: contact.tilt,
                    };
                }
            }
            if !next.is_finite() {
                status = Status::NonFinite {
                    time: clock.time(tick + 1),
                };
                break;
            }
            acc.rotate(&state.rates_b, &next.rates_b, dt);
            state = next;
            tick += 1;
        }
        let mut summary = acc.finish(
            tick,
            clock.time(tick),
            body_z_up_component(&state.attitude_ib),
            state.velocity_i.norm(),
        );
        summary.estimation = sensing.as_ref().map(SensingRun::summary);
        Outcome {
            status,
            summary,
            final_state: state,
        }
    }
}
