//! One control step of a built scheme.

use nalgebra::{UnitQuaternion, Vector3};

use super::Scheme;
use super::block::Block;
use super::library::math::sum;
use super::types::{get1, get3, get4, getq, put3, put4, putq};
use crate::control::ControlOutput;
use crate::dynamics::State;
use crate::math::EulerZyx;
use crate::trajectory::{PathPoint, Reference};

/// Copies `width` slots from `from` to `to` (`to` after `from` or apart).
#[inline]
fn copy(s: &mut [f64], from: usize, to: usize, width: usize) {
    s.copy_within(from..from + width, to);
}

/// `width` components at `at`, as an array (so that a block can write while
/// reading).
#[inline]
fn read(s: &[f64], at: usize, width: usize) -> [f64; 4] {
    let mut v = [0.0; 4];
    v[..width].copy_from_slice(&s[at..at + width]);
    v
}

impl Scheme {
    /// One control step at time `time` (s): the blocks in order, then the
    /// unit delays take their inputs. Returns the output block's signals as
    /// a [`ControlOutput`]:
    ///
    /// - `voltages` from its `voltages` input;
    /// - every other field from the input of the same name when it is
    ///   connected; otherwise zero (identity for `attitude_d`, `false` for
    ///   `saturated`);
    /// - `acceleration_d` only while the trajectory gives a path (as the
    ///   preset cascade), else `None`; `euler_d` only when `roll_d`,
    ///   `pitch_d` and `yaw_d` are all connected.
    pub fn compute(&mut self, time: f64, reference: &Reference, state: &State) -> ControlOutput {
        let s = &mut self.signals[..];
        for &n in self.order.iter() {
            let node = &mut self.nodes[n];
            let i = &node.inputs;
            let o = &node.outputs;
            let w = node.width;
            match &mut node.block {
                Block::Sensor => {
                    put3(s, o[0], &state.position_i);
                    put3(s, o[1], &state.velocity_i);
                    putq(s, o[2], &state.attitude_ib);
                    put3(s, o[3], &state.rates_b);
                    put4(s, o[4], &state.rotor_speeds);
                }
                Block::Trajectory => write_reference(s, o, reference, state),
                Block::Clock => s[o[0]] = time,
                Block::Output => {}
                Block::PositionControl(b) => {
                    let a = b.output(
                        &get3(s, i[0]),
                        &get3(s, i[1]),
                        get3(s, i[2]),
                        get3(s, i[3]),
                        get3(s, i[4]),
                    );
                    put3(s, o[0], &a);
                }
                Block::ThrustTilt(b) => {
                    let tt = b.output(&get3(s, i[0]), get1(s, i[1]));
                    s[o[0]] = tt.thrust;
                    s[o[1]] = tt.roll;
                    s[o[2]] = tt.pitch;
                }
                Block::DesiredAttitude => {
                    let q = crate::control::desired_attitude(s[i[0]], s[i[1]], s[i[2]]);
                    putq(s, o[0], &q);
                }
                Block::AttitudeControl(b) => {
                    let (e, tau) = b.output(
                        &getq(s, i[0]),
                        &get3(s, i[1]),
                        &getq(s, i[2]),
                        &get3(s, i[3]),
                    );
                    put3(s, o[0], &e);
                    put3(s, o[1], &tau);
                }
                Block::QuaternionError(kind) => {
                    let e = crate::control::attitude_error(*kind, &getq(s, i[0]), &getq(s, i[1]));
                    put3(s, o[0], &e);
                }
                Block::Mixer(m) => {
                    let mixed = m.mix(&crate::vehicle::Wrench {
                        thrust: s[i[0]],
                        torque_b: get3(s, i[1]),
                    });
                    put4(s, o[0], &mixed.rotor_speeds_d);
                    s[o[1]] = if mixed.saturated { 1.0 } else { 0.0 };
                }
                Block::Actuator(b) => {
                    let u = b.output(&get4(s, i[0]), &get4(s, i[1]));
                    put4(s, o[0], &u);
                }
                Block::Weight(b) => s[o[0]] = b.thrust(s[i[0]]),
                Block::Constant(v) => s[o[0]..o[0] + w].copy_from_slice(v.as_slice()),
                Block::Gain(k) => {
                    for c in 0..w {
                        s[o[0] + c] = *k * s[i[0] + c];
                    }
                }
                Block::Sum(signs) => {
                    for c in 0..w {
                        s[o[0] + c] = sum(signs, i.iter().map(|&at| s[at + c]));
                    }
                }
                Block::Product => {
                    // A scalar factor broadcasts: its stride is 0.
                    let (a, b) = (i[0], i[1]);
                    let wa = usize::from(!node.scalar_in[0]);
                    let wb = usize::from(!node.scalar_in[1]);
                    for c in 0..w {
                        s[o[0] + c] = s[a + c * wa] * s[b + c * wb];
                    }
                }
                Block::Saturation(b) => {
                    for c in 0..w {
                        s[o[0] + c] = b.apply(s[i[0] + c]);
                    }
                }
                Block::DeadZone(b) => {
                    for c in 0..w {
                        s[o[0] + c] = b.apply(s[i[0] + c]);
                    }
                }
                Block::RateLimiter(b) => {
                    let u = read(s, i[0], w);
                    b.step(&u[..w], &mut s[o[0]..o[0] + w]);
                }
                Block::LowPass(b) => {
                    let u = read(s, i[0], w);
                    b.step(&u[..w], &mut s[o[0]..o[0] + w]);
                }
                Block::Pid(b) => {
                    let u = read(s, i[0], w);
                    b.step(&u[..w], &mut s[o[0]..o[0] + w]);
                }
                Block::UnitDelay(d, _) => s[o[0]..o[0] + w].copy_from_slice(&d.output()[..w]),
                Block::Switch(b) => {
                    let from = if b.is_on(s[i[2]]) { i[0] } else { i[1] };
                    copy(s, from, o[0], w);
                }
                Block::TimeSwitch(b) => {
                    let from = if b.is_after(time) { i[1] } else { i[0] };
                    copy(s, from, o[0], w);
                }
                Block::Step(b) => s[o[0]] = b.at(time),
                Block::Ramp(b) => s[o[0]] = b.at(time),
                Block::Sine(b) => s[o[0]] = b.at(time),
                Block::Schedule(b, _) => b.at(time, &mut s[o[0]..o[0] + w]),
                Block::Mux(_) => {
                    for (c, &at) in i.iter().enumerate() {
                        s[o[0] + c] = s[at];
                    }
                }
                Block::Demux(_) => {
                    for (c, &at) in o.iter().enumerate() {
                        s[at] = s[i[0] + c];
                    }
                }
            }
        }
        for &n in self.delays.iter() {
            let node = &mut self.nodes[n];
            if let Block::UnitDelay(d, _) = &mut node.block {
                d.update(&s[node.inputs[0]..node.inputs[0] + node.width]);
            }
        }
        let mut k = 0;
        for &(at, width) in &self.probes {
            self.probe_values[k..k + width].copy_from_slice(&s[at..at + width]);
            k += width;
        }
        self.output(reference)
    }

