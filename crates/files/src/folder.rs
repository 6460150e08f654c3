//! A folder written whole: its files go into a fresh hidden folder next to
//! it, which then takes its place in one step.
//!
//! So a run folder always holds one complete run: the previous one until the
//! new one is complete, then the new one, never a mix. An error or a panic
//! removes the hidden folder (its `Drop`); a killed process leaves it behind
//! (`.NAME.partial-PID-XXXXXX`, next to the folder), and the next write into
//! the same folder removes it once that process is gone.

use std::ffi::OsStr;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::error::FilesError;

/// What may be replaced: a folder holding only what these names allow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contents {
    /// A run's folder (`quatcopter run`): `log.csv`, `log.ulg`, `log.mcap`, `summary.json`,
    /// `scenario.toml`, `replay.html`, `plots/`, and the `scheme.dot` and
    /// `scheme.md` that `quatcopter scheme` writes into the same default
    /// folder.
    Run,
    /// A folder of figures (`plots/`): `*.png` and `*.svg`.
    Figures,
}

impl Contents {
    /// Whether an entry of this name (a folder when `dir`) is ours.
    fn allows(self, name: &str, dir: bool) -> bool {
        // Leftovers of older versions, which wrote `.NAME.partial` files.
        if name.starts_with('.') && name.ends_with(".partial") && !dir {
            return true;
        }
        match self {
            Contents::Run => {
                (dir && name == "plots")
                    || (!dir
                        && matches!(
                            name,
                            "log.csv"
                                | "log.ulg"
                                | "log.mcap"
                                | "summary.json"
                                | "scenario.toml"
                                | "replay.html"
                                | "scheme.dot"
                                | "scheme.md"
                        ))
            }
            Contents::Figures => !dir && (name.ends_with(".png") || name.ends_with(".svg")),
        }
    }

    fn what(self) -> &'static str {
        match self {
            Contents::Run => "a run",
            Contents::Figures => "figures",
        }
    }
}

/// A folder being written: files go into [`StagedDir::path`]; [`StagedDir::commit`]
/// puts the folder in place of the target. Dropped without `commit`, the
/// staged folder is removed and the target is left as it was.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    shown: PathBuf,
    staging: Option<tempfile::TempDir>,
}

impl StagedDir {
    /// Starts writing `dir` (as the user named it; created with its parents
    /// if needed). An existing `dir` must be a folder holding nothing but
    /// what `contents` allows: it is replaced as a whole on commit.
    ///
    /// # Errors
    /// [`FilesError::Folder`]: `dir` is a file, holds files quatcopter did not
    /// write, or its parent folder cannot be written.
    pub fn new(dir: &Path, contents: Contents) -> Result<Self, FilesError> {
        let shown = dir.to_path_buf();
        let fail = |problem: String| FilesError::Folder {
            dir: shown.clone(),
            problem,
        };
        let target = match fs::symlink_metadata(dir) {
            Ok(_) => {
                // Follow links: the folder they point to is replaced.
                let meta = fs::metadata(dir).map_err(|e| fail(os_words(&e)))?;
                if !meta.is_dir() {
                    return Err(fail(format!(
                        "it is a file, not a folder; give a folder (it is created if needed) to hold {}",
                        contents.what()
                    )));
                }
                let real = fs::canonicalize(dir).map_err(|e| fail(os_words(&e)))?;
                check_contents(&real, contents).map_err(fail)?;
                real
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                std::path::absolute(dir).map_err(|e| fail(os_words(&e)))?
            }
            Err(e) => return Err(fail(os_words(&e))),
        };
        let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
            return Err(fail(
                "it is a file-system root; give a folder inside it".into(),
            ));
        };
        fs::create_dir_all(parent).map_err(|e| {
            let file = parent
                .ancestors()
                .find(|a| fs::metadata(a).is_ok_and(|m| !m.is_dir()));
            fail(match file {
                Some(f) => format!("`{}` is a file, not a folder", f.display()),
                None => format!(
                    "its folder `{}` cannot be created ({})",
                    parent.display(),
                    os_words(&e)
                ),
            })
        })?;
        remove_abandoned(parent, name);
        let staging = tempfile::Builder::new()
            .prefix(&format!(
                ".{}.partial-{}-",
                name.to_string_lossy(),
                std::process::id()
            ))
            .tempdir_in(parent)
            .map_err(|e| {
                fail(format!(
                    "its folder `{}` cannot be written ({}); {} is written there first, beside `{}`, then put in its place",
                    parent.display(),
                    os_words(&e),
                    contents.what(),
                    name.to_string_lossy()
                ))
            })?;
        Ok(Self {
            target,
            shown,
            staging: Some(staging),
        })
    }

    /// Where to write the folder's files.
    #[must_use]
    pub fn path(&self) -> &Path {
        self.staging.as_ref().map_or(&self.target, |s| s.path())
    }

    /// The folder as the user named it (for messages).
    #[must_use]
    pub fn shown(&self) -> &Path {
        &self.shown
    }

    /// Puts the written folder in place of the target, in one step where the
    /// system can swap two folders (Linux `renameat2(RENAME_EXCHANGE)`,
    /// macOS), and removes the previous content.
    ///
    /// # Errors
    /// [`FilesError::Folder`] when the folder cannot be put in place; the
    /// target is then as it was.
    pub fn commit(mut self) -> Result<PathBuf, FilesError> {
        let Some(staging) = self.staging.take() else {
            return Ok(self.shown.clone());
        };
        let staged = staging.keep();
        let fail = |e: &io::Error, staged: &Path| {
            let _ = fs::remove_dir_all(staged);
            FilesError::Folder {
                dir: self.shown.clone(),
                problem: format!("cannot put the new folder in place ({})", os_words(e)),
            }
        };
        // Nothing there (or an empty folder): one rename.
        match fs::rename(&staged, &self.target) {
            Ok(()) => return Ok(self.shown.clone()),
            Err(e) if !self.target.exists() => return Err(fail(&e, &staged)),
            Err(_) => {}
        }
        match swap(&staged, &self.target) {
            // `staged` now holds the previous content.
            Ok(()) => {
                let _ = fs::remove_dir_all(&staged);
                Ok(self.shown.clone())
            }
            Err(_) => {
                // No atomic swap here: move the old folder aside, the new one
                // in, then remove the old one.
                let old = staged.with_file_name(format!(
                    "{}.old",
                    staged
                        .file_name()
                        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
                ));
                fs::rename(&self.target, &old).map_err(|e| fail(&e, &staged))?;
                if let Err(e) = fs::rename(&staged, &self.target) {
                    let _ = fs::rename(&old, &self.target);
                    return Err(fail(&e, &staged));
                }
                let _ = fs::remove_dir_all(&old);
                Ok(self.shown.clone())
            }
        }
    }
}

