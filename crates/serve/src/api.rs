//! The JSON API shared by the WebSocket and `POST /api/command`
//! (`docs/live-api.md`): a request is a JSON object with a `command` (and
//! an optional `id`, echoed back); the answer is `{"type": "reply", "ok":
//! true, ...}` or `{"type": "reply", "ok": false, "error": {"command",
//! "field", "message"}}`. World commands are [`quatcopter_world::Command`],
//! for the first vehicle unless the request names another (`"vehicle"`: an
//! index or a name); the server adds `load_scenario`, `scenarios`, `scene`
//! and `state`.

use std::sync::Arc;

use quatcopter_world::{Command, CommandError, Loaded, Reply, VehicleKey};
use serde::Serialize;
use serde_json::{Map, Value};

use crate::server::{AppState, Scene};

/// Requests larger than this are refused, bytes.
pub const MAX_REQUEST: usize = 64 * 1024;

/// The answer to one request.
#[derive(Debug, Serialize)]
pub struct ApiAnswer {
    #[serde(rename = "type")]
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    id: Option<Value>,
    ok: bool,
    #[serde(flatten)]
    body: Body,
}

#[derive(Debug, Serialize)]
#[serde(untagged)]
enum Body {
    Reply(Reply),
    Value(Value),
    Error { error: CommandError },
}

impl ApiAnswer {
    fn error(id: Option<Value>, error: CommandError) -> Self {
        Self {
            kind: "reply",
            id,
            ok: false,
            body: Body::Error { error },
        }
    }

    fn value(id: Option<Value>, reply: &'static str, key: &str, value: Value) -> Self {
        let mut m = Map::new();
        m.insert("reply".into(), Value::String(reply.into()));
        m.insert(key.into(), value);
        Self {
            kind: "reply",
            id,
            ok: true,
            body: Body::Value(Value::Object(m)),
        }
    }

    /// Whether the request was done.
    #[must_use]
    pub fn is_ok(&self) -> bool {
        self.ok
    }

    /// As JSON text.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            format!(r#"{{"type":"reply","ok":false,"error":{{"command":"","field":"","message":"{e}"}}}}"#)
        })
    }
}

fn bad(message: impl Into<String>) -> CommandError {
    CommandError::new("", "request", message)
}

/// Sends `command` to the world (for the first vehicle) and waits
/// (asynchronously) for its reply.
pub async fn request(state: &AppState, command: Command) -> Result<Reply, CommandError> {
    request_to(state, VehicleKey::default(), command).await
}

/// Sends `command` for the vehicle `vehicle` names and waits
/// (asynchronously) for its reply.
pub async fn request_to(
    state: &AppState,
    vehicle: VehicleKey,
    command: Command,
) -> Result<Reply, CommandError> {
    let name = command.name();
    let (tx, rx) = tokio::sync::oneshot::channel();
    state.live.submit_to(
        vehicle,
        command,
        Box::new(move |r| {
            let _ = tx.send(r);
        }),
    );
    rx.await
        .unwrap_or_else(|_| Err(CommandError::refused(name, "the world has stopped")))
}

/// Answers one request given as JSON text.
pub async fn handle(state: &Arc<AppState>, text: &str) -> ApiAnswer {
    if text.len() > MAX_REQUEST {
        return ApiAnswer::error(
            None,
            bad(format!(
                "is {} bytes; requests are at most {MAX_REQUEST}",
                text.len()
            )),
        );
    }
    let value: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => return ApiAnswer::error(None, bad(format!("is not JSON: {e}"))),
    };
    let Value::Object(mut map) = value else {
        return ApiAnswer::error(
            None,
            bad(r#"must be a JSON object such as {"command": "pause"}"#),
        );
    };
    let id = map.remove("id");
    let Some(Value::String(name)) = map.get("command").cloned() else {
        return ApiAnswer::error(
            id,
            bad(r#"has no "command" (a string such as "pause", "go_to", "load_scenario")"#),
        );
    };
    let vehicle = match map.remove("vehicle") {
        None => VehicleKey::default(),
        Some(v) => match serde_json::from_value::<VehicleKey>(v) {
            Ok(k) => k,
            Err(_) => {
                return ApiAnswer::error(
                    id,
                    CommandError::new(
                        &name,
                        "vehicle",
                        "must be a vehicle's index (0: the first) or its name",
                    ),
                );
            }
        },
    };
    match name.as_str() {
        "scenarios" => ApiAnswer::value(
            id,
            "scenarios",
            "scenarios",
            serde_json::to_value(state.catalog.entries()).unwrap_or(Value::Null),
        ),
        "state" => ApiAnswer::value(
            id,
            "state",
            "state",
            serde_json::to_value(&*state.live.latest()).unwrap_or(Value::Null),
        ),
        "scene" => ApiAnswer::value(
            id,
            "scene",
            "scene",
            serde_json::to_value(&*state.scene()).unwrap_or(Value::Null),
        ),
        "load_scenario" => load(state, id, vehicle, &map).await,
        _ => match serde_json::from_value::<Command>(Value::Object(map)) {
            Err(e) => ApiAnswer::error(id, CommandError::new(&name, "request", e.to_string())),
            Ok(command) => match request_to(state, vehicle, command).await {
                Ok(reply) => ApiAnswer {
                    kind: "reply",
                    id,
                    ok: true,
                    body: Body::Reply(reply),
                },
                Err(e) => ApiAnswer::error(id, e),
            },
        },
    }
}

async fn load(
    state: &Arc<AppState>,
    id: Option<Value>,
    vehicle: VehicleKey,
    map: &Map<String, Value>,
) -> ApiAnswer {
    const C: &str = "load_scenario";
    if let Some(k) = map.keys().find(|k| *k != "command" && *k != "name") {
        return ApiAnswer::error(
            id,
            CommandError::new(
                C,
                k.as_str(),
                "is not a field of load_scenario (only `name`)",
            ),
        );
    }
    let Some(Value::String(name)) = map.get("name") else {
        return ApiAnswer::error(
            id,
            CommandError::new(C, "name", "must be a scenario's name (see `scenarios`)"),
        );
    };
    let catalog = state.catalog.clone();
    let name = name.clone();
    let loaded = tokio::task::spawn_blocking(move || catalog.load(&name)).await;
    let (name, scenario) = match loaded {
        Ok(Ok(s)) => s,
        Ok(Err(message)) => return ApiAnswer::error(id, CommandError::new(C, "name", message)),
        Err(e) => return ApiAnswer::error(id, CommandError::refused(C, e.to_string())),
    };
    state.set_scene(Scene::new(&name, &scenario));
    match request_to(
        state,
        vehicle,
        Command::Load(Box::new(Loaded {
            name: name.clone(),
            scenario,
        })),
    )
    .await
    {
        Ok(_) => ApiAnswer::value(id, "loaded", "scenario", Value::String(name)),
        Err(e) => ApiAnswer::error(id, e),
    }
}
