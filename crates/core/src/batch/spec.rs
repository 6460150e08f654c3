//! What one vehicle of a batch is made of, and what the batch can fly.

use super::BatchError;
use crate::control::{Cascade, CascadeConfig};
use crate::dynamics::State;
use crate::environment::Environment;
use crate::params::ParamError;
use crate::sim::{Controller, Fault, Sensing, Simulation};
use crate::time::Clock;
use crate::trajectory::Trajectory;
use crate::vehicle::Vehicle;

/// Whether the batch engine flies `simulation`: everything
/// [`Simulation::run`] flies (the world's wind, gusts, turbulence, drag,
/// ground and disturbances, the sensors and the estimator, every
/// trajectory and mission, controller rates below the step rate) except a
/// block-diagram scheme, which stays single-vehicle. The one place the
/// batch's refusals are decided.
///
/// # Errors
/// [`BatchError::Unsupported`] (vehicle 0) for a scheme.
pub fn flies(simulation: &Simulation) -> Result<(), BatchError> {
    preset(simulation).map(|_| ())
}

/// The cascade `simulation` flies, or why the batch cannot fly it ([`flies`]).
fn preset(simulation: &Simulation) -> Result<&Cascade, BatchError> {
    match simulation.controller() {
        Controller::Preset(cascade) => Ok(cascade),
        Controller::Scheme(_) => Err(BatchError::Unsupported {
            vehicle: 0,
            what: "a block-diagram scheme (schemes fly one vehicle at a time: Simulation::run)",
        }),
    }
}

/// What one vehicle of a batch is: its own vehicle, world, controller,
/// trajectory, initial state, seed, sensors.
#[derive(Debug, Clone)]
pub struct VehicleSpec {
    /// The plant's parameters.
    pub vehicle: Vehicle,
    /// The world (its turbulence drawn from `seed`).
    pub environment: Environment,
    /// The cascade's settings.
    pub controller: CascadeConfig,
    /// The reference it flies.
    pub trajectory: Trajectory,
    /// Where it starts, and where [`super::Batch::reset`] puts it back.
    pub initial: State,
    /// The seed of every random stream of the vehicle: the turbulence's and
    /// the sensors', as `Simulation::run` draws them from `sim.seed` (the
    /// seeds inside `environment` and `sensing` are replaced by it).
    pub seed: u64,
    /// The vehicle stops as diverged when `‖r − r_d‖` exceeds this, m.
    pub divergence_distance: f64,
    /// The controller runs every this many steps (1: every step).
    pub control_every: u64,
    /// Sensors and estimator (scheduled in steps of the batch's `dt`);
    /// `None`: the controller reads the true state.
    pub sensing: Option<Sensing>,
    /// The failures scheduled (`sim/faults.rs`; the sensors' are in
    /// `sensing` too, in its ticks).
    pub faults: Vec<Fault>,
}

impl VehicleSpec {
    /// The vehicle, world, controller, trajectory, controller rate,
    /// sensing and divergence distance of `simulation`, flown from `initial`
    /// with every random stream drawn from `seed` (the simulation's own
    /// `sim.seed` gives its run exactly).
    ///
    /// # Errors
    /// What [`flies`] refuses.
    pub fn from_simulation(
        simulation: &Simulation,
        initial: State,
        seed: u64,
    ) -> Result<Self, BatchError> {
        let cascade = preset(simulation)?;
        Ok(Self {
            vehicle: simulation.vehicle().clone(),
            environment: simulation.environment().with_seed(seed),
            controller: *cascade.config(),
            trajectory: simulation.trajectory().clone(),
            initial,
            seed,
            divergence_distance: simulation.divergence_distance(),
            control_every: simulation.clock().control_every(),
            sensing: simulation.sensing().map(|s| s.with_seed(seed)),
            faults: simulation.faults().to_vec(),
        })
    }

    /// The world, its turbulence drawn from [`VehicleSpec::seed`].
    #[must_use]
    pub fn seeded_environment(&self) -> Environment {
        self.environment.with_seed(self.seed)
    }

    /// The sensing, its noise drawn from [`VehicleSpec::seed`].
    #[must_use]
    pub fn seeded_sensing(&self) -> Option<Sensing> {
        self.sensing.as_ref().map(|s| s.with_seed(self.seed))
    }

    /// This vehicle as one [`Simulation`] on `clock` (whose control rate is
    /// replaced by [`VehicleSpec::control_every`]): the run the batch flies
    /// for it.
    ///
    /// # Errors
    /// A [`ParamError`] when `clock` cannot hold the controller rate or the
    /// sensing's schedule, or the divergence distance is out of range.
    pub fn simulation(&self, clock: Clock) -> Result<Simulation, ParamError> {
        let dt = clock.dt();
        let control_rate = 1.0 / (self.control_every as f64 * dt);
        let log_rate = 1.0 / (clock.log_every() as f64 * dt);
        let clock = Clock::new(dt, clock.duration(), log_rate, Some(control_rate))?;
        Simulation::new(
            self.vehicle.clone(),
            self.seeded_environment(),
            self.controller,
            self.trajectory.clone(),
            clock,
            self.divergence_distance,
            self.seeded_sensing(),
        )?
        .with_faults(self.faults.clone())
    }
}
