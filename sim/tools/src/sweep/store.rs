//! The output folder as a store: `sweep.json` (the sweep and its fingerprint), which claims the
//! folder for one sweep, and the case records under `cases/`, written atomically as each case
//! finishes and read back to resume or merge.

use super::record::CaseRecord;
use super::{Case, Sweep, SweepRunError, spec};
use serde::{Deserialize, Serialize};
use sim::stable::Fnv1a;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The sweep's description in its output folder.
pub const MANIFEST_FILE: &str = "sweep.json";
/// The folder of case records.
pub const CASES_DIR: &str = "cases";
/// Version of the output folder's layout.
pub(super) const FORMAT: u32 = 1;

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: u32,
    pub fingerprint: String,
    pub case_count: usize,
    pub sweep: Sweep,
}

/// The sweep's fingerprint: its own description, the base scenario's text, every file its cases
/// read (by content, so the same inputs at another path agree) and the simulator's version.
pub fn fingerprint(sweep: &Sweep, cases: &[Case]) -> Result<String, SweepRunError> {
    let mut h = Fnv1a::new();
    h.write(env!("CARGO_PKG_VERSION").as_bytes());
    h.write(&serde_json::to_vec(sweep).unwrap_or_default());
    let read = |path: &Path| {
        std::fs::read(path).map_err(|e| SweepRunError::Read {
            path: path.to_path_buf(),
            message: format!("cannot read: {e}"),
        })
    };
    h.write(&read(&sweep.base)?);
    let mut files = std::collections::BTreeSet::new();
    for c in cases {
        if let Ok(s) = sweep.scenario(c) {
            files.extend(s.chassis.clone());
            if let sim::scenario::TerrainConfig::Heightfield(t) = &s.terrain
                && let sim::scenario::HeightfieldSource::File(f) = &t.source
            {
                files.insert(f.clone());
            }
            if let sim::scenario::ControllerConfig::Fuzzy(f) = &s.controller {
                files.insert(f.rule_base.clone());
            }
            if let sim::scenario::ControllerConfig::AntiRollover(a) = &s.controller
                && !a.fuzzy.rule_base.as_os_str().is_empty()
            {
                files.insert(a.fuzzy.rule_base.clone());
            }
            if let sim::scenario::ControllerConfig::Fmu(f) = &s.controller {
                files.insert(f.fmu.clone());
            }
        }
    }
    let mut contents: Vec<u64> = Vec::new();
    for f in &files {
        let mut fh = Fnv1a::new();
        fh.write(&read(f)?);
        contents.push(fh.value());
    }
    contents.sort_unstable();
    for c in contents {
        h.write(&c.to_le_bytes());
    }
    Ok(h.hex())
}

/// The record file of case `id`.
pub fn record_path(dir: &Path, id: usize) -> PathBuf {
    dir.join(CASES_DIR).join(format!("{id:06}.json"))
}

/// The lock file that marks a folder as in use by a running sweep or merge.
pub const LOCK_FILE: &str = ".lock";

/// A sweep folder held by this process until dropped: an exclusive lock on its `.lock` file,
/// which the system releases however the process ends (a killed run leaves no stale lock).
#[derive(Debug)]
pub(super) struct FolderLock {
    _file: std::fs::File,
}

/// Make `dir` and take its lock; a folder another sweep or merge is writing is refused.
pub(super) fn lock_dir(dir: &Path) -> Result<FolderLock, SweepRunError> {
    let write_err = |path: &Path| {
        let path = path.to_path_buf();
        move |source| SweepRunError::Write { path, source }
    };
    std::fs::create_dir_all(dir).map_err(write_err(dir))?;
    let path = dir.join(LOCK_FILE);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(write_err(&path))?;
    match file.try_lock() {
        Ok(()) => Ok(FolderLock { _file: file }),
        Err(std::fs::TryLockError::WouldBlock) => Err(SweepRunError::Busy {
            dir: dir.to_path_buf(),
        }),
        Err(std::fs::TryLockError::Error(source)) => Err(SweepRunError::Write { path, source }),
    }
}

