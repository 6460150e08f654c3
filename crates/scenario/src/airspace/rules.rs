//! `[contact]`, `[downwash]` and `[ranger]`: what vehicles sharing the
//! air do to each other and see. The laws are `crates/world`'s airspace;
//! these are their settings, resolved.

use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `contact.response`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactResponse {
    /// Any touch (another vehicle, an obstacle's side) stops both with
    /// status `collided`.
    #[default]
    Stop,
    /// An inelastic contact along the contact normal, as the ground's: the
    /// approach velocity cancelled (shared by momentum between two
    /// vehicles), the bodies put back to touching; an approach faster than
    /// `crash_speed` is `collided`.
    Inelastic,
}

/// `[contact]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawContact {
    /// `"stop"` (default) or `"inelastic"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub response: Option<ContactResponse>,
    /// The vehicle's sphere, m (default 1.5 × the rotor's distance from the centre).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// With `"inelastic"`: a faster approach is a collision, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crash_speed: Option<f64>,
}

/// `[contact]`, resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    /// What a touch does.
    pub response: ContactResponse,
    /// The vehicle's collision sphere, m.
    pub radius: f64,
    /// m/s.
    pub crash_speed: f64,
}

/// The default radius of a vehicle with rotors at `(±lx, ±ly)`: 1.5 ×
/// `√(lx² + ly²)`, the rotor hub's distance plus a propeller of half of it
/// (a 450 mm frame with 10-inch propellers: 0.225 m + 0.127 m).
#[must_use]
pub fn default_radius(lx: f64, ly: f64) -> f64 {
    1.5 * lx.hypot(ly)
}

pub(crate) fn resolve_contact(
    raw: Option<&RawContact>,
    arm: (f64, f64),
    cx: &Ctx<'_>,
) -> Result<Contact, ScenarioError> {
    let d = RawContact::default();
    let c = raw.unwrap_or(&d);
    Ok(Contact {
        response: c.response.unwrap_or_default(),
        radius: match c.radius {
            Some(r) => cx.positive("contact.radius", r)?,
            None => default_radius(arm.0, arm.1),
        },
        crash_speed: cx.positive(
            "contact.crash_speed",
            c.crash_speed
                .unwrap_or(quatcopter_core::environment::Ground::DEFAULT_CRASH_SPEED),
        )?,
    })
}

/// `[downwash]` as the file gives it (its presence turns it on).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawDownwash {
    /// `[k1, k2, k3]`: N, 1, m (default gym-pybullet-drones' Crazyflie's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficients: Option<[f64; 3]>,
    /// The propeller's radius `r_p`, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prop_radius: Option<f64>,
    /// Vehicles farther apart horizontally feel none, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_distance: Option<f64>,
}

/// `[downwash]`, resolved: the model of gym-pybullet-drones
/// (`BaseAviary._downwash`), `crates/world`'s `airspace::downwash`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Downwash {
    /// `[k1, k2, k3]`.
    pub coefficients: [f64; 3],
    /// m.
    pub prop_radius: f64,
    /// m.
    pub max_distance: f64,
}

impl Downwash {
    /// gym-pybullet-drones' `DW_COEFF_1, DW_COEFF_2, DW_COEFF_3` for its
    /// Crazyflie 2.x (`cf2x.urdf`: `dw_coeff_1 = 2267.18`, `dw_coeff_2 =
    /// 0.16`, `dw_coeff_3 = -0.11`).
    pub const CRAZYFLIE_COEFFICIENTS: [f64; 3] = [2267.18, 0.16, -0.11];
    /// Its `prop_radius` (`cf2x.urdf`), m.
    pub const CRAZYFLIE_PROP_RADIUS: f64 = 2.31348e-2;
    /// Its horizontal cut-off (10 m), m.
    pub const MAX_DISTANCE: f64 = 10.0;
}

