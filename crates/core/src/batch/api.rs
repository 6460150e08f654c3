//! The batch's API: build, step, reset, read.

use super::kernel;
use super::lanes::{LANES, V};
use super::soa::Block;
use super::spec::VehicleSpec;
use crate::control::{Allocation, AttitudeError};
use crate::dynamics::State;
use crate::math::quaternion::body_z_up_component;
use crate::params::{ParamError, positive};
use crate::sim::{Outcome, Status, Summary};
use nalgebra::Vector4;

/// Why a batch cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// A parameter is out of range (`dt`, `divergence_distance`).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// No vehicles.
    #[error("a batch needs at least one vehicle")]
    Empty,
    /// A vehicle's controller uses a setting the batch kernel does not have.
    #[error("vehicle {vehicle}: {what} is not supported by the batch engine")]
    Unsupported {
        /// Index of the vehicle.
        vehicle: usize,
        /// The setting.
        what: &'static str,
    },
}

/// Where a vehicle of a batch is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VehicleStatus {
    /// Flying (or done flying without a problem).
    Flying,
    /// The state went non-finite in the step ending at `time` [s] (since
    /// the last reset); the vehicle keeps its last finite state.
    NonFinite {
        /// s.
        time: f64,
    },
    /// `‖r − r_d‖` exceeded the divergence distance at `time` [s].
    Diverged {
        /// s.
        time: f64,
        /// m.
        position_error: f64,
    },
}

impl VehicleStatus {
    /// Whether the vehicle is still stepped.
    #[must_use]
    pub fn is_flying(&self) -> bool {
        matches!(self, Self::Flying)
    }

    /// The status as the files name it, as [`Status::name`]: `ok` (flying),
    /// `nonfinite`, `diverged`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        Status::from(*self).name()
    }
}

/// `Flying` is [`Status::Completed`] (the run so far ended well); the others
/// carry over.
impl From<VehicleStatus> for Status {
    fn from(s: VehicleStatus) -> Self {
        match s {
            VehicleStatus::Flying => Self::Completed,
            VehicleStatus::NonFinite { time } => Self::NonFinite { time },
            VehicleStatus::Diverged {
                time,
                position_error,
            } => Self::Diverged {
                time,
                position_error,
            },
        }
    }
}

/// `N` vehicles stepped together (see [`crate::batch`]).
#[derive(Debug, Clone)]
pub struct Batch {
    blocks: Vec<Block>,
    len: usize,
    dt: f64,
}

impl Batch {
    /// A batch of `specs`, stepped at `dt` [s], every vehicle at its initial
    /// state at time 0.
    ///
    /// # Errors
    /// [`BatchError::Empty`] without vehicles; `sim.dt` unless finite and
    /// positive; `divergence_distance` likewise; [`BatchError::Unsupported`]
    /// for the `paper` attitude error, the prioritised mixer, wind,
    /// aerodynamics, ground contact or disturbances (the batch flies the
    /// paper's plant).
    pub fn new(dt: f64, specs: &[VehicleSpec]) -> Result<Self, BatchError> {
        positive("sim.dt", dt)?;
        if specs.is_empty() {
            return Err(BatchError::Empty);
        }
        for (vehicle, s) in specs.iter().enumerate() {
            positive("divergence_distance", s.divergence_distance)?;
            if s.controller.attitude_error != AttitudeError::Geodesic {
                return Err(BatchError::Unsupported {
                    vehicle,
                    what: "attitude_error = \"paper\"",
                });
            }
            if s.controller.allocation != Allocation::Clamp {
                return Err(BatchError::Unsupported {
                    vehicle,
                    what: "the prioritized mixer",
                });
            }
            let world = [
                (s.environment.wind().is_some(), "[wind]"),
                (s.vehicle.aero().is_some(), "[aero]"),
                (s.environment.ground().is_some(), "[ground]"),
                (!s.environment.disturbances().is_empty(), "[[disturbance]]"),
            ];
            if let Some((_, what)) = world.into_iter().find(|(on, _)| *on) {
                return Err(BatchError::Unsupported { vehicle, what });
            }
        }
        Ok(Self {
            blocks: specs.chunks(LANES).map(Block::new).collect(),
            len: specs.len(),
            dt,
        })
    }

