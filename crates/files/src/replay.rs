//! `replay.html`: the run as a 3-D scene in one self-contained page.

use quatcopter_core::sim::Sample;
use quatcopter_core::trajectory::Trajectory;
use quatcopter_replay::{Replay, VehicleGeometry};
use quatcopter_scenario::{Scenario, SceneObject};

/// Collects what the replay draws, one entry per log sample.
pub struct ReplayCollector {
    replay: Replay,
    last_desired: Option<[f64; 3]>,
    ghosts: Option<Vec<f64>>,
}

/// The paper's numbered positions: for the circle every T/6 from t = 0 (its
/// Fig. 3); for the loop two during the approach and six through the turn
/// (its Fig. 4); `None` for the rest (evenly spaced).
pub fn paper_ghost_times(trajectory: &Trajectory, duration: f64) -> Option<Vec<f64>> {
    let times: Vec<f64> = match trajectory {
        Trajectory::Circle(c) => (0..6).map(|k| f64::from(k) * c.period() / 6.0).collect(),
        Trajectory::Loop(l) => {
            let (t1, t2) = (l.approach_time(), l.turn_end());
            [0.0, 0.5 * t1]
                .into_iter()
                .chain((0..6).map(|k| t1 + f64::from(k) * (t2 - t1) / 5.0))
                .collect()
        }
        Trajectory::Mission(m) => {
            let offset = m.path_offset();
            return paper_ghost_times(m.path(), duration - offset)
                .map(|t| t.into_iter().map(|t| t + offset).collect());
        }
        Trajectory::Hover(_) | Trajectory::Waypoints(_) | Trajectory::Setpoint(_) => return None,
    };
    Some(times.into_iter().filter(|&t| t <= duration).collect())
}

impl ReplayCollector {
    pub fn new(title: &str, scenario: &Scenario, rows: usize) -> Self {
        let rotors = scenario.simulation().vehicle.rotors();
        let objects = scenario
            .objects()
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
            ghosts: paper_ghost_times(
                &scenario.simulation().trajectory,
                scenario.simulation().clock.duration(),
            ),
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
        if let Some(w) = s.wind_i {
            r.wind.get_or_insert_with(Vec::new).push(w.into());
        }
    }

    /// The page, with ghost snapshots at the paper's numbered positions (or
    /// eight evenly spaced times), those the run reached.
    pub fn render(mut self) -> Result<String, quatcopter_replay::ReplayError> {
        let end = self.replay.time.last().copied().unwrap_or(0.0);
        self.replay.ghost_times = match self.ghosts.take() {
            Some(t) => t.into_iter().filter(|&t| t <= end).collect(),
            None => self.replay.evenly_spaced_ghost_times(8),
        };
        quatcopter_replay::render_html(&self.replay)
    }
}
