//! Aerodynamic loads beyond eq. (3): body drag, rotor drag, rotor inertia.
//!
//! Following RotorPy (`rotorpy/vehicles/multirotor.py`,
//! `compute_body_wrench`), in the body frame, with the air-relative velocity
//! `v_a = R(q)ᵀ (v − w)` (w the wind, inertial):
//!
//! - body (parasitic) drag at the centre of mass, per body axis, linear and
//!   quadratic: `D = −c₁ ⊙ v_a − ‖v_a‖ c₂ ⊙ v_a` (RotorPy has the quadratic
//!   term alone, `c₂ = (c_Dx, c_Dy, c_Dz)`);
//! - rotor drag (the H-force) at each hub `r_i`, on the hub's air velocity
//!   `v_i = v_a + ω × r_i`: `H_i = −Ω_i diag(k_d, k_d, k_z) v_i`, with the
//!   moment `r_i × H_i`;
//! - rotor gyroscopic torque `−ω × (J_r Σ s_i Ω_i) z_B` (the spinning rotors'
//!   angular momentum carried round by the body);
//! - motor reaction torque from rotor acceleration `−J_r Σ s_i Ω̇_i z_B`
//!   (eq. 3's `b Ω²` is the steady part of the reaction; this is the
//!   inertial part), `s_i` the spin of rotor `i` (+1 counter-clockwise from
//!   above, [`RotorGeometry::SPIN`](crate::vehicle::RotorGeometry::SPIN)),
//!   `J_r` the rotor inertia (the motor's passport `inertia`).
//!
//! The coefficients are [`Aero`](crate::vehicle::Aero)'s, read through
//! [`Plant`]; each optional term is on where its mask says.
//!
//! Coefficients for the Hummingbird in RotorPy's
//! `rotorpy/vehicles/hummingbird_params.py`: `c_Dx = c_Dy = 5e-3`,
//! `c_Dz = 1e-2` N/(m/s)², `k_d = 1.19e-4`, `k_z = 2.32e-4` N/((rad/s)(m/s)).

use nalgebra::{Vector3, Vector4};

use super::plant::Plant;
use super::state::State;
use crate::math::real::{Real, select};
use crate::math::vector::norm;

impl<T: Real> Plant<T> {
    /// Force and torque in the body frame (N, N·m) at `state`, for the air
    /// velocity `air_b = R(q)ᵀ(v − w)` (m/s, body) and the rotor
    /// accelerations `rotor_accelerations` (rad/s²).
    #[must_use]
    #[inline(always)]
    pub(crate) fn aero_wrench_b(
        &self,
        state: &State<T>,
        air_b: &Vector3<T>,
        rotor_accelerations: &Vector4<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let speed = norm(air_b);
        let mut force =
            -(self.body_drag_linear + self.body_drag_quadratic * speed).component_mul(air_b);
        let zero = T::splat(0.0);
        let mut torque = Vector3::new(zero, zero, zero);
        let w = &state.rates_b;
        let o = &state.rotor_speeds;
        if crate::math::Mask::any(self.rotor_drag_on) {
            let k = Vector3::new(self.rotor_drag, self.rotor_drag, self.rotor_drag_axial);
            let (x, y) = (self.lx, self.ly);
            let hubs = [
                Vector3::new(x, y, zero),
                Vector3::new(-x, y, zero),
                Vector3::new(-x, -y, zero),
                Vector3::new(x, -y, zero),
            ];
            let (mut f, mut t) = (force, torque);
            for (i, r) in hubs.iter().enumerate() {
                let local = air_b + w.cross(r);
                let h = -k.component_mul(&local) * o[i];
                f += h;
                t += r.cross(&h);
            }
            force = select(self.rotor_drag_on, f, force);
            torque = select(self.rotor_drag_on, t, torque);
        }
        // Spins +1, −1, +1, −1 (rotors 1 and 3 counter-clockwise).
        if crate::math::Mask::any(self.gyroscopic_on) {
            let h = self.gyroscopic_inertia * (o[0] - o[1] + o[2] - o[3]);
            // −ω × (0, 0, h)
            let t = torque + Vector3::new(-w.y * h, w.x * h, zero);
            torque = select(self.gyroscopic_on, t, torque);
        }
        if crate::math::Mask::any(self.reaction_on) {
            let a = rotor_accelerations;
            let z = torque.z - self.reaction_inertia * (a[0] - a[1] + a[2] - a[3]);
            torque.z = T::select(self.reaction_on, z, torque.z);
        }
        (force, torque)
    }
}
