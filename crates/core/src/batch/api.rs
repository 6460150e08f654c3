//! The batch's API: build, step, reset, read.

use nalgebra::Vector4;

use super::block::Block;
use super::block::Command;
use super::kernel::{self, Kernel, Steps};
use super::spec::VehicleSpec;
use crate::dynamics::{RowError, STATE_ROW, State};
use crate::math::lanes::LANES;
use crate::math::real::PerLane;
use crate::params::{ParamError, positive};
use crate::sim::{Outcome, Status, Summary};
use crate::time::whole_ticks;
use crate::trajectory::Reference;

/// Why a batch cannot be built, or a call refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// A parameter is out of range (`dt`, `divergence_distance`,
    /// `control_every`).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// No vehicles.
    #[error("a batch needs at least one vehicle")]
    Empty,
    /// A vehicle uses something the batch engine does not fly.
    #[error("vehicle {vehicle}: {what} is not supported by the batch engine")]
    Unsupported {
        /// Index of the vehicle.
        vehicle: usize,
        /// What it is.
        what: &'static str,
    },
    /// This CPU lacks the kernel build asked for.
    #[error("this CPU lacks the {0} kernel build")]
    Unavailable(Kernel),
    /// A row of [`Batch::reset_to_rows`] that is not a state.
    #[error("state row of vehicle {vehicle}: {error}")]
    Row {
        /// Index of the vehicle.
        vehicle: usize,
        /// What is wrong with it, naming the column.
        error: RowError,
    },
    /// A per-vehicle input of the wrong length.
    #[error("{what}: {got} given for {vehicles} vehicles")]
    Length {
        /// The input.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The batch's.
        vehicles: usize,
    },
}

/// `N` vehicles stepped together (see [`crate::batch`]).
///
/// ```
/// use quatcopter_core::batch::{Batch, VehicleSpec};
/// use quatcopter_core::control::CascadeConfig;
/// use quatcopter_core::dynamics::State;
/// use quatcopter_core::environment::Environment;
/// use quatcopter_core::sim::{Clock, Simulation};
/// use quatcopter_core::trajectory::{Hover, Trajectory};
/// use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};
/// use nalgebra::Vector3;
///
/// let vehicle = Vehicle::new(1.0, Vector3::new(0.025, 0.025, 0.03),
///     RotorGeometry::new(0.17, 0.17, 5e-6, 1e-7).unwrap(),
///     Motor::from_time_constant(1000.0, 0.05).unwrap()).unwrap();
/// let earth = Environment::default();
/// let hover = Trajectory::Hover(Hover { position: Vector3::new(0.0, 0.0, 2.0), yaw: 0.0 });
/// let clock = Clock::new(0.001, 1.0, 10.0, None).unwrap();
/// let sim = Simulation::new(vehicle.clone(), earth.clone(), CascadeConfig::paper(),
///     hover, clock, 50.0, None).unwrap();
/// // Ten vehicles, each a metre further out, each pulled to the hover point.
/// let specs: Vec<_> = (0..10)
///     .map(|i| {
///         let start = State::at_rest(Vector3::new(f64::from(i), 0.0, 2.0),
///                                    vehicle.hover_speed(earth.gravity()));
///         VehicleSpec::from_simulation(&sim, start, 7).unwrap()
///     })
///     .collect();
/// let mut batch = Batch::new(0.001, &specs).unwrap();
/// batch.run(1000);
/// for v in 0..batch.len() {
///     // Each vehicle flew what Simulation::run flies for it, bit for bit.
///     let alone = sim.run(specs[v].initial, &mut ());
///     assert_eq!(batch.outcome(v), alone);
/// }
/// assert!(batch.state(9).position_i.x < 9.0);
/// ```
#[derive(Debug, Clone)]
pub struct Batch {
    blocks: Vec<Block>,
    len: usize,
    dt: f64,
}

