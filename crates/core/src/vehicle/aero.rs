//! Aerodynamic coefficients of a vehicle (the data; the loads they give are
//! [`crate::dynamics`]'s).

use nalgebra::Vector3;

use crate::params::{ParamError, non_negative, positive};

/// Aerodynamic coefficients of a vehicle (every term off at zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aero {
    /// `c₁`, N/(m/s), body x, y, z.
    pub body_drag_linear: Vector3<f64>,
    /// `c₂`, N/(m/s)², body x, y, z.
    pub body_drag_quadratic: Vector3<f64>,
    /// `k_d`, in-plane rotor drag, N/((rad/s)(m/s)) = kg/rad.
    pub rotor_drag: f64,
    /// `k_z`, rotor drag along the rotor axis (induced inflow), kg/rad.
    pub rotor_drag_axial: f64,
    /// `J_r`, kg·m², when the rotor gyroscopic torque is on.
    pub gyroscopic_inertia: Option<f64>,
    /// `J_r`, kg·m², when the motor reaction torque from `Ω̇` is on.
    pub reaction_inertia: Option<f64>,
}

impl Aero {
    /// Checks every coefficient is finite and `≥ 0` (inertias `> 0`).
    ///
    /// # Errors
    /// A [`ParamError`] naming the coefficient.
    pub fn validated(self) -> Result<Self, ParamError> {
        for i in 0..3 {
            non_negative("body_drag_linear", self.body_drag_linear[i])?;
            non_negative("body_drag_quadratic", self.body_drag_quadratic[i])?;
        }
        non_negative("rotor_drag", self.rotor_drag)?;
        non_negative("rotor_drag_axial", self.rotor_drag_axial)?;
        for j in [self.gyroscopic_inertia, self.reaction_inertia]
            .into_iter()
            .flatten()
        {
            positive("rotor_inertia", j)?;
        }
        Ok(self)
    }
}
