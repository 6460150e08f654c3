//! The EKF's prediction: strapdown integration of one IMU sample.

use nalgebra::Vector3;

use super::Ekf;
use crate::math::real::{Real, select};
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
    /// `δθ̇ = −[ω]× δθ − δb_g − n_g`, `δḃ = n_b`; discretised as
    /// `Φ = I + F dt` (with `Φ_θθ = exp(−[ω]× dt)`), `P ← Φ P Φᵀ + Q`
    /// (by blocks: `covariance.rs`),
    /// `Q = diag(0, N_a² dt, N_g² dt, K_a² dt, K_g² dt)`: the variance each
    /// white-noise density adds over `dt`.
    pub fn predict(&mut self, gyro: &Vector3<f64>, accelerometer: &Vector3<f64>, dt: f64) {
        self.predict_in(true, gyro, accelerometer, dt);
    }
}

impl<T: Real> Ekf<T> {
    /// [`Ekf::predict`] in the lanes `m` (the others unchanged).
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
        let a_i = mat3_vec(&r, &a_b) - Vector3::new(zero, zero, self.gravity);

        let position = self.position_i + self.velocity_i * dt + a_i * (T::splat(0.5) * dt * dt);
        let velocity = self.velocity_i + a_i * dt;
        let turn = from_rotation_vector(&(w * dt));
        let attitude = normalize(&qmul(self.attitude_ib.as_ref(), turn.as_ref()));

        let a = -mat3_mul(&r, &skew(&a_b)) * dt;
        let b = -r * dt;
        let c = mat3_t(&rotation_matrix(&turn));
        let n = &self.noise;
        let q = |density: T| density * density * dt;
        let noise = [
            zero,
            q(n.accelerometer_noise_density),
            q(n.gyro_noise_density),
            q(n.accelerometer_bias_random_walk),
            q(n.gyro_bias_random_walk),
        ];
        self.covariance.propagate_in(m, &a, &b, &c, dt, noise);

        self.position_i = select(m, position, self.position_i);
        self.velocity_i = select(m, velocity, self.velocity_i);
        self.attitude_ib = select(m, attitude, self.attitude_ib);
        self.rates_b = select(m, w, self.rates_b);
    }
}
