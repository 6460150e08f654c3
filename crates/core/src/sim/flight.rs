//! One tick of a flight, written once for one vehicle ([`Real`] = `f64`,
//! `Simulation::run` and `Run`) and for the lanes of a batch block (`V`).
//!
//! Per tick, in each lane that has not ended:
//!
//! 0. the failures due at this tick (`faults.rs`: a motor stopped or
//!    damaged, a battery cell failed);
//! 1. the wind at the tick's start and the loads over the step (held over
//!    it, as the voltages are); the battery loaded by the motors' power
//!    (`vehicle/battery.rs`): its voltage, held over the step, and the stop
//!    check of an empty battery;
//! 2. the sensors and the estimator (`sensing.rs`);
//! 3. on control ticks: the controller ([`Pilot::steer`]) on the estimate
//!    (or the true state), its voltages clamped to `[0, 1]` (a voltage the
//!    clamp changes counts as saturation) and scaled by the rotors' health;
//!    the stop checks: a non-finite controller output (thrust, torque,
//!    rotor-speed demand or voltages) ends the lane as non-finite at this
//!    step, a position error beyond the divergence distance as diverged;
//! 4. the state's envelope into the statistics;
//! 5. the sample ([`Pilot::show`]) on log ticks and at the lane's last tick
//!    (its end tick, or the tick a stop check failed);
//! 6. the motors' drive from the commands and the supply
//!    ([`Plant::drive`]), RK4 of the plant with it and the world's loads
//!    held, the battery discharged over the step, the turbulence advanced,
//!    the ground contact (touchdowns, crashes), and the finiteness check: a
//!    lane whose step goes non-finite ends at its last finite state.
//!
//! Branches are masks: a lane takes its own path, and the `f64` flight
//! skips what its vehicle does not have. The per-vehicle work that does not
//! share (the wind's and the sensors' random streams, the disturbance
//! lists) is done lane by lane on the lanes' [`Book`]s, through the `f64`
//! code, so a lane computes the bits of its single run.

use nalgebra::{Vector3, Vector4};

use super::Status;
use super::faults::FaultSchedule;
use super::sensing::SensingRun;
use super::summary::Accumulator;
use crate::dynamics::{Exogenous, Held, Plant, State, rk4};
use crate::environment::wind::Wind;
use crate::environment::{Disturbance, Ground, Loads};
use crate::math::lanes::lanes_fields;
use crate::math::real::{Mask, PerLane, Real, choose, select};
use crate::math::vector::{max_component, norm, norm_squared, up_component};
use crate::vehicle::{Battery, BatteryState};

/// What a flight's tick computes beyond the paper's plant and cascade:
/// [`Paper`] nothing (the paper's DC motors at their reference voltage, no
/// failures), [`Everything`] the thrust curves, batteries and failures.
/// The tick is compiled once for each, so the paper's step pays nothing for
/// what it does not have ([`Flight::plain`] picks).
pub(crate) trait Extras {
    /// Whether the tick computes them.
    const ON: bool;
}

/// The paper's vehicle alone.
pub(crate) struct Paper;

impl Extras for Paper {
    const ON: bool = false;
}

/// Thrust curves, batteries and failures.
pub(crate) struct Everything;

impl Extras for Everything {
    const ON: bool = true;
}

/// What one vehicle of a flight keeps that is not a number of the lanes:
/// its clock, its status, its wind (with the turbulence's random stream)
/// and its disturbances.
#[derive(Debug, Clone)]
pub(crate) struct Book {
    /// The tick the state is at.
    pub tick: u64,
    /// The last tick (`None`: no end).
    pub end: Option<u64>,
    /// Whether the vehicle has ended (it is no longer stepped).
    pub ended: bool,
    /// How it stands (`Completed` while it flies well).
    pub status: Status,
    /// The controller runs every this many ticks.
    pub control_every: u64,
    /// The wind, when there is one.
    pub wind: Option<Wind>,
    /// The external disturbances.
    pub disturbances: Vec<Disturbance>,
    /// A force the world applies over the next step (another vehicle's
    /// downwash), N, inertial.
    pub external_i: Option<Vector3<f64>>,
    /// The motors' and the battery's failures, to come and done.
    pub faults: FaultSchedule,
    /// The battery and its state, when the vehicle has one.
    pub battery: Option<(Battery, BatteryState)>,
}

