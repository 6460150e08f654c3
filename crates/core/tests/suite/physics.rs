//! The plant against known answers: free fall, hover, torque-free tumbling,
//! the motor's step response.

use approx::assert_relative_eq;
use nalgebra::{UnitQuaternion, Vector3, Vector4};
use quatcopter_core::dynamics::{Input, State, derivative, rk4_step};
use quatcopter_core::vehicle::Motor;

use crate::common::{asymmetric_vehicle, earth, rel, vehicle};

const DT: f64 = 1e-3;

fn step_n(mut s: State, input: Input, n: usize, v: &quatcopter_core::vehicle::Vehicle) -> State {
    let env = earth();
    for _ in 0..n {
        s = rk4_step(&s, DT, |x| derivative(x, &input, v, &env));
    }
    s
}

#[test]
fn free_fall_follows_the_parabola() {
    // Rotors stopped, no voltage: only gravity acts. RK4 is exact on a
    // quadratic, so the match is to rounding.
    let v = vehicle();
    let mut s = State::at_rest(Vector3::new(1.0, -2.0, 100.0), 0.0);
    s.velocity_i = Vector3::new(0.5, 0.25, 3.0);
    let s = step_n(
        s,
        Input {
            voltages: Vector4::zeros(),
        },
        3000,
        &v,
    );
    let t = 3.0;
    let g = earth().gravity();
    assert_relative_eq!(s.position_i.x, 1.0 + 0.5 * t, epsilon = 1e-10);
    assert_relative_eq!(s.position_i.y, -2.0 + 0.25 * t, epsilon = 1e-10);
    assert_relative_eq!(
        s.position_i.z,
        100.0 + 3.0 * t - 0.5 * g * t * t,
        epsilon = 1e-9
    );
    assert_relative_eq!(s.velocity_i.z, 3.0 - g * t, epsilon = 1e-10);
    assert_eq!(s.attitude_ib, UnitQuaternion::identity());
}

#[test]
fn hover_is_an_equilibrium() {
    let v = vehicle();
    let g = earth().gravity();
    let hover = v.hover_speed(g);
    assert_relative_eq!(
        hover,
        (1.0 * 9.81 / (4.0 * 5.0e-6f64)).sqrt(),
        max_relative = 1e-15
    );
    // The thrust at hover speed carries the weight exactly.
    let w = v.rotors().wrench(&Vector4::repeat(hover));
    assert_relative_eq!(w.thrust, v.mass() * g, max_relative = 1e-14);
    assert!(w.torque_b.norm() < 1e-15);
    // With U = Ω/Ω_idle the motors hold the speed, and nothing moves for 10 s.
    let start = State::at_rest(Vector3::new(0.0, 0.0, 2.0), hover);
    let u = hover / v.motor().idle_speed();
    let s = step_n(
        start,
        Input {
            voltages: Vector4::repeat(u),
        },
        10_000,
        &v,
    );
    assert!(
        (s.position_i - start.position_i).norm() < 1e-9,
        "{:?}",
        s.position_i
    );
    assert!(s.velocity_i.norm() < 1e-10);
    assert!(s.rates_b.norm() < 1e-12);
    assert!((s.rotor_speeds - start.rotor_speeds).norm() < 1e-9);
}

#[test]
fn torque_free_tumbling_conserves_momentum_and_energy() {
    // Near the intermediate axis the body tumbles (Dzhanibekov), the hardest
    // case for the integrator: L_I = R(q) I ω and E = ½ ωᵀ I ω stay fixed.
    let v = asymmetric_vehicle();
    let i = *v.inertia();
    let mut s = State::at_rest(Vector3::zeros(), 0.0);
    s.attitude_ib = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    s.rates_b = Vector3::new(0.05, 2.0, 0.08);
    let momentum = |s: &State| s.attitude_ib * i.component_mul(&s.rates_b);
    let energy = |s: &State| 0.5 * s.rates_b.dot(&i.component_mul(&s.rates_b));
    let (l0, e0) = (momentum(&s), energy(&s));
    let env = earth();
    let input = Input {
        voltages: Vector4::zeros(),
    };
    let mut max_l = 0.0f64;
    let mut max_e = 0.0f64;
    let mut min_wy = f64::INFINITY;
    for _ in 0..10_000 {
        s = rk4_step(&s, DT, |x| derivative(x, &input, &v, &env));
        max_l = max_l.max((momentum(&s) - l0).norm() / l0.norm());
        max_e = max_e.max(rel(energy(&s), e0));
        min_wy = min_wy.min(s.rates_b.y);
    }
    assert!(max_l < 1e-9, "angular momentum drift {max_l:e}");
    assert!(max_e < 1e-9, "energy drift {max_e:e}");
    // It really tumbled: the rate about y reversed.
    assert!(min_wy < -1.0, "no flip: min ω_y = {min_wy}");
}

