//! Building a scheme: names, wires, types, the evaluation order (once, at
//! load) and the signal buffer.

use std::collections::HashMap;

use super::block::{Block, OUTPUT_PORTS, Port};
use super::error::{Place, SchemeError};
use super::types::PortType;
use super::{Node, Scheme};

/// One end of a wire: `block.port`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WireEnd {
    /// Block name.
    pub block: String,
    /// Port name.
    pub port: String,
}

impl WireEnd {
    /// `block.port` split at its first dot (`None` without one).
    #[must_use]
    pub fn parse(s: &str) -> Option<Self> {
        let (b, p) = s.split_once('.')?;
        (!b.is_empty() && !p.is_empty()).then(|| Self {
            block: b.to_owned(),
            port: p.to_owned(),
        })
    }
}

impl core::fmt::Display for WireEnd {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}.{}", self.block, self.port)
    }
}

/// A wire from an output port to an input port.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Wire {
    /// The output it reads.
    pub from: WireEnd,
    /// The input it feeds.
    pub to: WireEnd,
}

/// A named block.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockSpec {
    /// Unique; not `sensor`, `trajectory` or `clock` (the scheme's inputs).
    pub name: String,
    /// Kind, parameters, initial state.
    pub block: Block,
}

/// A scheme as written: blocks (one of them of kind `output`), wires, and
/// the block outputs to log.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SchemeSpec {
    /// The user's blocks.
    pub blocks: Vec<BlockSpec>,
    /// Every wire.
    pub wires: Vec<Wire>,
    /// Outputs to log (`block.port`).
    pub probes: Vec<WireEnd>,
}

/// The scheme's input blocks, added by the builder.
pub const INPUT_BLOCKS: [&str; 3] = ["sensor", "trajectory", "clock"];

