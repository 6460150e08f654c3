//! Every kind of block, its ports and how it types them.

use super::library::dynamic::{LowPass, Pid, RateLimiter, UnitDelay};
use super::library::math::{DeadZone, Saturation};
use super::library::paper::{
    Actuator, AttitudeControl, MixerBlock, PositionControl, ThrustTiltBlock, Weight,
};
use super::library::routing::{Switch, TimeSwitch};
use super::library::sources::{Ramp, Schedule, Sine, Step};
use super::types::{PortType, Value};
use crate::control::AttitudeError;

/// One block of a scheme: its kind, parameters and state.
///
/// `sensor`, `trajectory` and `clock` are the scheme's inputs (the builder
/// adds them; users wire from them), `output` its one sink.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// The sensed state: `position`, `velocity` (inertial), `attitude`,
    /// `rates` (body), `rotor_speeds`.
    Sensor,
    /// The trajectory's reference: a path (`position`, `velocity`,
    /// `acceleration`, `yaw`; zero while a schedule flies, but `yaw`, the
    /// schedule's) and a schedule (`roll`, `pitch`, `attitude`, `rates`,
    /// `thrust_ratio`; level, zero, 0 while a path flies), and `is_path`
    /// (1 or 0).
    Trajectory,
    /// `time`: the control step's time, s.
    Clock,
    /// The voltages, and the signals to log as the cascade's.
    Output,
    /// Eq. (9).
    PositionControl(PositionControl),
    /// Eqs. (10)–(12).
    ThrustTilt(ThrustTiltBlock),
    /// Eq. (7), also `quaternion_from_euler`: ZYX `(φ, θ, ψ)` to `q`.
    DesiredAttitude,
    /// Eq. (8).
    AttitudeControl(AttitudeControl),
    /// `e` of eq. (8) alone.
    QuaternionError(AttitudeError),
    /// Eq. (3)⁻¹.
    Mixer(MixerBlock),
    /// Eq. (13).
    Actuator(Actuator),
    /// `F = ratio · m g`.
    Weight(Weight),
    /// A constant.
    Constant(Value),
    /// `y = k u`.
    Gain(f64),
    /// `y = Σ sᵢ uᵢ`, one sign (±1) per input `in1, in2, ...`.
    Sum(Box<[f64]>),
    /// `y = u1 · u2` componentwise; a scalar times anything scales it.
    Product,
    /// Componentwise clamp.
    Saturation(Saturation),
    /// Componentwise dead zone.
    DeadZone(DeadZone),
    /// Rate limiter.
    RateLimiter(RateLimiter),
    /// First-order low-pass.
    LowPass(LowPass),
    /// Unit delay; its initial value gives its type.
    UnitDelay(UnitDelay, PortType),
    /// PID with anti-windup.
    Pid(Pid),
    /// `on` when `control` meets the criterion, else `off`.
    Switch(Switch),
    /// `before`, then `after` from a time on.
    TimeSwitch(TimeSwitch),
    /// Step source.
    Step(Step),
    /// Ramp source.
    Ramp(Ramp),
    /// Sine source.
    Sine(Sine),
    /// Table source; the values' width gives its type.
    Schedule(Schedule, PortType),
    /// `size` scalars into a 3- or 4-vector (`in1..`).
    Mux(PortType),
    /// A 3-vector, 4-vector or quaternion into scalars (`out1..`).
    Demux(usize),
}

/// How a port is typed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PortKind {
    /// Always this type.
    Fixed(PortType),
    /// The block's signal type (a scalar, 3- or 4-vector: polymorphic
    /// arithmetic blocks).
    Numeric,
    /// The block's signal type, quaternions allowed (switches, delays).
    Any,
}

/// A port of a block.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Port {
    /// Its name, as wired (`position`, `in1`, ...).
    pub name: String,
    /// Its type rule.
    pub kind: PortKind,
    /// Whether it may stay unconnected (reads zero).
    pub optional: bool,
}

fn port(name: &str, kind: PortKind) -> Port {
    Port {
        name: name.to_owned(),
        kind,
        optional: false,
    }
}

fn fixed(name: &str, ty: PortType) -> Port {
    port(name, PortKind::Fixed(ty))
}

fn optional(name: &str, ty: PortType) -> Port {
    Port {
        optional: true,
        ..fixed(name, ty)
    }
}

use PortType::{Quaternion as Q, Scalar as S, Vector3 as V3, Vector4 as V4};

/// The names of the output block's inputs, in order.
pub const OUTPUT_PORTS: [(&str, PortType); 12] = [
    ("voltages", V4),
    ("acceleration_d", V3),
    ("thrust_d", S),
    ("roll_d", S),
    ("pitch_d", S),
    ("yaw_d", S),
    ("attitude_d", Q),
    ("rates_d", V3),
    ("attitude_error", V3),
    ("torque_d", V3),
    ("rotor_speeds_d", V4),
    ("saturated", S),
];

