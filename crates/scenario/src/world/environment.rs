//! `[environment]`: gravity.

use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `[environment]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawEnvironment {
    /// `g`, m/s² (default [`Environment::GRAVITY`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<f64>,
}

/// `[environment]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Environment {
    /// m/s².
    pub gravity: f64,
}

impl Environment {
    /// Default `environment.gravity`, m/s².
    pub const GRAVITY: f64 = quatcopter_core::environment::STANDARD_GRAVITY;
}

pub(crate) fn resolve(
    raw: Option<&RawEnvironment>,
    cx: &Ctx<'_>,
) -> Result<Environment, ScenarioError> {
    let gravity = raw.and_then(|e| e.gravity).unwrap_or(Environment::GRAVITY);
    Ok(Environment {
        gravity: cx.positive("environment.gravity", gravity)?,
    })
}
