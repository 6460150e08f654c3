//! The whole scenario: the file's sections as read ([`RawScenario`]), every
//! default filled in ([`Resolved`], what `quatcopter check` prints), and
//! the simulation built from them ([`Scenario`]).

use std::sync::Arc;

use quatcopter_core::dynamics::State;
use quatcopter_core::environment::Environment as CoreEnvironment;
use quatcopter_core::sim::{Clock, ControllerChoice, Sensing, Simulation};
use serde::Serialize;
use toml::{Table, Value};

use crate::airspace::{
    Airspace, Contact, Downwash, FleetVehicle, Obstacle, Ranger, RawAirspace, RawContact,
    RawDownwash, RawObstacle, RawRanger,
};
use crate::betaflight::{self, Betaflight, RawBetaflight};
use crate::context::Ctx;
use crate::controller::{self, Controller, RawController};
use crate::error::ScenarioError;
use crate::estimator::{self, Estimator, RawEstimator};
use crate::fault::{self, Fault, RawFault};
use crate::initial::{self, Initial, RawInitial};
use crate::limits::Limits;
use crate::scene::SceneObject;
use crate::schema::{Sections, schema};
use crate::sensors::{self, RawSensors, Sensors};
use crate::sim::{self, RawSim, Sim};
use crate::trajectory::{self, RawTrajectory, Trajectory};
use crate::vehicle::{self, RawVehicle, Vehicle};
use crate::world::{
    Aero, Disturbance, Environment, Ground, Mission, RawAero, RawDisturbance, RawEnvironment,
    RawGround, RawMission, RawWind, Wind, aero, disturbance, environment, ground, mission, wind,
};

/// A scenario as its file gives it: each section's raw form, `None` (and
/// `None` fields) where the file leaves a default.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RawScenario {
    /// `[sim]`.
    pub sim: RawSim,
    /// `[environment]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub environment: Option<RawEnvironment>,
    /// `[vehicle]` (empty when the file has none: the default preset).
    pub vehicle: RawVehicle,
    /// `[controller]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller: Option<RawController>,
    /// `[trajectory]`.
    pub trajectory: RawTrajectory,
    /// `[initial]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<RawInitial>,
    /// `[sensors]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensors: Option<RawSensors>,
    /// `[estimator]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimator: Option<RawEstimator>,
    /// `[wind]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind: Option<RawWind>,
    /// `[aero]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aero: Option<RawAero>,
    /// `[ground]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground: Option<RawGround>,
    /// `[[disturbance]]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub disturbance: Option<Vec<RawDisturbance>>,
    /// `[[fault]]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault: Option<Vec<RawFault>>,
    /// `[mission]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mission: Option<RawMission>,
    /// `[[obstacles]]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<Vec<RawObstacle>>,
    /// `[contact]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<RawContact>,
    /// `[downwash]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub downwash: Option<RawDownwash>,
    /// `[ranger]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ranger: Option<RawRanger>,
    /// `[betaflight]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub betaflight: Option<RawBetaflight>,
}

/// A scenario with every default filled in: what `quatcopter check` prints
/// and a run writes as `scenario.toml` ([`Scenario::to_toml`]). Optional
/// sections that are off stay absent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resolved {
    /// `[sim]`.
    pub sim: Sim,
    /// `[environment]`.
    pub environment: Environment,
    /// `[vehicle]`.
    pub vehicle: Vehicle,
    /// `[controller]`.
    pub controller: Controller,
    /// `[trajectory]`.
    pub trajectory: Trajectory,
    /// `[initial]`.
    pub initial: Initial,
    /// `[sensors]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensors: Option<Sensors>,
    /// `[estimator]` (with `[sensors]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimator: Option<Estimator>,
    /// `[wind]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind: Option<Wind>,
    /// `[aero]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aero: Option<Aero>,
    /// `[ground]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground: Option<Ground>,
    /// `[[disturbance]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub disturbance: Vec<Disturbance>,
    /// `[[fault]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fault: Vec<Fault>,
    /// `[mission]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mission: Option<Mission>,
    /// `[[obstacles]]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<Obstacle>,
    /// `[contact]`, when the file gives it or has obstacles.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<Contact>,
    /// `[downwash]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub downwash: Option<Downwash>,
    /// `[ranger]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ranger: Option<Ranger>,
    /// `[betaflight]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub betaflight: Option<Betaflight>,
}

