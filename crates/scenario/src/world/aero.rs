//! `[aero]`: loads beyond the paper's eq. (3): body and rotor drag, rotor
//! gyroscopic and motor reaction torques.

use quatcopter_core::dynamics::Aero as CoreAero;
use quatcopter_core::nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::values::Axes;

/// `[aero]` as the file gives it; every term 0 or off by default.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawAero {
    /// `c₁`, N/(m/s), body axes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_drag_linear: Option<Axes>,
    /// `c₂`, N/(m/s)², body axes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_drag_quadratic: Option<Axes>,
    /// `k_d`, in-plane rotor drag, N/((rad/s)(m/s)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_drag: Option<f64>,
    /// `k_z`, axial rotor drag, N/((rad/s)(m/s)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_drag_axial: Option<f64>,
    /// Rotor gyroscopic torque.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyroscopic: Option<bool>,
    /// Motor reaction torque from rotor acceleration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reaction: Option<bool>,
    /// `J_r`, kg·m² (default: `vehicle.motor.inertia`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_inertia: Option<f64>,
}

/// `[aero]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Aero {
    /// N/(m/s).
    pub body_drag_linear: Axes,
    /// N/(m/s)².
    pub body_drag_quadratic: Axes,
    /// N/((rad/s)(m/s)).
    pub rotor_drag: f64,
    /// N/((rad/s)(m/s)).
    pub rotor_drag_axial: f64,
    /// On or off.
    pub gyroscopic: bool,
    /// On or off.
    pub reaction: bool,
    /// kg·m²; `None` when neither torque needs it and the file gives none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotor_inertia: Option<f64>,
}

/// `[aero]`, resolved and built; the rotor inertia defaults to the
/// motor's passport `inertia` [kg·m²] when given.
pub(crate) fn resolve(
    a: &RawAero,
    passport_inertia: Option<f64>,
    cx: &Ctx<'_>,
) -> Result<(Aero, CoreAero), ScenarioError> {
    let zero = Axes([0.0; 3]);
    let gyroscopic = a.gyroscopic.unwrap_or(false);
    let reaction = a.reaction.unwrap_or(false);
    let rotor_inertia = match a.rotor_inertia {
        Some(j) => Some(cx.positive("aero.rotor_inertia", j)?),
        None if gyroscopic || reaction => Some(passport_inertia.ok_or_else(|| {
            cx.error(
                "aero",
                "missing key `rotor_inertia` (kg m²): gyroscopic and reaction torques need it, and vehicle.motor gives no passport `inertia`",
            )
        })?),
        None => None,
    };
    let aero = Aero {
        body_drag_linear: Axes(cx.each(
            "aero.body_drag_linear",
            a.body_drag_linear.unwrap_or(zero).0,
            Ctx::non_negative,
        )?),
        body_drag_quadratic: Axes(cx.each(
            "aero.body_drag_quadratic",
            a.body_drag_quadratic.unwrap_or(zero).0,
            Ctx::non_negative,
        )?),
        rotor_drag: cx.non_negative("aero.rotor_drag", a.rotor_drag.unwrap_or(0.0))?,
        rotor_drag_axial: cx
            .non_negative("aero.rotor_drag_axial", a.rotor_drag_axial.unwrap_or(0.0))?,
        gyroscopic,
        reaction,
        rotor_inertia,
    };
    let core = CoreAero {
        body_drag_linear: Vector3::from(aero.body_drag_linear.0),
        body_drag_quadratic: Vector3::from(aero.body_drag_quadratic.0),
        rotor_drag: aero.rotor_drag,
        rotor_drag_axial: aero.rotor_drag_axial,
        gyroscopic_inertia: rotor_inertia.filter(|_| gyroscopic),
        reaction_inertia: rotor_inertia.filter(|_| reaction),
    }
    .validated()
    .map_err(|e| cx.param("aero", e))?;
    Ok((aero, core))
}