    /// Number of vehicles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none (never: [`Batch::new`] refuses).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The step, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Memory per vehicle, bytes: one block's size over [`LANES`] (state,
    /// parameters, reference, voltages, bookkeeping, trajectory; not the
    /// heap-held waypoints of waypoint trajectories).
    #[must_use]
    pub fn bytes_per_vehicle() -> usize {
        size_of::<Block>() / LANES
    }

    /// The kernel build this CPU runs: `"avx512f"`, `"avx2"` or
    /// `"baseline"` (all compute the same bits).
    #[must_use]
    pub fn kernel() -> &'static str {
        kernel::kernel_name()
    }

    /// Threads [`Batch::run`] shares the blocks over (1 without the
    /// `parallel` feature).
    #[must_use]
    pub fn threads() -> usize {
        #[cfg(feature = "parallel")]
        {
            rayon::current_num_threads()
        }
        #[cfg(not(feature = "parallel"))]
        {
            1
        }
    }

    /// One step of every flying vehicle.
    pub fn step(&mut self) {
        self.run(1);
    }

    /// `steps` steps of every flying vehicle. With the `parallel` feature the
    /// blocks are shared out over rayon's threads. Same result, bit for bit,
    /// as `steps` calls of [`Batch::step`], whatever the thread count.
    pub fn run(&mut self, steps: u64) {
        let dt = self.dt;
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            self.blocks
                .par_chunks_mut(1)
                .for_each(|b| kernel::run_blocks(b, dt, steps));
        }
        #[cfg(not(feature = "parallel"))]
        kernel::run_blocks(&mut self.blocks, dt, steps);
    }

    /// One step of every flying vehicle with the motor voltages
    /// `voltages[v]` (normalised, `U ∈ [0, 1]` as eq. 6 expects) held over
    /// the step, in place of the cascade: for a front end that flies the
    /// motors itself. The plant step is `rk4_step` of
    /// [`crate::dynamics::derivative`], bit for bit. No divergence check
    /// (there is no reference); a non-finite result stops the vehicle.
    ///
    /// # Panics
    /// When `voltages.len() != self.len()`.
    pub fn step_with_voltages(&mut self, voltages: &[Vector4<f64>]) {
        assert_eq!(voltages.len(), self.len, "one voltage vector per vehicle");
        let dt = self.dt;
        let run = |(b, u): (&mut Block, &[Vector4<f64>])| {
            let lane = |i: usize| &u[i.min(u.len() - 1)];
            let u: [V; 4] = core::array::from_fn(|r| V(core::array::from_fn(|i| lane(i)[r])));
            kernel::step_open(b, dt, &u);
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            self.blocks
                .par_iter_mut()
                .zip(voltages.par_chunks(LANES))
                .for_each(run);
        }
        #[cfg(not(feature = "parallel"))]
        self.blocks
            .iter_mut()
            .zip(voltages.chunks(LANES))
            .for_each(run);
    }

    /// `run` on one thread with the kernel build named `kernel`
    /// (`"avx512f"`, `"avx2"`, `"baseline"`; the baseline when the CPU lacks
    /// the one named), returning the build it used: for tests that check
    /// that every build computes the same bits.
    #[doc(hidden)]
    pub fn run_with_kernel(&mut self, kernel: &str, steps: u64) -> &'static str {
        kernel::run_blocks_with(kernel, &mut self.blocks, self.dt, steps)
    }

    fn lane(&self, vehicle: usize) -> (&Block, usize) {
        assert!(
            vehicle < self.len,
            "vehicle {vehicle} of a batch of {}",
            self.len
        );
        (&self.blocks[vehicle / LANES], vehicle % LANES)
    }

    fn lane_mut(&mut self, vehicle: usize) -> (&mut Block, usize) {
        assert!(
            vehicle < self.len,
            "vehicle {vehicle} of a batch of {}",
            self.len
        );
        (&mut self.blocks[vehicle / LANES], vehicle % LANES)
    }

    /// Puts each of `vehicles` back at its initial state, time 0, flying,
    /// its statistics ([`Batch::outcome`]) cleared.
    ///
    /// # Panics
    /// When an index is out of range.
    pub fn reset(&mut self, vehicles: &[usize]) {
        for &v in vehicles {
            let (b, i) = self.lane_mut(v);
            let initial = b.initial[i];
            b.reset_lane(i, &initial);
        }
    }

    /// Puts `vehicle` at `state`, time 0, flying, its statistics cleared
    /// (its initial state for
    /// later [`Batch::reset`]s is unchanged).
    ///
    /// # Panics
    /// When the index is out of range.
    pub fn reset_to(&mut self, vehicle: usize, state: &State) {
        let (b, i) = self.lane_mut(vehicle);
        b.reset_lane(i, state);
    }

    /// The state of `vehicle`.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn state(&self, vehicle: usize) -> State {
        let (b, i) = self.lane(vehicle);
        b.get_state(i)
    }

    /// Every vehicle's state into `out` (`out.len() == self.len()`).
    ///
    /// # Panics
    /// When the lengths differ.
    pub fn write_states(&self, out: &mut [State]) {
        assert_eq!(out.len(), self.len, "one state per vehicle");
        for (v, o) in out.iter_mut().enumerate() {
            *o = self.state(v);
        }
    }

    /// The voltages `U1..U4` the controller applied over `vehicle`'s last step.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn voltages(&self, vehicle: usize) -> Vector4<f64> {
        let (b, i) = self.lane(vehicle);
        b.get_voltages(i)
    }

    /// `vehicle`'s status.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn status(&self, vehicle: usize) -> VehicleStatus {
        let (b, i) = self.lane(vehicle);
        b.status[i]
    }

    /// `vehicle`'s time since its last reset, s.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn time(&self, vehicle: usize) -> f64 {
        let (b, i) = self.lane(vehicle);
        b.tick[i] as f64 * self.dt
    }

    /// What `Simulation::run` reports for `vehicle`'s flight so far: the
    /// outcome of a run from its last reset to its current time, as if that
    /// were the end of the clock.
    ///
    /// The status is the vehicle's ([`VehicleStatus`] into [`Status`]),
    /// except that a flying vehicle also gets `Simulation::run`'s check at
    /// its last tick: one whose `‖r − r_d‖` now exceeds its divergence
    /// distance is reported diverged now (the batch itself is unchanged).
    ///
    /// The summary's tracked fields equal `Simulation::run`'s to rounding
    /// (`tests/batch.rs`: 1e-9 relative): `rms_position_error`,
    /// `max_position_error`, `final_position_error` (over the control steps
    /// with a desired position, ticks 0 to the last included), `max_tilt`,
    /// `min_altitude` (over the states of those ticks), `final_tilt`,
    /// `final_speed`, `steps` and `simulated_time`. Not tracked, left at
    /// their defaults: `total_rotation` (zero), `max_speed`,
    /// `max_rotor_speed`, `saturated_fraction` (0), `touchdown_speed`,
    /// `touchdown_time`, `estimation` (`None`; the batch has no ground nor
    /// sensors).
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn outcome(&self, vehicle: usize) -> Outcome {
        let (b, i) = self.lane(vehicle);
        let state = b.get_state(i);
        let up = body_z_up_component(&state.attitude_ib);
        let tick = b.tick[i];
        let time = tick as f64 * self.dt;
        let mut stats = b.stats.lane(i);
        let mut status = Status::from(b.status[i]);
        if b.status[i].is_flying() {
            // The sample `Simulation::run` takes at its last tick.
            let error = b.trajectory[i]
                .reference(time)
                .position()
                .map(|p| (state.position_i - p).norm());
            // The batch tracks no saturation, speed or rotor envelope:
            // those summary fields stay at their defaults.
            stats.control(error, false);
            stats.state(up, state.position_i.z, 0.0, 0.0);
            if let Some(e) = error
                && e > b.params.divergence.0[i]
            {
                status = Status::Diverged {
                    time,
                    position_error: e,
                };
            }
        }
        Outcome {
            status,
            summary: stats.finish(tick, time, up, state.velocity_i.norm()),
            final_state: state,
        }
    }

    /// `vehicle`'s run statistics: [`Batch::outcome`]'s summary (which
    /// fields it tracks, and which it leaves at their defaults, is said
    /// there).
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn summary(&self, vehicle: usize) -> Summary {
        self.outcome(vehicle).summary
    }

    /// `vehicle`'s seed.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn seed(&self, vehicle: usize) -> u64 {
        let (b, i) = self.lane(vehicle);
        b.seed[i]
    }
}
