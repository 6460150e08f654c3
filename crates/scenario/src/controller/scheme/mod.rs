//! `[controller.scheme]`: a block-diagram controller, read from the file.
//!
//! ```toml
//! [[controller.scheme.block]]
//! name = "position"                 # unique
//! kind = "position_control"         # eq. (9)
//! kp = 0.2                          # parameters, by kind
//! kv = 0.75
//! inputs = { position = "sensor.position", velocity = "sensor.velocity",
//!            position_d = "trajectory.position", velocity_d = "trajectory.velocity" }
//!
//! [controller.scheme.output]        # the output block's inputs
//! voltages = "actuator.voltages"
//! ```
//!
//! Each `inputs` entry is a wire into that block (`port = "block.port"`);
//! `[[controller.scheme.wire]] from = "a.out", to = "b.in"` adds wires
//! drawn apart. `probes = ["block.port", ...]` logs block outputs as extra
//! `log.csv` columns. `docs/files.md` lists every kind, port and parameter.

pub(crate) mod kinds;
mod params;

use std::collections::BTreeMap;

use quatcopter_core::environment::Environment;
use quatcopter_core::scheme::{Block, BlockSpec, Place, Scheme, SchemeSpec, Wire, WireEnd};
use quatcopter_core::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::limits::Limit;

pub use kinds::{KINDS, params_of};

/// The keys of a block other than its parameters.
pub const BLOCK_KEYS: &[&str] = &["name", "kind", "inputs"];

/// `[controller.scheme]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScheme {
    /// Block outputs to log (`block.port`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub probes: Option<Vec<String>>,
    /// `[controller.scheme.output]`: `port = "block.port"`; `voltages` is
    /// required, the rest are logged as the cascade's signals.
    pub output: BTreeMap<String, String>,
    /// `[[controller.scheme.block]]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block: Option<Vec<RawBlock>>,
    /// `[[controller.scheme.wire]]`: wires drawn apart from the blocks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wire: Option<Vec<RawWire>>,
}

/// One `[[controller.scheme.block]]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct RawBlock {
    /// Unique name.
    pub name: String,
    /// The block kind (`gain`, `position_control`, ...).
    pub kind: String,
    /// Its parameters, by kind.
    #[serde(flatten)]
    pub params: toml::Table,
    /// `port = "block.port"`: the wires into it.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub inputs: BTreeMap<String, String>,
}

/// One `[[controller.scheme.wire]]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWire {
    /// `block.port` of an output.
    pub from: String,
    /// `block.port` of an input.
    pub to: String,
}

const PREFIX: &str = "controller.scheme";

fn endpoint(cx: &Ctx<'_>, key: &str, s: &str) -> Result<WireEnd, ScenarioError> {
    WireEnd::parse(s).ok_or_else(|| {
        cx.error(
            key,
            format!("expected \"block.port\" (e.g. \"sensor.position\"), got \"{s}\""),
        )
    })
}

/// Builds the scheme for `vehicle` in `environment` at the control period
/// `dt` [s], with at most `cx.limits.scheme_blocks` blocks.
///
/// # Errors
/// A [`ScenarioError`] at the key of the block, wire, output or probe at
/// fault, naming the block and port: unknown kinds and parameters,
/// parameters out of range, and every error of [`Scheme::build`].
pub(crate) fn build(
    raw: &RawScheme,
    cx: &Ctx<'_>,
    vehicle: &Vehicle,
    environment: &Environment,
    dt: f64,
) -> Result<Scheme, ScenarioError> {
    let keys = cx;
    let blocks = raw.block.as_deref().unwrap_or_default();
    if blocks.len() > cx.limits.scheme_blocks {
        return Err(cx
            .error(
                format!("{PREFIX}.block"),
                format!(
                    "{} blocks, above the limit of {} ({})",
                    blocks.len(),
                    cx.limits.scheme_blocks,
                    Limit::SchemeBlocks.hint()
                ),
            )
            .over(Limit::SchemeBlocks));
    }
    let kx = kinds::Context {
        vehicle,
        environment,
        dt,
    };
    let mut spec = SchemeSpec::default();
    // The key each wire came from, for errors.
    let mut wire_keys = Vec::new();
    let mut block_keys = Vec::new();
    for (i, b) in blocks.iter().enumerate() {
        let key = format!("{PREFIX}.block[{i}]");
        let block = match kinds::block(&b.kind, &b.params, &kx) {
            None => {
                return Err(keys.error(
                    format!("{key}.kind"),
                    format!(
                        "block `{}`: unknown block kind `{}`, expected one of {}",
                        b.name,
                        b.kind,
                        KINDS.join(", ")
                    ),
                ));
            }
            Some(Err((param, message))) => {
                let at = param.map_or_else(|| format!("{key}.kind"), |p| format!("{key}.{p}"));
                return Err(keys.error(at, format!("block `{}` ({}): {message}", b.name, b.kind)));
            }
            Some(Ok(block)) => block,
        };
        spec.blocks.push(BlockSpec {
            name: b.name.clone(),
            block,
        });
        block_keys.push(key.clone());
        for (port, from) in &b.inputs {
            let k = format!("{key}.inputs.{port}");
            spec.wires.push(Wire {
                from: endpoint(keys, &k, from)?,
                to: WireEnd {
                    block: b.name.clone(),
                    port: port.clone(),
                },
            });
            wire_keys.push(k);
        }
    }
    for (i, w) in raw.wire.iter().flatten().enumerate() {
        let k = format!("{PREFIX}.wire[{i}]");
        spec.wires.push(Wire {
            from: endpoint(keys, &format!("{k}.from"), &w.from)?,
            to: endpoint(keys, &format!("{k}.to"), &w.to)?,
        });
        wire_keys.push(k);
    }
    spec.blocks.push(BlockSpec {
        name: "output".into(),
        block: Block::Output,
    });
    block_keys.push(format!("{PREFIX}.output"));
    for (port, from) in &raw.output {
        let k = format!("{PREFIX}.output.{port}");
        spec.wires.push(Wire {
            from: endpoint(keys, &k, from)?,
            to: WireEnd {
                block: "output".into(),
                port: port.clone(),
            },
        });
        wire_keys.push(k);
    }
    for (i, p) in raw.probes.iter().flatten().enumerate() {
        spec.probes
            .push(endpoint(keys, &format!("{PREFIX}.probes[{i}]"), p)?);
    }
    Scheme::build(&spec).map_err(|e| {
        // An unconnected input of a block without `inputs` points at its name.
        if let Place::Block(i) = e.place
            && e.message.contains("not connected")
            && i < blocks.len()
            && blocks[i].inputs.is_empty()
        {
            let key = format!("{}.inputs", block_keys[i]);
            let span = cx
                .text
                .and_then(|t| crate::document::span_of(t, &format!("{}.name", block_keys[i])));
            return ScenarioError::at(cx.text, cx.file, Some(key), span, e.message);
        }
        let key = match e.place {
            Place::Block(i) => {
                let k = &block_keys[i.min(block_keys.len() - 1)];
                if e.message.contains("not connected") && i + 1 < block_keys.len() {
                    format!("{k}.inputs")
                } else if i + 1 < block_keys.len() {
                    format!("{k}.name")
                } else {
                    k.clone()
                }
            }
            Place::Wire(i) => wire_keys[i].clone(),
            Place::Probe(i) => format!("{PREFIX}.probes[{i}]"),
        };
        cx.error(key, e.message)
    })
}
