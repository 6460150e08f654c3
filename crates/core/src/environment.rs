//! The world the vehicle flies in.

use crate::vehicle::{ParamError, positive};

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Environment parameters. Gravity acts along `−z_I`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    gravity: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            gravity: STANDARD_GRAVITY,
        }
    }
}

impl Environment {
    /// An environment with gravity `g` [m/s²] (finite, > 0).
    ///
    /// # Errors
    /// `gravity` when it is not finite and positive.
    pub fn new(gravity: f64) -> Result<Self, ParamError> {
        Ok(Self {
            gravity: positive("gravity", gravity)?,
        })
    }

    /// `g`, m/s².
    #[must_use]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }
}
