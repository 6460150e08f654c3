//! The series the figures are drawn from, computed from a [`Log`].
//!
//! These are plain functions over slices so they can be tested on their own.

use crate::log::Log;

/// A polyline: `(t, value)` points with no gap inside.
pub type Segment = Vec<(f64, f64)>;

/// Splits `(t, v)` into runs of defined, finite values; an empty or
/// non-finite cell ends a run (a gap in the plot).
pub fn segments(t: &[f64], v: &[Option<f64>]) -> Vec<Segment> {
    let mut out = Vec::new();
    let mut cur: Segment = Vec::new();
    for (&ti, vi) in t.iter().zip(v) {
        match vi {
            Some(x) if x.is_finite() => cur.push((ti, *x)),
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The segments of a named column, or `None` if the log has no such column.
pub fn column_segments(log: &Log, name: &str) -> Option<Vec<Segment>> {
    log.column(name).map(|c| segments(log.time(), c))
}

/// Element-wise `a − b`, `None` where either is undefined.
pub fn difference(a: &[Option<f64>], b: &[Option<f64>]) -> Vec<Option<f64>> {
    a.iter().zip(b).map(|(a, b)| Some((*a)? - (*b)?)).collect()
}

/// `‖r − r_d‖` per row, `None` where any desired component is undefined.
/// `None` as a whole when the log has no `x_d, y_d, z_d` columns.
pub fn tracking_error(log: &Log) -> Option<Vec<Option<f64>>> {
    let [x, y, z] = ["x", "y", "z"].map(|c| log.column(c));
    let [xd, yd, zd] = ["x_d", "y_d", "z_d"].map(|c| log.column(c));
    let (x, y, z, xd, yd, zd) = (x?, y?, z?, xd?, yd?, zd?);
    Some(
        (0..log.len())
            .map(|i| {
                let ex = x[i]? - xd[i]?;
                let ey = y[i]? - yd[i]?;
                let ez = z[i]? - zd[i]?;
                Some((ex * ex + ey * ey + ez * ez).sqrt())
            })
            .collect(),
    )
}

/// Cumulative rotation `∫ω dt` (rad) by the trapezoid rule, starting at 0.
///
/// An interval where either end is undefined or non-finite adds nothing.
pub fn cumulative_rotation(t: &[f64], w: &[Option<f64>]) -> Vec<f64> {
    let mut out = Vec::with_capacity(t.len());
    let mut acc = 0.0;
    for i in 0..t.len().min(w.len()) {
        if i > 0
            && let (Some(a), Some(b)) = (w[i - 1], w[i])
        {
            let inc = 0.5 * (a + b) * (t[i] - t[i - 1]);
            if inc.is_finite() {
                acc += inc;
            }
        }
        out.push(acc);
    }
    out
}

/// RMS and maximum of the defined, finite values (`None` if there are none).
pub fn rms_max(v: &[Option<f64>]) -> Option<(f64, f64)> {
    let mut n = 0usize;
    let mut sum = 0.0;
    let mut max = f64::NEG_INFINITY;
    for x in v.iter().flatten().filter(|x| x.is_finite()) {
        n += 1;
        sum += x * x;
        max = max.max(x.abs());
    }
    (n > 0).then(|| ((sum / n as f64).sqrt(), max))
}

/// Indices of `count` rows at evenly spaced times from `from` to `to`
/// (the row nearest each time; `t` must be non-decreasing).
pub fn snapshot_indices(t: &[f64], (from, to): (f64, f64), count: usize) -> Vec<usize> {
    if t.is_empty() || count == 0 {
        return Vec::new();
    }
    let nearest = |target: f64| {
        let j = t.partition_point(|&x| x < target).min(t.len() - 1);
        if j > 0 && (target - t[j - 1]).abs() <= (t[j] - target).abs() {
            j - 1
        } else {
            j
        }
    };
    if count == 1 {
        return vec![nearest(from)];
    }
    (0..count)
        .map(|k| nearest(from + (to - from) * k as f64 / (count - 1) as f64))
        .collect()
}

/// The part of the run in which the vehicle moves: from the first sample to
/// shortly after the last one whose speed or body rate exceeds 5 % of its
/// maximum over the run (plus 5 % of the duration). A run that ends still
/// moving, or never moves, gives the whole run. Snapshots are spread over
/// this window so that a manoeuvre followed by a long hover is not drawn
/// as eight vehicles stacked at the hover point.
pub fn active_window(log: &Log) -> (f64, f64) {
    let t = log.time();
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let norm = |names: [&str; 3]| -> Vec<f64> {
        let cols = names.map(|n| log.column(n));
        (0..t.len())
            .map(|i| {
                cols.iter()
                    .map(|c| {
                        c.and_then(|c| c[i])
                            .filter(|v| v.is_finite())
                            .unwrap_or(0.0)
                    })
                    .map(|v| v * v)
                    .sum::<f64>()
                    .sqrt()
            })
            .collect()
    };
    let speed = norm(["vx", "vy", "vz"]);
    let rate = norm(["wx", "wy", "wz"]);
    let vmax = speed.iter().copied().fold(0.0, f64::max);
    let wmax = rate.iter().copied().fold(0.0, f64::max);
    let last = (0..t.len())
        .rev()
        .find(|&i| (vmax > 0.0 && speed[i] > 0.05 * vmax) || (wmax > 0.0 && rate[i] > 0.05 * wmax));
    match last {
        Some(i) if t[i] > t0 => (t0, (t[i] + 0.05 * (t1 - t0)).min(t1)),
        _ => (t0, t1),
    }
}

/// Reduces a polyline to at most about `2 * buckets` points by keeping the
/// minimum and maximum of each bucket of consecutive points (in time order),
/// plus the first and last points, so spikes survive. Shorter input is
/// returned unchanged.
pub fn decimate(seg: &[(f64, f64)], buckets: usize) -> Segment {
    let buckets = buckets.max(1);
    if seg.len() <= 2 * buckets + 2 {
        return seg.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets + 2);
    out.push(seg[0]);
    let inner = &seg[1..seg.len() - 1];
    let per = inner.len().div_ceil(buckets);
    for chunk in inner.chunks(per) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out.push(seg[seg.len() - 1]);
    out
}

/// Rotates body vector `v` into the inertial frame by `q = (w, x, y, z)`
/// (normalised here; identity if `q` is zero or not finite).
pub fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if !(n.is_finite() && n > 0.0) {
        return v;
    }
    let (w, u) = (q[0] / n, [q[1] / n, q[2] / n, q[3] / n]);
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    // v' = v + 2w (u × v) + 2 u × (u × v)
    let c1 = cross(u, v);
    let c2 = cross(u, c1);
    [
        v[0] + 2.0 * (w * c1[0] + c2[0]),
        v[1] + 2.0 * (w * c1[1] + c2[1]),
        v[2] + 2.0 * (w * c1[2] + c2[2]),
    ]
}

/// Times at which the quaternion in columns `names` (w, x, y, z) changes
/// sign between two rows (their dot product is negative): q and −q are the
/// same attitude, so the curves jump there though the vehicle does not.
pub fn sign_flips(log: &Log, names: [&str; 4]) -> Vec<f64> {
    let cols = names.map(|n| log.column(n));
    let [Some(w), Some(x), Some(y), Some(z)] = cols else {
        return Vec::new();
    };
    let q = |i: usize| Some([w[i]?, x[i]?, y[i]?, z[i]?]);
    let t = log.time();
    (1..log.len())
        .filter(|&i| {
            matches!((q(i - 1), q(i)), (Some(a), Some(b))
                if a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0.0)
        })
        .map(|i| t[i])
        .collect()
}
