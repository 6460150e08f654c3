//! Where a scenario's text comes from: a file, or a built-in scenario.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::builtin;

/// Where a [`Source`] was read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SourceOrigin {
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
    pub origin: SourceOrigin,
}

/// The largest scenario file [`load`] reads, bytes (10 MB; the default of
/// the scenario crate's text limit). [`load_with_limit`] takes another.
pub const MAX_SCENARIO_BYTES: usize = 10_000_000;

/// Why a scenario's text could not be had.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SourceError {
    /// A path that exists (a file, a folder, a link) could not be read as
    /// a scenario. It is never replaced by a built-in of the same name.
    #[error("cannot read scenario file `{arg}`: {reason}{}", shadow_note(arg, *shadows_builtin))]
    Unreadable {
        /// The argument as given.
        arg: String,
        /// What is wrong, in words.
        reason: String,
        /// Whether `arg` is also a built-in's name (which is not used).
        shadows_builtin: bool,
    },
    /// The file is larger than the limit ([`MAX_SCENARIO_BYTES`]).
    #[error(
        "cannot read scenario file `{arg}`: it is larger than {limit} bytes, the limit for a scenario file (is it a scenario? `load_with_limit` reads larger ones)"
    )]
    TooLarge {
        /// The argument as given.
        arg: String,
        /// The limit, bytes.
        limit: usize,
    },
    /// No such path, and no built-in of that name.
    #[error(
        "no scenario `{arg}`: there is no such file, nor a built-in scenario of that name (built-ins: {builtins})"
    )]
    NotFound {
        /// The argument as given.
        arg: String,
        /// The built-in names, comma-separated.
        builtins: String,
    },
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
            origin: SourceOrigin::Builtin(name),
        })
    }

    /// The scenario file at `path`, read whole (at most `limit` bytes);
    /// `arg` is how the user named it.
    ///
    /// # Errors
    /// The file cannot be read, is a folder, is larger than the limit or
    /// is not UTF-8 text.
    pub fn file(path: &Path, arg: &str, limit: usize) -> Result<Source, SourceError> {
        let text = read_bounded(path, limit).map_err(|reason| match reason {
            Unread::TooLarge => SourceError::TooLarge {
                arg: arg.to_owned(),
                limit,
            },
            Unread::Other(reason) => SourceError::Unreadable {
                arg: arg.to_owned(),
                reason,
                shadows_builtin: builtin::get(arg).is_some(),
            },
        })?;
        Ok(Source {
            label: arg.to_owned(),
            name: path
                .file_stem()
                .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned()),
            text,
            origin: SourceOrigin::File(path.to_path_buf()),
        })
    }
}

/// The scenario `arg` names. A path that exists (a file, a folder, a link,
/// even a broken one) is read as a file, and its errors are reported; only
/// when nothing exists at that path is `arg` the name of a built-in
/// scenario ([`builtin::SCENARIOS`]).
///
/// # Errors
/// A path that exists but does not read as a scenario's text
/// ([`SourceError::Unreadable`], [`SourceError::TooLarge`]), or neither a
/// path nor a built-in name ([`SourceError::NotFound`]).
///
/// ```
/// use quatcopter_files::source::{SourceOrigin, load};
///
/// let s = load("paper-loop").unwrap(); // no file of that name here
/// assert_eq!(s.origin, SourceOrigin::Builtin("paper-loop"));
/// let err = load("no-such-scenario").unwrap_err();
/// assert!(err.to_string().contains("paper-circle"), "{err}");
/// ```
pub fn load(arg: &str) -> Result<Source, SourceError> {
    load_with_limit(arg, MAX_SCENARIO_BYTES)
}

/// [`load`], reading a file of at most `limit` bytes.
///
/// # Errors
/// As [`load`].
pub fn load_with_limit(arg: &str, limit: usize) -> Result<Source, SourceError> {
    let path = Path::new(arg);
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Source::builtin(arg).ok_or_else(|| SourceError::NotFound {
                arg: arg.to_owned(),
                builtins: builtin::names().collect::<Vec<_>>().join(", "),
            })
        }
        // It exists, or may (a parent folder that cannot be searched):
        // read it, and report what goes wrong.
        _ => Source::file(path, arg, limit),
    }
}

/// `" (a path NAME exists, so the built-in scenario NAME is not used ...)"`
/// when `arg` is a built-in's name.
fn shadow_note(arg: &str, shadows_builtin: bool) -> String {
    if shadows_builtin {
        format!(
            " (a path `{arg}` exists, so the built-in scenario `{arg}` is not used; run from another folder to use the built-in)"
        )
    } else {
        String::new()
    }
}

enum Unread {
    TooLarge,
    Other(String),
}

/// Reads at most `limit` bytes of `path` as UTF-8 text.
fn read_bounded(path: &Path, limit: usize) -> Result<String, Unread> {
    let os = |e: std::io::Error| Unread::Other(e.to_string());
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => {
            Unread::Other("it is a link to a file that does not exist".to_owned())
        }
        _ => os(e),
    })?;
    if meta.is_dir() {
        return Err(Unread::Other(
            "it is a folder, not a scenario file".to_owned(),
        ));
    }
    if meta.len() > limit as u64 {
        return Err(Unread::TooLarge);
    }
    let file = std::fs::File::open(path).map_err(os)?;
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(os)?;
    if bytes.len() > limit {
        return Err(Unread::TooLarge);
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        Unread::Other(format!(
            "it is not UTF-8 text (line {line}, byte {} of the file, is not; a scenario is a TOML text file)",
            at + 1
        ))
    })
}
