//! The page, embedded in the binary: it needs no network.

/// The page (`web/live.html`).
pub const LIVE_HTML: &str = include_str!("../web/live.html");
/// Its script (`web/live.js`): the live source, charts and controls.
pub const LIVE_JS: &str = include_str!("../web/live.js");
/// Its stylesheet (`web/live.css`).
pub const LIVE_CSS: &str = include_str!("../web/live.css");
/// The 3-D renderer replay.html uses (`crates/replay/web/renderer.js`).
pub const RENDERER_JS: &str = quatcopter_replay::RENDERER_JS;
