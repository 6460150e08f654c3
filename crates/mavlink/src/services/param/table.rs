//! the world's parameters under MAVLink names (at most 16
//! characters) and their encoding in PARAM_VALUE / PARAM_SET (pure).
//!
//! - The cascade's gains `K_pt.x` … `K_vr.z` are `QC_KPT_X` … `QC_KVR_Z`,
//!   `k_m` is `QC_KM` (REAL32); the attitude-error law `QC_ATT_ERR` (INT32:
//!   0 geodesic, 1 paper), the allocation `QC_ALLOC` (0 clamp,
//!   1 prioritized), the acceleration feedforward `QC_ACC_FF` (0, 1).
//! - A scheme's block parameters `block.key` are `QC_BLOCK_KEY` (upper
//!   case, dots as underscores) when that fits in 16 characters; longer ones
//!   are not shown over MAVLink (the live page still has them).
//! - The flight settings have PX4's names: `MIS_TAKEOFF_ALT`,
//!   `MPC_TKO_SPEED`, `MPC_LAND_SPEED`, `MPC_XY_CRUISE`, `MPC_Z_VEL_MAX_UP`,
//!   `RTL_RETURN_ALT`, `NAV_ACC_RAD`, `COM_OF_LOSS_T`, `COM_DISARM_LAND`.
//! - The MAVLink layer's own ([`own`](crate::services::param::own)):
//!   `NAV_DLL_ACT` and `COM_DL_LOSS_T`, after the world's.
//!
//! Integers travel byte-wise in `param_value` (the float's bits are the
//! integer's), as PX4 sends them; a REAL32 value sent for an integer
//! parameter is rounded.

use mavlink::dialects::common::MavParamType;

use crate::world::{ParamValue, Parameter};

/// How a parameter's value travels.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Encoding {
    /// A number, REAL32.
    Real,
    /// On or off, INT32 0 or 1.
    Flag,
    /// One of named choices, INT32 their index.
    Choice(Vec<String>),
}

/// One MAVLink parameter.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MavParam {
    /// The MAVLink `param_id`.
    pub(crate) id: String,
    /// the world's name (or the layer's own, the same as `id`).
    pub(crate) world: String,
    /// Its type.
    pub(crate) kind: Encoding,
    /// Its value, as `param_value` carries it.
    pub(crate) value: f32,
}

impl MavParam {
    /// The MAVLink type.
    #[must_use]
    pub(crate) fn mav_type(&self) -> MavParamType {
        match self.kind {
            Encoding::Real => MavParamType::MAV_PARAM_TYPE_REAL32,
            Encoding::Flag | Encoding::Choice(_) => MavParamType::MAV_PARAM_TYPE_INT32,
        }
    }
}

/// Fixed names: world name → MAVLink name.
const NAMES: &[(&str, &str)] = &[
    ("k_m", "QC_KM"),
    ("attitude_error", "QC_ATT_ERR"),
    ("allocation", "QC_ALLOC"),
    ("acceleration_feedforward", "QC_ACC_FF"),
    ("takeoff_altitude", "MIS_TAKEOFF_ALT"),
    ("takeoff_speed", "MPC_TKO_SPEED"),
    ("land_speed", "MPC_LAND_SPEED"),
    ("cruise_speed", "MPC_XY_CRUISE"),
    ("climb_speed", "MPC_Z_VEL_MAX_UP"),
    ("return_altitude", "RTL_RETURN_ALT"),
    ("acceptance_radius", "NAV_ACC_RAD"),
    ("setpoint_timeout", "COM_OF_LOSS_T"),
    ("disarm_after_landing", "COM_DISARM_LAND"),
];

/// The MAVLink name of world parameter `name`, or `None` when it does not
/// fit in 16 characters.
#[must_use]
pub(crate) fn mavlink_name(name: &str) -> Option<String> {
    if let Some((_, id)) = NAMES.iter().find(|(n, _)| *n == name) {
        return Some((*id).to_owned());
    }
    let id = match name.split_once('.') {
        // The cascade's gains: K_pt.x → QC_KPT_X.
        Some((gain @ ("K_pt" | "K_vt" | "K_pr" | "K_vr"), axis)) => {
            format!("QC_{}_{}", gain.replace('_', ""), axis)
        }
        _ => format!("QC_{}", name.replace('.', "_")),
    }
    .to_uppercase();
    (id.len() <= 16).then_some(id)
}

/// Bytewise INT32.
fn int_value(i: i32) -> f32 {
    f32::from_bits(i as u32)
}

/// The MAVLink entries of the world's `parameters`, then
/// `own` (already MAVLink entries), in that order: the order gives the
/// `param_index`.
#[must_use]
pub(crate) fn table(parameters: &[Parameter], own: &[MavParam]) -> Vec<MavParam> {
    let mut out: Vec<MavParam> = parameters
        .iter()
        .filter_map(|p| {
            let id = mavlink_name(&p.name)?;
            let (kind, value) = match &p.value {
                ParamValue::Number(v) => (Encoding::Real, *v as f32),
                ParamValue::Flag(b) => (Encoding::Flag, int_value(i32::from(*b))),
                ParamValue::Choice(c) => {
                    let choices: Vec<String> = p
                        .choices
                        .map(|cs| cs.iter().map(|s| (*s).to_owned()).collect())
                        .unwrap_or_default();
                    let i = choices.iter().position(|x| x == c).unwrap_or(0);
                    (Encoding::Choice(choices), int_value(i as i32))
                }
            };
            Some(MavParam {
                id,
                world: p.name.clone(),
                kind,
                value,
            })
        })
        .collect();
    out.extend(own.iter().cloned());
    out
}