fn names(ports: &[Port]) -> String {
    ports
        .iter()
        .map(|p| p.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// What feeds an input: `(source node, its output port, the wire's index)`.
type Source = (usize, usize, usize);

/// Slots `0..4` always hold zero: where an unconnected optional input reads.
const ZERO: usize = 0;

impl Scheme {
    /// Checks and builds `spec` for a control period `dt` (s).
    ///
    /// # Errors
    /// A [`SchemeError`] naming the block and port: a duplicate or reserved
    /// name, a wire from or to an unknown block or port, two wires into one
    /// input, an unconnected input, a type mismatch, an algebraic loop (a
    /// cycle of wires through no `unit_delay`), no `output` block, an
    /// unknown probe.
    pub fn build(spec: &SchemeSpec) -> Result<Self, SchemeError> {
        let mut blocks: Vec<(String, Block, Option<usize>)> = vec![
            ("sensor".into(), Block::Sensor, None),
            ("trajectory".into(), Block::Trajectory, None),
            ("clock".into(), Block::Clock, None),
        ];
        let mut index: HashMap<String, usize> = HashMap::new();
        for (i, n) in INPUT_BLOCKS.iter().enumerate() {
            index.insert((*n).to_owned(), i);
        }
        let mut output = None;
        for (i, b) in spec.blocks.iter().enumerate() {
            if INPUT_BLOCKS.contains(&b.name.as_str()) {
                return Err(SchemeError::new(
                    Place::Block(i),
                    format!(
                        "block name `{}` is reserved for the scheme's input of that name",
                        b.name
                    ),
                ));
            }
            if index.insert(b.name.clone(), blocks.len()).is_some() {
                return Err(SchemeError::new(
                    Place::Block(i),
                    format!("two blocks are named `{}`", b.name),
                ));
            }
            if matches!(b.block, Block::Output) {
                if output.is_some() {
                    return Err(SchemeError::new(
                        Place::Block(i),
                        "a scheme has one output block",
                    ));
                }
                output = Some(blocks.len());
            }
            blocks.push((b.name.clone(), b.block.clone(), Some(i)));
        }
        let Some(output) = output else {
            return Err(SchemeError::new(
                Place::Block(spec.blocks.len().saturating_sub(1)),
                "the scheme has no output block (its `voltages` input is the controller's output)",
            ));
        };
        let place_of = |node: usize| Place::Block(blocks[node].2.unwrap_or(0));
        let in_ports: Vec<Vec<Port>> = blocks.iter().map(|b| b.1.inputs()).collect();
        let out_ports: Vec<Vec<Port>> = blocks.iter().map(|b| b.1.outputs()).collect();

        // Wires: (source node, source port) for each input, and which wire.
        let mut sources: Vec<Vec<Option<Source>>> =
            in_ports.iter().map(|p| vec![None; p.len()]).collect();
        for (w, wire) in spec.wires.iter().enumerate() {
            let at = Place::Wire(w);
            let find = |name: &str| {
                index.get(name).copied().ok_or_else(|| {
                    SchemeError::new(
                        at,
                        format!("no block named `{name}` (wire {} → {})", wire.from, wire.to),
                    )
                })
            };
            let to = find(&wire.to.block)?;
            let to_port = in_ports[to]
                .iter()
                .position(|p| p.name == wire.to.port)
                .ok_or_else(|| {
                    SchemeError::new(
                        at,
                        format!(
                            "block `{}` ({}) has no input `{}`; its inputs: {}",
                            wire.to.block,
                            blocks[to].1.kind_name(),
                            wire.to.port,
                            if in_ports[to].is_empty() {
                                "none".into()
                            } else {
                                names(&in_ports[to])
                            }
                        ),
                    )
                })?;
            let from = find(&wire.from.block)?;
            let from_port = out_ports[from]
                .iter()
                .position(|p| p.name == wire.from.port)
                .ok_or_else(|| {
                    SchemeError::new(
                        at,
                        format!(
                            "block `{}` ({}) has no output `{}`; its outputs: {}",
                            wire.from.block,
                            blocks[from].1.kind_name(),
                            wire.from.port,
                            if out_ports[from].is_empty() {
                                "none".into()
                            } else {
                                names(&out_ports[from])
                            }
                        ),
                    )
                })?;
            if let Some((_, _, first)) = sources[to][to_port] {
                return Err(SchemeError::new(
                    at,
                    format!(
                        "input `{}` of block `{}` has two wires: from `{}` and from `{}`",
                        wire.to.port, wire.to.block, spec.wires[first].from, wire.from
                    ),
                ));
            }
            sources[to][to_port] = Some((from, from_port, w));
        }
        for (n, ports) in in_ports.iter().enumerate() {
            for (p, port) in ports.iter().enumerate() {
                if sources[n][p].is_none() && !port.optional {
                    return Err(SchemeError::new(
                        place_of(n),
                        format!(
                            "input `{}` of block `{}` ({}) is not connected",
                            port.name,
                            blocks[n].0,
                            blocks[n].1.kind_name()
                        ),
                    ));
                }
            }
        }

        let order = topological_order(&blocks, &sources).map_err(|cycle| {
            let path: Vec<String> = cycle.iter().map(|&(n, _)| format!("`{}`", blocks[n].0)).collect();
            let wires: Vec<String> = cycle
                .iter()
                .map(|&(n, w)| {
                    let wire = &spec.wires[w];
                    let _ = n;
                    format!("{} → {}", wire.from, wire.to)
                })
                .collect();
            SchemeError::new(
                place_of(cycle[0].0),
                format!(
                    "algebraic loop through {} → `{}` ({}): a cycle of wires with no unit_delay in it",
                    path.join(" → "),
                    blocks[cycle[0].0].0,
                    wires.join(", ")
                ),
            )
        })?;

        // Types, in evaluation order (a delay's input is checked after).
        let mut types: Vec<Option<Vec<PortType>>> = vec![None; blocks.len()];
        let check = |n: usize, types: &Vec<Option<Vec<PortType>>>, skip_missing: bool| {
            let ins: Vec<Option<PortType>> = sources[n]
                .iter()
                .map(|s| s.and_then(|(f, fp, _)| types[f].as_ref().map(|t| t[fp])))
                .collect();
            if skip_missing
                && ins
                    .iter()
                    .zip(&sources[n])
                    .any(|(t, s)| t.is_none() && s.is_some())
            {
                return blocks[n].1.resolve(&vec![None; ins.len()]);
            }
            blocks[n].1.resolve(&ins)
        };
        let mismatch =
            |n: usize, (i, want): (usize, String), types: &Vec<Option<Vec<PortType>>>| {
                let (f, fp, w) = sources[n][i].expect("typed inputs are connected");
                let got = types[f].as_ref().map_or(PortType::Scalar, |t| t[fp]);
                SchemeError::new(
                    Place::Wire(w),
                    format!(
                        "input `{}` of block `{}` ({}) takes a {want}, but `{}.{}` is a {got}",
                        in_ports[n][i].name,
                        blocks[n].0,
                        blocks[n].1.kind_name(),
                        blocks[f].0,
                        out_ports[f][fp].name
                    ),
                )
            };
        for &n in &order {
            let delay = blocks[n].1.breaks_loops();
            let t = check(n, &types, delay).map_err(|e| mismatch(n, e, &types))?;
            types[n] = Some(t);
        }
        for &n in &order {
            if blocks[n].1.breaks_loops() {
                check(n, &types, false).map_err(|e| mismatch(n, e, &types))?;
            }
        }

        // Slots: four zeros, then every output port in node order.
        let mut offsets: Vec<Vec<usize>> = Vec::with_capacity(blocks.len());
        let mut next = 4;
        for t in &types {
            let t = t.as_ref().expect("every node is typed");
            offsets.push(
                t.iter()
                    .map(|ty| {
                        let at = next;
                        next += ty.width();
                        at
                    })
                    .collect(),
            );
        }
        let mut signals = vec![0.0; next];
        // Quaternion outputs start at the identity, so that nothing reads a
        // zero quaternion.
        for (n, t) in types.iter().enumerate() {
            for (p, ty) in t.as_ref().expect("typed").iter().enumerate() {
                if *ty == PortType::Quaternion {
                    signals[offsets[n][p]] = 1.0;
                }
            }
        }

        let mut nodes = Vec::with_capacity(blocks.len());
        for (n, (name, block, _)) in blocks.iter().enumerate() {
            let t = types[n].as_ref().expect("typed");
            let width = t.first().map_or(1, |ty| ty.width());
            let inputs: Box<[usize]> = sources[n]
                .iter()
                .map(|s| s.map_or(ZERO, |(f, fp, _)| offsets[f][fp]))
                .collect();
            let scalar_in = core::array::from_fn(|k| {
                width > 1
                    && sources[n]
                        .get(k)
                        .copied()
                        .flatten()
                        .is_some_and(|(f, fp, _)| {
                            types[f].as_ref().expect("typed")[fp] == PortType::Scalar
                        })
            });
            nodes.push(Node {
                name: name.clone(),
                scalar_in,
                block: block.clone(),
                inputs,
                outputs: offsets[n].clone().into(),
                width,
                input_sources: sources[n]
                    .iter()
                    .map(|s| s.map(|(f, fp, _)| (f, fp)))
                    .collect(),
                output_types: t.clone(),
                input_names: in_ports[n].iter().map(|p| p.name.clone()).collect(),
                output_names: out_ports[n].iter().map(|p| p.name.clone()).collect(),
            });
        }

        let mut telemetry = [None; OUTPUT_PORTS.len()];
        for (i, s) in sources[output].iter().enumerate() {
            telemetry[i] = s.map(|(f, fp, _)| offsets[f][fp]);
        }

        let mut probes = Vec::new();
        let mut probe_names = Vec::new();
        for (i, p) in spec.probes.iter().enumerate() {
            let at = Place::Probe(i);
            let n = *index.get(&p.block).ok_or_else(|| {
                SchemeError::new(at, format!("probe `{p}`: no block named `{}`", p.block))
            })?;
            let fp = out_ports[n]
                .iter()
                .position(|o| o.name == p.port)
                .ok_or_else(|| {
                    SchemeError::new(
                        at,
                        format!(
                            "probe `{p}`: block `{}` ({}) has no output `{}`; its outputs: {}",
                            p.block,
                            blocks[n].1.kind_name(),
                            p.port,
                            names(&out_ports[n])
                        ),
                    )
                })?;
            let ty = types[n].as_ref().expect("typed")[fp];
            probes.push((offsets[n][fp], ty.width()));
            for c in ty.components() {
                probe_names.push(format!("{p}{c}"));
            }
        }

        let delays = order
            .iter()
            .copied()
            .filter(|&n| blocks[n].1.breaks_loops())
            .collect();
        Ok(Self {
            nodes,
            order: order.into(),
            delays,
            signals,
            telemetry,
            probe_values: vec![0.0; probe_names.len()],
            probes,
            probe_names,
        })
    }
}

/// Kahn's algorithm over the wires that order evaluation (all but those into
/// a unit delay), ties broken by declaration order. On a cycle, the nodes
/// and wires of one cycle: `(node, wire into the next node)`.
fn topological_order(
    blocks: &[(String, Block, Option<usize>)],
    sources: &[Vec<Option<Source>>],
) -> Result<Vec<usize>, Vec<(usize, usize)>> {
    let n = blocks.len();
    let mut indegree = vec![0usize; n];
    let mut consumers: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (to, s) in sources.iter().enumerate() {
        if blocks[to].1.breaks_loops() {
            continue;
        }
        for (from, _, _) in s.iter().flatten() {
            indegree[to] += 1;
            consumers[*from].push(to);
        }
    }
    let mut ready: std::collections::BTreeSet<usize> =
        (0..n).filter(|&i| indegree[i] == 0).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(i) = ready.pop_first() {
        order.push(i);
        for &c in &consumers[i] {
            indegree[c] -= 1;
            if indegree[c] == 0 {
                ready.insert(c);
            }
        }
    }
    if order.len() == n {
        return Ok(order);
    }
    // Walk back along ordering wires among the blocks left: it must close.
    let left: Vec<bool> = (0..n).map(|i| indegree[i] > 0).collect();
    let start = (0..n).find(|&i| left[i]).expect("a node is left");
    let mut path: Vec<(usize, usize)> = Vec::new();
    let mut seen = vec![None; n];
    let mut at = start;
    loop {
        if let Some(k) = seen[at] {
            let mut cycle: Vec<(usize, usize)> = path[k..].to_vec();
            // path holds (node, wire into node from its predecessor) walking
            // backwards; turn it into forward order.
            cycle.reverse();
            let nodes: Vec<usize> = cycle.iter().map(|c| c.0).collect();
            let wires: Vec<usize> = cycle.iter().map(|c| c.1).collect();
            // Forward: node[i+1] → node[i] in backward walk; after reverse,
            // wire i feeds node i from node i−1.
            let len = nodes.len();
            let mut out: Vec<(usize, usize)> =
                (0..len).map(|i| (nodes[i], wires[(i + 1) % len])).collect();
            // Start at the block declared first.
            let first = (0..len).min_by_key(|&i| out[i].0).unwrap_or(0);
            out.rotate_left(first);
            return Err(out);
        }
        let (from, _, wire) = sources[at]
            .iter()
            .flatten()
            .copied()
            .find(|(f, _, _)| left[*f])
            .expect("a node left has a predecessor left");
        seen[at] = Some(path.len());
        path.push((at, wire));
        at = from;
    }
}
