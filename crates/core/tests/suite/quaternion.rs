//! The paper's log map, its inverse, Euler angles: property tests.

use core::f64::consts::{PI, TAU};

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use quatcopter_core::math::EulerZyx;
use quatcopter_core::math::quaternion::{
    geodesic_error, paper_exp, paper_ln, paper_rotation_vector,
};

fn axis() -> impl Strategy<Value = Unit<Vector3<f64>>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-3)
        .prop_map(|(x, y, z)| Unit::new_normalize(Vector3::new(x, y, z)))
}

/// Rotation angles in `[0, 2π]`, weighted towards the hard places: 0, π, 2π.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        0.0..TAU,
        (0.0..1e-6f64),
        (-1e-6..1e-6f64).prop_map(|d| PI + d),
        (0.0..1e-6f64).prop_map(|d| TAU - d),
        Just(0.0),
        Just(PI),
        Just(TAU),
    ]
}

/// The quaternion `(cos(θ/2), sin(θ/2) n)` for θ in [0, 2π]: `q_w` covers
/// [−1, 1], so both halves of the double cover are drawn.
fn from_axis_angle(n: &Unit<Vector3<f64>>, theta: f64) -> UnitQuaternion<f64> {
    let (s, c) = (theta * 0.5).sin_cos();
    UnitQuaternion::new_unchecked(Quaternion::from_parts(c, n.into_inner() * s))
}

fn quat_close(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, tol: f64) -> bool {
    (a.coords - b.coords).norm() < tol
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn exp_inverts_the_paper_log(n in axis(), theta in angle()) {
        let q = from_axis_angle(&n, theta);
        let a = paper_rotation_vector(&q);
        prop_assert!(a.norm() <= TAU + 1e-12);
        let back = paper_exp(&a);
        // The same quaternion, not just the same rotation.
        prop_assert!(quat_close(&back, &q, 1e-9), "{q:?} -> {a:?} -> {back:?}");
    }

    #[test]
    fn paper_log_of_an_axis_angle_is_the_axis_times_the_angle(n in axis(), theta in 1e-3..(TAU - 1e-3)) {
        let q = from_axis_angle(&n, theta);
        let a = paper_rotation_vector(&q);
        prop_assert!((a - n.into_inner() * theta).norm() < 1e-9);
        // ln itself is half of that (eq. 1 gives acos(q_w) = θ/2).
        prop_assert!((paper_ln(q.quaternion()) * 2.0 - a).norm() < 1e-15);
    }

    #[test]
    fn double_cover_gives_two_logs_of_one_rotation(n in axis(), theta in angle()) {
        let q = from_axis_angle(&n, theta);
        let minus = UnitQuaternion::new_unchecked(-q.into_inner());
        let (a, b) = (paper_rotation_vector(&q), paper_rotation_vector(&minus));
        // Angles add to 2π (θ and 2π − θ about opposite axes) ...
        if a.norm() > 1e-6 && b.norm() > 1e-6 {
            prop_assert!((a.norm() + b.norm() - TAU).abs() < 1e-9);
        }
        // ... and each exp lands on its own half, except at q_v = 0 exactly,
        // where eq. (1)'s second case maps both ±1 to 0 (tested below).
        if q.imag() != Vector3::zeros() {
            prop_assert!(quat_close(&paper_exp(&a), &q, 1e-9));
        }
        if minus.imag() != Vector3::zeros() {
            prop_assert!(quat_close(&paper_exp(&b), &minus, 1e-9));
        }
        // The geodesic error does not see the cover.
        let goal = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.4);
        prop_assert!((geodesic_error(&q, &goal) - geodesic_error(&minus, &goal)).norm() < 1e-9);
    }

    #[test]
    fn below_pi_the_paper_log_is_nalgebras(n in axis(), theta in 0.0..(PI - 1e-6)) {
        let q = from_axis_angle(&n, theta);
        prop_assert!((paper_rotation_vector(&q) - q.scaled_axis()).norm() < 1e-9);
    }

    #[test]
    fn geodesic_error_is_the_short_rotation(n in axis(), theta in angle(), g in axis(), phi in angle()) {
        let q = from_axis_angle(&n, theta);
        let qd = from_axis_angle(&g, phi);
        let e = geodesic_error(&q, &qd);
        prop_assert!(e.norm() <= PI + 1e-9);
        // Rotating q_d by e (body frame) gives q back, up to the cover.
        let back = qd * paper_exp(&e);
        prop_assert!(back.angle_to(&q) < 1e-7, "{}", back.angle_to(&q));
    }

    #[test]
    fn eq7_is_the_composition_of_the_three_axis_rotations(
        roll in -PI..PI, pitch in -PI..PI, yaw in -TAU..TAU,
    ) {
        let q = EulerZyx { roll, pitch, yaw }.to_quaternion();
        let composed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
        // As quaternions, sign included (each factor is (cos(a/2), sin(a/2) n)).
        prop_assert!(quat_close(&q, &composed, 1e-12));
        prop_assert!((q.norm() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn euler_round_trip_away_from_gimbal_lock(
        roll in -3.1..3.1f64, pitch in -1.5..1.5f64, yaw in -3.1..3.1f64,
    ) {
        let q = EulerZyx { roll, pitch, yaw }.to_quaternion();
        let e = EulerZyx::from_quaternion(&q).unwrap();
        prop_assert!((e.roll - roll).abs() < 1e-9);
        prop_assert!((e.pitch - pitch).abs() < 1e-9);
        prop_assert!((e.yaw - yaw).abs() < 1e-9);
    }
}

#[test]
fn euler_angles_are_undefined_at_gimbal_lock() {
    let q = EulerZyx {
        roll: 0.3,
        pitch: PI / 2.0,
        yaw: 0.1,
    }
    .to_quaternion();
    assert_eq!(EulerZyx::from_quaternion(&q), None);
}

#[test]
fn the_paper_log_does_not_take_the_short_way() {
    // DEPENDENCIES.md: for q = (−0.8, 0.6, 0, 0) nalgebra gives −1.287 about x,
    // eq. (1) gives 2 acos(−0.8) = 4.996 about +x.
    let q = UnitQuaternion::new_unchecked(Quaternion::new(-0.8, 0.6, 0.0, 0.0));
    let a = paper_rotation_vector(&q);
    assert!((a.x - 2.0 * (-0.8f64).acos()).abs() < 1e-15);
    assert!((a.x - 4.9961).abs() < 1e-4);
    assert_eq!((a.y, a.z), (0.0, 0.0));
    assert!((q.scaled_axis().x - (-1.287)).abs() < 1e-3);
}

#[test]
fn log_of_the_identity_and_of_minus_identity() {
    assert_eq!(paper_ln(&Quaternion::<f64>::identity()), Vector3::zeros());
    // −1: q_v = 0, so eq. (1)'s second case: 0 (the axis is undefined).
    assert_eq!(paper_ln(&-Quaternion::<f64>::identity()), Vector3::zeros());
}
