//! The default cascade, composed from the blocks of the paper's Fig. 2.

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use super::actuator::Actuator;
use super::attitude::error_of;
use super::limits::LimitLaw;
use super::{
    Allocation, AttitudeError, Gains, Mixer, PositionLimits, SpeedLimits, ThrustLimits, Tilt,
    acceleration_command, attitude_torque, limit_thrust, tilt_attitude, velocity_command,
    velocity_setpoint,
};
use crate::dynamics::State;
use crate::environment::Environment;
use crate::math::EulerZyx;
use crate::math::lanes::lanes_fields;
use crate::math::real::{Mask, Real, select, select_fields};
use crate::trajectory::{Reference, Target, VelocityPoint};
use crate::vehicle::{Vehicle, Wrench};

/// The settings of the cascade (the scenario's `[controller]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeConfig {
    /// `K_pt, K_vt` of eq. (9), 1/s², 1/s.
    pub position_gains: Gains,
    /// `K_pr, K_vr` of eq. (8), 1/s², 1/s.
    pub attitude_gains: Gains,
    /// `k_m` of eq. (13), 1/s.
    pub motor_gain: f64,
    /// How eq. (8) measures the attitude error.
    pub attitude_error: AttitudeError,
    /// Add `r̈_d` to eq. (9) (not in the paper).
    pub acceleration_feedforward: bool,
    /// What the mixer does at the rotor limits.
    pub allocation: Allocation,
    /// A real vehicle's position-control limits (PX4's: a tilt limit,
    /// vertical thrust first, bounded speeds towards a far setpoint;
    /// [`crate::control::limits`]) between eq. (9) and eqs. (10)–(12);
    /// `None` (the paper's) flies eq. (9) unbounded.
    pub limits: Option<PositionLimits>,
}

impl CascadeConfig {
    /// The paper's gains: `K_pr = 100, K_vr = 20, K_pt = 0.2, K_vt = 0.75` on
    /// every axis, `k_m = 100` 1/s, geodesic error, no feedforward, clamping
    /// mixer, no limits.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            position_gains: Gains::uniform(0.2, 0.75),
            attitude_gains: Gains::uniform(100.0, 20.0),
            motor_gain: 100.0,
            attitude_error: AttitudeError::Geodesic,
            acceleration_feedforward: false,
            allocation: Allocation::Clamp,
            limits: None,
        }
    }
}

/// Every signal of the cascade for one control step: the output
/// (`voltages`) and each intermediate stage, for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// `a` of eq. (9), m/s², inertial; `None` when an attitude schedule
    /// drives the vehicle.
    pub acceleration_d: Option<Vector3<f64>>,
    /// `F` of eq. (10) (or the schedule's thrust), N.
    pub thrust_d: f64,
    /// `(φ_d, θ_d, ψ_d)` of eqs. (11), (12) and the yaw reference; `None`
    /// when a schedule gives the attitude directly and it has no Euler form.
    pub euler_d: Option<EulerZyx>,
    /// `q_d`: eq. (7), or the schedule's attitude.
    pub attitude_d: UnitQuaternion<f64>,
    /// `ω_d`, rad/s, body frame.
    pub rates_d: Vector3<f64>,
    /// `e` of eq. (8), rad.
    pub attitude_error: Vector3<f64>,
    /// `τ` of eq. (8), N·m, body frame.
    pub torque_d: Vector3<f64>,
    /// `Ω_d,1..4` from the mixer, rad/s.
    pub rotor_speeds_d: Vector4<f64>,
    /// Whether the mixer had to limit the rotor speeds.
    pub saturated: bool,
    /// `U1..U4` of eq. (13), normalised.
    pub voltages: Vector4<f64>,
}

/// The paper's cascade for one vehicle: trajectory control (9), thrust and
/// tilt (10–12), desired quaternion (7), attitude control (8), mixer (3⁻¹),
/// actuator control (13).
#[derive(Debug, Clone, PartialEq)]
pub struct Cascade {
    config: CascadeConfig,
    law: CascadeLaw<f64>,
}

impl Cascade {
    /// The cascade for `vehicle` in `environment`.
    #[must_use]
    pub fn new(config: CascadeConfig, vehicle: &Vehicle, environment: &Environment) -> Self {
        let motor = vehicle.motor();
        let full_thrust = 4.0 * vehicle.rotors().thrust_coefficient() * motor.max_speed().powi(2);
        // Off, the law's limits are never read (`limited` is false).
        let limits = config.limits.unwrap_or_else(PositionLimits::px4);
        Self {
            config,
            law: CascadeLaw {
                position_gains: config.position_gains,
                attitude_gains: config.attitude_gains,
                actuator: Actuator::new(motor, config.motor_gain),
                mass: vehicle.mass(),
                gravity: environment.gravity(),
                inertia: *vehicle.inertia(),
                mixer: Mixer::new(*vehicle.rotors(), motor.max_speed(), config.allocation),
                feedforward: config.acceleration_feedforward,
                paper_error: config.attitude_error == AttitudeError::Paper,
                limited: config.limits.is_some(),
                limits: LimitLaw {
                    speeds: SpeedLimits::of(&limits),
                    thrust: ThrustLimits::of(&limits, full_thrust, vehicle.mass()),
                },
            },
        }
    }

