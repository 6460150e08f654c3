//! The world engine as this crate speaks to it: every name the MAVLink
//! side takes from the world engine, in one place. A front end is
//! an adapter over the world: it translates the world's vocabulary, it
//! does not add its own, and when the engine is renamed or reshaped this
//! is the file the MAVLink side follows it in.

pub(crate) use quatcopter_core::sim::FailingSensor;
pub(crate) use quatcopter_world::mission::MAX_ITEMS as MAX_MISSION_ITEMS;
pub(crate) use quatcopter_world::snapshot::{BatteryView, FailureView};
pub(crate) use quatcopter_world::{
    Command, CommandError, FlightMode as Mode, Handle, LandedState, MissionItem, ParamValue,
    Parameter, Reply, Setpoint, Snapshot,
};
