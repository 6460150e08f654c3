//! The control blocks: mixer ∘ eq. (3), thrust and tilt, attitude convergence.

use core::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use proptest::prelude::*;
use quatcopter_core::control::{
    Allocation, AttitudeError, Gains, Mixer, actuator_voltages, attitude_error, attitude_torque,
    desired_attitude, thrust_and_tilt, thrust_tilt_attitude,
};
use quatcopter_core::dynamics::{OdeState, rk4_step};
use quatcopter_core::math::quaternion::geodesic_error;
use quatcopter_core::vehicle::Wrench;

use crate::common::vehicle;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn mixer_inverts_eq3_within_limits(s in proptest::array::uniform4(0.0..1.0e6f64)) {
        let v = vehicle();
        for allocation in [Allocation::Clamp, Allocation::Prioritized] {
            let mixer = Mixer::new(*v.rotors(), v.motor().max_speed(), allocation);
            let speeds = Vector4::from(s).map(f64::sqrt);
            let wrench = v.rotors().wrench(&speeds);
            let out = mixer.mix(&wrench);
            prop_assert!(!out.saturated || s.iter().any(|&x| x >= 1.0e6 * (1.0 - 1e-12)));
            prop_assert!((out.rotor_speeds_d - speeds).norm() < 1e-6, "{:?} vs {:?}", out.rotor_speeds_d, speeds);
            let again = v.rotors().wrench(&out.rotor_speeds_d);
            prop_assert!((again.thrust - wrench.thrust).abs() < 1e-9);
            prop_assert!((again.torque_b - wrench.torque_b).norm() < 1e-9);
        }
    }

    #[test]
    fn mixer_output_stays_within_the_rotor_limits(
        f in -10.0..40.0f64, tx in -5.0..5.0f64, ty in -5.0..5.0f64, tz in -1.0..1.0f64,
    ) {
        let v = vehicle();
        let max = v.motor().max_speed();
        for allocation in [Allocation::Clamp, Allocation::Prioritized] {
            let out = Mixer::new(*v.rotors(), max, allocation)
                .mix(&Wrench { thrust: f, torque_b: Vector3::new(tx, ty, tz) });
            prop_assert!(out.rotor_speeds_d.iter().all(|&w| (0.0..=max).contains(&w)));
        }
    }

    #[test]
    fn thrust_and_tilt_realise_the_acceleration(
        ax in -20.0..20.0f64, ay in -20.0..20.0f64, az in -30.0..20.0f64, yaw in -7.0..7.0f64,
    ) {
        // R(q_d)(0, 0, F) = m (a + g e_z) (eqs. 10–12 with atan2 and eq. 7).
        let (m, g) = (1.3, 9.81);
        let a = Vector3::new(ax, ay, az);
        let tt = thrust_and_tilt(&a, yaw, m, g);
        let q = desired_attitude(tt.roll, tt.pitch, yaw);
        let force = q * Vector3::new(0.0, 0.0, tt.thrust);
        prop_assert!((force - m * (a + Vector3::new(0.0, 0.0, g))).norm() < 1e-9 * (1.0 + force.norm()));
    }

    #[test]
    fn the_presets_fused_eqs_10_to_12_and_7_equal_the_blocks_to_rounding(
        ax in -20.0..20.0f64, ay in -20.0..20.0f64, az in -30.0..20.0f64, yaw in -7.0..7.0f64,
    ) {
        // Upside-down commands (az + g < 0) included: pitch beyond 90°.
        let (m, g) = (1.3, 9.81);
        let a = Vector3::new(ax, ay, az);
        let slow = thrust_and_tilt(&a, yaw, m, g);
        let (fast, q) = thrust_tilt_attitude(&a, yaw, m, g);
        prop_assert!((fast.thrust - slow.thrust).abs() <= 1e-14 * slow.thrust);
        prop_assert!((fast.roll - slow.roll).abs() < 1e-12, "{} {}", fast.roll, slow.roll);
        // atan2 wraps at ±π: compare the angle, not the number.
        prop_assert!((fast.pitch - slow.pitch).sin().abs() < 1e-12);
        let q_slow = desired_attitude(slow.roll, slow.pitch, yaw);
        prop_assert!(q.angle_to(&q_slow) < 1e-12, "{q:?} vs {q_slow:?}");
        prop_assert!((q.into_inner().norm() - 1.0).abs() < 1e-15);
    }
}

