//! The Gymnasium environments' observation, reward and termination, for
//! every vehicle of a batch in one pass (`quatcopter.gym.engine` documents
//! them for users; this is their one implementation, shared by the single
//! and the vector environment).

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use quatcopter_core::trajectory::Reference;
use rayon::prelude::*;

use crate::batch::PyBatch;
use crate::fleet::{Fleet, PyRunSet};

/// The observation's entries, in order.
pub const OBS_COLUMNS: [&str; 24] = [
    "ex",
    "ey",
    "ez",
    "evx",
    "evy",
    "evz",
    "r00",
    "r01",
    "r02",
    "r10",
    "r11",
    "r12",
    "r20",
    "r21",
    "r22",
    "wx",
    "wy",
    "wz",
    "omega1",
    "omega2",
    "omega3",
    "omega4",
    "cos_yaw_d",
    "sin_yaw_d",
];

/// Each entry's upper bound (the observation is clipped to it).
pub const OBS_HIGH: [f64; 24] = [
    10.0, 10.0, 10.0, 50.0, 50.0, 50.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 100.0, 100.0,
    100.0, 1.5, 1.5, 1.5, 1.5, 1.0, 1.0,
];

/// Each entry's lower bound.
pub const OBS_LOW: [f64; 24] = [
    -10.0, -10.0, -10.0, -50.0, -50.0, -50.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0,
    -100.0, -100.0, -100.0, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0,
];

/// Why an episode ends: `info["termination"]`'s names, by code.
pub const REASONS: [&str; 4] = ["", "crashed", "left_box", "diverged"];

/// Observes every vehicle of `batch` against its trajectory's path point
/// at its time: returns new arrays `(obs (N, 24), reward (N,), reason (N,)
/// int8)`.
///
/// Per vehicle, with `r_d, ṙ_d, ψ_d` its reference: `obs = (r − r_d,
/// v − ṙ_d, R(q) row-major, ω, Ω/Ω_max, cos ψ_d, sin ψ_d)` clipped to
/// [`OBS_LOW`], [`OBS_HIGH`]; `reward = exp(−c)`, `c = ‖r − r_d‖ +
/// 0.1 ‖v − ṙ_d‖ + 0.05 ‖ω‖ + 0.1 (1 − cos(ψ − ψ_d))` with ψ the heading
/// of body x (unclipped values); `reason` 3 (diverged) when the batch
/// stopped the vehicle, else 1 (crashed) when `z < 0`, else 2 (left the
/// box) when `|r − r_d| > box` on any axis, else 0.
///
/// # Errors
/// `ValueError` when a trajectory gives no path point (an attitude
/// schedule).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn observe<'py>(
    py: Python<'py>,
    fleet: &Bound<'_, PyAny>,
    r#box: f64,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i8>>,
)> {
    if let Ok(b) = fleet.cast::<PyBatch>() {
        observe_fleet(py, &*b.borrow(), r#box)
    } else if let Ok(r) = fleet.cast::<PyRunSet>() {
        observe_fleet(py, &*r.borrow(), r#box)
    } else {
        Err(pyo3::exceptions::PyTypeError::new_err(
            "observe() takes a quatcopter.Batch or a quatcopter.RunSet",
        ))
    }
}

/// [`observe`] of any [`Fleet`].
#[allow(clippy::type_complexity)]
fn observe_fleet<'py, F: Fleet>(
    py: Python<'py>,
    fleet: &F,
    r#box: f64,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<i8>>,
)> {
    let n = fleet.len();
    let mut obs = vec![0.0; n * OBS_COLUMNS.len()];
    let mut reward = vec![0.0; n];
    let mut reason = vec![0i8; n];
    let b = fleet;
    py.detach(|| {
        obs.par_chunks_mut(OBS_COLUMNS.len() * CHUNK)
            .zip(reward.par_chunks_mut(CHUNK))
            .zip(reason.par_chunks_mut(CHUNK))
            .enumerate()
            .try_for_each(|(c, ((o, r), why))| {
                let rows = o.chunks_exact_mut(OBS_COLUMNS.len());
                for (k, ((row, r), why)) in rows.zip(r).zip(why).enumerate() {
                    (*r, *why) = observe_one(b, c * CHUNK + k, r#box, row)?;
                }
                Ok(())
            })
    })
    .map_err(|(i, t): (usize, f64)| {
        pyo3::exceptions::PyValueError::new_err(format!(
            "vehicle {i}: its trajectory gives no path point at t = {t} s (an attitude schedule)"
        ))
    })?;
    let obs = PyArray1::from_vec(py, obs)
        .reshape([n, OBS_COLUMNS.len()])
        .expect("n * 24 elements");
    Ok((
        obs,
        PyArray1::from_vec(py, reward),
        PyArray1::from_vec(py, reason),
    ))
}

/// Vehicles per parallel task of [`observe`].
const CHUNK: usize = 256;

/// Vehicle `i`'s observation into `row`; returns its reward and
/// termination code, or `(i, t)` when its trajectory has no path point at
/// its time `t`.
fn observe_one<F: Fleet>(
    fleet: &F,
    i: usize,
    r#box: f64,
    row: &mut [f64],
) -> Result<(f64, i8), (usize, f64)> {
    let t = fleet.time(i);
    let Reference::Path(p) = fleet.trajectory(i).reference(t) else {
        return Err((i, t));
    };
    let s = fleet.state(i);
    let e_p = s.position_i - p.position;
    let e_v = s.velocity_i - p.velocity;
    let m = *s.attitude_ib.to_rotation_matrix().matrix();
    row[0..3].copy_from_slice(e_p.as_slice());
    row[3..6].copy_from_slice(e_v.as_slice());
    for a in 0..3 {
        for c in 0..3 {
            row[6 + 3 * a + c] = m[(a, c)];
        }
    }
    row[15..18].copy_from_slice(s.rates_b.as_slice());
    let max = fleet.max_rotor_speed(i);
    for k in 0..4 {
        row[18 + k] = s.rotor_speeds[k] / max;
    }
    let (sy, cy) = p.yaw.sin_cos();
    row[22] = cy;
    row[23] = sy;
    let (hx, hy) = (m[(0, 0)], m[(1, 0)]);
    let cos_e = (hx * cy + hy * sy) / (hx.hypot(hy) + 1e-12);
    let cost = e_p.norm() + 0.1 * e_v.norm() + 0.05 * s.rates_b.norm() + 0.1 * (1.0 - cos_e);
    let reason = if !fleet.flying(i) {
        3
    } else if s.position_i.z < 0.0 {
        1
    } else if e_p.iter().any(|e| e.abs() > r#box) {
        2
    } else {
        0
    };
    for (k, v) in row.iter_mut().enumerate() {
        *v = v.clamp(OBS_LOW[k], OBS_HIGH[k]);
    }
    Ok(((-cost).exp(), reason))
}
