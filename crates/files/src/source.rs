//! Where a scenario's text comes from: a file, or a built-in scenario.

use std::path::{Path, PathBuf};

use crate::builtin;

/// Where a [`Source`] was read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A file, at this path (as the user gave it).
    File(PathBuf),
    /// The built-in scenario of this name ([`builtin::SCENARIOS`]).
    Builtin(&'static str),
}

/// A scenario's text and its names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// Shown in messages: the path as given, or `NAME (built-in)`.
    pub label: String,
    /// Names the output folder (`runs/<name>`): the file's stem, or the
    /// built-in's name.
    pub name: String,
    /// The scenario's TOML text.
    pub text: String,
    /// Where it came from.
    pub origin: Origin,
}

/// Why a scenario's text could not be had.
#[derive(Debug, thiserror::Error)]
#[error("cannot read scenario `{name}`: {source}{hint}")]
pub struct SourceError {
    /// The argument as given.
    pub name: String,
    /// What the operating system said.
    #[source]
    pub source: std::io::Error,
    /// What would be valid.
    pub hint: String,
}

impl Source {
    /// The built-in scenario `name`, if there is one.
    #[must_use]
    pub fn builtin(name: &str) -> Option<Source> {
        let (name, text) = builtin::SCENARIOS.iter().find(|(n, _)| *n == name)?;
        Some(Source {
            label: format!("{name} (built-in)"),
            name: (*name).to_owned(),
            text: (*text).to_owned(),
            origin: Origin::Builtin(name),
        })
    }
}

/// The scenario `arg` names: the file at that path, or else the built-in
/// scenario of that name.
///
/// # Errors
/// Neither a readable file nor a built-in name.
pub fn load(arg: &str) -> Result<Source, SourceError> {
    let path = Path::new(arg);
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(Source {
            label: arg.to_owned(),
            name: path
                .file_stem()
                .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned()),
            text,
            origin: Origin::File(path.to_path_buf()),
        }),
        Err(source) => match Source::builtin(arg) {
            Some(s) => Ok(s),
            None => Err(SourceError {
                name: arg.to_owned(),
                source,
                hint: format!(
                    " (nor is it a built-in scenario: {})",
                    builtin::names().collect::<Vec<_>>().join(", ")
                ),
            }),
        },
    }
}
