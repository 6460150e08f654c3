//! # quatcopter-sweep
//!
//! A Monte Carlo study of one scenario: the same scenario flown many
//! times, each run with its own seed and parameters drawn from ranges; its
//! table (`sweep.csv`) and statistics (`sweep.json`). The command line's
//! `quatcopter sweep` is a thin wrapper over it, as are the Python and Ray
//! front ends.
//!
//! Run `i` (0-based) of `N` flies the scenario with `sim.seed = seed + i`
//! (wrapping), so every random source of the run (wind, sensor noise)
//! differs from run to run, and with each [`Vary`] spec's key drawn
//! uniformly from its range: `KEY=LO..HI` sets the value at `KEY`,
//! `KEY*=LO..HI` scales the number (or every number of the array) at `KEY`
//! by a factor (`vehicle.inertia*=0.9..1.1`). Keys are the scenario
//! format's (`docs/scenario.md`); a run's scenario is the base with the
//! drawn values set through [`quatcopter_scenario::Scenario::with_seed`],
//! validated as a file would be, so defaults that derive from a varied key
//! follow it (a heavier vehicle starts at its own hover speed), and a
//! factor scales the value `quatcopter check` prints. The draws come from
//! their own stream (ChaCha8 seeded with the scenario's `sim.seed`, stream
//! [`SWEEP_STREAM`]), in run order: the table is the same whatever the
//! number of cores, and any range of runs draws what the whole sweep draws
//! for it ([`Plan::draws`]).
//!
//! The specs are resolved against the scenario once ([`Ranges`]: each key
//! checked, each factor's base value read; the Python environments' domain
//! randomisation builds its episodes from the same [`Ranges`]).
//! [`Plan::backend`] validates every run before any flies (a drawn value
//! that is not physical stops the sweep with the run, the values and the
//! key, before anything is written) and picks the [`Backend`]; [`Plan::fly`]
//! flies any range of runs, [`CHUNK`] at a time, and gives their rows,
//! exactly those the whole sweep gives: chunks flown apart (as Ray tasks)
//! assemble the same table in run order. Nothing is held for the whole
//! sweep but its rows.
//!
//! Backends: [`Backend::Batch`] flies the runs together in the batch engine
//! ([`quatcopter_core::batch`]: the runs in SIMD lanes, blocks of lanes
//! over the cores); [`Backend::Simulation`] flies each run by
//! `Simulation::run`, the runs over the cores; [`Backend::Auto`] takes the
//! batch when every run can fly in it (the core decides, `backend.rs`) and
//! all runs share one `sim.dt` and number of steps (everything but a
//! block-diagram scheme flies in it: the world, sensors, missions). Both
//! write the same table, bit for bit: each vehicle of the batch runs its
//! single run's code (`crates/cli/tests/suite/sweep_engine.rs`).
//!
//! ```
//! use quatcopter_sweep::{Backend, Plan, Vary, csv};
//! let base = quatcopter_scenario::parse(quatcopter_scenario::EXAMPLE, "hover.toml").unwrap();
//! let vary = vec![Vary::parse("vehicle.mass=0.9..1.1").unwrap()];
//! let plan = Plan::new(base, vary, 4, quatcopter_sweep::MAX_RUNS).unwrap();
//! let backend = plan.backend(Backend::Auto, &|_| {}).unwrap();
//! assert_eq!(backend, Backend::Batch);
//! let all = plan.fly(0..4, backend, &|_| {}).unwrap();
//! let mut parts = plan.fly(0..1, backend, &|_| {}).unwrap();
//! parts.extend(plan.fly(1..4, backend, &|_| {}).unwrap());
//! assert_eq!(csv(&plan, &all), csv(&plan, &parts));
//! assert!(csv(&plan, &all).starts_with("run,seed,vehicle.mass,status,"));
//! ```

mod backend;
mod error;
mod plan;
mod ranges;
mod run;
mod stats;
mod table;
mod vary;

pub use backend::Backend;
pub use error::{SweepError, drawn};
pub use plan::{CHUNK, MAX_RUNS, Plan, SWEEP_STREAM};
pub use ranges::Ranges;
pub use run::{Draw, Row};
pub use stats::{Aggregate, Failures, Metrics, Stats};
pub use table::{csv, header, line};
pub use vary::{Vary, VaryKind};
