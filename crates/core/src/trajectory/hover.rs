//! Hold a point.

use nalgebra::Vector3;

use super::PathPoint;

/// Hover at `position` (m) with yaw `yaw` (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hover {
    /// m, inertial.
    pub position: Vector3<f64>,
    /// rad.
    pub yaw: f64,
}

impl Hover {
    /// The same point at every time.
    #[must_use]
    pub fn sample(&self, _t: f64) -> PathPoint {
        PathPoint::hold(self.position, self.yaw)
    }
}
