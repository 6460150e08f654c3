//! # quatcopter-serve
//!
//! `quatcopter serve`: the live session ([`quatcopter_world`]) in a browser.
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

pub use server::{Config, ServeError, Server, serve, serve_with};

/// Reads a `--speed`: a number in [0.1, 10] (real time × it), `fastest` or
/// `lockstep`.
///
/// # Errors
/// Anything else, naming it.
///
/// ```
/// use quatcopter_world::Pacing;
/// assert_eq!(quatcopter_serve::pacing("2").unwrap(), Pacing::RealTime { speed: 2.0 });
/// assert_eq!(quatcopter_serve::pacing("fastest").unwrap(), Pacing::Fastest);
/// assert!(quatcopter_serve::pacing("20").unwrap_err().contains("[0.1, 10]"));
/// ```
pub fn pacing(text: &str) -> Result<quatcopter_world::Pacing, String> {
    use quatcopter_world::Pacing;
    let (lo, hi) = quatcopter_world::command::SPEED_RANGE;
    match text {
        "fastest" | "max" => Ok(Pacing::Fastest),
        "lockstep" => Ok(Pacing::Lockstep),
        _ => match text.parse::<f64>() {
            Ok(s) if s.is_finite() && (lo..=hi).contains(&s) => Ok(Pacing::RealTime { speed: s }),
            _ => Err(format!(
                "--speed `{text}`: expected a number in [{lo}, {hi}] (× real time), `fastest` or `lockstep`"
            )),
        },
    }
}
