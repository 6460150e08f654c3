//! The link layer: where the vehicle talks ([`Endpoint`]s), the sockets
//! and connections behind them ([`transport`]), the queue the receiving
//! threads fill ([`inbox`]) and the open links a service answers on
//! ([`links`], each link's peers in [`peers`]).
//!
//! It moves frames and knows nothing of what a message means: it parses
//! and writes MAVLink frames, remembers who sent on which link, and carries
//! in order, unopened, what the services post to themselves (their answers
//! from the world). The services (`crate::services`) sit above it; nothing
//! here imports them.

pub mod endpoint;
pub(crate) mod inbox;
pub(crate) mod links;
pub(crate) mod peers;
pub(crate) mod transport;

pub use endpoint::Endpoint;
