//! The autopilot's automatic flight: arming, the landed state, home,
//! take-off, landing, return to launch, missions and offboard setpoints —
//! the modes a MAVLink ground station or script asks for, flown (like the
//! modes of [`crate::autopilot`]) as trajectories of the core: minimum-jerk
//! [`Waypoints`] segments and held [`Trajectory::Setpoint`]s of every
//! [`Reference`] stage.
//!
//! - **Arming**: a disarmed vehicle's rotors get no voltage (the session
//!   multiplies the rotors' health by 0); arming spins them at idle
//!   ([`IDLE_THRUST`]) on the ground. Disarming in the air is refused unless
//!   forced.
//! - **On the ground**: the scenario has a ground, the vehicle is within
//!   [`GROUND_HEIGHT`] of it and slower than [`GROUND_SPEED`]. A landing is
//!   over once that has held [`LAND_DETECT_TIME`]; the vehicle then idles
//!   ([`Mode::Ground`]) and disarms after the `disarm_after_landing`
//!   setting.
//! - **Take-off**: straight up to the take-off height above home at up to
//!   `takeoff_speed`, then hold. **Land**: (fly over the landing point,
//!   then) straight down at up to `land_speed` to [`LANDING_DEPTH`] below
//!   the ground, so that once down the position loop asks for less than the
//!   weight and the vehicle stays pressed on it. **Return**: climb to
//!   `return_altitude` above home when lower (at up to `climb_speed`), fly
//!   over home at up to `cruise_speed`, land.
//! - **Missions**: each item in turn ([`MissionItem`]); from the ground the
//!   vehicle first climbs to the take-off height (PX4's implicit take-off).
//!   A waypoint is reached once its path has arrived and the vehicle is
//!   within its acceptance radius; it then holds `hold` s.
//! - **Offboard**: a [`Setpoint`] enters the cascade at its stage (a path
//!   point, a velocity, an attitude with a thrust, body rates with a
//!   thrust), refreshed each tick (a yaw rate turns the yaw), and lapses
//!   after `setpoint_timeout` simulated seconds without a new one: the
//!   vehicle then holds where it is (the failsafe).
//!
//! Paths take the longest of 1 s, `1.875 d / v` (a rest-to-rest
//! minimum-jerk segment of length `d` peaks at `1.875 d / T`) and
//! `1.875 |Δψ| / GO_TO_YAW_RATE`, as [`crate::Autopilot::go_to`].

use nalgebra::{UnitQuaternion, Vector3};
use quatcopter_core::sim::Run;
use quatcopter_core::trajectory::{
    AttitudePoint, PathPoint, RatesPoint, Reference, Trajectory, VelocityPoint, Waypoint, Waypoints,
};
use serde::{Deserialize, Serialize};

use crate::autopilot::{GO_TO_YAW_RATE, MIN_GO_TO_TIME, Mode, heading, unwrap_near};
use crate::command::{
    CommandError, MAX_DISTANCE, MAX_STICK_SPEED, MAX_TIMEOUT, MAX_YAW_RATE, check_range,
    check_vector,
};
use crate::mission::{self, MissionItem, MissionState, MissionView};
use crate::settings::FlightSettings;

/// Collective thrust of an armed vehicle idling on the ground, × m g.
pub const IDLE_THRUST: f64 = 0.05;
/// On the ground: at most this high above it, m.
pub const GROUND_HEIGHT: f64 = 0.01;
/// On the ground: slower than this, m/s.
pub const GROUND_SPEED: f64 = 0.25;
/// A landing is over once the vehicle has been on the ground this long, s.
pub const LAND_DETECT_TIME: f64 = 0.5;
/// A landing aims this far below the ground, m.
pub const LANDING_DEPTH: f64 = 0.1;
/// An offboard attitude or rates setpoint's thrust is at most this, × m g.
pub const MAX_SETPOINT_THRUST: f64 = 10.0;

/// Where the vehicle stands, as PX4's land detector reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LandedState {
    /// On the ground.
    OnGround,
    /// Climbing from the ground (a take-off, or a mission's first climb).
    TakingOff,
    /// Flying.
    InAir,
    /// Descending to land.
    Landing,
}

/// A phase of a landing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LandPhase {
    /// Flying over the landing point.
    Approach,
    /// Descending.
    Descend,
}

/// A phase of a return to launch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReturnPhase {
    /// Climbing to the return height.
    Climb,
    /// Flying over home.
    Cruise,
    /// Descending on home.
    Descend,
}

