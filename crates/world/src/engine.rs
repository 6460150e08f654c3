//! A [`Session`] on its own thread: paced, steered through a channel,
//! watched through the latest [`Snapshot`].
//!
//! The thread owns the session. Commands arrive on an unbounded channel
//! and each is answered through the callback that came with it. The clock:
//! real time × speed (simulated time = the time at the last (re)start of
//! the clock + wall time since × speed, so it does not drift), as fast as
//! possible (ticks in slices of [`SLICE`] wall time), or lockstep (only
//! [`Command::Step`] advances it). Steps queue, and a command that arrives
//! while a step is queued waits behind it: it takes effect at the tick the
//! steps before it end, however long they take on the wall clock, so the
//! same commands in the same order give the same flight (a reset or a load
//! cancels what waits). When the machine cannot keep up, the clock is
//! re-anchored rather than let run behind. Every
//! [`Options::frame_interval`] of wall time (and after every command) the
//! thread publishes a snapshot: it replaces the latest one (an `Arc`
//! swap), wakes [`Handle::wait_newer`] and calls every subscriber. A
//! watcher that does not look misses frames; nothing queues up for it.

use std::collections::VecDeque;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::command::{
    Command, CommandError, MAX_STEP_TICKS, Pacing, Reply, SPEED_RANGE, check_range,
};
use crate::session::Session;
use crate::snapshot::Snapshot;

/// Wall time the thread computes between looks at its channel, at most.
pub const SLICE: Duration = Duration::from_millis(5);
/// A real-time clock more than this far behind is re-anchored, s (wall).
pub const MAX_LAG: f64 = 0.25;
/// The real-time factor is measured over about this long, s (wall).
pub const RTF_WINDOW: f64 = 1.0;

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
            pacing: Pacing::RealTime { speed: 1.0 },
            running: true,
            frame_interval: Duration::from_millis(20),
        }
    }
}

/// The answer's way back to whoever asked.
pub type Answer = Box<dyn FnOnce(Result<Reply, CommandError>) + Send>;
/// A snapshot subscriber (called on the engine's thread: keep it short).
pub type Subscriber = Box<dyn Fn(&Arc<Snapshot>) + Send + Sync>;

enum Message {
    Command(Command, Answer),
    Shutdown,
}

/// Work queued in arrival order, the step being run at its front.
enum Pending {
    /// A step: the ticks it has left.
    Step(u64, Answer),
    /// A command (a step too) that arrived while a step was queued.
    Command(Command, Answer),
}

struct Shared {
    latest: Mutex<Arc<Snapshot>>,
    fresh: Condvar,
    subscribers: Mutex<Vec<Subscriber>>,
}

/// A way to talk to a running engine; cheap to clone, usable from any
/// thread.
#[derive(Clone)]
pub struct Handle {
    tx: Sender<Message>,
    shared: Arc<Shared>,
}

impl std::fmt::Debug for Handle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Handle").finish_non_exhaustive()
    }
}

impl Handle {
    /// Sends `command`; `answer` is called (on the engine's thread) with
    /// its reply. When the engine has stopped, `answer` gets an error.
    pub fn submit(&self, command: Command, answer: Answer) {
        let name = command.name();
        if let Err(e) = self.tx.send(Message::Command(command, answer))
            && let Message::Command(_, answer) = e.0
        {
            answer(Err(CommandError::refused(name, "the session has stopped")));
        }
    }

    /// Sends `command` and waits for its reply.
    ///
    /// # Errors
    /// What the session says is wrong with it.
    pub fn request(&self, command: Command) -> Result<Reply, CommandError> {
        let name = command.name();
        let (tx, rx) = channel();
        self.submit(
            command,
            Box::new(move |r| {
                let _ = tx.send(r);
            }),
        );
        rx.recv()
            .unwrap_or_else(|_| Err(CommandError::refused(name, "the session has stopped")))
    }

    /// The latest snapshot.
    #[must_use]
    pub fn latest(&self) -> Arc<Snapshot> {
        Arc::clone(
            &self
                .shared
                .latest
                .lock()
                .unwrap_or_else(PoisonError::into_inner),
        )
    }

