//! The HTTP routes: the page and its assets, the JSON API, the downloads.
//!
//! - `GET /` the page; `GET /assets/{renderer.js, live.js, live.css}`;
//! - `GET /ws` the WebSocket (snapshots, scene, commands);
//! - `POST /api/command` one request (as on the WebSocket);
//! - `GET /api/state`, `/api/scene`, `/api/scenarios`, `/api/parameters`;
//! - `GET /api/log.csv`, `/api/replay.html`: what was flown since the reset.

use std::sync::Arc;

use axum::Router;
use axum::extract::{DefaultBodyLimit, State, WebSocketUpgrade};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use quatcopter_world::{Command, Reply};

use crate::api::{self, MAX_REQUEST};
use crate::assets;
use crate::download;
use crate::server::AppState;

/// The router over `state`.
pub fn router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(|| async { html(assets::LIVE_HTML) }))
        .route(
            "/assets/renderer.js",
            get(|| async { js(assets::RENDERER_JS) }),
        )
        .route("/assets/live.js", get(|| async { js(assets::LIVE_JS) }))
        .route("/assets/live.css", get(|| async { css(assets::LIVE_CSS) }))
        .route("/ws", get(ws))
        .route("/api/command", post(command))
        .route("/api/state", get(|s| json_of(s, r#"{"command":"state"}"#)))
        .route("/api/scene", get(|s| json_of(s, r#"{"command":"scene"}"#)))
        .route(
            "/api/scenarios",
            get(|s| json_of(s, r#"{"command":"scenarios"}"#)),
        )
        .route(
            "/api/parameters",
            get(|s| json_of(s, r#"{"command":"parameters"}"#)),
        )
        .route("/api/log.csv", get(log_csv))
        .route("/api/replay.html", get(replay_html))
        .layer(DefaultBodyLimit::max(MAX_REQUEST))
        .with_state(state)
}

fn with_type(content_type: &'static str, body: impl IntoResponse) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-store"),
        ],
        body,
    )
        .into_response()
}

fn html(body: &'static str) -> Response {
    with_type("text/html; charset=utf-8", body)
}

fn js(body: &'static str) -> Response {
    with_type("text/javascript; charset=utf-8", body)
}

fn css(body: &'static str) -> Response {
    with_type("text/css; charset=utf-8", body)
}

fn answer(a: &api::ApiAnswer) -> Response {
    let status = if a.is_ok() {
        StatusCode::OK
    } else {
        StatusCode::BAD_REQUEST
    };
    (status, with_type("application/json", a.to_json())).into_response()
}

async fn json_of(State(state): State<Arc<AppState>>, request: &'static str) -> Response {
    answer(&api::handle(&state, request).await)
}

async fn command(State(state): State<Arc<AppState>>, body: String) -> Response {
    answer(&api::handle(&state, &body).await)
}

async fn ws(State(state): State<Arc<AppState>>, upgrade: WebSocketUpgrade) -> Response {
    upgrade
        .max_message_size(MAX_REQUEST)
        .max_frame_size(MAX_REQUEST)
        .on_upgrade(move |socket| crate::ws::client(socket, state))
}

async fn recording(state: &AppState) -> Result<Box<quatcopter_world::Recording>, Response> {
    match api::request(state, Command::Recording).await {
        Ok(Reply::Recording(r)) => Ok(r),
        Ok(_) => Err((StatusCode::INTERNAL_SERVER_ERROR, "no recording").into_response()),
        Err(e) => Err((StatusCode::SERVICE_UNAVAILABLE, e.to_string()).into_response()),
    }
}

fn attachment(content_type: &'static str, name: &'static str, body: Vec<u8>) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CONTENT_DISPOSITION, name),
            (header::CACHE_CONTROL, "no-store"),
        ],
        body,
    )
        .into_response()
}

async fn log_csv(State(state): State<Arc<AppState>>) -> Response {
    let r = match recording(&state).await {
        Ok(r) => r,
        Err(e) => return e,
    };
    match tokio::task::spawn_blocking(move || download::log_csv(&r)).await {
        Ok(Ok(bytes)) => attachment(
            "text/csv; charset=utf-8",
            "attachment; filename=\"log.csv\"",
            bytes,
        ),
        Ok(Err(e)) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
    }
}

async fn replay_html(State(state): State<Arc<AppState>>) -> Response {
    let r = match recording(&state).await {
        Ok(r) => r,
        Err(e) => return e,
    };
    match tokio::task::spawn_blocking(move || download::replay_html(&r)).await {
        Ok(Ok(html)) => attachment(
            "text/html; charset=utf-8",
            "attachment; filename=\"replay.html\"",
            html.into_bytes(),
        ),
        Ok(Err(e)) => (StatusCode::CONFLICT, e).into_response(),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
    }
}
