//! `kind = "hover"`: hold a point and a yaw.

use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::trajectory::{Hover as CoreHover, Trajectory as CoreTrajectory};
use serde::{Deserialize, Serialize};

use super::Built;
use crate::context::Ctx;
use crate::error::ScenarioError;

/// `kind = "hover"` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawHover {
    /// m.
    pub position: [f64; 3],
    /// rad (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<f64>,
}

/// `kind = "hover"`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hover {
    /// m.
    pub position: [f64; 3],
    /// rad.
    pub yaw: f64,
}

pub(crate) fn resolve(h: &RawHover, cx: &Ctx<'_>) -> Result<(Hover, Built), ScenarioError> {
    let hover = Hover {
        position: cx.each("trajectory.position", h.position, Ctx::finite)?,
        yaw: cx.finite("trajectory.yaw", h.yaw.unwrap_or(0.0))?,
    };
    let built = Built {
        trajectory: CoreTrajectory::Hover(CoreHover {
            position: Vector3::from(hover.position),
            yaw: hover.yaw,
        }),
        objects: Vec::new(),
        start: Vector3::from(hover.position),
        start_key: "trajectory.position".into(),
    };
    Ok((hover, built))
}