    /// The latest snapshot once its version is past `version`, or the
    /// latest when `timeout` passes first.
    #[must_use]
    pub fn wait_newer(&self, version: u64, timeout: Duration) -> Arc<Snapshot> {
        let guard = self
            .shared
            .latest
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        let (guard, _) = self
            .shared
            .fresh
            .wait_timeout_while(guard, timeout, |s| s.version <= version)
            .unwrap_or_else(PoisonError::into_inner);
        Arc::clone(&guard)
    }

    /// Calls `subscriber` with every snapshot published from now on.
    pub fn subscribe(&self, subscriber: Subscriber) {
        self.shared
            .subscribers
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(subscriber);
    }
}

/// A session flying on its own thread.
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
    /// Starts `session` on a new thread.
    ///
    /// # Errors
    /// `options.pacing` with a speed outside [`SPEED_RANGE`].
    pub fn spawn(session: Session, options: Options) -> Result<Self, CommandError> {
        if let Pacing::RealTime { speed } = options.pacing {
            check_range("speed", "speed", speed, SPEED_RANGE.0, SPEED_RANGE.1)?;
        }
        let (tx, rx) = channel();
        let running = options.running && options.pacing != Pacing::Lockstep;
        let first = Arc::new(session.snapshot(1, options.pacing, running, None));
        let shared = Arc::new(Shared {
            latest: Mutex::new(first),
            fresh: Condvar::new(),
            subscribers: Mutex::new(Vec::new()),
        });
        let mut worker = Worker {
            session,
            rx,
            shared: Arc::clone(&shared),
            pacing: options.pacing,
            running,
            frame_interval: options.frame_interval,
            anchor: None,
            pending: VecDeque::new(),
            version: 1,
            rtf: None,
            rtf_mark: None,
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

/// Where a real-time clock started: wall instant, tick.
#[derive(Debug, Clone, Copy)]
struct Anchor {
    wall: Instant,
    tick: u64,
}

struct Worker {
    session: Session,
    rx: Receiver<Message>,
    shared: Arc<Shared>,
    pacing: Pacing,
    running: bool,
    frame_interval: Duration,
    anchor: Option<Anchor>,
    pending: VecDeque<Pending>,
    version: u64,
    rtf: Option<f64>,
    rtf_mark: Option<(Instant, f64)>,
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
                Ok(Message::Command(c, answer)) => {
                    self.handle(c, answer);
                    // Take whatever else is waiting before computing.
                    loop {
                        match self.rx.try_recv() {
                            Ok(Message::Command(c, answer)) => self.handle(c, answer),
                            Ok(Message::Shutdown) => return,
                            Err(_) => break,
                        }
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
            }
            self.advance();
            self.measure();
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
        if !self.pending.is_empty() && !self.session.run().has_ended() {
            Duration::ZERO
        } else if self.clock_running() {
            if self.pacing == Pacing::Fastest {
                Duration::ZERO
            } else {
                SLICE
            }
        } else {
            self.frame_interval.min(IDLE_INTERVAL)
        }
    }

    fn clock_running(&self) -> bool {
        self.running && self.pacing != Pacing::Lockstep && !self.session.run().has_ended()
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
                    if !self.session.tick() {
                        going = false;
                        break;
                    }
                }
            }
            if *left == 0 || !going {
                let Some(Pending::Step(_, answer)) = self.pending.pop_front() else {
                    unreachable!("a step is at the front")
                };
                let run = self.session.run();
                let reply = Reply::Stepped {
                    tick: run.tick(),
                    time: run.time(),
                };
                self.answered.push((answer, Ok(reply)));
                self.dirty = true;
                while let Some(Pending::Command(..)) = self.pending.front() {
                    let Some(Pending::Command(c, answer)) = self.pending.pop_front() else {
                        unreachable!("a command is at the front")
                    };
                    self.apply(c, answer);
                }
            }
            return;
        }
        if !self.clock_running() {
            self.anchor = None;
            return;
        }
        match self.pacing {
            Pacing::Fastest => {
                while start.elapsed() < SLICE {
                    for _ in 0..256 {
                        if !self.session.tick() {
                            return;
                        }
                    }
                }
            }
            Pacing::RealTime { speed } => {
                let dt = self.session.run().simulation().clock().dt();
                let tick = self.session.run().tick();
                let anchor = *self.anchor.get_or_insert(Anchor { wall: start, tick });
                let elapsed = start.duration_since(anchor.wall).as_secs_f64();
                let due = anchor.tick + (elapsed * speed / dt).floor() as u64;
                if due > tick && (due - tick) as f64 * dt / speed > MAX_LAG {
                    // Too far behind: fly on from here.
                    self.anchor = Some(Anchor { wall: start, tick });
                    return;
                }
                let mut t = tick;
                while t < due && start.elapsed() < SLICE {
                    if !self.session.tick() {
                        return;
                    }
                    t += 1;
                }
            }
            Pacing::Lockstep => {}
        }
    }

    /// Updates the real-time factor over the last [`RTF_WINDOW`].
    fn measure(&mut self) {
        let now = Instant::now();
        let sim = self.session.run().time();
        if !self.clock_running() {
            self.rtf = None;
            self.rtf_mark = None;
            return;
        }
        match self.rtf_mark {
            None => self.rtf_mark = Some((now, sim)),
            Some((wall, t)) => {
                let span = now.duration_since(wall).as_secs_f64();
                if span >= RTF_WINDOW {
                    self.rtf = Some((sim - t) / span);
                    self.rtf_mark = Some((now, sim));
                }
            }
        }
    }

    fn publish(&mut self) {
        self.version += 1;
        self.dirty = false;
        self.last_publish = Instant::now();
        let running = self.running && self.pacing != Pacing::Lockstep;
        let snapshot =
            Arc::new(
                self.session
                    .snapshot(self.version, self.pacing, running, self.rtf),
            );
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

    fn restart_clock(&mut self) {
        self.anchor = None;
        self.rtf_mark = None;
        self.rtf = None;
    }

    /// A command as it arrives: a reset or a load cancels what is queued;
    /// anything else waits behind a queued step, or is applied now.
    fn handle(&mut self, command: Command, answer: Answer) {
        self.dirty = true;
        match command {
            Command::Reset | Command::Load(_) => {
                for p in self.pending.drain(..) {
                    let (name, a) = match p {
                        Pending::Step(_, a) => ("step", a),
                        Pending::Command(c, a) => (c.name(), a),
                    };
                    let e = CommandError::refused(name, "cancelled by a reset");
                    self.answered.push((a, Err(e)));
                }
                self.restart_clock();
                let result = self.session.apply(command);
                self.answered.push((answer, result));
            }
            other if !self.pending.is_empty() => {
                self.pending.push_back(Pending::Command(other, answer));
            }
            other => self.apply(other, answer),
        }
    }

    /// Applies a command now (a step: starts it, at the queue's front).
    fn apply(&mut self, command: Command, answer: Answer) {
        let name = command.name();
        self.dirty = true;
        let result = match command {
            Command::Play => {
                if self.pacing == Pacing::Lockstep {
                    Err(CommandError::refused(
                        name,
                        "the session is in lockstep: set a speed (or fastest) first",
                    ))
                } else {
                    self.running = true;
                    self.restart_clock();
                    Ok(Reply::Ok)
                }
            }
            Command::Pause => {
                self.running = false;
                self.restart_clock();
                Ok(Reply::Ok)
            }
            Command::Speed { speed } => {
                match check_range(name, "speed", speed, SPEED_RANGE.0, SPEED_RANGE.1) {
                    Ok(speed) => {
                        self.set_pacing(Pacing::RealTime { speed });
                        Ok(Reply::Ok)
                    }
                    Err(e) => Err(e),
                }
            }
            Command::Fastest => {
                self.set_pacing(Pacing::Fastest);
                Ok(Reply::Ok)
            }
            Command::Lockstep => {
                self.set_pacing(Pacing::Lockstep);
                self.running = false;
                Ok(Reply::Ok)
            }
            Command::Step { ticks } => {
                if !(1..=MAX_STEP_TICKS).contains(&ticks) {
                    Err(CommandError::new(
                        name,
                        "ticks",
                        format!("must be a whole number in [1, {MAX_STEP_TICKS}], got {ticks}"),
                    ))
                } else if self.session.run().has_ended() {
                    Err(CommandError::refused(
                        name,
                        "the run has ended (see the status); reset to fly again",
                    ))
                } else {
                    self.running = false;
                    self.restart_clock();
                    self.pending.push_front(Pending::Step(ticks, answer));
                    return;
                }
            }
            other => self.session.apply(other),
        };
        self.answered.push((answer, result));
    }

    fn set_pacing(&mut self, pacing: Pacing) {
        self.pacing = pacing;
        self.restart_clock();
    }
}
