//! The figures of a run (`plots/`), drawn from its `log.csv`.

use std::path::Path;

use quatcopter_scenario::Scenario;

use crate::error::FilesError;

/// Draws the figures of the log at `log` into `out` (PNG and SVG); the
/// scenario, when known, gives the rotor limit and the paper's snapshot
/// times. Returns how many figures were drawn.
///
/// # Errors
/// The log does not read or a figure cannot be written.
#[cfg(feature = "plots")]
pub fn draw(log: &Path, out: &Path, scenario: Option<&Scenario>) -> Result<usize, FilesError> {
    let limits = quatcopter_plot::Limits {
        max_rotor_speed: scenario.map(|s| s.simulation().vehicle.motor().max_speed()),
        snapshot_times: scenario.and_then(|s| {
            crate::replay::paper_ghost_times(
                &s.simulation().trajectory,
                s.simulation().clock.duration(),
            )
        }),
    };
    let log = quatcopter_plot::read_log(log).map_err(|e| FilesError::Plot(e.to_string()))?;
    let figures = quatcopter_plot::plot_all(&log, out, &limits)
        .map_err(|e| FilesError::Plot(e.to_string()))?;
    Ok(figures.len())
}

/// Without the `plots` feature there is nothing to draw with.
///
/// # Errors
/// Always.
#[cfg(not(feature = "plots"))]
pub fn draw(_log: &Path, _out: &Path, _scenario: Option<&Scenario>) -> Result<usize, FilesError> {
    Err(FilesError::Plot(
        "this quatcopter was built without the `plots` feature".into(),
    ))
}
