//! What one vehicle of a batch is made of.

use super::BatchError;
use crate::control::CascadeConfig;
use crate::dynamics::State;
use crate::environment::Environment;
use crate::sim::Controller;
use crate::sim::Simulation;
use crate::trajectory::Trajectory;
use crate::vehicle::Vehicle;

/// What one vehicle of a batch is: its own vehicle, world, controller,
/// trajectory, initial state and seed.
#[derive(Debug, Clone)]
pub struct VehicleSpec {
    /// The plant's parameters.
    pub vehicle: Vehicle,
    /// The world.
    pub environment: Environment,
    /// The cascade's settings (geodesic attitude error and the clamping
    /// mixer: see [`super::BatchError`]).
    pub controller: CascadeConfig,
    /// The reference it flies.
    pub trajectory: Trajectory,
    /// Where it starts, and where [`super::Batch::reset`] puts it back.
    pub initial: State,
    /// Its seed, kept with the vehicle. The batch flies the paper's plant
    /// and cascade, which draw no random numbers (turbulence and sensor
    /// noise are `Simulation::run`'s); a future noisy kernel derives its
    /// streams from it, as `Simulation::run` does from `sim.seed`.
    pub seed: u64,
    /// The vehicle stops as diverged when `‖r − r_d‖` exceeds this, m.
    pub divergence_distance: f64,
}

impl VehicleSpec {
    /// The vehicle, world, controller, trajectory and divergence distance of
    /// `simulation`, flown from `initial` with `seed`.
    ///
    /// # Errors
    /// [`BatchError::Unsupported`] (naming vehicle 0) when its control rate
    /// is below its step rate (the batch runs the cascade at every step),
    /// when its controller is a scheme, or when it flies on sensors.
    pub fn from_simulation(
        simulation: &Simulation,
        initial: State,
        seed: u64,
    ) -> Result<Self, BatchError> {
        if simulation.clock().control_every() != 1 {
            return Err(BatchError::Unsupported {
                vehicle: 0,
                what: "a control rate below the step rate",
            });
        }
        let unsupported = |what| BatchError::Unsupported { vehicle: 0, what };
        let Controller::Preset(cascade) = simulation.controller() else {
            return Err(unsupported("a block-diagram scheme"));
        };
        if simulation.sensing().is_some() {
            return Err(unsupported("[sensors]"));
        }
        Ok(Self {
            vehicle: simulation.vehicle().clone(),
            environment: simulation.environment().clone(),
            controller: *cascade.config(),
            trajectory: simulation.trajectory().clone(),
            initial,
            seed,
            divergence_distance: simulation.divergence_distance(),
        })
    }
}
