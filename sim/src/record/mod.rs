//! The recorder: the time series (`timeseries.csv`) and the run summary (`summary.json`), the
//! time series read back ([`Timeseries`]), and the atomic file replacement every rewritten
//! result file goes through ([`write_atomically`]).
//!
//! [`TimeseriesWriter`] appends one row per logged step straight to its file and flushes every
//! few rows and on drop or [`TimeseriesWriter::finish`], so a run that fails part way keeps the
//! rows it logged. Every value it writes goes into a [`crate::metrics::ResultHasher`], so the
//! hash covers exactly the logged numbers. [`write_summary`] replaces `summary.json` atomically
//! (a temporary file in the same directory, then a rename). Neither touches any other file.
//!
//! ```no_run
//! # fn run(rows: &[sim::metrics::Metrics], summary: &mut sim::metrics::Summary)
//! #     -> Result<(), sim::record::RecordError> {
//! use sim::record::{TimeseriesWriter, write_summary, SUMMARY_FILE, TIMESERIES_FILE};
//! let dir = std::path::Path::new("out");
//! let mut log = TimeseriesWriter::create(&dir.join(TIMESERIES_FILE), &["ctrl_u"])?;
//! for m in rows {
//!     log.write(m, &[0.0])?;
//! }
//! let hash = log.finish()?;
//! summary.result_hash = Some(hash.hex());
//! write_summary(&dir.join(SUMMARY_FILE), summary)?;
//! # Ok(()) }
//! ```

mod atomic;
mod columns;
mod run_folder;
mod summary_file;
mod timeseries;

#[cfg(test)]
mod tests;

pub use atomic::{is_temporary, replace_file, temp_path, write_atomically};
pub use columns::{SAT_FORCE, SAT_SPEED, SAT_STROKE, metric_columns, metric_values};
pub use run_folder::{RUN_FILES, RunFolder, SCENARIO_FILE};
pub use summary_file::{SUMMARY_FILE, write_json_atomically, write_summary};
pub use timeseries::{
    DEFAULT_FLUSH_EVERY_ROWS, TIMESERIES_FILE, Timeseries, TimeseriesWriter, parse_cell,
};

use std::path::PathBuf;

/// What can go wrong while recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}", path.display())]
    Csv { path: PathBuf, source: csv::Error },
    #[error("{}", path.display())]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("extra time-series columns: {}", problems.join("; "))]
    ExtraColumns { problems: Vec<String> },
    #[error("{expected} extra column values expected, {got} given")]
    ExtraValues { expected: usize, got: usize },
    #[error("{}: no column `{column}`", path.display())]
    NoSuchColumn { path: PathBuf, column: String },
    #[error("{}: not a run's output folder: {problem}", path.display())]
    NotARunFolder { path: PathBuf, problem: String },
    #[error("{}: row {row}: a value is not a number", path.display())]
    NotANumber { path: PathBuf, row: usize },
}
