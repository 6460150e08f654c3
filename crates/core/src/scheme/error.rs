//! What is wrong with a scheme, and where.

/// The part of a [`super::SchemeSpec`] an error is about, so that the
/// scenario reader can point at its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// `spec.blocks[i]`.
    Block(usize),
    /// `spec.wires[i]`.
    Wire(usize),
    /// `spec.probes[i]`.
    Probe(usize),
}

/// A scheme that cannot be built; the message names the block and port.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SchemeError {
    /// Where.
    pub place: Place,
    /// What, naming the block (and port).
    pub message: String,
}

impl SchemeError {
    pub(crate) fn new(place: Place, message: impl Into<String>) -> Self {
        Self {
            place,
            message: message.into(),
        }
    }
}