/// A phase of a mission item.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionPhase {
    /// Climbing from the ground before the item (an implicit take-off).
    Climb,
    /// On the way to the item's position.
    Fly,
    /// At the item, waiting (a waypoint's hold, a loiter, a delay).
    Wait,
    /// A landing item's approach or descent, or a return item's.
    Land(LandPhase),
    /// A return item's.
    Return(ReturnPhase),
}

/// An offboard setpoint: what the cascade flies, at its stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "stage", rename_all = "snake_case", deny_unknown_fields)]
pub enum Setpoint {
    /// A point to hold (eq. 9 from position on), with a velocity and
    /// acceleration fed forward.
    Position {
        /// m, inertial.
        position: [f64; 3],
        /// m/s, inertial (default 0).
        #[serde(default)]
        velocity: Option<[f64; 3]>,
        /// m/s², inertial (default 0).
        #[serde(default)]
        acceleration: Option<[f64; 3]>,
        /// rad (default: the yaw flown now).
        #[serde(default)]
        yaw: Option<f64>,
        /// rad/s: the yaw turns from `yaw` at this rate (default 0).
        #[serde(default)]
        yaw_rate: Option<f64>,
    },
    /// A velocity (eq. 9's velocity term).
    Velocity {
        /// m/s, inertial.
        velocity: [f64; 3],
        /// m/s², inertial (default 0).
        #[serde(default)]
        acceleration: Option<[f64; 3]>,
        /// rad (default: the yaw flown now).
        #[serde(default)]
        yaw: Option<f64>,
        /// rad/s (default 0).
        #[serde(default)]
        yaw_rate: Option<f64>,
    },
    /// An attitude (eq. 8 on) with a collective thrust.
    Attitude {
        /// `[qw, qx, qy, qz]`, body to inertial (normalised).
        attitude: [f64; 4],
        /// × m g.
        thrust: f64,
        /// Body rates fed forward, rad/s (default 0).
        #[serde(default)]
        rates: Option<[f64; 3]>,
    },
    /// Body rates (eq. 8 with `e = 0`) with a collective thrust.
    Rates {
        /// rad/s, body.
        rates: [f64; 3],
        /// × m g.
        thrust: f64,
    },
}

impl Setpoint {
    /// The stage's name.
    #[must_use]
    pub fn stage(&self) -> &'static str {
        match self {
            Self::Position { .. } => "position",
            Self::Velocity { .. } => "velocity",
            Self::Attitude { .. } => "attitude",
            Self::Rates { .. } => "rates",
        }
    }
}

/// A setpoint being flown, kept to turn its yaw each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Offboard {
    reference: Reference,
    yaw_rate: f64,
    start: f64,
}

impl Offboard {
    fn at(&self, t: f64) -> Reference {
        let dy = self.yaw_rate * (t - self.start);
        match self.reference {
            Reference::Path(mut p) => {
                p.yaw += dy;
                Reference::Path(p)
            }
            Reference::Velocity(mut v) => {
                v.yaw += dy;
                Reference::Velocity(v)
            }
            other => other,
        }
    }
}

/// What the vehicle sees of its automatic flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightView {
    /// Whether the rotors get voltage.
    pub armed: bool,
    /// Where it stands.
    pub landed: LandedState,
    /// Home, m, inertial: where it was armed on the ground (or started).
    pub home_i: [f64; 3],
    /// The mission.
    pub mission: MissionView,
    /// Offboard setpoints that lapsed (the vehicle then held), counted.
    pub setpoint_failsafes: u64,
    /// Whether the scenario has a ground (the plane z = 0).
    pub ground: bool,
    /// The collective thrust at full voltage, × m g.
    pub max_thrust_to_weight: f64,
    /// The collective thrust now, × m g.
    pub thrust_to_weight: f64,
    /// The settings.
    #[serde(skip)]
    pub settings: FlightSettings,
    /// The virtual sensors' latest readings, when the scenario has
    /// `[sensors]`.
    #[serde(skip)]
    pub readings: Option<quatcopter_core::sim::Readings>,
}

/// What [`update`] asks of the autopilot.
pub(crate) enum Next {
    /// Nothing.
    Stay,
    /// Fly this (a new mode).
    Go(Mode, Trajectory),
    /// Hold where the vehicle is.
    Hold,
    /// The same mode, a refreshed setpoint.
    Refresh(Trajectory),
}

/// The automatic flight's state.
#[derive(Debug, Clone)]
pub(crate) struct Flight {
    pub(crate) armed: bool,
    /// Set at arming on the ground; until then the run's start.
    home: Option<Vector3<f64>>,
    pub(crate) settings: FlightSettings,
    pub(crate) mission: MissionState,
    /// The mission's cruise speed (its change-speed items set it).
    cruise: f64,
    /// Since when the vehicle has been on the ground, s.
    ground_since: Option<f64>,
    /// When the last landing ended, s (for the disarm after landing).
    landed_at: Option<f64>,
    offboard: Option<Offboard>,
    failsafes: u64,
}

