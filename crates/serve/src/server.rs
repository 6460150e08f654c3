//! The server: one live session, its catalog, the routes, started on a
//! tokio runtime.

use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

use axum::extract::ws::Utf8Bytes;
use quatcopter_world::{Engine, Handle, Options, Pacing, Session};
use quatcopter_replay::{SceneObject, VehicleGeometry};
use quatcopter_scenario::Scenario;
use serde::Serialize;
use tokio::sync::watch;

use crate::catalog::Catalog;

/// How `quatcopter serve` starts.
#[derive(Debug, Clone)]
pub struct Config {
    /// The first scenario: its name (as the catalog lists it) and itself.
    pub scenario: (String, Scenario),
    /// Folders whose `.toml` files the scenario picker offers.
    pub folders: Vec<PathBuf>,
    /// Address to listen on (loopback unless asked).
    pub bind: IpAddr,
    /// Port (0: any free one).
    pub port: u16,
    /// The clock.
    pub pacing: Pacing,
}

/// What the page draws besides the flight: sent on connecting and when the
/// scenario changes.
#[derive(Debug, Clone, Serialize)]
pub struct Scene {
    #[serde(rename = "type")]
    kind: &'static str,
    /// The scenario's name.
    pub scenario: String,
    /// The vehicle as drawn.
    pub vehicle: VehicleGeometry,
    /// Scene objects.
    pub objects: Vec<SceneObject>,
    /// Whether the world has a ground (z = 0).
    pub ground: bool,
    /// The physics step, s.
    pub dt: f64,
    /// Log samples per simulated second (the recording's rate).
    pub log_rate: f64,
}

impl Scene {
    /// The scene of `scenario`.
    #[must_use]
    pub fn new(name: &str, scenario: &Scenario) -> Self {
        let (vehicle, objects) = quatcopter_files::replay::scene(scenario);
        let clock = scenario.simulation().clock();
        Self {
            kind: "scene",
            scenario: name.to_owned(),
            vehicle,
            objects,
            ground: scenario.simulation().environment().ground().is_some(),
            dt: clock.dt(),
            log_rate: 1.0 / (clock.dt() * clock.log_every() as f64),
        }
    }
}

/// One snapshot as JSON, for every WebSocket.
#[derive(Debug, Clone)]
pub struct Frame {
    /// `{"type": "snapshot", ...}`.
    pub text: Utf8Bytes,
    /// Its scenario's name.
    pub scenario: Arc<str>,
}

/// What every route shares.
pub struct AppState {
    /// The session.
    pub live: Handle,
    /// Scenarios on offer.
    pub catalog: Catalog,
    /// The latest snapshot as JSON.
    pub frames: watch::Receiver<Frame>,
    scene: Mutex<Arc<Scene>>,
    _engine: Engine,
}

impl AppState {
    /// The current scene.
    #[must_use]
    pub fn scene(&self) -> Arc<Scene> {
        Arc::clone(&self.scene.lock().unwrap_or_else(PoisonError::into_inner))
    }

    pub(crate) fn set_scene(&self, scene: Scene) {
        *self.scene.lock().unwrap_or_else(PoisonError::into_inner) = Arc::new(scene);
    }
}

#[derive(Serialize)]
struct Tagged<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    #[serde(flatten)]
    snapshot: &'a quatcopter_world::Snapshot,
}

