//! References for the cascade: paths to follow and attitude schedules.
//!
//! A trajectory is a pure function of time. It yields either a
//! [`PathPoint`] (position, its derivatives and yaw, flown through the whole
//! cascade) or an [`AttitudePoint`] (attitude, body rates and thrust, fed
//! straight to attitude control: how the loop manoeuvre flips). A front end
//! that flies the vehicle itself may also hand the cascade a
//! [`VelocityPoint`] (eq. 9 without its position term) or a [`RatesPoint`]
//! (eq. 8 without its attitude term): [`Reference`] names each stage the
//! cascade can be entered at.

mod circle;
mod hover;
mod loop_maneuver;
mod mission;
mod target;
mod waypoints;

pub use circle::{Circle, Yaw};
pub use hover::Hover;
pub use loop_maneuver::LoopManeuver;
pub use mission::{Landing, Mission};
pub(crate) use target::Target;
pub use waypoints::{Waypoint, Waypoints};

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::lanes::lanes_fields;
use crate::math::real::select_fields;
use crate::math::{EulerZyx, Real};

/// A point of a desired path: `r_d, ṙ_d, r̈_d` (inertial) and `ψ_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint<T: Real = f64> {
    /// `r_d`, m.
    pub position: Vector3<T>,
    /// `ṙ_d`, m/s.
    pub velocity: Vector3<T>,
    /// `r̈_d`, m/s².
    pub acceleration: Vector3<T>,
    /// `ψ_d`, rad (not wrapped: a yaw of 2π is a full turn).
    pub yaw: T,
}

select_fields!(PathPoint {
    position,
    velocity,
    acceleration,
    yaw
});
lanes_fields!(PathPoint {
    position,
    velocity,
    acceleration,
    yaw
});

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

    /// The columns of a path point as a row, in order: `r_d` (`x_d, y_d,
    /// z_d`, m), `ṙ_d` (`vx_d, vy_d, vz_d`, m/s), `r̈_d` (`ax_d, ay_d,
    /// az_d`, m/s²), `ψ_d` (`yaw_d`, rad). The position, velocity and yaw
    /// have `log.csv`'s names; `log.csv`'s `ax_d, ay_d, az_d` are the
    /// cascade's commanded acceleration (eq. 9), not this feedforward.
    pub const COLUMNS: [&'static str; 10] = [
        "x_d", "y_d", "z_d", "vx_d", "vy_d", "vz_d", "ax_d", "ay_d", "az_d", "yaw_d",
    ];

    /// The point as a row of [`PathPoint::COLUMNS`].
    ///
    /// ```
    /// use quatcopter_core::trajectory::PathPoint;
    /// use nalgebra::Vector3;
    /// let row = PathPoint::hold(Vector3::new(1.0, 2.0, 3.0), 0.5).to_row();
    /// assert_eq!(row, [1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5]);
    /// ```
    #[must_use]
    pub fn to_row(&self) -> [f64; 10] {
        let (r, v, a) = (&self.position, &self.velocity, &self.acceleration);
        [r.x, r.y, r.z, v.x, v.y, v.z, a.x, a.y, a.z, self.yaw]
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

/// A velocity to fly: `ṙ_d, r̈_d` (inertial) and `ψ_d`, with no position
/// to hold (a stick or an offboard velocity setpoint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityPoint<T: Real = f64> {
    /// `ṙ_d`, m/s.
    pub velocity: Vector3<T>,
    /// `r̈_d`, m/s² (added to eq. 9 when the cascade feeds forward).
    pub acceleration: Vector3<T>,
    /// `ψ_d`, rad.
    pub yaw: T,
}

/// Body rates and a collective thrust, with no attitude to hold (an acro
/// stick, or an agent's action).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatesPoint {
    /// `ω_d`, rad/s, body frame.
    pub rates_b: Vector3<f64>,
    /// Collective thrust as a multiple of the weight `m g`, N/N.
    pub thrust_to_weight: f64,
}

/// What the cascade is asked to do at one instant: the stage of the
/// paper's Fig. 2 it enters at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    /// Follow a path: eq. (9) from position and velocity, then the rest.
    Path(PathPoint),
    /// Fly a velocity: eq. (9) with its velocity term only (`K_pt` unused).
    Velocity(VelocityPoint),
    /// Hold an attitude (and rate) with a given thrust: eq. (8) on.
    Attitude(AttitudePoint),
    /// Fly body rates with a given thrust: eq. (8) with `e = 0`, i.e.
    /// `τ = ω × Iω − I K_vr (ω − ω_d)`.
    Rates(RatesPoint),
}

impl Reference {
    /// The desired position, when the reference has one (only a path).
    #[must_use]
    pub fn position(&self) -> Option<&Vector3<f64>> {
        match self {
            Self::Path(p) => Some(&p.position),
            Self::Velocity(_) | Self::Attitude(_) | Self::Rates(_) => None,
        }
    }

    /// The desired velocity, when the reference has one.
    #[must_use]
    pub fn velocity(&self) -> Option<&Vector3<f64>> {
        match self {
            Self::Path(p) => Some(&p.velocity),
            Self::Velocity(v) => Some(&v.velocity),
            Self::Attitude(_) | Self::Rates(_) => None,
        }
    }

    /// The desired yaw `ψ_d`, rad, when the reference has one.
    #[must_use]
    pub fn yaw(&self) -> Option<f64> {
        match self {
            Self::Path(p) => Some(p.yaw),
            Self::Velocity(v) => Some(v.yaw),
            Self::Attitude(a) => a.euler.map(|e| e.yaw),
            Self::Rates(_) => None,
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
    /// One reference at every time, until a front end sets another: a
    /// setpoint (a position to hold, a velocity, an attitude or body rates
    /// with a thrust).
    Setpoint(Reference),
}

impl Trajectory {
    /// The reference at time `t` (s).
    #[must_use]
    #[inline]
    pub fn reference(&self, t: f64) -> Reference {
        match self {
            Self::Hover(h) => Reference::Path(h.sample(t)),
            Self::Circle(c) => Reference::Path(c.sample(t)),
            Self::Loop(l) => l.sample(t),
            Self::Waypoints(w) => Reference::Path(w.sample(t)),
            Self::Mission(m) => m.sample(t),
            Self::Setpoint(r) => *r,
        }
    }
}