/// Whether the vehicle is on a ground now (not yet for how long).
fn touching(run: &Run) -> bool {
    let s = run.state();
    run.simulation().environment().ground().is_some()
        && s.position_i.z <= GROUND_HEIGHT
        && s.velocity_i.norm() < GROUND_SPEED
}

/// The yaw flown now (the reference's, else the heading unwrapped near it).
fn yaw_now(run: &Run) -> f64 {
    let h = heading(run.state());
    match run.reference().yaw() {
        Some(y) => unwrap_near(h, y),
        None => h,
    }
}

/// Where the vehicle is meant to be: the reference's position when it is
/// near (a phase after another starts where the last one ended, not where
/// the vehicle lags behind it), else the vehicle's.
fn here(run: &Run) -> Vector3<f64> {
    let p = run.state().position_i;
    match run.reference() {
        Reference::Path(r) if (r.position - p).norm() < 1.0 => r.position,
        _ => p,
    }
}

/// A minimum-jerk segment from the vehicle now to `to`, turning from the
/// yaw flown now to `yaw` (default: keep), at up to `speed`; and its
/// arrival time.
fn segment(
    run: &Run,
    to: Vector3<f64>,
    yaw: Option<f64>,
    speed: f64,
) -> Result<(Trajectory, f64, f64), CommandError> {
    let t0 = run.time();
    let from = here(run);
    let yaw0 = yaw_now(run);
    let yaw1 = yaw.map_or(yaw0, |y| unwrap_near(y, yaw0));
    let duration = MIN_GO_TO_TIME
        .max(1.875 * (to - from).norm() / speed)
        .max(1.875 * (yaw1 - yaw0).abs() / GO_TO_YAW_RATE);
    let path = Waypoints::new(vec![
        Waypoint {
            time: t0,
            position: from,
            yaw: yaw0,
        },
        Waypoint {
            time: t0 + duration,
            position: to,
            yaw: yaw1,
        },
    ])
    .map_err(|e| CommandError::new("flight", "position", e.reason))?;
    Ok((Trajectory::Waypoints(path), t0 + duration, yaw1))
}

fn arr(v: Vector3<f64>) -> [f64; 3] {
    v.into()
}

/// Holding where the vehicle is, at the yaw flown now.
fn hold_here(run: &Run) -> (Mode, Trajectory) {
    let p = run.state().position_i;
    let yaw = yaw_now(run);
    (
        Mode::Hold {
            position: arr(p),
            yaw,
        },
        Trajectory::Setpoint(Reference::Path(PathPoint::hold(p, yaw))),
    )
}

impl Flight {
    /// Armed, home at the run's start, the default settings, no mission.
    pub(crate) fn new() -> Self {
        let settings = FlightSettings::default();
        Self {
            armed: true,
            home: None,
            settings,
            mission: MissionState::default(),
            cruise: settings.cruise_speed,
            ground_since: None,
            landed_at: None,
            offboard: None,
            failsafes: 0,
        }
    }

    /// Home: where the vehicle was armed on the ground, else where the run
    /// started (on the ground below it when there is one; the first
    /// [`Flight::update`] keeps it).
    pub(crate) fn home(&self, run: &Run) -> Vector3<f64> {
        self.home.unwrap_or_else(|| {
            let mut home = run.state().position_i;
            if run.simulation().environment().ground().is_some() {
                home.z = 0.0;
            }
            home
        })
    }

    /// Whether the vehicle has been on the ground for [`LAND_DETECT_TIME`].
    pub(crate) fn landed(&self, run: &Run) -> bool {
        self.ground_since
            .is_some_and(|t| run.time() - t >= LAND_DETECT_TIME - 1e-9)
    }

    /// Idling (armed) or standing (disarmed) on the ground.
    pub(crate) fn ground(run: &Run) -> (Mode, Trajectory) {
        let yaw = heading(run.state());
        (
            Mode::Ground {
                position: arr(run.state().position_i),
                yaw,
            },
            Trajectory::Setpoint(Reference::Rates(RatesPoint {
                rates_b: Vector3::zeros(),
                thrust_to_weight: IDLE_THRUST,
            })),
        )
    }

    /// Arms (home moves here when on the ground).
    pub(crate) fn arm(&mut self, run: &Run) -> Result<Option<(Mode, Trajectory)>, CommandError> {
        if run.has_ended() {
            return Err(CommandError::refused(
                "arm",
                "the run has ended (see the status); reset to fly again",
            ));
        }
        if self.armed {
            return Ok(None);
        }
        self.armed = true;
        self.landed_at = None;
        if touching(run) {
            self.home = Some(run.state().position_i);
            return Ok(Some(Self::ground(run)));
        }
        Ok(None)
    }

