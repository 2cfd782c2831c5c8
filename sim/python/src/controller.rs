//! A controller written in Python in the loop: any object with `update(obs) -> dict`, called at
//! the control period with the observation as a dict (the fields of
//! `controllers::Observation`, units in the names) and answering the command as a dict (or a
//! dataclass) in the form of `controllers::Command`:
//!
//! ```text
//! {"cylinders": {"rear_left": {"rate_m_s": 0.01}, "front_left": {"length_m": 0.6},
//!                "bogie_left": {"swing_rad": 0.2}, "rear_right": "hold"},   # or a list of six
//!  "speed_limit_m_s": 3.0,                                                  # or None
//!  "signals": [0.1, 0.2]}                         # the values of signal_names(), logged
//! ```
//!
//! A cylinder left out holds its length. Optional: `name` (a str, for the logs; "python" when
//! absent), `signal_names()` (the time series' extra columns), `reset()`. An exception in
//! `update`, or a command that cannot be read (a NaN or an infinity among its numbers, the
//! signals apart), ends the run as failed at that tick with the
//! Python traceback (or the problem) as the summary's `failure`; a `KeyboardInterrupt` there
//! stops the run and is raised again by `run`.

use controllers::boundary::{Command, CylinderCommand, FrameState, NUM_CYLINDERS, Observation};
use controllers::{Controller, CylinderId};
use pyo3::exceptions::{PyKeyboardInterrupt, PySystemExit};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::sync::{Arc, Mutex};

/// Where a `KeyboardInterrupt` (or `SystemExit`) raised inside the controller is kept for
/// `run` to raise again once the step loop has stopped.
pub type Raised = Arc<Mutex<Option<PyErr>>>;

pub struct PyController {
    object: Py<PyAny>,
    name: String,
    signal_names: Vec<String>,
    signals: Vec<f64>,
    failure: Option<String>,
    raised: Raised,
}

impl std::fmt::Debug for PyController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PyController")
            .field("name", &self.name)
            .field("signal_names", &self.signal_names)
            .finish_non_exhaustive()
    }
}

impl PyController {
    /// Wraps `object`, reading its `name` and `signal_names()` once.
    pub fn new(py: Python<'_>, object: Py<PyAny>, raised: Raised) -> PyResult<Self> {
        let o = object.bind(py);
        if !o.hasattr("update")? || !o.getattr("update")?.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "controller: the object has no update(obs) method",
            ));
        }
        let name = match o.getattr("name") {
            Ok(n) if n.is_instance_of::<PyString>() => n.extract::<String>()?,
            _ => "python".to_owned(),
        };
        let signal_names: Vec<String> = match o.getattr("signal_names") {
            Ok(s) if s.is_callable() => s.call0()?.extract()?,
            Ok(s) if !s.is_none() => s.extract()?,
            _ => Vec::new(),
        };
        Ok(Self {
            signals: vec![f64::NAN; signal_names.len()],
            object,
            name,
            signal_names,
            failure: None,
            raised,
        })
    }

    fn call(&mut self, py: Python<'_>, obs: &Observation) -> PyResult<Result<Command, String>> {
        let answer = self
            .object
            .bind(py)
            .call_method1("update", (observation(py, obs)?,))?;
        let answer = if answer.is_instance_of::<PyDict>() {
            answer.cast_into::<PyDict>()?
        } else if answer.hasattr("__dataclass_fields__")? {
            py.import("dataclasses")?
                .call_method1("asdict", (answer,))?
                .cast_into::<PyDict>()?
        } else {
            return Ok(Err(format!(
                "update returned {}, not a dict or a dataclass of the command",
                answer.get_type().name()?
            )));
        };
        Ok(self.command(&answer))
    }

    /// The command a dict gives, or what is wrong with it.
    fn command(&mut self, d: &Bound<'_, PyDict>) -> Result<Command, String> {
        let mut cmd = Command::hold();
        for (key, value) in d.iter() {
            let key: String = key
                .extract()
                .map_err(|_| "the command's keys must be str".to_owned())?;
            match key.as_str() {
                "cylinders" => cylinders(&value, &mut cmd)?,
                "speed_limit_m_s" => {
                    cmd.speed_limit_m_s = if value.is_none() {
                        None
                    } else {
                        Some(number(&value, "speed_limit_m_s")?)
                    }
                }
                "signals" => {
                    let values: Vec<f64> = value
                        .extract()
                        .map_err(|_| "signals: expected a list of numbers".to_owned())?;
                    if values.len() != self.signal_names.len() {
                        return Err(format!(
                            "signals: {} values for the {} names of signal_names()",
                            values.len(),
                            self.signal_names.len()
                        ));
                    }
                    self.signals = values;
                }
                other => {
                    return Err(format!(
                        "unknown key `{other}` in the command; expected cylinders, \
                         speed_limit_m_s, signals"
                    ));
                }
            }
        }
        Ok(cmd)
    }
}

