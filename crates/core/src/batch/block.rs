//! [`LANES`] vehicles side by side: a block's flight and what flies it.
//!
//! A [`Block`] is the one-vehicle flight of `sim/flight.rs` over the lane
//! type [`V`]: each vehicle's state, parameters and statistics in one lane
//! of every number, its wind, disturbances, sensors and trajectory kept per
//! lane. Building a block derives each vehicle's parameters as
//! `Simulation::new` does and packs them ([`Lanes`]); reading a vehicle back
//! unpacks its lane. The controllers that fly a block ([`Pilot`]s) only
//! gather each lane's reference into the lanes and call the cascade's law.

use core::marker::PhantomData;

use nalgebra::{Vector2, Vector3, Vector4};

use super::spec::VehicleSpec;
use crate::control::{Cascade, CascadeLaw};
use crate::dynamics::{Exogenous, Plant, State};
use crate::environment::wind::Wind;
use crate::math::lanes::{LANES, Lanes, M, V};
use crate::math::real::{Mask, PerLane, Real};
use crate::math::vector::{norm, up_component};
use crate::sim::flight::{
    Book, Everything, Flight, Pilot, Setup, Steering, given_steering, outputs_finite, seconds,
};
use crate::sim::{Outcome, SensingRun, Status};
use crate::trajectory::{Circle, Reference, Target, Trajectory, Yaw};

/// [`LANES`] vehicles (the lanes past the last vehicle repeat it and are
/// never read back).
#[derive(Debug, Clone)]
pub(crate) struct Block {
    pub flight: Flight<V>,
    pub setup: Setup<V>,
    pub law: CascadeLaw<V>,
    /// The circles (the lanes `circling` fly one), sampled over the lanes.
    pub circle: Circle<V>,
    pub circling: M,
    /// Each lane's own.
    pub specs: [VehicleSpec; LANES],
    /// The step, s (the failures are scheduled in its ticks).
    pub dt: f64,
}

impl Block {
    /// A block of `specs` (1 to [`LANES`] of them), stepped at `dt` (s).
    pub(crate) fn new(specs: &[VehicleSpec], dt: f64) -> Self {
        debug_assert!(!specs.is_empty() && specs.len() <= LANES);
        let specs: [VehicleSpec; LANES] =
            core::array::from_fn(|i| specs[i.min(specs.len() - 1)].clone());
        let environments = specs.each_ref().map(VehicleSpec::seeded_environment);
        let setups: [Setup<f64>; LANES] = core::array::from_fn(|i| {
            let (s, env) = (&specs[i], &environments[i]);
            let ground = env.ground();
            Setup {
                plant: Plant::new(&s.vehicle, env),
                ground: ground.copied().unwrap_or_default(),
                ground_on: ground.is_some(),
                divergence: s.divergence_distance,
            }
        });
        let laws: [CascadeLaw<f64>; LANES] = core::array::from_fn(|i| {
            *Cascade::new(specs[i].controller, &specs[i].vehicle, &environments[i]).law()
        });
        let filler =
            Circle::new(Vector2::zeros(), 1.0, 0.0, 1.0, Yaw::Follow).expect("a valid circle");
        let circles: [Circle<f64>; LANES] = core::array::from_fn(|i| match &specs[i].trajectory {
            Trajectory::Circle(c) => *c,
            _ => filler,
        });
        let circling = M::of(core::array::from_fn(|i| {
            matches!(specs[i].trajectory, Trajectory::Circle(_))
        }));
        let initial: [State; LANES] = core::array::from_fn(|i| specs[i].initial);
        let books = core::array::from_fn(|i| book(&specs[i], &environments[i], 0, dt));
        let sensing = specs.iter().any(|s| s.sensing.is_some()).then(|| {
            let lanes = core::array::from_fn(|i| sensing_lane(&specs[i], &initial[i], dt));
            let filler = lanes
                .iter()
                .flatten()
                .map(|(_, e, _)| e.clone())
                .next()
                .expect("some lane senses");
            SensingRun::pack(lanes, &filler)
        });
        let setup: Setup<V> = Lanes::pack(setups.each_ref());
        let mut flight = Flight::new(Lanes::pack(initial.each_ref()), books, sensing);
        flight.refresh();
        Self {
            flight,
            setup,
            law: Lanes::pack(laws.each_ref()),
            circle: Lanes::pack(circles.each_ref()),
            circling,
            specs,
            dt,
        }
    }