    /// Disarms: refused in the air unless `force`.
    pub(crate) fn disarm(
        &mut self,
        run: &Run,
        force: bool,
    ) -> Result<Option<(Mode, Trajectory)>, CommandError> {
        if !self.armed {
            return Ok(None);
        }
        let on_ground = touching(run);
        if !on_ground && !force {
            let s = run.state();
            return Err(CommandError::refused(
                "disarm",
                format!(
                    "the vehicle is not landed (z = {:.2} m, speed {:.2} m/s): land first, or force",
                    s.position_i.z,
                    s.velocity_i.norm()
                ),
            ));
        }
        self.armed = false;
        self.offboard = None;
        Ok(on_ground.then(|| Self::ground(run)))
    }

    fn fly_check(&self, command: &str) -> Result<(), CommandError> {
        if self.armed {
            Ok(())
        } else {
            Err(CommandError::refused(
                command,
                "the vehicle is disarmed: arm it first",
            ))
        }
    }

    /// Climb to `altitude` m above home (default: the `takeoff_altitude`
    /// setting), straight up from here.
    pub(crate) fn takeoff(
        &mut self,
        run: &Run,
        altitude: Option<f64>,
    ) -> Result<(Mode, Trajectory), CommandError> {
        const C: &str = "takeoff";
        self.fly_check(C)?;
        let h = match altitude {
            Some(h) => check_range(C, "altitude", h, 0.0, MAX_DISTANCE)?,
            None => self.settings.takeoff_altitude,
        };
        if h <= 0.0 {
            return Err(CommandError::new(
                C,
                "altitude",
                format!("must be above home (> 0 m), got {h}"),
            ));
        }
        let p = here(run);
        let target = Vector3::new(p.x, p.y, self.home(run).z + h);
        let (trajectory, arrival, yaw) = segment(run, target, None, self.settings.takeoff_speed)?;
        Ok((
            Mode::Takeoff {
                target: arr(target),
                yaw,
                arrival,
            },
            trajectory,
        ))
    }

    /// The descent from here to the ground below.
    fn descend(&self, run: &Run) -> Result<(Trajectory, f64), CommandError> {
        let p = here(run);
        let bottom = if run.simulation().environment().ground().is_some() {
            -LANDING_DEPTH
        } else {
            0.0
        };
        let (t, arrival, _) = segment(
            run,
            Vector3::new(p.x, p.y, bottom),
            None,
            self.settings.land_speed,
        )?;
        Ok((t, arrival))
    }

    /// Land at `at` (x, y; default: here).
    pub(crate) fn land(
        &mut self,
        run: &Run,
        at: Option<[f64; 2]>,
    ) -> Result<(Mode, Trajectory), CommandError> {
        const C: &str = "land";
        self.fly_check(C)?;
        if self.landed(run) {
            return Ok(Self::ground(run));
        }
        let p = here(run);
        match at {
            Some([x, y]) => {
                check_vector(C, "position", [x, y, 0.0], MAX_DISTANCE)?;
                let (t, until, _) = segment(
                    run,
                    Vector3::new(x, y, p.z),
                    None,
                    self.settings.cruise_speed,
                )?;
                Ok((
                    Mode::Land {
                        target: [x, y],
                        phase: LandPhase::Approach,
                        until,
                    },
                    t,
                ))
            }
            None => {
                let (t, until) = self.descend(run)?;
                Ok((
                    Mode::Land {
                        target: [p.x, p.y],
                        phase: LandPhase::Descend,
                        until,
                    },
                    t,
                ))
            }
        }
    }

    /// Return home: climb, cruise, land.
    pub(crate) fn return_to_launch(
        &mut self,
        run: &Run,
    ) -> Result<(Mode, Trajectory), CommandError> {
        const C: &str = "return_to_launch";
        self.fly_check(C)?;
        if self.landed(run) {
            return Err(CommandError::refused(C, "the vehicle is landed"));
        }
        let (phase, (t, until, _)) = self.return_step(run, ReturnPhase::Climb)?;
        Ok((Mode::Return { phase, until }, t))
    }

