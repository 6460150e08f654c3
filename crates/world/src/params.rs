//! The controller's parameters, read and set while it flies.
//!
//! For the preset cascade, named after the paper's symbols: `K_pt.x|y|z`,
//! `K_vt.*` (eq. 9), `K_pr.*`, `K_vr.*` (eq. 8), `k_m` (eq. 13), the
//! attitude-error law `attitude_error` (`geodesic` or `paper`), the mixer's
//! `allocation` (`clamp` or `prioritized`) and `acceleration_feedforward`.
//! Setting `K_pt` (no axis) sets all three axes. For a scheme: its blocks'
//! tunable numbers, `block.key` ([`Scheme::parameters`]).
//!
//! [`Scheme::parameters`]: quatcopter_core::scheme::Scheme::parameters

use nalgebra::Vector3;
use quatcopter_core::control::{Allocation, AttitudeError, CascadeConfig, PositionLimits};
use quatcopter_core::sim::Controller;
use quatcopter_core::sim::Run;
use serde::{Deserialize, Serialize};

use crate::error::CommandError;

/// A parameter's value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A number.
    Number(f64),
    /// On or off.
    Flag(bool),
    /// One of named choices.
    Choice(String),
}

/// One parameter: its name, value and what it may be.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parameter {
    /// `K_pt.x`, `attitude_error`, `position.kp.x` (a scheme's block).
    pub name: String,
    /// Its value now.
    pub value: ParamValue,
    /// The range a number may take, `[min, max]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// The choices of a [`ParamValue::Choice`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub choices: Option<&'static [&'static str]>,
    /// What it is, with its unit.
    pub description: String,
}

/// A gain of the cascade: name, its range's top, description.
struct GainSpec {
    name: &'static str,
    max: f64,
    description: &'static str,
}

const GAINS: [GainSpec; 4] = [
    GainSpec {
        name: "K_pt",
        max: 100.0,
        description: "position gain of eq. (9), 1/s²",
    },
    GainSpec {
        name: "K_vt",
        max: 100.0,
        description: "velocity gain of eq. (9), 1/s",
    },
    GainSpec {
        name: "K_pr",
        max: 10_000.0,
        description: "attitude gain of eq. (8), 1/s²",
    },
    GainSpec {
        name: "K_vr",
        max: 1_000.0,
        description: "rate gain of eq. (8), 1/s",
    },
];
const AXES: [&str; 3] = ["x", "y", "z"];
const MAX_MOTOR_GAIN: f64 = 10_000.0;
const ERRORS: &[&str] = &["geodesic", "paper"];
const ALLOCATIONS: &[&str] = &["clamp", "prioritized"];

/// A position-control limit: name, range `[lo, hi]` (`lo` excluded),
/// description, field.
struct LimitSpec {
    name: &'static str,
    range: [f64; 2],
    description: &'static str,
    field: fn(&mut PositionLimits) -> &mut f64,
}

const LIMITS: [LimitSpec; 6] = [
    LimitSpec {
        name: "limits.tilt",
        range: [0.0, core::f64::consts::FRAC_PI_2],
        description: "the most the thrust tilts from the vertical, rad; in (0, π/2)",
        field: |l| &mut l.tilt,
    },
    LimitSpec {
        name: "limits.speed_horizontal",
        range: [0.0, 100.0],
        description: "the horizontal speed the position loop asks for at most, m/s; > 0",
        field: |l| &mut l.speed_horizontal,
    },
    LimitSpec {
        name: "limits.speed_up",
        range: [0.0, 100.0],
        description: "the climb speed the position loop asks for at most, m/s; > 0",
        field: |l| &mut l.speed_up,
    },
    LimitSpec {
        name: "limits.speed_down",
        range: [0.0, 100.0],
        description: "the descent speed the position loop asks for at most, m/s; > 0",
        field: |l| &mut l.speed_down,
    },
    LimitSpec {
        name: "limits.thrust_max",
        range: [0.0, 1.0],
        description: "the most collective thrust asked for, × full thrust; in (0, 1]",
        field: |l| &mut l.thrust_max,
    },
    LimitSpec {
        name: "limits.thrust_min",
        range: [0.0, 1.0],
        description: "the least collective thrust asked for, × full thrust; in [0, limits.thrust_max)",
        field: |l| &mut l.thrust_min,
    },
];