/// Creates the folder `dir` and its parents if needed, with an error that
/// names the user's path and what is in the way.
///
/// # Errors
/// [`FilesError::Folder`]: a part of `dir` is a file, or it cannot be created.
pub fn create(dir: &Path) -> Result<(), FilesError> {
    fs::create_dir_all(dir).map_err(|e| {
        let file = dir
            .ancestors()
            .find(|a| fs::metadata(a).is_ok_and(|m| !m.is_dir()));
        FilesError::Folder {
            dir: dir.to_path_buf(),
            problem: match file {
                Some(f) if f == dir => "it is a file, not a folder".to_owned(),
                Some(f) => format!("`{}` is a file, not a folder", f.display()),
                None => os_words(&e),
            },
        }
    })
}

/// Exchanges two folders in one step.
#[cfg(any(target_os = "linux", target_os = "macos"))]
fn swap(a: &Path, b: &Path) -> io::Result<()> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(io::Error::from)
}

/// No atomic exchange on this system.
#[cfg(not(any(target_os = "linux", target_os = "macos")))]
fn swap(_: &Path, _: &Path) -> io::Result<()> {
    Err(io::Error::from(io::ErrorKind::Unsupported))
}

/// `Err(problem)` when `dir` holds an entry `contents` does not allow.
fn check_contents(dir: &Path, contents: Contents) -> Result<(), String> {
    let entries = fs::read_dir(dir).map_err(|e| os_words(&e))?;
    let mut foreign: Vec<String> = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| os_words(&e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        let ok = contents.allows(&name, is_dir)
            && (!is_dir
                || name != "plots"
                || check_contents(&entry.path(), Contents::Figures).is_ok());
        if !ok {
            foreign.push(if is_dir { format!("{name}/") } else { name });
        }
    }
    if foreign.is_empty() {
        return Ok(());
    }
    foreign.sort();
    let more = if foreign.len() > 3 {
        format!(" and {} more", foreign.len() - 3)
    } else {
        String::new()
    };
    foreign.truncate(3);
    Err(format!(
        "it holds {}{more}, which quatcopter did not write, and writing {} here would replace the whole folder; give a new or empty folder, or one quatcopter wrote",
        foreign
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", "),
        contents.what()
    ))
}

/// Removes `.NAME.partial-PID-*` folders (and their `.old` twins) next to
/// `NAME` left by processes that are gone (killed mid-write).
fn remove_abandoned(parent: &Path, name: &OsStr) {
    let prefix = format!(".{}.partial-", name.to_string_lossy());
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(rest) = file_name.to_str().and_then(|n| n.strip_prefix(&prefix)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && process_is_gone(pid) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// Whether no process `pid` runs (only known on Linux; elsewhere the
/// leftover is kept).
fn process_is_gone(pid: u32) -> bool {
    cfg!(target_os = "linux") && !Path::new("/proc").join(pid.to_string()).exists()
}

/// An I/O error in words a newcomer can act on (kept with the crate's
/// error, which says its I/O errors so).
pub use crate::error::os_words;
