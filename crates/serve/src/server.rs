//! The server: one world, its catalog, the routes, started on a tokio
//! runtime.

use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

use axum::extract::ws::Utf8Bytes;
use quatcopter_replay::{SceneObject, VehicleGeometry};
use quatcopter_scenario::Scenario;
use quatcopter_world::{Engine, Handle, Options, Pacing, World};
use serde::Serialize;
use tokio::sync::watch;

use crate::catalog::Catalog;

/// How `quatcopter serve` starts.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// The world flown first (its first vehicle's scenario named as the
    /// catalog lists it).
    pub world: World,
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
pub struct JsonFrame {
    /// `{"type": "snapshot", ...}`.
    pub text: Utf8Bytes,
    /// Its scenario's name.
    pub scenario: Arc<str>,
}

/// What every route shares.
pub struct AppState {
    /// The world.
    pub live: Handle,
    /// Scenarios on offer.
    pub catalog: Catalog,
    /// The latest snapshot as JSON.
    pub frames: watch::Receiver<JsonFrame>,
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

fn frame(snapshot: &quatcopter_world::Snapshot) -> JsonFrame {
    let text = serde_json::to_string(&Tagged {
        kind: "snapshot",
        snapshot,
    })
    .unwrap_or_else(|e| format!(r#"{{"type":"error","message":"{e}"}}"#));
    JsonFrame {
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
    /// The world, or what was started on it.
    #[error("{0}")]
    World(String),
    /// The address.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// The OS's reason (`AddrInUse`: another server has it).
        source: std::io::Error,
    },
    /// The runtime or the listener.
    #[error("server: {0}")]
    Io(#[from] std::io::Error),
}

/// A started server.
pub struct Server {
    /// Where it listens.
    pub addr: SocketAddr,
    /// Its shared state (the world's handle, for tests).
    pub state: Arc<AppState>,
    listener: tokio::net::TcpListener,
}

impl Server {
    /// Starts the world and binds the address (nothing is served until
    /// [`Server::run`]).
    ///
    /// # Errors
    /// An unreadable folder, a bad speed, an address that cannot be bound.
    pub async fn bind(config: ServerConfig) -> Result<Self, ServeError> {
        let catalog = Catalog::new(&config.folders)?;
        let scene = Scene::new(config.world.name(), config.world.scenario());
        let engine = Engine::spawn(
            config.world,
            Options {
                pacing: config.pacing,
                ..Options::default()
            },
        )
        .map_err(|e| ServeError::World(e.to_string()))?;
        let live = engine.handle();
        let (tx, frames) = watch::channel(frame(&live.latest()));
        live.subscribe(Box::new(move |s| {
            tx.send_replace(frame(s));
        }));
        let addr = SocketAddr::new(config.bind, config.port);
        let listener = tokio::net::TcpListener::bind(addr)
            .await
            .map_err(|source| ServeError::Bind { addr, source })?;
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

/// What a front end learns once the server listens: where, and the world
/// (to start another front end on it, as `--mavlink` starts a MAVLink
/// vehicle).
#[derive(Debug)]
pub struct Listening<'a> {
    /// The address bound.
    pub addr: SocketAddr,
    /// The page's address (`http://HOST:PORT/`).
    pub url: String,
    /// Whether only this machine can reach it.
    pub loopback: bool,
    /// The first vehicle's scenario.
    pub scenario: &'a str,
    /// The world.
    pub live: &'a Handle,
}

/// The page's address for a server bound to `addr`.
fn url(addr: SocketAddr) -> String {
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
    format!("http://{host}:{}/", addr.port())
}

/// Serves `config` until the process ends: binds, calls `started` once it
/// listens (what it returns is kept while the server serves), then serves.
/// Nothing is printed here: `started` says where, if its front end prints.
///
/// # Errors
/// What [`Server::bind`] reports, or `started`'s error.
pub fn serve_with<T>(
    config: ServerConfig,
    started: impl FnOnce(&Listening<'_>) -> Result<T, String>,
) -> Result<(), ServeError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let scenario = config.world.name().to_owned();
        let loopback = config.bind.is_loopback();
        let server = Server::bind(config).await?;
        let _kept = started(&Listening {
            addr: server.addr,
            url: url(server.addr),
            loopback,
            scenario: &scenario,
            live: &server.state.live,
        })
        .map_err(ServeError::World)?;
        server.run().await
    })
}