fn gain_vector<'a>(config: &'a mut CascadeConfig, name: &str) -> Option<&'a mut Vector3<f64>> {
    match name {
        "K_pt" => Some(&mut config.position_gains.kp),
        "K_vt" => Some(&mut config.position_gains.kv),
        "K_pr" => Some(&mut config.attitude_gains.kp),
        "K_vr" => Some(&mut config.attitude_gains.kv),
        _ => None,
    }
}

fn cascade_parameters(config: &CascadeConfig) -> Vec<Parameter> {
    let mut c = *config;
    let mut out = Vec::new();
    for g in &GAINS {
        let v = *gain_vector(&mut c, g.name).expect("a gain");
        for (axis, value) in AXES.iter().zip(v.iter()) {
            out.push(Parameter {
                name: format!("{}.{axis}", g.name),
                value: ParamValue::Number(*value),
                range: Some([0.0, g.max]),
                choices: None,
                description: format!("{} ({axis} axis); > 0", g.description),
            });
        }
    }
    out.push(Parameter {
        name: "k_m".into(),
        value: ParamValue::Number(config.motor_gain),
        range: Some([0.0, MAX_MOTOR_GAIN]),
        choices: None,
        description: "motor loop gain of eq. (13), 1/s; > 0".into(),
    });
    out.push(Parameter {
        name: "attitude_error".into(),
        value: ParamValue::Choice(
            match config.attitude_error {
                AttitudeError::Geodesic => "geodesic",
                AttitudeError::Paper => "paper",
            }
            .into(),
        ),
        range: None,
        choices: Some(ERRORS),
        description: "how eq. (8) measures e: geodesic (2 ln(q_d* q)) or paper (2 ln q − 2 ln q_d)"
            .into(),
    });
    out.push(Parameter {
        name: "allocation".into(),
        value: ParamValue::Choice(
            match config.allocation {
                Allocation::Clamp => "clamp",
                Allocation::Prioritized => "prioritized",
            }
            .into(),
        ),
        range: None,
        choices: Some(ALLOCATIONS),
        description: "the mixer at the rotor limits: clamp each rotor, or keep roll/pitch first"
            .into(),
    });
    out.push(Parameter {
        name: "acceleration_feedforward".into(),
        value: ParamValue::Flag(config.acceleration_feedforward),
        range: None,
        choices: None,
        description: "add r̈_d to eq. (9) (not in the paper)".into(),
    });
    if let Some(mut limits) = config.limits {
        for l in &LIMITS {
            out.push(Parameter {
                name: l.name.into(),
                value: ParamValue::Number(*(l.field)(&mut limits)),
                range: Some(l.range),
                choices: None,
                description: l.description.into(),
            });
        }
    }
    out
}

/// Every parameter of the controller `run` flies.
#[must_use]
pub fn parameters(run: &Run) -> Vec<Parameter> {
    match &run.simulation().controller() {
        Controller::Preset(c) => cascade_parameters(c.config()),
        Controller::Scheme(s) => s
            .parameters()
            .into_iter()
            .map(|p| Parameter {
                name: p.name,
                value: ParamValue::Number(p.value),
                range: None,
                choices: None,
                description: if p.positive {
                    "a gain of the scheme's block; > 0".into()
                } else {
                    "a number of the scheme's block; finite".into()
                },
            })
            .collect(),
    }
}

const COMMAND: &str = "set_parameter";

fn number(name: &str, value: &ParamValue, max: f64) -> Result<f64, CommandError> {
    match value {
        ParamValue::Number(v) if v.is_finite() && *v > 0.0 && *v <= max => Ok(*v),
        ParamValue::Number(v) => Err(CommandError::new(
            COMMAND,
            name,
            format!("must be a number in (0, {max}], got {v}"),
        )),
        other => Err(CommandError::new(
            COMMAND,
            name,
            format!("must be a number in (0, {max}], got {other:?}"),
        )),
    }
}

fn choice<'a>(
    name: &str,
    value: &'a ParamValue,
    choices: &[&str],
) -> Result<&'a str, CommandError> {
    match value {
        ParamValue::Choice(c) if choices.contains(&c.as_str()) => Ok(c),
        other => Err(CommandError::new(
            COMMAND,
            name,
            format!("must be one of {}, got {other:?}", choices.join(", ")),
        )),
    }
}

