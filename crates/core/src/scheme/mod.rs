//! Block-diagram schemes: the controller as the user draws it (the paper's
//! Fig. 2, Simulink- or Xcos-style), built from a scenario file.
//!
//! A scheme is a set of named [`Block`]s with typed ports ([`PortType`]:
//! scalar, 3-vector, 4-vector, quaternion) and [`Wire`]s from output ports
//! to input ports. Its inputs are three built-in blocks: `sensor` (the
//! sensed state), `trajectory` (the reference) and `clock` (time); its
//! output is the one block of kind `output`, whose `voltages` input is what
//! the motors get.
//!
//! [`Scheme::build`] checks the wiring and the types, computes the
//! evaluation order once (a topological sort; wires into a `unit_delay` do
//! not order, so a loop must pass through one) and allocates one buffer for
//! every signal. [`Scheme::compute`] then evaluates the blocks in that order
//! once per control step: a `match` per block, no allocation, no I/O.
//!
//! A scheme built in code (as the scenario crate builds one from
//! `[controller.scheme]`): a `constant` block holding every motor at the
//! hover voltage `u = Ω_h / Ω_idle` (eq. 6 at rest: `Ω = Ω_idle u`), wired
//! to the output. Open loop, a vehicle at rest at the hover speed stays at
//! rest:
//!
//! ```
//! use quatcopter_core::dynamics::State;
//! use quatcopter_core::environment::Environment;
//! use quatcopter_core::scheme::{
//!     Block, BlockSpec, WireEnd, PortType, Scheme, SchemeSpec, Value, Wire,
//! };
//! use quatcopter_core::sim::{Clock, Simulation, Status};
//! use quatcopter_core::trajectory::{Hover, Trajectory};
//! use quatcopter_core::vehicle::{Motor, RotorGeometry, Vehicle};
//! use nalgebra::Vector3;
//!
//! let vehicle = Vehicle::new(1.0, Vector3::new(0.025, 0.025, 0.03),
//!     RotorGeometry::new(0.17, 0.17, 5e-6, 1e-7).unwrap(),
//!     Motor::from_time_constant(1000.0, 0.05).unwrap()).unwrap();
//! let earth = Environment::default();
//! let omega = vehicle.hover_speed(earth.gravity());
//! let u = omega / 1000.0;
//! let end = |s: &str| WireEnd::parse(s).unwrap();
//! let spec = SchemeSpec {
//!     blocks: vec![
//!         BlockSpec {
//!             name: "hold".into(),
//!             block: Block::Constant(Value { ty: PortType::Vector4, data: [u; 4] }),
//!         },
//!         BlockSpec { name: "out".into(), block: Block::Output },
//!     ],
//!     wires: vec![Wire { from: end("hold.out"), to: end("out.voltages") }],
//!     probes: vec![],
//! };
//! let scheme = Scheme::build(&spec).unwrap();
//! let start = Vector3::new(0.0, 0.0, 2.0);
//! let hover = Trajectory::Hover(Hover { position: start, yaw: 0.0 });
//! let clock = Clock::new(0.001, 2.0, 10.0, None).unwrap();
//! let sim = Simulation::new(vehicle, earth, Box::new(scheme), hover, clock, 50.0, None)
//!     .unwrap();
//! let outcome = sim.run(State::at_rest(start, omega), &mut ());
//! assert_eq!(outcome.status, Status::Completed);
//! assert!(outcome.summary.max_position_error.unwrap() < 1e-9);
//! assert!(outcome.summary.max_tilt < 1e-12);
//! ```
//!
//! - [`types`]: port types and the signal buffer layout;
//! - [`block`]: every block kind, its ports and its typing rule;
//! - [`library`]: the blocks' laws, by family, each tested;
//! - [`graph`]: building (validation, order, buffer);
//! - [`preset`]: the preset cascade as a scheme;
//! - `eval`: one control step;
//! - `params`: the tunable numbers, read and set while it flies.