    /// The first step of a return from `phase` on: the phase and its path.
    fn return_step(
        &self,
        run: &Run,
        phase: ReturnPhase,
    ) -> Result<(ReturnPhase, (Trajectory, f64, f64)), CommandError> {
        let p = here(run);
        let home = self.home(run);
        let top = home.z + self.settings.return_altitude;
        let over_home = Vector3::new(home.x, home.y, p.z);
        if phase == ReturnPhase::Climb && p.z < top - 0.05 {
            let s = segment(
                run,
                Vector3::new(p.x, p.y, top),
                None,
                self.settings.climb_speed,
            )?;
            return Ok((ReturnPhase::Climb, s));
        }
        if phase != ReturnPhase::Descend && (p - over_home).xy().norm() > 0.05 {
            let s = segment(run, over_home, None, self.settings.cruise_speed)?;
            return Ok((ReturnPhase::Cruise, s));
        }
        let (t, until) = self.descend(run)?;
        Ok((ReturnPhase::Descend, (t, until, 0.0)))
    }

    /// Replaces the mission (it starts again from its first item).
    pub(crate) fn set_mission(
        &mut self,
        run: &Run,
        items: Vec<MissionItem>,
    ) -> Result<(), CommandError> {
        mission::check(&items, run.simulation().environment().ground().is_some())?;
        self.mission.items = items;
        self.mission.current = 0;
        self.mission.finished = false;
        Ok(())
    }

    /// Sets the item flown next (or now, when `flying`).
    pub(crate) fn set_current(&mut self, index: usize) -> Result<(), CommandError> {
        let n = self.mission.items.len();
        if index >= n.max(1) {
            return Err(CommandError::new(
                "set_mission_current",
                "index",
                format!("must be below the mission's {n} items, got {index}"),
            ));
        }
        self.mission.current = index;
        self.mission.finished = false;
        Ok(())
    }

    /// Fly the mission from its current item (from the first when it has
    /// finished).
    pub(crate) fn start_mission(&mut self, run: &Run) -> Result<(Mode, Trajectory), CommandError> {
        const C: &str = "start_mission";
        self.fly_check(C)?;
        if self.mission.items.is_empty() {
            return Err(CommandError::refused(
                C,
                "there is no mission: upload one first",
            ));
        }
        if self.mission.finished || self.mission.current >= self.mission.items.len() {
            self.mission.current = 0;
            self.mission.finished = false;
        }
        self.cruise = self.settings.cruise_speed;
        let current = self.mission.current;
        if touching(run) && !matches!(self.mission.items[current], MissionItem::Takeoff { .. }) {
            let p = run.state().position_i;
            let target = Vector3::new(p.x, p.y, self.home(run).z + self.settings.takeoff_altitude);
            let (t, until, _) = segment(run, target, None, self.settings.takeoff_speed)?;
            return Ok((
                Mode::Mission {
                    current,
                    phase: MissionPhase::Climb,
                    until,
                },
                t,
            ));
        }
        match self.enter_item(run, current)? {
            Next::Go(m, t) => Ok((m, t)),
            // Only change-speed items: nothing to fly.
            _ => Ok(hold_here(run)),
        }
    }

    /// Starts item `i` (the mission's current).
    fn enter_item(&mut self, run: &Run, i: usize) -> Result<Next, CommandError> {
        self.mission.current = i;
        let Some(item) = self.mission.items.get(i).copied() else {
            return Ok(Next::Hold);
        };
        let mode = |phase, until| Mode::Mission {
            current: i,
            phase,
            until,
        };
        let p = here(run);
        let now = run.time();
        Ok(match item {
            MissionItem::Takeoff { altitude, yaw } => {
                let (t, until, _) = segment(
                    run,
                    Vector3::new(p.x, p.y, altitude),
                    yaw,
                    self.settings.takeoff_speed,
                )?;
                Next::Go(mode(MissionPhase::Fly, until), t)
            }
            MissionItem::Waypoint { position, yaw, .. } => {
                let (t, until, _) = segment(run, position.into(), yaw, self.cruise)?;
                Next::Go(mode(MissionPhase::Fly, until), t)
            }
            MissionItem::LoiterTime { position, yaw, .. } => {
                let to = position.map_or(p, Vector3::from);
                let (t, until, _) = segment(run, to, yaw, self.cruise)?;
                Next::Go(mode(MissionPhase::Fly, until), t)
            }
            MissionItem::Land { position, yaw } => {
                let [x, y] = position.unwrap_or([p.x, p.y]);
                let (t, until, _) = segment(run, Vector3::new(x, y, p.z), yaw, self.cruise)?;
                Next::Go(mode(MissionPhase::Land(LandPhase::Approach), until), t)
            }
            MissionItem::ReturnToLaunch => {
                let (phase, (t, until, _)) = self.return_step(run, ReturnPhase::Climb)?;
                Next::Go(mode(MissionPhase::Return(phase), until), t)
            }
            MissionItem::ChangeSpeed { speed } => {
                self.cruise = speed;
                self.mission.reach(i);
                return self.enter_item(run, i + 1);
            }
            MissionItem::Delay { time } => {
                let yaw = yaw_now(run);
                Next::Go(
                    mode(MissionPhase::Wait, now + time),
                    Trajectory::Setpoint(Reference::Path(PathPoint::hold(p, yaw))),
                )
            }
        })
    }

