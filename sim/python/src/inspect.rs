//! The machine analysed without a run (the parked loads apart): `chassis-sim kinematics` and
//! `chassis-sim static`, returning their JSON's text.

use crate::errors;
use chassis_model::Side;
use chassis_model::steering::TurnDirection;
use pyo3::prelude::*;
use std::path::PathBuf;

fn side(name: &str) -> anyhow::Result<Side> {
    match name {
        "left" => Ok(Side::Left),
        "right" => Ok(Side::Right),
        other => anyhow::bail!("uphill: `{other}` is not a side; expected \"left\" or \"right\""),
    }
}

/// A chassis file (a path or a shipped name), or the shipped one.
fn load(chassis: Option<PathBuf>) -> anyhow::Result<chassis_model::Chassis> {
    let file = chassis
        .map(|c| sim_tools::shipped::resolve(&c))
        .transpose()?;
    Ok(sim::run::load_chassis(file.as_deref())?)
}

/// The kinematics at one pose (`KEY=DEGREES` each) on a side slope; `chassis-sim kinematics
/// --json`'s text.
#[pyfunction]
#[pyo3(signature = (chassis=None, *, pose=Vec::new(), slope_deg=0.0, uphill="left".to_owned()))]
pub fn kinematics(
    py: Python<'_>,
    chassis: Option<PathBuf>,
    pose: Vec<String>,
    slope_deg: f64,
    uphill: String,
) -> PyResult<String> {
    let done = py.detach(|| -> anyhow::Result<String> {
        let chassis = load(chassis)?;
        let k = sim_tools::inspect::kinematics::analyse(chassis, &pose, slope_deg, side(&uphill)?)?;
        Ok(serde_json::to_string(&k.json())?)
    });
    done.map_err(|e| errors::input_error(py, &e))
}

/// The paper's section 3 analysis; `chassis-sim static --json`'s text.
#[pyfunction]
#[pyo3(name = "static", signature = (chassis=None, *, slope_deg=30.0, articulation_deg=30.0, uphill="left".to_owned(), turn="uphill".to_owned()))]
pub fn static_analysis(
    py: Python<'_>,
    chassis: Option<PathBuf>,
    slope_deg: f64,
    articulation_deg: f64,
    uphill: String,
    turn: String,
) -> PyResult<String> {
    let done = py.detach(|| -> anyhow::Result<String> {
        let chassis = load(chassis)?;
        let turn = match turn.as_str() {
            "uphill" => TurnDirection::Uphill,
            "downhill" => TurnDirection::Downhill,
            other => {
                anyhow::bail!("turn: `{other}` is not a turn; expected \"uphill\" or \"downhill\"")
            }
        };
        let s = sim_tools::inspect::statics::analyse(
            chassis,
            slope_deg,
            articulation_deg,
            side(&uphill)?,
            turn,
        )?;
        Ok(serde_json::to_string(&s.json())?)
    });
    done.map_err(|e| errors::input_error(py, &e))
}
