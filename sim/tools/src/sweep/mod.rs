//! Sweeps and Monte-Carlo studies behind `chassis-sim sweep` and `chassis-sim merge`: a base
//! scenario run over a grid of overrides (and random draws), one physics world per thread.
//!
//! The output folder:
//!
//! ```text
//! sweep.json      the sweep (axes, labels, samples, map) and its fingerprint
//! cases/NNNNNN.json   one record per finished case, written atomically when it finishes
//! results.csv     one row per finished case, in case order, rewritten atomically after each
//!                 (in a sweep of many thousand cases, as often as costs a tenth of the time)
//! summary.md      counts, the figure over the map's axes, the critical boundary, failures
//! map.png, .svg   the stability map: each cell coloured by its outcome (rolled over: time to
//!                 the rollover; upright: the figure), the boundary between them, the contour
//! runs/NNNNNN/    a case's run while it runs (kept with --keep-runs)
//! ```
//!
//! Nothing in `sweep.json`, `results.csv`, `summary.md` or `map.png` depends on the order cases
//! finish in, the number of threads, the shard or the wall clock, so shards merged give the
//! same files as one run, byte for byte. Wall times are kept in the case records only.
//!
//! ```no_run
//! use sim_tools::sweep::{self, Options, Sweep};
//! let sweep = Sweep::load("scenarios/sweeps/paper_speed_articulation.sweep.toml").expect("valid");
//! let outcome = sweep::run(&sweep, &Options::new("out/paper-sweep")).expect("ran");
//! println!("{} cases run, {} already done", outcome.ran, outcome.skipped);
//! ```

mod map;
mod merge;
mod progress;
mod record;
mod results;
mod runner;
mod spec;
mod store;
mod table;

pub use merge::{MergeOutcome, merge};
pub use progress::{Progress, describe};
pub use record::{CaseRecord, CaseStatus};
pub use results::{MAP_FILE, SUMMARY_FILE, summary_markdown, write_outputs};
pub use runner::{Options, Shard, SweepOutcome, run};
pub use spec::{Axis, Case, Distribution, MapSpec, MonteCarlo, Sweep, SweepError, sample_seed_of};
pub use store::{
    CASES_DIR, MANIFEST_FILE, Manifest, fingerprint, read_manifest, read_manifest_if_present,
    read_records, record_path,
};
pub use table::{RESULTS_FILE, ResultsRow, ResultsTable, results_csv};

use std::path::PathBuf;

/// Why a sweep or a merge could not be carried out (bad input, exit 2). A case that fails is
/// not an error: it is recorded and the sweep goes on.
#[derive(Debug, thiserror::Error)]
pub enum SweepRunError {
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error("{file}: no case of the sweep can be loaded; the first: {message}")]
    NoValidCase { file: String, message: String },
    #[error(
        "{}: holds the results of a different sweep ({found}; this one is {expected}): give another --out, or remove the folder",
        dir.display()
    )]
    OtherSweep {
        dir: PathBuf,
        expected: String,
        found: String,
    },
    #[error(
        "{}: another sweep or merge is writing this folder now; wait for it, or give another --out",
        dir.display()
    )]
    Busy { dir: PathBuf },
    #[error("{}: {message}", path.display())]
    Read { path: PathBuf, message: String },
    #[error("writing {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("--shard `{0}`: expected K/N with 1 <= K <= N")]
    Shard(String),
    #[error("--case {id}: the sweep has {count} cases (0 to {})", count.saturating_sub(1))]
    NoSuchCase { id: usize, count: usize },
    #[error(transparent)]
    Batch(#[from] crate::batch::BatchError),
    #[error("nothing to merge: {0}")]
    NothingToMerge(String),
}

#[cfg(test)]
mod tests;