    /// Fly `setpoint` until `timeout` s (default: the `setpoint_timeout`
    /// setting) pass without another.
    pub(crate) fn setpoint(
        &mut self,
        run: &Run,
        setpoint: Setpoint,
        timeout: Option<f64>,
    ) -> Result<(Mode, Trajectory), CommandError> {
        const C: &str = "setpoint";
        self.fly_check(C)?;
        let timeout = match timeout {
            Some(t) => {
                if !(t.is_finite() && t > 0.0 && t <= MAX_TIMEOUT) {
                    return Err(CommandError::new(
                        C,
                        "timeout",
                        format!("must be a number in (0, {MAX_TIMEOUT}] s, got {t}"),
                    ));
                }
                t
            }
            None => self.settings.setpoint_timeout,
        };
        let yaw_of = |yaw: Option<f64>| -> Result<f64, CommandError> {
            match yaw {
                Some(y) => check_range(C, "yaw", y, -1e3, 1e3),
                // A stream of setpoints keeps its yaw going without a jump.
                None => Ok(self
                    .offboard
                    .and_then(|o| o.at(run.time()).yaw())
                    .unwrap_or_else(|| yaw_now(run))),
            }
        };
        let rate = |r: Option<f64>| -> Result<f64, CommandError> {
            r.map_or(Ok(0.0), |r| {
                check_range(C, "yaw_rate", r, -MAX_YAW_RATE, MAX_YAW_RATE)
            })
        };
        let vector = |field: &str, v: Option<[f64; 3]>, limit: f64| {
            v.map_or(Ok(Vector3::zeros()), |v| check_vector(C, field, v, limit))
        };
        let thrust = |t: f64| check_range(C, "thrust", t, 0.0, MAX_SETPOINT_THRUST);
        let (reference, yaw_rate) = match setpoint {
            Setpoint::Position {
                position,
                velocity,
                acceleration,
                yaw,
                yaw_rate,
            } => {
                let position = check_vector(C, "position", position, MAX_DISTANCE)?;
                if run.simulation().environment().ground().is_some() && position.z < 0.0 {
                    return Err(CommandError::new(
                        C,
                        "position[2]",
                        format!("is below the ground (z = 0): got {}", position.z),
                    ));
                }
                (
                    Reference::Path(PathPoint {
                        position,
                        velocity: vector("velocity", velocity, MAX_STICK_SPEED)?,
                        acceleration: vector("acceleration", acceleration, 100.0)?,
                        yaw: yaw_of(yaw)?,
                    }),
                    rate(yaw_rate)?,
                )
            }
            Setpoint::Velocity {
                velocity,
                acceleration,
                yaw,
                yaw_rate,
            } => (
                Reference::Velocity(VelocityPoint {
                    velocity: check_vector(C, "velocity", velocity, MAX_STICK_SPEED)?,
                    acceleration: vector("acceleration", acceleration, 100.0)?,
                    yaw: yaw_of(yaw)?,
                }),
                rate(yaw_rate)?,
            ),
            Setpoint::Attitude {
                attitude,
                thrust: t,
                rates,
            } => {
                let q =
                    nalgebra::Quaternion::new(attitude[0], attitude[1], attitude[2], attitude[3]);
                let n = q.norm();
                if !(n.is_finite() && (0.5..=2.0).contains(&n)) {
                    return Err(CommandError::new(
                        C,
                        "attitude",
                        format!("must be a unit quaternion [qw, qx, qy, qz], got {attitude:?}"),
                    ));
                }
                let attitude = UnitQuaternion::from_quaternion(q);
                (
                    Reference::Attitude(AttitudePoint {
                        attitude,
                        rates_b: vector("rates", rates, MAX_YAW_RATE * 4.0)?,
                        thrust_to_weight: thrust(t)?,
                        euler: quatcopter_core::math::EulerZyx::from_quaternion(&attitude),
                    }),
                    0.0,
                )
            }
            Setpoint::Rates { rates, thrust: t } => (
                Reference::Rates(RatesPoint {
                    rates_b: check_vector(C, "rates", rates, MAX_YAW_RATE * 4.0)?,
                    thrust_to_weight: thrust(t)?,
                }),
                0.0,
            ),
        };
        let now = run.time();
        let o = Offboard {
            reference,
            yaw_rate,
            start: now,
        };
        self.offboard = Some(o);
        Ok((
            Mode::Offboard {
                stage: setpoint.stage(),
                until: now + timeout,
            },
            Trajectory::Setpoint(o.at(now)),
        ))
    }