/// A validated scenario, ready to run: its raw and resolved forms and the
/// simulation built from them. Changed only through [`Scenario::set`] and
/// its kin, which validate the change as the file would be.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub(crate) file: String,
    /// The text it was read from, to place errors of later changes.
    pub(crate) text: Option<Arc<str>>,
    pub(crate) limits: Limits,
    pub(crate) raw: RawScenario,
    resolved: Resolved,
    simulation: Simulation,
    initial: State,
    objects: Vec<SceneObject>,
    airspace: Airspace,
    /// `[[vehicles]]`, each read as its own scenario (empty: one vehicle,
    /// this one).
    fleet: Vec<FleetVehicle>,
}

impl Scenario {
    /// Vehicle, world, controller, reference and clock.
    #[must_use]
    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }

    /// The state at `t = 0`.
    #[must_use]
    pub fn initial(&self) -> State {
        self.initial
    }

    /// `sim.seed`.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.resolved.sim.seed
    }

    /// Objects to draw.
    #[must_use]
    pub fn objects(&self) -> &[SceneObject] {
        &self.objects
    }

    /// What it shares the air with: obstacles, its collision sphere,
    /// downwash, its range sensors.
    #[must_use]
    pub fn airspace(&self) -> &Airspace {
        &self.airspace
    }

    /// The vehicles of a `[[vehicles]]` file, in order, each with its own
    /// scenario (this scenario is the first's); empty for a one-vehicle
    /// file.
    #[must_use]
    pub fn fleet(&self) -> &[FleetVehicle] {
        &self.fleet
    }

    /// `[betaflight]`, when the file has one: how a Betaflight firmware in
    /// the loop flies the vehicle.
    #[must_use]
    pub fn betaflight(&self) -> Option<&Betaflight> {
        self.resolved.betaflight.as_ref()
    }

    /// The sections as the file gives them.
    #[must_use]
    pub fn raw(&self) -> &RawScenario {
        &self.raw
    }

    /// Every section with every default filled in.
    #[must_use]
    pub fn resolved(&self) -> &Resolved {
        &self.resolved
    }

    /// The file name errors show.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The limits it was validated within.
    #[must_use]
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The scenario as TOML, every default filled in (read back, it gives
    /// the same scenario).
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.resolved)
            .unwrap_or_else(|e| format!("# could not print the scenario: {e}\n"))
    }

    /// Reads and validates the file's table (`text`, if any, places the
    /// errors; errors about `overridden` keys point at no line).
    pub(crate) fn from_table(
        table: Table,
        text: Option<Arc<str>>,
        file: &str,
        limits: &Limits,
        overridden: &[String],
    ) -> Result<Self, ScenarioError> {
        let cx = Ctx {
            text: text.as_deref(),
            file,
            limits,
            overridden,
            schema: schema(),
        };
        if table.contains_key("vehicles") {
            return Self::fleet_from_table(table, text.clone(), &cx);
        }
        let raw = read(table, &cx)?;
        Self::validate(raw, text.clone(), &cx)
    }

    /// A `[[vehicles]]` file: each entry merged into the defaults and read
    /// as a one-vehicle file (`airspace/fleet.rs`), then the fleet's own
    /// checks (unique names, no two starting in touch).
    fn fleet_from_table(
        mut table: Table,
        text: Option<Arc<str>>,
        cx: &Ctx<'_>,
    ) -> Result<Self, ScenarioError> {
        crate::read::check_keys(&table, cx)?;
        let Some(Value::Array(entries)) = table.remove("vehicles") else {
            return Err(cx.error(
                "vehicles",
                "is a table here, but the fleet is an array of tables: write [[vehicles]] once per vehicle (a vehicle's figures are [vehicle])",
            ));
        };
        if entries.is_empty() {
            return Err(cx.error("vehicles", "give at least one [[vehicles]] entry"));
        }
        let mut fleet: Vec<FleetVehicle> = Vec::with_capacity(entries.len());
        for (i, entry) in entries.iter().enumerate() {
            let raw: crate::airspace::RawFleetVehicle =
                crate::read::value(entry.clone(), &format!("vehicles[{i}]"), None, cx)?;
            let Value::Table(entry) = entry else {
                unreachable!("read as a table above")
            };
            if raw.name.trim().is_empty() {
                return Err(cx.error(format!("vehicles[{i}].name"), "must not be empty"));
            }
            if let Some(j) = fleet.iter().position(|v| v.name == raw.name) {
                return Err(cx.error(
                    format!("vehicles[{i}].name"),
                    format!(
                        "`{}` is already the name of vehicles[{j}]: vehicle names are unique",
                        raw.name
                    ),
                ));
            }
            let merged = crate::airspace::fleet::merged(&table, entry);
            let member_cx = Ctx {
                text: None,
                file: cx.file,
                limits: cx.limits,
                overridden: cx.overridden,
                schema: cx.schema,
            };
            let place =
                |e| crate::airspace::fleet::relocate(e, i, &raw.name, entry, cx.text, cx.file);
            let member_raw = read(merged, &member_cx).map_err(place)?;
            let scenario = Self::validate(member_raw, None, &member_cx).map_err(place)?;
            if let Some(first) = fleet.first() {
                let dt = scenario.simulation.clock().dt();
                let theirs = first.scenario.simulation.clock().dt();
                if dt.to_bits() != theirs.to_bits() {
                    return Err(place(cx.error(
                        "sim.dt",
                        format!("steps at {dt} s, vehicle `{}` at {theirs} s: the vehicles of a world share its step", first.name),
                    )));
                }
            }
            for (j, other) in fleet.iter().enumerate() {
                let gap = (scenario.initial.position_i - other.scenario.initial.position_i).norm();
                let reach =
                    scenario.airspace.contact.radius + other.scenario.airspace.contact.radius;
                if gap < reach {
                    let key = if crate::airspace::fleet::gives_initial_position(entry) {
                        format!("vehicles[{i}].initial.position")
                    } else {
                        format!("vehicles[{i}]")
                    };
                    return Err(cx.error(
                        key,
                        format!(
                            "vehicle `{}` starts {gap:.3} m from `{}` (vehicles[{j}]): their spheres (radius {} m and {} m) overlap; start them at least {reach} m apart",
                            raw.name,
                            other.name,
                            scenario.airspace.contact.radius,
                            other.scenario.airspace.contact.radius
                        ),
                    ));
                }
            }
            fleet.push(FleetVehicle {
                name: raw.name.clone(),
                pilot: raw.pilot.unwrap_or_default(),
                scenario,
            });
        }
        let mut head = fleet[0].scenario.clone();
        head.text = text;
        head.fleet = fleet;
        Ok(head)
    }

    /// Validates `raw` into a scenario.
    pub(crate) fn validate(
        raw: RawScenario,
        text: Option<Arc<str>>,
        cx: &Ctx<'_>,
    ) -> Result<Self, ScenarioError> {
        let rate = raw.controller.as_ref().and_then(|c| c.rate);
        let (sim, clock) = sim::resolve(&raw.sim, rate, cx)?;
        let env = environment::resolve(raw.environment.as_ref(), cx)?;
        let (vehicle, mut core_vehicle) = vehicle::resolve(&raw.vehicle, env.gravity, cx)?;
        let hover_speed = core_vehicle.hover_speed(env.gravity);
        let aero = match &raw.aero {
            None => None,
            Some(a) => {
                let passport = vehicle.motor.passport_inertia();
                let (aero, core) = aero::resolve(a, passport, cx)?;
                core_vehicle = core_vehicle.with_aero(core);
                Some(aero)
            }
        };
        let mut core_env =
            CoreEnvironment::new(env.gravity).map_err(|e| cx.param("environment", e))?;
        let wind = match &raw.wind {
            None => None,
            Some(w) => {
                let (wind, core) = wind::resolve(w, sim.seed, cx)?;
                core_env = core_env.with_wind(core);
                Some(wind)
            }
        };
        let ground = match &raw.ground {
            None => None,
            Some(g) => {
                let (ground, core) = ground::resolve(g, cx)?;
                core_env = core_env.with_ground(core);
                Some(ground)
            }
        };
        let mut disturbances = Vec::new();
        let mut core_disturbances = Vec::new();
        for (i, d) in raw.disturbance.iter().flatten().enumerate() {
            let (d, core) = disturbance::resolve(d, i, cx)?;
            disturbances.push(d);
            core_disturbances.push(core);
        }
        if !core_disturbances.is_empty() {
            core_env = core_env.with_disturbances(core_disturbances);
        }
        let controller = controller::resolve(raw.controller.as_ref(), cx)?;
        let core_controller = controller::build(&controller, &core_vehicle, &core_env, &clock, cx)?;
        let preset_motor_gain = controller.scheme.is_none().then_some(controller.motor_gain);
        crate::stability::check(&clock, &core_vehicle, preset_motor_gain, cx)?;
        let thrust_to_weight = core_vehicle.thrust_to_weight(env.gravity);
        let (trajectory, built) = trajectory::resolve(&raw.trajectory, thrust_to_weight, cx)?;
        let (mission, core_trajectory) = match &raw.mission {
            None => (None, built.trajectory),
            Some(m) => {
                let (m, t) = mission::resolve(m, built.trajectory, cx)?;
                (Some(m), t)
            }
        };
        let start = core_trajectory
            .reference(0.0)
            .position()
            .copied()
            .unwrap_or(built.start);
        let (initial, state) = initial::resolve(
            raw.initial.as_ref(),
            &initial::Defaults {
                position: (start, &built.start_key),
                hover_speed,
                ground: ground.is_some(),
            },
            cx,
        )?;
        let airspace = crate::airspace::resolve(
            &RawAirspace {
                obstacles: raw.obstacles.as_deref(),
                contact: raw.contact.as_ref(),
                downwash: raw.downwash.as_ref(),
                ranger: raw.ranger.as_ref(),
            },
            (vehicle.arm[0], vehicle.arm[1]),
            clock.dt(),
            &state.position_i,
            cx,
        )?;
        let (sensors, estimator, sensing) = match &raw.sensors {
            None => {
                if raw.estimator.is_some() {
                    return Err(cx.error(
                        "estimator",
                        "an estimator needs sensors: add a [sensors] section (or remove [estimator])",
                    ));
                }
                (None, None, None)
            }
            Some(s) => {
                let (sensors, config) = sensors::resolve(s, cx)?;
                let (estimator, e) = estimator::resolve(raw.estimator.as_ref());
                let sensing =
                    Sensing::new(config, e, sim.seed, &clock).map_err(|e| cx.param("", e))?;
                (Some(sensors), Some(estimator), Some(sensing))
            }
        };
        let betaflight = raw
            .betaflight
            .as_ref()
            .map(|b| betaflight::resolve(b, cx))
            .transpose()?;
        let simulation = simulation(
            core_vehicle,
            core_env,
            core_controller,
            core_trajectory,
            clock,
            sim.divergence_distance,
            sensing,
            cx,
        )?;
        let mut faults = Vec::new();
        let mut core_faults = Vec::new();
        for (i, f) in raw.fault.iter().flatten().enumerate() {
            let (f, core) = fault::resolve(f, i, cx)?;
            faults.push(f);
            core_faults.push(core);
        }
        let simulation = if core_faults.is_empty() {
            simulation
        } else {
            fault::attach(simulation, core_faults, &faults, cx)?
        };
        let resolved = Resolved {
            sim,
            environment: env,
            vehicle,
            controller,
            trajectory,
            initial,
            sensors,
            estimator,
            wind,
            aero,
            ground,
            disturbance: disturbances,
            fault: faults,
            mission,
            obstacles: airspace.obstacles.clone(),
            contact: (raw.contact.is_some() || !airspace.obstacles.is_empty())
                .then_some(airspace.contact),
            downwash: airspace.downwash,
            ranger: airspace.ranger.clone(),
            betaflight,
        };
        Ok(Self {
            file: cx.file.to_owned(),
            text,
            limits: *cx.limits,
            raw,
            resolved,
            simulation,
            initial: state,
            objects: built.objects,
            airspace,
            fleet: Vec::new(),
        })
    }
}