    /// Puts lane `i` at `state` at tick `tick`, flying, its statistics
    /// cleared, its wind and sensors started again from its seed.
    pub(crate) fn reset_lane(&mut self, i: usize, state: &State, tick: u64) {
        let spec = &self.specs[i];
        let f = &mut self.flight;
        f.state.place(i, state);
        f.voltages.place(i, &Vector4::zeros());
        f.running.place(i, &Vector4::repeat(1.0));
        f.effectiveness.place(i, &Vector4::repeat(1.0));
        f.wind_i.place(i, &Vector3::zeros());
        Lanes::repack(&mut f.acc, i, &crate::sim::Accumulator::new());
        f.books[i] = book(spec, &spec.seeded_environment(), tick, self.dt);
        f.refresh();
        if let Some(s) = &mut f.sensing {
            s.reset_lane(i, sensing_lane(spec, state, self.dt));
        }
    }

    /// Lane `i`'s state.
    pub(crate) fn state(&self, i: usize) -> State {
        self.flight.state.pick(i)
    }

    /// Lane `i`'s status.
    pub(crate) fn status(&self, i: usize) -> Status {
        self.flight.books[i].status
    }

    /// What `Simulation::run` reports for lane `i`'s flight so far: lane `i`
    /// as one vehicle's flight, its current tick flown as that run's last
    /// (the sensors, the controller on the trajectory, the checks, the
    /// statistics; the state is not advanced), then its summary.
    pub(crate) fn outcome(&self, i: usize, dt: f64) -> Outcome {
        let f = &self.flight;
        let mut book = f.books[i].clone();
        book.end = Some(book.tick);
        let setup: Setup<f64> = Lanes::unpack(&self.setup, i);
        let mut one = Flight::<f64>::new(f.state.pick(i), [book], None);
        one.voltages = f.voltages.pick(i);
        one.health = f.health.pick(i);
        one.running = f.running.pick(i);
        one.effectiveness = f.effectiveness.pick(i);
        one.refresh();
        one.supply = f.supply.map(|s| s.pick(i));
        one.acc = Lanes::unpack(&f.acc, i);
        one.sensing = f.sensing.as_ref().and_then(|s| s.unpack(i));
        let mut pilot = Along {
            law: &Lanes::unpack(&self.law, i),
            trajectory: &self.specs[i].trajectory,
        };
        one.tick::<Everything>(&setup, dt, &mut pilot);
        let state = one.state;
        let tick = one.books[0].tick;
        let mut summary = one.acc.finish(
            tick,
            seconds(tick, dt),
            up_component(&state.attitude_ib),
            norm(&state.velocity_i),
        );
        summary.estimation = one.sensing.as_ref().map(SensingRun::summary);
        summary.battery = one.books[0]
            .battery
            .as_ref()
            .map(|(b, s)| crate::sim::BatterySummary::new(b, s, seconds(tick, dt)));
        Outcome {
            status: one.books[0].status,
            summary,
            final_state: state,
        }
    }
}

/// Lane bookkeeping of `spec` at tick `tick`.
fn book(
    spec: &VehicleSpec,
    environment: &crate::environment::Environment,
    tick: u64,
    dt: f64,
) -> Book {
    let mut b = Book::new(
        None,
        spec.control_every,
        environment.wind().map(Wind::new),
        environment.disturbances().to_vec(),
    );
    b.tick = tick;
    b.faults = crate::sim::faults::FaultSchedule::new(&spec.faults, dt);
    b.battery = spec
        .vehicle
        .battery()
        .map(|p| (*p, crate::vehicle::BatteryState::new(p)));
    b
}

