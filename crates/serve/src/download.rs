//! What was flown, as the files `quatcopter run` writes: `log.csv` (the same
//! columns, by the same writer) and `replay.html` (the same collector).
//!
//! The wind columns are written when the scenario has wind or the session
//! turned it on; samples flown in calm air then read 0.

use nalgebra::Vector3;
use quatcopter_core::environment::wind::WindConfig;
use quatcopter_files::log::{LogWriter, columns};
use quatcopter_files::replay::ReplayCollector;
use quatcopter_world::Recording;

/// Whether the files have wind columns.
fn with_wind(recording: &Recording) -> bool {
    recording.has_wind
        || recording
            .scenario
            .simulation()
            .environment()
            .wind()
            .is_some()
}

/// A sample's wind as the files write it: calm is 0 when they have wind
/// columns.
fn wind(with: bool, w: Option<Vector3<f64>>) -> Option<Vector3<f64>> {
    with.then(|| w.unwrap_or_else(Vector3::zeros))
}

/// `log.csv` of the recording.
///
/// # Errors
/// The writer's (an in-memory writer does not fail but for memory).
pub fn log_csv(recording: &Recording) -> std::io::Result<Vec<u8>> {
    let with_wind = with_wind(recording);
    let mut simulation = recording.scenario.simulation().clone();
    if with_wind && simulation.environment().wind().is_none() {
        let calm = WindConfig::new(Vector3::zeros(), Vec::new(), None)
            .map_err(|e| std::io::Error::other(e.reason))?;
        let mut environment = simulation.environment().clone();
        environment.set_wind(Some(calm));
        simulation.set_environment(environment);
    }
    let mut log = LogWriter::new(Vec::new(), &columns(&simulation))?;
    for s in &recording.samples {
        log.write(&s.sample(wind(with_wind, s.wind_i)));
    }
    Ok(log.finish()?.0)
}

/// `replay.html` of the recording.
///
/// # Errors
/// What the replay refuses (no samples yet, a non-finite value).
pub fn replay_html(recording: &Recording) -> Result<String, String> {
    let with = with_wind(recording);
    let title = format!("{} (live session)", recording.name);
    let mut replay = ReplayCollector::new(&title, &recording.scenario, recording.samples.len());
    for s in &recording.samples {
        replay.push(&s.sample(wind(with, s.wind_i)));
    }
    replay.render().map_err(|e| e.to_string())
}
