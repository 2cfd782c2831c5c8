//! The scenarios and assets shipped in the binary, addressable by name from any directory.
//!
//! `scenarios/` and `assets/` are embedded when the binary is built. A command given a path
//! that does not exist looks it up among them: `paper/drive_turn_30deg_5ms`,
//! `scenarios/paper/drive_turn_30deg_5ms.toml` and `sweeps/smoke_short_turns.sweep.toml` all name
//! shipped files, `paper` or `validation` a shipped folder. The shipped tree is written out once
//! to a folder named by its contents (under `$XDG_CACHE_HOME/chassis-sim`, `~/.cache/chassis-sim`,
//! or the temporary folder), so the paths inside the scenarios (a rule base, a chassis, a golden
//! trace: relative to the scenario file) resolve as in the repository, and the resolved
//! `scenario.toml` of a run stays rerunnable. Writing a tree removes the trees of other builds
//! that no running process holds (see [`LOCK_FILE`]), so the cache keeps one tree per binary in
//! use rather than one per binary ever built.

use std::io::Write as _;
use std::path::{Path, PathBuf};

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/shipped.rs"));
}

/// Why the shipped tree could not be written out.
#[derive(Debug, thiserror::Error)]
pub enum ShippedError {
    #[error("cannot write the shipped scenarios to {path}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "{name}: no such file or folder here ({cwd}), and nothing shipped of that name; \
         shipped: {list}"
    )]
    Unknown {
        name: String,
        cwd: String,
        list: String,
    },
    #[error("{0}: no such file or folder")]
    Missing(String),
}

/// The shipped files, each as its path from the repository root (`scenarios/paper/x.toml`) and
/// its bytes, in path order.
pub fn files() -> &'static [(&'static str, &'static [u8])] {
    embedded::FILES
}

/// The shipped scenario files (not sweep files, not golden traces), as their names under
/// `scenarios/` without the extension: `paper/drive_turn_30deg_9ms`.
pub fn scenario_names() -> Vec<&'static str> {
    files()
        .iter()
        .filter_map(|(path, _)| path.strip_prefix("scenarios/"))
        .filter(|p| p.ends_with(".toml") && !p.ends_with(".sweep.toml"))
        .filter_map(|p| p.strip_suffix(".toml"))
        .collect()
}

/// The shipped sweep files, as their names under `scenarios/`: `sweeps/x.sweep.toml`.
pub fn sweep_names() -> Vec<&'static str> {
    files()
        .iter()
        .filter_map(|(path, _)| path.strip_prefix("scenarios/"))
        .filter(|p| p.ends_with(".sweep.toml"))
        .collect()
}

/// The shipped rule bases, as their paths from the repository root: `assets/fuzzy/x.toml`.
pub fn rule_base_names() -> Vec<&'static str> {
    files()
        .iter()
        .map(|(path, _)| *path)
        .filter(|p| p.starts_with("assets/fuzzy/") && (p.ends_with(".toml") || p.ends_with(".fis")))
        .collect()
}

/// [`resolve`] for a rule base: a name neither here nor shipped is answered with the shipped
/// rule bases rather than the scenarios.
pub fn resolve_rule_base(path: &Path) -> Result<PathBuf, ShippedError> {
    resolve(path).map_err(|e| match e {
        ShippedError::Unknown { name, cwd, .. } => ShippedError::Unknown {
            name,
            cwd,
            list: rule_base_names().join(", "),
        },
        other => other,
    })
}

/// The folder the shipped tree is written to (written when missing or changed): it holds
/// `scenarios/` and `assets/` as in the repository. The process holds the tree's lock (see
/// [`hold`]) until it ends.
pub fn root() -> Result<PathBuf, ShippedError> {
    // Checked (every file read back) and locked once per process, however many names are
    // looked up.
    static HELD: std::sync::OnceLock<Option<std::fs::File>> = std::sync::OnceLock::new();
    let dir = root_path();
    if HELD.get().is_none() {
        let lock = hold(dir)?;
        let _ = HELD.set(lock);
    }
    Ok(dir.to_path_buf())
}

