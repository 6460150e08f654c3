//! A pilot outside the world that flies a vehicle tick by tick: a flight
//! firmware in the loop (Betaflight's SITL; ArduPilot's or PX4's would be
//! others), which must see the state of each tick before it answers with
//! the motor commands for the next.
//!
//! [`OutsidePilot::before_tick`] is called before every tick of the world:
//! the pilot sends what its firmware senses, waits (bounded) for the
//! answer and sets the motor inputs of the vehicles it flies
//! ([`World::set_motor_inputs`]); then the world ticks. The world's clock
//! paces it as it paces everything ([`Pacer`]): in real time the pilot may
//! wait until the tick's end for an answer, as fast as possible and in
//! lockstep it waits for the answer itself. The [`crate::Engine`] calls it
//! on its thread ([`crate::Engine::spawn_piloted`]); a front end with its
//! own loop calls [`fly_tick`], the same step. So there is one clock and one
//! physics loop, whoever flies.

use std::time::Instant;

use crate::command::{Command, Reply};
use crate::error::CommandError;
use crate::pacing::{Pacer, Pacing};
use crate::snapshot::OutsideView;
use crate::world::World;

/// Why a pilot outside stopped flying (its firmware exited, hangs, ...).
pub type PilotError = Box<dyn std::error::Error + Send + Sync>;

/// A pilot outside the world (module docs).
pub trait OutsidePilot: Send {
    /// Sets the motor inputs of the vehicles it flies for the next tick.
    /// `until`: the wall instant the tick is due to end (real time), by
    /// which it takes the freshest answer it has; `None` (as fast as
    /// possible, lockstep): it waits for the answer, bounded by itself.
    ///
    /// # Errors
    /// Its firmware failed: the world's clock stops.
    fn before_tick(&mut self, world: &mut World, until: Option<Instant>) -> Result<(), PilotError>;

    /// Takes `command` for vehicle `vehicle` when it is the pilot's (RC
    /// channels, arming through the firmware); `None`: the world's.
    fn command(
        &mut self,
        vehicle: usize,
        command: &Command,
    ) -> Option<Result<Reply, CommandError>> {
        let _ = (vehicle, command);
        None
    }

    /// What watchers see of it.
    fn view(&self) -> Option<OutsideView> {
        None
    }
}

/// One tick of `world` flown by `pilot`, paced by `pacer`, for a front end
/// with its own loop: waits until the tick is due, lets the pilot set the
/// inputs (until the tick's end), ticks. Returns whether the world goes on;
/// a world that has ended (every vehicle crashed, diverged or non-finite)
/// stands: the pilot is not called.
///
/// # Errors
/// The pilot's; the world has not ticked then.
pub fn fly_tick(
    world: &mut World,
    pilot: &mut dyn OutsidePilot,
    pacer: &mut Pacer,
) -> Result<bool, PilotError> {
    if world.has_ended() {
        return Ok(false);
    }
    let dt = world.dt();
    let tick = world.tick_count();
    if let Some(at) = pacer.deadline(Instant::now(), tick, dt) {
        let now = Instant::now();
        if at > now {
            std::thread::sleep(at - now);
        }
    }
    let going = piloted_tick(world, pilot, pacer)?;
    pacer.measure(
        Instant::now(),
        world.time(),
        pacer.pacing() != Pacing::Lockstep,
    );
    Ok(going)
}

/// The pilot's turn then the world's tick, now (the tick is due).
pub(crate) fn piloted_tick(
    world: &mut World,
    pilot: &mut dyn OutsidePilot,
    pacer: &mut Pacer,
) -> Result<bool, PilotError> {
    let until = pacer.deadline(Instant::now(), world.tick_count() + 1, world.dt());
    pilot.before_tick(world, until)?;
    Ok(world.tick())
}
