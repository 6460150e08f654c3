//! The preset cascade ([`crate::control::Cascade`]) written as a scheme:
//! the paper's Fig. 2 from blocks, for benchmarks, tests and drawings.

use super::block::Block;
use super::graph::{BlockSpec, SchemeSpec, Wire, WireEnd};
use super::library::paper::{Actuator, AttitudeControl, PositionControl, ThrustTiltBlock, Weight};
use super::library::routing::{Criterion, Switch};
use super::types::{PortType, Value};
use crate::control::{CascadeConfig, Mixer};
use crate::environment::Environment;
use crate::vehicle::Vehicle;

/// Which references the scheme flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum References {
    /// Paths only: exactly Fig. 2 (`scenarios/paper-circle-scheme.toml`).
    Paths,
    /// Paths and attitude schedules, as the preset: switches on
    /// `trajectory.is_path` pick the schedule's thrust, attitude and rates
    /// when the trajectory gives one.
    PathsAndSchedules,
}

fn wire(from: &str, to: &str) -> Wire {
    Wire {
        from: WireEnd::parse(from).expect("block.port"),
        to: WireEnd::parse(to).expect("block.port"),
    }
}

/// The scheme of `config`'s cascade for `vehicle` in `environment`; built,
/// it computes what [`crate::control::Cascade::compute`] computes, bit for
/// bit (`tests/scheme.rs`), for a cascade without position-control limits
/// ([`CascadeConfig::limits`]: no block computes them; they are left out).
#[must_use]
pub fn cascade_spec(
    config: &CascadeConfig,
    vehicle: &Vehicle,
    environment: &Environment,
    references: References,
) -> SchemeSpec {
    let (mass, gravity) = (vehicle.mass(), environment.gravity());
    let mut blocks = vec![
        (
            "position",
            Block::PositionControl(PositionControl {
                gains: config.position_gains,
                feedforward: config.acceleration_feedforward,
            }),
        ),
        ("tilt", Block::ThrustTilt(ThrustTiltBlock { mass, gravity })),
        ("q_d", Block::DesiredAttitude),
        (
            "no_rate",
            Block::Constant(Value {
                ty: PortType::Vector3,
                data: [0.0; 4],
            }),
        ),
        (
            "attitude",
            Block::AttitudeControl(AttitudeControl {
                gains: config.attitude_gains,
                error: config.attitude_error,
                inertia: *vehicle.inertia(),
            }),
        ),
        (
            "mixer",
            Block::Mixer(Mixer::new(
                *vehicle.rotors(),
                vehicle.motor().max_speed(),
                config.allocation,
            )),
        ),
        (
            "actuator",
            Block::Actuator(Actuator {
                motor: *vehicle.motor(),
                gain: config.motor_gain,
            }),
        ),
        ("output", Block::Output),
    ];
    let mut wires = vec![
        wire("sensor.position", "position.position"),
        wire("sensor.velocity", "position.velocity"),
        wire("trajectory.position", "position.position_d"),
        wire("trajectory.velocity", "position.velocity_d"),
        wire("position.acceleration", "tilt.acceleration"),
        wire("trajectory.yaw", "tilt.yaw"),
        wire("tilt.roll", "q_d.roll"),
        wire("tilt.pitch", "q_d.pitch"),
        wire("trajectory.yaw", "q_d.yaw"),
        wire("sensor.attitude", "attitude.attitude"),
        wire("sensor.rates", "attitude.rates"),
        wire("attitude.torque", "mixer.torque"),
        wire("sensor.rotor_speeds", "actuator.rotor_speeds"),
        wire("mixer.rotor_speeds", "actuator.rotor_speeds_d"),
        wire("actuator.voltages", "output.voltages"),
        wire("position.acceleration", "output.acceleration_d"),
        wire("trajectory.yaw", "output.yaw_d"),
        wire("attitude.error", "output.attitude_error"),
        wire("attitude.torque", "output.torque_d"),
        wire("mixer.rotor_speeds", "output.rotor_speeds_d"),
        wire("mixer.saturated", "output.saturated"),
    ];
    if config.acceleration_feedforward {
        wires.push(wire("trajectory.acceleration", "position.acceleration_d"));
    }
    // The signals a schedule may replace: (name, from the path, from the schedule).
    let switched = [
        (
            "thrust",
            "tilt.thrust",
            "schedule_thrust.thrust",
            "output.thrust_d",
            "mixer.thrust",
        ),
        (
            "attitude_d",
            "q_d.attitude",
            "trajectory.attitude",
            "output.attitude_d",
            "attitude.attitude_d",
        ),
        (
            "rates_d",
            "no_rate.out",
            "trajectory.rates",
            "output.rates_d",
            "attitude.rates_d",
        ),
        (
            "roll_d",
            "tilt.roll",
            "trajectory.roll",
            "output.roll_d",
            "",
        ),
        (
            "pitch_d",
            "tilt.pitch",
            "trajectory.pitch",
            "output.pitch_d",
            "",
        ),
    ];
    match references {
        References::Paths => {
            for (_, path, _, out, inner) in switched {
                wires.push(wire(path, out));
                if !inner.is_empty() {
                    wires.push(wire(path, inner));
                }
            }
        }
        References::PathsAndSchedules => {
            blocks.push(("schedule_thrust", Block::Weight(Weight { mass, gravity })));
            wires.push(wire("trajectory.thrust_ratio", "schedule_thrust.ratio"));
            for (name, path, schedule, out, inner) in switched {
                blocks.push((
                    name,
                    Block::Switch(Switch {
                        criterion: Criterion::NonZero,
                    }),
                ));
                let out_port = format!("{name}.out");
                wires.push(wire(path, &format!("{name}.on")));
                wires.push(wire(schedule, &format!("{name}.off")));
                wires.push(wire("trajectory.is_path", &format!("{name}.control")));
                wires.push(wire(&out_port, out));
                if !inner.is_empty() {
                    wires.push(wire(&out_port, inner));
                }
            }
        }
    }
    SchemeSpec {
        blocks: blocks
            .into_iter()
            .map(|(name, block)| BlockSpec {
                name: name.into(),
                block,
            })
            .collect(),
        wires,
        probes: vec![],
    }
}