pub mod block;
mod error;
mod eval;
pub mod graph;
pub mod library;
mod params;
pub mod preset;
pub mod types;

pub use block::{Block, OUTPUT_PORTS, Port, PortKind, SENSOR_PORTS, TRAJECTORY_PORTS};
pub use error::{Place, SchemeError};
pub use graph::{BlockSpec, INPUT_BLOCKS, SchemeSpec, Wire, WireEnd};
pub use params::SchemeParameter;
pub use types::{PortType, Value};

/// One block in place: its slots in the signal buffer.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub(crate) name: String,
    pub(crate) block: Block,
    /// Buffer offset of each input (the source's output; slot 0, always
    /// zero, for an unconnected optional input).
    pub(crate) inputs: Box<[usize]>,
    /// Buffer offset of each output.
    pub(crate) outputs: Box<[usize]>,
    /// Width of the first output (the signal width of componentwise blocks).
    pub(crate) width: usize,
    /// Whether the first two inputs are scalars while `width > 1` (a
    /// product's broadcast factor).
    pub(crate) scalar_in: [bool; 2],
    /// `(node, output port)` feeding each input.
    pub(crate) input_sources: Box<[Option<(usize, usize)>]>,
    pub(crate) output_types: Vec<PortType>,
    pub(crate) input_names: Vec<String>,
    pub(crate) output_names: Vec<String>,
}

/// A built scheme, ready to evaluate. Cloning it copies the state of its
/// dynamic blocks (a run starts from a clone).
#[derive(Debug, Clone, PartialEq)]
pub struct Scheme {
    nodes: Vec<Node>,
    order: Box<[usize]>,
    delays: Box<[usize]>,
    signals: Vec<f64>,
    /// Offset of each connected input of the output block (`OUTPUT_PORTS`).
    telemetry: [Option<usize>; OUTPUT_PORTS.len()],
    probes: Vec<(usize, usize)>,
    probe_names: Vec<String>,
    probe_values: Vec<f64>,
}

/// One wired input, for display: `(input port, source block, source port)`.
pub type InputView<'a> = (&'a str, Option<(&'a str, &'a str)>);

/// A block as built, for display (`quatcopter scheme`).
#[derive(Debug, Clone)]
pub struct BlockView<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its kind, parameters included.
    pub block: &'a Block,
    /// Each input and what feeds it.
    pub inputs: Vec<InputView<'a>>,
    /// Each output and its type.
    pub outputs: Vec<(&'a str, PortType)>,
}

impl Scheme {
    /// The blocks in evaluation order (inputs first, output last among
    /// equals).
    #[must_use]
    pub fn blocks(&self) -> Vec<BlockView<'_>> {
        self.order
            .iter()
            .map(|&n| {
                let node = &self.nodes[n];
                BlockView {
                    name: &node.name,
                    block: &node.block,
                    inputs: node
                        .input_names
                        .iter()
                        .zip(node.input_sources.iter())
                        .map(|(p, s)| {
                            (
                                p.as_str(),
                                s.map(|(f, fp)| {
                                    (
                                        self.nodes[f].name.as_str(),
                                        self.nodes[f].output_names[fp].as_str(),
                                    )
                                }),
                            )
                        })
                        .collect(),
                    outputs: node
                        .output_names
                        .iter()
                        .map(String::as_str)
                        .zip(node.output_types.iter().copied())
                        .collect(),
                }
            })
            .collect()
    }

    /// The log column of each probed component (`block.port`, `.x`, ...).
    #[must_use]
    pub fn probe_names(&self) -> &[String] {
        &self.probe_names
    }

    /// The probed values of the last control step, in [`Self::probe_names`]
    /// order.
    #[must_use]
    pub fn probe_values(&self) -> &[f64] {
        &self.probe_values
    }
}

#[cfg(test)]
mod tests;
