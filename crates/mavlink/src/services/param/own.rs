//! The MAVLink layer's own settings ([`Settings`]) as PX4's parameters,
//! listed after the world's:
//!
//! | parameter | type | what |
//! |---|---|---|
//! | `NAV_DLL_ACT` | INT32 | what a lost data link does: 0 nothing (PX4's default), 1 hold, 2 return, 3 land |
//! | `COM_DL_LOSS_T` | REAL32 | the link is lost after this many simulated seconds without a message from any client, (0, 3600]; 10 |

use mavlink::dialects::common::MavParamType;

use crate::services::param::table::{self, MavParam};
use crate::services::settings::{LinkLossAction, Settings};
use crate::world::ParamValue;

/// The parameters' ids, in the table's order.
const IDS: [&str; 2] = ["NAV_DLL_ACT", "COM_DL_LOSS_T"];

/// Whether `id` is one of the layer's own.
pub(crate) fn owns(id: &str) -> bool {
    IDS.contains(&id)
}

/// `s` as MAVLink parameters, in [`IDS`]' order.
pub(crate) fn entries(s: &Settings) -> Vec<MavParam> {
    let action = LinkLossAction::ALL
        .iter()
        .position(|a| *a == s.link_loss_action)
        .unwrap_or(0) as i32;
    vec![
        table::own_int(IDS[0], action, 3),
        table::own_real(IDS[1], s.link_loss_time),
    ]
}

/// PARAM_SET of `id` (one of the layer's own) to `value` of `mav_type`.
///
/// # Errors
/// An unknown id, a value out of range or of the wrong kind: the message
/// says what would be valid.
pub(crate) fn set(
    s: &mut Settings,
    id: &str,
    value: f32,
    mav_type: MavParamType,
) -> Result<(), String> {
    let all = entries(s);
    let entry = all
        .iter()
        .find(|e| e.id == id)
        .ok_or_else(|| format!("{id} is not a parameter of the MAVLink layer"))?;
    match table::decode(entry, value, mav_type)? {
        ParamValue::Choice(c) => {
            let i: usize = c.parse().unwrap_or(0);
            s.link_loss_action = LinkLossAction::ALL[i.min(3)];
            Ok(())
        }
        ParamValue::Number(v) if v > 0.0 && v <= 3600.0 => {
            s.link_loss_time = v;
            Ok(())
        }
        v => Err(format!("{id} must be in (0, 3600] s, got {v:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_as_documented_and_refused_out_of_range() {
        let mut s = Settings::default();
        let int = MavParamType::MAV_PARAM_TYPE_INT32;
        let real = MavParamType::MAV_PARAM_TYPE_REAL32;
        set(&mut s, "NAV_DLL_ACT", f32::from_bits(2), int).unwrap();
        assert_eq!(s.link_loss_action, LinkLossAction::Return);
        assert_eq!(table::int_of(entries(&s)[0].value), 2);
        assert!(set(&mut s, "NAV_DLL_ACT", f32::from_bits(4), int).is_err());
        assert_eq!(s.link_loss_action, LinkLossAction::Return);
        set(&mut s, "COM_DL_LOSS_T", 5.0, real).unwrap();
        assert_eq!(s.link_loss_time, 5.0);
        let e = set(&mut s, "COM_DL_LOSS_T", 0.0, real).unwrap_err();
        assert!(e.contains("(0, 3600]"), "{e}");
        assert_eq!(s.link_loss_time, 5.0);
        assert!(owns("NAV_DLL_ACT") && !owns("QC_KPT_X"));
    }
}
