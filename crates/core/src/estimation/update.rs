//! The EKF's corrections: position, altitude and heading.

use nalgebra::Vector3;

use super::Ekf;
use super::ekf::{ERROR_STATES, P, TH};
use crate::math::real::{Mask, Real, select};
use crate::math::vector::rotation_matrix;
use crate::sensors::{heading, wrap_angle};

/// Variance floor of a measurement, so that a noiseless sensor does not
/// make the innovation covariance singular (unit²).
const MIN_VARIANCE: f64 = 1e-12;

impl Ekf {
    /// Fuses a position fix `z` (m) measured when the estimate was
    /// `estimate_then` (m) (the latency: the innovation is `z − r̂(t_m)`,
    /// applied now with the current covariance, the usual delayed-fusion
    /// approximation), noise `std` per axis (m). Returns the position
    /// correction applied, m.
    pub fn fuse_position(
        &mut self,
        z: &Vector3<f64>,
        estimate_then: &Vector3<f64>,
        std: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.predict_covariance_in(true);
        self.fuse_position_in(true, z, estimate_then, std)
    }

    /// Fuses an altitude `z` (m) measured now, noise `std` (m). Returns the
    /// position correction applied, m.
    pub fn fuse_altitude(&mut self, z: f64, std: f64) -> Vector3<f64> {
        self.predict_covariance_in(true);
        self.fuse_altitude_in(true, z, std)
    }

    /// Fuses a heading `psi` (rad) measured now, noise `std` (rad). Returns
    /// the position correction applied (through the correlations), m.
    ///
    /// `ψ = atan2(R₂₁, R₁₁)`; with `R = R̂ (I + [δθ]×)`,
    /// `∂ψ/∂δθ = (0, R₂₁R̂₁₃ − R₁₁R̂₂₃, R₁₁R̂₂₂ − R₂₁R̂₁₂) / (R₁₁² + R₂₁²)`.
    /// Skipped within 0.5° of pitch ±90°, where the heading is undefined.
    pub fn fuse_heading(&mut self, psi: f64, std: f64) -> Vector3<f64> {
        self.predict_covariance_in(true);
        self.fuse_heading_in(true, psi, std)
    }
}

impl<T: Real> Ekf<T> {
    /// One scalar Kalman update, in the lanes `m`, of the correction `dx`
    /// being accumulated: measurement row `h` (the entries `h[k]` at the
    /// indices `at[k]`, zero elsewhere), innovation `y` (against the nominal
    /// state before any of this batch), variance `r`.
    /// `S = hᵀPh + r`, `K = Ph/S`, `dx += K (y − hᵀ dx)`, `P ← P − K hᵀ P`
    /// (symmetrised); skipped where `S` is not finite and positive. The
    /// covariance has been predicted up to now (no sample pending: the
    /// public `fuse_*` predict it first, the simulation's sensing once
    /// before a tick's fusions).
    #[inline(always)]
    fn scalar_update<const K: usize>(
        &mut self,
        m: T::Mask,
        at: [usize; K],
        h: [T; K],
        y: T,
        r: T,
        dx: &mut [T; ERROR_STATES],
    ) {
        let ph = self.covariance.times_sparse(at, h);
        let mut s = h[0] * ph[at[0]];
        let mut hdx = h[0] * dx[at[0]];
        for k in 1..K {
            s += h[k] * ph[at[k]];
            hdx += h[k] * dx[at[k]];
        }
        let s = s + r.max(T::splat(MIN_VARIANCE));
        let ok = m & s.finite() & s.gt(T::splat(0.0));
        if !ok.any() {
            return;
        }
        let mut gain = ph;
        for g in &mut gain {
            *g /= s;
        }
        let innovation = y - hdx;
        for i in 0..ERROR_STATES {
            dx[i] = T::select(ok, dx[i] + gain[i] * innovation, dx[i]);
        }
        self.covariance.update_in(ok, &gain, &ph);
    }

    /// [`Ekf::fuse_position`] in the lanes `m`.
    #[inline(always)]
    pub(crate) fn fuse_position_in(
        &mut self,
        m: T::Mask,
        z: &Vector3<T>,
        estimate_then: &Vector3<T>,
        std: &Vector3<T>,
    ) -> Vector3<T> {
        let mut dx = [T::splat(0.0); ERROR_STATES];
        for i in 0..3 {
            let y = z[i] - estimate_then[i];
            self.scalar_update(m, [P + i], [T::splat(1.0)], y, std[i] * std[i], &mut dx);
        }
        self.inject(m, &dx);
        Vector3::new(dx[P], dx[P + 1], dx[P + 2])
    }

    /// [`Ekf::fuse_altitude`] in the lanes `m`.
    #[inline(always)]
    pub(crate) fn fuse_altitude_in(&mut self, m: T::Mask, z: T, std: T) -> Vector3<T> {
        let mut dx = [T::splat(0.0); ERROR_STATES];
        let y = z - self.position_i.z;
        self.scalar_update(m, [P + 2], [T::splat(1.0)], y, std * std, &mut dx);
        self.inject(m, &dx);
        Vector3::new(dx[P], dx[P + 1], dx[P + 2])
    }

    /// [`Ekf::fuse_heading`] in the lanes `m`.
    #[inline(always)]
    pub(crate) fn fuse_heading_in(&mut self, m: T::Mask, psi: T, std: T) -> Vector3<T> {
        let r = rotation_matrix(&self.attitude_ib);
        let n = r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)];
        let m = m & !n.lt(T::splat(1e-4));
        let mut dx = [T::splat(0.0); ERROR_STATES];
        if m.any() {
            let h = [
                (r[(1, 0)] * r[(0, 2)] - r[(0, 0)] * r[(1, 2)]) / n,
                (r[(0, 0)] * r[(1, 1)] - r[(1, 0)] * r[(0, 1)]) / n,
            ];
            let y = wrap_angle(psi - heading(&self.attitude_ib));
            self.scalar_update(m, [TH + 1, TH + 2], h, y, std * std, &mut dx);
            self.inject(m, &dx);
        }
        select(
            m,
            Vector3::new(dx[P], dx[P + 1], dx[P + 2]),
            Vector3::zeros(),
        )
    }
}
