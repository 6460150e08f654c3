//! Block kinds by name, and their parameters.

use quatcopter_core::control::{Allocation, AttitudeError, Gains, Mixer};
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra::Vector3;
use quatcopter_core::scheme::library::dynamic::{LowPass, Pid, RateLimiter, UnitDelay};
use quatcopter_core::scheme::library::math::{DeadZone, Saturation};
use quatcopter_core::scheme::library::paper::{
    Actuator, AttitudeControl, PositionControl, ThrustTiltBlock, Weight,
};
use quatcopter_core::scheme::library::routing::{Criterion, Switch, Tie, TimeSwitch};
use quatcopter_core::scheme::library::sources::{Interpolation, Ramp, Schedule, Sine, Step};
use quatcopter_core::scheme::{Block, PortType, Value};
use quatcopter_core::vehicle::Vehicle;

use super::params::{ParamIssue, Params};

/// Every kind a file may name, for messages.
pub const KINDS: &[&str] = &[
    "position_control",
    "thrust_tilt",
    "desired_attitude",
    "quaternion_from_euler",
    "attitude_control",
    "quaternion_error",
    "mixer",
    "actuator",
    "weight",
    "constant",
    "gain",
    "sum",
    "product",
    "saturation",
    "dead_zone",
    "rate_limiter",
    "low_pass",
    "unit_delay",
    "pid",
    "switch",
    "time_switch",
    "step",
    "ramp",
    "sine",
    "schedule",
    "mux",
    "demux",
];

/// The parameters each kind takes (what `docs/scenario.md` documents; a
/// kind that reads a parameter not listed here fails to build).
#[must_use]
pub fn params_of(kind: &str) -> &'static [&'static str] {
    match kind {
        "position_control" => &["kp", "kv", "feedforward"],
        "thrust_tilt" | "weight" => &["mass", "gravity"],
        "attitude_control" => &["kp", "kv", "error"],
        "quaternion_error" => &["error"],
        "mixer" => &["allocation"],
        "actuator" => &["motor_gain"],
        "constant" => &["value", "quaternion"],
        "unit_delay" => &["initial", "quaternion"],
        "gain" => &["k"],
        "sum" => &["signs"],
        "saturation" | "dead_zone" => &["lower", "upper"],
        "rate_limiter" => &["rising", "falling", "initial"],
        "low_pass" => &["time_constant", "initial"],
        "pid" => &["kp", "ki", "kd", "lower", "upper"],
        "switch" => &["criterion", "threshold"],
        "time_switch" => &["at", "at_exactly"],
        "step" => &["time", "before", "after"],
        "ramp" => &["start", "slope", "initial"],
        "sine" => &["amplitude", "frequency", "phase", "bias"],
        "schedule" => &["times", "values", "interpolation"],
        "mux" | "demux" => &["size"],
        _ => &[],
    }
}

/// What blocks need from the rest of the scenario.
pub(crate) struct Context<'a> {
    pub(crate) vehicle: &'a Vehicle,
    pub(crate) environment: &'a Environment,
    /// Control period, s.
    pub(crate) dt: f64,
}

fn error_kind(p: &mut Params<'_>) -> Result<AttitudeError, ParamIssue> {
    Ok(match p.choice("error", &["geodesic", "paper"])? {
        "paper" => AttitudeError::Paper,
        _ => AttitudeError::Geodesic,
    })
}

fn gains(p: &mut Params<'_>) -> Result<Gains, ParamIssue> {
    let kp = p.axes("kp")?;
    let kv = p.axes("kv")?;
    Ok(Gains {
        kp: Vector3::from(kp),
        kv: Vector3::from(kv),
    })
}

fn ordered(
    p: &mut Params<'_>,
    lo: &'static str,
    hi: &'static str,
) -> Result<(f64, f64), ParamIssue> {
    let lower = p.f64(lo, None)?;
    let upper = p.f64(hi, None)?;
    if lower > upper {
        return Err((
            Some(hi.into()),
            format!("`{hi}` ({upper}) must be >= `{lo}` ({lower})"),
        ));
    }
    Ok((lower, upper))
}