/// A command's number: finite, as the FMU controller's outputs must be (a NaN or an infinity
/// is a controller's bug, which ends the run rather than be read as a closed valve).
fn number(v: &Bound<'_, PyAny>, key: &str) -> Result<f64, String> {
    let x = v
        .extract::<f64>()
        .map_err(|_| format!("{key}: expected a number, got {}", type_name(v)))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{key}: {x} is not a finite number"))
    }
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

fn cylinders(value: &Bound<'_, PyAny>, cmd: &mut Command) -> Result<(), String> {
    if let Ok(d) = value.cast::<PyDict>() {
        for (name, c) in d.iter() {
            let name: String = name
                .extract()
                .map_err(|_| "cylinders: the keys must be cylinder names".to_owned())?;
            let id = CylinderId::ALL
                .into_iter()
                .find(|id| id.name() == name)
                .ok_or_else(|| {
                    format!(
                        "cylinders: unknown cylinder `{name}`; expected one of {}",
                        CylinderId::ALL.map(|c| c.name()).join(", ")
                    )
                })?;
            cmd.set(id, cylinder(&c, &format!("cylinders.{name}"))?);
        }
        return Ok(());
    }
    let list = value
        .cast::<PyList>()
        .map_err(|_| "cylinders: expected a dict by cylinder name or a list of six".to_owned())?;
    if list.len() != NUM_CYLINDERS {
        return Err(format!(
            "cylinders: a list of {} commands; expected six, in the order {}",
            list.len(),
            CylinderId::ALL.map(|c| c.name()).join(", ")
        ));
    }
    for (id, c) in CylinderId::ALL.into_iter().zip(list.iter()) {
        cmd.set(id, cylinder(&c, &format!("cylinders.{}", id.name()))?);
    }
    Ok(())
}

fn cylinder(c: &Bound<'_, PyAny>, key: &str) -> Result<CylinderCommand, String> {
    if c.is_none() || c.extract::<String>().is_ok_and(|s| s == "hold") {
        return Ok(CylinderCommand::Hold);
    }
    let d = c.cast::<PyDict>().map_err(|_| {
        format!(
            "{key}: expected \"hold\", None or a dict with one of length_m, rate_m_s, swing_rad"
        )
    })?;
    if d.len() != 1 {
        return Err(format!(
            "{key}: give exactly one of length_m, rate_m_s, swing_rad ({} keys given)",
            d.len()
        ));
    }
    let (k, v) = d.iter().next().ok_or_else(|| format!("{key}: empty"))?;
    let k: String = k
        .extract()
        .map_err(|_| format!("{key}: keys must be str"))?;
    let x = number(&v, &format!("{key}.{k}"))?;
    Ok(match k.as_str() {
        "length_m" => CylinderCommand::Length { target_m: x },
        "rate_m_s" => CylinderCommand::Rate { m_s: x },
        "swing_rad" => CylinderCommand::Swing { target_rad: x },
        other => {
            return Err(format!(
                "{key}: unknown command `{other}`; expected length_m, rate_m_s or swing_rad"
            ));
        }
    })
}

fn frame<'py>(py: Python<'py>, f: &FrameState) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("roll_rad", f.roll_rad)?;
    d.set_item("pitch_rad", f.pitch_rad)?;
    d.set_item("roll_rate_rad_s", f.roll_rate_rad_s)?;
    d.set_item("pitch_rate_rad_s", f.pitch_rate_rad_s)?;
    Ok(d)
}

