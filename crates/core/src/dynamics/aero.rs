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
//! Coefficients for the Hummingbird in RotorPy's
//! `rotorpy/vehicles/hummingbird_params.py`: `c_Dx = c_Dy = 5e-3`,
//! `c_Dz = 1e-2` N/(m/s)², `k_d = 1.19e-4`, `k_z = 2.32e-4` N/((rad/s)(m/s)).

use nalgebra::{Vector3, Vector4};

use crate::dynamics::State;
use crate::vehicle::{Aero, RotorGeometry};

/// The aerodynamic loads of [`Aero`]'s coefficients (see the module docs).
pub trait AeroLoads {
    /// Force and torque in the body frame (N, N·m) at `state`, for the air
    /// velocity `air_b = R(q)ᵀ(v − w)` (m/s, body) and the rotor
    /// accelerations `rotor_accelerations` (rad/s²).
    fn wrench_b(
        &self,
        state: &State,
        air_b: &Vector3<f64>,
        rotor_accelerations: &Vector4<f64>,
        rotors: &RotorGeometry,
    ) -> (Vector3<f64>, Vector3<f64>);
}

impl AeroLoads for Aero {
    #[inline]
    fn wrench_b(
        &self,
        state: &State,
        air_b: &Vector3<f64>,
        rotor_accelerations: &Vector4<f64>,
        rotors: &RotorGeometry,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let speed = air_b.norm();
        let mut force =
            -(self.body_drag_linear + self.body_drag_quadratic * speed).component_mul(air_b);
        let mut torque = Vector3::zeros();
        let w = &state.rates_b;
        if self.rotor_drag > 0.0 || self.rotor_drag_axial > 0.0 {
            let k = Vector3::new(self.rotor_drag, self.rotor_drag, self.rotor_drag_axial);
            for (i, r) in rotors.positions_b().iter().enumerate() {
                let local = air_b + w.cross(r);
                let h = -k.component_mul(&local) * state.rotor_speeds[i];
                force += h;
                torque += r.cross(&h);
            }
        }
        let spin = Vector4::from(RotorGeometry::SPIN);
        if let Some(j) = self.gyroscopic_inertia {
            let h = j * spin.dot(&state.rotor_speeds);
            // −ω × (0, 0, h)
            torque += Vector3::new(-w.y * h, w.x * h, 0.0);
        }
        if let Some(j) = self.reaction_inertia {
            torque.z -= j * spin.dot(rotor_accelerations);
        }
        (force, torque)
    }
}