    /// The output block's inputs as a [`ControlOutput`] (see [`Self::compute`]).
    fn output(&self, reference: &Reference) -> ControlOutput {
        let s = &self.signals;
        let t = &self.telemetry;
        let v3 = |k: usize| t[k].map_or_else(Vector3::zeros, |at| get3(s, at));
        let one = |k: usize| t[k].map_or(0.0, |at| s[at]);
        let euler_d = match (t[3], t[4], t[5]) {
            (Some(r), Some(p), Some(y)) => Some(EulerZyx {
                roll: s[r],
                pitch: s[p],
                yaw: s[y],
            }),
            _ => None,
        };
        ControlOutput {
            acceleration_d: match reference {
                Reference::Path(_) | Reference::Velocity(_) => t[1].map(|at| get3(s, at)),
                Reference::Attitude(_) | Reference::Rates(_) => None,
            },
            thrust_d: one(2),
            euler_d,
            attitude_d: t[6].map_or_else(UnitQuaternion::identity, |at| getq(s, at)),
            rates_d: v3(7),
            attitude_error: v3(8),
            torque_d: v3(9),
            rotor_speeds_d: t[10].map_or_else(nalgebra::Vector4::zeros, |at| get4(s, at)),
            saturated: one(11) != 0.0,
            voltages: t[0].map_or_else(nalgebra::Vector4::zeros, |at| get4(s, at)),
        }
    }
}

/// The `trajectory` block's outputs (see [`Block::Trajectory`]). A
/// velocity reference is a path point at the sensed position (no position
/// error), a rates reference an attitude point at the sensed attitude (no
/// attitude error).
#[inline]
fn write_reference(s: &mut [f64], o: &[usize], reference: &Reference, sensed: &State) {
    let path = |s: &mut [f64], p: &PathPoint| {
        put3(s, o[0], &p.position);
        put3(s, o[1], &p.velocity);
        put3(s, o[2], &p.acceleration);
        s[o[3]] = p.yaw;
        s[o[4]] = 0.0;
        s[o[5]] = 0.0;
        putq(s, o[6], &UnitQuaternion::identity());
        put3(s, o[7], &Vector3::zeros());
        s[o[8]] = 0.0;
        s[o[9]] = 1.0;
    };
    match reference {
        Reference::Path(p) => path(s, p),
        Reference::Velocity(v) => path(
            s,
            &PathPoint {
                position: sensed.position_i,
                velocity: v.velocity,
                acceleration: v.acceleration,
                yaw: v.yaw,
            },
        ),
        Reference::Rates(r) => {
            let z = Vector3::zeros();
            put3(s, o[0], &z);
            put3(s, o[1], &z);
            put3(s, o[2], &z);
            s[o[3]] = 0.0;
            s[o[4]] = 0.0;
            s[o[5]] = 0.0;
            putq(s, o[6], &sensed.attitude_ib);
            put3(s, o[7], &r.rates_b);
            s[o[8]] = r.thrust_to_weight;
            s[o[9]] = 0.0;
        }
        Reference::Attitude(a) => {
            let z = Vector3::zeros();
            put3(s, o[0], &z);
            put3(s, o[1], &z);
            put3(s, o[2], &z);
            let e = a.euler.unwrap_or(EulerZyx {
                roll: 0.0,
                pitch: 0.0,
                yaw: 0.0,
            });
            s[o[3]] = e.yaw;
            s[o[4]] = e.roll;
            s[o[5]] = e.pitch;
            putq(s, o[6], &a.attitude);
            put3(s, o[7], &a.rates_b);
            s[o[8]] = a.thrust_to_weight;
            s[o[9]] = 0.0;
        }
    }
}
