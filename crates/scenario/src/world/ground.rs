//! `[ground]`: the plane `z = 0`, an inelastic contact with Coulomb
//! friction.

use quatcopter_core::dynamics::Ground as CoreGround;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `[ground]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGround {
    /// Coulomb `μ`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// A faster touchdown is a crash, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crash_speed: Option<f64>,
    /// Contact tilted beyond this is a crash, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crash_tilt: Option<f64>,
}

/// `[ground]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ground {
    /// `μ`.
    pub friction: f64,
    /// m/s.
    pub crash_speed: f64,
    /// rad.
    pub crash_tilt: f64,
}

pub(crate) fn resolve(g: &RawGround, cx: &Ctx<'_>) -> Result<(Ground, CoreGround), ScenarioError> {
    let ground = Ground {
        friction: g.friction.unwrap_or(CoreGround::DEFAULT_FRICTION),
        crash_speed: g.crash_speed.unwrap_or(CoreGround::DEFAULT_CRASH_SPEED),
        crash_tilt: g.crash_tilt.unwrap_or(CoreGround::DEFAULT_CRASH_TILT),
    };
    let core = CoreGround::new(ground.friction, ground.crash_speed, ground.crash_tilt)
        .map_err(|e| cx.param("ground", e))?;
    Ok((ground, core))
}
