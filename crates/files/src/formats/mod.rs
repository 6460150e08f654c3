//! A run in the field's formats: ULog for PX4's tools (`log.ulg`), MCAP for
//! Foxglove (`log.mcap`), beside the run's own `log.csv`.
//!
//! Both are made from the log's rows, by one [`Recorder`]: a flight
//! ([`crate::fly()`]) hands it each row as it logs it, [`export`] reads the
//! rows back from `log.csv` (whose numbers round-trip `f64` exactly), so a
//! run exported later is the same file, byte for byte, as the one written
//! in flight. The pure encoders ([`ulog_bytes`], [`mcap_bytes`]) give the
//! same bytes in memory.
//!
//! - [`ulog`]: the ULog encoder; [`px4`]: PX4's messages and how a run fills
//!   them;
//! - [`mcap`]: the MCAP file; [`foxglove`]: Foxglove's schemas and messages;
//! - [`track`]: a vehicle's columns of the log, read as typed values.
//!
//! `docs/files.md` documents each format: topics, fields, frames, units.

pub mod foxglove;
pub mod mcap;
pub mod px4;
pub mod track;
pub mod ulog;

use std::fs::File;
use std::io::{self, BufWriter, Cursor};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use quatcopter_scenario::Scenario;

use crate::error::FilesError;
pub use px4::RunInfo;
use track::TrackColumns;

/// The namespace of a run's one vehicle (the MCAP topic prefix and frame,
/// the ULog `vehicle_names` information).
pub const VEHICLE: &str = "vehicle";

/// A file format a run can be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Format {
    /// `log.csv`, the run's own log (always written by a flight).
    Csv,
    /// `log.ulg`: PX4's ULog.
    Ulog,
    /// `log.mcap`: MCAP with Foxglove's schemas.
    Mcap,
}

impl Format {
    /// Every format, in the order files are written.
    pub const ALL: [Format; 3] = [Format::Csv, Format::Ulog, Format::Mcap];

    /// Its name (`csv`, `ulog`, `mcap`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Ulog => "ulog",
            Format::Mcap => "mcap",
        }
    }

    /// The file it is written to in a run folder.
    #[must_use]
    pub fn file(self) -> &'static str {
        match self {
            Format::Csv => "log.csv",
            Format::Ulog => "log.ulg",
            Format::Mcap => "log.mcap",
        }
    }

    /// The formats' names, `csv, ulog, mcap`.
    #[must_use]
    pub fn names() -> String {
        Self::ALL.map(Format::name).join(", ")
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A format name that is none of [`Format::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown format `{0}`: the formats are {names}", names = Format::names())]
pub struct UnknownFormat(pub String);

impl FromStr for Format {
    type Err = UnknownFormat;

    /// ```
    /// use quatcopter_files::formats::Format;
    /// assert_eq!("ulog".parse::<Format>(), Ok(Format::Ulog));
    /// assert_eq!(
    ///     "ulg".parse::<Format>().unwrap_err().to_string(),
    ///     "unknown format `ulg`: the formats are csv, ulog, mcap"
    /// );
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Format::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| UnknownFormat(s.to_owned()))
    }
}

/// A set of formats (`Copy`, for [`crate::FlyOptions`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Formats(u8);

impl Formats {
    /// None.
    pub const NONE: Formats = Formats(0);

    fn bit(f: Format) -> u8 {
        1 << (f as u8)
    }

    /// With `f` too.
    #[must_use]
    pub fn with(self, f: Format) -> Self {
        Formats(self.0 | Self::bit(f))
    }

    /// Whether `f` is in.
    #[must_use]
    pub fn contains(self, f: Format) -> bool {
        self.0 & Self::bit(f) != 0
    }

    /// The formats in, in [`Format::ALL`]'s order.
    pub fn iter(self) -> impl Iterator<Item = Format> {
        Format::ALL.into_iter().filter(move |f| self.contains(*f))
    }

    /// The formats besides `log.csv` (what a [`Recorder`] writes).
    #[must_use]
    pub fn beside_csv(self) -> Self {
        Formats(self.0 & !Self::bit(Format::Csv))
    }

    /// Whether there is none besides `log.csv`.
    #[must_use]
    pub fn only_csv(self) -> bool {
        self.beside_csv() == Self::NONE
    }
}

impl FromIterator<Format> for Formats {
    fn from_iter<I: IntoIterator<Item = Format>>(iter: I) -> Self {
        iter.into_iter().fold(Formats::NONE, Formats::with)
    }
}

/// The tracks of a log whose columns are `names`: today its one vehicle.
///
/// # Errors
/// A column the formats need is missing.
pub fn tracks(names: &[String]) -> Result<Vec<(String, TrackColumns)>, track::MissingColumn> {
    Ok(vec![(VEHICLE.to_owned(), TrackColumns::find(names)?)])
}

