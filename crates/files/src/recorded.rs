//! A flight flown elsewhere written as a run folder: a world flown live
//! (a firmware in the loop, `quatcopter betaflight`) gives its recorded
//! samples and its run's outcome, and gets the files `quatcopter run`
//! writes — `log.csv`, `summary.json`, `scenario.toml`, `replay.html` — by
//! the same writers, staged and committed whole as [`crate::fly()`]'s are.

use std::fs::File;
use std::path::Path;

use quatcopter_core::sim::{Outcome, Sample};
use quatcopter_scenario::Scenario;

use crate::error::FilesError;
use crate::fly::RunFiles;
use crate::folder::{Contents, StagedDir};
use crate::log::{self, LogWriter};
use crate::phases::PhaseStats;
use crate::replay::ReplayCollector;
use crate::summary::SummaryFile;

/// What was flown, besides its samples.
#[derive(Debug, Clone, Copy)]
pub struct Flown<'a> {
    /// The scenario flown.
    pub scenario: &'a Scenario,
    /// How the summary names it.
    pub label: &'a str,
    /// The replay's title.
    pub name: &'a str,
    /// The run's outcome (its status and statistics over every tick).
    pub outcome: &'a Outcome,
    /// Wall time the flight took, s.
    pub wall_time: f64,
}

/// Writes `flown`'s folder `dir` from `samples` (in time order, as
/// recorded); `extra` may add its own entries to the staged folder before
/// it is committed (a `blackbox/` folder). An error removes what was
/// written, and `dir` is as it was.
///
/// # Errors
/// As [`crate::fly()`]; and `extra`'s.
pub fn write_flown<'s>(
    dir: &Path,
    flown: &Flown<'_>,
    samples: &mut dyn Iterator<Item = Sample<'s>>,
    extra: &mut dyn FnMut(&Path) -> Result<(), FilesError>,
) -> Result<RunFiles, FilesError> {
    let staged = StagedDir::new(dir, Contents::Run)?;
    let at = staged.path();
    let shown = |file: &str| dir.join(file);
    let put = |file: &str, bytes: &[u8]| {
        std::fs::write(at.join(file), bytes).map_err(FilesError::write(shown(file)))
    };
    let s = flown.scenario;
    let names = log::columns(s.simulation());
    let file = File::create(at.join("log.csv")).map_err(FilesError::write(shown("log.csv")))?;
    let mut log = LogWriter::new(file, &names).map_err(FilesError::write(shown("log.csv")))?;
    let (lower, _) = samples.size_hint();
    let mut replay = ReplayCollector::new(flown.name, s, lower);
    let mut phases = PhaseStats::new(s.simulation().trajectory());
    for sample in samples {
        log.write(&sample);
        replay.push(&sample);
        phases.push(&sample);
    }
    let (_, rows) = log.finish().map_err(FilesError::write(shown("log.csv")))?;
    let (every, frames) = (replay.every(), replay.frames());
    let replay = replay.render_or_say_why();
    let mut summary = SummaryFile::new(flown.label, flown.outcome, rows, s.seed(), flown.wall_time);
    summary.phases = phases.finish();
    summary.replay_every = every;
    summary.replay_frames = replay.is_ok().then_some(frames);
    summary.replay_error = replay.as_ref().err().cloned();
    put("summary.json", summary.to_json().as_bytes())?;
    put("scenario.toml", s.to_toml().as_bytes())?;
    let replay = match replay {
        Ok(html) => {
            put("replay.html", html.as_bytes())?;
            Ok(())
        }
        Err(e) => Err(e),
    };
    extra(at)?;
    staged.commit()?;
    Ok(RunFiles {
        dir: dir.to_path_buf(),
        outcome: flown.outcome.clone(),
        summary,
        replay,
        figures: None,
        columns: None,
        formats: Vec::new(),
    })
}
