//! The paper's example 1: a circle around an object.

use core::f64::consts::TAU;

use nalgebra::{Vector2, Vector3};

use super::PathPoint;
use crate::math::lanes::lanes_fields;
use crate::math::real::Real;
use crate::math::trig::sin_cos;
use crate::params::{ParamError, positive};

/// How the yaw reference moves along the circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Yaw {
    /// `ψ_d = 2πt/T`: the heading turns with the bearing, so the vehicle
    /// keeps the same side (its −x axis) towards the centre, as the paper's
    /// camera does.
    Follow,
    /// A fixed heading, rad.
    Fixed(f64),
}

/// `x_d = Cx + R cos(2πt/T)`, `y_d = Cy + R sin(2πt/T)`, `z_d = H`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle<T: Real = f64> {
    center: Vector2<T>,
    radius: T,
    altitude: T,
    period: T,
    /// `ω = 2π/T`, rad/s.
    rate: T,
    /// Whether the yaw follows the bearing; the fixed yaw otherwise, rad.
    follow: T::Mask,
    fixed_yaw: T,
}

lanes_fields!(Circle {
    center,
    radius,
    altitude,
    period,
    rate,
    follow,
    fixed_yaw
});

impl Circle {
    /// A circle of `radius` (m) about `center` (m) at `altitude` (m), once
    /// round every `period` (s), counter-clockwise seen from above.
    ///
    /// # Errors
    /// `trajectory.radius` or `trajectory.period` when not finite and
    /// positive; `trajectory.center`, `trajectory.altitude`, `trajectory.yaw`
    /// when not finite.
    pub fn new(
        center: Vector2<f64>,
        radius: f64,
        altitude: f64,
        period: f64,
        yaw: Yaw,
    ) -> Result<Self, ParamError> {
        positive("trajectory.radius", radius)?;
        positive("trajectory.period", period)?;
        if !center.iter().all(|v| v.is_finite()) {
            return Err(ParamError::new("trajectory.center", "must be finite"));
        }
        if !altitude.is_finite() {
            return Err(ParamError::new("trajectory.altitude", "must be finite"));
        }
        if let Yaw::Fixed(y) = yaw
            && !y.is_finite()
        {
            return Err(ParamError::new("trajectory.yaw", "must be finite"));
        }
        let (follow, fixed_yaw) = match yaw {
            Yaw::Follow => (true, 0.0),
            Yaw::Fixed(y) => (false, y),
        };
        Ok(Self {
            center,
            radius,
            altitude,
            period,
            rate: TAU / period,
            follow,
            fixed_yaw,
        })
    }

    /// The point on the circle at `t = 0`, m.
    #[must_use]
    pub fn start(&self) -> Vector3<f64> {
        self.sample(0.0).position
    }

    /// `T`, s: the time once round.
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The centre object's position, m (on the ground below the circle centre).
    #[must_use]
    pub fn center(&self) -> Vector2<f64> {
        self.center
    }

    /// `R`, m.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// `H`, m.
    #[must_use]
    pub fn altitude(&self) -> f64 {
        self.altitude
    }

    /// How the yaw reference moves.
    #[must_use]
    pub fn yaw(&self) -> Yaw {
        if self.follow {
            Yaw::Follow
        } else {
            Yaw::Fixed(self.fixed_yaw)
        }
    }
}

impl<T: Real> Circle<T> {
    /// The reference at `t`, with its exact derivatives.
    #[must_use]
    #[inline(always)]
    pub fn sample(&self, t: T) -> PathPoint<T> {
        let w = self.rate;
        let angle = w * t;
        let (s, c) = sin_cos(angle);
        let r = self.radius;
        let zero = T::splat(0.0);
        PathPoint {
            position: Vector3::new(self.center.x + r * c, self.center.y + r * s, self.altitude),
            velocity: Vector3::new(-r * w * s, r * w * c, zero),
            acceleration: Vector3::new(-r * w * w * c, -r * w * w * s, zero),
            yaw: T::select(self.follow, angle, self.fixed_yaw),
        }
    }
}