    /// The settings it was built with.
    #[must_use]
    pub fn config(&self) -> &CascadeConfig {
        &self.config
    }

    /// The law it computes, over `f64` (the batch packs it into lanes).
    #[must_use]
    pub(crate) fn law(&self) -> &CascadeLaw<f64> {
        &self.law
    }

    /// One control step: the voltages for `reference` from the sensed `state`.
    #[must_use]
    #[inline]
    pub fn compute(&self, reference: &Reference, state: &State) -> ControlOutput {
        self.law
            .compute(&Target::from(reference), state, None)
            .output(reference)
    }

    /// [`Cascade::compute`] with the motors seeing `supply = V/V_ref` of
    /// their reference voltage (a battery's measured voltage over the one
    /// the motor's figures hold at): eq. (13) divides it out.
    #[must_use]
    #[inline]
    pub fn compute_supplied(
        &self,
        reference: &Reference,
        state: &State,
        supply: f64,
    ) -> ControlOutput {
        self.law
            .compute(&Target::from(reference), state, Some(supply))
            .output(reference)
    }
}

impl CascadeOutput<f64> {
    /// The signals as a [`ControlOutput`] for `reference` (the tilt angles
    /// computed here).
    #[must_use]
    pub(crate) fn output(&self, reference: &Reference) -> ControlOutput {
        let o = self;
        let euler = |yaw| {
            Some(EulerZyx {
                roll: o.tilt.roll(),
                pitch: o.tilt.pitch(),
                yaw,
            })
        };
        let (acceleration_d, euler_d) = match reference {
            Reference::Path(p) => (Some(o.acceleration_d), euler(p.yaw)),
            Reference::Velocity(v) => (Some(o.acceleration_d), euler(v.yaw)),
            Reference::Attitude(a) => (None, a.euler),
            Reference::Rates(_) => (None, None),
        };
        ControlOutput {
            acceleration_d,
            thrust_d: o.tilt.thrust,
            euler_d,
            attitude_d: o.attitude_d,
            rates_d: o.rates_d,
            attitude_error: o.attitude_error,
            torque_d: o.torque_d,
            rotor_speeds_d: o.rotor_speeds_d,
            saturated: o.saturated,
            voltages: o.voltages,
        }
    }
}

/// The cascade's law over any scalar: its settings and the vehicle terms
/// it needs, derived once ([`Cascade::new`]) and packed into lanes by the
/// batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CascadeLaw<T: Real> {
    position_gains: Gains<T>,
    attitude_gains: Gains<T>,
    /// Eq. (13) for the vehicle's motor.
    actuator: Actuator<T>,
    mass: T,
    gravity: T,
    inertia: Vector3<T>,
    mixer: Mixer<T>,
    feedforward: T::Mask,
    paper_error: T::Mask,
    /// Whether the position-control limits fly (`limits`).
    limited: T::Mask,
    limits: LimitLaw<T>,
}

lanes_fields!(CascadeLaw {
    position_gains,
    attitude_gains,
    actuator,
    mass,
    gravity,
    inertia,
    mixer,
    feedforward,
    paper_error,
    limited,
    limits
});

/// What the cascade asks of attitude control, from a path or a schedule.
#[derive(Debug, Clone, Copy)]
struct Demand<T: Real> {
    acceleration_d: Vector3<T>,
    tilt: Tilt<T>,
    attitude_d: UnitQuaternion<T>,
    rates_d: Vector3<T>,
}

select_fields!(Demand {
    acceleration_d,
    tilt,
    attitude_d,
    rates_d
});

/// Every signal of the cascade's law for one control step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CascadeOutput<T: Real> {
    pub acceleration_d: Vector3<T>,
    /// The thrust (`thrust`) and the tilt's sines (the angles on demand).
    pub tilt: Tilt<T>,
    pub attitude_d: UnitQuaternion<T>,
    pub rates_d: Vector3<T>,
    pub attitude_error: Vector3<T>,
    pub torque_d: Vector3<T>,
    pub rotor_speeds_d: Vector4<T>,
    pub saturated: T::Mask,
    pub voltages: Vector4<T>,
}

