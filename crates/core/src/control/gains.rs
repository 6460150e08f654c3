//! Diagonal gain pairs.

use nalgebra::Vector3;

use crate::math::Real;
use crate::math::lanes::lanes_fields;
use crate::params::{ParamError, positive};

/// A pair of diagonal gain matrices `(K_p, K_v)` of a second-order loop,
/// one value per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains<T: Real = f64> {
    /// `K_p`, per axis (1/s² for the acceleration-form laws).
    pub kp: Vector3<T>,
    /// `K_v`, per axis (1/s).
    pub kv: Vector3<T>,
}

lanes_fields!(Gains { kp, kv });

impl Gains {
    /// Gains checked finite and positive; `field` names them in errors
    /// (`controller.position_gains`, ...).
    ///
    /// # Errors
    /// `field` when a component is not finite and positive.
    pub fn new(
        field: &'static str,
        kp: Vector3<f64>,
        kv: Vector3<f64>,
    ) -> Result<Self, ParamError> {
        for v in kp.iter().chain(kv.iter()) {
            positive(field, *v)?;
        }
        Ok(Self { kp, kv })
    }

    /// The same `kp`, `kv` on every axis, unchecked (for presets and tests).
    #[must_use]
    pub fn uniform(kp: f64, kv: f64) -> Self {
        Self {
            kp: Vector3::repeat(kp),
            kv: Vector3::repeat(kv),
        }
    }
}