fn frame(snapshot: &quatcopter_world::Snapshot) -> Frame {
    let text = serde_json::to_string(&Tagged {
        kind: "snapshot",
        snapshot,
    })
    .unwrap_or_else(|e| format!(r#"{{"type":"error","message":"{e}"}}"#));
    Frame {
        text: text.into(),
        scenario: snapshot.scenario.as_str().into(),
    }
}

/// Why the server could not start.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// A scenario folder.
    #[error(transparent)]
    Folder(#[from] crate::catalog::FolderError),
    /// The session.
    #[error("{0}")]
    Session(String),
    /// The address.
    #[error("cannot listen on {addr}: {source}{hint}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// The OS's reason.
        source: std::io::Error,
        /// What to try.
        hint: &'static str,
    },
    /// The runtime or the listener.
    #[error("server: {0}")]
    Io(#[from] std::io::Error),
}

/// A started server.
pub struct Server {
    /// Where it listens.
    pub addr: SocketAddr,
    /// Its shared state (the session's handle, for tests).
    pub state: Arc<AppState>,
    listener: tokio::net::TcpListener,
}

impl Server {
    /// Starts the session and binds the address (nothing is served until
    /// [`Server::run`]).
    ///
    /// # Errors
    /// An unreadable folder, a bad speed, an address that cannot be bound.
    pub async fn bind(config: Config) -> Result<Self, ServeError> {
        let catalog = Catalog::new(&config.folders)?;
        let (name, scenario) = config.scenario;
        let scene = Scene::new(&name, &scenario);
        let engine = Engine::spawn(
            Session::new(&name, scenario),
            Options {
                pacing: config.pacing,
                ..Options::default()
            },
        )
        .map_err(|e| ServeError::Session(e.to_string()))?;
        let live = engine.handle();
        let (tx, frames) = watch::channel(frame(&live.latest()));
        live.subscribe(Box::new(move |s| {
            tx.send_replace(frame(s));
        }));
        let addr = SocketAddr::new(config.bind, config.port);
        let listener = tokio::net::TcpListener::bind(addr)
            .await
            .map_err(|source| ServeError::Bind {
                addr,
                hint: if source.kind() == std::io::ErrorKind::AddrInUse {
                    " (another server has it: pick another --port, or --port 0 for any free one)"
                } else {
                    ""
                },
                source,
            })?;
        let addr = listener.local_addr()?;
        Ok(Self {
            addr,
            state: Arc::new(AppState {
                live,
                catalog,
                frames,
                scene: Mutex::new(Arc::new(scene)),
                _engine: engine,
            }),
            listener,
        })
    }

    /// Serves until the process ends.
    ///
    /// # Errors
    /// The listener's.
    pub async fn run(self) -> Result<(), ServeError> {
        let app = crate::routes::router(self.state);
        axum::serve(self.listener, app).await?;
        Ok(())
    }
}

/// `quatcopter serve`: binds, prints where, serves until the process ends.
///
/// # Errors
/// What [`Server::bind`] reports.
pub fn serve(config: Config) -> Result<(), ServeError> {
    serve_with(config, |_| Ok(()))
}

/// [`serve`], with `start` called on the session once it runs (another
/// front end on the same session, as `--mavlink` starts a MAVLink vehicle);
/// what it returns is kept while the server serves.
///
/// # Errors
/// What [`Server::bind`] reports, or `start`'s error.
pub fn serve_with<T>(
    config: Config,
    start: impl FnOnce(&Handle) -> Result<T, String>,
) -> Result<(), ServeError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let label = config.scenario.0.clone();
        let loopback = config.bind.is_loopback();
        let server = Server::bind(config).await?;
        let _started = start(&server.state.live).map_err(ServeError::Session)?;
        let addr = server.addr;
        let host = if addr.ip().is_unspecified() {
            "127.0.0.1".to_owned()
        } else {
            addr.ip().to_string()
        };
        let host = if host.contains(':') {
            format!("[{host}]")
        } else {
            host
        };
        println!(
            "quatcopter serve: flying {label}; open http://{host}:{}/",
            addr.port()
        );
        if loopback {
            println!("  listening on {addr}, this machine only (--bind ADDR to serve others)");
        } else {
            println!(
                "  listening on {addr}: reachable from other machines, with no authentication"
            );
        }
        println!("  the JSON API: docs/live-api.md; stop with Ctrl-C");
        server.run().await
    })
}