/// Sets parameter `name` of `run`'s controller from the next control tick;
/// returns the parameters it changed, read back.
///
/// # Errors
/// An unknown name (listing the known ones), a value of the wrong kind or
/// out of range; nothing changes then.
pub fn set_parameter(
    run: &mut Run,
    name: &str,
    value: &ParamValue,
) -> Result<Vec<Parameter>, CommandError> {
    let mut config = match &mut run.controller_mut() {
        Controller::Scheme(s) => {
            let ParamValue::Number(v) = value else {
                return Err(CommandError::new(
                    COMMAND,
                    name,
                    format!("must be a number, got {value:?}"),
                ));
            };
            s.set_parameter(name, *v)
                .map_err(|e| CommandError::new(COMMAND, name, e.reason))?;
            return Ok(read_back(run, &[name.to_owned()]));
        }
        Controller::Preset(c) => *c.config(),
    };
    let known = || {
        cascade_parameters(&config)
            .iter()
            .map(|p| p.name.clone())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (base, axis) = match name.split_once('.') {
        Some((b, a)) => (b, Some(a)),
        None => (name, None),
    };
    let changed: Vec<String> = if let Some(g) = GAINS.iter().find(|g| g.name == base) {
        let v = number(name, value, g.max)?;
        let axes: Vec<usize> = match axis {
            None => vec![0, 1, 2],
            Some(a) => match AXES.iter().position(|x| *x == a) {
                Some(i) => vec![i],
                None => {
                    return Err(CommandError::new(
                        COMMAND,
                        name,
                        format!(
                            "is not a parameter (axis `{a}`: x, y or z); known: {}",
                            known()
                        ),
                    ));
                }
            },
        };
        let gains = gain_vector(&mut config, g.name).expect("a gain");
        for &i in &axes {
            gains[i] = v;
        }
        axes.iter()
            .map(|&i| format!("{}.{}", g.name, AXES[i]))
            .collect()
    } else {
        match name {
            "k_m" => config.motor_gain = number(name, value, MAX_MOTOR_GAIN)?,
            "attitude_error" => {
                config.attitude_error = match choice(name, value, ERRORS)? {
                    "paper" => AttitudeError::Paper,
                    _ => AttitudeError::Geodesic,
                }
            }
            "allocation" => {
                config.allocation = match choice(name, value, ALLOCATIONS)? {
                    "prioritized" => Allocation::Prioritized,
                    _ => Allocation::Clamp,
                }
            }
            _ if name.starts_with("limits.") && config.limits.is_some() => {
                let Some(spec) = LIMITS.iter().find(|l| l.name == name) else {
                    return Err(CommandError::new(
                        COMMAND,
                        name,
                        format!("is not a parameter; known: {}", known()),
                    ));
                };
                let ParamValue::Number(v) = value else {
                    return Err(CommandError::new(
                        COMMAND,
                        name,
                        format!("must be a number, got {value:?}"),
                    ));
                };
                let mut limits = config.limits.unwrap_or_else(PositionLimits::px4);
                *(spec.field)(&mut limits) = *v;
                limits
                    .check()
                    .map_err(|e| CommandError::new(COMMAND, name, e.reason))?;
                config.limits = Some(limits);
            }
            "acceleration_feedforward" => match value {
                ParamValue::Flag(b) => config.acceleration_feedforward = *b,
                other => {
                    return Err(CommandError::new(
                        COMMAND,
                        name,
                        format!("must be true or false, got {other:?}"),
                    ));
                }
            },
            _ => {
                return Err(CommandError::new(
                    COMMAND,
                    name,
                    format!("is not a parameter; known: {}", known()),
                ));
            }
        }
        vec![name.to_owned()]
    };
    run.set_cascade(config)
        .map_err(|e| CommandError::new(COMMAND, name, e.reason))?;
    Ok(read_back(run, &changed))
}

fn read_back(run: &Run, names: &[String]) -> Vec<Parameter> {
    parameters(run)
        .into_iter()
        .filter(|p| names.contains(&p.name))
        .collect()
}
