//! `chassis_sim._native`: the simulator's library crates behind a Python module. The Python
//! package (`python/chassis_sim`) wraps it: the `Run` object, DataFrames, dicts turned into
//! TOML. Everything here returns plain data (str, float, list, dict); the step loop runs with
//! the interpreter released, and takes it back only to call a controller written in Python or
//! to look for a pending Ctrl-C.

mod controller;
mod errors;
mod inspect;
mod interrupt;
mod runs;
mod studies;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ChassisSimError", py.get_type::<errors::ChassisSimError>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CYLINDERS", controllers::CylinderId::ALL.map(|c| c.name()))?;
    m.add("WHEELS", controllers::boundary::WHEEL_NAMES)?;
    m.add_function(wrap_pyfunction!(runs::run, m)?)?;
    m.add_function(wrap_pyfunction!(studies::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(studies::check, m)?)?;
    m.add_function(wrap_pyfunction!(inspect::kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(inspect::static_analysis, m)?)?;
    Ok(())
}
