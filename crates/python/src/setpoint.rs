//! The environments' setpoint actions (`quatcopter.gym.actions`): an
//! action row as the `Reference` the preset cascade is entered at, against
//! the task's path point. One implementation for the batch engine and for
//! caller-stepped runs.

use nalgebra::Vector3;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quatcopter_core::trajectory::{PathPoint, RatesPoint, Reference, Trajectory, VelocityPoint};

use crate::arrays::matrix;

/// The physical scales of the normalised setpoint actions.
#[derive(Debug, Clone, Copy)]
pub struct Scales {
    /// Body rate at `|a| = 1`, rad/s.
    pub max_rate: f64,
    /// Position offset at `|a| = 1`, m.
    pub max_offset: f64,
    /// Speed per axis at `|a| = 1`, m/s.
    pub max_speed: f64,
}

/// How an action row enters the cascade.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActionMode {
    /// `Reference::Rates`: thrust `(1 + a0) m g`, rates `max_rate · a[1..4]`.
    Rates,
    /// `Reference::Path`: the task's point plus `max_offset · a[0..3]`,
    /// yaw `ψ_d + π a3`.
    Position,
    /// `Reference::Velocity`: `max_speed · a[0..3]`, yaw `ψ_d + π a3`.
    Velocity,
}

impl ActionMode {
    fn parse(s: &str) -> PyResult<Self> {
        match s {
            "rates" => Ok(Self::Rates),
            "position" => Ok(Self::Position),
            "velocity" => Ok(Self::Velocity),
            _ => Err(PyValueError::new_err(format!(
                "mode must be rates, position or velocity; got {s:?}"
            ))),
        }
    }

    /// The setpoint for action `a` (each entry in [-1, 1]) against the
    /// task's path point `p`.
    fn reference(self, a: &[f64; 4], p: &PathPoint, k: Scales) -> Reference {
        let v3 = |s: f64| Vector3::new(a[0], a[1], a[2]) * s;
        let yaw = p.yaw + core::f64::consts::PI * a[3];
        match self {
            Self::Rates => Reference::Rates(RatesPoint {
                rates_b: Vector3::new(a[1], a[2], a[3]) * k.max_rate,
                thrust_to_weight: 1.0 + a[0],
            }),
            Self::Position => Reference::Path(PathPoint {
                position: p.position + v3(k.max_offset),
                velocity: p.velocity,
                acceleration: p.acceleration,
                yaw,
            }),
            Self::Velocity => Reference::Velocity(VelocityPoint {
                velocity: v3(k.max_speed),
                acceleration: Vector3::zeros(),
                yaw,
            }),
        }
    }
}

/// Checked setpoint actions: one row per vehicle.
#[derive(Debug, Clone)]
pub struct Setpoints {
    mode: ActionMode,
    rows: Vec<[f64; 4]>,
    scales: Scales,
}

impl Setpoints {
    /// `actions` (an `(n, 4)` float64 array, entries in [-1, 1]) in `mode`
    /// (`"rates"`, `"position"`, `"velocity"`).
    ///
    /// # Errors
    /// `ValueError` for another mode, shape, a non-finite entry or one
    /// outside [-1, 1] (naming it); `TypeError` for another dtype.
    pub fn read(
        mode: &str,
        actions: &Bound<'_, PyAny>,
        n: usize,
        scales: Scales,
    ) -> PyResult<Self> {
        let mode = ActionMode::parse(mode)?;
        let a = matrix(actions, "actions", n, 4)?;
        let a = a.as_array();
        if let Some(((r, c), v)) = a.indexed_iter().find(|(_, v)| v.abs() > 1.0) {
            return Err(PyValueError::new_err(format!(
                "`actions`[{r}, {c}] = {v}: setpoint actions must be in [-1, 1]"
            )));
        }
        let rows = a
            .rows()
            .into_iter()
            .map(|r| [r[0], r[1], r[2], r[3]])
            .collect();
        Ok(Self { mode, rows, scales })
    }

    /// Vehicle `i`'s setpoint at its time `t` on the task's `trajectory`.
    ///
    /// # Errors
    /// `ValueError` when the trajectory gives no path point at `t` (an
    /// attitude schedule): the setpoints are taken about a path point.
    pub fn reference(&self, i: usize, trajectory: &Trajectory, t: f64) -> PyResult<Reference> {
        match trajectory.reference(t) {
            Reference::Path(p) => Ok(self.mode.reference(&self.rows[i], &p, self.scales)),
            _ => Err(PyValueError::new_err(format!(
                "vehicle {i}: its trajectory gives no path point at t = {t} s (an attitude schedule); setpoint actions are taken about a path"
            ))),
        }
    }
}
