//! Flying a scenario into a run folder: what `quatcopter run` does, shared
//! by every front end.

use std::path::{Path, PathBuf};
use std::time::Instant;

use quatcopter_core::sim::{Outcome, Sample};
use quatcopter_scenario::Scenario;

use crate::atomic::write_atomic;
use crate::error::FilesError;
use crate::log::{self, LogColumns, LogFile};
use crate::replay::ReplayCollector;
use crate::summary::SummaryFile;

/// What [`fly`] writes besides `log.csv`, `summary.json`, `scenario.toml`
/// and `replay.html`, and what it keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FlyOptions {
    /// Also draw the figures into `dir/plots` (needs the `plots` feature).
    pub plots: bool,
    /// Also keep the log's columns in memory ([`Flight::columns`]).
    pub keep_columns: bool,
}

/// What a flight wrote.
#[derive(Debug, Clone)]
pub struct Flight {
    /// The run folder.
    pub dir: PathBuf,
    /// How the run ended, and its statistics.
    pub outcome: Outcome,
    /// The content of `summary.json`.
    pub summary: SummaryFile,
    /// `Ok` when `replay.html` was written, else why not.
    pub replay: Result<(), String>,
    /// How many figures `plots/` holds (`None`: not asked for).
    pub figures: Option<usize>,
    /// The log's columns, when [`FlyOptions::keep_columns`] asked for them.
    pub columns: Option<LogColumns>,
}

/// Flies `scenario` and writes its run folder `dir` (created if needed):
/// `log.csv`, `summary.json`, `scenario.toml`, `replay.html` and, with
/// [`FlyOptions::plots`], `plots/`. `label` names the scenario in
/// `summary.json` (the file or `NAME (built-in)`), `name` titles the replay.
/// `progress` is called now and then with the current tick.
///
/// A run that stops early (non-finite, diverged, crashed) still writes every
/// file; its status is in [`Flight::outcome`].
///
/// # Errors
/// A file or folder that cannot be written.
pub fn fly(
    scenario: &Scenario,
    label: &str,
    name: &str,
    dir: &Path,
    options: &FlyOptions,
    progress: &mut dyn FnMut(u64),
) -> Result<Flight, FilesError> {
    std::fs::create_dir_all(dir).map_err(FilesError::write(dir))?;
    let s = scenario;
    let clock = s.simulation().clock;
    let names = log::columns(s.simulation());
    let mut log = LogFile::create(dir, &names)?;
    let mut columns = options.keep_columns.then(|| LogColumns::new(names));
    let mut replay = ReplayCollector::new(name, s, clock.log_rows() as usize);
    let start = Instant::now();
    let outcome = s.simulation().run(s.initial(), &mut |sample: &Sample<'_>| {
        log.write(sample);
        if let Some(c) = &mut columns {
            c.push(sample);
        }
        replay.push(sample);
        progress(sample.tick);
    });
    let wall_time = start.elapsed().as_secs_f64();

    let (log_path, rows) = log.finish()?;
    let summary = SummaryFile::new(label, &outcome, rows, s.seed(), wall_time);
    write_atomic(dir, "summary.json", summary.to_json().as_bytes())?;
    write_atomic(dir, "scenario.toml", s.to_toml().as_bytes())?;
    let replay = match replay.render() {
        Ok(html) => {
            write_atomic(dir, "replay.html", html.as_bytes())?;
            Ok(())
        }
        Err(e) => Err(e.to_string()),
    };
    let figures = if options.plots {
        Some(crate::plots::draw(&log_path, &dir.join("plots"), Some(s))?)
    } else {
        None
    };
    Ok(Flight {
        dir: dir.to_path_buf(),
        outcome,
        summary,
        replay,
        figures,
        columns,
    })
}
