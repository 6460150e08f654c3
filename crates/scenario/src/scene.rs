//! What stands in the scene besides the vehicle, for the visualisation:
//! what a trajectory marks (its centre, its waypoints).

use quatcopter_core::nalgebra::Vector3;

/// Something in the scene that is not the vehicle (for the visualisation).
#[derive(Debug, Clone, PartialEq)]
pub enum SceneObject {
    /// The object a circle flies around, standing on the ground at its centre.
    CircleCenter {
        /// m.
        position: Vector3<f64>,
    },
    /// A marked point (a waypoint, the loop's recovery point).
    Marker {
        /// m.
        position: Vector3<f64>,
        /// Short label.
        label: String,
    },
}
