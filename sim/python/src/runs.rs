//! One run of a scenario, as `chassis-sim run` does it: the scenario prepared (by path, shipped
//! name or TOML text, with `--set` overrides), run into its folder (or a scratch folder removed
//! afterwards), optionally recorded to an `.rrd`, its summary, verdict and time series handed
//! back as plain data.

use crate::controller::{PyController, Raised};
use crate::errors;
use crate::interrupt::Interrupt;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// What can go wrong, by kind: the input refused (`InputError`) or the run not carried out.
enum Failure {
    Input(anyhow::Error),
    Run(anyhow::Error),
}

/// What the step loop hands back to the interpreter.
struct Outcome {
    summary: sim::metrics::Summary,
    verdict: String,
    warnings: Vec<String>,
    timeseries: sim::record::Timeseries,
}

/// A scratch folder for a run whose caller asked for no output folder.
fn scratch_folder() -> PathBuf {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "chassis-sim-python-{}-{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Run a scenario; see the Python package's `chassis_sim.run` for the arguments. Returns a dict
/// with `summary_json`, `verdict`, `warnings`, `columns` and `rows`/`values` (the time series
/// as little-endian f64, row after row).
#[pyfunction]
#[pyo3(signature = (scenario=None, *, text=None, source=None, set=Vec::new(), out=None, rrd=None, controller=None))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    scenario: Option<PathBuf>,
    text: Option<String>,
    source: Option<String>,
    set: Vec<String>,
    out: Option<PathBuf>,
    rrd: Option<PathBuf>,
    controller: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let raised: Raised = Raised::default();
    let controller = controller
        .map(|c| PyController::new(py, c, raised.clone()))
        .transpose()?;
    let mut interrupt = Interrupt::default();
    let scratch = out.is_none().then(scratch_folder);
    let out_dir = out.clone().or_else(|| scratch.clone()).unwrap_or_default();
    let done = py.detach(|| {
        let r = run_detached(
            scenario.as_deref(),
            text.as_deref(),
            source.as_deref(),
            &set,
            &out_dir,
            out.is_some(),
            rrd.as_deref(),
            controller,
            &mut interrupt,
        );
        if let Some(s) = &scratch {
            let _ = std::fs::remove_dir_all(s);
        }
        r
    });
    // A Ctrl-C seen by the step loop's observer, or raised inside the controller, first.
    if let Some(e) = interrupt.raised.take() {
        return Err(e);
    }
    if let Some(e) = raised.lock().ok().and_then(|mut slot| slot.take()) {
        return Err(e);
    }
    let o = match done {
        Ok(o) => o,
        Err(Failure::Input(e)) => return Err(errors::input_error(py, &e)),
        Err(Failure::Run(e)) => return Err(errors::run_error(py, &e)),
    };
    let d = PyDict::new(py);
    let summary_json = serde_json::to_string_pretty(&o.summary)
        .map_err(|e| errors::run_error(py, &anyhow::Error::new(e)))?;
    d.set_item("summary_json", summary_json)?;
    d.set_item("verdict", o.verdict)?;
    d.set_item("warnings", o.warnings)?;
    let rows = o.timeseries.rows.len();
    let mut bytes = Vec::with_capacity(rows * o.timeseries.columns.len() * 8);
    for row in &o.timeseries.rows {
        for v in row {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    d.set_item("columns", o.timeseries.columns)?;
    d.set_item("rows", rows)?;
    d.set_item("values", PyBytes::new(py, &bytes))?;
    Ok(d)
}

#[allow(clippy::too_many_arguments)]
fn run_detached(
    scenario: Option<&Path>,
    text: Option<&str>,
    source: Option<&str>,
    set: &[String],
    out_dir: &Path,
    keep: bool,
    rrd: Option<&Path>,
    controller: Option<PyController>,
    interrupt: &mut Interrupt,
) -> Result<Outcome, Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    let (mut prepared, source) = match text {
        Some(text) => {
            let name = source.unwrap_or("(scenario text)");
            let s = sim::scenario::Scenario::from_str_with_base(text, name, Path::new("."), set)
                .map_err(|e| input(e.into()))?;
            let p =
                sim::run::Prepared::new(s, Some(Path::new(name))).map_err(|e| input(e.into()))?;
            (p, name.to_owned())
        }
        None => {
            let file = scenario
                .map(sim_tools::shipped::resolve)
                .transpose()
                .map_err(|e| input(e.into()))?;
            let p = sim::run::prepare(file.as_deref(), set).map_err(|e| input(e.into()))?;
            let source = match &file {
                Some(f) => match sim_tools::shipped::relative(f) {
                    Some(rel) => format!("{} (shipped)", rel.display()),
                    None => f.display().to_string(),
                },
                None => sim::scenario::DEFAULT_SCENARIO_SOURCE.to_string(),
            };
            (p, source)
        }
    };
    if let Some(c) = controller {
        prepared.controller = Box::new(c);
    }
    let warnings = prepared.warnings.clone();
    let (scenario, chassis) = (prepared.scenario.clone(), prepared.chassis.clone());
    let summary = match rrd {
        Some(rrd) => {
            let targets = sim_tools::visual::Targets {
                rrd: Some(rrd.to_path_buf()),
                spawn: false,
                connect: None,
            };
            sim_tools::visual::run_recorded_with(prepared, out_dir, &targets, interrupt)
                .map_err(|e| Failure::Run(e.into()))?
        }
        None => prepared
            .run(out_dir, interrupt)
            .map_err(|e| Failure::Run(e.into()))?,
    };
    let mut files: Vec<PathBuf> = Vec::new();
    if keep {
        files.extend(
            [
                sim::record::SUMMARY_FILE,
                sim::record::TIMESERIES_FILE,
                sim::record::SCENARIO_FILE,
            ]
            .iter()
            .map(|f| out_dir.join(f)),
        );
    }
    files.extend(rrd.map(Path::to_path_buf));
    let cx = sim_tools::verdict::Context {
        scenario: &scenario,
        chassis: &chassis,
        source: &source,
        files,
    };
    let verdict = sim_tools::verdict::describe(&summary, &cx);
    let timeseries = sim::record::Timeseries::read(&out_dir.join(sim::record::TIMESERIES_FILE))
        .map_err(|e| Failure::Run(e.into()))?;
    Ok(Outcome {
        summary,
        verdict,
        warnings,
        timeseries,
    })
}
