//! A [`World`] on its own thread: paced, steered through a channel,
//! watched through the latest [`Snapshot`](crate::Snapshot).
//!
//! The thread owns the world. Commands arrive on an unbounded channel
//! and each is answered through the callback that came with it. The clock
//! is the world's [`Pacer`]: real time × speed, as fast as possible (ticks
//! in slices of [`SLICE`] wall time), or lockstep (only [`Command::Step`]
//! advances it). Steps queue, and a command that arrives
//! while a step is queued waits behind it: it takes effect at the tick the
//! steps before it end, however long they take on the wall clock, so the
//! same commands in the same order give the same flight (a reset or a load
//! cancels what waits). When the machine cannot keep up, the clock is
//! re-anchored rather than let run behind ([`crate::pacing`]). Every
//! [`Options::frame_interval`] of wall time (and after every command) the
//! thread publishes a snapshot: it replaces the latest one (an `Arc`
//! swap), wakes [`Handle::wait_newer`] and calls every subscriber. A
//! watcher that does not look misses frames; nothing queues up for it.

use std::collections::VecDeque;
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::command::{Command, Reply, VehicleKey};
use crate::error::{CommandError, MAX_STEP_TICKS};
use crate::handle::{Answer, Handle, Message, Shared};
use crate::pacing::{Pacer, Pacing};
use crate::world::World;

/// Wall time the thread computes between looks at its channel, at most.
pub const SLICE: Duration = Duration::from_millis(5);

/// A stopped clock still publishes a snapshot this often.
pub const IDLE_INTERVAL: Duration = Duration::from_secs(1);

/// How an engine starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Its clock.
    pub pacing: Pacing,
    /// Whether the clock runs from the start.
    pub running: bool,
    /// Wall time between snapshots (default 1/50 s).
    pub frame_interval: Duration,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            pacing: Pacing::REAL_TIME,
            running: true,
            frame_interval: Duration::from_millis(20),
        }
    }
}

/// Work queued in arrival order, the step being run at its front.
enum Pending {
    /// A step: the ticks it has left.
    Step(u64, Answer),
    /// A command (a step too) that arrived while a step was queued.
    Command(VehicleKey, Command, Answer),
}

/// A world flying on its own thread.
pub struct Engine {
    handle: Handle,
    thread: Option<JoinHandle<()>>,
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Engine").finish_non_exhaustive()
    }
}

impl Engine {
    /// Starts `world` on a new thread.
    ///
    /// # Errors
    /// `options.pacing` with a speed outside
    /// [`SPEED_RANGE`](crate::pacing::SPEED_RANGE).
    pub fn spawn(world: World, options: Options) -> Result<Self, CommandError> {
        let pacer = Pacer::new(options.pacing)?;
        let (tx, rx) = channel();
        let running = options.running && options.pacing != Pacing::Lockstep;
        let first = Arc::new(world.snapshot(1, options.pacing, running, None));
        let shared = Arc::new(Shared {
            latest: Mutex::new(first),
            fresh: Condvar::new(),
            subscribers: Mutex::new(Vec::new()),
        });
        let mut worker = Worker {
            world,
            rx,
            shared: Arc::clone(&shared),
            pacer,
            running,
            frame_interval: options.frame_interval,
            pending: VecDeque::new(),
            version: 1,
            last_publish: Instant::now(),
            dirty: false,
            answered: Vec::new(),
        };
        let thread = std::thread::Builder::new()
            .name("quatcopter-world".into())
            .spawn(move || worker.run())
            .map_err(|e| CommandError::refused("spawn", format!("no thread: {e}")))?;
        Ok(Self {
            handle: Handle { tx, shared },
            thread: Some(thread),
        })
    }

    /// A handle to talk to it.
    #[must_use]
    pub fn handle(&self) -> Handle {
        self.handle.clone()
    }

    /// Stops the thread and waits for it.
    pub fn shutdown(mut self) {
        self.stop();
    }

