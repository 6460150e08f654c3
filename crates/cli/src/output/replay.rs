//! `replay.html`: the run as a 3-D scene in one self-contained page.

use quatcopter_core::sim::Sample;
use quatcopter_replay::{Replay, VehicleGeometry};
use quatcopter_scenario::{Scenario, SceneObject};

/// Collects what the replay draws, one entry per log sample.
pub struct ReplayCollector {
    replay: Replay,
    last_desired: Option<[f64; 3]>,
}

impl ReplayCollector {
    pub fn new(title: &str, scenario: &Scenario, rows: usize) -> Self {
        let rotors = scenario.simulation.vehicle.rotors();
        let objects = scenario
            .objects
            .iter()
            .map(|o| match o {
                SceneObject::CircleCenter { position } => quatcopter_replay::SceneObject::Robot {
                    position: (*position).into(),
                    height: 1.0,
                },
                SceneObject::Marker { position, label } => quatcopter_replay::SceneObject::Marker {
                    position: (*position).into(),
                    label: label.clone(),
                },
            })
            .collect();
        Self {
            replay: Replay {
                title: title.to_owned(),
                time: Vec::with_capacity(rows),
                position: Vec::with_capacity(rows),
                attitude: Vec::with_capacity(rows),
                rotor_speeds: Vec::with_capacity(rows),
                desired_position: Vec::with_capacity(rows),
                wind: None,
                vehicle: VehicleGeometry {
                    arm: [rotors.lx(), rotors.ly()],
                    rotor_radius: 0.4 * rotors.lx().min(rotors.ly()),
                },
                objects,
                ghost_times: Vec::new(),
            },
            last_desired: None,
        }
    }

    pub fn push(&mut self, s: &Sample<'_>) {
        let r = &mut self.replay;
        let st = s.state;
        let q = st.attitude_ib.quaternion();
        let position: [f64; 3] = st.position_i.into();
        // While an attitude schedule flies there is no desired position: the
        // desired path holds its last point (or the vehicle's own, before any).
        let desired = s
            .reference
            .position()
            .map(|p| (*p).into())
            .or(self.last_desired)
            .unwrap_or(position);
        self.last_desired = Some(desired);
        r.time.push(s.time);
        r.position.push(position);
        r.attitude.push([q.w, q.i, q.j, q.k]);
        r.rotor_speeds.push(st.rotor_speeds.into());
        r.desired_position.push(desired);
    }

    /// The page, with ghost snapshots at eight evenly spaced times (the
    /// paper's numbered positions).
    pub fn render(mut self) -> Result<String, quatcopter_replay::ReplayError> {
        self.replay.ghost_times = self.replay.evenly_spaced_ghost_times(8);
        quatcopter_replay::render_html(&self.replay)
    }
}