impl Book {
    /// At tick 0, flying, ending at `end`, with no failures and no battery.
    pub(crate) fn new(
        end: Option<u64>,
        control_every: u64,
        wind: Option<Wind>,
        disturbances: Vec<Disturbance>,
    ) -> Self {
        Self {
            tick: 0,
            end,
            ended: false,
            status: Status::Completed,
            control_every,
            wind,
            disturbances,
            external_i: None,
            faults: FaultSchedule::new(&[], 1.0),
            battery: None,
        }
    }
}

/// What a flight's laws read that does not change as it flies, per lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Setup<T: Real> {
    /// The plant (vehicle, gravity, aerodynamics).
    pub plant: Plant<T>,
    /// The ground plane's limits, where `ground_on`.
    pub ground: Ground<T>,
    pub ground_on: T::Mask,
    /// The divergence distance, m.
    pub divergence: T,
}

lanes_fields!(Setup {
    plant,
    ground,
    ground_on,
    divergence
});

/// What a controller gives the flight at a control step, per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Steering<T: Real> {
    /// `U1..U4` as computed (clamped by the flight).
    pub voltages: Vector4<T>,
    /// Whether the controller limited its demand (the mixer).
    pub saturated: T::Mask,
    /// Whether its outputs (thrust, torque, rotor-speed demand, voltages)
    /// are all finite.
    pub finite: T::Mask,
    /// The desired position, where `tracked` (the reference has one), m.
    pub position_d: Vector3<T>,
    pub tracked: T::Mask,
    /// Whether the voltages are known to lie in `[0, 1]` (the preset's
    /// actuator law clamps them): the flight's clamp is then skipped, as it
    /// would change nothing.
    pub bounded: bool,
}

/// What flies a flight: the controller, and who sees its samples.
pub(crate) trait Pilot<T: Real> {
    /// The control of the lanes `lanes` at their times `t` from the state
    /// they read, `sensed` (the estimate, or the truth without sensors).
    fn steer(&mut self, lanes: T::Mask, t: T, sensed: &State<T>, flight: &Flight<T>)
    -> Steering<T>;

    /// Whether it steers at every tick, whatever the vehicles' controller
    /// rates (motor voltages given from outside).
    fn every_tick(&self) -> bool {
        false
    }

    /// The flight at a tick, before its step: `last` the lanes ending here.
    fn show(&mut self, _flight: &Flight<T>, _last: T::Mask) {}

    /// The sensors and the estimator at a tick: [`SensingRun::update_in`],
    /// inlined. The batch's CPU builds run it in a function of each build
    /// instead (`batch/kernel.rs`), so that no build is one function large
    /// enough to make the compiler's optimisation slow.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sense(
        &mut self,
        sensing: &mut SensingRun<T>,
        lanes: T::Mask,
        ticks: &[u64],
        state: &State<T>,
        effectiveness: Option<&Vector4<T>>,
        plant: &Plant<T>,
        exogenous: Option<(&Exogenous<T>, T::Mask)>,
    ) {
        sensing.update_in(lanes, ticks, state, effectiveness, plant, exogenous);
    }
}

