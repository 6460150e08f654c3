//! Validation of the world sections: wind, aerodynamics, ground,
//! disturbances and the take-off/landing mission.

use nalgebra::Vector3;
use quatcopter_core::dynamics::{Aero, Ground, State};
use quatcopter_core::environment::wind::{
    DrydenAltitude, DrydenConfig, Gust, GustShape, WindConfig,
};
use quatcopter_core::environment::{Disturbance, DisturbanceFrame, DisturbanceKind, Environment};
use quatcopter_core::nalgebra;
use quatcopter_core::trajectory::{Landing, Mission, Trajectory};
use quatcopter_core::vehicle::Vehicle;

use crate::error::ScenarioError;
use crate::raw::RawScenario;
use crate::raw_world::{DisturbanceFrameName, DisturbanceKindName};
use crate::validate::Ctx;

/// Lowest advection speed of the frozen turbulence, m/s (Taylor's
/// hypothesis needs a carrying flow; calm air gets this floor).
const MIN_ADVECTION_SPEED: f64 = 1.0;

/// Wind, ground and disturbances added to `environment`; the Dryden
/// defaults resolved into `raw` so that `check` prints them.
pub(crate) fn environment(
    raw: &mut RawScenario,
    cx: &Ctx<'_>,
    mut environment: Environment,
) -> Result<Environment, ScenarioError> {
    let seed = raw.sim.seed;
    if let Some(w) = &mut raw.wind {
        let constant = Vector3::from(w.constant);
        let mut gusts = Vec::with_capacity(w.gust.len());
        for (i, g) in w.gust.iter().enumerate() {
            let shape = if g.hold {
                GustShape::RiseAndHold
            } else {
                GustShape::Pulse
            };
            gusts.push(
                Gust::new(g.start, g.duration, Vector3::from(g.amplitude), shape)
                    .map_err(|e| cx.err(&format!("wind.gust[{i}]"), e))?,
            );
        }
        let dryden = match &mut w.dryden {
            None => None,
            Some(d) => {
                let altitude = match d.altitude {
                    Some(h) => DrydenAltitude::Fixed(h),
                    None => DrydenAltitude::Vehicle,
                };
                let direction = *d.direction.get_or_insert_with(|| {
                    if constant.xy().norm() > 0.0 {
                        constant.y.atan2(constant.x)
                    } else {
                        0.0
                    }
                });
                let airspeed = *d
                    .airspeed
                    .get_or_insert(constant.norm().max(MIN_ADVECTION_SPEED));
                Some(
                    DrydenConfig::new(d.wind_speed_6m, altitude, direction, airspeed, seed)
                        .map_err(|e| cx.err("wind.dryden", e))?,
                )
            }
        };
        let config = WindConfig::new(constant, gusts, dryden).map_err(|e| cx.err("wind", e))?;
        environment = environment.with_wind(config);
    }
    if let Some(g) = &raw.ground {
        let ground = Ground::new(g.friction, g.crash_speed, g.crash_tilt)
            .map_err(|e| cx.err("ground", e))?;
        environment = environment.with_ground(ground);
    }
    if !raw.disturbance.is_empty() {
        let mut list = Vec::with_capacity(raw.disturbance.len());
        for (i, d) in raw.disturbance.iter().enumerate() {
            let kind = match d.kind {
                DisturbanceKindName::Force => DisturbanceKind::Force,
                DisturbanceKindName::Torque => DisturbanceKind::Torque,
            };
            let frame = match d.frame {
                DisturbanceFrameName::Inertial => DisturbanceFrame::Inertial,
                DisturbanceFrameName::Body => DisturbanceFrame::Body,
            };
            list.push(
                Disturbance::new(kind, frame, d.start, d.duration, Vector3::from(d.value))
                    .map_err(|e| cx.err(&format!("disturbance[{i}]"), e))?,
            );
        }
        environment = environment.with_disturbances(list);
    }
    Ok(environment)
}

/// The vehicle with `[aero]`, the rotor inertia defaulting to the motor's
/// passport `inertia` (resolved into `raw`).
pub(crate) fn aero(
    raw: &mut RawScenario,
    cx: &Ctx<'_>,
    vehicle: Vehicle,
) -> Result<Vehicle, ScenarioError> {
    let passport = raw.vehicle.motor.inertia;
    let Some(a) = &mut raw.aero else {
        return Ok(vehicle);
    };
    let inertia = if a.gyroscopic || a.reaction {
        match a.rotor_inertia.or(passport) {
            Some(j) => {
                a.rotor_inertia = Some(j);
                Some(j)
            }
            None => {
                return Err(cx.error(
                    "aero".into(),
                    "missing key `rotor_inertia` (kg m²): gyroscopic and reaction torques need it, and vehicle.motor gives no passport `inertia`",
                ));
            }
        }
    } else {
        a.rotor_inertia
    };
    let aero = Aero {
        body_drag_linear: Vector3::from(a.body_drag_linear.0),
        body_drag_quadratic: Vector3::from(a.body_drag_quadratic.0),
        rotor_drag: a.rotor_drag,
        rotor_drag_axial: a.rotor_drag_axial,
        gyroscopic_inertia: inertia.filter(|_| a.gyroscopic),
        reaction_inertia: inertia.filter(|_| a.reaction),
    };
    if let Some(j) = a.rotor_inertia
        && !(j.is_finite() && j > 0.0)
    {
        return Err(cx.error(
            "aero.rotor_inertia".into(),
            format!("must be a finite number > 0, got {j}"),
        ));
    }
    let aero = aero.validated().map_err(|e| cx.err("aero", e))?;
    Ok(vehicle.with_aero(aero))
}

/// The trajectory between take-off and landing, when `[mission]` asks.
pub(crate) fn mission(
    raw: &RawScenario,
    cx: &Ctx<'_>,
    trajectory: Trajectory,
) -> Result<Trajectory, ScenarioError> {
    let Some(m) = &raw.mission else {
        return Ok(trajectory);
    };
    let landing = match (m.land_at, m.landing) {
        (Some(at), Some(duration)) => Some(Landing {
            at,
            duration,
            depth: m.landing_depth,
        }),
        (None, None) => None,
        (Some(_), None) => {
            return Err(cx.error(
                "mission".into(),
                "missing key `landing` (descent time, s): `land_at` needs it",
            ));
        }
        (None, Some(_)) => {
            return Err(cx.error(
                "mission".into(),
                "missing key `land_at` (when the descent starts, s): `landing` needs it",
            ));
        }
    };
    Mission::new(trajectory, m.takeoff, landing)
        .map(|m| Trajectory::Mission(Box::new(m)))
        .map_err(|e| cx.err("", e))
}

/// With a ground, the vehicle must start on or above it.
pub(crate) fn check_initial(
    raw: &RawScenario,
    cx: &Ctx<'_>,
    initial: &State,
) -> Result<(), ScenarioError> {
    if raw.ground.is_some() && initial.position_i.z < 0.0 {
        return Err(cx.error(
            "initial.position".into(),
            format!(
                "z = {} m is below the ground (z = 0 with [ground])",
                initial.position_i.z
            ),
        ));
    }
    Ok(())
}
