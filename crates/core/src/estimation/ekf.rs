//! The error-state EKF: its state, covariance and output.

use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3, Vector4};

use super::EstimatorConfig;
use super::covariance::Covariance;
use crate::dynamics::State;
use crate::math::lanes::lanes_fields;
use crate::math::real::{Real, select};
use crate::math::vector::{from_rotation_vector, normalize, qmul};

/// Number of error states: `δr, δv, δθ, δb_a, δb_g`, three each.
pub const ERROR_STATES: usize = 15;

/// Index of each error-state block.
pub(crate) const P: usize = 0;
pub(crate) const TH: usize = 6;

/// The IMU's noise as the filter models it: the same datasheet figures as
/// the sensors ([`crate::sensors::GyroParams`], [`crate::sensors::AccelerometerParams`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuNoiseModel<T: Real = f64> {
    /// `N_g`, (rad/s)/√Hz.
    pub gyro_noise_density: T,
    /// `K_g`, rad/s²/√Hz.
    pub gyro_bias_random_walk: T,
    /// `N_a`, (m/s²)/√Hz.
    pub accelerometer_noise_density: T,
    /// `K_a`, m/s³/√Hz.
    pub accelerometer_bias_random_walk: T,
}

lanes_fields!(ImuNoiseModel {
    gyro_noise_density,
    gyro_bias_random_walk,
    accelerometer_noise_density,
    accelerometer_bias_random_walk
});

/// The error-state EKF (see the [module docs](super)), for one vehicle or
/// the lanes of a batch block.
///
/// Nominal state: `r̂, v̂` (inertial), `q̂` (body → inertial), `b̂_a, b̂_g`
/// (body). Error state `δx = (δr, δv, δθ, δb_a, δb_g)` with the attitude
/// error local: `q = q̂ ⊗ exp(δθ/2)`, i.e. `R = R̂ (I + [δθ]×)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ekf<T: Real = f64> {
    pub(crate) position_i: Vector3<T>,
    pub(crate) velocity_i: Vector3<T>,
    pub(crate) attitude_ib: UnitQuaternion<T>,
    pub(crate) accelerometer_bias_b: Vector3<T>,
    pub(crate) gyro_bias_b: Vector3<T>,
    /// `ω_m − b̂_g` of the last IMU sample, rad/s.
    pub(crate) rates_b: Vector3<T>,
    /// The covariance, as of the last covariance prediction (`pending`
    /// IMU samples ago).
    pub(crate) covariance: Covariance<T>,
    pub(crate) noise: ImuNoiseModel<T>,
    pub(crate) gravity: T,
    /// The covariance is predicted every this many IMU samples (and before
    /// any fusion).
    pub(crate) covariance_every: T,
    /// What the samples since the last covariance prediction add up to:
    /// their count, their time `Δ` (s), the specific force's inertial
    /// velocity change `Δv = Σ R̂ₖ (f − b̂_a)ₖ dtₖ` (m/s), `Σ R̂ₖ dtₖ` (s),
    /// and the attitude at the first, `q̂₀`.
    pub(crate) pending: T,
    pub(crate) pending_time: T,
    pub(crate) pending_velocity_i: Vector3<T>,
    pub(crate) pending_rotation: Matrix3<T>,
    pub(crate) pending_attitude_ib: UnitQuaternion<T>,
}

lanes_fields!(Ekf {
    position_i,
    velocity_i,
    attitude_ib,
    accelerometer_bias_b,
    gyro_bias_b,
    rates_b,
    covariance,
    noise,
    gravity,
    covariance_every,
    pending,
    pending_time,
    pending_velocity_i,
    pending_rotation,
    pending_attitude_ib
});

