//! Flying a scenario into a run folder: what `quatcopter run` does, shared
//! by every front end.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::Instant;

use quatcopter_core::sim::{Outcome, Sample};
use quatcopter_scenario::Scenario;

use crate::error::FilesError;
use crate::folder::{Contents, StagedDir};
use crate::formats::{Formats, Recorder, RunInfo};
use crate::log::{self, LogColumns, LogWriter};
use crate::phases::PhaseStats;
use crate::replay::ReplayCollector;
use crate::summary::SummaryFile;

/// What [`fly`] writes besides `log.csv`, `summary.json`, `scenario.toml`
/// and `replay.html`, and what it keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FlyOptions {
    /// Also draw the figures into `dir/plots` (needs the `plots` feature).
    pub plots: bool,
    /// Also keep the log's columns in memory ([`RunFiles::columns`]).
    pub keep_columns: bool,
    /// Also write these formats beside log.csv (`log.ulg`, `log.mcap`:
    /// [`crate::formats`]), from the same rows.
    pub formats: Formats,
}

/// What a flight wrote.
#[derive(Debug, Clone)]
pub struct RunFiles {
    /// The run folder, as given.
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
    /// The files of [`FlyOptions::formats`] written, in `dir`.
    pub formats: Vec<PathBuf>,
}

/// Flies `scenario` and writes its run folder `dir` (created if needed):
/// `log.csv`, `summary.json`, `scenario.toml`, `replay.html`, with
/// [`FlyOptions::formats`] `log.ulg` and `log.mcap`, and with
/// [`FlyOptions::plots`] `plots/`. `label` names the scenario in
/// `summary.json` (the file or `NAME (built-in)`), `name` titles the replay.
/// `progress` is called now and then with the current tick.
///
/// The folder is written whole ([`StagedDir`]): the files go into a hidden
/// folder next to `dir`, which replaces `dir` when every file is written.
/// So `dir` holds the previous run until this one is complete, then this
/// one alone; an error removes what was written, and `dir` is as it was.
/// A run that stops early (non-finite, diverged, crashed) still writes every
/// file; its status is in [`RunFiles::outcome`].
///
/// # Errors
/// `dir` is a file or holds files quatcopter did not write
/// ([`FilesError::Folder`]); a file cannot be written ([`FilesError::Write`],
/// naming the file in `dir`).
pub fn fly(
    scenario: &Scenario,
    label: &str,
    name: &str,
    dir: &Path,
    options: &FlyOptions,
    progress: &mut dyn FnMut(u64),
) -> Result<RunFiles, FilesError> {
    let staged = StagedDir::new(dir, Contents::Run)?;
    let at = staged.path();
    // Errors name the file as it will be, in the user's folder.
    let shown = |file: &str| dir.join(file);
    let put = |file: &str, bytes: &[u8]| {
        std::fs::write(at.join(file), bytes).map_err(FilesError::write(shown(file)))
    };

    let s = scenario;
    let clock = s.simulation().clock();
    let names = log::columns(s.simulation());
    let file = File::create(at.join("log.csv")).map_err(FilesError::write(shown("log.csv")))?;
    let mut log = LogWriter::new(file, &names).map_err(FilesError::write(shown("log.csv")))?;
    let info = RunInfo {
        scenario: s,
        label,
        version: env!("CARGO_PKG_VERSION"),
    };
    let mut recorder = if options.formats.only_csv() {
        None
    } else {
        Some(Recorder::create(at, dir, options.formats, &info, &names)?)
    };
    let (mut cells, mut row) = (Vec::new(), Vec::new());
    let mut columns = options.keep_columns.then(|| LogColumns::new(names));
    let mut replay = ReplayCollector::new(name, s, clock.log_rows() as usize);
    let mut phases = PhaseStats::new(s.simulation().trajectory());
    let start = Instant::now();
    let outcome = s.simulation().run(s.initial(), &mut |sample: &Sample<'_>| {
        log.write(sample);
        if let Some(c) = &mut columns {
            c.push(sample);
        }
        if let Some(r) = &mut recorder {
            // The row's values as log.csv reads back: an empty cell is NaN.
            cells.clear();
            log::row(sample, &mut cells);
            row.clear();
            row.extend(cells.iter().map(|v| v.unwrap_or(f64::NAN)));
            r.push(&row);
        }
        replay.push(sample);
        phases.push(sample);
        progress(sample.tick);
    });
    let wall_time = start.elapsed().as_secs_f64();

    let (_, rows) = log.finish().map_err(FilesError::write(shown("log.csv")))?;
    let formats = match recorder {
        Some(r) => r.finish()?,
        None => Vec::new(),
    };
    let (every, frames) = (replay.every(), replay.frames());
    let replay = replay.render_or_say_why();
    let mut summary = SummaryFile::new(label, &outcome, rows, s.seed(), wall_time);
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
    let figures = if options.plots {
        let out = at.join("plots");
        std::fs::create_dir(&out).map_err(FilesError::write(shown("plots")))?;
        let log = at.join("log.csv");
        let (log_shown, out_shown) = (shown("log.csv"), shown("plots"));
        let json = serde_json::to_value(&summary).ok();
        Some(crate::plots::draw_into(
            &log,
            &log_shown,
            &out,
            &out_shown,
            Some(s),
            json.as_ref(),
        )?)
    } else {
        None
    };
    staged.commit()?;
    Ok(RunFiles {
        dir: dir.to_path_buf(),
        outcome,
        summary,
        replay,
        figures,
        columns,
        formats,
    })
}

/// What [`fly_in_memory`] keeps.
#[derive(Debug, Clone)]
pub struct MemoryFlight {
    /// How the run ended, and its statistics.
    pub outcome: Outcome,
    /// What `summary.json` would hold (no replay is made: its `replay_*`
    /// keys are empty).
    pub summary: SummaryFile,
    /// The log's columns: the names and values log.csv would hold, bit for
    /// bit.
    pub columns: LogColumns,
}

/// Flies `scenario` as [`fly`] does, writing nothing: the log's columns
/// and the summary (with its phases) kept in memory. `label` names the
/// scenario in the summary.
#[must_use]
pub fn fly_in_memory(scenario: &Scenario, label: &str) -> MemoryFlight {
    let s = scenario;
    let mut columns = LogColumns::new(log::columns(s.simulation()));
    let mut phases = PhaseStats::new(s.simulation().trajectory());
    let start = Instant::now();
    let outcome = s.simulation().run(s.initial(), &mut |sample: &Sample<'_>| {
        columns.push(sample);
        phases.push(sample);
    });
    let wall_time = start.elapsed().as_secs_f64();
    let rows = columns.rows() as u64;
    let mut summary = SummaryFile::new(label, &outcome, rows, s.seed(), wall_time);
    summary.phases = phases.finish();
    MemoryFlight {
        outcome,
        summary,
        columns,
    }
}