/// The world value a PARAM_SET of `value` (of `mav_type`) asks for `entry`.
///
/// # Errors
/// A value that is not finite, not an integer for an integer parameter, or
/// not one of a choice's indices: the message says what would be valid.
pub(crate) fn decode(
    entry: &MavParam,
    value: f32,
    mav_type: MavParamType,
) -> Result<ParamValue, String> {
    let integer = || -> Result<i64, String> {
        match mav_type {
            MavParamType::MAV_PARAM_TYPE_REAL32 | MavParamType::MAV_PARAM_TYPE_REAL64 => {
                if value.is_finite() && value.fract() == 0.0 {
                    Ok(value as i64)
                } else {
                    Err(format!("{} takes a whole number, got {value}", entry.id))
                }
            }
            _ => Ok(i64::from(value.to_bits() as i32)),
        }
    };
    match &entry.kind {
        Encoding::Real => {
            let v = match mav_type {
                MavParamType::MAV_PARAM_TYPE_REAL32 | MavParamType::MAV_PARAM_TYPE_REAL64 => {
                    f64::from(value)
                }
                _ => f64::from(value.to_bits() as i32),
            };
            if v.is_finite() {
                Ok(ParamValue::Number(v))
            } else {
                Err(format!("{} takes a finite number, got {v}", entry.id))
            }
        }
        Encoding::Flag => match integer()? {
            0 => Ok(ParamValue::Flag(false)),
            1 => Ok(ParamValue::Flag(true)),
            other => Err(format!("{} takes 0 or 1, got {other}", entry.id)),
        },
        Encoding::Choice(choices) => {
            let i = integer()?;
            usize::try_from(i)
                .ok()
                .and_then(|i| choices.get(i))
                .map(|c| ParamValue::Choice(c.clone()))
                .ok_or_else(|| {
                    let list: Vec<String> = choices
                        .iter()
                        .enumerate()
                        .map(|(i, c)| format!("{i} {c}"))
                        .collect();
                    format!("{} takes {}, got {i}", entry.id, list.join(", "))
                })
        }
    }
}

/// An integer entry of the layer's own, taking 0 to `max`.
#[must_use]
pub(crate) fn own_int(id: &str, value: i32, max: i32) -> MavParam {
    MavParam {
        id: id.to_owned(),
        world: id.to_owned(),
        kind: Encoding::Choice((0..=max).map(|i| i.to_string()).collect()),
        value: int_value(value),
    }
}

/// A real entry of the layer's own.
#[must_use]
pub(crate) fn own_real(id: &str, value: f64) -> MavParam {
    MavParam {
        id: id.to_owned(),
        world: id.to_owned(),
        kind: Encoding::Real,
        value: value as f32,
    }
}

/// The integer a bytewise INT32 `param_value` carries.
#[cfg(test)]
pub(crate) fn int_of(value: f32) -> i32 {
    value.to_bits() as i32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gain(name: &str, v: f64) -> Parameter {
        Parameter {
            name: name.into(),
            value: ParamValue::Number(v),
            range: Some([0.0, 100.0]),
            choices: None,
            description: String::new(),
        }
    }

    #[test]
    fn names_map_as_documented() {
        assert_eq!(mavlink_name("K_pt.x").as_deref(), Some("QC_KPT_X"));
        assert_eq!(
            mavlink_name("takeoff_altitude").as_deref(),
            Some("MIS_TAKEOFF_ALT")
        );
        assert_eq!(
            mavlink_name("position.kp.x").as_deref(),
            Some("QC_POSITION_KP_X")
        );
        assert_eq!(mavlink_name("a_long_block_name.kp"), None);
    }

    #[test]
    fn every_cascade_name_fits_and_is_unique() {
        let mut ids = Vec::new();
        for g in ["K_pt", "K_vt", "K_pr", "K_vr"] {
            for a in ["x", "y", "z"] {
                ids.push(mavlink_name(&format!("{g}.{a}")).unwrap());
            }
        }
        for (n, _) in NAMES {
            ids.push(mavlink_name(n).unwrap());
        }
        let mut sorted = ids.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), ids.len());
        assert!(ids.iter().all(|i| i.len() <= 16));
    }

    #[test]
    fn values_encode_and_decode() {
        let choice = Parameter {
            name: "attitude_error".into(),
            value: ParamValue::Choice("paper".into()),
            range: None,
            choices: Some(&["geodesic", "paper"]),
            description: String::new(),
        };
        let t = table(
            &[gain("K_pt.x", 0.2), choice],
            &[own_int("NAV_DLL_ACT", 0, 3)],
        );
        assert_eq!(t[0].id, "QC_KPT_X");
        assert_eq!(t[0].value, 0.2f32);
        assert_eq!(t[1].id, "QC_ATT_ERR");
        assert_eq!(int_of(t[1].value), 1);
        assert_eq!(t[2].id, "NAV_DLL_ACT");
        let int32 = MavParamType::MAV_PARAM_TYPE_INT32;
        let real = MavParamType::MAV_PARAM_TYPE_REAL32;
        assert_eq!(
            decode(&t[1], int_value(0), int32).unwrap(),
            ParamValue::Choice("geodesic".into())
        );
        assert_eq!(
            decode(&t[1], 1.0, real).unwrap(),
            ParamValue::Choice("paper".into())
        );
        assert!(
            decode(&t[1], int_value(7), int32)
                .unwrap_err()
                .contains("0 geodesic")
        );
        assert!(decode(&t[0], f32::NAN, real).is_err());
        assert_eq!(decode(&t[0], 1.5, real).unwrap(), ParamValue::Number(1.5));
    }
}