/// The ULog file of a run whose log has the columns `names` and the rows
/// `rows` (in memory: [`Recorder`] streams the same bytes to a file).
///
/// # Errors
/// A missing column ([`io::ErrorKind::InvalidData`]).
pub fn ulog_bytes<'r>(
    info: &RunInfo<'_>,
    names: &[String],
    rows: impl IntoIterator<Item = &'r [f64]>,
) -> io::Result<Vec<u8>> {
    let tracks = tracks(names).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
    let mut log = px4::Px4Log::new(Vec::new(), info, tracks)?;
    for row in rows {
        log.push(0, row)?;
    }
    log.finish()
}

/// The MCAP file of a run, as [`ulog_bytes`].
///
/// # Errors
/// As [`ulog_bytes`].
pub fn mcap_bytes<'r>(
    info: &RunInfo<'_>,
    names: &[String],
    rows: impl IntoIterator<Item = &'r [f64]>,
) -> io::Result<Vec<u8>> {
    let tracks = tracks(names).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
    let mut log = mcap::McapLog::new(Cursor::new(Vec::new()), info, tracks, names)?;
    for row in rows {
        log.push(0, row)?;
    }
    Ok(log.finish()?.into_inner())
}

type FileOut = BufWriter<File>;

/// One format being written to a temporary file in the folder.
struct Output<T> {
    encoder: T,
    tmp: tempfile::TempPath,
    format: Format,
}

/// Writes a run's ULog and MCAP files from its log rows, each into a
/// temporary file in the folder, renamed into place by
/// [`Recorder::finish`]: a failure (or a drop) removes them, so nothing
/// half-written is left.
pub struct Recorder {
    dir: PathBuf,
    shown: PathBuf,
    ulog: Option<Output<px4::Px4Log<FileOut>>>,
    mcap: Option<Output<mcap::McapLog<FileOut>>>,
    error: Option<(Format, io::Error)>,
}

impl Recorder {
    /// Starts the files of `formats` (but `csv`) in the folder `dir`, which
    /// errors name as `shown` (where the files will be), for a log with the
    /// columns `names`.
    ///
    /// # Errors
    /// A file cannot be created or its definitions written
    /// ([`FilesError::Write`]); the log lacks a column
    /// ([`FilesError::NotARun`]).
    pub fn create(
        dir: &Path,
        shown: &Path,
        formats: Formats,
        info: &RunInfo<'_>,
        names: &[String],
    ) -> Result<Self, FilesError> {
        let not_a_run = |e: track::MissingColumn| FilesError::NotARun {
            dir: shown.to_path_buf(),
            problem: format!("its log.csv is not quatcopter's: {e}"),
        };
        let mut r = Self {
            dir: dir.to_path_buf(),
            shown: shown.to_path_buf(),
            ulog: None,
            mcap: None,
            error: None,
        };
        for format in formats.beside_csv().iter() {
            let fail = FilesError::write(shown.join(format.file()));
            let (file, tmp) = crate::atomic::temporary(dir, format.file())?.into_parts();
            // As readable as log.csv (a temporary file is the owner's only).
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                let _ = file.set_permissions(std::fs::Permissions::from_mode(0o644));
            }
            let out = BufWriter::with_capacity(1 << 16, file);
            let tracks = tracks(names).map_err(not_a_run)?;
            match format {
                Format::Ulog => {
                    let encoder = px4::Px4Log::new(out, info, tracks).map_err(fail)?;
                    r.ulog = Some(Output {
                        encoder,
                        tmp,
                        format,
                    });
                }
                Format::Mcap => {
                    let encoder = mcap::McapLog::new(out, info, tracks, names).map_err(fail)?;
                    r.mcap = Some(Output {
                        encoder,
                        tmp,
                        format,
                    });
                }
                Format::Csv => {}
            }
        }
        Ok(r)
    }

    /// Takes one row of the log (an empty cell as NaN); a write error is
    /// kept for [`Recorder::finish`].
    pub fn push(&mut self, row: &[f64]) {
        if self.error.is_some() {
            return;
        }
        if let Some(o) = &mut self.ulog
            && let Err(e) = o.encoder.push(0, row)
        {
            self.error = Some((o.format, e));
        }
        if let Some(o) = &mut self.mcap
            && let Err(e) = o.encoder.push(0, row)
        {
            self.error = Some((o.format, e));
        }
    }

    /// Finishes the files and renames them into place; returns their paths
    /// as shown.
    ///
    /// # Errors
    /// The first write error, naming the file; the temporary files are
    /// removed.
    pub fn finish(mut self) -> Result<Vec<PathBuf>, FilesError> {
        if let Some((format, e)) = self.error.take() {
            return Err(FilesError::write(self.shown.join(format.file()))(e));
        }
        let mut done = Vec::new();
        if let Some(o) = self.ulog.take() {
            let file = o.encoder.finish();
            done.push(self.close(o.format, file.map(|_| ()), o.tmp)?);
        }
        if let Some(o) = self.mcap.take() {
            let file = o.encoder.finish();
            let file = file.and_then(|w| w.into_inner().map_err(io::IntoInnerError::into_error));
            done.push(self.close(o.format, file.map(|_| ()), o.tmp)?);
        }
        Ok(done)
    }

    fn close(
        &self,
        format: Format,
        written: io::Result<()>,
        tmp: tempfile::TempPath,
    ) -> Result<PathBuf, FilesError> {
        let shown = self.shown.join(format.file());
        written.map_err(FilesError::write(&shown))?;
        tmp.persist(self.dir.join(format.file()))
            .map_err(|e| FilesError::write(&shown)(e.error))?;
        Ok(shown)
    }
}