pub(crate) fn resolve_downwash(raw: &RawDownwash, cx: &Ctx<'_>) -> Result<Downwash, ScenarioError> {
    let coefficients = raw.coefficients.unwrap_or(Downwash::CRAZYFLIE_COEFFICIENTS);
    cx.non_negative("downwash.coefficients[0]", coefficients[0])?;
    cx.finite("downwash.coefficients[1]", coefficients[1])?;
    cx.finite("downwash.coefficients[2]", coefficients[2])?;
    Ok(Downwash {
        coefficients,
        prop_radius: cx.positive(
            "downwash.prop_radius",
            raw.prop_radius.unwrap_or(Downwash::CRAZYFLIE_PROP_RADIUS),
        )?,
        max_distance: cx.positive(
            "downwash.max_distance",
            raw.max_distance.unwrap_or(Downwash::MAX_DISTANCE),
        )?,
    })
}

/// A ranger's direction, in the body frame (FLU).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RangerDirection {
    /// −z (the Flow deck's).
    Down,
    /// +z.
    Up,
    /// +x.
    Front,
    /// −x.
    Back,
    /// +y.
    Left,
    /// −y.
    Right,
}

impl RangerDirection {
    /// The unit ray in the body frame.
    #[must_use]
    pub fn body(&self) -> [f64; 3] {
        match self {
            Self::Down => [0.0, 0.0, -1.0],
            Self::Up => [0.0, 0.0, 1.0],
            Self::Front => [1.0, 0.0, 0.0],
            Self::Back => [-1.0, 0.0, 0.0],
            Self::Left => [0.0, 1.0, 0.0],
            Self::Right => [0.0, -1.0, 0.0],
        }
    }

    /// Its name (the log column's suffix).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Down => "down",
            Self::Up => "up",
            Self::Front => "front",
            Self::Back => "back",
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}

/// `[ranger]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRanger {
    /// Default `["down"]` (a Flow deck); the multi-ranger is
    /// `["front", "back", "left", "right", "up"]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub directions: Option<Vec<RangerDirection>>,
    /// m (default 4, the VL53L1x's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_range: Option<f64>,
    /// σ of the reading, m (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<f64>,
    /// Hz (default 100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
}

/// `[ranger]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ranger {
    /// One ray each.
    pub directions: Vec<RangerDirection>,
    /// m.
    pub max_range: f64,
    /// m.
    pub noise: f64,
    /// Hz.
    pub rate: f64,
}

impl Ranger {
    /// The VL53L1x's range (Crazyflie Flow deck v2, multi-ranger deck), m.
    pub const MAX_RANGE: f64 = 4.0;
    /// The rate the Crazyflie reads its rangers at, Hz.
    pub const RATE: f64 = 100.0;
}

pub(crate) fn resolve_ranger(
    raw: &RawRanger,
    dt: f64,
    cx: &Ctx<'_>,
) -> Result<Ranger, ScenarioError> {
    let directions = raw
        .directions
        .clone()
        .unwrap_or_else(|| vec![RangerDirection::Down]);
    if directions.is_empty() {
        return Err(cx.error(
            "ranger.directions",
            "give at least one of \"down\", \"up\", \"front\", \"back\", \"left\", \"right\" (or remove [ranger])",
        ));
    }
    for (i, d) in directions.iter().enumerate() {
        if let Some(j) = directions[..i].iter().position(|e| e == d) {
            return Err(cx.error(
                format!("ranger.directions[{i}]"),
                format!(
                    "\"{}\" is already directions[{j}]: one ray per direction",
                    d.name()
                ),
            ));
        }
    }
    let rate = cx.positive("ranger.rate", raw.rate.unwrap_or(Ranger::RATE))?;
    let every = 1.0 / (rate * dt);
    if (every - every.round()).abs() > 1e-9 || every.round() < 1.0 {
        return Err(cx.error(
            "ranger.rate",
            format!(
                "{rate} Hz is not a whole number of physics steps (dt = {dt} s): give 1/(n·dt) Hz"
            ),
        ));
    }
    Ok(Ranger {
        directions,
        max_range: cx.positive(
            "ranger.max_range",
            raw.max_range.unwrap_or(Ranger::MAX_RANGE),
        )?,
        noise: cx.non_negative("ranger.noise", raw.noise.unwrap_or(0.0))?,
        rate,
    })
}
