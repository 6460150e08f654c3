//! One WebSocket client: the latest snapshot at display rate (a client that
//! reads slowly skips frames: only the latest is ever waiting for it), the
//! scene when the scenario changes, and an answer to every message.

use std::sync::Arc;
use std::time::Duration;

use axum::extract::ws::{Message, WebSocket};
use futures_util::{SinkExt, StreamExt};
use tokio::sync::mpsc;

use crate::api;
use crate::server::AppState;

/// A client that does not take a message within this long is dropped.
pub const SEND_TIMEOUT: Duration = Duration::from_secs(10);
/// Answers waiting to be sent to one client, at most (then its requests
/// wait: a client that sends without reading slows only itself).
pub const ANSWER_QUEUE: usize = 64;

fn scene_message(state: &AppState) -> Message {
    Message::Text(
        serde_json::to_string(&*state.scene())
            .unwrap_or_default()
            .into(),
    )
}

/// Sends one message, waiting at most [`SEND_TIMEOUT`]: whether it went.
async fn put(out: &mut futures_util::stream::SplitSink<WebSocket, Message>, m: Message) -> bool {
    matches!(
        tokio::time::timeout(SEND_TIMEOUT, out.send(m)).await,
        Ok(Ok(()))
    )
}

/// Serves one client until it leaves, errs or stalls.
pub async fn client(socket: WebSocket, state: Arc<AppState>) {
    let (mut out, mut incoming) = socket.split();
    let (answers, mut to_send) = mpsc::channel::<String>(ANSWER_QUEUE);
    let mut frames = state.frames.clone();
    let writer_state = Arc::clone(&state);
    let writer = tokio::spawn(async move {
        let state = writer_state;
        let mut shown: Option<Arc<str>> = None;
        frames.mark_changed();
        loop {
            tokio::select! {
                // A frame before an answer when both wait: the world answers
                // a command once the snapshot showing its effect is out, so
                // the client sees that snapshot (and a new scenario's scene)
                // first.
                biased;
                changed = frames.changed() => {
                    if changed.is_err() {
                        break;
                    }
                    let frame = frames.borrow_and_update().clone();
                    if shown.as_deref() != Some(&*frame.scenario) {
                        if !put(&mut out, scene_message(&state)).await {
                            break;
                        }
                        shown = Some(frame.scenario);
                    }
                    if !put(&mut out, Message::Text(frame.text)).await {
                        break;
                    }
                }
                answer = to_send.recv() => {
                    let Some(answer) = answer else { break };
                    if !put(&mut out, Message::Text(answer.into())).await {
                        break;
                    }
                }
            }
        }
    });
    while let Some(Ok(message)) = incoming.next().await {
        let text = match message {
            Message::Text(t) => api::handle(&state, t.as_str()).await.to_json(),
            Message::Binary(_) => r#"{"type":"reply","ok":false,"error":{"command":"","field":"request","message":"binary messages are not understood: send JSON text"}}"#.to_owned(),
            Message::Close(_) => break,
            Message::Ping(_) | Message::Pong(_) => continue,
        };
        if answers.send(text).await.is_err() {
            break;
        }
    }
    writer.abort();
}
