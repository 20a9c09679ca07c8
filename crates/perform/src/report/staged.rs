//! Replacing an output directory whole: every file is written into a fresh hidden directory
//! beside the target, which takes the target's place only once everything is written.
//!
//! Writing in place (each file truncated and rewritten) leaves a mix after an interruption:
//! an old `report.json` beside new trajectories, or trajectories of another scenario that
//! the new report does not list. Staging gives the old complete directory or the new
//! complete one. The swap is two renames on the same filesystem (the target to a hidden
//! `.NAME.perform-old-PID`, the staging directory to the target), then the old one is
//! removed; only a SIGKILL between the two renames (microseconds) can leave the target
//! missing, with the old output intact under the hidden name. A SIGKILL while writing
//! leaves a hidden `.NAME.perform-partial-PID` beside the target, never a file inside it.
//!
//! Because the target is replaced whole, it must hold nothing but an earlier output:
//! [`OUTPUT_ENTRIES`]. A directory with anything else in it (a scenario file, say) is
//! refused rather than deleted.

use crate::PerformError;
use std::path::{Path, PathBuf};

/// The entries of an output directory: a target holding only these (or nothing) may be
/// replaced.
pub const OUTPUT_ENTRIES: [&str; 7] = [
    "report.json",
    "scores.csv",
    "metrics.csv",
    "runs",
    "figures",
    "report.html",
    "runs.geojson",
];

/// An output directory being written: files go under [`StagedDir::path`], and
/// [`StagedDir::commit`] puts the whole directory in the target's place. Dropped without a
/// commit (an error, an interruption), it removes what it wrote and leaves the target as it
/// was.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

fn io(path: &Path, source: std::io::Error) -> PerformError {
    PerformError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A hidden sibling of `target` named `.NAME.perform-TAG-PID`.
fn sibling(target: &Path, tag: &str) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    target.with_file_name(format!(".{name}.perform-{tag}-{}", std::process::id()))
}

/// Creates the parents of `target`; when one is a file, the error names that file (the
/// operating system's "not a directory" would name only the path asked for).
fn create_parents(target: &Path) -> Result<(), PerformError> {
    let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) else {
        return Ok(());
    };
    if let Some(file) = parent.ancestors().find(|a| a.exists() && !a.is_dir()) {
        return Err(PerformError::NotADirectory {
            path: target.to_path_buf(),
            file: file.to_path_buf(),
        });
    }
    std::fs::create_dir_all(parent).map_err(|e| io(parent, e))
}

/// Checks that `target` may be replaced: absent, or a directory holding only
/// [`OUTPUT_ENTRIES`].
fn check_replaceable(target: &Path) -> Result<(), PerformError> {
    let Ok(meta) = std::fs::metadata(target) else {
        return Ok(());
    };
    if !meta.is_dir() {
        return Err(PerformError::NotADirectory {
            path: target.to_path_buf(),
            file: target.to_path_buf(),
        });
    }
    let mut foreign = Vec::new();
    for entry in std::fs::read_dir(target).map_err(|e| io(target, e))? {
        let name = entry.map_err(|e| io(target, e))?.file_name();
        let name = name.to_string_lossy();
        if !OUTPUT_ENTRIES.contains(&name.as_ref()) {
            foreign.push(name.into_owned());
        }
    }
    if foreign.is_empty() {
        Ok(())
    } else {
        foreign.sort();
        Err(PerformError::ForeignOutputDir {
            path: target.to_path_buf(),
            foreign,
        })
    }
}

impl StagedDir {
    /// Stages a replacement for the directory `target`: checks that it may be replaced,
    /// creates its parents and a fresh hidden staging directory beside it.
    ///
    /// # Errors
    /// [`PerformError::NotADirectory`] when `target` or one of its parents is a file;
    /// [`PerformError::ForeignOutputDir`] when `target` holds anything but
    /// [`OUTPUT_ENTRIES`]; [`PerformError::Io`] when a directory cannot be created.
    pub fn new(target: &Path) -> Result<StagedDir, PerformError> {
        // A symbolic link is followed: the directory it points to is the one replaced.
        let target = if target.is_symlink() {
            std::fs::canonicalize(target).map_err(|e| io(target, e))?
        } else {
            target.to_path_buf()
        };
        check_replaceable(&target)?;
        create_parents(&target)?;
        let staging = sibling(&target, "partial");
        // A leftover of an earlier process with this id (killed while writing) goes first.
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(|e| io(&staging, e))?;
        }
        std::fs::create_dir(&staging).map_err(|e| io(&staging, e))?;
        Ok(StagedDir {
            target,
            staging,
            committed: false,
        })
    }

    /// The directory to write into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The directory that [`StagedDir::commit`] replaces.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Puts the staged directory in the target's place and removes the old target; returns
    /// the target.
    ///
    /// # Errors
    /// [`PerformError::Io`] if a rename fails; the old target is then put back.
    pub fn commit(mut self) -> Result<PathBuf, PerformError> {
        // Checked again: something may have been put there while the files were written.
        check_replaceable(&self.target)?;
        let old = sibling(&self.target, "old");
        let had_old = self.target.exists();
        if had_old {
            if old.exists() {
                std::fs::remove_dir_all(&old).map_err(|e| io(&old, e))?;
            }
            std::fs::rename(&self.target, &old).map_err(|e| io(&self.target, e))?;
        }
        if let Err(e) = std::fs::rename(&self.staging, &self.target) {
            if had_old {
                let _ = std::fs::rename(&old, &self.target);
            }
            return Err(io(&self.target, e));
        }
        self.committed = true;
        if had_old {
            std::fs::remove_dir_all(&old).map_err(|e| io(&old, e))?;
        }
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}
