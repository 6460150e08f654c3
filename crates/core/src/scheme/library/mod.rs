//! The block library, by family. Each block is a small value type (its
//! parameters and, for the dynamic ones, its state) with a pure step
//! function, tested on its own; [`super::Block`] wraps them in one enum.
//!
//! - [`paper`]: the stages of the paper's Fig. 2, thin wrappers over the
//!   laws of [`crate::control`];
//! - [`math`]: gain, sum, product, saturation, dead zone (componentwise);
//! - [`dynamic`]: rate limiter, first-order low-pass, unit delay, PID with
//!   anti-windup (their state advances once per control step);
//! - [`sources`]: step, ramp, sine, schedule table (functions of time);
//! - [`routing`]: switches (by condition or by time), mux and demux.

pub mod dynamic;
pub mod math;
pub mod paper;
pub mod routing;
pub mod sources;
