//! From the file's structure to validated simulator types.

use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3, Vector4};
use quatcopter_core::control::{Allocation, AttitudeError, Cascade, CascadeConfig, Gains};
use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment;
use quatcopter_core::nalgebra;
use quatcopter_core::sim::{Clock, Simulation};
use quatcopter_core::trajectory::{
    Circle, Hover, LoopManeuver, Trajectory, Waypoint, Waypoints, Yaw,
};
use quatcopter_core::vehicle::{Motor, ParamError, RotorGeometry, Vehicle};

use crate::error::ScenarioError;
use crate::locate::span_of;
use crate::raw::{
    AllocationName, AttitudeErrorName, RawGains, RawMotor, RawScenario, RawTrajectory, RawYaw,
};

/// Something in the scene that is not the vehicle (for the visualisation).
#[derive(Debug, Clone, PartialEq)]
pub enum SceneObject {
    /// The object a circle flies around, standing on the ground at its centre.
    CircleCenter {
        /// m.
        position: Vector3<f64>,
    },
    /// A marked point (a waypoint, the loop's recovery point).
    Marker {
        /// m.
        position: Vector3<f64>,
        /// Short label.
        label: String,
    },
}

/// A validated scenario, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file as read, every default filled in.
    pub raw: RawScenario,
    /// Vehicle, world, controller, reference and clock.
    pub simulation: Simulation,
    /// The state at `t = 0`.
    pub initial: State,
    /// `sim.seed`.
    pub seed: u64,
    /// Objects to draw.
    pub objects: Vec<SceneObject>,
}

/// Turns a [`ParamError`] into a [`ScenarioError`] at the key `prefix.field`.
pub(crate) struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
}

impl Ctx<'_> {
    pub(crate) fn err(&self, prefix: &str, e: ParamError) -> ScenarioError {
        let key = if prefix.is_empty() {
            e.field.to_owned()
        } else {
            format!("{prefix}.{}", e.field)
        };
        self.error(key, e.reason)
    }

    pub(crate) fn error(&self, key: String, message: impl Into<String>) -> ScenarioError {
        let span = span_of(self.text, &key);
        ScenarioError::at(self.text, self.file, Some(key), span, message)
    }
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::from(a)
}

pub(crate) fn validate(
    mut raw: RawScenario,
    text: &str,
    file: &str,
) -> Result<Scenario, ScenarioError> {
    let cx = Ctx { text, file };

    let environment =
        Environment::new(raw.environment.gravity).map_err(|e| cx.err("environment", e))?;
    let clock = Clock::new(
        raw.sim.dt,
        raw.sim.duration,
        raw.sim.log_rate,
        raw.controller.rate,
    )
    .map_err(|e| cx.err("", e))?;
    if !(raw.sim.divergence_distance.is_finite() && raw.sim.divergence_distance > 0.0) {
        return Err(cx.error(
            "sim.divergence_distance".into(),
            format!(
                "must be a finite number > 0, got {}",
                raw.sim.divergence_distance
            ),
        ));
    }

    if let RawTrajectory::Loop(l) = &mut raw.trajectory {
        l.approach_thrust.get_or_insert(1.0 / l.approach_roll.cos());
    }
    let environment = crate::validate_world::environment(&mut raw, &cx, environment)?;
    let vehicle = vehicle(&raw, &cx)?;
    let vehicle = crate::validate_world::aero(&mut raw, &cx, vehicle)?;
    let cascade = cascade(&raw, &cx, &vehicle, &environment)?;
    let controller = match &raw.controller.scheme {
        None => cascade.into(),
        Some(s) => {
            let dt = clock.dt() * clock.control_every() as f64;
            let scheme = crate::scheme::build(s, text, file, &vehicle, &environment, dt)?;
            quatcopter_core::sim::Controller::Scheme(Box::new(scheme))
        }
    };
    let (trajectory, objects) = trajectory(&raw.trajectory, &cx)?;
    let trajectory = crate::validate_world::mission(&raw, &cx, trajectory)?;
    let initial = initial(&mut raw, &cx, &vehicle, &environment, &trajectory)?;
    let sensing = crate::validate_sensors::sensing(&raw, &cx, &clock)?;
    crate::validate_world::check_initial(&raw, &cx, &initial)?;

    // Everything was checked above, each error at its key; a refusal here
    // would be a check missing there.
    let simulation = Simulation::new(
        vehicle,
        environment,
        controller,
        trajectory,
        clock,
        raw.sim.divergence_distance,
        sensing,
    )
    .map_err(|e| cx.err("", e))?;
    Ok(Scenario {
        seed: raw.sim.seed,
        simulation,
        initial,
        objects,
        raw,
    })
}

