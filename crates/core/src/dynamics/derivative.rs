//! The plant derivative: Newton–Euler with quaternion kinematics and DC
//! motors, with the world's loads (wind through the aerodynamics, external
//! disturbances) added.

use nalgebra::{Vector3, Vector4};

use super::drive::Drive;
use super::integrator::VectorField;
use super::plant::Plant;
use super::state::{State, StateDot};
use crate::environment::{Environment, Loads};
use crate::math::real::{Real, select};
use crate::math::vector::{qmul_pure, quaternion, rotate};
use crate::vehicle::{Vehicle, rotor_wrench};

/// What drives the plant over one step: the four normalised motor voltages
/// `U1..U4 ∈ [0, 1]`, held constant over the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// `U1..U4`, normalised (1 = the voltage that spins the unloaded motor at
    /// `Ω_idle`).
    pub voltages: Vector4<f64>,
}

/// What the world applies over one step, held over it (as the voltages are).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Exogenous<T: Real = f64> {
    /// Wind velocity at the vehicle, m/s, inertial.
    pub wind_i: Vector3<T>,
    /// External disturbances, by frame (a body-frame force turns with the
    /// vehicle within the step).
    pub loads: Loads<T>,
}

impl<T: Real> Plant<T> {
    /// `ẋ = f(x, u, e)`: the paper's eqs. (3)–(6) as `docs/conventions.md` corrects them,
    /// with the voltages `U` held:
    ///
    /// - eq. (3): `F, τ` from the rotor speeds ([`rotor_wrench`]);
    /// - eq. (4): `m r̈ = R(q)(0, 0, F) + m(0, 0, −g)`;
    /// - eq. (5): `I ω̇ = −ω × Iω + τ` (the paper prints `α̈` for `ω̇`);
    /// - kinematics `q̇ = ½ q ⊗ (0, ω)` (the paper's `ȧ = ω` holds only about
    ///   a fixed axis);
    /// - eq. (6): `t_c Ω̇ = Ω_idle U − Ω` (or the vehicle's thrust curve:
    ///   [`Plant::drive`]);
    ///
    /// (divisions by `m` and `t_c` as products with the reciprocals the
    /// [`Plant`] holds);
    ///
    /// and, where `exogenous` is given (in the lanes its mask sets), the
    /// vehicle's aerodynamic wrench (on the air velocity `v − w`, see
    /// `aero.rs`) and the external loads, added to eq. (4) as `m r̈ += F_i` and
    /// to eq. (5) as `I ω̇ += τ_b`. Without aerodynamics the wind moves
    /// nothing (the paper's plant has no air-relative term).
    #[must_use]
    #[inline(always)]
    pub fn derivative(
        &self,
        state: &State<T>,
        voltages: &Vector4<T>,
        exogenous: Option<(&Exogenous<T>, T::Mask)>,
    ) -> StateDot<T> {
        let drive = self.drive(voltages, &state.rotor_speeds, None);
        self.derivative_loaded(state, &drive, None, exogenous, true)
    }

    /// [`Plant::derivative`] with the motors driven by `drive`, each
    /// rotor's thrust and drag torque weighed by its share `effectiveness`
    /// when given (a damaged rotor, `sim/faults.rs`).
    #[must_use]
    #[inline(always)]
    pub fn derivative_driven(
        &self,
        state: &State<T>,
        drive: &Drive<T>,
        effectiveness: Option<&Vector4<T>>,
        exogenous: Option<(&Exogenous<T>, T::Mask)>,
    ) -> StateDot<T> {
        self.derivative_loaded(state, drive, effectiveness, exogenous, true)
    }

