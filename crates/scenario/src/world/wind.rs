//! `[wind]`: the mean wind, `[[wind.gust]]` 1 − cos gusts and
//! `[wind.dryden]` turbulence, inertial frame.

use quatcopter_core::environment::wind::{
    DrydenAltitude, DrydenConfig, Gust as CoreGust, GustShape, WindConfig,
};
use quatcopter_core::nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// Lowest advection speed of the frozen turbulence, m/s (Taylor's
/// hypothesis needs a carrying flow; calm air gets this floor).
pub const MIN_ADVECTION_SPEED: f64 = 1.0;

/// `[wind]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawWind {
    /// Mean wind, m/s, inertial (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constant: Option<[f64; 3]>,
    /// `[wind.dryden]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dryden: Option<RawDryden>,
    /// `[[wind.gust]]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gust: Option<Vec<RawGust>>,
}

/// `[wind.dryden]` as the file gives it: MIL-F-8785C low-altitude Dryden
/// turbulence.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDryden {
    /// `W20`, the wind speed at 20 ft (6 m), m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_speed_6m: Option<f64>,
    /// The same, by its name in MIL-F-8785C.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w20: Option<f64>,
    /// Altitude of the scale lengths and intensities, m (default: the
    /// vehicle's, each step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// Heading of the turbulence `u` axis, rad from +x counter-clockwise
    /// (default: the mean wind's, or 0 in calm air).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<f64>,
    /// Advection speed of the frozen field, m/s (default: the mean wind
    /// speed, at least [`MIN_ADVECTION_SPEED`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airspeed: Option<f64>,
}

/// One `[[wind.gust]]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGust {
    /// s.
    pub start: f64,
    /// s.
    pub duration: f64,
    /// Peak, m/s, inertial.
    pub amplitude: [f64; 3],
    /// `false` (default): up and back down over `duration`; `true`:
    /// MIL-F-8785C's rise over `duration`, then hold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold: Option<bool>,
}

/// `[wind]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Wind {
    /// m/s.
    pub constant: [f64; 3],
    /// The turbulence.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dryden: Option<Dryden>,
    /// The gusts.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gust: Vec<Gust>,
}

/// `[wind.dryden]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dryden {
    /// `W20`, m/s.
    pub wind_speed_6m: f64,
    /// m; `None`: the vehicle's altitude, each step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// rad.
    pub direction: f64,
    /// m/s.
    pub airspeed: f64,
}

/// One gust, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gust {
    /// s.
    pub start: f64,
    /// s.
    pub duration: f64,
    /// m/s.
    pub amplitude: [f64; 3],
    /// Rise and hold.
    pub hold: bool,
}

/// The wind, resolved and built; turbulence seeded with `seed`.
pub(crate) fn resolve(
    w: &RawWind,
    seed: u64,
    cx: &Ctx<'_>,
) -> Result<(Wind, WindConfig), ScenarioError> {
    let constant = cx.each("wind.constant", w.constant.unwrap_or([0.0; 3]), Ctx::finite)?;
    let c = Vector3::from(constant);
    let mut gusts = Vec::new();
    let mut core_gusts = Vec::new();
    for (i, g) in w.gust.iter().flatten().enumerate() {
        let key = format!("wind.gust[{i}]");
        let gust = Gust {
            start: cx.non_negative(&format!("{key}.start"), g.start)?,
            duration: cx.positive(&format!("{key}.duration"), g.duration)?,
            amplitude: cx.each(&format!("{key}.amplitude"), g.amplitude, Ctx::finite)?,
            hold: g.hold.unwrap_or(false),
        };
        let shape = if gust.hold {
            GustShape::RiseAndHold
        } else {
            GustShape::Pulse
        };
        core_gusts.push(
            CoreGust::new(
                gust.start,
                gust.duration,
                Vector3::from(gust.amplitude),
                shape,
            )
            .map_err(|e| cx.param(&key, e))?,
        );
        gusts.push(gust);
    }
    let (dryden, core_dryden) = match &w.dryden {
        None => (None, None),
        Some(d) => {
            let speed = match (d.wind_speed_6m, d.w20) {
                (Some(s), None) | (None, Some(s)) => s,
                (Some(_), Some(_)) => {
                    return Err(cx.error(
                        "wind.dryden.w20",
                        "give wind_speed_6m or its other name w20, not both",
                    ));
                }
                (None, None) => {
                    return Err(cx.error(
                        "wind.dryden",
                        "missing key `wind_speed_6m` (W20, the wind speed at 6 m, m/s: light 7.7, moderate 15.4, severe 23)",
                    ));
                }
            };
            let key = if d.w20.is_some() {
                "wind.dryden.w20"
            } else {
                "wind.dryden.wind_speed_6m"
            };
            let dryden = Dryden {
                wind_speed_6m: cx.non_negative(key, speed)?,
                altitude: d.altitude,
                direction: d.direction.unwrap_or_else(|| {
                    if c.xy().norm() > 0.0 {
                        c.y.atan2(c.x)
                    } else {
                        0.0
                    }
                }),
                airspeed: d
                    .airspeed
                    .unwrap_or_else(|| c.norm().max(MIN_ADVECTION_SPEED)),
            };
            let altitude = match dryden.altitude {
                Some(h) => DrydenAltitude::Fixed(h),
                None => DrydenAltitude::Vehicle,
            };
            let core = DrydenConfig::new(
                dryden.wind_speed_6m,
                altitude,
                dryden.direction,
                dryden.airspeed,
                seed,
            )
            .map_err(|e| cx.param("wind.dryden", e))?;
            (Some(dryden), Some(core))
        }
    };
    let config = WindConfig::new(c, core_gusts, core_dryden).map_err(|e| cx.param("wind", e))?;
    let wind = Wind {
        constant,
        dryden,
        gust: gusts,
    };
    Ok((wind, config))
}