/// How often [`hold`] writes the tree again when another process removed it meanwhile.
const HOLD_ATTEMPTS: usize = 3;

/// The tree in `dir` checked, written when missing or changed, and a shared lock taken on its
/// [`LOCK_FILE`], returned to be held for as long as the tree is used (`None` where the lock
/// file cannot be made, in a folder that cannot be written: such a tree is used unlocked).
///
/// Each binary with other shipped files writes its own tree beside the others, so the cache
/// would grow by a tree per build. A process that writes a tree therefore removes the other
/// trees no process is using ([`prune_others`]). Whether one is in use is told by a lock rather
/// than by its age: a sweep may use a tree for days, and a process's lock ends with it however
/// it ends, so no stale mark is left behind. The lock is taken before the tree is checked,
/// and the check repeated after a write, so a tree removed between the check and the lock is
/// written again instead of used.
fn hold(dir: &Path) -> Result<Option<std::fs::File>, ShippedError> {
    let base = dir.parent().unwrap_or(dir);
    let mut wrote = false;
    for _ in 0..HOLD_ATTEMPTS {
        if dir.is_dir() {
            let lock = lock_shared(dir);
            if matches(dir) {
                if wrote {
                    prune_others(base, dir);
                }
                return Ok(lock);
            }
        }
        write_tree(base, dir)?;
        wrote = true;
    }
    Err(ShippedError::Write {
        path: dir.to_path_buf(),
        source: std::io::Error::other("another process removed it each time it was written"),
    })
}

/// The lock file in a written-out tree that marks it as in use (a shared lock per process).
pub const LOCK_FILE: &str = ".lock";

/// A shared lock on `dir`'s [`LOCK_FILE`], made when missing; `None` when it cannot be.
fn lock_shared(dir: &Path) -> Option<std::fs::File> {
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(dir.join(LOCK_FILE))
        .ok()?;
    file.lock_shared().ok()?;
    Some(file)
}

/// How long a tree without a [`LOCK_FILE`] is kept: it was written by a binary from before the
/// lock, which may be using it without one.
const UNMARKED_KEPT: std::time::Duration = std::time::Duration::from_secs(24 * 3600);

/// Whether `dir` has no lock file and was written within [`UNMARKED_KEPT`].
fn unmarked_and_recent(dir: &Path) -> bool {
    if dir.join(LOCK_FILE).exists() {
        return false;
    }
    let age = std::fs::metadata(dir)
        .and_then(|m| m.modified())
        .map(|t| t.elapsed().unwrap_or_default());
    age.map_or(true, |a| a < UNMARKED_KEPT)
}

/// Remove every other `shipped-*` tree under `base` whose lock no process holds: each is
/// locked exclusively while it is removed, so a process starting to use it waits, then finds
/// it gone and writes its own. A tree whose lock cannot be taken, or that cannot be removed,
/// is left as it is.
fn prune_others(base: &Path, keep: &Path) {
    let Ok(entries) = std::fs::read_dir(base) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let shipped = entry
            .file_name()
            .to_str()
            .is_some_and(|n| n.starts_with("shipped-"));
        if !shipped || path == keep || !path.is_dir() || unmarked_and_recent(&path) {
            continue;
        }
        let Ok(lock) = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(path.join(LOCK_FILE))
        else {
            continue;
        };
        if lock.try_lock().is_ok() {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
}

/// Where the shipped tree is (or would be) written: named by the hash of its contents.
fn root_path() -> &'static Path {
    static ROOT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    ROOT.get_or_init(|| {
        let mut hash = sim::stable::Fnv1a::new();
        for (path, bytes) in files() {
            hash.write(path.as_bytes());
            hash.write(&(bytes.len() as u64).to_le_bytes());
            hash.write(bytes);
        }
        cache_base().join(format!("shipped-{}", hash.hex()))
    })
}

