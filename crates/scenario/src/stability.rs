//! What the fixed step can integrate: a step the model is unstable at is
//! refused, naming the key to change, before anything flies.
//!
//! Two checks, each the exact stability bound of a linear part of the model
//! (a run that breaks them blows up in a few steps: rotor speeds of 1e88
//! rad/s after 0.2 s, with every number still finite for a while):
//! - the motor lag, eq. (6): `Ω̇ = −Ω / t_c + …` under classical RK4 is stable
//!   for `dt / t_c` up to 2.785 (the real edge of RK4's stability region);
//! - the actuator loop, eq. (13) held over a control period `T`: the
//!   voltage computed from `Ω` at the period's start gives, over the period,
//!   `Ω⁺ − Ω_d = (1 − (1 − e^(−T/t_c)) t_c k_m) (Ω − Ω_d)`, stable when
//!   `(1 − e^(−T/t_c)) t_c k_m < 2`.

use quatcopter_core::sim::Clock;
use quatcopter_core::vehicle::Vehicle;

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::short;

/// The real edge of classical RK4's stability region: `|R(z)| = 1` at
/// `z = −2.785…`.
pub const RK4_EDGE: f64 = 2.785_293_563_405_282;

/// Checks `clock` against `vehicle`'s motor lag and, for the preset
/// cascade (`motor_gain` = `Some(k_m)`), the actuator loop of eq. (13).
pub(crate) fn check(
    clock: &Clock,
    vehicle: &Vehicle,
    motor_gain: Option<f64>,
    cx: &Ctx<'_>,
) -> Result<(), ScenarioError> {
    let dt = clock.dt();
    let motor = vehicle.motor();
    let tc = motor.time_constant();
    let curve = motor.thrust_curve().is_some();
    if dt >= RK4_EDGE * tc {
        return Err(cx.error(
            "sim.dt",
            format!(
                "{} s is too long a step for the motor lag of eq. (6) with t_c = {} s: RK4 is unstable beyond dt = 2.785 t_c = {} s; lower sim.dt or raise {}",
                short(dt),
                short(tc),
                short(RK4_EDGE * tc),
                if curve {
                    "vehicle.motor.rise_time_constant and fall_time_constant"
                } else {
                    "vehicle.motor.time_constant"
                }
            ),
        ));
    }
    if let Some(km) = motor_gain {
        let period = clock.control_every() as f64 * dt;
        // (1 − e^(−T/τ)) τ grows with τ: the slower direction decides.
        let tc = motor.rise_time_constant().max(motor.fall_time_constant());
        let loop_gain = -(-period / tc).exp_m1() * tc * km;
        if loop_gain >= 2.0 {
            return Err(cx.error(
                "controller.motor_gain",
                format!(
                    "k_m = {} 1/s makes the actuator loop of eq. (13) unstable at a control period of {} s with t_c = {} s: (1 − e^(−T/t_c)) t_c k_m = {} must stay below 2; lower controller.motor_gain, or run the controller more often",
                    short(km),
                    short(period),
                    short(tc),
                    short(loop_gain)
                ),
            ));
        }
    }
    Ok(())
}