impl Batch {
    /// A batch of `specs`, stepped at `dt` (s), every vehicle at its initial
    /// state at time 0.
    ///
    /// # Errors
    /// [`BatchError::Empty`] without vehicles; `sim.dt` unless finite and
    /// positive; `divergence_distance` likewise; `control_every` unless at
    /// least 1; [`BatchError::Unsupported`] for sensing scheduled for
    /// another `dt`.
    pub fn new(dt: f64, specs: &[VehicleSpec]) -> Result<Self, BatchError> {
        positive("sim.dt", dt)?;
        if specs.is_empty() {
            return Err(BatchError::Empty);
        }
        for (vehicle, s) in specs.iter().enumerate() {
            check_spec(vehicle, s, dt)?;
        }
        Ok(Self {
            blocks: specs.chunks(LANES).map(|c| Block::new(c, dt)).collect(),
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
    /// parameters, statistics, bookkeeping; not what lives on the heap: the
    /// sensors and the filter when some vehicle of the block senses, the
    /// disturbance lists, waypoints).
    #[must_use]
    pub fn bytes_per_vehicle() -> usize {
        size_of::<Block>() / LANES
    }

    /// The kernel build this CPU runs (all compute the same bits).
    #[must_use]
    pub fn kernel() -> Kernel {
        Kernel::detect()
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

    /// Each block through `f`, over rayon's threads with the `parallel`
    /// feature.
    fn each_block(&mut self, f: impl Fn(usize, &mut Block) + Sync + Send) {
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            self.blocks
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, b)| f(k, b));
        }
        #[cfg(not(feature = "parallel"))]
        for (k, b) in self.blocks.iter_mut().enumerate() {
            f(k, b);
        }
    }

    /// One step of every flying vehicle.
    pub fn step(&mut self) {
        self.run(1);
    }

    /// `steps` steps of every flying vehicle, each on its trajectory. With
    /// the `parallel` feature the blocks are shared out over rayon's
    /// threads. Same result, bit for bit, as `steps` calls of
    /// [`Batch::step`], whatever the thread count and the kernel build.
    pub fn run(&mut self, steps: u64) {
        let dt = self.dt;
        self.each_block(|k, b| {
            kernel::run(&mut Steps {
                blocks: core::slice::from_mut(b),
                first: k,
                dt,
                steps,
                command: Command::Trajectories,
            });
        });
    }

    /// [`Batch::run`] on one thread with the kernel build `kernel`: for
    /// tests that check that every build computes the same bits.
    ///
    /// # Errors
    /// [`BatchError::Unavailable`] (nothing run) when this CPU lacks it.
    pub fn run_with_kernel(&mut self, kernel: Kernel, steps: u64) -> Result<(), BatchError> {
        let mut w = Steps {
            blocks: &mut self.blocks,
            first: 0,
            dt: self.dt,
            steps,
            command: Command::Trajectories,
        };
        if kernel::run_with(kernel, &mut w) {
            Ok(())
        } else {
            Err(BatchError::Unavailable(kernel))
        }
    }

    /// One step of every flying vehicle with the motor voltages
    /// `voltages[v]` (normalised, clamped to `[0, 1]` as the actuator law's
    /// range, a clamp counting as saturation) held over the step in place of
    /// the cascade: for a front end that flies the motors itself. The world,
    /// the sensors and the checks are as in [`Batch::run`] (a non-finite
    /// voltage stops the vehicle as non-finite); no divergence check (there
    /// is no reference).
    ///
    /// # Errors
    /// [`BatchError::Length`] (nothing stepped) unless there is one voltage
    /// vector per vehicle.
    pub fn step_with_voltages(&mut self, voltages: &[Vector4<f64>]) -> Result<(), BatchError> {
        self.check_len("voltages", voltages.len())?;
        let dt = self.dt;
        self.each_block(|k, b| {
            kernel::run(&mut Steps {
                blocks: core::slice::from_mut(b),
                first: k,
                dt,
                steps: 1,
                command: Command::Voltages(voltages),
            });
        });
        Ok(())
    }

    /// One step of every flying vehicle with its reference `references[v]`
    /// for this step, through the whole cascade in place of its trajectory
    /// (at the vehicle's control ticks; a path's distance to the vehicle is
    /// checked against the divergence distance as on the trajectory).
    ///
    /// # Errors
    /// [`BatchError::Length`] (nothing stepped) unless there is one
    /// reference per vehicle.
    pub fn step_with_references(&mut self, references: &[Reference]) -> Result<(), BatchError> {
        self.check_len("references", references.len())?;
        let dt = self.dt;
        self.each_block(|k, b| {
            kernel::run(&mut Steps {
                blocks: core::slice::from_mut(b),
                first: k,
                dt,
                steps: 1,
                command: Command::References(references),
            });
        });
        Ok(())
    }

    fn check_len(&self, what: &'static str, got: usize) -> Result<(), BatchError> {
        if got == self.len {
            Ok(())
        } else {
            Err(BatchError::Length {
                what,
                got,
                vehicles: self.len,
            })
        }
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
    /// its statistics ([`Batch::outcome`]) cleared, its wind and sensors
    /// started again from its seed.
    ///
    /// # Panics
    /// When an index is out of range.
    pub fn reset(&mut self, vehicles: &[usize]) {
        for &v in vehicles {
            let (b, i) = self.lane_mut(v);
            let initial = b.specs[i].initial;
            b.reset_lane(i, &initial, 0);
        }
    }

    /// Replaces `vehicle`'s spec by `spec` (its vehicle and motor
    /// parameters, world, controller, trajectory, sensors, seed, initial
    /// state) and puts it at `spec.initial`, time 0, as [`Batch::reset`]
    /// does: from then on it flies as the vehicle of a fresh batch of
    /// `spec`, bit for bit (`tests/batch_reset_with.rs`); the other
    /// vehicles are untouched. For a front end that draws each episode's
    /// parameters (domain randomisation) or random streams (`spec.seed`).
    ///
    /// # Errors
    /// What [`Batch::new`] refuses for `spec` at this batch's `dt`, and
    /// [`BatchError::Unsupported`] when `spec` adds or removes sensors
    /// (a vehicle keeps flying on sensors or on the truth); nothing is
    /// changed then.
    ///
    /// # Panics
    /// When the index is out of range.
    pub fn reset_with(&mut self, vehicle: usize, spec: VehicleSpec) -> Result<(), BatchError> {
        check_spec(vehicle, &spec, self.dt)?;
        let dt = self.dt;
        let (b, i) = self.lane_mut(vehicle);
        if b.specs[i].sensing.is_some() != spec.sensing.is_some() {
            return Err(BatchError::Unsupported {
                vehicle,
                what: "adding or removing [sensors] at a reset",
            });
        }
        let mut specs = b.specs.clone();
        specs[i] = spec;
        // Every lane's parameters derived again (the others' to the same
        // bits), the flights kept; then lane `i` started afresh.
        let fresh = Block::new(&specs, dt);
        b.setup = fresh.setup;
        b.law = fresh.law;
        b.circle = fresh.circle;
        b.circling = fresh.circling;
        b.specs = fresh.specs;
        let initial = b.specs[i].initial;
        b.reset_lane(i, &initial, 0);
        Ok(())
    }

    /// `vehicle`'s spec: what it flies since its last
    /// [`Batch::reset_with`] (or since [`Batch::new`]).
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn spec(&self, vehicle: usize) -> &VehicleSpec {
        let (b, i) = self.lane(vehicle);
        &b.specs[i]
    }

    /// Puts `vehicle` at `state`, time 0, as [`Batch::reset`] does (its
    /// initial state for later resets is unchanged).
    ///
    /// # Panics
    /// When the index is out of range.
    pub fn reset_to(&mut self, vehicle: usize, state: &State) {
        let (b, i) = self.lane_mut(vehicle);
        b.reset_lane(i, state, 0);
    }

    /// Puts every vehicle at the state of its row of `rows` (in the order of
    /// [`State::TIMED_COLUMNS`], `N × 18` numbers), at the row's time `t` (a
    /// whole number of steps, ≥ 0), as [`Batch::reset_to`] does; the
    /// quaternion is normalised ([`State::from_row`]).
    ///
    /// # Errors
    /// [`BatchError::Length`] unless `rows` holds `N × 18` numbers;
    /// `state.t` for a time that is not a whole number of steps;
    /// [`BatchError::Row`] for a row that is not a state (a value that is
    /// not finite, a zero quaternion, a negative rotor speed). Nothing is
    /// changed then.
    pub fn reset_to_rows(&mut self, rows: &[f64]) -> Result<(), BatchError> {
        let n = State::TIMED_COLUMNS.len();
        if rows.len() != self.len * n {
            return Err(BatchError::Length {
                what: "state rows (18 numbers a vehicle)",
                got: rows.len(),
                vehicles: self.len,
            });
        }
        let dt = self.dt;
        let mut parsed = Vec::with_capacity(self.len);
        let (rows, _) = rows.as_chunks::<{ STATE_ROW + 1 }>();
        for (vehicle, [t, state @ ..]) in rows.iter().enumerate() {
            let t = *t;
            let state =
                State::from_row(state).map_err(|error| BatchError::Row { vehicle, error })?;
            let tick = if t == 0.0 {
                0
            } else {
                whole_ticks(t / dt).ok_or_else(|| {
                    ParamError::new(
                        "state.t",
                        format!("{t} s is not a whole number of steps of {dt} s"),
                    )
                })?
            };
            parsed.push((tick, state));
        }
        for (v, (tick, state)) in parsed.iter().enumerate() {
            let (b, i) = self.lane_mut(v);
            b.reset_lane(i, state, *tick);
        }
        Ok(())
    }

    /// The state of `vehicle`.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn state(&self, vehicle: usize) -> State {
        let (b, i) = self.lane(vehicle);
        b.state(i)
    }

    /// Every vehicle's state into `out` (`out.len() == self.len()`).
    ///
    /// # Errors
    /// [`BatchError::Length`] when the lengths differ.
    pub fn write_states(&self, out: &mut [State]) -> Result<(), BatchError> {
        self.check_len("states", out.len())?;
        for (v, o) in out.iter_mut().enumerate() {
            *o = self.state(v);
        }
        Ok(())
    }

    /// Every vehicle's time and state into `out`, one row of
    /// [`State::TIMED_COLUMNS`] (18 numbers) a vehicle, row-major, without
    /// allocation: the layout of a NumPy `(N, 18)` array.
    ///
    /// # Errors
    /// [`BatchError::Length`] unless `out` holds `N × 18` numbers.
    pub fn state_rows(&self, out: &mut [f64]) -> Result<(), BatchError> {
        let n = State::TIMED_COLUMNS.len();
        if out.len() != self.len * n {
            return Err(BatchError::Length {
                what: "state rows (18 numbers a vehicle)",
                got: out.len(),
                vehicles: self.len,
            });
        }
        for (v, row) in out.chunks_mut(n).enumerate() {
            row[0] = self.time(v);
            row[1..].copy_from_slice(&self.state(v).to_row());
        }
        Ok(())
    }

    /// The voltages `U1..U4` applied over `vehicle`'s last step.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn voltages(&self, vehicle: usize) -> Vector4<f64> {
        let (b, i) = self.lane(vehicle);
        b.flight.voltages.pick(i)
    }