impl Ekf {
    /// A filter at `initial` (position, velocity, attitude, rates), zero bias
    /// estimates, covariance diagonal from `config`, gravity `g` (m/s²),
    /// predicting its covariance at every IMU sample (see
    /// [`Ekf::with_covariance_every`]).
    #[must_use]
    pub fn new(
        initial: &State,
        config: &EstimatorConfig,
        noise: ImuNoiseModel,
        gravity: f64,
    ) -> Self {
        let sq = |x: f64| x * x;
        Self {
            position_i: initial.position_i,
            velocity_i: initial.velocity_i,
            attitude_ib: initial.attitude_ib,
            accelerometer_bias_b: Vector3::zeros(),
            gyro_bias_b: Vector3::zeros(),
            rates_b: initial.rates_b,
            covariance: Covariance::diagonal([
                sq(config.initial_position_std),
                sq(config.initial_velocity_std),
                sq(config.initial_attitude_std),
                sq(config.initial_accelerometer_bias_std),
                sq(config.initial_gyro_bias_std),
            ]),
            noise,
            gravity,
            covariance_every: 1.0,
            pending: 0.0,
            pending_time: 0.0,
            pending_velocity_i: Vector3::zeros(),
            pending_rotation: Matrix3::zeros(),
            pending_attitude_ib: initial.attitude_ib,
        }
    }

    /// The same filter predicting its covariance once every `samples` IMU
    /// samples (at least 1) instead of at each, from the samples' sums
    /// (PX4 EKF2's filter rate below the IMU rate, `EKF2_PREDICT_US`), and
    /// always before a fusion, so that every fusion sees the covariance of
    /// its instant. The nominal state is still integrated at every sample.
    #[must_use]
    pub fn with_covariance_every(self, samples: u32) -> Self {
        Self {
            covariance_every: f64::from(samples.max(1)),
            ..self
        }
    }

    /// `r̂`, m.
    #[must_use]
    pub fn position_i(&self) -> &Vector3<f64> {
        &self.position_i
    }

    /// `b̂_g`, rad/s, body.
    #[must_use]
    pub fn gyro_bias_b(&self) -> &Vector3<f64> {
        &self.gyro_bias_b
    }

    /// `b̂_a`, m/s², body.
    #[must_use]
    pub fn accelerometer_bias_b(&self) -> &Vector3<f64> {
        &self.accelerometer_bias_b
    }

    /// The error-state covariance now (predicted over the samples since
    /// its last prediction, on a copy), in the order `δr, δv, δθ, δb_a, δb_g`.
    #[must_use]
    pub fn covariance(&self) -> SMatrix<f64, ERROR_STATES, ERROR_STATES> {
        let mut now = self.clone();
        now.predict_covariance_in(true);
        now.covariance.to_matrix()
    }
}

impl<T: Real> Ekf<T> {
    /// The estimate as a [`State`]; the rotor speeds are passed through
    /// (the ESCs report them).
    #[must_use]
    #[inline(always)]
    pub fn state(&self, rotor_speeds: Vector4<T>) -> State<T> {
        State {
            position_i: self.position_i,
            velocity_i: self.velocity_i,
            attitude_ib: self.attitude_ib,
            rates_b: self.rates_b,
            rotor_speeds,
        }
    }

    /// Adds an error-state correction to the nominal state in the lanes `m`:
    /// `r̂ += δr`, `v̂ += δv`, `q̂ ← q̂ ⊗ exp(δθ/2)`, `b̂ += δb`.
    #[inline(always)]
    pub(crate) fn inject(&mut self, m: T::Mask, dx: &[T; ERROR_STATES]) {
        let v = |at: usize| Vector3::new(dx[at], dx[at + 1], dx[at + 2]);
        self.position_i = select(m, self.position_i + v(0), self.position_i);
        self.velocity_i = select(m, self.velocity_i + v(3), self.velocity_i);
        let turn = from_rotation_vector(&v(TH));
        let q = normalize(&qmul(self.attitude_ib.as_ref(), turn.as_ref()));
        self.attitude_ib = select(m, q, self.attitude_ib);
        // A fusion predicts the covariance first (no sample pending): the
        // next samples' rotations start from the corrected attitude.
        self.pending_attitude_ib = select(m, q, self.pending_attitude_ib);
        self.accelerometer_bias_b = select(
            m,
            self.accelerometer_bias_b + v(9),
            self.accelerometer_bias_b,
        );
        self.gyro_bias_b = select(m, self.gyro_bias_b + v(12), self.gyro_bias_b);
    }
}