/// A flight in progress: one vehicle, or the lanes of a batch block.
#[derive(Debug, Clone)]
pub(crate) struct Flight<T: Real> {
    /// The true state.
    pub state: State<T>,
    /// The voltages applied over the last step (after the clamp and the
    /// rotors' health).
    pub voltages: Vector4<T>,
    /// Each rotor's health (1: healthy, 0: cut).
    pub health: Vector4<T>,
    /// Each motor's power after the failures (1 running, 0 stopped), each
    /// rotor's share of its thrust; whether some lane has a motor stopped,
    /// a rotor damaged.
    pub running: Vector4<T>,
    pub effectiveness: Vector4<T>,
    pub stopped: bool,
    pub damaged: bool,
    /// Whether some lane has failures scheduled, a battery (none: the tick
    /// skips them).
    pub faulty: bool,
    pub powered: bool,
    /// `V/V_ref` of the battery over this tick's step, where some lane has
    /// a battery (1 in the lanes without).
    pub supply: Option<T>,
    /// The wind at the vehicle at the tick's start, m/s, inertial (zero
    /// where not `windy`).
    pub wind_i: Vector3<T>,
    pub windy: T::Mask,
    /// The statistics.
    pub acc: Accumulator<T>,
    /// Sensors and estimator, when some lane has them.
    pub sensing: Option<SensingRun<T>>,
    /// Each lane's own.
    pub books: T::Each<Book>,
}

impl<T: Real> Flight<T> {
    /// A flight from `state` with `books` and `sensing`.
    pub(crate) fn new(
        state: State<T>,
        books: T::Each<Book>,
        sensing: Option<SensingRun<T>>,
    ) -> Self {
        let (zero, one) = (T::splat(0.0), T::splat(1.0));
        Self {
            state,
            voltages: Vector4::new(zero, zero, zero, zero),
            health: Vector4::new(one, one, one, one),
            running: Vector4::new(one, one, one, one),
            effectiveness: Vector4::new(one, one, one, one),
            stopped: false,
            damaged: false,
            faulty: false,
            powered: false,
            supply: None,
            wind_i: Vector3::new(zero, zero, zero),
            windy: T::Mask::splat(false),
            acc: Accumulator::new(),
            sensing,
            books,
        }
    }

    /// The flags of what the lanes' books hold: failures, batteries, and
    /// the motors they have stopped or damaged (after a lane is reset).
    pub(crate) fn refresh(&mut self) {
        let books = self.books.as_ref();
        self.faulty = books.iter().any(|b| !b.faults.is_empty());
        self.powered = books.iter().any(|b| b.battery.is_some());
        self.stopped = books.iter().any(|b| b.faults.stopped());
        self.damaged = books.iter().any(|b| b.faults.damaged());
        if !self.powered {
            self.supply = None;
        }
    }

    /// The lanes `f` holds for.
    #[inline(always)]
    pub(crate) fn lanes(&self, f: impl Fn(&Book) -> bool) -> T::Mask {
        let books = self.books.as_ref();
        T::Mask::from_fn(|i| f(&books[i]))
    }

    /// The state the controller reads: the estimate where the lanes fly on
    /// sensors, the truth elsewhere (`None`: the truth in every lane, read
    /// in place).
    #[inline(always)]
    pub(crate) fn sensed(&self) -> Option<State<T>> {
        self.sensing
            .as_ref()
            .map(|s| select(s.on(), *s.estimates(), self.state))
    }

    /// Whether the paper's tick flies every lane: DC motors (no thrust
    /// curve), no battery, no failures scheduled.
    pub(crate) fn plain(&self, setup: &Setup<T>) -> bool {
        !(self.faulty || self.powered || self.stopped || self.damaged || setup.plant.curve.any())
    }

