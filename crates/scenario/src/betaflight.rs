//! `[betaflight]`: how a Betaflight firmware in the loop flies the vehicle
//! (`quatcopter betaflight`, `serve --betaflight`): its switches, the CLI
//! settings sent before the flight, and a timed stick script
//! (`[[betaflight.sticks]]`). Ignored by `quatcopter run`, whose
//! controller is quatcopter's own.

use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::number::short;

/// AUX channels a receiver carries (RC channels 5–16).
pub const AUX_CHANNELS: u8 = 12;

/// `[betaflight]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBetaflight {
    /// The arm switch's AUX channel, from 1 (AUX1 = RC channel 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm_aux: Option<u8>,
    /// The ANGLE switch's AUX channel, from 1; 0: none (acro only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_aux: Option<u8>,
    /// Write Betaflight's blackbox log (`blackbox_device = VIRTUAL`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blackbox: Option<bool>,
    /// More CLI lines, sent after the bridge's own (tuning).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cli: Option<Vec<String>>,
    /// The stick script: from each entry's `at` on, the sticks it names.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sticks: Option<Vec<RawStickStep>>,
}

/// One `[[betaflight.sticks]]` as the file gives it: what changes at `at`
/// (the rest stays as the entry before left it).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawStickStep {
    /// s of simulated time.
    pub at: f64,
    /// The arm switch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<bool>,
    /// The ANGLE switch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<bool>,
    /// Throttle stick, 0 (low) to 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub throttle: Option<f64>,
    /// Roll stick, −1 (left) to 1 (right).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll: Option<f64>,
    /// Pitch stick, −1 (back) to 1 (forward).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch: Option<f64>,
    /// Yaw stick, −1 (left) to 1 (right).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<f64>,
    /// The receiver has lost its link (no pulses on any channel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lost: Option<bool>,
}

/// `[betaflight]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Betaflight {
    /// AUX number, from 1.
    pub arm_aux: u8,
    /// AUX number, from 1; 0: none.
    pub angle_aux: u8,
    /// Whether the blackbox is written.
    pub blackbox: bool,
    /// CLI lines.
    pub cli: Vec<String>,
    /// The stick script, every entry complete, in time order.
    pub sticks: Vec<StickStep>,
}

/// One entry of the stick script, resolved: the sticks from `at` on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StickStep {
    /// s.
    pub at: f64,
    /// Arm switch on.
    pub arm: bool,
    /// ANGLE switch on.
    pub angle: bool,
    /// [0, 1].
    pub throttle: f64,
    /// [−1, 1].
    pub roll: f64,
    /// [−1, 1].
    pub pitch: f64,
    /// [−1, 1].
    pub yaw: f64,
    /// No pulses.
    pub lost: bool,
}

impl StickStep {
    /// Before the script's first entry: switches off, sticks centred,
    /// throttle low, the link up.
    pub const REST: StickStep = StickStep {
        at: 0.0,
        arm: false,
        angle: false,
        throttle: 0.0,
        roll: 0.0,
        pitch: 0.0,
        yaw: 0.0,
        lost: false,
    };
}

impl Betaflight {
    /// The sticks at simulated time `t`, s: the last entry at or before
    /// it, [`StickStep::REST`] before the first.
    ///
    /// ```
    /// let s = quatcopter_scenario::parse(&format!("{}{}", quatcopter_scenario::EXAMPLE, r#"
    /// [betaflight]
    /// sticks = [{ at = 1.0, arm = true }, { at = 2.0, throttle = 0.6 }]
    /// "#), "bf.toml").unwrap();
    /// let bf = s.betaflight().unwrap();
    /// assert!(!bf.sticks_at(0.5).arm);
    /// assert!(bf.sticks_at(1.5).arm && bf.sticks_at(1.5).throttle == 0.0);
    /// assert!(bf.sticks_at(2.0).arm && bf.sticks_at(2.0).throttle == 0.6);
    /// ```
    #[must_use]
    pub fn sticks_at(&self, t: f64) -> StickStep {
        let n = self.sticks.partition_point(|s| s.at <= t);
        n.checked_sub(1).map_or(StickStep::REST, |i| self.sticks[i])
    }
}