fn vehicle(raw: &RawScenario, cx: &Ctx<'_>) -> Result<Vehicle, ScenarioError> {
    let v = &raw.vehicle;
    let e = |err| cx.err("vehicle", err);
    let rotors = RotorGeometry::new(v.arm[0], v.arm[1], v.thrust_coefficient, v.drag_coefficient)
        .map_err(e)?;
    let motor = motor(&v.motor, cx)?;
    Vehicle::new(v.mass, v3(v.inertia), rotors, motor).map_err(e)
}

fn motor(m: &RawMotor, cx: &Ctx<'_>) -> Result<Motor, ScenarioError> {
    let e = |err| cx.err("vehicle", err);
    let motor = match (m.time_constant, m.inertia, m.starting_torque) {
        (Some(tc), None, None) => Motor::from_time_constant(m.idle_speed, tc).map_err(e)?,
        (None, Some(i), Some(s)) => Motor::from_passport(i, s, m.idle_speed).map_err(e)?,
        (Some(_), _, _) => {
            return Err(cx.error(
                "vehicle.motor.time_constant".into(),
                "give either time_constant or the passport values inertia and starting_torque, not both",
            ));
        }
        (None, Some(_), None) | (None, None, Some(_)) => {
            let missing = if m.inertia.is_none() {
                "inertia"
            } else {
                "starting_torque"
            };
            return Err(cx.error(
                "vehicle.motor".into(),
                format!(
                    "missing key `{missing}`: the passport form needs inertia and starting_torque"
                ),
            ));
        }
        (None, None, None) => {
            return Err(cx.error(
                "vehicle.motor".into(),
                "missing key `time_constant` (or the passport values `inertia` and `starting_torque`)",
            ));
        }
    };
    match m.max_speed {
        Some(s) => motor.with_max_speed(s).map_err(e),
        None => Ok(motor),
    }
}

fn gains(g: &RawGains, key: &'static str, cx: &Ctx<'_>) -> Result<Gains, ScenarioError> {
    Gains::new(key, v3(g.kp.0), v3(g.kv.0)).map_err(|e| cx.err("", e))
}

fn cascade(
    raw: &RawScenario,
    cx: &Ctx<'_>,
    vehicle: &Vehicle,
    environment: &Environment,
) -> Result<Cascade, ScenarioError> {
    let c = &raw.controller;
    if !(c.motor_gain.is_finite() && c.motor_gain > 0.0) {
        return Err(cx.error(
            "controller.motor_gain".into(),
            format!("must be a finite number > 0, got {}", c.motor_gain),
        ));
    }
    let config = CascadeConfig {
        position_gains: gains(&c.position_gains, "controller.position_gains", cx)?,
        attitude_gains: gains(&c.attitude_gains, "controller.attitude_gains", cx)?,
        motor_gain: c.motor_gain,
        attitude_error: match c.attitude_error {
            AttitudeErrorName::Geodesic => AttitudeError::Geodesic,
            AttitudeErrorName::Paper => AttitudeError::Paper,
        },
        acceleration_feedforward: c.acceleration_feedforward,
        allocation: match c.allocation {
            AllocationName::Clamp => Allocation::Clamp,
            AllocationName::Prioritized => Allocation::Prioritized,
        },
    };
    Ok(Cascade::new(config, vehicle, environment))
}

fn finite_array(cx: &Ctx<'_>, key: &str, values: &[f64]) -> Result<(), ScenarioError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(cx.error(key.to_owned(), format!("must be finite, got {values:?}")))
    }
}