/// Lane sensing of `spec` from `state`, when it has sensors (its sensor
/// failures scheduled in ticks of `dt`).
fn sensing_lane(
    spec: &VehicleSpec,
    state: &State,
    dt: f64,
) -> Option<(
    crate::sim::sensing::SensorLane,
    crate::estimation::Ekf,
    State,
)> {
    let gravity = spec.environment.gravity();
    spec.seeded_sensing().map(|s| {
        let s = s.with_outages(crate::sim::faults::Outage::of(&spec.faults, dt));
        let (lane, ekf) = s.lane(state, gravity);
        (lane, ekf, *state)
    })
}

/// The cascade on one vehicle's trajectory (a block lane read back as one
/// vehicle).
struct Along<'a> {
    law: &'a CascadeLaw<f64>,
    trajectory: &'a Trajectory,
}

impl Pilot<f64> for Along<'_> {
    fn steer(&mut self, _: bool, t: f64, sensed: &State, flight: &Flight<f64>) -> Steering<f64> {
        let target = Target::from(&self.trajectory.reference(t));
        steer_cascade(self.law, &target, sensed, flight.supply)
    }
}

/// The cascade's law on `target` from `sensed`, as a flight's steering.
#[inline(always)]
fn steer_cascade<T: Real>(
    law: &CascadeLaw<T>,
    target: &Target<T>,
    sensed: &State<T>,
    supply: Option<T>,
) -> Steering<T> {
    let o = law.compute(target, sensed, supply);
    Steering {
        voltages: o.voltages,
        saturated: o.saturated,
        finite: outputs_finite(o.tilt.thrust, &o.torque_d, &o.rotor_speeds_d, &o.voltages),
        position_d: target.point.position,
        tracked: target.path,
        bounded: true,
    }
}

/// What flies a block's vehicles at a step.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Command<'a> {
    /// The cascade on each vehicle's trajectory: circles sampled over the
    /// lanes, every other trajectory lane by lane (the `f64` code, so the
    /// same bits).
    Trajectories,
    /// The cascade on references given for this step, one per vehicle of
    /// the batch (in its order).
    References(&'a [Reference]),
    /// The motor voltages given for this step, one per vehicle of the
    /// batch, applied at every tick.
    Voltages(&'a [Vector4<f64>]),
}

impl<'a> Command<'a> {
    /// The given values of block `k`'s lanes (the lanes past the last
    /// vehicle repeat it).
    #[inline(always)]
    fn lanes<X>(given: &'a [X], k: usize) -> [&'a X; LANES] {
        core::array::from_fn(|i| &given[(k * LANES + i).min(given.len() - 1)])
    }
}

/// Where a CPU build of the batch's step (`kernel.rs`) runs the sensors
/// and the estimator.
///
/// The arguments of [`SensingRun::update_in`] are spelled out here, in
/// [`Pilot::sense`] and in each build rather than gathered in a struct: as
/// function parameters the references keep their no-alias information, and
/// behind a struct the AVX2 sensing ran 1.4× the instructions (callgrind,
/// a 16-run turbulent sweep: 3.98 G against 3.52 G in all).
pub(crate) trait Build {
    /// [`SensingRun::update_in`] in a function of this build.
    #[allow(clippy::too_many_arguments)]
    fn sense(
        sensing: &mut SensingRun<V>,
        lanes: M,
        ticks: &[u64],
        state: &State<V>,
        effectiveness: Option<&Vector4<V>>,
        plant: &Plant<V>,
        exogenous: Option<(&Exogenous<V>, M)>,
    );
}

/// The pilot of block `k` of a batch in the CPU build `B`: its cascade, or
/// its voltages, on `command`. One pilot for every command, so each build
/// holds one copy of the flight, not one per command.
struct Commanded<'a, B> {
    law: &'a CascadeLaw<V>,
    circle: &'a Circle<V>,
    circling: M,
    specs: &'a [VehicleSpec; LANES],
    command: Command<'a>,
    k: usize,
    build: PhantomData<B>,
}

