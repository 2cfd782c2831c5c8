//! Batches of runs, shared by the regression harness, sweeps and the paper comparison: the
//! scenario files under some paths, the run folder of each, one scenario run as a batch reports
//! it, and many at once on a pool of worker threads (one physics world per thread), results in
//! input order whatever order the threads finish in.

use rayon::prelude::*;
use sim::metrics::Summary;
use sim::run::{PrepareError, Prepared};
use sim::scenario::{Scenario, ScenarioError};
use std::path::{Path, PathBuf};

/// How a sweep file's name ends, so scenario folders can hold sweeps beside scenarios.
pub const SWEEP_FILE_SUFFIX: &str = ".sweep.toml";
/// The regression harness's JSON report: a folder that holds one is a report folder.
pub const CHECK_REPORT_FILE: &str = "check.json";

/// Why a batch could not start: the input is wrong, or there are no threads to be had.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    #[error("{}: no such file or folder", .0.display())]
    NoSuchPath(PathBuf),
    #[error("{}: cannot list the folder: {source}", path.display())]
    List {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
    Scenarios(Vec<ScenarioError>),
    #[error("cannot start {jobs} worker threads")]
    Threads {
        jobs: usize,
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
}

/// One worker thread per core.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// Every `.toml` file under `paths` (files as given, folders recursively), sorted, each once.
/// Sweep files (`*.sweep.toml`) found in folders are not scenarios and are left out. Folders of
/// results are skipped: a check's report folder (it holds `check.json`) and a run's output
/// folder (it holds `summary.json`, beside the resolved `scenario.toml` of the run).
pub fn discover(paths: &[PathBuf]) -> Result<Vec<PathBuf>, BatchError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_file() {
            files.push(p.clone());
        } else if p.is_dir() {
            walk(p, &mut files)?;
        } else {
            return Err(BatchError::NoSuchPath(p.clone()));
        }
    }
    files.sort();
    files.dedup();
    Ok(files)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), BatchError> {
    if dir.join(CHECK_REPORT_FILE).is_file() || dir.join(sim::record::SUMMARY_FILE).is_file() {
        return Ok(());
    }
    let list = |source| BatchError::List {
        path: dir.to_path_buf(),
        source,
    };
    let mut entries = std::fs::read_dir(dir)
        .map_err(list)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(list)?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            walk(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "toml") && !is_sweep_file(&path) {
            out.push(path);
        }
    }
    Ok(())
}

/// A sweep file (`*.sweep.toml`, read by `chassis-sim sweep`), not a scenario.
pub fn is_sweep_file(path: &Path) -> bool {
    path.file_name()
        .is_some_and(|n| n.to_string_lossy().ends_with(SWEEP_FILE_SUFFIX))
}

/// Load and validate every file; all errors are reported together.
pub fn load_all(files: &[PathBuf]) -> Result<Vec<(PathBuf, Scenario)>, BatchError> {
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        match Scenario::load(f, &[]) {
            Ok(s) => ok.push((f.clone(), s)),
            Err(e) => errors.push(e),
        }
    }
    if errors.is_empty() {
        Ok(ok)
    } else {
        Err(BatchError::Scenarios(errors))
    }
}

/// The run folder of the scenario `file` under `root`: `root/runs/<its path with separators
/// made plain>`.
pub fn run_dir(root: &Path, file: &Path) -> PathBuf {
    let flat: String = file
        .display()
        .to_string()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    root.join("runs").join(flat.trim_start_matches(['_', '.']))
}

/// Prepare the scenario read from `file` (its chassis, the fit, its controller) and run it into
/// `dir`. The error is the problem as a batch reports it: one line that names the file.
pub fn run_one(file: &Path, scenario: &Scenario, dir: &Path) -> Result<Summary, String> {
    let prepared = Prepared::new(scenario.clone(), Some(file)).map_err(|e| problem(file, &e))?;
    prepared
        .run(dir, &mut sim::run::NoObserver)
        .map_err(|e| e.to_string())
}

fn problem(file: &Path, e: &PrepareError) -> String {
    let file = file.display();
    match e {
        PrepareError::Scenario(e) => e.to_string(),
        PrepareError::Chassis { source, .. } => format!("{file}: the chassis: {source}"),
        PrepareError::DoesNotFit { chassis, problems } => {
            let list: Vec<String> = problems.iter().map(|p| format!("{file}: {p}")).collect();
            format!("does not fit the chassis {chassis}: {}", list.join("; "))
        }
        PrepareError::Controller { source, .. } => format!("{file}: the controller: {source}"),
    }
}

/// Run `work` on a pool of `jobs` worker threads (at least one): the parallel iterators inside
/// it use that pool.
pub fn in_pool<T: Send>(jobs: usize, work: impl FnOnce() -> T + Send) -> Result<T, BatchError> {
    let jobs = jobs.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|source| BatchError::Threads { jobs, source })?;
    Ok(pool.install(work))
}

/// `f` over every item, `jobs` at a time; the results in the items' order.
pub fn map<I: Sync, T: Send>(
    items: &[I],
    jobs: usize,
    f: impl Fn(&I) -> T + Sync + Send,
) -> Result<Vec<T>, BatchError> {
    in_pool(jobs, || items.par_iter().map(f).collect())
}
