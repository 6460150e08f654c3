//! `replay.html`: the run as a 3-D scene in one self-contained page.
//!
//! The collector keeps at most [`MAX_REPLAY_FRAMES`] frames, whatever the
//! run's length: when it is full it keeps every other frame and from then on
//! takes every second log sample (then every fourth, ...: the core's
//! [`Halving`], which the live world's recording uses too), so memory stays
//! bounded and the frames stay evenly spaced; the last sample is always
//! kept. The page's title and `summary.json` (`replay_every`) say when
//! frames were left out.

use quatcopter_core::sim::{Halving, Sample};
use quatcopter_core::trajectory::Trajectory;
use quatcopter_replay::{Replay, VehicleGeometry};
use quatcopter_scenario::{Scenario, SceneObject};

/// The most frames a replay holds (about 100 B each in the page, 150 B
/// while collected): 100 000 frames are 16 min 40 s at 100 log rows a second.
pub const MAX_REPLAY_FRAMES: usize = 100_000;

/// One frame, before it goes into the [`Replay`]'s columns.
#[derive(Debug, Clone, Copy)]
struct Frame {
    time: f64,
    position: [f64; 3],
    attitude: [f64; 4],
    rotor_speeds: [f64; 4],
    desired: Option<[f64; 3]>,
    wind: Option<[f64; 3]>,
}

/// Collects what the replay draws, one frame per log sample (or per
/// `every` samples once [`MAX_REPLAY_FRAMES`] is reached).
pub struct ReplayCollector {
    replay: Replay,
    frames: Halving<Frame>,
    last: Option<Frame>,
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

/// What the replay draws of `scenario` besides the flight: the vehicle's
/// geometry and the scene objects (also the live page's scene).
pub fn scene(scenario: &Scenario) -> (VehicleGeometry, Vec<quatcopter_replay::SceneObject>) {
    let rotors = scenario.simulation().vehicle().rotors();
    let vehicle = VehicleGeometry {
        arm: [rotors.lx(), rotors.ly()],
        rotor_radius: 0.4 * rotors.lx().min(rotors.ly()),
    };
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
    (vehicle, objects)
}

impl ReplayCollector {
    /// A collector for a run of `scenario` that logs `rows` rows (space for
    /// at most [`MAX_REPLAY_FRAMES`] is reserved), titled `title`.
    #[must_use]
    pub fn new(title: &str, scenario: &Scenario, rows: usize) -> Self {
        Self::with_max_frames(title, scenario, rows, MAX_REPLAY_FRAMES)
    }

    /// [`ReplayCollector::new`] keeping at most `max_frames` (at least 2).
    #[must_use]
    pub fn with_max_frames(
        title: &str,
        scenario: &Scenario,
        rows: usize,
        max_frames: usize,
    ) -> Self {
        let (vehicle, objects) = scene(scenario);
        Self {
            replay: Replay {
                title: title.to_owned(),
                time: Vec::new(),
                position: Vec::new(),
                attitude: Vec::new(),
                rotor_speeds: Vec::new(),
                desired_position: Vec::new(),
                wind: None,
                vehicle,
                objects,
                ghost_times: Vec::new(),
            },
            frames: Halving::with_reserve(max_frames, rows),
            last: None,
            ghosts: paper_ghost_times(
                scenario.simulation().trajectory(),
                scenario.simulation().clock().duration(),
            ),
        }
    }

    /// Takes one log sample.
    pub fn push(&mut self, s: &Sample<'_>) {
        let st = s.state;
        let q = st.attitude_ib.quaternion();
        let position: [f64; 3] = st.position_i.into();
        // While an attitude schedule flies there is no desired position:
        // none is drawn then (the page's readout says so).
        let desired = s.reference.position().map(|p| (*p).into());
        let frame = Frame {
            time: s.time,
            position,
            attitude: [q.w, q.i, q.j, q.k],
            rotor_speeds: st.rotor_speeds.into(),
            desired,
            wind: s.wind_i.map(Into::into),
        };
        self.last = Some(frame);
        self.frames.push_with(|| frame);
    }

    /// One frame kept in the page for every `every` log samples (1: all).
    #[must_use]
    pub fn every(&self) -> u64 {
        self.frames.stride()
    }

    /// Frames the page will hold.
    #[must_use]
    pub fn frames(&self) -> usize {
        let last_kept = self.last.is_some_and(|l| {
            self.frames
                .items()
                .last()
                .is_some_and(|f| f.time.to_bits() == l.time.to_bits())
        });
        self.frames.items().len() + usize::from(!last_kept && self.last.is_some())
    }

    /// The page, or why it cannot be drawn, in words ([`describe`]).
    ///
    /// # Errors
    /// The run cannot be drawn (a value beyond float32, ...).
    pub fn render_or_say_why(self) -> Result<String, String> {
        self.render().map_err(|e| describe(&e))
    }

    /// The page, with ghost snapshots at the paper's numbered positions (or
    /// eight evenly spaced times), those the run reached.
    ///
    /// # Errors
    /// The run cannot be drawn (a value beyond float32, ...).
    pub fn render(mut self) -> Result<String, quatcopter_replay::ReplayError> {
        let every = self.frames.stride();
        let mut frames = self.frames.into_items();
        if let Some(last) = self.last
            && frames
                .last()
                .is_none_or(|f| f.time.to_bits() != last.time.to_bits())
        {
            frames.push(last);
        }
        if every > 1 {
            self.replay.title = format!(
                "{} (one frame every {every} log rows: {} frames)",
                self.replay.title,
                frames.len()
            );
        }
        let r = &mut self.replay;
        for f in frames {
            r.time.push(f.time);
            r.position.push(f.position);
            r.attitude.push(f.attitude);
            r.rotor_speeds.push(f.rotor_speeds);
            r.desired_position.push(f.desired);
            if let Some(w) = f.wind {
                r.wind.get_or_insert_with(Vec::new).push(w);
            }
        }
        let end = self.replay.time.last().copied().unwrap_or(0.0);
        self.replay.ghost_times = match self.ghosts.take() {
            Some(t) => t.into_iter().filter(|&t| t <= end).collect(),
            None => self.replay.evenly_spaced_ghost_times(8),
        };
        quatcopter_replay::render_html(&self.replay)
    }
}

/// Why a replay cannot be drawn, in words, with numbers in short form
/// (`1.7e308`, not 309 digits).
#[must_use]
pub fn describe(e: &quatcopter_replay::ReplayError) -> String {
    use quatcopter_replay::ReplayError as E;
    match e {
        E::OutOfRange { column, row, value } => format!(
            "column `{column}` holds {value:e} at log row {row}, beyond the ±3.4e38 the replay draws in (float32)"
        ),
        E::NonFinite { column, row, value } => {
            format!("column `{column}` holds {value} at log row {row}")
        }
        other => other.to_string(),
    }
}
