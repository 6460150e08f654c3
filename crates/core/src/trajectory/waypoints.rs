//! Minimum-jerk segments through timed waypoints.

use nalgebra::Vector3;

use super::PathPoint;
use crate::params::ParamError;

/// A point to pass at a given time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// s.
    pub time: f64,
    /// m, inertial.
    pub position: Vector3<f64>,
    /// rad (not wrapped: 0 → 2π is a full turn).
    pub yaw: f64,
}

/// Rest-to-rest minimum-jerk segments between consecutive waypoints: on each
/// segment `p(τ) = p_i + (p_j − p_i) s(τ)` with
/// `s = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = (t − t_i)/(t_j − t_i)` (zero velocity and
/// acceleration at every waypoint; continuous position, velocity and
/// acceleration). Yaw follows the same profile. Before the first waypoint the
/// path holds the first, after the last it holds the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    points: Vec<Waypoint>,
}

impl Waypoints {
    /// # Errors
    /// `trajectory.points` when empty, not finite, or with times not strictly
    /// increasing.
    pub fn new(points: Vec<Waypoint>) -> Result<Self, ParamError> {
        if points.is_empty() {
            return Err(ParamError::new(
                "trajectory.points",
                "needs at least one waypoint",
            ));
        }
        for (i, p) in points.iter().enumerate() {
            if !(p.time.is_finite()
                && p.yaw.is_finite()
                && p.position.iter().all(|v| v.is_finite()))
            {
                return Err(ParamError::new(
                    "trajectory.points",
                    format!("waypoint {} has a value that is not finite", i + 1),
                ));
            }
            if i > 0 && p.time <= points[i - 1].time {
                return Err(ParamError::new(
                    "trajectory.points",
                    format!(
                        "waypoint {} has time {} s, not after the previous one ({} s)",
                        i + 1,
                        p.time,
                        points[i - 1].time
                    ),
                ));
            }
        }
        Ok(Self { points })
    }

    /// The waypoints.
    #[must_use]
    pub fn points(&self) -> &[Waypoint] {
        &self.points
    }

    /// The reference at `t`.
    #[must_use]
    pub fn sample(&self, t: f64) -> PathPoint {
        let pts = &self.points;
        let first = &pts[0];
        let last = &pts[pts.len() - 1];
        if t <= first.time {
            return PathPoint::hold(first.position, first.yaw);
        }
        if t >= last.time {
            return PathPoint::hold(last.position, last.yaw);
        }
        // First waypoint strictly after t; t > first.time so j ≥ 1.
        let j = pts.partition_point(|p| p.time <= t);
        let (a, b) = (&pts[j - 1], &pts[j]);
        let span = b.time - a.time;
        let tau = (t - a.time) / span;
        let (s, ds, dds) = min_jerk(tau);
        let dp = b.position - a.position;
        let dyaw = b.yaw - a.yaw;
        PathPoint {
            position: a.position + dp * s,
            velocity: dp * (ds / span),
            acceleration: dp * (dds / (span * span)),
            yaw: a.yaw + dyaw * s,
        }
    }
}

/// The rest-to-rest minimum-jerk profile and its first two derivatives in τ.
fn min_jerk(tau: f64) -> (f64, f64, f64) {
    let t2 = tau * tau;
    let t3 = t2 * tau;
    (
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * tau + t2),
        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2),
    )
}
