//! `summary.json`, replaced atomically so a crash never leaves half a summary.

use super::RecordError;
use super::atomic::write_atomically;
use crate::metrics::Summary;
use std::path::Path;

/// The file name of the summary in a run's output directory.
pub const SUMMARY_FILE: &str = "summary.json";

/// Write the summary to `path` atomically (see [`write_json_atomically`]).
pub fn write_summary(path: &Path, summary: &Summary) -> Result<(), RecordError> {
    write_json_atomically(path, summary)
}

/// Write `value` as pretty JSON, with a final newline, through [`write_atomically`]: readers
/// see the old file or the new one, never a part, and on failure `path` is left as it was.
pub fn write_json_atomically(
    path: &Path,
    value: &impl serde::Serialize,
) -> Result<(), RecordError> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|source| RecordError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    bytes.push(b'\n');
    write_atomically(path, &bytes).map_err(|source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    })
}