    /// [`Plant::derivative_driven`], told whether any lane's
    /// `exogenous.loads` may be non-zero: where none is (`loaded` false,
    /// e.g. wind and drag without disturbances), resolving them (two
    /// rotations per RK4 stage) is skipped. The same bits either way: zero
    /// loads resolve to `+0`. Eq. (3) weighs the rotors by `effectiveness`
    /// when given (a share of 1 weighs exactly: `x · 1 = x`).
    #[must_use]
    #[inline(always)]
    pub(crate) fn derivative_loaded(
        &self,
        state: &State<T>,
        drive: &Drive<T>,
        effectiveness: Option<&Vector4<T>>,
        exogenous: Option<(&Exogenous<T>, T::Mask)>,
        loaded: bool,
    ) -> StateDot<T> {
        let speeds = &state.rotor_speeds;
        let mut squares = speeds.component_mul(speeds);
        if let Some(e) = effectiveness {
            squares = squares.component_mul(e);
        }
        let wrench = rotor_wrench(self.k, self.k_ly, self.k_lx, self.b, &squares);
        let q = &state.attitude_ib;
        // R(q) (0, 0, F): F times the body z axis, the third column of R(q).
        let (qw, qx, qy, qz) = crate::math::vector::parts(q.as_ref());
        let two = T::splat(2.0);
        let thrust_i = Vector3::new(
            two * (qx * qz + qw * qy) * wrench.thrust,
            two * (qy * qz - qw * qx) * wrench.thrust,
            (T::splat(1.0) - two * (qx * qx + qy * qy)) * wrench.thrust,
        );
        let zero = T::splat(0.0);
        let mut acceleration_i =
            thrust_i * self.inverse_mass - Vector3::new(zero, zero, self.gravity);

        let w = &state.rates_b;
        let momentum_b = self.inertia.component_mul(w);
        let mut angular_acceleration_b =
            (wrench.torque_b - w.cross(&momentum_b)).component_mul(&self.inverse_inertia);

        let half = T::splat(0.5);
        let qd = qmul_pure(q.as_ref(), w);
        let attitude_dot = quaternion(
            qd.coords.w * half,
            qd.coords.x * half,
            qd.coords.y * half,
            qd.coords.z * half,
        );

        let rotor_accelerations =
            crate::math::real::matrix(|i, _| (drive.target[i] - speeds[i]) * drive.rate[i]);

        if let Some((x, on)) = exogenous
            && crate::math::Mask::any(on)
        {
            let (mut force_i, mut torque_b) = if loaded {
                x.loads.resolved(q)
            } else {
                let zero3 = Vector3::new(zero, zero, zero);
                (zero3, zero3)
            };
            if self.any_aero() {
                let air_b = crate::math::vector::rotate_back(q, &(state.velocity_i - x.wind_i));
                let (f_b, t_b) = self.aero_wrench_b(state, &air_b, &rotor_accelerations);
                force_i = select(self.aero, force_i + rotate(q, &f_b), force_i);
                torque_b = select(self.aero, torque_b + t_b, torque_b);
            }
            acceleration_i = select(
                on,
                acceleration_i + force_i * self.inverse_mass,
                acceleration_i,
            );
            angular_acceleration_b = select(
                on,
                angular_acceleration_b + torque_b.component_mul(&self.inverse_inertia),
                angular_acceleration_b,
            );
        }

        StateDot {
            velocity_i: state.velocity_i,
            acceleration_i,
            attitude_dot,
            angular_acceleration_b,
            rotor_accelerations,
        }
    }
}

/// The plant with its inputs held over a step, as the integrator reads it
/// ([`Plant::derivative_loaded`], inlined into each RK4 stage).
pub(crate) struct Held<'a, T: Real> {
    pub plant: &'a Plant<T>,
    pub drive: &'a Drive<T>,
    /// Each rotor's share of thrust (1: intact; weighing by it is exact),
    /// or `None`: eq. (3) as printed (the paper's tick).
    pub effectiveness: Option<&'a Vector4<T>>,
    pub exogenous: Option<(&'a Exogenous<T>, T::Mask)>,
    /// Whether any lane has loads ([`Plant::derivative_loaded`]).
    pub loaded: bool,
}

impl<T: Real> VectorField<State<T>> for Held<'_, T> {
    #[inline(always)]
    fn at(&mut self, x: &State<T>) -> StateDot<T> {
        self.plant.derivative_loaded(
            x,
            self.drive,
            self.effectiveness,
            self.exogenous,
            self.loaded,
        )
    }
}

/// The paper's plant alone ([`Plant::derivative`] without the world's
/// loads), deriving the [`Plant`] of `vehicle` and `environment` at each call
/// (a loop builds its `Plant` once).
#[must_use]
#[inline]
pub fn derivative(
    state: &State,
    input: &Input,
    vehicle: &Vehicle,
    environment: &Environment,
) -> StateDot {
    Plant::new(vehicle, environment).derivative(state, &input.voltages, None)
}

/// [`Plant::derivative`] with the world's loads `exogenous`, deriving the
/// [`Plant`] of `vehicle` and `environment` at each call.
#[must_use]
#[inline]
pub fn derivative_with(
    state: &State,
    input: &Input,
    vehicle: &Vehicle,
    environment: &Environment,
    exogenous: &Exogenous,
) -> StateDot {
    Plant::new(vehicle, environment).derivative(state, &input.voltages, Some((exogenous, true)))
}
