//! The EKF's prediction: strapdown integration of one IMU sample.

use nalgebra::Vector3;

use super::Ekf;
use crate::math::real::{Mask, Real, matrix, select};
use crate::math::vector::{
    from_rotation_vector, mat3_mul, mat3_t, mat3_vec, normalize, qmul, rotation_matrix, skew,
};

impl Ekf {
    /// Advances by `dt` (s) with one IMU sample: `gyro` (rad/s) and
    /// `accelerometer` (m/s²), body frame, held over the interval.
    ///
    /// Nominal (with `ω = ω_m − b̂_g`, `a_b = f_m − b̂_a`, `a = R̂ a_b + g_i`):
    /// `r̂ += v̂ dt + ½ a dt²`, `v̂ += a dt`, `q̂ ← q̂ ⊗ exp(ω dt / 2)`.
    ///
    /// Error state (Solà 2017, eq. 269 with a local attitude error):
    /// `δṙ = δv`, `δv̇ = −R̂ [a_b]× δθ − R̂ δb_a − R̂ n_a`,
    /// `δθ̇ = −[ω]× δθ − δb_g − n_g`, `δḃ = n_b`. The covariance is
    /// predicted over the `n` samples since its last prediction
    /// ([`Ekf::with_covariance_every`]; `n = 1`: this sample), of time
    /// `Δ = Σ dtₖ`, as `P ← Φ P Φᵀ + Q` (by blocks: `covariance.rs`) with
    /// the transition of the samples' first-order steps
    /// `Φₖ = I + Fₖ dtₖ` (`Φ_θθ = exp(−[ωₖ]× dtₖ)`) multiplied out to first
    /// order in `Δ`, in the sums each sample adds to:
    /// - `δv`: `Σₖ −R̂ₖ [a_b]× δθₖ dtₖ = −[Δv]× R̂₀ δθ₀` (the attitude
    ///   error, local, is `R̂ₖᵀ R̂₀ δθ₀` at sample `k`), `Δv = Σ R̂ₖ a_b dtₖ`;
    ///   `δb_a`: `−Σ R̂ₖ dtₖ`;
    /// - `δθ`: `R̂ₙᵀ R̂₀` (the samples' rotations composed);
    ///   `δb_g`: `−R̂ₙᵀ Σ R̂ₖ₊₁ dtₖ`, taken as
    ///   `−R̂ₙᵀ (Σ R̂ₖ dtₖ + (R̂ₙ − R̂₀) Δ/n)` (exact for equal steps);
    /// - `δr`: `Δ δv`;
    ///
    /// `Q = diag(0, N_a² Δ, N_g² Δ, K_a² Δ, K_g² Δ)`: the variance each
    /// white-noise density adds over `Δ`. With `n = 1` this is the
    /// one-sample step `Φ = I + F dt`.
    pub fn predict(&mut self, gyro: &Vector3<f64>, accelerometer: &Vector3<f64>, dt: f64) {
        self.predict_in(true, gyro, accelerometer, dt);
        self.predict_covariance_in(self.covariance_due());
    }
}

impl<T: Real> Ekf<T> {
    /// [`Ekf::predict`]'s nominal step in the lanes `m` (the others
    /// unchanged), the sample added to the sums; the covariance is left to
    /// [`Ekf::predict_covariance_in`] (the simulation's sensing predicts it
    /// once a tick, for the lanes [`Ekf::covariance_due`] and those about to
    /// fuse: one copy of it in the code).
    #[inline(always)]
    pub(crate) fn predict_in(
        &mut self,
        m: T::Mask,
        gyro: &Vector3<T>,
        accelerometer: &Vector3<T>,
        dt: T,
    ) {
        let zero = T::splat(0.0);
        let w = gyro - self.gyro_bias_b;
        let a_b = accelerometer - self.accelerometer_bias_b;
        let r = rotation_matrix(&self.attitude_ib);
        let f_i = mat3_vec(&r, &a_b);
        let a_i = f_i - Vector3::new(zero, zero, self.gravity);

        let position = self.position_i + self.velocity_i * dt + a_i * (T::splat(0.5) * dt * dt);
        let velocity = self.velocity_i + a_i * dt;
        let turn = from_rotation_vector(&(w * dt));
        let attitude = normalize(&qmul(self.attitude_ib.as_ref(), turn.as_ref()));

        self.pending = T::select(m, self.pending + T::splat(1.0), self.pending);
        self.pending_time = T::select(m, self.pending_time + dt, self.pending_time);
        self.pending_velocity_i = select(
            m,
            self.pending_velocity_i + f_i * dt,
            self.pending_velocity_i,
        );
        self.pending_rotation = select(
            m,
            matrix(|i, j| self.pending_rotation[(i, j)] + r[(i, j)] * dt),
            self.pending_rotation,
        );
        self.position_i = select(m, position, self.position_i);
        self.velocity_i = select(m, velocity, self.velocity_i);
        self.attitude_ib = select(m, attitude, self.attitude_ib);
        self.rates_b = select(m, w, self.rates_b);
    }

    /// The lanes whose pending samples make a covariance period.
    #[inline(always)]
    pub(crate) fn covariance_due(&self) -> T::Mask {
        self.pending.ge(self.covariance_every)
    }

    /// The covariance predicted over the samples pending in the lanes `m`
    /// (see [`Ekf::predict`]); a lane with none is unchanged.
    #[inline(always)]
    pub(crate) fn predict_covariance_in(&mut self, m: T::Mask) {
        let zero = T::splat(0.0);
        let m = m & self.pending.gt(zero);
        if !m.any() {
            return;
        }
        let dt = self.pending_time;
        let r0 = rotation_matrix(&self.pending_attitude_ib);
        let rn = rotation_matrix(&self.attitude_ib);
        let a = -mat3_mul(&skew(&self.pending_velocity_i), &r0);
        let b = -self.pending_rotation;
        let c = mat3_mul(&mat3_t(&rn), &r0);
        let step = dt / self.pending;
        let after = matrix(|i, j| self.pending_rotation[(i, j)] + (rn[(i, j)] - r0[(i, j)]) * step);
        let d = -mat3_mul(&mat3_t(&rn), &after);
        let n = &self.noise;
        let q = |density: T| density * density * dt;
        let noise = [
            zero,
            q(n.accelerometer_noise_density),
            q(n.gyro_noise_density),
            q(n.accelerometer_bias_random_walk),
            q(n.gyro_bias_random_walk),
        ];
        self.covariance.propagate_in(m, &a, &b, &c, &d, dt, noise);

        self.pending = T::select(m, zero, self.pending);
        self.pending_time = T::select(m, zero, self.pending_time);
        self.pending_velocity_i =
            select(m, Vector3::new(zero, zero, zero), self.pending_velocity_i);
        self.pending_rotation = select(m, matrix(|_, _| zero), self.pending_rotation);
        self.pending_attitude_ib = select(m, self.attitude_ib, self.pending_attitude_ib);
    }
}
