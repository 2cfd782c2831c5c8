//! Many runs at once, as `chassis-sim sweep` and `chassis-sim check` do them, on the
//! simulator's own thread pool with the interpreter released.

use crate::errors;
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// A sweep into `out` (resumed if it holds an interrupted one). Returns `results.csv`'s path
/// and the files written. Ctrl-C starts no further case: the running ones finish, the tables
/// and the map are written from what is recorded, and `KeyboardInterrupt` is raised; the same
/// call again goes on from there.
#[pyfunction]
#[pyo3(signature = (file, out, *, jobs=None, progress=true))]
pub fn sweep(
    py: Python<'_>,
    file: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    progress: bool,
) -> PyResult<(PathBuf, Vec<PathBuf>)> {
    let ran = py.detach(|| -> Result<_, Failure> {
        let input = |e: anyhow::Error| Failure::Input(e);
        let path = sim_tools::shipped::resolve(&file).map_err(|e| input(e.into()))?;
        let sweep = sim_tools::sweep::Sweep::load(&path).map_err(|e| input(e.into()))?;
        let mut opts = sim_tools::sweep::Options::new(&out);
        if let Some(j) = jobs {
            if j == 0 {
                return Err(input(anyhow::anyhow!("jobs must be at least 1")));
            }
            opts.jobs = j;
        }
        if !progress {
            opts.progress = sim_tools::sweep::Progress::Quiet;
        }
        let stop = Arc::new(AtomicBool::new(false));
        opts.stop = Some(stop.clone());
        let mut interrupted = None;
        let done = std::thread::scope(|scope| {
            let worker = scope.spawn(|| sim_tools::sweep::run(&sweep, &opts));
            while !worker.is_finished() {
                std::thread::sleep(Duration::from_millis(50));
                if interrupted.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    stop.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
            worker.join()
        });
        let r = done
            .map_err(|_| Failure::Run(anyhow::anyhow!("the sweep's thread panicked")))?
            .map_err(|e| Failure::Run(e.into()))?;
        if let Some(e) = interrupted {
            return Err(Failure::Interrupted(e));
        }
        if let Some((id, why)) = &r.first_error
            && r.recorded_errors == r.selected
        {
            return Err(input(anyhow::anyhow!(
                "{}: no case of the sweep could run; case {id}: {why}",
                file.display()
            )));
        }
        Ok(r.files)
    });
    match ran {
        Ok(files) => Ok((out.join("results.csv"), files)),
        Err(Failure::Input(e)) => Err(errors::input_error(py, &e)),
        Err(Failure::Run(e)) => Err(errors::run_error(py, &e)),
        Err(Failure::Interrupted(e)) => Err(e),
    }
}

/// Why a batch did not give its results.
enum Failure {
    Input(anyhow::Error),
    Run(anyhow::Error),
    Interrupted(PyErr),
}

/// The regression harness over `paths` (files, folders or shipped names); the reports
/// (`check.json`, `check.xml`, the runs) into `report`. Returns `check.json`'s text. Not
/// interrupted midway: Ctrl-C is seen when it ends.
#[pyfunction]
#[pyo3(signature = (paths, report, *, jobs=None, progress=false))]
pub fn check(
    py: Python<'_>,
    paths: Vec<PathBuf>,
    report: PathBuf,
    jobs: Option<usize>,
    progress: bool,
) -> PyResult<String> {
    let ran = py.detach(|| -> Result<String, Failure> {
        let input = |e: anyhow::Error| Failure::Input(e);
        let resolved = paths
            .iter()
            .map(|p| sim_tools::shipped::resolve(p))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| input(e.into()))?;
        let files = sim_tools::batch::discover(&resolved).map_err(|e| input(e.into()))?;
        let scenarios = sim_tools::batch::load_all(&files).map_err(|e| input(e.into()))?;
        let mut opts = sim_tools::check::Options::new(&report);
        if let Some(j) = jobs {
            if j == 0 {
                return Err(input(anyhow::anyhow!("jobs must be at least 1")));
            }
            opts.jobs = j;
        }
        if progress {
            opts.progress = sim_tools::progress::Progress::Auto;
        }
        let run = |e: anyhow::Error| Failure::Run(e);
        let outcome = sim_tools::check::run_all(&scenarios, &opts).map_err(|e| run(e.into()))?;
        sim_tools::check::write_reports(&outcome, &report).map_err(|e| run(e.into()))?;
        serde_json::to_string(&outcome).map_err(|e| run(e.into()))
    });
    match ran {
        Ok(json) => Ok(json),
        Err(Failure::Input(e)) => Err(errors::input_error(py, &e)),
        Err(Failure::Run(e)) => Err(errors::run_error(py, &e)),
        Err(Failure::Interrupted(e)) => Err(e),
    }
}