    fn stop(&mut self) {
        let _ = self.handle.tx.send(Message::Shutdown);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Engine {
    fn drop(&mut self) {
        self.stop();
    }
}

struct Worker {
    world: World,
    rx: Receiver<Message>,
    shared: Arc<Shared>,
    pacer: Pacer,
    running: bool,
    frame_interval: Duration,
    pending: VecDeque<Pending>,
    version: u64,
    last_publish: Instant,
    dirty: bool,
    /// Answers to deliver once the snapshot that shows their effect is out.
    answered: Vec<(Answer, Result<Reply, CommandError>)>,
}

impl Worker {
    fn run(&mut self) {
        loop {
            let wait = self.wait();
            match self.rx.recv_timeout(wait) {
                Ok(Message::Shutdown) | Err(RecvTimeoutError::Disconnected) => return,
                Ok(Message::Command(v, c, answer)) => {
                    self.handle(v, c, answer);
                    // Take whatever else is waiting before computing.
                    loop {
                        match self.rx.try_recv() {
                            Ok(Message::Command(v, c, answer)) => self.handle(v, c, answer),
                            Ok(Message::Shutdown) => return,
                            Err(_) => break,
                        }
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
            }
            self.advance();
            let running = self.clock_running();
            self.pacer
                .measure(Instant::now(), self.world.time(), running);
            let idle = !self.clock_running() && self.pending.is_empty();
            let every = if idle {
                IDLE_INTERVAL
            } else {
                self.frame_interval
            };
            if self.dirty || self.last_publish.elapsed() >= every {
                self.publish();
            }
            for (answer, result) in self.answered.drain(..) {
                answer(result);
            }
        }
    }

    /// How long to wait for a command before computing again.
    fn wait(&self) -> Duration {
        if !self.pending.is_empty() && !self.world.has_ended() {
            Duration::ZERO
        } else if self.clock_running() {
            if self.pacer.pacing() == Pacing::Fastest {
                Duration::ZERO
            } else {
                SLICE
            }
        } else {
            self.frame_interval.min(IDLE_INTERVAL)
        }
    }

    fn clock_running(&self) -> bool {
        self.running && self.pacer.pacing() != Pacing::Lockstep && !self.world.has_ended()
    }

    /// Runs the ticks that are due (or a slice of the queued step, then,
    /// once it is done, the commands that waited behind it).
    fn advance(&mut self) {
        let start = Instant::now();
        if let Some(Pending::Step(left, _)) = self.pending.front_mut() {
            let mut going = true;
            while *left > 0 && going && start.elapsed() < SLICE {
                for _ in 0..(*left).min(256) {
                    *left -= 1;
                    if !self.world.tick() {
                        going = false;
                        break;
                    }
                }
            }
            if *left == 0 || !going {
                let Some(Pending::Step(_, answer)) = self.pending.pop_front() else {
                    unreachable!("a step is at the front")
                };
                let reply = Reply::Stepped {
                    tick: self.world.tick_count(),
                    time: self.world.time(),
                };
                self.answered.push((answer, Ok(reply)));
                self.dirty = true;
                while let Some(Pending::Command(..)) = self.pending.front() {
                    let Some(Pending::Command(v, c, answer)) = self.pending.pop_front() else {
                        unreachable!("a command is at the front")
                    };
                    self.apply(&v, c, answer);
                }
            }
            return;
        }
        if !self.clock_running() {
            self.pacer.restart();
            return;
        }
        let tick = self.world.tick_count();
        let due = self.pacer.due_tick(start, tick, self.world.dt());
        let mut t = tick;
        // In slices of 256 ticks between looks at the wall clock.
        while t < due && start.elapsed() < SLICE {
            for _ in 0..(due - t).min(256) {
                if !self.world.tick() {
                    return;
                }
                t += 1;
            }
        }
    }

    fn publish(&mut self) {
        self.version += 1;
        self.dirty = false;
        self.last_publish = Instant::now();
        let pacing = self.pacer.pacing();
        let running = self.running && pacing != Pacing::Lockstep;
        let snapshot = Arc::new(self.world.snapshot(
            self.version,
            pacing,
            running,
            self.pacer.real_time_factor(),
        ));
        *self
            .shared
            .latest
            .lock()
            .unwrap_or_else(PoisonError::into_inner) = Arc::clone(&snapshot);
        self.shared.fresh.notify_all();
        for s in self
            .shared
            .subscribers
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .iter()
        {
            s(&snapshot);
        }
    }

    /// A command as it arrives: a reset or a load cancels what is queued;
    /// anything else waits behind a queued step, or is applied now.
    fn handle(&mut self, vehicle: VehicleKey, command: Command, answer: Answer) {
        self.dirty = true;
        match command {
            Command::Reset | Command::Load(_) => {
                for p in self.pending.drain(..) {
                    let (name, a) = match p {
                        Pending::Step(_, a) => ("step", a),
                        Pending::Command(_, c, a) => (c.name(), a),
                    };
                    let e = CommandError::refused(name, "cancelled by a reset");
                    self.answered.push((a, Err(e)));
                }
                self.pacer.restart();
                let result = self.send_to_world(&vehicle, command);
                self.answered.push((answer, result));
            }
            other if !self.pending.is_empty() => {
                self.pending
                    .push_back(Pending::Command(vehicle, other, answer));
            }
            other => self.apply(&vehicle, other, answer),
        }
    }

    /// `command` for the vehicle `vehicle` names (or the world).
    fn send_to_world(
        &mut self,
        vehicle: &VehicleKey,
        command: Command,
    ) -> Result<Reply, CommandError> {
        let name = command.name();
        let i = self.world.find(vehicle).map_err(|mut e| {
            e.command = name.to_owned();
            e
        })?;
        self.world.apply_to(i, command)
    }

    /// Applies a command now (a step: starts it, at the queue's front).
    fn apply(&mut self, vehicle: &VehicleKey, command: Command, answer: Answer) {
        let name = command.name();
        self.dirty = true;
        let result = match command {
            Command::Play => {
                if self.pacer.pacing() == Pacing::Lockstep {
                    Err(CommandError::refused(
                        name,
                        "the session is in lockstep: set a speed (or fastest) first",
                    ))
                } else {
                    self.running = true;
                    self.pacer.restart();
                    Ok(Reply::Ok)
                }
            }
            Command::Pause => {
                self.running = false;
                self.pacer.restart();
                Ok(Reply::Ok)
            }
            Command::Speed { speed } => self
                .pacer
                .set_pacing(Pacing::RealTime { speed }, name, "speed")
                .map(|()| Reply::Ok),
            Command::Fastest => self
                .pacer
                .set_pacing(Pacing::Fastest, name, "pacing")
                .map(|()| Reply::Ok),
            Command::Lockstep => {
                self.running = false;
                self.pacer
                    .set_pacing(Pacing::Lockstep, name, "pacing")
                    .map(|()| Reply::Ok)
            }
            Command::Step { ticks } => {
                if !(1..=MAX_STEP_TICKS).contains(&ticks) {
                    Err(CommandError::new(
                        name,
                        "ticks",
                        format!("must be a whole number in [1, {MAX_STEP_TICKS}], got {ticks}"),
                    ))
                } else if self.world.has_ended() {
                    Err(CommandError::ended(name))
                } else {
                    self.running = false;
                    self.pacer.restart();
                    self.pending.push_front(Pending::Step(ticks, answer));
                    return;
                }
            }
            other => self.send_to_world(vehicle, other),
        };
        self.answered.push((answer, result));
    }
}