    /// One tick of every lane that has not ended (see the module docs);
    /// the lanes that ended at it. `E`: what it computes beyond the paper
    /// ([`Paper`] only where [`Flight::plain`]).
    #[inline(always)]
    pub(crate) fn tick<E: Extras>(
        &mut self,
        setup: &Setup<T>,
        dt: f64,
        pilot: &mut impl Pilot<T>,
    ) -> T::Mask {
        let active = self.lanes(|b| !b.ended);
        if !active.any() {
            return active;
        }
        let zero = T::splat(0.0);
        let ticks: T::Each<u64> = {
            let books = self.books.as_ref();
            T::each(|i| books[i].tick)
        };
        let t = T::from_fn(|i| seconds(ticks.as_ref()[i], dt));

        // 0. The failures due now.
        if E::ON && self.faulty {
            self.fail(active);
        }

        // 1. Wind and loads, held over the step that starts here; the battery.
        self.windy = self.lanes(|b| b.wind.is_some());
        let loaded = self.lanes(|b| !b.disturbances.is_empty() || b.external_i.is_some());
        if self.windy.any() {
            let z = self.state.position_i.z;
            let mut w = Vector3::new(zero, zero, zero);
            for (i, b) in self.books.as_ref().iter().enumerate() {
                if let Some(wind) = &b.wind {
                    w.place(i, &wind.velocity(t.lane(i), z.lane(i)));
                }
            }
            self.wind_i = w;
        }
        let outside = self.windy | loaded | setup.plant.aero;
        let exogenous = outside.any().then(|| {
            let mut loads = Loads::<T>::default_lanes();
            if loaded.any() {
                for (i, b) in self.books.as_ref().iter().enumerate() {
                    if !b.disturbances.is_empty() || b.external_i.is_some() {
                        let mut l = Loads::at(&b.disturbances, t.lane(i), dt);
                        if let Some(f) = b.external_i {
                            l.force_i += f;
                        }
                        loads.place(i, &l);
                    }
                }
            }
            Exogenous {
                wind_i: self.wind_i,
                loads,
            }
        });
        let world = exogenous.as_ref().map(|x| (x, outside));
        if E::ON && self.powered {
            self.load_battery(setup, active, t);
        }

        // 2. Sensors and estimator.
        if let Some(s) = &mut self.sensing {
            // The accelerometer reads eq. (4), which the rotors' speeds and
            // their shares of thrust give (not their commands).
            pilot.sense(
                s,
                active,
                ticks.as_ref(),
                &self.state,
                (E::ON && self.damaged).then_some(&self.effectiveness),
                &setup.plant,
                world,
            );
        }

        // 3. The controller, on its ticks, and the stop checks.
        let always = pilot.every_tick();
        let control =
            active & self.lanes(|b| b.status.is_ok() && (always || every(b.tick, b.control_every)));
        if control.any() {
            let estimated = self.sensed();
            let sensed = estimated.as_ref().unwrap_or(&self.state);
            let out = pilot.steer(control, t, sensed, self);
            let (one, mut clipped) = (T::splat(1.0), T::Mask::splat(false));
            let mut applied = out.voltages;
            if !out.bounded {
                for r in 0..4 {
                    let u = applied[r];
                    clipped = clipped | !(u.ge(zero) & u.le(one));
                    applied[r] = u.clamp(zero, one);
                }
            }
            let h = &self.health;
            let healthy =
                (h[0].equals(one) & h[1].equals(one) & h[2].equals(one) & h[3].equals(one)).all();
            if !healthy {
                applied = applied.component_mul(&self.health);
            }
            // A non-finite output is never applied (it ends the run below).
            self.voltages = choose(control & out.finite, applied, self.voltages);
            let error = norm(&(self.state.position_i - out.position_d));
            self.acc
                .control(control, error, out.tracked, out.saturated | clipped);
            let nonfinite = control & !out.finite;
            let diverged = control & out.tracked & error.gt(setup.divergence);
            if (nonfinite | diverged).any() {
                for (i, b) in self.books.as_mut().iter_mut().enumerate() {
                    if nonfinite.lane(i) {
                        b.status = Status::NonFinite { time: t.lane(i) };
                    } else if diverged.lane(i) {
                        b.status = Status::Diverged {
                            time: t.lane(i),
                            position_error: error.lane(i),
                        };
                    }
                }
            }
        }

        // 4. The envelope.
        let s = &self.state;
        self.acc.state(
            active,
            up_component(&s.attitude_ib),
            s.position_i.z,
            norm_squared(&s.velocity_i),
            max_component(&s.rotor_speeds),
        );

        // 5. The sample, and the lanes that end here.
        let last = active & self.lanes(|b| Some(b.tick) == b.end || !b.status.is_ok());
        pilot.show(self, last);
        if last.any() {
            for (i, b) in self.books.as_mut().iter_mut().enumerate() {
                b.ended |= last.lane(i);
            }
        }
        let go = active & !last;
        if !go.any() {
            return last;
        }

        // 6. The step.
        let drive = if E::ON {
            let mut drive =
                setup
                    .plant
                    .drive(&self.voltages, &self.state.rotor_speeds, self.supply);
            if self.stopped {
                drive.target = drive.target.component_mul(&self.running);
            }
            drive
        } else {
            setup.plant.drive_dc(&self.voltages)
        };
        let held = Held {
            plant: &setup.plant,
            drive: &drive,
            effectiveness: E::ON.then_some(&self.effectiveness),
            exogenous: world,
            loaded: loaded.any(),
        };
        let mut next = rk4(&self.state, dt, held);
        if self.windy.any() {
            let z = self.state.position_i.z;
            for (i, b) in self.books.as_mut().iter_mut().enumerate() {
                if go.lane(i)
                    && let Some(w) = &mut b.wind
                {
                    w.advance(dt, z.lane(i));
                }
            }
        }
        let after = T::from_fn(|i| seconds(ticks.as_ref()[i] + 1, dt));
        let grounded = go & setup.ground_on;
        if grounded.any() {
            let touch = setup.ground.touch(grounded, &self.state, &mut next);
            self.acc
                .touchdown(grounded & touch.touchdown, touch.touchdown_speed, after);
            let crashed = grounded & touch.crashed;
            if crashed.any() {
                for (i, b) in self.books.as_mut().iter_mut().enumerate() {
                    if crashed.lane(i) {
                        b.status = Status::Crashed {
                            time: after.lane(i),
                            speed: touch
                                .touchdown
                                .lane(i)
                                .then(|| touch.touchdown_speed.lane(i)),
                            tilt: touch.tilt.lane(i),
                        };
                    }
                }
            }
        }
        let finite = next.finite();
        let bad = go & !finite;
        let commit = go & finite;
        self.acc
            .rotate(commit, &self.state.rates_b, &next.rates_b, dt);
        self.state = choose(commit, next, self.state);
        let powered = E::ON && self.powered;
        for (i, b) in self.books.as_mut().iter_mut().enumerate() {
            if bad.lane(i) {
                b.status = Status::NonFinite {
                    time: after.lane(i),
                };
                b.ended = true;
            } else if commit.lane(i) {
                b.tick += 1;
                if powered && let Some((battery, state)) = &mut b.battery {
                    state.advance(battery, dt);
                }
            }
        }
        last | bad
    }

