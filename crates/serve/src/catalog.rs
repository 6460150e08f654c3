//! The scenarios a client may pick: the built-ins and the `.toml` files of
//! the folders given on the command line (read when picked, so an edited
//! file is flown as it is now).

use std::path::{Path, PathBuf};

use quatcopter_files::Source;
use quatcopter_files::builtin;
use quatcopter_files::source::MAX_SCENARIO_BYTES;
use serde::Serialize;

/// At most this many files are listed from one folder.
pub const MAX_FILES: usize = 1000;

/// One scenario on offer.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Entry {
    /// What a client names it by: a built-in's name, or a file's path.
    pub name: String,
    /// `built-in` or `file`.
    pub origin: &'static str,
    /// Its first comment line.
    pub description: String,
    #[serde(skip)]
    path: Option<PathBuf>,
}

/// The scenarios on offer.
#[derive(Debug, Clone, Default)]
pub struct Catalog {
    entries: Vec<Entry>,
}

/// Why a folder could not be listed.
#[derive(Debug, thiserror::Error)]
#[error("cannot list scenario folder `{path}`: {reason}")]
pub struct FolderError {
    /// The folder as given.
    pub path: String,
    /// What is wrong.
    pub reason: String,
}

impl Catalog {
    /// The built-ins, then each folder's `.toml` files (sorted by name).
    ///
    /// # Errors
    /// A folder that cannot be read.
    pub fn new(folders: &[PathBuf]) -> Result<Self, FolderError> {
        let mut entries: Vec<Entry> = builtin::SCENARIOS
            .iter()
            .map(|(name, text)| Entry {
                name: (*name).to_owned(),
                origin: "built-in",
                description: builtin::description(text).to_owned(),
                path: None,
            })
            .collect();
        for folder in folders {
            let err = |e: std::io::Error| FolderError {
                path: folder.display().to_string(),
                reason: e.to_string(),
            };
            let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
                .map_err(err)?
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect();
            files.sort();
            files.truncate(MAX_FILES);
            for path in files {
                let description =
                    Source::file(&path, &path.display().to_string(), MAX_SCENARIO_BYTES)
                        .map(|s| builtin::description(&s.text).to_owned())
                        .unwrap_or_else(|e| format!("(unreadable: {e})"));
                entries.push(Entry {
                    name: path.display().to_string(),
                    origin: "file",
                    description,
                    path: Some(path),
                });
            }
        }
        Ok(Self { entries })
    }

    /// Every entry.
    #[must_use]
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// The scenario `name` names, read and validated.
    ///
    /// # Errors
    /// Not in the catalog (the message lists it), unreadable, or invalid
    /// (the scenario error, naming key, file and line).
    pub fn load(&self, name: &str) -> Result<(String, quatcopter_scenario::Scenario), String> {
        let Some(entry) = self.entries.iter().find(|e| e.name == name) else {
            return Err(format!(
                "no scenario `{name}` on offer; the scenarios: {}",
                self.entries
                    .iter()
                    .map(|e| e.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        };
        let source = match &entry.path {
            None => Source::builtin(name).ok_or_else(|| format!("no built-in `{name}`"))?,
            Some(p) => Source::file(p, name, MAX_SCENARIO_BYTES).map_err(|e| e.to_string())?,
        };
        parse(&source)
    }
}

/// Validates a source: its display name and the scenario.
///
/// # Errors
/// The scenario error.
pub fn parse(source: &Source) -> Result<(String, quatcopter_scenario::Scenario), String> {
    let scenario =
        quatcopter_scenario::parse(&source.text, &source.label).map_err(|e| e.to_string())?;
    Ok((name_of(source), scenario))
}

/// How the catalog names a source: a built-in's name, a file's path.
#[must_use]
pub fn name_of(source: &Source) -> String {
    match &source.origin {
        quatcopter_files::SourceOrigin::Builtin(n) => (*n).to_owned(),
        quatcopter_files::SourceOrigin::File(p) => Path::new(p).display().to_string(),
    }
}
