//! The command line's errors as Python exceptions: the same message (`chassis-sim`'s text after
//! `error: `), and where the error lists them, the problems by key.

use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(
    chassis_sim,
    ChassisSimError,
    pyo3::exceptions::PyException,
    "An error of the simulator: the message is the command line's."
);
pyo3::create_exception!(
    chassis_sim,
    InputError,
    ChassisSimError,
    "Bad input (exit code 2 on the command line): a file, key or value the simulator refuses. \
     `file` names the file where the error knows it, `problems` lists each problem as a dict \
     with its `key` and `problem`."
);

/// The problems an error lists by key, and the file they are in, found along its causes.
fn problems(e: &anyhow::Error) -> (Option<String>, Vec<(String, String)>) {
    use chassis_model::error::ChassisError;
    use sim::run::PrepareError;
    use sim::scenario::ScenarioError;
    let pairs = |ps: &[chassis_model::error::Problem]| {
        ps.iter()
            .map(|p| (p.key.clone(), p.message.clone()))
            .collect::<Vec<_>>()
    };
    let scenario = |s: &ScenarioError| {
        let file = match s {
            ScenarioError::Read { file, .. }
            | ScenarioError::Syntax { file, .. }
            | ScenarioError::Override { file, .. }
            | ScenarioError::Invalid { file, .. } => Some(file.clone()),
            ScenarioError::Serialize { .. } => None,
        };
        (file, pairs(s.problems()))
    };
    let chassis = |c: &ChassisError| match c {
        ChassisError::Invalid { file, .. } => Some((Some(file.clone()), pairs(c.problems()))),
        _ => None,
    };
    for cause in e.chain() {
        if let Some(s) = cause.downcast_ref::<ScenarioError>() {
            return scenario(s);
        }
        if let Some(p) = cause.downcast_ref::<PrepareError>() {
            match p {
                // Transparent: the scenario's error is not among the causes.
                PrepareError::Scenario(s) => return scenario(s),
                PrepareError::DoesNotFit {
                    scenario, problems, ..
                } => return (Some(scenario.clone()), pairs(problems)),
                _ => {}
            }
        }
        if let Some(found) = cause.downcast_ref::<ChassisError>().and_then(chassis) {
            return found;
        }
    }
    (None, Vec::new())
}

/// `e` as an [`InputError`] carrying the command line's message.
pub fn input_error(py: Python<'_>, e: &anyhow::Error) -> PyErr {
    with_problems(py, InputError::new_err(format!("{e:#}")), e)
}

/// `e` as a [`ChassisSimError`] (a run that could not be carried out: an output folder that
/// cannot be written, a recording that cannot be opened).
pub fn run_error(py: Python<'_>, e: &anyhow::Error) -> PyErr {
    with_problems(py, ChassisSimError::new_err(format!("{e:#}")), e)
}

fn with_problems(py: Python<'_>, err: PyErr, e: &anyhow::Error) -> PyErr {
    let (file, problems) = problems(e);
    let value = err.value(py);
    let listed: PyResult<Vec<Bound<'_, PyDict>>> = problems
        .iter()
        .map(|(key, problem)| {
            let d = PyDict::new(py);
            d.set_item("key", key)?;
            d.set_item("problem", problem)?;
            Ok(d)
        })
        .collect();
    let set = listed.and_then(|listed| {
        value.setattr("file", file)?;
        value.setattr("problems", listed)
    });
    match set {
        Ok(()) => err,
        Err(e) => e,
    }
}