impl<B: Build> Pilot<V> for Commanded<'_, B> {
    #[inline(always)]
    fn sense(
        &mut self,
        sensing: &mut SensingRun<V>,
        lanes: M,
        ticks: &[u64],
        state: &State<V>,
        effectiveness: Option<&Vector4<V>>,
        plant: &Plant<V>,
        exogenous: Option<(&Exogenous<V>, M)>,
    ) {
        B::sense(
            sensing,
            lanes,
            ticks,
            state,
            effectiveness,
            plant,
            exogenous,
        );
    }

    #[inline(always)]
    fn every_tick(&self) -> bool {
        matches!(self.command, Command::Voltages(_))
    }

    #[inline(always)]
    fn steer(&mut self, lanes: M, t: V, sensed: &State<V>, flight: &Flight<V>) -> Steering<V> {
        let target = match self.command {
            Command::Trajectories => {
                let mut target = circle_target(Some((self.circle, self.circling)), t);
                for i in 0..LANES {
                    if lanes.lane(i) && !self.circling.lane(i) {
                        let r = self.specs[i].trajectory.reference(t.0[i]);
                        Lanes::repack(&mut target, i, &Target::from(&r));
                    }
                }
                target
            }
            Command::References(given) => {
                let references = Command::lanes(given, self.k);
                let mut target = circle_target(None, t);
                for (i, r) in references.iter().enumerate() {
                    if lanes.lane(i) {
                        Lanes::repack(&mut target, i, &Target::from(*r));
                    }
                }
                target
            }
            Command::Voltages(given) => return voltage_steering(Command::lanes(given, self.k)),
        };
        steer_cascade(self.law, &target, sensed, flight.supply)
    }
}

/// The lanes' circles at `t` (the other lanes are filled in after).
#[inline(always)]
fn circle_target(circles: Option<(&Circle<V>, M)>, t: V) -> Target<V> {
    let zero = V::splat(0.0);
    let circling = circles.map_or(M::splat(false), |(_, m)| m);
    let point = if let Some((circle, m)) = circles
        && m.any()
    {
        circle.sample(t)
    } else {
        crate::trajectory::PathPoint {
            position: Vector3::new(zero, zero, zero),
            velocity: Vector3::new(zero, zero, zero),
            acceleration: Vector3::new(zero, zero, zero),
            yaw: zero,
        }
    };
    Target {
        path: circling,
        velocity_only: M::splat(false),
        attitude: M::splat(false),
        rates: M::splat(false),
        point,
        attitude_d: nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
            V::splat(1.0),
            zero,
            zero,
            zero,
        )),
        rates_d: Vector3::new(zero, zero, zero),
        thrust_to_weight: zero,
    }
}

/// The steering of the motor voltages `u` (one per lane), packed into
/// lanes ([`given_steering`]).
#[inline(always)]
fn voltage_steering(u: [&Vector4<f64>; LANES]) -> Steering<V> {
    given_steering(Vector4::from_fn(|r, _| {
        V(core::array::from_fn(|i| u[i][r]))
    }))
}

/// One step of every vehicle of `block`, block `k` of its batch, flown on
/// `command`, in the CPU build `B`.
#[inline(always)]
pub(crate) fn step<B: Build>(block: &mut Block, k: usize, dt: f64, command: Command<'_>) {
    let Block {
        flight,
        setup,
        law,
        circle,
        circling,
        specs,
        ..
    } = block;
    let mut pilot = Commanded {
        law,
        circle,
        circling: *circling,
        specs,
        command,
        k,
        build: PhantomData::<B>,
    };
    // Every extra in every block: one copy of the flight per build.
    flight.tick::<Everything>(setup, dt, &mut pilot);
}
