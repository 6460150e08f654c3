//! The controller a simulation flies: the built-in cascade or a scheme.

use super::{Cascade, ControlOutput};
use crate::dynamics::State;
use crate::scheme::Scheme;
use crate::trajectory::Reference;

/// The controller: the paper's cascade composed in code (the fast default),
/// or a block-diagram [`Scheme`] read from the scenario.
#[derive(Debug, Clone, PartialEq)]
#[expect(
    clippy::large_enum_variant,
    reason = "the preset, the fast default, stays inline: no indirection on its step"
)]
pub enum Controller {
    /// [`Cascade`] (stateless).
    Preset(Cascade),
    /// A scheme (its dynamic blocks carry state).
    Scheme(Box<Scheme>),
}

impl Controller {
    /// One control step at `time` [s]: the voltages (and the logged signals)
    /// for `reference` from the sensed `state`.
    #[inline]
    pub fn compute(&mut self, time: f64, reference: &Reference, state: &State) -> ControlOutput {
        match self {
            Self::Preset(c) => c.compute(reference, state),
            Self::Scheme(s) => s.compute(time, reference, state),
        }
    }

    /// Log columns of the probed block outputs (none for the preset).
    #[must_use]
    pub fn probe_names(&self) -> &[String] {
        match self {
            Self::Preset(_) => &[],
            Self::Scheme(s) => s.probe_names(),
        }
    }

    /// The probed values of the last step, in [`Self::probe_names`] order.
    #[must_use]
    pub fn probe_values(&self) -> &[f64] {
        match self {
            Self::Preset(_) => &[],
            Self::Scheme(s) => s.probe_values(),
        }
    }

    /// The scheme, if this is one.
    #[must_use]
    pub fn scheme(&self) -> Option<&Scheme> {
        match self {
            Self::Preset(_) => None,
            Self::Scheme(s) => Some(s),
        }
    }
}

impl From<Cascade> for Controller {
    fn from(c: Cascade) -> Self {
        Self::Preset(c)
    }
}

impl Default for ControlOutput {
    /// Nothing commanded: zero thrust, torque and voltages, level attitude.
    fn default() -> Self {
        use nalgebra::{UnitQuaternion, Vector3, Vector4};
        Self {
            acceleration_d: None,
            thrust_d: 0.0,
            euler_d: None,
            attitude_d: UnitQuaternion::identity(),
            rates_d: Vector3::zeros(),
            attitude_error: Vector3::zeros(),
            torque_d: Vector3::zeros(),
            rotor_speeds_d: Vector4::zeros(),
            saturated: false,
            voltages: Vector4::zeros(),
        }
    }
}