/// Make the folder, or check that it holds this sweep; write the manifest.
pub(super) fn prepare_dir(dir: &Path, manifest: &Manifest) -> Result<(), SweepRunError> {
    let mpath = dir.join(MANIFEST_FILE);
    let cases = claim_dir(dir, manifest)?;
    remove_temporaries(dir);
    remove_temporaries(&cases);
    write_json(&mpath, manifest)
}

/// Check that `dir` holds no other sweep (its `sweep.json` has `ours`' fingerprint, or there is
/// none) and make its `cases/` folder.
pub(super) fn claim_dir(dir: &Path, ours: &Manifest) -> Result<PathBuf, SweepRunError> {
    if dir.join(MANIFEST_FILE).is_file() {
        same_sweep(dir, ours, &read_manifest(dir)?)?;
    }
    let cases = dir.join(CASES_DIR);
    std::fs::create_dir_all(&cases).map_err(|source| SweepRunError::Write {
        path: cases.clone(),
        source,
    })?;
    Ok(cases)
}

pub(super) fn same_sweep(
    dir: &Path,
    ours: &Manifest,
    found: &Manifest,
) -> Result<(), SweepRunError> {
    if found.fingerprint == ours.fingerprint {
        return Ok(());
    }
    Err(SweepRunError::OtherSweep {
        dir: dir.to_path_buf(),
        expected: format!("`{}` {}", ours.sweep.name, ours.fingerprint),
        found: format!("`{}` {}", found.sweep.name, found.fingerprint),
    })
}

pub(super) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), SweepRunError> {
    use sim::record::RecordError;
    sim::record::write_json_atomically(path, value).map_err(|e| match e {
        RecordError::Io { path, source } => SweepRunError::Write { path, source },
        e => SweepRunError::Write {
            path: path.to_path_buf(),
            source: std::io::Error::other(sim::error_chain::ErrorChain(&e).to_string()),
        },
    })
}

/// Temporary files an interrupted atomic write left behind (`.NAME.tmp-PID`).
pub(super) fn remove_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        if sim::record::is_temporary(&e.file_name().to_string_lossy()) {
            let _ = std::fs::remove_file(e.path()); // only ever our own temporary files
        }
    }
}

/// The manifest of an output folder.
pub fn read_manifest(dir: &Path) -> Result<Manifest, SweepRunError> {
    let path = dir.join(MANIFEST_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| SweepRunError::Read {
        path: path.clone(),
        message: format!("cannot read the sweep's description: {e}"),
    })?;
    if text.trim().is_empty() {
        return Err(SweepRunError::Read {
            path,
            message: "the file is empty: no sweep's description".into(),
        });
    }
    let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepRunError::Read {
        path: path.clone(),
        message: format!("not a sweep description: {e}"),
    })?;
    if m.format != FORMAT {
        return Err(SweepRunError::Read {
            path,
            message: format!("layout version {} (this build reads {FORMAT})", m.format),
        });
    }
    let mut m = m;
    for a in &mut m.sweep.axes {
        a.numbers = spec::numbers_of(&a.values);
    }
    Ok(m)
}

/// The manifest of an output folder, `None` where the folder has no `sweep.json` (a results
/// table copied on its own).
pub fn read_manifest_if_present(dir: &Path) -> Result<Option<Manifest>, SweepRunError> {
    match std::fs::metadata(dir.join(MANIFEST_FILE)) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        _ => read_manifest(dir).map(Some),
    }
}

/// The case records of an output folder that belong to the sweep `fingerprint`. A record that
/// cannot be read (a file cut short by hand, say) is left out, so its case runs again.
pub fn read_records(
    dir: &Path,
    fingerprint: &str,
) -> Result<BTreeMap<usize, CaseRecord>, SweepRunError> {
    let cases = dir.join(CASES_DIR);
    let mut out = BTreeMap::new();
    let Ok(entries) = std::fs::read_dir(&cases) else {
        return Ok(out);
    };
    for e in entries.flatten() {
        let path = e.path();
        if path.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        match serde_json::from_str::<CaseRecord>(&text) {
            Ok(r) if r.fingerprint == fingerprint => {
                out.insert(r.case.id, r);
            }
            Ok(_) => {
                return Err(SweepRunError::Read {
                    path,
                    message: "a case record of a different sweep".into(),
                });
            }
            Err(_) => {}
        }
    }
    Ok(out)
}
