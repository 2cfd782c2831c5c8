//! A run's output folder, replaced whole: a run writes its files into a staging folder beside
//! the target and, once every file is complete, the staging folder takes the target's place in
//! one rename. Whoever looks at the target (a reader, the next run, a run killed part way) sees
//! the previous run's complete set of files or the new run's, never a mix.
//!
//! On Linux the swap is one `renameat2(RENAME_EXCHANGE)`: atomic, and the old set is then removed
//! from where the staging folder was. Elsewhere (or on a file system that cannot exchange) it is
//! two renames, old set aside then new set in, with a moment in between when the target is
//! missing and the old set is complete beside it.
//!
//! The folder belongs to the run: an existing target may hold only a run's own files (the
//! resolved scenario, the time series, the summary, viewer recordings, also in subfolders) and
//! temporary files left by an interrupted write. A folder holding anything else (a project's sources, the current
//! directory) is refused before the run starts, so replacing it never removes a user's file.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::{RecordError, SUMMARY_FILE, TIMESERIES_FILE, is_temporary};

/// The resolved scenario a run writes beside its results.
pub const SCENARIO_FILE: &str = "scenario.toml";

/// The files of a run's output set, besides viewer recordings (`*.rrd`).
pub const RUN_FILES: [&str; 3] = [SCENARIO_FILE, TIMESERIES_FILE, SUMMARY_FILE];

/// Marks a staging folder: `.<target name>.partial-<pid>-<n>`.
const STAGING_MARK: &str = ".partial-";

/// A run's output folder while the run writes it: see the module docs.
#[derive(Debug)]
pub struct RunFolder {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl RunFolder {
    /// Check that `target` is absent or a run's folder, and make the staging folder beside it.
    /// Staging folders of runs that were killed (their process is gone) are removed.
    pub fn begin(target: &Path) -> Result<Self, RecordError> {
        let io_err = |source: io::Error| RecordError::Io {
            path: target.to_path_buf(),
            source,
        };
        let not_run = |problem: String| RecordError::NotARunFolder {
            path: target.to_path_buf(),
            problem,
        };
        match fs::symlink_metadata(target) {
            Ok(m) if m.is_dir() => {
                let foreign = foreign_entries(target).map_err(io_err)?;
                if !foreign.is_empty() {
                    let shown: Vec<String> = foreign.iter().take(5).cloned().collect();
                    let more = foreign.len().saturating_sub(shown.len());
                    let tail = if more > 0 {
                        format!(" and {more} more")
                    } else {
                        String::new()
                    };
                    return Err(not_run(format!(
                        "it holds {}{tail}, which a run does not write; a run replaces its \
                         output folder whole, so give an empty folder or a run's own",
                        shown.join(", ")
                    )));
                }
            }
            Ok(m) if m.file_type().is_symlink() => {
                return Err(not_run(
                    "it is a symbolic link; give the folder it points to".into(),
                ));
            }
            Ok(_) => return Err(not_run("it is a file, not a folder".into())),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_err(e)),
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| not_run("it has no folder name of its own (`.`, `..` or `/`)".into()))?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(|source| RecordError::Io {
            path: parent.clone(),
            source,
        })?;
        remove_abandoned(&parent, &name);
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let staging = parent.join(format!(".{name}{STAGING_MARK}{}-{n}", std::process::id()));
        // Named by the folder the user gave: the staging folder is ours.
        fs::create_dir(&staging).map_err(io_err)?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Where the run writes its files until [`Self::commit`].
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the files end up in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Put the new set in the target's place; the old set, if any, is removed.
    pub fn commit(mut self) -> Result<(), RecordError> {
        let io_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| RecordError::Io { path, source }
        };
        // A run that also wrote outside the staging folder in the meantime (another run into the
        // same target) is replaced: the last run to finish wins, each set whole.
        if fs::symlink_metadata(&self.target).is_err() {
            fs::rename(&self.staging, &self.target).map_err(io_err(&self.target))?;
        } else if exchange(&self.staging, &self.target).is_ok() {
            // The old set is now where the staging folder was.
            fs::remove_dir_all(&self.staging).map_err(io_err(&self.staging))?;
        } else {
            let mut old = self.staging.clone().into_os_string();
            old.push(".old");
            let old = PathBuf::from(old);
            fs::rename(&self.target, &old).map_err(io_err(&self.target))?;
            fs::rename(&self.staging, &self.target).map_err(io_err(&self.target))?;
            fs::remove_dir_all(&old).map_err(io_err(&old))?;
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for RunFolder {
    /// A run that did not commit leaves the target as it was.
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging); // only ever our own staging folder
        }
    }
}

/// Swap two paths in one step.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(io::Error::from)
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> io::Result<()> {
    Err(io::Error::from(io::ErrorKind::Unsupported))
}

/// The names in `dir` that are not a run's: not one of [`RUN_FILES`], not a recording (a `.rrd`
/// file, also in a subfolder of recordings only), not a temporary file of an interrupted write.
fn foreign_entries(dir: &Path) -> io::Result<Vec<String>> {
    let mut foreign = Vec::new();
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let kind = entry.file_type()?;
        let ours = if kind.is_file() {
            RUN_FILES.contains(&name.as_str()) || is_recording(&name)
        } else {
            kind.is_dir() && recordings_only(&entry.path())?
        };
        if !ours {
            foreign.push(name);
        }
    }
    foreign.sort();
    Ok(foreign)
}

fn is_recording(name: &str) -> bool {
    name.ends_with(".rrd") || is_temporary(name)
}

/// Whether a folder holds recordings and folders of recordings only, and something (an empty
/// folder is not a run's: no run leaves one).
fn recordings_only(dir: &Path) -> io::Result<bool> {
    let mut any = false;
    for entry in fs::read_dir(dir)? {
        any = true;
        let entry = entry?;
        let kind = entry.file_type()?;
        let ours = if kind.is_file() {
            is_recording(&entry.file_name().to_string_lossy())
        } else {
            kind.is_dir() && recordings_only(&entry.path())?
        };
        if !ours {
            return Ok(false);
        }
    }
    Ok(any)
}

/// Remove the staging folders for `name` under `parent` whose process has ended (a run killed
/// before its commit). Only where a process's liveness can be read (`/proc`); elsewhere they stay
/// (hidden, and harmless).
fn remove_abandoned(parent: &Path, name: &str) {
    let proc = Path::new("/proc/self");
    if !proc.exists() {
        return;
    }
    let prefix = format!(".{name}{STAGING_MARK}");
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&prefix) else {
            continue;
        };
        let pid = rest.split(['-', '.']).next().unwrap_or_default();
        let alive = pid
            .parse::<u32>()
            .is_ok_and(|p| p == std::process::id() || Path::new(&format!("/proc/{p}")).exists());
        if !alive {
            let _ = fs::remove_dir_all(entry.path()); // a dead run's staging folder
        }
    }
}
