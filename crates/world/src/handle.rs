//! The way to a running [`crate::Engine`]: a [`Handle`] sends commands
//! (each answered through its [`Answer`]) and reads the latest snapshot;
//! what it shares with the engine's thread (the channel's messages, the
//! latest snapshot and its subscribers) is defined here, below the engine.

use std::sync::mpsc::{Sender, channel};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::Duration;

use crate::command::{Command, Reply, VehicleKey};
use crate::error::CommandError;
use crate::snapshot::Snapshot;

/// The answer's way back to whoever asked.
pub type Answer = Box<dyn FnOnce(Result<Reply, CommandError>) + Send>;
/// A snapshot subscriber (called on the engine's thread: keep it short).
pub type Subscriber = Box<dyn Fn(&Arc<Snapshot>) + Send + Sync>;

pub(crate) enum Message {
    Command(VehicleKey, Command, Answer),
    Shutdown,
}

pub(crate) struct Shared {
    pub(crate) latest: Mutex<Arc<Snapshot>>,
    pub(crate) fresh: Condvar,
    pub(crate) subscribers: Mutex<Vec<Subscriber>>,
}

/// A way to talk to a running engine; cheap to clone, usable from any
/// thread.
#[derive(Clone)]
pub struct Handle {
    pub(crate) tx: Sender<Message>,
    pub(crate) shared: Arc<Shared>,
}

impl std::fmt::Debug for Handle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Handle").finish_non_exhaustive()
    }
}

impl Handle {
    /// Sends `command` for the first vehicle (or the world); `answer` is
    /// called (on the engine's thread) with its reply. When the engine has
    /// stopped, `answer` gets an error.
    pub fn submit(&self, command: Command, answer: Answer) {
        self.submit_to(VehicleKey::default(), command, answer);
    }

    /// As [`Handle::submit`], for the vehicle `vehicle` names.
    pub fn submit_to(&self, vehicle: VehicleKey, command: Command, answer: Answer) {
        let name = command.name();
        if let Err(e) = self.tx.send(Message::Command(vehicle, command, answer))
            && let Message::Command(_, _, answer) = e.0
        {
            answer(Err(CommandError::refused(name, "the world has stopped")));
        }
    }

    /// Sends `command` for the first vehicle (or the world) and waits for
    /// its reply.
    ///
    /// # Errors
    /// What the world says is wrong with it.
    pub fn request(&self, command: Command) -> Result<Reply, CommandError> {
        self.request_to(VehicleKey::default(), command)
    }

    /// As [`Handle::request`], for the vehicle `vehicle` names.
    ///
    /// # Errors
    /// No such vehicle, or what the world says is wrong with the command.
    pub fn request_to(&self, vehicle: VehicleKey, command: Command) -> Result<Reply, CommandError> {
        let name = command.name();
        let (tx, rx) = channel();
        self.submit_to(
            vehicle,
            command,
            Box::new(move |r| {
                let _ = tx.send(r);
            }),
        );
        rx.recv()
            .unwrap_or_else(|_| Err(CommandError::refused(name, "the world has stopped")))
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