    /// `vehicle`'s status.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn status(&self, vehicle: usize) -> Status {
        let (b, i) = self.lane(vehicle);
        b.status(i)
    }

    /// Every vehicle's status, in order.
    pub fn statuses(&self) -> impl Iterator<Item = Status> + '_ {
        (0..self.len).map(|v| self.status(v))
    }

    /// `vehicle`'s time, s.
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn time(&self, vehicle: usize) -> f64 {
        let (b, i) = self.lane(vehicle);
        crate::sim::flight::seconds(b.flight.books[i].tick, self.dt)
    }

    /// What `Simulation::run` reports for `vehicle`'s flight so far: the
    /// outcome of the run from its last reset to its current time, as if
    /// that were the end of the clock (its current tick flown as that run's
    /// last: the sensors, the controller on its trajectory and its checks,
    /// the statistics, on a copy; the batch is unchanged). Equal to
    /// `Simulation::run`'s [`Outcome`], bit for bit (`tests/batch.rs`).
    ///
    /// # Panics
    /// When the index is out of range.
    #[must_use]
    pub fn outcome(&self, vehicle: usize) -> Outcome {
        let (b, i) = self.lane(vehicle);
        b.outcome(i, self.dt)
    }

    /// `vehicle`'s run statistics: [`Batch::outcome`]'s summary.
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
        b.specs[i].seed
    }
}

/// What [`Batch::new`] checks of vehicle `vehicle`'s `spec` on a batch
/// stepped at `dt`.
fn check_spec(vehicle: usize, s: &VehicleSpec, dt: f64) -> Result<(), BatchError> {
    positive("divergence_distance", s.divergence_distance)?;
    if s.control_every == 0 {
        return Err(ParamError::new("control_every", "must be at least 1 step").into());
    }
    if let Some(sensing) = &s.sensing
        && sensing.dt().to_bits() != dt.to_bits()
    {
        return Err(BatchError::Unsupported {
            vehicle,
            what: "[sensors] scheduled for another sim.dt",
        });
    }
    Ok(())
}
