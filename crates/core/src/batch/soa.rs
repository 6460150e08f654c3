//! The structure-of-arrays layout: vehicles in blocks of [`LANES`].
//!
//! A [`Block`] holds, for [`LANES`] vehicles side by side, the state, the
//! parameters the kernel reads (derived once, as the scalar types derive
//! them), the reference and voltages of the current step, and the per-lane
//! bookkeeping (time, status, trajectory, initial state, seed). Each field of
//! the state and parameters is a [`V`]: one `f64` per lane, contiguous.

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use super::VehicleStatus;
use super::lanes::{LANES, V};
use super::spec::VehicleSpec;
use super::stats::LaneStats;
use crate::dynamics::State;
use crate::trajectory::{Trajectory, Yaw};
use core::f64::consts::TAU;

/// The plant state of a block's lanes (the fields of [`State`]).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LaneState {
    /// `r`, m, inertial: x, y, z.
    pub p: [V; 3],
    /// `v`, m/s, inertial.
    pub v: [V; 3],
    /// `q`: w, x, y, z.
    pub q: [V; 4],
    /// `ω`, rad/s, body.
    pub w: [V; 3],
    /// `Ω1..Ω4`, rad/s.
    pub o: [V; 4],
}

/// Vehicle, environment, controller and circle parameters of a block's lanes.
///
/// Derived values are computed exactly as the scalar code computes them
/// (`k·ly` as the mixer forms it, `1/Ω_idle` as the actuator forms it, ...),
/// so that a lane reproduces the scalar arithmetic.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Params {
    /// `m`, kg.
    pub mass: V,
    /// `g`, m/s².
    pub gravity: V,
    /// `I` diagonal, kg m².
    pub inertia: [V; 3],
    /// `I⁻¹` diagonal.
    pub inverse_inertia: [V; 3],
    /// `k`, N/(rad/s)².
    pub k: V,
    /// `k·ly`.
    pub k_ly: V,
    /// `k·lx`.
    pub k_lx: V,
    /// `b`, N m/(rad/s)².
    pub b: V,
    /// `Ω_idle`, rad/s.
    pub idle: V,
    /// `1/Ω_idle`.
    pub inverse_idle: V,
    /// `t_c`, s.
    pub time_constant: V,
    /// `t_c k_m` of eq. (13).
    pub tk: V,
    /// `1 − t_c k_m`.
    pub one_minus_tk: V,
    /// `Ω_max²`.
    pub max_square: V,
    /// `K_pt`, `K_vt` per axis.
    pub kp_t: [V; 3],
    pub kv_t: [V; 3],
    /// `K_pr`, `K_vr` per axis.
    pub kp_r: [V; 3],
    pub kv_r: [V; 3],
    /// 1 where `r̈_d` is fed forward, 0 where not.
    pub feedforward: V,
    /// The divergence distance, m.
    pub divergence: V,
    /// 1 where the trajectory is a [`Circle`] (its reference is computed
    /// over the lanes), 0 elsewhere; then its centre, radius, altitude,
    /// `ω = 2π/T`, 1 where the yaw follows and the fixed yaw.
    pub circle: V,
    pub circle_center: [V; 2],
    pub circle_radius: V,
    pub circle_altitude: V,
    pub circle_rate: V,
    pub circle_follow: V,
    pub circle_yaw: V,
}

/// The reference of the current step, per lane.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LaneReference {
    /// The lane's time since its reset, s.
    pub time: V,
    /// 1 for a path point, 0 for an attitude point.
    pub is_path: V,
    /// `r_d`, `ṙ_d`, `r̈_d` (path lanes).
    pub r: [V; 3],
    pub v: [V; 3],
    pub a: [V; 3],
    /// `ψ_d`, rad (path lanes).
    pub yaw: V,
    /// `q_d` (attitude lanes): w, x, y, z.
    pub q: [V; 4],
    /// `ω_d`, rad/s, body (attitude lanes).
    pub w: [V; 3],
    /// Thrust over weight (attitude lanes).
    pub thrust_to_weight: V,
}

/// [`LANES`] vehicles.
#[derive(Debug, Clone)]
pub(crate) struct Block {
    pub state: LaneState,
    pub params: Params,
    pub reference: LaneReference,
    /// `U1..U4` of the last control step.
    pub voltages: [V; 4],
    /// Ticks each lane has flown since its last reset.
    pub tick: [u64; LANES],
    pub status: [VehicleStatus; LANES],
    pub trajectory: [Trajectory; LANES],
    pub initial: [State; LANES],
    pub seed: [u64; LANES],
    /// The run statistics since each lane's last reset.
    pub stats: LaneStats,
}

