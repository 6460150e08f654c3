//! `kind = "circle"`: the paper's example 1, a circle around an object with
//! the yaw following it.

use quatcopter_core::nalgebra::{Vector2, Vector3};
use quatcopter_core::trajectory::{Circle as CoreCircle, Trajectory as CoreTrajectory, Yaw};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::Built;
use crate::context::Ctx;
use crate::error::ScenarioError;
use crate::scene::SceneObject;

/// `kind = "circle"` as the file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCircle {
    /// `[Cx, Cy]`, m (default the origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 2]>,
    /// `R`, m.
    pub radius: f64,
    /// `H`, m.
    pub altitude: f64,
    /// `T`, s.
    pub period: f64,
    /// `"follow"` (default) or a fixed angle, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<RawYaw>,
}

/// `trajectory.yaw` of a circle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RawYaw {
    /// `ψ_d = 2πt/T`.
    #[default]
    Follow,
    /// rad.
    Fixed(f64),
}

impl<'de> Deserialize<'de> for RawYaw {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Angle(f64),
            Name(String),
        }
        match Form::deserialize(d) {
            Ok(Form::Angle(a)) => Ok(Self::Fixed(a)),
            Ok(Form::Name(n)) if n == "follow" => Ok(Self::Follow),
            Ok(Form::Name(n)) => Err(serde::de::Error::custom(format!(
                "unknown yaw \"{n}\": expected \"follow\" or an angle in rad"
            ))),
            Err(_) => Err(serde::de::Error::custom(
                "expected \"follow\" or an angle in rad",
            )),
        }
    }
}

impl Serialize for RawYaw {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Follow => s.serialize_str("follow"),
            Self::Fixed(a) => s.serialize_f64(*a),
        }
    }
}

/// `kind = "circle"`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Circle {
    /// m.
    pub center: [f64; 2],
    /// m.
    pub radius: f64,
    /// m.
    pub altitude: f64,
    /// s.
    pub period: f64,
    /// Follow or fixed.
    pub yaw: RawYaw,
}

pub(crate) fn resolve(c: &RawCircle, cx: &Ctx<'_>) -> Result<(Circle, Built), ScenarioError> {
    let circle = Circle {
        center: cx.each(
            "trajectory.center",
            c.center.unwrap_or([0.0; 2]),
            Ctx::finite,
        )?,
        radius: cx.positive("trajectory.radius", c.radius)?,
        altitude: cx.finite("trajectory.altitude", c.altitude)?,
        period: cx.positive("trajectory.period", c.period)?,
        yaw: c.yaw.unwrap_or_default(),
    };
    let yaw = match circle.yaw {
        RawYaw::Follow => Yaw::Follow,
        RawYaw::Fixed(a) => Yaw::Fixed(cx.finite("trajectory.yaw", a)?),
    };
    let core = CoreCircle::new(
        Vector2::from(circle.center),
        circle.radius,
        circle.altitude,
        circle.period,
        yaw,
    )
    .map_err(|e| cx.param("", e))?;
    let [x, y] = circle.center;
    let built = Built {
        trajectory: CoreTrajectory::Circle(core),
        objects: vec![SceneObject::CircleCenter {
            position: Vector3::new(x, y, 0.0),
        }],
        start: Vector3::new(x + circle.radius, y, circle.altitude),
        start_key: "trajectory.altitude".into(),
    };
    Ok((circle, built))
}