#[test]
fn the_fused_attitude_handles_the_degenerate_commands() {
    let (m, g) = (1.0, 9.81);
    for a in [
        Vector3::new(0.0, 0.0, -g),       // free fall: no thrust, level
        Vector3::new(0.0, 3.0, -g),       // sideways only: roll ±90°, atan2(0, 0)
        Vector3::new(0.0, 0.0, -2.0 * g), // straight down: pitch π
        Vector3::new(1e-300, 0.0, -g),
    ] {
        for yaw in [0.0, 0.3, -2.0, PI] {
            let slow = thrust_and_tilt(&a, yaw, m, g);
            let (fast, q) = thrust_tilt_attitude(&a, yaw, m, g);
            let q_slow = desired_attitude(slow.roll, slow.pitch, yaw);
            assert!((fast.thrust - slow.thrust).abs() < 1e-12, "{a:?} {yaw}");
            assert!(
                q.angle_to(&q_slow) < 1e-9,
                "{a:?} {yaw}: {q:?} vs {q_slow:?}"
            );
        }
    }
}

#[test]
fn prioritized_allocation_gives_up_yaw_before_roll() {
    let v = vehicle();
    let max = v.motor().max_speed();
    let wrench = Wrench {
        thrust: 10.0,
        torque_b: Vector3::new(1.2, 0.0, 0.5),
    };
    let clamp = Mixer::new(*v.rotors(), max, Allocation::Clamp).mix(&wrench);
    let prio = Mixer::new(*v.rotors(), max, Allocation::Prioritized).mix(&wrench);
    assert!(clamp.saturated && prio.saturated);
    let got = v.rotors().wrench(&prio.rotor_speeds_d);
    // Roll kept exactly, thrust kept, yaw reduced.
    assert!((got.torque_b.x - 1.2).abs() < 1e-9, "{got:?}");
    assert!((got.thrust - 10.0).abs() < 1e-9);
    assert!(got.torque_b.z < 0.5 && got.torque_b.z >= 0.0);
    let clamped = v.rotors().wrench(&clamp.rotor_speeds_d);
    assert!(
        (clamped.torque_b.x - 1.2).abs() > 1e-3,
        "clamping should lose roll here"
    );
}

#[test]
fn actuator_control_makes_the_motor_follow_km() {
    // With eq. (13) the motor of eq. (6) obeys Ω̇ = k_m (Ω_d − Ω) while U is in range.
    let v = vehicle();
    let motor = v.motor();
    let km = 40.0;
    let (w, wd) = (
        Vector4::repeat(400.0),
        Vector4::new(420.0, 380.0, 400.0, 500.0),
    );
    let u = actuator_voltages(motor, km, &w, &wd);
    for i in 0..4 {
        let rate = motor.acceleration(u[i], w[i]);
        assert!((rate - km * (wd[i] - w[i])).abs() < 1e-9, "{rate}");
    }
    // And clamps to [0, 1].
    let u = actuator_voltages(
        motor,
        km,
        &Vector4::repeat(10.0),
        &Vector4::new(0.0, 1e5, 0.0, 1e5),
    );
    assert_eq!(u, Vector4::new(0.0, 1.0, 0.0, 1.0));
}

/// Rigid-body attitude only: `I ω̇ = −ω × Iω + τ`, `q̇ = ½ q ⊗ ω`.
#[derive(Clone, Copy)]
struct Attitude {
    q: UnitQuaternion<f64>,
    w: Vector3<f64>,
}

