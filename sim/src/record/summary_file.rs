//! `summary.json`, replaced atomically so a crash never leaves half a summary.

use super::RecordError;
use crate::metrics::Summary;
use std::fs::{self, File};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The file name of the summary in a run's output directory.
pub const SUMMARY_FILE: &str = "summary.json";

/// Write the summary to `path` atomically (see [`write_json_atomically`]).
pub fn write_summary(path: &Path, summary: &Summary) -> Result<(), RecordError> {
    write_json_atomically(path, summary)
}

/// Write `value` as pretty JSON to a temporary file beside `path` (same directory, so the
/// rename never crosses file systems), sync it, then rename it over `path`. Readers see the old
/// file or the new one, never a part. On failure the temporary file is removed and `path` is
/// left as it was.
pub fn write_json_atomically(
    path: &Path,
    value: &impl serde::Serialize,
) -> Result<(), RecordError> {
    let tmp = temp_path(path);
    let result = write_then_rename(&tmp, path, value);
    if result.is_err() {
        // Only ever our own temporary file; it may not exist yet.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// `.<name>.tmp-<pid>` in the same directory.
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "summary".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

fn write_then_rename(
    tmp: &Path,
    path: &Path,
    value: &impl serde::Serialize,
) -> Result<(), RecordError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| RecordError::Io { path: p, source }
    };
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|source| RecordError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    bytes.push(b'\n');
    let mut file = File::create(tmp).map_err(io(tmp))?;
    file.write_all(&bytes).map_err(io(tmp))?;
    file.sync_all().map_err(io(tmp))?;
    drop(file);
    fs::rename(tmp, path).map_err(io(path))
}
