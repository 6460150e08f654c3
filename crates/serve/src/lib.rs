//! # quatcopter-serve
//!
//! `quatcopter serve`: the world ([`quatcopter_world`]) live in a browser.
//! A local HTTP + WebSocket server (axum on tokio) that serves the page
//! from the binary (the 3-D renderer of replay.html, fed live; strip
//! charts; controls), streams snapshots at display rate to every viewer,
//! and takes the JSON API's requests ([`api`], `docs/live-api.md`) on the
//! WebSocket and on `POST /api/command`. Downloads: `log.csv` and
//! `replay.html` of what was flown since the reset, by the writers
//! `quatcopter run` uses ([`download`]).
//!
//! The server keeps serving through garbage: a request that is not JSON,
//! not an object, an unknown command, a wrong field, a value out of range
//! gets an error naming it; requests are bounded ([`api::MAX_REQUEST`]);
//! a client that stalls skips frames and is dropped after
//! [`ws::SEND_TIMEOUT`].

pub mod api;
mod assets;
pub mod catalog;
pub mod download;
mod routes;
pub mod server;
pub mod ws;

pub use server::{Listening, ServeError, Server, ServerConfig, serve_with};