impl Block {
    /// A block of `specs` (1 to [`LANES`] of them); the lanes past the end
    /// repeat the last spec and are never read back.
    pub(crate) fn new(specs: &[VehicleSpec]) -> Self {
        debug_assert!(!specs.is_empty() && specs.len() <= LANES);
        let spec = |i: usize| &specs[i.min(specs.len() - 1)];
        let mut b = Self {
            state: LaneState::default(),
            params: Params::default(),
            reference: LaneReference::default(),
            voltages: [V::default(); 4],
            tick: [0; LANES],
            status: [VehicleStatus::Flying; LANES],
            trajectory: core::array::from_fn(|i| spec(i).trajectory.clone()),
            initial: core::array::from_fn(|i| spec(i).initial),
            seed: core::array::from_fn(|i| spec(i).seed),
            stats: LaneStats::default(),
        };
        for i in 0..LANES {
            b.set_params(i, spec(i));
            b.set_state(i, &spec(i).initial);
        }
        b
    }

    /// Writes lane `i`'s parameters.
    fn set_params(&mut self, i: usize, s: &VehicleSpec) {
        let p = &mut self.params;
        let v = &s.vehicle;
        let rotors = v.rotors();
        let motor = v.motor();
        let c = &s.controller;
        let k = rotors.thrust_coefficient();
        let tk = motor.time_constant() * c.motor_gain;
        p.mass.0[i] = v.mass();
        p.gravity.0[i] = s.environment.gravity();
        for a in 0..3 {
            p.inertia[a].0[i] = v.inertia()[a];
            p.inverse_inertia[a].0[i] = v.inverse_inertia()[a];
            p.kp_t[a].0[i] = c.position_gains.kp[a];
            p.kv_t[a].0[i] = c.position_gains.kv[a];
            p.kp_r[a].0[i] = c.attitude_gains.kp[a];
            p.kv_r[a].0[i] = c.attitude_gains.kv[a];
        }
        p.k.0[i] = k;
        p.k_ly.0[i] = k * rotors.ly();
        p.k_lx.0[i] = k * rotors.lx();
        p.b.0[i] = rotors.drag_coefficient();
        p.idle.0[i] = motor.idle_speed();
        p.inverse_idle.0[i] = 1.0 / motor.idle_speed();
        p.time_constant.0[i] = motor.time_constant();
        p.tk.0[i] = tk;
        p.one_minus_tk.0[i] = 1.0 - tk;
        p.max_square.0[i] = motor.max_speed() * motor.max_speed();
        p.feedforward.0[i] = f64::from(u8::from(c.acceleration_feedforward));
        p.divergence.0[i] = s.divergence_distance;
        if let Trajectory::Circle(c) = &s.trajectory {
            p.circle.0[i] = 1.0;
            p.circle_center[0].0[i] = c.center().x;
            p.circle_center[1].0[i] = c.center().y;
            p.circle_radius.0[i] = c.radius();
            p.circle_altitude.0[i] = c.altitude();
            p.circle_rate.0[i] = TAU / c.period();
            let (follow, yaw) = match c.yaw() {
                Yaw::Follow => (1.0, 0.0),
                Yaw::Fixed(y) => (0.0, y),
            };
            p.circle_follow.0[i] = follow;
            p.circle_yaw.0[i] = yaw;
        }
    }

    /// Writes lane `i`'s state.
    pub(crate) fn set_state(&mut self, i: usize, s: &State) {
        let st = &mut self.state;
        let q = s.attitude_ib.quaternion();
        for a in 0..3 {
            st.p[a].0[i] = s.position_i[a];
            st.v[a].0[i] = s.velocity_i[a];
            st.w[a].0[i] = s.rates_b[a];
        }
        st.q[0].0[i] = q.w;
        st.q[1].0[i] = q.i;
        st.q[2].0[i] = q.j;
        st.q[3].0[i] = q.k;
        for r in 0..4 {
            st.o[r].0[i] = s.rotor_speeds[r];
        }
    }

    /// Lane `i`'s state.
    pub(crate) fn get_state(&self, i: usize) -> State {
        let st = &self.state;
        let l = |v: &[V; 3]| Vector3::new(v[0].0[i], v[1].0[i], v[2].0[i]);
        State {
            position_i: l(&st.p),
            velocity_i: l(&st.v),
            attitude_ib: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
                st.q[0].0[i],
                st.q[1].0[i],
                st.q[2].0[i],
                st.q[3].0[i],
            )),
            rates_b: l(&st.w),
            rotor_speeds: Vector4::new(st.o[0].0[i], st.o[1].0[i], st.o[2].0[i], st.o[3].0[i]),
        }
    }

    /// Lane `i`'s voltages of the last control step.
    pub(crate) fn get_voltages(&self, i: usize) -> Vector4<f64> {
        Vector4::from_fn(|r, _| self.voltages[r].0[i])
    }

    /// Puts lane `i` at `state`, time 0, flying, its statistics cleared.
    pub(crate) fn reset_lane(&mut self, i: usize, state: &State) {
        self.set_state(i, state);
        self.tick[i] = 0;
        self.status[i] = VehicleStatus::Flying;
        self.stats.reset_lane(i);
    }
}
