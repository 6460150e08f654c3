//! The EKF's corrections: position, altitude and heading.

use nalgebra::Vector3;

use super::Ekf;
use super::ekf::{P, TH, Vec15};
use crate::sensors::{heading, wrap_angle};

/// Variance floor of a measurement, so that a noiseless sensor does not
/// make the innovation covariance singular (unit²).
const MIN_VARIANCE: f64 = 1e-12;

impl Ekf {
    /// One scalar Kalman update of the correction `dx` being accumulated:
    /// measurement row `h`, innovation `y` (against the nominal state before
    /// any of this batch), variance `r`. `S = hᵀPh + r`, `K = Ph/S`,
    /// `dx += K (y − hᵀ dx)`, `P ← P − K hᵀ P` (symmetrised).
    fn scalar_update(&mut self, h: &Vec15, y: f64, r: f64, dx: &mut Vec15) {
        let ph = self.covariance * h;
        let s = h.dot(&ph) + r.max(MIN_VARIANCE);
        if !(s.is_finite() && s > 0.0) {
            return;
        }
        let k = ph / s;
        *dx += k * (y - h.dot(dx));
        self.covariance -= k * ph.transpose();
        self.covariance = (self.covariance + self.covariance.transpose()) * 0.5;
    }

    /// Fuses a position fix `z` [m] measured when the estimate was
    /// `estimate_then` [m] (the latency: the innovation is `z − r̂(t_m)`,
    /// applied now with the current covariance, the usual delayed-fusion
    /// approximation), noise `std` per axis [m]. Returns the position
    /// correction applied, m.
    pub fn fuse_position(
        &mut self,
        z: &Vector3<f64>,
        estimate_then: &Vector3<f64>,
        std: &Vector3<f64>,
    ) -> Vector3<f64> {
        let mut dx = Vec15::zeros();
        for i in 0..3 {
            let mut h = Vec15::zeros();
            h[P + i] = 1.0;
            self.scalar_update(&h, z[i] - estimate_then[i], std[i] * std[i], &mut dx);
        }
        self.inject(&dx);
        dx.fixed_rows::<3>(P).into()
    }

    /// Fuses an altitude `z` [m] measured now, noise `std` [m]. Returns the
    /// position correction applied, m.
    pub fn fuse_altitude(&mut self, z: f64, std: f64) -> Vector3<f64> {
        let mut dx = Vec15::zeros();
        let mut h = Vec15::zeros();
        h[P + 2] = 1.0;
        self.scalar_update(&h, z - self.position_i.z, std * std, &mut dx);
        self.inject(&dx);
        dx.fixed_rows::<3>(P).into()
    }

    /// Fuses a heading `psi` [rad] measured now, noise `std` [rad]. Returns
    /// the position correction applied (through the correlations), m.
    ///
    /// `ψ = atan2(R₂₁, R₁₁)`; with `R = R̂ (I + [δθ]×)`,
    /// `∂ψ/∂δθ = (0, R₂₁R̂₁₃ − R₁₁R̂₂₃, R₁₁R̂₂₂ − R₂₁R̂₁₂) / (R₁₁² + R₂₁²)`.
    /// Skipped within 0.5° of pitch ±90°, where the heading is undefined.
    pub fn fuse_heading(&mut self, psi: f64, std: f64) -> Vector3<f64> {
        let r = self.attitude_ib.to_rotation_matrix();
        let r = r.matrix();
        let n = r[(0, 0)].powi(2) + r[(1, 0)].powi(2);
        if n < 1e-4 {
            return Vector3::zeros();
        }
        let mut h = Vec15::zeros();
        h[TH + 1] = (r[(1, 0)] * r[(0, 2)] - r[(0, 0)] * r[(1, 2)]) / n;
        h[TH + 2] = (r[(0, 0)] * r[(1, 1)] - r[(1, 0)] * r[(0, 1)]) / n;
        let y = wrap_angle(psi - heading(&self.attitude_ib));
        let mut dx = Vec15::zeros();
        self.scalar_update(&h, y, std * std, &mut dx);
        self.inject(&dx);
        dx.fixed_rows::<3>(P).into()
    }
}