/// The observation as a dict: the fields of `controllers::Observation`, per-cylinder lists in
/// `CYLINDERS` order, the wheel loads in `WHEELS` order (None without load sensors).
pub fn observation<'py>(py: Python<'py>, o: &Observation) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time_s", o.time_s)?;
    d.set_item("dt_s", o.dt_s)?;
    d.set_item("speed_m_s", o.speed_m_s)?;
    d.set_item("articulation_rad", o.articulation_rad)?;
    d.set_item("front", frame(py, &o.front)?)?;
    d.set_item("rear", frame(py, &o.rear)?)?;
    d.set_item("index_whole", o.index_whole)?;
    d.set_item("index_front", o.index_front)?;
    d.set_item("index_rear", o.index_rear)?;
    d.set_item("edge_gamma_downhill_rad", o.edge_gamma_downhill_rad)?;
    d.set_item("edge_gamma_uphill_rad", o.edge_gamma_uphill_rad)?;
    d.set_item("turn_curvature_1_m", o.turn_curvature_1_m)?;
    d.set_item("cylinder_length_m", o.cylinder_length_m.to_vec())?;
    d.set_item("cylinder_rate_m_s", o.cylinder_rate_m_s.to_vec())?;
    d.set_item("leg_swing_rad", o.leg_swing_rad.to_vec())?;
    d.set_item("cylinder_min_length_m", o.cylinder_min_length_m.to_vec())?;
    d.set_item("cylinder_max_length_m", o.cylinder_max_length_m.to_vec())?;
    d.set_item("slope_rad", o.slope_rad)?;
    d.set_item("heading_off_contour_rad", o.heading_off_contour_rad)?;
    d.set_item("uphill_side", o.uphill_side.name())?;
    d.set_item("wheel_load_n", o.wheel_load_n.map(|w| w.to_vec()))?;
    Ok(d)
}

/// The exception with its traceback, as Python prints it.
fn traceback(py: Python<'_>, e: &PyErr) -> String {
    let formatted = py.import("traceback").and_then(|tb| {
        tb.call_method1(
            "format_exception",
            (e.get_type(py), e.value(py), e.traceback(py)),
        )?
        .extract::<Vec<String>>()
    });
    match formatted {
        Ok(lines) => lines.concat().trim_end().to_owned(),
        Err(_) => e.to_string(),
    }
}

impl Controller for PyController {
    fn update(&mut self, obs: &Observation) -> Command {
        if self.failure.is_some() {
            return Command::hold();
        }
        Python::attach(|py| match self.call(py, obs) {
            Ok(Ok(cmd)) => cmd,
            Ok(Err(problem)) => {
                self.failure = Some(format!(
                    "the Python controller's command at t = {:.3} s: {problem}",
                    obs.time_s
                ));
                Command::hold()
            }
            Err(e) => {
                if e.is_instance_of::<PyKeyboardInterrupt>(py)
                    || e.is_instance_of::<PySystemExit>(py)
                {
                    self.failure = Some("interrupted (KeyboardInterrupt)".to_owned());
                    if let Ok(mut slot) = self.raised.lock() {
                        *slot = Some(e);
                    }
                } else {
                    self.failure = Some(format!(
                        "the Python controller raised at t = {:.3} s:\n{}",
                        obs.time_s,
                        traceback(py, &e)
                    ));
                }
                Command::hold()
            }
        })
    }

    fn reset(&mut self) {
        self.signals = vec![f64::NAN; self.signal_names.len()];
        self.failure = None;
        let reset = Python::attach(|py| {
            let o = self.object.bind(py);
            if o.hasattr("reset")? {
                o.call_method0("reset")?;
            }
            Ok::<_, PyErr>(())
        });
        if let Err(e) = reset {
            let text = Python::attach(|py| traceback(py, &e));
            self.failure = Some(format!("the Python controller's reset() raised:\n{text}"));
        }
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn signal_names(&self) -> Vec<String> {
        self.signal_names.clone()
    }

    fn signal_values(&self) -> Vec<f64> {
        self.signals.clone()
    }

    fn failure(&self) -> Option<String> {
        self.failure.clone()
    }
}