/// The file's table as raw sections: every key checked against the format
/// first, then each section read by serde, `[trajectory]` by its kind.
pub(crate) fn read(table: Table, cx: &Ctx<'_>) -> Result<RawScenario, ScenarioError> {
    crate::read::check_keys(&table, cx)?;
    let s: Sections = crate::read::value(Value::Table(table), "", None, cx)?;
    Ok(RawScenario {
        trajectory: trajectory::read(s.trajectory, cx)?,
        sim: s.sim,
        environment: s.environment,
        vehicle: s.vehicle.unwrap_or_default(),
        controller: s.controller,
        initial: s.initial,
        sensors: s.sensors,
        estimator: s.estimator,
        wind: s.wind,
        aero: s.aero,
        ground: s.ground,
        disturbance: s.disturbance,
        fault: s.fault,
        mission: s.mission,
        obstacles: s.obstacles,
        contact: s.contact,
        downwash: s.downwash,
        ranger: s.ranger,
        betaflight: s.betaflight,
    })
}

/// The one place the core's [`Simulation`] is built: everything was checked
/// before, each error at its key, so a refusal here is a check missing
/// there (reported at the scenario, not a panic).
#[allow(clippy::too_many_arguments)]
fn simulation(
    vehicle: quatcopter_core::vehicle::Vehicle,
    environment: CoreEnvironment,
    controller: ControllerChoice,
    trajectory: quatcopter_core::trajectory::Trajectory,
    clock: Clock,
    divergence_distance: f64,
    sensing: Option<Sensing>,
    cx: &Ctx<'_>,
) -> Result<Simulation, ScenarioError> {
    Simulation::new(
        vehicle,
        environment,
        controller,
        trajectory,
        clock,
        divergence_distance,
        sensing,
    )
    .map_err(|e| cx.param("", e))
}