    /// Step 0: the motor and battery failures due at the tick of each lane
    /// of `active` applied to its motors and its pack.
    fn fail(&mut self, active: T::Mask) {
        let mut changed = false;
        for (i, b) in self.books.as_mut().iter_mut().enumerate() {
            if active.lane(i) && b.faults.apply(b.tick) {
                changed = true;
                self.running.place(i, &Vector4::from(b.faults.running));
                self.effectiveness
                    .place(i, &Vector4::from(b.faults.effectiveness));
                if let Some((battery, state)) = &mut b.battery {
                    state.cells = battery.cells().saturating_sub(b.faults.failed_cells);
                }
            }
        }
        if changed {
            self.refresh();
        }
    }

    /// Step 1's battery: each pack of `active` loaded by its motors' power
    /// at the tick's start, `Σ eᵢ b Ωᵢ³ / η + P_av` (eq. 3's drag torque
    /// times the speed), its `V/V_ref` held over the step; an empty pack
    /// ends its lane (`Status::BatteryEmpty`).
    fn load_battery(&mut self, setup: &Setup<T>, active: T::Mask, t: T) {
        let mut supply = T::splat(1.0);
        let speeds = &self.state.rotor_speeds;
        for (i, b) in self.books.as_mut().iter_mut().enumerate() {
            let Some((battery, state)) = &mut b.battery else {
                continue;
            };
            if active.lane(i) {
                let w: Vector4<f64> = speeds.pick(i);
                let e: Vector4<f64> = self.effectiveness.pick(i);
                let drag = setup.plant.drag_coefficient().lane(i);
                let shaft: f64 = (0..4).map(|r| e[r] * drag * w[r] * w[r] * w[r]).sum();
                state.load(battery, battery.electrical_power(shaft));
                if state.empty && b.status.is_ok() {
                    b.status = Status::BatteryEmpty {
                        time: t.lane(i),
                        voltage: state.voltage,
                        soc: state.soc,
                    };
                }
            }
            supply.set_lane(i, state.ratio(battery));
        }
        self.supply = Some(supply);
    }
}

