//! The physics the firmware flies: one small interface, and its
//! implementation on the batch engine until the world engine lands.
//!
//! [`Physics`] is all the flight loop asks of the simulator: a step with
//! motor inputs from outside, the state, and what the sensors see. Today
//! [`BatchPhysics`] steps `quatcopter_core::batch::Batch` with one vehicle
//! through [`Batch::step_with_voltages`] (the call the Python package
//! uses): RK4 on the full model, the world's ground, wind and drag, the
//! motor inputs held over the step. The world engine's "vehicle flown from
//! outside" step will be one more implementation of the same trait.

use nalgebra::{Vector3, Vector4};
use quatcopter_core::batch::{Batch, BatchError, VehicleSpec};
use quatcopter_core::dynamics::State;
use quatcopter_core::sim::Status;

use crate::sensing::Sensed;

/// A simulated vehicle flown by motor inputs from outside.
pub trait Physics {
    /// The step, s.
    fn dt(&self) -> f64;
    /// Simulated time, s.
    fn time(&self) -> f64;
    /// The true state.
    fn state(&self) -> State;
    /// What a flight controller's sensors see now.
    fn sensed(&self) -> Sensed;
    /// Whether the vehicle still flies (not crashed, not non-finite).
    fn status(&self) -> Status;
    /// One step of `dt` with the motor inputs `inputs` (eq. 6's `U`, in
    /// [0, 1], rotor order of eq. 3) held over it.
    fn step(&mut self, inputs: &Vector4<f64>);
}

/// One vehicle of the batch engine, flown by [`Physics::step`].
///
/// The accelerometer's specific force is `f = R(q)ᵀ (a + g e_z)` with the
/// acceleration `a` the change of velocity over the last step divided by
/// `dt` (a backward difference: it lags the true acceleration by half a
/// step); before the first step, the vehicle is taken at rest (`a = 0`).
#[derive(Debug, Clone)]
pub struct BatchPhysics {
    batch: Batch,
    gravity: f64,
    acceleration_i: Vector3<f64>,
}

impl BatchPhysics {
    /// `spec` stepped at `dt` (s), from its initial state.
    ///
    /// # Errors
    /// What [`Batch::new`] refuses.
    pub fn new(dt: f64, spec: VehicleSpec) -> Result<Self, BatchError> {
        let gravity = spec.environment.gravity();
        Ok(Self {
            batch: Batch::new(dt, &[spec])?,
            gravity,
            acceleration_i: Vector3::zeros(),
        })
    }
}

impl Physics for BatchPhysics {
    fn dt(&self) -> f64 {
        self.batch.dt()
    }

    fn time(&self) -> f64 {
        self.batch.time(0)
    }

    fn state(&self) -> State {
        self.batch.state(0)
    }

    fn sensed(&self) -> Sensed {
        let s = self.batch.state(0);
        let f_i = self.acceleration_i + Vector3::new(0.0, 0.0, self.gravity);
        Sensed {
            position_i: s.position_i,
            velocity_i: s.velocity_i,
            attitude_ib: s.attitude_ib,
            rates_b: s.rates_b,
            specific_force_b: s.attitude_ib.inverse_transform_vector(&f_i),
        }
    }

    fn status(&self) -> Status {
        self.batch.status(0)
    }

    fn step(&mut self, inputs: &Vector4<f64>) {
        let before = self.batch.state(0).velocity_i;
        let t0 = self.batch.time(0);
        self.batch
            .step_with_voltages(core::slice::from_ref(inputs))
            .expect("one voltage vector for the one vehicle");
        let dt = self.batch.time(0) - t0;
        self.acceleration_i = if dt > 0.0 {
            (self.batch.state(0).velocity_i - before) / dt
        } else {
            Vector3::zeros()
        };
    }
}