    /// Where the vehicle stands in `mode`.
    pub(crate) fn landed_state(&self, mode: &Mode) -> LandedState {
        match mode {
            Mode::Ground { .. } => LandedState::OnGround,
            Mode::Takeoff { .. }
            | Mode::Mission {
                phase: MissionPhase::Climb,
                ..
            } => LandedState::TakingOff,
            Mode::Land {
                phase: LandPhase::Descend,
                ..
            }
            | Mode::Return {
                phase: ReturnPhase::Descend,
                ..
            }
            | Mode::Mission {
                phase:
                    MissionPhase::Land(LandPhase::Descend) | MissionPhase::Return(ReturnPhase::Descend),
                ..
            } => LandedState::Landing,
            Mode::Mission {
                current,
                phase: MissionPhase::Fly,
                ..
            } if matches!(
                self.mission.items.get(*current),
                Some(MissionItem::Takeoff { .. })
            ) =>
            {
                LandedState::TakingOff
            }
            _ if self.ground_since.is_some() => LandedState::OnGround,
            _ => LandedState::InAir,
        }
    }

    /// The view for snapshots.
    pub(crate) fn view(&self, run: &Run, mode: &Mode) -> FlightView {
        let vehicle = &run.simulation().vehicle();
        let weight = vehicle.mass() * run.simulation().environment().gravity();
        let rotors = vehicle.rotors();
        let max = 4.0 * rotors.thrust_coefficient() * vehicle.motor().max_speed().powi(2);
        let now = rotors.wrench(&run.state().rotor_speeds).thrust;
        FlightView {
            armed: self.armed,
            landed: self.landed_state(mode),
            home_i: arr(self.home(run)),
            mission: self.mission.view(),
            setpoint_failsafes: self.failsafes,
            ground: run.simulation().environment().ground().is_some(),
            max_thrust_to_weight: max / weight,
            thrust_to_weight: now / weight,
            settings: self.settings,
            readings: run.sensing().map(|s| *s.readings()),
        }
    }

    /// Before each tick: the landed timer, and what `mode` does next.
    pub(crate) fn update(&mut self, run: &Run, mode: &Mode) -> Next {
        let t = run.time();
        if self.home.is_none() {
            self.home = Some(self.home(run));
        }
        if !matches!(mode, Mode::Offboard { .. }) {
            self.offboard = None;
        }
        if touching(run) {
            self.ground_since.get_or_insert(t);
        } else {
            self.ground_since = None;
        }
        let landed = self.landed(run);
        let step = match *mode {
            Mode::Ground { .. } => {
                if self.armed
                    && self.settings.disarm_after_landing > 0.0
                    && self
                        .landed_at
                        .is_some_and(|l| t - l >= self.settings.disarm_after_landing)
                {
                    self.armed = false;
                    self.landed_at = None;
                }
                Ok(Next::Stay)
            }
            Mode::Takeoff {
                target,
                yaw,
                arrival,
            } if t >= arrival => Ok(Next::Go(
                Mode::Hold {
                    position: target,
                    yaw,
                },
                Trajectory::Setpoint(Reference::Path(PathPoint::hold(target.into(), yaw))),
            )),
            Mode::Land {
                target,
                phase,
                until,
            } => self.land_step(run, phase, until, landed, |p, u| Mode::Land {
                target,
                phase: p,
                until: u,
            }),
            Mode::Return { phase, until } => {
                self.return_update(run, phase, until, landed, |p, u| Mode::Return {
                    phase: p,
                    until: u,
                })
            }
            Mode::Mission {
                current,
                phase,
                until,
            } => self.mission_update(run, current, phase, until, landed),
            Mode::Offboard { until, .. } => {
                if t >= until {
                    self.offboard = None;
                    self.failsafes += 1;
                    Ok(Next::Hold)
                } else {
                    Ok(self
                        .offboard
                        .map_or(Next::Stay, |o| Next::Refresh(Trajectory::Setpoint(o.at(t)))))
                }
            }
            _ => Ok(Next::Stay),
        };
        // A path that cannot be built (never for finite states) holds.
        step.unwrap_or(Next::Hold)
    }

    /// A landing's next step: approach done → descend; landed → ground.
    fn land_step(
        &mut self,
        run: &Run,
        phase: LandPhase,
        until: f64,
        landed: bool,
        mode: impl Fn(LandPhase, f64) -> Mode,
    ) -> Result<Next, CommandError> {
        match phase {
            LandPhase::Approach if run.time() >= until => {
                let (t, until) = self.descend(run)?;
                Ok(Next::Go(mode(LandPhase::Descend, until), t))
            }
            LandPhase::Descend if landed => {
                self.landed_at = Some(run.time());
                let (m, t) = Self::ground(run);
                Ok(Next::Go(m, t))
            }
            _ => Ok(Next::Stay),
        }
    }

