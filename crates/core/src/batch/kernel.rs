//! The lane kernel: reference, cascade, RK4 and bookkeeping for one block.
//!
//! Per step and block: (1) each flying lane's reference from its own
//! [`crate::trajectory::Trajectory`] (circles over the lanes, the others
//! scalar, gathered into the block);
//! (2) the cascade over the lanes; (3) one RK4 step of the plant over the
//! lanes, voltages held, quaternion renormalised; (4) per lane, the checks of
//! `Simulation::run` (divergence before the step, finiteness after it).
//!
//! The plant (2–3) is written operation for operation as
//! [`crate::dynamics::derivative`], [`crate::dynamics::rk4_step`] and
//! nalgebra's quaternion and vector operations compute it, so a lane gives
//! the scalar result bit for bit. The cascade is the paper's (eqs. 9, 10–12,
//! 7, 8 geodesic, mixer clamp, 13) reformulated without the transcendentals
//! that would stop vectorisation: the desired quaternion comes from the
//! thrust direction by half-angle formulas instead of `asin`, `atan2` and
//! three `sin_cos`; the geodesic error's angle uses [`atan_pos`], and `sin_cos(ψ_d/2)` is
//! [`sin_cos`] (`sin ψ_d`, `cos ψ_d` by the double-angle formulas). These agree
//! with the scalar cascade to rounding (a few ulp).

// Lane loops index by lane on purpose: `for i in 0..LANES` over fixed
// arrays is the form the vectoriser turns into one instruction.
#![allow(clippy::needless_range_loop)]

use super::VehicleStatus;
use super::lanes::{LANES, V, atan_pos, sin_cos};
use super::soa::{Block, LaneReference, LaneState, Params};
use crate::trajectory::Reference;

/// The time derivative of a [`LaneState`].
#[derive(Clone, Copy)]
struct LaneDot {
    p: [V; 3],
    v: [V; 3],
    q: [V; 4],
    w: [V; 3],
    o: [V; 4],
}

impl LaneDot {
    /// `(self + o)`, field by field.
    #[inline(always)]
    fn add(&self, o: &Self) -> Self {
        Self {
            p: add3(&self.p, &o.p),
            v: add3(&self.v, &o.v),
            q: a4(|i| self.q[i] + o.q[i]),
            w: add3(&self.w, &o.w),
            o: a4(|i| self.o[i] + o.o[i]),
        }
    }

    /// `self · h`, field by field.
    #[inline(always)]
    fn scale(&self, h: f64) -> Self {
        Self {
            p: a3(|i| self.p[i] * h),
            v: a3(|i| self.v[i] * h),
            q: a4(|i| self.q[i] * h),
            w: a3(|i| self.w[i] * h),
            o: a4(|i| self.o[i] * h),
        }
    }
}

/// `[f(0), f(1), f(2)]`, built in place.
#[inline(always)]
fn a3(f: impl Fn(usize) -> V) -> [V; 3] {
    [f(0), f(1), f(2)]
}

/// `[f(0), f(1), f(2), f(3)]`, built in place.
#[inline(always)]
fn a4(f: impl Fn(usize) -> V) -> [V; 4] {
    [f(0), f(1), f(2), f(3)]
}

