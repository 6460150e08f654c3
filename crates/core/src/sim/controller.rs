//! The controller a simulation flies: the built-in cascade or a scheme (the
//! choice is the run loop's, above both).

use crate::control::{Cascade, CascadeConfig, ControlOutput};
use crate::dynamics::State;
use crate::environment::Environment;
use crate::scheme::Scheme;
use crate::trajectory::Reference;
use crate::vehicle::Vehicle;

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
    /// One control step at `time` (s): the voltages (and the logged signals)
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

/// What a [`Simulation`](super::Simulation) is flown by before it is derived
/// for its vehicle and world: the preset cascade's settings, or a built
/// scheme. [`Simulation::new`](super::Simulation::new) takes anything that
/// converts into it: a [`CascadeConfig`], a [`Cascade`] (its settings), a
/// [`Controller`].
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerChoice {
    /// The preset cascade with these settings.
    Preset(CascadeConfig),
    /// A scheme, as built (its blocks hold their own parameters).
    Scheme(Box<Scheme>),
}

impl From<CascadeConfig> for ControllerChoice {
    fn from(c: CascadeConfig) -> Self {
        Self::Preset(c)
    }
}

impl From<Cascade> for ControllerChoice {
    fn from(c: Cascade) -> Self {
        Self::Preset(*c.config())
    }
}

impl From<Controller> for ControllerChoice {
    fn from(c: Controller) -> Self {
        match c {
            Controller::Preset(c) => Self::Preset(*c.config()),
            Controller::Scheme(s) => Self::Scheme(s),
        }
    }
}

impl From<Box<Scheme>> for ControllerChoice {
    fn from(s: Box<Scheme>) -> Self {
        Self::Scheme(s)
    }
}

impl ControllerChoice {
    /// The controller for `vehicle` in `environment`.
    #[must_use]
    pub fn derive(self, vehicle: &Vehicle, environment: &Environment) -> Controller {
        match self {
            Self::Preset(c) => Controller::Preset(Cascade::new(c, vehicle, environment)),
            Self::Scheme(s) => Controller::Scheme(s),
        }
    }
}