#[derive(Clone, Copy)]
struct AttitudeDot {
    q: nalgebra::Quaternion<f64>,
    w: Vector3<f64>,
}

impl core::ops::Add for AttitudeDot {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            q: self.q + o.q,
            w: self.w + o.w,
        }
    }
}
impl core::ops::Mul<f64> for AttitudeDot {
    type Output = Self;
    fn mul(self, h: f64) -> Self {
        Self {
            q: self.q * h,
            w: self.w * h,
        }
    }
}
impl OdeState for Attitude {
    type Derivative = AttitudeDot;
    fn advanced(&self, d: &AttitudeDot, h: f64) -> Self {
        Self {
            q: UnitQuaternion::new_normalize(self.q.into_inner() + d.q * h),
            w: self.w + d.w * h,
        }
    }
}

/// Start and goal attitudes: identity, half and quarter turns about each axis
/// and a few oblique ones. Pairs include exact antipodes (half turns apart).
fn grid() -> Vec<UnitQuaternion<f64>> {
    let mut g = vec![UnitQuaternion::identity()];
    for axis in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
        for angle in [FRAC_PI_2, PI, -FRAC_PI_2] {
            g.push(UnitQuaternion::from_axis_angle(&axis, angle));
        }
    }
    g.push(UnitQuaternion::from_euler_angles(0.7, -1.2, 2.5));
    g.push(UnitQuaternion::from_euler_angles(-2.9, 0.4, -0.3));
    g.push(UnitQuaternion::from_euler_angles(PI, 0.0, PI / 3.0));
    g
}

#[test]
fn geodesic_attitude_control_converges_from_every_grid_pair() {
    let v = vehicle();
    let inertia = *v.inertia();
    let gains = Gains::uniform(100.0, 20.0);
    let grid = grid();
    let dt = 1e-3;
    let mut worst = 0.0f64;
    for (i, start) in grid.iter().enumerate() {
        for (j, goal) in grid.iter().enumerate() {
            let mut s = Attitude {
                q: *start,
                w: Vector3::zeros(),
            };
            for n in 0..3000 {
                // Negate the quaternion every other step: the law must not see
                // the double cover (PX4's unwinding check).
                if n % 2 == 1 {
                    s.q = UnitQuaternion::new_unchecked(-s.q.into_inner());
                }
                let e = attitude_error(AttitudeError::Geodesic, &s.q, goal);
                let tau = attitude_torque(&gains, &inertia, &s.w, &e, &Vector3::zeros());
                s = rk4_step(&s, dt, |x| AttitudeDot {
                    q: x.q.quaternion() * nalgebra::Quaternion::from_parts(0.0, x.w) * 0.5,
                    w: (tau - x.w.cross(&inertia.component_mul(&x.w))).component_div(&inertia),
                });
            }
            let err = geodesic_error(&s.q, goal).norm();
            worst = worst.max(err);
            assert!(err < 1e-6, "start {i} goal {j}: error {err} rad");
            assert!(s.w.norm() < 1e-5, "start {i} goal {j}: rate {}", s.w.norm());
        }
    }
    assert!(worst < 1e-6);
}

#[test]
fn paper_error_unwinds_where_geodesic_does_not() {
    // Just short of a full yaw turn, q and q_d are 0.2 rad apart the short way.
    // The paper's error goes the long way round (≈ 2π − 0.2 about z); the
    // geodesic error is the short 0.2 rad.
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1);
    // q_d at yaw 2π − 0.1, on the other half of the cover (q_w < 0).
    let qd = nalgebra::Unit::new_unchecked(
        -UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.1).into_inner(),
    );
    let paper = attitude_error(AttitudeError::Paper, &q, &qd);
    let geo = attitude_error(AttitudeError::Geodesic, &q, &qd);
    assert!((geo.z - 0.2).abs() < 1e-12, "{geo:?}");
    assert!((paper.z - (0.2 - 2.0 * PI)).abs() < 1e-9, "{paper:?}");
}