/// The trajectory block's outputs, in order.
pub const TRAJECTORY_PORTS: [(&str, PortType); 10] = [
    ("position", V3),
    ("velocity", V3),
    ("acceleration", V3),
    ("yaw", S),
    ("roll", S),
    ("pitch", S),
    ("attitude", Q),
    ("rates", V3),
    ("thrust_ratio", S),
    ("is_path", S),
];

/// The sensor block's outputs, in order.
pub const SENSOR_PORTS: [(&str, PortType); 5] = [
    ("position", V3),
    ("velocity", V3),
    ("attitude", Q),
    ("rates", V3),
    ("rotor_speeds", V4),
];

fn numbered(prefix: &str, n: usize, kind: PortKind) -> Vec<Port> {
    (1..=n)
        .map(|i| port(&format!("{prefix}{i}"), kind))
        .collect()
}

impl Block {
    /// The kind's name, as in files (`position_control`, `gain`, ...).
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self {
            Self::Sensor => "sensor",
            Self::Trajectory => "trajectory",
            Self::Clock => "clock",
            Self::Output => "output",
            Self::PositionControl(_) => "position_control",
            Self::ThrustTilt(_) => "thrust_tilt",
            Self::DesiredAttitude => "desired_attitude",
            Self::AttitudeControl(_) => "attitude_control",
            Self::QuaternionError(_) => "quaternion_error",
            Self::Mixer(_) => "mixer",
            Self::Actuator(_) => "actuator",
            Self::Weight(_) => "weight",
            Self::Constant(_) => "constant",
            Self::Gain(_) => "gain",
            Self::Sum(_) => "sum",
            Self::Product => "product",
            Self::Saturation(_) => "saturation",
            Self::DeadZone(_) => "dead_zone",
            Self::RateLimiter(_) => "rate_limiter",
            Self::LowPass(_) => "low_pass",
            Self::UnitDelay(..) => "unit_delay",
            Self::Pid(_) => "pid",
            Self::Switch(_) => "switch",
            Self::TimeSwitch(_) => "time_switch",
            Self::Step(_) => "step",
            Self::Ramp(_) => "ramp",
            Self::Sine(_) => "sine",
            Self::Schedule(..) => "schedule",
            Self::Mux(_) => "mux",
            Self::Demux(_) => "demux",
        }
    }

    /// Whether its output does not depend on this step's input (the unit
    /// delay): wires into it do not order the evaluation, so a loop through
    /// it is not algebraic.
    #[must_use]
    pub fn breaks_loops(&self) -> bool {
        matches!(self, Self::UnitDelay(..))
    }

    /// Its input ports, in order.
    #[must_use]
    pub fn inputs(&self) -> Vec<Port> {
        use PortKind::{Any, Numeric};
        match self {
            Self::Sensor | Self::Trajectory | Self::Clock => vec![],
            Self::Constant(_) | Self::Step(_) | Self::Ramp(_) | Self::Sine(_) => vec![],
            Self::Schedule(..) => vec![],
            Self::Output => OUTPUT_PORTS
                .iter()
                .enumerate()
                .map(|(i, (n, t))| Port {
                    optional: i > 0,
                    ..fixed(n, *t)
                })
                .collect(),
            Self::PositionControl(p) => {
                let mut v = vec![
                    fixed("position", V3),
                    fixed("velocity", V3),
                    fixed("position_d", V3),
                    fixed("velocity_d", V3),
                ];
                v.push(if p.feedforward {
                    fixed("acceleration_d", V3)
                } else {
                    optional("acceleration_d", V3)
                });
                v
            }
            Self::ThrustTilt(_) => vec![fixed("acceleration", V3), fixed("yaw", S)],
            Self::DesiredAttitude => vec![fixed("roll", S), fixed("pitch", S), fixed("yaw", S)],
            Self::AttitudeControl(_) => vec![
                fixed("attitude", Q),
                fixed("rates", V3),
                fixed("attitude_d", Q),
                fixed("rates_d", V3),
            ],
            Self::QuaternionError(_) => vec![fixed("attitude", Q), fixed("attitude_d", Q)],
            Self::Mixer(_) => vec![fixed("thrust", S), fixed("torque", V3)],
            Self::Actuator(_) => vec![fixed("rotor_speeds", V4), fixed("rotor_speeds_d", V4)],
            Self::Weight(_) => vec![fixed("ratio", S)],
            Self::Gain(_)
            | Self::Saturation(_)
            | Self::DeadZone(_)
            | Self::RateLimiter(_)
            | Self::LowPass(_)
            | Self::Pid(_) => vec![port("in", Numeric)],
            Self::Sum(signs) => numbered("in", signs.len(), Numeric),
            Self::Product => numbered("in", 2, Numeric),
            Self::UnitDelay(..) => vec![port("in", Any)],
            Self::Switch(_) => vec![port("on", Any), port("off", Any), fixed("control", S)],
            Self::TimeSwitch(_) => vec![port("before", Any), port("after", Any)],
            Self::Mux(t) => numbered("in", t.width(), PortKind::Fixed(S)),
            Self::Demux(_) => vec![port("in", Any)],
        }
    }

    /// Its output ports, in order.
    #[must_use]
    pub fn outputs(&self) -> Vec<Port> {
        use PortKind::{Any, Numeric};
        let list = |l: &[(&str, PortType)]| l.iter().map(|(n, t)| fixed(n, *t)).collect();
        match self {
            Self::Sensor => list(&SENSOR_PORTS),
            Self::Trajectory => list(&TRAJECTORY_PORTS),
            Self::Clock => vec![fixed("time", S)],
            Self::Output => vec![],
            Self::PositionControl(_) => vec![fixed("acceleration", V3)],
            Self::ThrustTilt(_) => vec![fixed("thrust", S), fixed("roll", S), fixed("pitch", S)],
            Self::DesiredAttitude => vec![fixed("attitude", Q)],
            Self::AttitudeControl(_) => vec![fixed("error", V3), fixed("torque", V3)],
            Self::QuaternionError(_) => vec![fixed("error", V3)],
            Self::Mixer(_) => vec![fixed("rotor_speeds", V4), fixed("saturated", S)],
            Self::Actuator(_) => vec![fixed("voltages", V4)],
            Self::Weight(_) => vec![fixed("thrust", S)],
            Self::Step(_) | Self::Ramp(_) | Self::Sine(_) => vec![fixed("out", S)],
            Self::Constant(v) => vec![fixed("out", v.ty)],
            Self::Schedule(_, t) | Self::UnitDelay(_, t) | Self::Mux(t) => vec![fixed("out", *t)],
            Self::Gain(_)
            | Self::Sum(_)
            | Self::Product
            | Self::Saturation(_)
            | Self::DeadZone(_)
            | Self::RateLimiter(_)
            | Self::LowPass(_)
            | Self::Pid(_) => vec![port("out", Numeric)],
            Self::Switch(_) | Self::TimeSwitch(_) => vec![port("out", Any)],
            Self::Demux(n) => numbered("out", *n, PortKind::Fixed(S)),
        }
    }

    /// The types of its outputs from the types of its inputs (`None` for an
    /// unconnected optional input).
    ///
    /// # Errors
    /// The index of the first input whose type does not fit, and what it
    /// should have been.
    pub fn resolve(&self, inputs: &[Option<PortType>]) -> Result<Vec<PortType>, (usize, String)> {
        let ports = self.inputs();
        // The fixed ones first.
        for (i, (p, t)) in ports.iter().zip(inputs).enumerate() {
            if let (PortKind::Fixed(want), Some(got)) = (p.kind, t)
                && want != *got
            {
                return Err((i, want.name().to_owned()));
            }
        }
        // The block's signal type: given by a parameter, or by the first
        // polymorphic input (a scalar factor of a product aside).
        let signal = match self {
            Self::UnitDelay(_, t) => Some(*t),
            Self::Product => match (inputs[0], inputs[1]) {
                (Some(S), b) => b,
                (a, _) => a,
            },
            _ => ports
                .iter()
                .zip(inputs)
                .find(|(p, t)| !matches!(p.kind, PortKind::Fixed(_)) && t.is_some())
                .and_then(|(_, t)| *t),
        };
        for (i, (p, t)) in ports.iter().zip(inputs).enumerate() {
            let Some(got) = *t else { continue };
            match p.kind {
                PortKind::Fixed(_) => {}
                PortKind::Numeric => {
                    if !got.is_numeric() {
                        return Err((i, "scalar, vector3 or vector4".into()));
                    }
                    let scalar_factor = matches!(self, Self::Product) && got == S;
                    if !scalar_factor && Some(got) != signal {
                        return Err((i, signal.map_or("?", PortType::name).to_owned()));
                    }
                }
                PortKind::Any => {
                    if let Self::Demux(n) = self {
                        let ok = match n {
                            3 => got == V3,
                            _ => got == V4 || got == Q,
                        };
                        if !ok {
                            let want = if *n == 3 {
                                "vector3"
                            } else {
                                "vector4 or quaternion"
                            };
                            return Err((i, want.into()));
                        }
                    } else if Some(got) != signal {
                        return Err((i, signal.map_or("?", PortType::name).to_owned()));
                    }
                }
            }
        }
        Ok(self
            .outputs()
            .iter()
            .map(|p| match p.kind {
                PortKind::Fixed(t) => t,
                PortKind::Numeric | PortKind::Any => signal.unwrap_or(S),
            })
            .collect())
    }
}
