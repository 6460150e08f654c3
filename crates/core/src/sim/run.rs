//! The simulation loop and what it reports.

use nalgebra::Vector3;

use super::summary::Summary;
use super::{Clock, Run, Sensing};
use crate::control::{ControlOutput, Controller};
use crate::dynamics::State;
use crate::environment::Environment;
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