/// CLI commands that reboot the firmware or wipe its settings: the bridge
/// saves (and so restarts it) once, after every line.
const REBOOTS: [&str; 6] = ["save", "exit", "reboot", "defaults", "bl", "dfu"];

pub(crate) fn resolve(b: &RawBetaflight, cx: &Ctx<'_>) -> Result<Betaflight, ScenarioError> {
    let arm_aux = b.arm_aux.unwrap_or(1);
    if !(1..=AUX_CHANNELS).contains(&arm_aux) {
        return Err(cx.error(
            "betaflight.arm_aux",
            format!("must be an AUX channel from 1 to {AUX_CHANNELS}, got {arm_aux}"),
        ));
    }
    let angle_aux = b.angle_aux.unwrap_or(2);
    if angle_aux > AUX_CHANNELS || angle_aux == arm_aux {
        return Err(cx.error(
            "betaflight.angle_aux",
            format!(
                "must be an AUX channel from 1 to {AUX_CHANNELS} other than arm_aux ({arm_aux}), or 0 for none; got {angle_aux}"
            ),
        ));
    }
    let cli = b.cli.clone().unwrap_or_default();
    for (i, line) in cli.iter().enumerate() {
        let key = format!("betaflight.cli[{i}]");
        let word = line.split_whitespace().next().unwrap_or("");
        if word.is_empty() || line.contains(['\n', '\r']) {
            return Err(cx.error(key, "must be one non-empty CLI line"));
        }
        if REBOOTS.contains(&word.to_ascii_lowercase().as_str()) {
            return Err(cx.error(
                key,
                format!(
                    "`{word}` reboots the firmware (or wipes its settings): the bridge saves once, after every line; list settings only (`set NAME = VALUE`, `aux`, `rateprofile`, ...)"
                ),
            ));
        }
    }
    let mut sticks = Vec::new();
    let mut now = StickStep::REST;
    for (i, s) in b.sticks.iter().flatten().enumerate() {
        let key = format!("betaflight.sticks[{i}]");
        let at = cx.non_negative(&format!("{key}.at"), s.at)?;
        if let Some(prev) = sticks.last().map(|p: &StickStep| p.at)
            && at <= prev
        {
            return Err(cx.error(
                format!("{key}.at"),
                format!(
                    "must be later than the entry before's ({}), got {}",
                    short(prev),
                    short(at)
                ),
            ));
        }
        let stick = |name: &str, v: Option<f64>, old: f64, lo: f64| -> Result<f64, ScenarioError> {
            match v {
                None => Ok(old),
                Some(x) if x.is_finite() && (lo..=1.0).contains(&x) => Ok(x),
                Some(x) => Err(cx.error(
                    format!("{key}.{name}"),
                    format!("must be in [{}, 1], got {}", short(lo), short(x)),
                )),
            }
        };
        now = StickStep {
            at,
            arm: s.arm.unwrap_or(now.arm),
            angle: s.angle.unwrap_or(now.angle),
            throttle: stick("throttle", s.throttle, now.throttle, 0.0)?,
            roll: stick("roll", s.roll, now.roll, -1.0)?,
            pitch: stick("pitch", s.pitch, now.pitch, -1.0)?,
            yaw: stick("yaw", s.yaw, now.yaw, -1.0)?,
            lost: s.lost.unwrap_or(now.lost),
        };
        if now.angle && angle_aux == 0 {
            return Err(cx.error(
                format!("{key}.angle"),
                "there is no ANGLE switch (betaflight.angle_aux = 0)",
            ));
        }
        sticks.push(now);
    }
    Ok(Betaflight {
        arm_aux,
        angle_aux,
        blackbox: b.blackbox.unwrap_or(false),
        cli,
        sticks,
    })
}
