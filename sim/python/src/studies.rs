//! Many runs at once, as `chassis-sim sweep` and `chassis-sim check` do them, on the
//! simulator's own thread pool with the interpreter released.

use crate::errors;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A sweep into `out` (resumed if it holds an interrupted one). Returns `results.csv`'s path
/// and the files written.
#[pyfunction]
#[pyo3(signature = (file, out, *, jobs=None, progress=true))]
pub fn sweep(
    py: Python<'_>,
    file: PathBuf,
    out: PathBuf,
    jobs: Option<usize>,
    progress: bool,
) -> PyResult<(PathBuf, Vec<PathBuf>)> {
    let ran = py.detach(|| -> Result<_, (bool, anyhow::Error)> {
        let input = |e: anyhow::Error| (true, e);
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
        let r = sim_tools::sweep::run(&sweep, &opts).map_err(|e| (false, e.into()))?;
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
        Err((true, e)) => Err(errors::input_error(py, &e)),
        Err((false, e)) => Err(errors::run_error(py, &e)),
    }
}

/// The regression harness over `paths` (files, folders or shipped names); the reports
/// (`check.json`, `check.xml`, the runs) into `report`. Returns `check.json`'s text.
#[pyfunction]
#[pyo3(signature = (paths, report, *, jobs=None, progress=false))]
pub fn check(
    py: Python<'_>,
    paths: Vec<PathBuf>,
    report: PathBuf,
    jobs: Option<usize>,
    progress: bool,
) -> PyResult<String> {
    let ran = py.detach(|| -> Result<String, (bool, anyhow::Error)> {
        let input = |e: anyhow::Error| (true, e);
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
        let run = |e: anyhow::Error| (false, e);
        let outcome = sim_tools::check::run_all(&scenarios, &opts).map_err(|e| run(e.into()))?;
        sim_tools::check::write_reports(&outcome, &report).map_err(|e| run(e.into()))?;
        serde_json::to_string(&outcome).map_err(|e| run(e.into()))
    });
    match ran {
        Ok(json) => Ok(json),
        Err((true, e)) => Err(errors::input_error(py, &e)),
        Err((false, e)) => Err(errors::run_error(py, &e)),
    }
}
