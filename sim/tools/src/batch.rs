//! Batches of runs, shared by the regression harness, sweeps and the paper comparison: the
//! scenario files under some paths, the run folder of each, one scenario run as a batch reports
//! it, and many at once on a pool of worker threads (one physics world per thread), results in
//! input order whatever order the threads finish in.

use rayon::prelude::*;
use sim::error_chain::ErrorChain;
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
    #[error("{}: cannot list the folder", path.display())]
    List {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}", .0.iter().map(|e| ErrorChain(e).to_string()).collect::<Vec<_>>().join("\n"))]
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

/// The run folder of the scenario `file` under `root`: `root/runs/` and then the file's path,
/// folder by folder (`scenarios/paper/a.toml` runs in `runs/scenarios/paper/a.toml/`), so two
/// files never share a run folder. A path's root and `..` steps are written as `%root` and `%up`,
/// and any character but a letter, digit, `.`, `-` or `_` as `%` and its UTF-8 bytes in hex, so
/// the mapping is one to one and never leaves `runs/`. A shipped scenario runs under
/// `runs/%shipped/` and its path in the repository.
pub fn run_dir(root: &Path, file: &Path) -> PathBuf {
    use std::path::Component;
    let mut dir = root.join("runs");
    let file = match crate::shipped::relative(file) {
        Some(rel) => {
            dir.push("%shipped");
            rel
        }
        None => file,
    };
    for part in file.components() {
        match part {
            Component::Prefix(_) | Component::RootDir => dir.push("%root"),
            Component::CurDir => {}
            Component::ParentDir => dir.push("%up"),
            Component::Normal(name) => dir.push(escaped(&name.to_string_lossy())),
        }
    }
    dir
}

/// A file as the user knows it: a shipped scenario by its path in the repository
/// (`scenarios/paper/a.toml`, not the folder it was written out to), any other as given.
pub fn shown(file: &Path) -> &Path {
    crate::shipped::relative(file).unwrap_or(file)
}

/// A file name with every character but `[A-Za-z0-9._-]` written as `%XX` per UTF-8 byte, and a
/// leading `.` too (no hidden run folders).
fn escaped(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for (i, c) in name.chars().enumerate() {
        let plain = c.is_ascii_alphanumeric() || matches!(c, '-' | '_') || (c == '.' && i > 0);
        if plain {
            out.push(c);
        } else {
            let mut buf = [0u8; 4];
            for b in c.encode_utf8(&mut buf).bytes() {
                out.push_str(&format!("%{b:02X}"));
            }
        }
    }
    out
}

/// Prepare the scenario read from `file` (its chassis, the fit, its controller) and run it into
/// `dir`. The error is the problem as a batch reports it: one line that names the file.
pub fn run_one(file: &Path, scenario: &Scenario, dir: &Path) -> Result<Summary, String> {
    let prepared = Prepared::new(scenario.clone(), Some(file)).map_err(|e| problem(file, &e))?;
    prepared
        .run(dir, &mut sim::run::NoObserver)
        .map_err(|e| ErrorChain(&e).to_string())
}

fn problem(file: &Path, e: &PrepareError) -> String {
    let file = file.display();
    match e {
        PrepareError::Scenario(e) => ErrorChain(e).to_string(),
        PrepareError::Chassis { source, .. } => {
            format!("{file}: the chassis: {}", ErrorChain(source))
        }
        PrepareError::DoesNotFit {
            chassis, problems, ..
        } => {
            let list: Vec<String> = problems.iter().map(|p| format!("{file}: {p}")).collect();
            format!("does not fit the chassis {chassis}: {}", list.join("; "))
        }
        PrepareError::Controller { source, .. } => {
            format!("{file}: the controller: {}", ErrorChain(source))
        }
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

#[cfg(test)]
mod tests {
    use super::run_dir;
    use std::path::{Path, PathBuf};

    #[test]
    fn every_scenario_file_gets_a_run_folder_of_its_own() {
        let root = Path::new("report");
        let dir = |f: &str| run_dir(root, Path::new(f));
        // These once shared `runs/a_b.toml`.
        assert_ne!(dir("a/b.toml"), dir("a_b.toml"));
        assert_eq!(dir("a/b.toml"), PathBuf::from("report/runs/a/b.toml"));
        assert_eq!(dir("./a_b.toml"), PathBuf::from("report/runs/a_b.toml"));
        // A path outside the current folder stays under runs/, distinct from one inside.
        assert_eq!(dir("../x.toml"), PathBuf::from("report/runs/%up/x.toml"));
        assert_ne!(dir("../x.toml"), dir("%up/x.toml"));
        assert_eq!(
            dir("/abs/x.toml"),
            PathBuf::from("report/runs/%root/abs/x.toml")
        );
        // No hidden folders, and odd characters written out.
        assert_eq!(dir(".h.toml"), PathBuf::from("report/runs/%2Eh.toml"));
        assert_eq!(dir("a b.toml"), PathBuf::from("report/runs/a%20b.toml"));
        assert_ne!(dir("a b.toml"), dir("a%20b.toml"));
    }
}
