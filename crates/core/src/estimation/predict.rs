//! The EKF's prediction: strapdown integration of one IMU sample.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::Ekf;
use super::ekf::{BA, BG, Cov, P, TH, V};

/// `[v]×`, the cross-product matrix: `[v]× w = v × w`.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl Ekf {
    /// Advances by `dt` [s] with one IMU sample: `gyro` [rad/s] and
    /// `accelerometer` [m/s²], body frame, held over the interval.
    ///
    /// Nominal (with `ω = ω_m − b̂_g`, `a_b = f_m − b̂_a`, `a = R̂ a_b + g_i`):
    /// `r̂ += v̂ dt + ½ a dt²`, `v̂ += a dt`, `q̂ ← q̂ ⊗ exp(ω dt / 2)`.
    ///
    /// Error state (Solà 2017, eq. 269 with a local attitude error):
    /// `δṙ = δv`, `δv̇ = −R̂ [a_b]× δθ − R̂ δb_a − R̂ n_a`,
    /// `δθ̇ = −[ω]× δθ − δb_g − n_g`, `δḃ = n_b`; discretised as
    /// `Φ = I + F dt` (with `Φ_θθ = exp(−[ω]× dt)`), `P ← Φ P Φᵀ + Q`,
    /// `Q = diag(0, N_a² dt, N_g² dt, K_a² dt, K_g² dt)`: the variance each
    /// white-noise density adds over `dt`.
    pub fn predict(&mut self, gyro: &Vector3<f64>, accelerometer: &Vector3<f64>, dt: f64) {
        let w = gyro - self.gyro_bias_b;
        let a_b = accelerometer - self.accelerometer_bias_b;
        let r = *self.attitude_ib.to_rotation_matrix().matrix();
        let a_i = r * a_b - Vector3::new(0.0, 0.0, self.gravity);

        self.position_i += self.velocity_i * dt + a_i * (0.5 * dt * dt);
        self.velocity_i += a_i * dt;
        let turn = UnitQuaternion::from_scaled_axis(w * dt);
        self.attitude_ib = UnitQuaternion::new_normalize((self.attitude_ib * turn).into_inner());
        self.rates_b = w;

        let mut phi = Cov::identity();
        phi.fixed_view_mut::<3, 3>(P, V)
            .copy_from(&(Matrix3::identity() * dt));
        phi.fixed_view_mut::<3, 3>(V, TH)
            .copy_from(&(-(r * skew(&a_b)) * dt));
        phi.fixed_view_mut::<3, 3>(V, BA).copy_from(&(-r * dt));
        phi.fixed_view_mut::<3, 3>(TH, TH)
            .copy_from(&turn.to_rotation_matrix().matrix().transpose());
        phi.fixed_view_mut::<3, 3>(TH, BG)
            .copy_from(&(Matrix3::identity() * -dt));

        let mut p = phi * self.covariance * phi.transpose();
        let n = &self.noise;
        let q = [
            (V, n.accelerometer_noise_density),
            (TH, n.gyro_noise_density),
            (BA, n.accelerometer_bias_random_walk),
            (BG, n.gyro_bias_random_walk),
        ];
        for (at, density) in q {
            for i in 0..3 {
                p[(at + i, at + i)] += density * density * dt;
            }
        }
        self.covariance = p;
    }
}