/// A path inside the written-out shipped tree as the repository names it
/// (`scenarios/paper/x.toml`); `None` for any other path.
pub fn relative(path: &Path) -> Option<&Path> {
    path.strip_prefix(root_path()).ok()
}

/// `path` as given when it exists; otherwise (a relative path inside this folder) the shipped
/// file or folder of that name, written out; otherwise an error listing what is shipped.
pub fn resolve(path: &Path) -> Result<PathBuf, ShippedError> {
    if path.exists() {
        return Ok(path.to_path_buf());
    }
    if path.is_absolute() || path.starts_with("..") {
        return Err(ShippedError::Missing(path.display().to_string()));
    }
    match lookup(&path.to_string_lossy()) {
        Some(rel) => Ok(root()?.join(rel)),
        None => Err(ShippedError::Unknown {
            name: path.display().to_string(),
            cwd: std::env::current_dir()
                .map(|d| d.display().to_string())
                .unwrap_or_else(|_| ".".into()),
            list: scenario_names()
                .into_iter()
                .chain(sweep_names())
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

/// The shipped scenarios folder, written out.
pub fn scenarios() -> Result<PathBuf, ShippedError> {
    Ok(root()?.join("scenarios"))
}

/// The shipped path (from the repository root) that `name` stands for: as written, under
/// `scenarios/`, with `.toml` added, or a folder of them.
fn lookup(name: &str) -> Option<String> {
    let name = name.trim_start_matches("./").trim_end_matches('/');
    if name.is_empty() {
        return None;
    }
    let candidates = [
        name.to_string(),
        format!("{name}.toml"),
        format!("scenarios/{name}"),
        format!("scenarios/{name}.toml"),
    ];
    let files = files();
    for c in &candidates {
        if files.iter().any(|(p, _)| p == c) {
            return Some(c.clone());
        }
    }
    candidates
        .into_iter()
        .find(|c| files.iter().any(|(p, _)| p.starts_with(&format!("{c}/"))))
}

fn cache_base() -> PathBuf {
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")));
    match cache {
        Some(c) if c.is_absolute() => c.join("chassis-sim"),
        _ => std::env::temp_dir().join("chassis-sim"),
    }
}

/// Whether `dir` holds every shipped file with its shipped bytes.
fn matches(dir: &Path) -> bool {
    files()
        .iter()
        .all(|(path, bytes)| std::fs::read(dir.join(path)).is_ok_and(|on_disk| on_disk == *bytes))
}

/// Write the tree into a staging folder beside `dir` and move it into place; a tree another
/// process has put there meanwhile is kept (it has the same contents).
fn write_tree(base: &Path, dir: &Path) -> Result<(), ShippedError> {
    let failed = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ShippedError::Write { path, source }
    };
    std::fs::create_dir_all(base).map_err(failed(base))?;
    let staging = base.join(format!(
        ".{}.partial-{}",
        dir.file_name().unwrap_or_default().to_string_lossy(),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&staging);
    for (path, bytes) in files() {
        let file = staging.join(path);
        if let Some(parent) = file.parent() {
            std::fs::create_dir_all(parent).map_err(failed(parent))?;
        }
        let mut f = std::fs::File::create(&file).map_err(failed(&file))?;
        f.write_all(bytes).map_err(failed(&file))?;
    }
    if dir.exists() && !matches(dir) {
        // A changed or partial copy (edited by hand, say): replaced whole.
        let _ = std::fs::remove_dir_all(dir);
    }
    match std::fs::rename(&staging, dir) {
        Ok(()) => Ok(()),
        Err(_) if matches(dir) => {
            let _ = std::fs::remove_dir_all(&staging);
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            Err(failed(dir)(e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scenario_and_its_assets_are_shipped() {
        let names: Vec<&str> = files().iter().map(|(p, _)| *p).collect();
        for f in [
            "scenarios/paper/drive_turn_30deg_9ms.toml",
            "scenarios/sweeps/paper_speed_articulation.sweep.toml",
            "scenarios/regression/park_hold.golden.csv",
            "assets/chassis/forest_6wl.toml",
            "assets/fuzzy/anti_rollover_e_ec.toml",
        ] {
            assert!(names.contains(&f), "{f} not shipped");
        }
        let default = files()
            .iter()
            .find(|(p, _)| *p == "scenarios/paper/drive_turn_30deg_9ms.toml")
            .map(|(_, b)| *b);
        assert_eq!(
            default,
            Some(sim::scenario::DEFAULT_SCENARIO_TOML.as_bytes())
        );
    }

    /// Each build's binary writes its own tree, so without pruning the cache grew by one tree
    /// per build. Writing a tree removes the others, but never one another process is using.
    #[test]
    fn writing_a_tree_removes_the_other_trees_but_not_one_in_use() {
        let base =
            std::env::temp_dir().join(format!("chassis_shipped_prune_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let tree = |name: &str| {
            let dir = base.join(name);
            std::fs::create_dir_all(dir.join("scenarios")).expect("tree");
            std::fs::write(dir.join(LOCK_FILE), "").expect("lock file");
            dir
        };
        let stale = tree("shipped-0000000000000001");
        let in_use = tree("shipped-0000000000000002");
        let other = tree("runs");
        let user = lock_shared(&in_use).expect("a shared lock");
        let dir = base.join("shipped-0000000000000003");
        let held = hold(&dir).expect("written");
        assert!(held.is_some(), "the new tree is locked while in use");
        assert!(matches(&dir));
        assert!(!stale.exists(), "an unused tree is removed");
        assert!(in_use.exists(), "a tree another process holds is kept");
        assert!(other.exists(), "a folder that is no shipped tree is kept");
        // Once its user is gone, the next tree written removes it.
        drop(user);
        drop(held);
        let next = base.join("shipped-0000000000000004");
        hold(&next).expect("written");
        assert!(!in_use.exists() && !dir.exists() && next.exists());
        let _ = std::fs::remove_dir_all(&base);
    }

    /// A tree written by a binary from before the lock carries no lock file: it may be in use,
    /// so it is kept for a day.
    #[test]
    fn a_recent_tree_without_a_lock_file_is_kept() {
        let base =
            std::env::temp_dir().join(format!("chassis_shipped_unmarked_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let old = base.join("shipped-0000000000000001");
        std::fs::create_dir_all(&old).expect("tree");
        prune_others(&base, &base.join("shipped-0000000000000002"));
        assert!(old.exists());
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn names_find_files_and_folders_in_every_spelling() {
        for name in [
            "paper/drive_turn_30deg_5ms",
            "paper/drive_turn_30deg_5ms.toml",
            "scenarios/paper/drive_turn_30deg_5ms",
            "./scenarios/paper/drive_turn_30deg_5ms.toml",
        ] {
            assert_eq!(
                lookup(name).as_deref(),
                Some("scenarios/paper/drive_turn_30deg_5ms.toml"),
                "{name}"
            );
        }
        assert_eq!(lookup("paper").as_deref(), Some("scenarios/paper"));
        assert_eq!(lookup("paper/").as_deref(), Some("scenarios/paper"));
        assert_eq!(
            lookup("sweeps/smoke_short_turns.sweep.toml").as_deref(),
            Some("scenarios/sweeps/smoke_short_turns.sweep.toml")
        );
        assert_eq!(lookup("paper/drive_turn_30deg"), None);
        assert_eq!(lookup(""), None);
        assert!(scenario_names().contains(&"validation/tilt_table_straight"));
        assert!(!scenario_names().iter().any(|n| n.contains("sweep")));
    }
}