impl<T: Real> Loads<T> {
    /// No load in any lane.
    #[inline(always)]
    pub(crate) fn default_lanes() -> Self {
        let zero = T::splat(0.0);
        let z = Vector3::new(zero, zero, zero);
        Self {
            force_i: z,
            force_b: z,
            torque_i: z,
            torque_b: z,
        }
    }
}

impl<T: Real> PerLane<T> for Loads<T> {
    type One = Loads;
    #[inline(always)]
    fn pick(&self, i: usize) -> Loads {
        Loads {
            force_i: self.force_i.pick(i),
            force_b: self.force_b.pick(i),
            torque_i: self.torque_i.pick(i),
            torque_b: self.torque_b.pick(i),
        }
    }
    #[inline(always)]
    fn place(&mut self, i: usize, v: &Loads) {
        self.force_i.place(i, &v.force_i);
        self.force_b.place(i, &v.force_b);
        self.torque_i.place(i, &v.torque_i);
        self.torque_b.place(i, &v.torque_b);
    }
}

/// The steering of motor voltages given from outside (one `U1..U4` per
/// lane: a Python policy, a flight firmware): applied as given (the flight
/// clamps them to `[0, 1]` and scales them by the rotors' health) unless
/// one is not finite, which ends the lane's flight as a controller's would.
/// No desired position: nothing is tracked, so nothing diverges. The one
/// implementation for the batch's lanes and for [`crate::sim::Run`].
#[inline(always)]
#[allow(clippy::eq_op)] // `x − x`: 0 for finite x, NaN otherwise
pub(crate) fn given_steering<T: Real>(voltages: Vector4<T>) -> Steering<T> {
    let zero = T::splat(0.0);
    let mut probe = zero;
    for r in 0..4 {
        probe += voltages[r] - voltages[r];
    }
    Steering {
        voltages,
        saturated: T::Mask::splat(false),
        finite: probe.equals(zero),
        position_d: Vector3::new(zero, zero, zero),
        tracked: T::Mask::splat(false),
        bounded: false,
    }
}

/// Whether a controller's outputs are all finite, per lane: the thrust,
/// the torque, the rotor-speed demand and the voltages.
#[inline(always)]
#[allow(clippy::eq_op)]
pub(crate) fn outputs_finite<T: Real>(
    thrust: T,
    torque: &Vector3<T>,
    speeds: &Vector4<T>,
    voltages: &Vector4<T>,
) -> T::Mask {
    // `x − x` is 0 for a finite `x` and NaN otherwise; so is their sum.
    let mut probe = thrust - thrust;
    for i in 0..3 {
        probe += torque[i] - torque[i];
    }
    for i in 0..4 {
        probe += (speeds[i] - speeds[i]) + (voltages[i] - voltages[i]);
    }
    probe.equals(T::splat(0.0))
}

/// The time of `tick`, s: `tick · dt` (as the clock computes it).
#[inline(always)]
pub(crate) fn seconds(tick: u64, dt: f64) -> f64 {
    crate::time::seconds(tick, dt)
}

/// Whether `tick` is a multiple of `n` (`n = 1` without a division).
#[inline(always)]
pub(crate) fn every(tick: u64, n: u64) -> bool {
    n == 1 || tick.is_multiple_of(n)
}
