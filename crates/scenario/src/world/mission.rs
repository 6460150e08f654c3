//! `[mission]`: take-off from and landing on the ground around a path
//! trajectory.

use quatcopter_core::trajectory::{Landing, Mission as CoreMission, Trajectory as CoreTrajectory};
use serde::{Deserialize, Serialize};

use crate::context::Ctx;
use crate::error::ScenarioError;

/// `[mission]` as the file gives it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMission {
    /// Climb time from the ground below the trajectory's start, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub takeoff: Option<f64>,
    /// When the descent starts, s of simulated time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub land_at: Option<f64>,
    /// Descent time to the ground, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing: Option<f64>,
    /// How far below the ground the descent aims, m (default
    /// [`Mission::LANDING_DEPTH`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landing_depth: Option<f64>,
}

/// `[mission]`, resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mission {
    /// s; `None`: no take-off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub takeoff: Option<f64>,
    /// s; `None` (with `landing`): no landing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub land_at: Option<f64>,
    /// s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<f64>,
    /// m.
    pub landing_depth: f64,
}

impl Mission {
    /// Default `mission.landing_depth`, m.
    pub const LANDING_DEPTH: f64 = 0.1;
}

/// `[mission]` resolved, and `path` wrapped in it.
pub(crate) fn resolve(
    m: &RawMission,
    path: CoreTrajectory,
    cx: &Ctx<'_>,
) -> Result<(Mission, CoreTrajectory), ScenarioError> {
    let mission = Mission {
        takeoff: m.takeoff,
        land_at: m.land_at,
        landing: m.landing,
        landing_depth: m.landing_depth.unwrap_or(Mission::LANDING_DEPTH),
    };
    let landing = match (m.land_at, m.landing) {
        (Some(at), Some(duration)) => Some(Landing {
            at,
            duration,
            depth: mission.landing_depth,
        }),
        (None, None) => None,
        (Some(_), None) => {
            return Err(cx.error(
                "mission",
                "missing key `landing` (descent time, s): `land_at` needs it",
            ));
        }
        (None, Some(_)) => {
            return Err(cx.error(
                "mission",
                "missing key `land_at` (when the descent starts, s): `landing` needs it",
            ));
        }
    };
    let core = CoreMission::new(path, m.takeoff, landing)
        .map(|m| CoreTrajectory::Mission(Box::new(m)))
        .map_err(|e| cx.param("", e))?;
    Ok((mission, core))
}