fn trajectory(
    t: &RawTrajectory,
    cx: &Ctx<'_>,
) -> Result<(Trajectory, Vec<SceneObject>), ScenarioError> {
    let e = |err| cx.err("", err);
    Ok(match t {
        RawTrajectory::Hover(h) => {
            finite_array(cx, "trajectory.position", &h.position)?;
            finite_array(cx, "trajectory.yaw", &[h.yaw])?;
            (
                Trajectory::Hover(Hover {
                    position: v3(h.position),
                    yaw: h.yaw,
                }),
                vec![],
            )
        }
        RawTrajectory::Circle(c) => {
            let yaw = match c.yaw {
                RawYaw::Follow => Yaw::Follow,
                RawYaw::Fixed(a) => Yaw::Fixed(a),
            };
            let circle = Circle::new(Vector2::from(c.center), c.radius, c.altitude, c.period, yaw)
                .map_err(e)?;
            (
                Trajectory::Circle(circle),
                vec![SceneObject::CircleCenter {
                    position: Vector3::new(c.center[0], c.center[1], 0.0),
                }],
            )
        }
        RawTrajectory::Loop(l) => {
            let approach_thrust = l.approach_thrust.unwrap_or(f64::NAN);
            let m = LoopManeuver::new(
                l.approach_roll,
                l.approach_time,
                approach_thrust,
                l.turn_end,
                l.turn_thrust,
                v3(l.recovery),
                l.yaw,
            )
            .map_err(e)?;
            (
                Trajectory::Loop(m),
                vec![SceneObject::Marker {
                    position: v3(l.recovery),
                    label: "recovery".into(),
                }],
            )
        }
        RawTrajectory::Waypoints(w) => {
            let points: Vec<Waypoint> = w
                .points
                .iter()
                .map(|p| Waypoint {
                    time: p.time,
                    position: v3(p.position),
                    yaw: p.yaw,
                })
                .collect();
            let objects = points
                .iter()
                .enumerate()
                .map(|(i, p)| SceneObject::Marker {
                    position: p.position,
                    label: format!("{}", i + 1),
                })
                .collect();
            (
                Trajectory::Waypoints(Waypoints::new(points).map_err(e)?),
                objects,
            )
        }
    })
}

/// The initial state, defaults resolved into `raw.initial` so that `check`
/// prints them.
fn initial(
    raw: &mut RawScenario,
    cx: &Ctx<'_>,
    vehicle: &Vehicle,
    environment: &Environment,
    trajectory: &Trajectory,
) -> Result<State, ScenarioError> {
    let start = match trajectory.reference(0.0).position() {
        Some(p) => *p,
        // The loop starts with an attitude schedule: start at its recovery
        // altitude, above the origin.
        None => match &raw.trajectory {
            RawTrajectory::Loop(l) => Vector3::new(0.0, 0.0, l.recovery[2]),
            _ => Vector3::zeros(),
        },
    };
    let i = &mut raw.initial;
    let position = *i.position.get_or_insert(start.into());
    let velocity = *i.velocity.get_or_insert([0.0; 3]);
    let attitude = *i.attitude.get_or_insert([1.0, 0.0, 0.0, 0.0]);
    let rates = *i.angular_velocity.get_or_insert([0.0; 3]);
    let hover = vehicle.hover_speed(environment.gravity());
    let rotors = *i.rotor_speeds.get_or_insert([hover; 4]);

    finite_array(cx, "initial.position", &position)?;
    finite_array(cx, "initial.velocity", &velocity)?;
    finite_array(cx, "initial.attitude", &attitude)?;
    finite_array(cx, "initial.angular_velocity", &rates)?;
    finite_array(cx, "initial.rotor_speeds", &rotors)?;
    let q = Quaternion::new(attitude[0], attitude[1], attitude[2], attitude[3]);
    let norm = q.norm();
    if norm < 1e-9 {
        return Err(cx.error(
            "initial.attitude".into(),
            "quaternion [qw, qx, qy, qz] has zero norm; the identity is [1, 0, 0, 0]",
        ));
    }
    if rotors.iter().any(|&w| w < 0.0) {
        return Err(cx.error(
            "initial.rotor_speeds".into(),
            format!("rotor speeds are magnitudes and must be >= 0, got {rotors:?}"),
        ));
    }
    Ok(State {
        position_i: v3(position),
        velocity_i: v3(velocity),
        attitude_ib: UnitQuaternion::new_normalize(q),
        rates_b: v3(rates),
        rotor_speeds: Vector4::from(rotors),
    })
}
