//! Merging: the output folders of a sweep's shards (or of any runs of the same sweep) combined
//! into the files one run would write.

use super::record::same_result;
use super::results::write_outputs;
use super::store::{
    MANIFEST_FILE, claim_dir, lock_dir, read_manifest, read_records, record_path, same_sweep,
};
use super::{CaseRecord, SweepRunError};
use sim::record::write_atomically;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The outcome of [`merge`].
#[derive(Debug, Clone, PartialEq)]
pub struct MergeOutcome {
    pub cases: usize,
    pub case_count: usize,
    /// Ids of the sweep's cases no input holds (the first few).
    pub missing: Vec<usize>,
    pub files: Vec<PathBuf>,
    pub map_note: Option<String>,
}

/// Combine the output folders of shards (or of any runs of the same sweep) into `out`: the same
/// `sweep.json`, case records, `results.csv`, `summary.md`, `map.png` and `map.svg` one run would write.
pub fn merge(
    inputs: &[PathBuf],
    out: &Path,
    font: Option<&Path>,
) -> Result<MergeOutcome, SweepRunError> {
    let first = inputs
        .first()
        .ok_or_else(|| SweepRunError::NothingToMerge("no folders given".into()))?;
    let manifest = read_manifest(first)?;
    let mut records: BTreeMap<usize, CaseRecord> = BTreeMap::new();
    for dir in inputs {
        same_sweep(dir, &manifest, &read_manifest(dir)?)?;
        for (id, r) in read_records(dir, &manifest.fingerprint)? {
            match records.get(&id) {
                Some(old) if !same_result(old, &r) => {
                    return Err(SweepRunError::Read {
                        path: record_path(dir, id),
                        message: format!(
                            "case {id} disagrees with the same case in an earlier folder \
                             (result hash {:?} against {:?})",
                            r.result_hash, old.result_hash
                        ),
                    });
                }
                Some(_) => {}
                None => {
                    records.insert(id, r);
                }
            }
        }
    }
    let _lock = lock_dir(out)?;
    claim_dir(out, &manifest)?;
    // The description's bytes as the shards wrote them (all alike: same fingerprint).
    let mpath = out.join(MANIFEST_FILE);
    let bytes = std::fs::read(first.join(MANIFEST_FILE)).map_err(|e| SweepRunError::Read {
        path: first.join(MANIFEST_FILE),
        message: e.to_string(),
    })?;
    write_atomically(&mpath, &bytes).map_err(|source| SweepRunError::Write {
        path: mpath.clone(),
        source,
    })?;
    for (id, r) in &records {
        let path = record_path(out, *id);
        if !path.is_file() {
            let bytes = serde_json::to_vec_pretty(r).map_err(|e| SweepRunError::Write {
                path: path.clone(),
                source: std::io::Error::other(e),
            })?;
            write_atomically(&path, &bytes)
                .map_err(|source| SweepRunError::Write { path, source })?;
        }
    }
    let (files, map_note) = write_outputs(out, &manifest.sweep, &records, font)?;
    let missing = (0..manifest.case_count)
        .filter(|id| !records.contains_key(id))
        .take(20)
        .collect();
    Ok(MergeOutcome {
        cases: records.len(),
        case_count: manifest.case_count,
        missing,
        files,
        map_note,
    })
}
