//! External force and torque pulses or steps, as a scenario gives them.

use nalgebra::{UnitQuaternion, Vector3};

use crate::math::lanes::lanes_fields;
use crate::math::vector::{rotate, rotate_back};
use crate::math::{Real, real::select_fields};
use crate::params::ParamError;

/// What a disturbance pushes with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbanceKind {
    /// A force at the centre of mass, N.
    Force,
    /// A torque about the centre of mass, N·m.
    Torque,
}

/// The frame its vector is fixed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbanceFrame {
    /// Fixed in the inertial frame (a push from outside).
    Inertial,
    /// Fixed in the body frame: it turns with the vehicle.
    Body,
}

/// A force or torque `value` applied from `start` (s) for `duration` (s)
/// (a pulse), or from `start` on (a step, `duration = None`). It acts over
/// the physics steps whose midpoint lies in `[start, start + duration)`,
/// held over each such step; a pulse shorter than `dt` acts for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disturbance {
    kind: DisturbanceKind,
    frame: DisturbanceFrame,
    start: f64,
    duration: Option<f64>,
    value: Vector3<f64>,
}

impl Disturbance {
    /// # Errors
    /// `start` unless finite and ≥ 0, `duration` unless finite and > 0,
    /// `value` unless finite.
    pub fn new(
        kind: DisturbanceKind,
        frame: DisturbanceFrame,
        start: f64,
        duration: Option<f64>,
        value: Vector3<f64>,
    ) -> Result<Self, ParamError> {
        if !(start.is_finite() && start >= 0.0) {
            return Err(ParamError::new(
                "start",
                format!("must be a finite time >= 0 s, got {start}"),
            ));
        }
        if let Some(d) = duration {
            crate::params::positive("duration", d)?;
        }
        if !value.iter().all(|v| v.is_finite()) {
            return Err(ParamError::new("value", "must be finite"));
        }
        Ok(Self {
            kind,
            frame,
            start,
            duration,
            value,
        })
    }

    /// Whether it acts over the step `[t, t + dt)`.
    #[must_use]
    #[inline]
    pub fn active(&self, t: f64, dt: f64) -> bool {
        let end = self
            .duration
            .map_or(f64::INFINITY, |d| self.start + d.max(dt));
        t + 0.5 * dt >= self.start && t + 0.5 * dt < end
    }

    /// Whether it has stopped acting by time `t` (s) (a step never does).
    #[must_use]
    pub fn ended_by(&self, t: f64) -> bool {
        self.duration.is_some_and(|d| self.start + d < t)
    }
}

/// The sum of the active disturbances, by frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads<T: Real = f64> {
    /// N, inertial.
    pub force_i: Vector3<T>,
    /// N, body.
    pub force_b: Vector3<T>,
    /// N·m, inertial.
    pub torque_i: Vector3<T>,
    /// N·m, body.
    pub torque_b: Vector3<T>,
}

select_fields!(Loads {
    force_i,
    force_b,
    torque_i,
    torque_b
});
lanes_fields!(Loads {
    force_i,
    force_b,
    torque_i,
    torque_b
});

impl Loads {
    /// The sum of `disturbances` active over the step `[t, t + dt)`.
    #[must_use]
    pub fn at(disturbances: &[Disturbance], t: f64, dt: f64) -> Self {
        let mut l = Self::default();
        for d in disturbances.iter().filter(|d| d.active(t, dt)) {
            let slot = match (d.kind, d.frame) {
                (DisturbanceKind::Force, DisturbanceFrame::Inertial) => &mut l.force_i,
                (DisturbanceKind::Force, DisturbanceFrame::Body) => &mut l.force_b,
                (DisturbanceKind::Torque, DisturbanceFrame::Inertial) => &mut l.torque_i,
                (DisturbanceKind::Torque, DisturbanceFrame::Body) => &mut l.torque_b,
            };
            *slot += d.value;
        }
        l
    }
}

impl<T: Real> Loads<T> {
    /// The total force in the inertial frame and torque in the body frame at
    /// attitude `q`, N and N·m.
    #[must_use]
    #[inline(always)]
    pub fn resolved(&self, q: &UnitQuaternion<T>) -> (Vector3<T>, Vector3<T>) {
        (
            self.force_i + rotate(q, &self.force_b),
            self.torque_b + rotate_back(q, &self.torque_i),
        )
    }
}
