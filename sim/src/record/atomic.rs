//! Replacing a file atomically: the new content goes to a temporary file beside the target (same
//! folder, so the rename never crosses file systems), is synced, then renamed over the target.
//! Readers see the old file or the new one, never a part; on failure the temporary file is
//! removed and the target is left as it was. Every result file the simulator rewrites (the
//! summary, a check's reports and golden traces, a sweep's records, tables and map) goes
//! through here.

use std::fs::{self, File};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

/// Replace `path` with `bytes`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    replace_file(path, |tmp| {
        let mut f = File::create(tmp)?;
        f.write_all(bytes)
    })
}

/// Replace `path` with what `write` puts into the temporary path it is given (for writers that
/// open the file themselves, such as an image encoder). The temporary file keeps the target's
/// extension, so a writer that picks its format by extension picks the same one.
pub fn replace_file<E: From<io::Error>>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = temp_path(path);
    let result = write(&tmp).and_then(|()| {
        File::open(&tmp)?.sync_all()?;
        fs::rename(&tmp, path).map_err(E::from)
    });
    if result.is_err() {
        let _ = fs::remove_file(&tmp); // only ever our own temporary file; it may not exist
    }
    result
}

/// `.<name>.tmp-<pid>` (with `.<ext>` after it when the name has one) in the same folder.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()))
}

/// Whether a file name is one of [`temp_path`]'s, left behind by an interrupted write.
pub fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}