#[inline(always)]
fn add3(a: &[V; 3], b: &[V; 3]) -> [V; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a × b`, as nalgebra forms it.
#[inline(always)]
fn cross(a: &[V; 3], b: &[V; 3]) -> [V; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Hamilton product `a ⊗ b` (w, x, y, z), as nalgebra forms it.
#[inline(always)]
fn qmul(a: &[V; 4], b: &[V; 4]) -> [V; 4] {
    let (aw, ax, ay, az) = (a[0], a[1], a[2], a[3]);
    let (bw, bx, by, bz) = (b[0], b[1], b[2], b[3]);
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

/// The plant derivative, eqs. (3)–(6): [`crate::dynamics::derivative`]
/// over lanes.
#[inline(always)]
fn derivative(s: &LaneState, u: &[V; 4], p: &Params) -> LaneDot {
    let zero = V::splat(0.0);
    // Eq. (3).
    let sq: [V; 4] = a4(|i| s.o[i] * s.o[i]);
    let (s1, s2, s3, s4) = (sq[0], sq[1], sq[2], sq[3]);
    let thrust = p.k * (s1 + s2 + s3 + s4);
    let torque = [
        p.k_ly * (s1 + s2 - s3 - s4),
        p.k_lx * (-s1 + s2 + s3 - s4),
        p.b * (-s1 + s2 - s3 + s4),
    ];
    // Eq. (4): R(q) (0, 0, F) as nalgebra rotates a vector:
    // t = 2 q_v × r, q_w t + q_v × t + r.
    let qv = [s.q[1], s.q[2], s.q[3]];
    let rhs = [zero, zero, thrust];
    let t = cross(&qv, &rhs);
    let t = a3(|i| t[i] * 2.0);
    let c = cross(&qv, &t);
    let thrust_i: [V; 3] = a3(|i| t[i] * s.q[0] + c[i] + rhs[i]);
    let acceleration = [
        thrust_i[0] / p.mass - zero,
        thrust_i[1] / p.mass - zero,
        thrust_i[2] / p.mass - p.gravity,
    ];
    // Eq. (5).
    let momentum: [V; 3] = a3(|i| p.inertia[i] * s.w[i]);
    let gyro = cross(&s.w, &momentum);
    let angular: [V; 3] = a3(|i| (torque[i] - gyro[i]) * p.inverse_inertia[i]);
    // q̇ = ½ q ⊗ (0, ω).
    let qd = qmul(&s.q, &[zero, s.w[0], s.w[1], s.w[2]]);
    let qd = a4(|i| qd[i] * 0.5);
    // Eq. (6).
    let od: [V; 4] = a4(|i| (p.idle * u[i] - s.o[i]) / p.time_constant);
    LaneDot {
        p: s.v,
        v: acceleration,
        q: qd,
        w: angular,
        o: od,
    }
}

/// `x + h ẋ` with the quaternion renormalised, as `State::advanced` does.
#[inline(always)]
fn advanced(s: &LaneState, d: &LaneDot, h: f64) -> LaneState {
    let q: [V; 4] = a4(|i| s.q[i] + d.q[i] * h);
    // nalgebra's norm of (x, y, z, w): (x² + z²) + (y² + w²).
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let n = ((x * x + z * z) + (y * y + w * w)).sqrt();
    LaneState {
        p: a3(|i| s.p[i] + d.p[i] * h),
        v: a3(|i| s.v[i] + d.v[i] * h),
        q: a4(|i| q[i] / n),
        w: a3(|i| s.w[i] + d.w[i] * h),
        o: a4(|i| s.o[i] + d.o[i] * h),
    }
}

/// One classical RK4 step, as [`crate::dynamics::rk4_step`].
#[inline(always)]
fn rk4(s: &LaneState, u: &[V; 4], p: &Params, h: f64) -> LaneState {
    // The sums in rk4_step's order, (k1 + k4) + (k2 + k3)·2, each formed
    // as soon as its terms exist, so that fewer stages are live at once.
    let k1 = derivative(s, u, p);
    let k2 = derivative(&advanced(s, &k1, 0.5 * h), u, p);
    let k3 = derivative(&advanced(s, &k2, 0.5 * h), u, p);
    let k23 = k2.add(&k3);
    let k4 = derivative(&advanced(s, &k3, h), u, p);
    let k = k1.add(&k4).add(&k23.scale(2.0)).scale(1.0 / 6.0);
    advanced(s, &k, h)
}

/// What the cascade hands on: voltages, and `‖r − r_d‖` (0 on attitude
/// lanes) for the divergence check.
struct Control {
    voltages: [V; 4],
    position_error: V,
}

/// The paper's cascade over lanes (geodesic error, clamping mixer).
#[inline(always)]
fn cascade(s: &LaneState, r: &LaneReference, p: &Params) -> Control {
    let zero = V::splat(0.0);
    let one = V::splat(1.0);
    let path = |a: V, b: V| r.is_path.select(|x| x != 0.0, a, b);

    // Eq. (9): a = −K_pt (r − r_d) − K_vt (ṙ − ṙ_d) [+ r̈_d].
    let e_r: [V; 3] = a3(|i| s.p[i] - r.r[i]);
    let mut a = [zero; 3];
    for i in 0..3 {
        let c = -(p.kp_t[i] * e_r[i]) - p.kv_t[i] * (s.v[i] - r.v[i]);
        a[i] = p.feedforward.select(|f| f != 0.0, c + r.a[i], c);
    }
    let position_error = path(
        ((e_r[0] * e_r[0] + e_r[1] * e_r[1]) + e_r[2] * e_r[2]).sqrt(),
        zero,
    );

    // Eq. (10): F = m n, n = ‖(ax, ay, az + g)‖.
    let (ax, ay, az_g) = (a[0], a[1], a[2] + p.gravity);
    let n = (ax * ax + ay * ay + az_g * az_g).sqrt();
    let thrust_path = n.select(|n| n == 0.0, zero, p.mass * n);

    // Eqs. (11), (12), (7) without trigonometry. With c, s = cos ψ_d, sin ψ_d,
    // the thrust direction in the yaw frame is (u, −e, w)/n with
    // u = ax c + ay s, e = ax s − ay c, w = az + g, so sin φ_d = e/n,
    // cos φ_d = h/n (h = √(u² + w²) ≥ 0), and θ_d = atan2(u, w). The half
    // angles follow without cancellation:
    //   cos(φ/2) = √((n + h)/2n), sin(φ/2) = e / (2n cos(φ/2));
    //   w ≥ 0: cos(θ/2) = √((h + w)/2h), sin(θ/2) = u / (2h cos(θ/2));
    //   w < 0: sin(θ/2) = ±√((h − w)/2h) (sign of u), cos(θ/2) = |u| / (2h |sin(θ/2)|).
    // n = 0 (free fall asked) gives a level q_d, h = 0 gives θ_d = 0, as
    // `thrust_and_tilt` does.
    let (shy, chy) = sin_cos(r.yaw * 0.5);
    let sy = (shy * chy) * 2.0;
    let cy = chy * chy - shy * shy;
    let u = ax * cy + ay * sy;
    let e = ax * sy - ay * cy;
    let h = (u * u + az_g * az_g).sqrt();
    let safe_n = n.select(|n| n > 0.0, n, one);
    let safe_h = h.select(|h| h > 0.0, h, one);
    let c_roll_n = ((safe_n + h) / (safe_n * 2.0)).sqrt();
    let s_roll_n = e / ((safe_n * 2.0) * c_roll_n);
    let up = |a: V, b: V| az_g.select(|w| w >= 0.0, a, b);
    let two_h = safe_h * 2.0;
    let root = (up(safe_h + az_g, safe_h - az_g) / two_h).sqrt();
    let other = up(u, u.abs()) / (two_h * root);
    let c_pitch = up(root, other);
    let s_pitch = up(other, root.copysign(u));
    let level = n.select(|n| n > 0.0, zero, one);
    let flat = h.select(|h| h > 0.0, zero, one);
    let cr = level.select(|l| l != 0.0, one, c_roll_n);
    let sr = level.select(|l| l != 0.0, zero, s_roll_n);
    let cp = (level + flat).select(|l| l != 0.0, one, c_pitch);
    let sp = (level + flat).select(|l| l != 0.0, zero, s_pitch);
    let q_path = [
        cr * cp * chy + sr * sp * shy,
        sr * cp * chy - cr * sp * shy,
        cr * sp * chy + sr * cp * shy,
        cr * cp * shy - sr * sp * chy,
    ];

    // Attitude schedule lanes: q_d, ω_d and thrust given.
    let thrust = path(thrust_path, r.thrust_to_weight * p.mass * p.gravity);
    let qd: [V; 4] = a4(|i| path(q_path[i], r.q[i]));
    let wd: [V; 3] = a3(|i| path(zero, r.w[i]));

    // Eq. (8), geodesic: q_e = q_d* ⊗ q on q_e.w ≥ 0, e = 2 ln q_e.
    let qe = qmul(&[qd[0], -qd[1], -qd[2], -qd[3]], &s.q);
    let flip = qe[0].select(|w| w < 0.0, V::splat(-1.0), one);
    let qe = a4(|i| qe[i] * flip);
    let (vx, vy, vz) = (qe[1], qe[2], qe[3]);
    let vn = (vx * vx + vy * vy + vz * vz).sqrt();
    let scale = vn.select(
        |n| n == 0.0,
        zero,
        atan_pos(vn, qe[0]) / vn.select(|n| n == 0.0, one, vn),
    );
    let v = [vx, vy, vz];
    let err = a3(|i| vn.select(|n| n == 0.0, zero, v[i] * scale) * 2.0);
    // τ = ω × Iω + I (−K_pr e − K_vr (ω − ω_d)).
    let iw: [V; 3] = a3(|i| p.inertia[i] * s.w[i]);
    let gyro = cross(&s.w, &iw);
    let mut torque = [zero; 3];
    for i in 0..3 {
        let wanted = -(p.kp_r[i] * err[i]) - p.kv_r[i] * (s.w[i] - wd[i]);
        torque[i] = gyro[i] + p.inertia[i] * wanted;
    }

    // Mixer: eq. (3)⁻¹, Ωi² clamped to [0, Ω_max²], Ω_d = √.
    let ma = thrust / p.k;
    let mb = torque[0] / p.k_ly;
    let mc = torque[1] / p.k_lx;
    let md = torque[2] / p.b;
    let squares = [
        (ma + mb - mc - md) * 0.25,
        (ma + mb + mc + md) * 0.25,
        (ma - mb + mc - md) * 0.25,
        (ma - mb - mc + md) * 0.25,
    ];
    let mut speeds_d = [zero; 4];
    for i in 0..4 {
        speeds_d[i] = squares[i].clamp(zero, p.max_square).sqrt();
    }

    // Eq. (13).
    let mut voltages = [zero; 4];
    for i in 0..4 {
        voltages[i] =
            ((p.one_minus_tk * s.o[i] + p.tk * speeds_d[i]) * p.inverse_idle).clamp(zero, one);
    }
    Control {
        voltages,
        position_error,
    }
}

/// Gathers each flying lane's reference at its own time: circles over the
/// lanes (as `Circle::sample` computes them, with [`sin_cos`]), every
/// other trajectory by its own scalar `Trajectory::reference`.
#[inline(always)]
fn gather_references(b: &mut Block, dt: f64) {
    let r = &mut b.reference;
    let p = &b.params;
    for i in 0..LANES {
        let t = b.tick[i] as f64 * dt;
        r.time.0[i] = t;
        if !b.status[i].is_flying() || p.circle.0[i] != 0.0 {
            continue;
        }
        match b.trajectory[i].reference(t) {
            Reference::Path(pp) => {
                r.is_path.0[i] = 1.0;
                for a in 0..3 {
                    r.r[a].0[i] = pp.position[a];
                    r.v[a].0[i] = pp.velocity[a];
                    r.a[a].0[i] = pp.acceleration[a];
                }
                r.yaw.0[i] = pp.yaw;
            }
            Reference::Attitude(ap) => {
                r.is_path.0[i] = 0.0;
                let q = ap.attitude.quaternion();
                r.q[0].0[i] = q.w;
                r.q[1].0[i] = q.i;
                r.q[2].0[i] = q.j;
                r.q[3].0[i] = q.k;
                for a in 0..3 {
                    r.w[a].0[i] = ap.rates_b[a];
                }
                r.thrust_to_weight.0[i] = ap.thrust_to_weight;
            }
            // A `Trajectory` yields paths and attitude schedules only.
            Reference::Velocity(_) | Reference::Rates(_) => {}
        }
    }
    if p.circle.0.iter().all(|&c| c == 0.0) {
        return;
    }
    // x_d = Cx + R cos ωt, y_d = Cy + R sin ωt, z_d = H and derivatives.
    let w = p.circle_rate;
    let angle = w * r.time;
    let (s, c) = sin_cos(angle);
    let rad = p.circle_radius;
    let zero = V::splat(0.0);
    let circle = |new: V, old: V| p.circle.select(|x| x != 0.0, new, old);
    r.is_path = circle(V::splat(1.0), r.is_path);
    r.r = [
        circle(p.circle_center[0] + rad * c, r.r[0]),
        circle(p.circle_center[1] + rad * s, r.r[1]),
        circle(p.circle_altitude, r.r[2]),
    ];
    r.v = [
        circle(-rad * w * s, r.v[0]),
        circle(rad * w * c, r.v[1]),
        circle(zero, r.v[2]),
    ];
    r.a = [
        circle(-rad * w * w * c, r.a[0]),
        circle(-rad * w * w * s, r.a[1]),
        circle(zero, r.a[2]),
    ];
    let yaw = p.circle_follow.select(|f| f != 0.0, angle, p.circle_yaw);
    r.yaw = circle(yaw, r.yaw);
}

/// `0` for a lane whose every component is finite, NaN otherwise (`x · 0`
/// is NaN exactly for infinite and NaN `x`).
#[inline(always)]
fn finite_probe(s: &LaneState) -> V {
    let mut acc = V::splat(0.0);
    for x in s.p.iter().chain(&s.v).chain(&s.q).chain(&s.w).chain(&s.o) {
        acc = acc + *x * 0.0;
    }
    acc
}

/// One closed-loop step of a block.
#[inline(always)]
fn step_block(b: &mut Block, dt: f64) {
    if b.status.iter().all(|s| !s.is_flying()) {
        return;
    }
    gather_references(b, dt);
    let control = cascade(&b.state, &b.reference, &b.params);
    b.voltages = control.voltages;
    let next = rk4(&b.state, &control.voltages, &b.params, dt);
    commit(b, &next, Some(&control.position_error), dt);
}

/// One step of a block with the voltages `u` instead of the cascade.
#[inline(always)]
fn step_block_open(b: &mut Block, dt: f64, u: &[V; 4]) {
    b.voltages = *u;
    let next = rk4(&b.state, u, &b.params, dt);
    commit(b, &next, None, dt);
}

/// Applies `Simulation::run`'s checks lane by lane and keeps `next` where
/// they pass: a flying lane whose `position_error` exceeds its divergence
/// distance stops as diverged (unstepped); one whose `next` is not finite
/// stops as non-finite (at its last finite state); the others advance.
/// Before the checks, each flying lane's statistics take the sample of the
/// state the step started from (`super::stats`): its up-component
/// `1 − 2(q_x² + q_y²)` and altitude, and on path lanes of a closed-loop
/// step `position_error`.
#[inline(always)]
fn commit(b: &mut Block, next: &LaneState, position_error: Option<&V>, dt: f64) {
    let probe = finite_probe(next);
    let (qx, qy) = (b.state.q[1], b.state.q[2]);
    // `body_z_up_component`, operation for operation.
    let up = V::splat(1.0) - (qx * qx + qy * qy) * 2.0;
    let mut keep = [false; LANES];
    for i in 0..LANES {
        if !b.status[i].is_flying() {
            continue;
        }
        let t = b.tick[i];
        let e = position_error.map_or(0.0, |e| e.0[i]);
        let tracked = position_error.is_some() && b.reference.is_path.0[i] != 0.0;
        b.stats
            .record(i, up.0[i], b.state.p[2].0[i], tracked.then_some(e));
        if e > b.params.divergence.0[i] {
            b.status[i] = VehicleStatus::Diverged {
                time: t as f64 * dt,
                position_error: e,
            };
        } else if probe.0[i] != 0.0 {
            b.status[i] = VehicleStatus::NonFinite {
                time: (t + 1) as f64 * dt,
            };
        } else {
            keep[i] = true;
            b.tick[i] = t + 1;
        }
    }
    let take = |old: &mut V, new: V| {
        for i in 0..LANES {
            if keep[i] {
                old.0[i] = new.0[i];
            }
        }
    };
    let st = &mut b.state;
    for a in 0..3 {
        take(&mut st.p[a], next.p[a]);
        take(&mut st.v[a], next.v[a]);
        take(&mut st.w[a], next.w[a]);
    }
    for a in 0..4 {
        take(&mut st.q[a], next.q[a]);
        take(&mut st.o[a], next.o[a]);
    }
}

#[inline(always)]
fn run_inline(blocks: &mut [Block], dt: f64, steps: u64) {
    for b in blocks {
        for _ in 0..steps {
            step_block(b, dt);
        }
    }
}

/// `run_inline` compiled with AVX2: each lane loop is one 256-bit instruction.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2(blocks: &mut [Block], dt: f64, steps: u64) {
    run_inline(blocks, dt, steps);
}

/// `run_inline` compiled with AVX-512F: 512-bit registers, and 32 of them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn run_avx512(blocks: &mut [Block], dt: f64, steps: u64) {
    run_inline(blocks, dt, steps);
}

/// `run_inline` for the machine's baseline (SSE2 on x86-64).
fn run_baseline(blocks: &mut [Block], dt: f64, steps: u64) {
    run_inline(blocks, dt, steps);
}

/// `steps` steps of every block of `blocks`, one block at a time (its state
/// stays in cache over the steps). Picks the AVX2 build at run time when the
/// CPU has it; both builds compute the same bits.
pub(crate) fn run_blocks(blocks: &mut [Block], dt: f64, steps: u64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU supports AVX-512F, checked just above.
        unsafe { run_avx512(blocks, dt, steps) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        unsafe { run_avx2(blocks, dt, steps) };
        return;
    }
    run_baseline(blocks, dt, steps);
}

/// The build [`run_blocks`] picks on this CPU: `"avx512f"`, `"avx2"` or
/// `"baseline"`.
pub(crate) fn kernel_name() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return "avx512f";
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return "avx2";
        }
    }
    "baseline"
}

/// `steps` steps with the build named `kernel` (`"avx512f"`, `"avx2"`,
/// `"baseline"`), one thread: for the test that all builds agree. Falls
/// back to the baseline when the CPU lacks the feature; returns the build
/// it used.
pub(crate) fn run_blocks_with(
    kernel: &str,
    blocks: &mut [Block],
    dt: f64,
    steps: u64,
) -> &'static str {
    #[cfg(target_arch = "x86_64")]
    {
        if kernel == "avx512f" && std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            unsafe { run_avx512(blocks, dt, steps) };
            return "avx512f";
        }
        if kernel == "avx2" && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { run_avx2(blocks, dt, steps) };
            return "avx2";
        }
    }
    run_baseline(blocks, dt, steps);
    "baseline"
}

#[inline(always)]
fn open_inline(b: &mut Block, dt: f64, u: &[V; 4]) {
    step_block_open(b, dt, u);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn open_avx2(b: &mut Block, dt: f64, u: &[V; 4]) {
    open_inline(b, dt, u);
}

/// One open-loop step of block `b` with the lane voltages `u`.
pub(crate) fn step_open(b: &mut Block, dt: f64, u: &[V; 4]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        unsafe { open_avx2(b, dt, u) };
        return;
    }
    open_inline(b, dt, u);
}
