//! `[[disturbance]]`: force or torque pulses and steps.

use quatcopter_core::environment::{
    Disturbance as CoreDisturbance, DisturbanceFrame, DisturbanceKind,
};
use quatcopter_core::nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `disturbance[].kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceKindName {
    /// N.
    Force,
    /// N·m.
    Torque,
}

/// `disturbance[].frame`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceFrameName {
    /// Fixed in the world.
    #[default]
    Inertial,
    /// Turns with the body.
    Body,
}

/// One `[[disturbance]]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDisturbance {
    /// `"force"` or `"torque"`.
    pub kind: DisturbanceKindName,
    /// `"inertial"` (default) or `"body"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<DisturbanceFrameName>,
    /// s.
    pub start: f64,
    /// s (absent: a step that stays on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// N or N·m.
    pub value: [f64; 3],
}

/// One `[[disturbance]]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Disturbance {
    /// Force or torque.
    pub kind: DisturbanceKindName,
    /// Inertial or body.
    pub frame: DisturbanceFrameName,
    /// s.
    pub start: f64,
    /// s; `None`: stays on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// N or N·m.
    pub value: [f64; 3],
}

pub(crate) fn resolve(
    d: &RawDisturbance,
    i: usize,
    cx: &Ctx<'_>,
) -> Result<(Disturbance, CoreDisturbance), ScenarioError> {
    let key = format!("disturbance[{i}]");
    let resolved = Disturbance {
        kind: d.kind,
        frame: d.frame.unwrap_or_default(),
        start: cx.non_negative(&format!("{key}.start"), d.start)?,
        duration: d.duration,
        value: cx.each(&format!("{key}.value"), d.value, Ctx::finite)?,
    };
    let core = CoreDisturbance::new(
        match resolved.kind {
            DisturbanceKindName::Force => DisturbanceKind::Force,
            DisturbanceKindName::Torque => DisturbanceKind::Torque,
        },
        match resolved.frame {
            DisturbanceFrameName::Inertial => DisturbanceFrame::Inertial,
            DisturbanceFrameName::Body => DisturbanceFrame::Body,
        },
        resolved.start,
        resolved.duration,
        Vector3::from(resolved.value),
    )
    .map_err(|e| cx.param(&key, e))?;
    Ok((resolved, core))
}