impl<T: Real> CascadeLaw<T> {
    /// The cascade for each lane's `target` from its sensed `state`, the
    /// motors seeing `supply` of their reference voltage (`None`: all).
    #[must_use]
    #[inline(always)]
    pub(crate) fn compute(
        &self,
        target: &Target<T>,
        state: &State<T>,
        supply: Option<T>,
    ) -> CascadeOutput<T> {
        let zero = T::splat(0.0);
        let zero3 = Vector3::new(zero, zero, zero);
        let tracks = target.path | target.velocity_only;
        let Demand {
            acceleration_d,
            tilt,
            attitude_d,
            rates_d,
        } = if tracks.all() {
            self.path_demand(target, state)
        } else if !tracks.any() {
            self.schedule_demand(target, state)
        } else {
            select(
                tracks,
                self.path_demand(target, state),
                self.schedule_demand(target, state),
            )
        };
        // Eq. (8); body rates alone hold no attitude (e = 0).
        let attitude_error = if target.rates.all() {
            zero3
        } else {
            let e = error_of(self.paper_error, &state.attitude_ib, &attitude_d);
            select(target.rates, zero3, e)
        };
        let torque_d = attitude_torque(
            &self.attitude_gains,
            &self.inertia,
            &state.rates_b,
            &attitude_error,
            &rates_d,
        );
        let thrust_d = tilt.thrust;
        let mixed = self.mixer.mix(&Wrench {
            thrust: thrust_d,
            torque_b: torque_d,
        });
        let voltages = self
            .actuator
            .commands(&state.rotor_speeds, &mixed.rotor_speeds_d, supply);
        CascadeOutput {
            acceleration_d,
            tilt,
            attitude_d,
            rates_d,
            attitude_error,
            torque_d,
            rotor_speeds_d: mixed.rotor_speeds_d,
            saturated: mixed.saturated,
            voltages,
        }
    }

    /// A schedule (attitude or rates): its thrust, attitude and rates.
    #[inline(always)]
    fn schedule_demand(&self, target: &Target<T>, state: &State<T>) -> Demand<T> {
        let zero = T::splat(0.0);
        Demand {
            acceleration_d: Vector3::new(zero, zero, zero),
            tilt: Tilt::level(target.thrust_to_weight * self.mass * self.gravity),
            attitude_d: select(target.rates, state.attitude_ib, target.attitude_d),
            rates_d: target.rates_d,
        }
    }

    /// A path or a velocity: eq. (9) (its velocity term alone for a
    /// velocity), then eqs. (10)–(12) and (7).
    ///
    /// (A method, not a closure: a closure called twice may be left out of
    /// line, and out of line it runs outside the batch's vector build.)
    #[inline(always)]
    fn path_demand(&self, target: &Target<T>, state: &State<T>) -> Demand<T> {
        let zero = T::splat(0.0);
        let p = &target.point;
        let mut a = acceleration_command(
            &self.position_gains,
            &state.position_i,
            &state.velocity_i,
            p,
            self.feedforward,
        );
        if target.velocity_only.any() {
            let v = VelocityPoint {
                velocity: p.velocity,
                acceleration: p.acceleration,
                yaw: p.yaw,
            };
            let only = velocity_command(
                &self.position_gains,
                &state.velocity_i,
                &v,
                self.feedforward,
            );
            a = select(target.velocity_only, only, a);
        }
        if self.limited.any() {
            // Eq. (9) as a velocity loop with the speeds bounded, then the
            // thrust kept within the tilt and the rotors, vertical first.
            let v_sp = velocity_setpoint(
                &self.position_gains,
                &state.position_i,
                p,
                target.velocity_only,
                &self.limits.speeds,
            );
            let via = VelocityPoint {
                velocity: v_sp,
                acceleration: p.acceleration,
                yaw: p.yaw,
            };
            let bounded = velocity_command(
                &self.position_gains,
                &state.velocity_i,
                &via,
                self.feedforward,
            );
            let bounded = limit_thrust(&bounded, self.gravity, &self.limits.thrust);
            a = select(self.limited, bounded, a);
        }
        let (tilt, q) = tilt_attitude(&a, p.yaw, self.mass, self.gravity);
        Demand {
            acceleration_d: a,
            tilt,
            attitude_d: q,
            rates_d: Vector3::new(zero, zero, zero),
        }
    }
}

impl Default for ControlOutput {
    /// Nothing commanded: zero thrust, torque and voltages, level attitude.
    fn default() -> Self {
        use nalgebra::{UnitQuaternion, Vector3, Vector4};
        Self {
            acceleration_d: None,
            thrust_d: 0.0,
            euler_d: None,
            attitude_d: UnitQuaternion::identity(),
            rates_d: Vector3::zeros(),
            attitude_error: Vector3::zeros(),
            torque_d: Vector3::zeros(),
            rotor_speeds_d: Vector4::zeros(),
            saturated: false,
            voltages: Vector4::zeros(),
        }
    }
}
