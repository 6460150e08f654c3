//! References for the cascade: paths to follow and attitude schedules.
//!
//! A trajectory is a pure function of time. It yields either a
//! [`PathPoint`] (position, its derivatives and yaw, flown through the whole
//! cascade) or an [`AttitudePoint`] (attitude, body rates and thrust, fed
//! straight to attitude control: how the loop manoeuvre flips).

mod circle;
mod hover;
mod loop_maneuver;
mod mission;
mod waypoints;

pub use circle::{Circle, Yaw};
pub use hover::Hover;
pub use loop_maneuver::LoopManeuver;
pub use mission::{Landing, Mission};
pub use waypoints::{Waypoint, Waypoints};

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::EulerZyx;

/// A point of a desired path: `r_d, ṙ_d, r̈_d` (inertial) and `ψ_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// `r_d`, m.
    pub position: Vector3<f64>,
    /// `ṙ_d`, m/s.
    pub velocity: Vector3<f64>,
    /// `r̈_d`, m/s².
    pub acceleration: Vector3<f64>,
    /// `ψ_d`, rad (not wrapped: a yaw of 2π is a full turn).
    pub yaw: f64,
}

impl PathPoint {
    /// Standing still at `position` with yaw `yaw`.
    #[must_use]
    pub fn hold(position: Vector3<f64>, yaw: f64) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            yaw,
        }
    }
}

/// A point of an attitude schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudePoint {
    /// `q_d`.
    pub attitude: UnitQuaternion<f64>,
    /// `ω_d`, rad/s, body frame.
    pub rates_b: Vector3<f64>,
    /// Collective thrust as a multiple of the weight `m g` (1.0 = hover
    /// thrust), N/N.
    pub thrust_to_weight: f64,
    /// The schedule's Euler form, for logs (it may pass gimbal lock).
    pub euler: Option<EulerZyx>,
}

/// What the cascade is asked to do at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    /// Follow a path.
    Path(PathPoint),
    /// Hold an attitude (and rate) with a given thrust.
    Attitude(AttitudePoint),
}

impl Reference {
    /// The desired position, when the reference has one.
    #[must_use]
    pub fn position(&self) -> Option<&Vector3<f64>> {
        match self {
            Self::Path(p) => Some(&p.position),
            Self::Attitude(_) => None,
        }
    }
}

/// Every trajectory the simulator ships.
#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory {
    /// A fixed point and yaw.
    Hover(Hover),
    /// The paper's example 1: a circle around an object, yaw following.
    Circle(Circle),
    /// The paper's example 2: approach, a full turn about body x, recovery.
    Loop(LoopManeuver),
    /// Minimum-jerk segments through timed waypoints.
    Waypoints(Waypoints),
    /// A path between a take-off from and a landing on the ground.
    Mission(Box<Mission>),
}

impl Trajectory {
    /// The reference at time `t` [s].
    #[must_use]
    #[inline]
    pub fn reference(&self, t: f64) -> Reference {
        match self {
            Self::Hover(h) => Reference::Path(h.sample(t)),
            Self::Circle(c) => Reference::Path(c.sample(t)),
            Self::Loop(l) => l.sample(t),
            Self::Waypoints(w) => Reference::Path(w.sample(t)),
            Self::Mission(m) => m.sample(t),
        }
    }
}
