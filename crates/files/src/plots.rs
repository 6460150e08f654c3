//! The figures of a run (`plots/`), drawn from its `log.csv`.

use std::path::Path;

use quatcopter_scenario::Scenario;

use crate::error::FilesError;
use crate::folder::{Contents, StagedDir};

/// Draws the figures of the log at `log` (titled with the numbers of the
/// run's `summary.json`, `summary`, when given) into the folder `out` (PNG and
/// SVG), which replaces any previous `out` as a whole when every figure is
/// written ([`StagedDir`]): figures not drawn again are removed, and a
/// failed or interrupted plot leaves `out` as it was. The scenario, when
/// known, gives the rotor limit and the paper's snapshot times. Returns how
/// many figures were drawn.
///
/// # Errors
/// `out` is a file or holds files other than figures; the log does not
/// read; a figure cannot be written.
pub fn draw(
    log: &Path,
    out: &Path,
    scenario: Option<&Scenario>,
    summary: Option<&serde_json::Value>,
) -> Result<usize, FilesError> {
    let staged = StagedDir::new(out, Contents::Figures)?;
    let n = draw_into(log, log, staged.path(), out, scenario, summary)?;
    staged.commit()?;
    Ok(n)
}

/// [`draw`] into the folder `out` as it is (one being staged already). The
/// titles and errors name the log as `log_shown` and the figures as in
/// `shown`: where the files will be once the staged folder is in place.
///
/// # Errors
/// The log does not read or a figure cannot be written.
#[cfg(feature = "plots")]
pub fn draw_into(
    log: &Path,
    log_shown: &Path,
    out: &Path,
    shown: &Path,
    scenario: Option<&Scenario>,
    summary: Option<&serde_json::Value>,
) -> Result<usize, FilesError> {
    let limits = quatcopter_plot::Annotations {
        headline: summary.map(headline),
        max_rotor_speed: scenario.map(|s| s.simulation().vehicle().motor().max_speed()),
        snapshot_times: scenario.and_then(|s| {
            crate::replay::paper_ghost_times(
                s.simulation().trajectory(),
                s.simulation().clock().duration(),
            )
        }),
    };
    let file = std::fs::File::open(log).map_err(|e| {
        FilesError::Plot(format!(
            "{}: {}",
            log_shown.display(),
            crate::error::os_words(&e)
        ))
    })?;
    let log = quatcopter_plot::Log::from_reader(std::io::BufReader::new(file), log_shown)
        .map_err(|e| FilesError::Plot(e.to_string()))?;
    let figures = quatcopter_plot::plot_all(&log, out, &limits).map_err(|e| match e {
        quatcopter_plot::PlotError::Io { path, source } => FilesError::Write {
            path: path
                .strip_prefix(out)
                .map_or_else(|_| path.clone(), |p| shown.join(p)),
            source,
        },
        other => FilesError::Plot(
            other
                .to_string()
                .replace(&out.display().to_string(), &shown.display().to_string()),
        ),
    })?;
    Ok(figures.len())
}

/// Without the `plots` feature there is nothing to draw with.
///
/// # Errors
/// Always.
#[cfg(not(feature = "plots"))]
pub fn draw_into(
    _log: &Path,
    _log_shown: &Path,
    _out: &Path,
    _shown: &Path,
    _scenario: Option<&Scenario>,
    _summary: Option<&serde_json::Value>,
) -> Result<usize, FilesError> {
    Err(FilesError::Plot(
        "this quatcopter was built without the `plots` feature".into(),
    ))
}

/// The titles' figures from `summary.json`'s keys (`status`,
/// `simulated_time`, `stop_reason`, `rms_position_error`,
/// `max_position_error`), so the figures say what the summary says.
#[cfg(feature = "plots")]
fn headline(summary: &serde_json::Value) -> quatcopter_plot::Headline {
    let number = |k: &str| summary.get(k).and_then(serde_json::Value::as_f64);
    let status = summary
        .get("status")
        .and_then(|v| v.as_str())
        .unwrap_or("ok")
        .to_owned();
    let stop = summary
        .get("stop_reason")
        .and_then(|v| v.as_str())
        .map(|why| (number("simulated_time").unwrap_or(0.0), why.to_owned()));
    quatcopter_plot::Headline {
        status,
        stop,
        tracking: number("rms_position_error").zip(number("max_position_error")),
    }
}