/// The attitude error after `seconds` of a steady spin at `rate` rad/s
/// about the body z axis (a principal axis, so ω stays put), in steps of
/// `h`, against `q₀ ⊗ (cos ½ωt, 0, 0, sin ½ωt)`: the angle of
/// `q_exact* ⊗ q`, rad.
fn spin_error(rate: f64, h: f64, seconds: f64) -> f64 {
    let v = asymmetric_vehicle();
    let env = earth();
    let input = Input {
        voltages: Vector4::zeros(),
    };
    let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    let mut s = State::at_rest(Vector3::zeros(), 0.0);
    s.attitude_ib = q0;
    s.rates_b = Vector3::new(0.0, 0.0, rate);
    let n = (seconds / h).round() as usize;
    for _ in 0..n {
        s = rk4_step(&s, h, |x| derivative(x, &input, &v, &env));
    }
    let exact = q0 * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rate * n as f64 * h);
    let norm = s.attitude_ib.norm();
    assert!((norm - 1.0).abs() < 1e-15, "|q| = {norm}");
    exact.angle_to(&s.attitude_ib)
}

#[test]
fn a_steady_spin_lags_by_rk4s_own_phase_error() {
    // q̇ = ½ q ⊗ (0, ω) with ω fixed is linear, q(t) = q₀ ⊗ exp(½ωt ẑ): one
    // classical RK4 step multiplies q by R(iθ) = 1 + iθ − θ²/2 − iθ³/6 +
    // θ⁴/24 (θ = ½ωh). Renormalised once per step, only its phase stays, so
    // after n steps the attitude trails the exact spin by exactly
    // 2n (θ − arg R(iθ)) ≈ n θ⁵/60: fourth order, with RK4's own constant.
    let lag = |rate: f64, h: f64, seconds: f64| {
        let theta = 0.5 * rate * h;
        let (t2, t3, t4) = (theta * theta, theta.powi(3), theta.powi(4));
        let arg = (theta - t3 / 6.0).atan2(1.0 - t2 / 2.0 + t4 / 24.0);
        2.0 * (seconds / h).round() * (theta - arg)
    };
    for (h, seconds, tolerance) in [(0.02, 1.0, 1e-6), (0.01, 1.0, 1e-6), (1e-3, 10.0, 1e-2)] {
        let error = spin_error(10.0, h, seconds);
        let expected = lag(10.0, h, seconds);
        assert!(
            rel(error, expected) < tolerance,
            "h = {h}: {error:e} rad, RK4 lags by {expected:e}"
        );
    }
    // At the paper's 1 ms a 10 rad/s spin is off by 5.2e-10 rad after 10 s.
    assert!(spin_error(10.0, 1e-3, 10.0) < 6e-10);
}

#[test]
fn motor_step_response_is_first_order() {
    // t_c Ω̇ = Ω_idle U − Ω from Ω₀: Ω(t) = Ω_idle U + (Ω₀ − Ω_idle U) e^{−t/t_c}.
    let v = vehicle();
    let motor = v.motor();
    let (tc, idle) = (motor.time_constant(), motor.idle_speed());
    let u = 0.7;
    let w0 = 100.0;
    let mut s = State::at_rest(Vector3::new(0.0, 0.0, 1e6), w0);
    let env = earth();
    let input = Input {
        voltages: Vector4::repeat(u),
    };
    for n in 1..=300 {
        s = rk4_step(&s, DT, |x| derivative(x, &input, &v, &env));
        let t = n as f64 * DT;
        let exact = idle * u + (w0 - idle * u) * (-t / tc).exp();
        for k in 0..4 {
            assert!(
                rel(s.rotor_speeds[k], exact) < 1e-9,
                "t = {t}: {} vs {exact}",
                s.rotor_speeds[k]
            );
        }
    }
}

#[test]
fn passport_and_time_constant_motors_are_the_same_motor() {
    // I_m = M_S t_c / Ω_idle: 2e-5 kg m², 0.4 N m, 1000 rad/s → t_c = 0.05 s.
    let a = Motor::from_passport(2.0e-5, 0.4, 1000.0).unwrap();
    let b = Motor::from_time_constant(1000.0, 0.05).unwrap();
    assert_relative_eq!(a.time_constant(), b.time_constant(), max_relative = 1e-15);
    for (u, w) in [(0.0, 0.0), (0.3, 250.0), (1.0, 999.0)] {
        assert_relative_eq!(
            a.acceleration(u, w),
            b.acceleration(u, w),
            max_relative = 1e-12,
            epsilon = 1e-9
        );
    }
}

#[test]
fn a_rotor_pair_makes_the_torques_eq3_says() {
    // Rotor 1 alone at (+lx, +ly): τx = k ly Ω², τy = −k lx Ω², τz = −b Ω².
    let v = vehicle();
    let w = v.rotors().wrench(&Vector4::new(500.0, 0.0, 0.0, 0.0));
    let (k, b, lx, ly) = (5.0e-6, 1.0e-7, 0.17, 0.17);
    let s = 500.0f64 * 500.0;
    assert_relative_eq!(w.thrust, k * s, max_relative = 1e-15);
    assert_relative_eq!(w.torque_b.x, k * ly * s, max_relative = 1e-15);
    assert_relative_eq!(w.torque_b.y, -k * lx * s, max_relative = 1e-15);
    assert_relative_eq!(w.torque_b.z, -b * s, max_relative = 1e-15);
    // Which is r × F for the rotor's position and thrust.
    let r = v.rotors().positions_b()[0];
    let moment = r.cross(&Vector3::new(0.0, 0.0, k * s));
    assert_relative_eq!(moment.x, w.torque_b.x, max_relative = 1e-15);
    assert_relative_eq!(moment.y, w.torque_b.y, max_relative = 1e-15);
}