/// The block of kind `kind` with the parameters in `table`, or `None` for
/// an unknown kind.
pub(crate) fn block(
    kind: &str,
    table: &toml::Table,
    cx: &Context<'_>,
) -> Option<Result<Block, ParamIssue>> {
    let mut p = Params::new(table, kind, params_of(kind));
    let mass = cx.vehicle.mass();
    let gravity = cx.environment.gravity();
    let r = (|| -> Result<Block, ParamIssue> {
        let p = &mut p;
        Ok(match kind {
            "position_control" => Block::PositionControl(PositionControl {
                gains: gains(p)?,
                feedforward: p.bool("feedforward", false)?,
            }),
            "thrust_tilt" => Block::ThrustTilt(ThrustTiltBlock {
                mass: p.positive("mass", Some(mass))?,
                gravity: p.positive("gravity", Some(gravity))?,
            }),
            "desired_attitude" | "quaternion_from_euler" => Block::DesiredAttitude,
            "attitude_control" => Block::AttitudeControl(AttitudeControl {
                gains: gains(p)?,
                error: error_kind(p)?,
                inertia: *cx.vehicle.inertia(),
            }),
            "quaternion_error" => Block::QuaternionError(error_kind(p)?),
            "mixer" => {
                let allocation = match p.choice("allocation", &["clamp", "prioritized"])? {
                    "prioritized" => Allocation::Prioritized,
                    _ => Allocation::Clamp,
                };
                Block::Mixer(Mixer::new(
                    *cx.vehicle.rotors(),
                    cx.vehicle.motor().max_speed(),
                    allocation,
                ))
            }
            "actuator" => Block::Actuator(Actuator {
                motor: *cx.vehicle.motor(),
                gain: p.positive("motor_gain", Some(100.0))?,
            }),
            "weight" => Block::Weight(Weight {
                mass: p.positive("mass", Some(mass))?,
                gravity: p.positive("gravity", Some(gravity))?,
            }),
            "constant" => Block::Constant(p.value("value", None)?),
            "gain" => Block::Gain(p.f64("k", None)?),
            "sum" => {
                let signs = p.string("signs", "++")?;
                if signs.len() < 2 || !signs.chars().all(|c| c == '+' || c == '-') {
                    return Err((
                        Some("signs".into()),
                        format!(
                            "expected two or more of + and - (one per input, \"+-\" is in1 − in2), got \"{signs}\""
                        ),
                    ));
                }
                Block::Sum(
                    signs
                        .chars()
                        .map(|c| if c == '+' { 1.0 } else { -1.0 })
                        .collect(),
                )
            }
            "product" => Block::Product,
            "saturation" => {
                let (lower, upper) = ordered(p, "lower", "upper")?;
                Block::Saturation(Saturation { lower, upper })
            }
            "dead_zone" => {
                let (lower, upper) = ordered(p, "lower", "upper")?;
                Block::DeadZone(DeadZone { lower, upper })
            }
            "rate_limiter" => Block::RateLimiter(RateLimiter::new(
                p.positive("rising", None)?,
                p.positive("falling", None)?,
                cx.dt,
                p.initial("initial")?,
            )),
            "low_pass" => Block::LowPass(LowPass::new(
                p.positive("time_constant", None)?,
                cx.dt,
                p.initial("initial")?,
            )),
            "unit_delay" => {
                let v = p.value("initial", Some(Value::scalar(0.0)))?;
                Block::UnitDelay(UnitDelay::new(v.data), v.ty)
            }
            "pid" => {
                let kp = p.f64("kp", Some(0.0))?;
                let ki = p.f64("ki", Some(0.0))?;
                let kd = p.f64("kd", Some(0.0))?;
                let lower = p.limit("lower", f64::NEG_INFINITY)?;
                let upper = p.limit("upper", f64::INFINITY)?;
                if lower > upper {
                    return Err((
                        Some("upper".into()),
                        format!("`upper` ({upper}) must be >= `lower` ({lower})"),
                    ));
                }
                Block::Pid(Pid::new(kp, ki, kd, lower, upper, cx.dt))
            }
            "switch" => {
                let criterion = match p.choice("criterion", &["!=0", ">=", ">"])? {
                    ">=" => Criterion::AtLeast(p.f64("threshold", None)?),
                    ">" => Criterion::Above(p.f64("threshold", None)?),
                    _ => Criterion::NonZero,
                };
                Block::Switch(Switch { criterion })
            }
            "time_switch" => Block::TimeSwitch(TimeSwitch {
                at: p.f64("at", None)?,
                tie: match p.choice("at_exactly", &["after", "before"])? {
                    "before" => Tie::Before,
                    _ => Tie::After,
                },
            }),
            "step" => Block::Step(Step {
                time: p.f64("time", None)?,
                before: p.f64("before", Some(0.0))?,
                after: p.f64("after", Some(1.0))?,
            }),
            "ramp" => Block::Ramp(Ramp {
                start: p.f64("start", Some(0.0))?,
                slope: p.f64("slope", None)?,
                initial: p.f64("initial", Some(0.0))?,
            }),
            "sine" => Block::Sine(Sine {
                amplitude: p.f64("amplitude", Some(1.0))?,
                frequency: p.f64("frequency", None)?,
                phase: p.f64("phase", Some(0.0))?,
                bias: p.f64("bias", Some(0.0))?,
            }),
            "schedule" => {
                let times = p.numbers("times")?;
                let values = p.values("values")?;
                if times.is_empty() || times.len() != values.len() {
                    return Err((
                        Some("values".into()),
                        format!(
                            "needs one value per time ({} times, {} values)",
                            times.len(),
                            values.len()
                        ),
                    ));
                }
                if times.windows(2).any(|w| w[1] <= w[0]) {
                    return Err((Some("times".into()), "must be strictly increasing".into()));
                }
                let interpolation = match p.choice("interpolation", &["hold", "linear"])? {
                    "linear" => Interpolation::Linear,
                    _ => Interpolation::Hold,
                };
                let ty = values[0].ty;
                Block::Schedule(
                    Schedule {
                        times: times.into(),
                        values: values.iter().map(|v| v.data).collect(),
                        interpolation,
                    },
                    ty,
                )
            }
            "mux" => Block::Mux(match p.size("size", &[3, 4])? {
                3 => PortType::Vector3,
                _ => PortType::Vector4,
            }),
            "demux" => Block::Demux(p.size("size", &[3, 4])?),
            _ => return Err((None, String::new())),
        })
    })();
    match r {
        Err((None, m)) if m.is_empty() => None,
        Err(e) => Some(Err(e)),
        Ok(b) => Some(p.finish().map(|()| b)),
    }
}