    fn return_update(
        &mut self,
        run: &Run,
        phase: ReturnPhase,
        until: f64,
        landed: bool,
        mode: impl Fn(ReturnPhase, f64) -> Mode,
    ) -> Result<Next, CommandError> {
        match phase {
            ReturnPhase::Descend => {
                self.land_step(run, LandPhase::Descend, until, landed, |_, u| {
                    mode(ReturnPhase::Descend, u)
                })
            }
            _ if run.time() >= until => {
                let next = match phase {
                    ReturnPhase::Climb => ReturnPhase::Cruise,
                    _ => ReturnPhase::Descend,
                };
                let (p, (t, until, _)) = self.return_step(run, next)?;
                Ok(Next::Go(mode(p, until), t))
            }
            _ => Ok(Next::Stay),
        }
    }

    fn mission_update(
        &mut self,
        run: &Run,
        current: usize,
        phase: MissionPhase,
        until: f64,
        landed: bool,
    ) -> Result<Next, CommandError> {
        let t = run.time();
        let Some(item) = self.mission.items.get(current).copied() else {
            return Ok(Next::Hold);
        };
        let mode = |phase, until| Mode::Mission {
            current,
            phase,
            until,
        };
        let p = run.state().position_i;
        // The item's target and acceptance radius, for those that fly to one.
        let target = |item: MissionItem| -> Option<(Vector3<f64>, f64)> {
            match item {
                MissionItem::Takeoff { altitude, .. } => {
                    Some((Vector3::new(p.x, p.y, altitude), 0.5))
                }
                MissionItem::Waypoint {
                    position,
                    acceptance_radius,
                    ..
                } => Some((
                    position.into(),
                    acceptance_radius.unwrap_or(self.settings.acceptance_radius),
                )),
                _ => None,
            }
        };
        match phase {
            MissionPhase::Climb if t >= until => self.enter_item(run, current),
            MissionPhase::Fly if t >= until => {
                let arrived = match target(item) {
                    Some((to, radius)) => {
                        let d = match item {
                            MissionItem::Takeoff { .. } => (p.z - to.z).abs(),
                            _ => (p - to).norm(),
                        };
                        d <= radius
                    }
                    None => true,
                };
                if !arrived {
                    return Ok(Next::Stay);
                }
                self.mission.reach(current);
                let wait = match item {
                    MissionItem::Waypoint { hold, .. } => hold,
                    MissionItem::LoiterTime { time, .. } => time,
                    _ => 0.0,
                };
                if wait > 0.0 {
                    Ok(Next::Go(
                        mode(MissionPhase::Wait, t + wait),
                        run.simulation().trajectory().clone(),
                    ))
                } else {
                    self.next_item(run, current)
                }
            }
            MissionPhase::Wait if t >= until => {
                if let MissionItem::Delay { .. } = item {
                    self.mission.reach(current);
                }
                self.next_item(run, current)
            }
            MissionPhase::Land(lp) => {
                match self.land_step(run, lp, until, landed, |p, u| {
                    mode(MissionPhase::Land(p), u)
                })? {
                    Next::Go(Mode::Ground { .. }, _) => {
                        self.mission.reach(current);
                        self.after_landing(run, current)
                    }
                    other => Ok(other),
                }
            }
            MissionPhase::Return(rp) => {
                match self.return_update(run, rp, until, landed, |p, u| {
                    mode(MissionPhase::Return(p), u)
                })? {
                    Next::Go(Mode::Ground { .. }, _) => {
                        self.mission.reach(current);
                        self.after_landing(run, current)
                    }
                    other => Ok(other),
                }
            }
            _ => Ok(Next::Stay),
        }
    }

    /// After item `i`: the next one, or the end (hold, or idle when landed).
    fn next_item(&mut self, run: &Run, i: usize) -> Result<Next, CommandError> {
        if i + 1 < self.mission.items.len() {
            self.enter_item(run, i + 1)
        } else {
            Ok(Next::Hold)
        }
    }

    /// A mission's landing is over: go on when items are left, else idle.
    fn after_landing(&mut self, run: &Run, i: usize) -> Result<Next, CommandError> {
        if i + 1 < self.mission.items.len() {
            self.landed_at = None;
            self.enter_item(run, i + 1)
        } else {
            let (m, t) = Self::ground(run);
            Ok(Next::Go(m, t))
        }
    }
}