/// The values of one row of log.csv (an empty cell is NaN).
fn parse_row(record: &csv::StringRecord, line: u64, names: &[String]) -> Result<Vec<f64>, String> {
    if record.len() != names.len() {
        return Err(format!(
            "line {line} has {} cells, the header {}",
            record.len(),
            names.len()
        ));
    }
    record
        .iter()
        .zip(names)
        .map(|(cell, name)| {
            if cell.is_empty() {
                Ok(f64::NAN)
            } else {
                cell.parse::<f64>()
                    .map_err(|_| format!("line {line}, column `{name}`: `{cell}` is not a number"))
            }
        })
        .collect()
}

/// Writes the files of `formats` for the run in `run_dir` (a folder
/// `quatcopter run` wrote: its `log.csv`, `scenario.toml` and
/// `summary.json` are read), beside its log.csv; returns the files written.
/// The same bytes as the flight's own ([`crate::FlyOptions::formats`]).
///
/// Each file is written under a temporary name and renamed into place when
/// complete: on an error nothing half-written is left, and a file of the
/// same name from before is as it was.
///
/// # Errors
/// [`FilesError::NotARun`]: `run_dir` is not a folder, lacks one of those
/// files, or one does not read (naming the file and what is wrong); `csv`
/// among `formats` (the run's own log, already there); a file cannot be
/// written ([`FilesError::Write`]).
pub fn export(run_dir: &Path, formats: &[Format]) -> Result<Vec<PathBuf>, FilesError> {
    let not_a_run = |problem: String| FilesError::NotARun {
        dir: run_dir.to_path_buf(),
        problem,
    };
    if formats.contains(&Format::Csv) {
        return Err(not_a_run(
            "csv is the run's own log.csv, already there; export writes ulog and mcap".into(),
        ));
    }
    if !run_dir.is_dir() {
        return Err(not_a_run(if run_dir.exists() {
            "it is a file, not a folder; give a folder `quatcopter run` wrote".into()
        } else {
            "there is no such folder".into()
        }));
    }
    let missing: Vec<&str> = ["log.csv", "scenario.toml", "summary.json"]
        .into_iter()
        .filter(|f| !run_dir.join(f).is_file())
        .collect();
    if !missing.is_empty() {
        return Err(not_a_run(format!(
            "it has no {}; a run folder holds the log.csv, scenario.toml and summary.json `quatcopter run` writes",
            missing.join(", ")
        )));
    }
    let read = |f: &str| {
        std::fs::read_to_string(run_dir.join(f)).map_err(|e| {
            not_a_run(format!(
                "its {f} does not read ({})",
                crate::folder::os_words(&e)
            ))
        })
    };
    let toml = read("scenario.toml")?;
    let scenario: Scenario = quatcopter_scenario::parse(&toml, "scenario.toml")
        .map_err(|e| not_a_run(format!("its scenario.toml is not a valid scenario: {e}")))?;
    let summary: serde_json::Value = serde_json::from_str(&read("summary.json")?)
        .map_err(|e| not_a_run(format!("its summary.json is not JSON: {e}")))?;
    let text = |k: &str| {
        summary
            .get(k)
            .and_then(serde_json::Value::as_str)
            .map(str::to_owned)
            .ok_or_else(|| not_a_run(format!("its summary.json has no text `{k}`")))
    };
    let (label, version) = (text("scenario")?, text("quatcopter_version")?);
    let info = RunInfo {
        scenario: &scenario,
        label: &label,
        version: &version,
    };
    let file = File::open(run_dir.join("log.csv")).map_err(|e| {
        not_a_run(format!(
            "its log.csv does not read ({})",
            crate::folder::os_words(&e)
        ))
    })?;
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(std::io::BufReader::with_capacity(1 << 16, file));
    let names: Vec<String> = csv
        .headers()
        .map_err(|e| not_a_run(format!("its log.csv has no header: {e}")))?
        .iter()
        .map(str::to_owned)
        .collect();
    let wanted: Formats = formats.iter().copied().collect();
    let mut recorder = Recorder::create(run_dir, run_dir, wanted, &info, &names)?;
    let mut record = csv::StringRecord::new();
    let mut line = 1u64;
    loop {
        line += 1;
        match csv.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                return Err(not_a_run(format!(
                    "its log.csv does not read at line {line}: {e}"
                )));
            }
        }
        let row = parse_row(&record, line, &names)
            .map_err(|e| not_a_run(format!("its log.csv is not quatcopter's: {e}")))?;
        recorder.push(&row);
    }
    if line == 2 {
        return Err(not_a_run("its log.csv has no rows".into()));
    }
    recorder.finish()
}
