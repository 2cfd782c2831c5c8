//! A co-simulation FMU as the controller (`[controller] type = "fmu"`): the path for a
//! controller that lives in Simulink, a Modelica tool or Python, exported to the FMI standard
//! (2.0, or 3.0 in step mode with `Float64` variables).
//!
//! Each control tick at time `t`, with the control period `h`:
//!
//! ```text
//! inputs  <- the mapped observation signals at t        (fmi2SetReal / fmi3SetFloat64)
//! step    from t over h                                   (fmi2DoStep / fmi3DoStep)
//! outputs -> the command held over [t, t + h)             (fmi2GetReal / fmi3GetFloat64)
//! ```
//!
//! so a discrete controller exported with sample time `h` computes its output from the
//! measurements of the same tick, as the built-in controllers do. Parameters are set once,
//! before initialisation. Only real variables are mapped; each must have the causality its key
//! needs, and a unit, where the model description declares one, equal to (or defined like) the
//! unit of the signal or command it is mapped to. (The FMI crate reads an FMI 3.0 variable's
//! unit from its declared type only; it refuses a `unit` attribute on the variable itself.)
//!
//! A failed FMI call during the run (a step that returns `Error`, an output that is not finite)
//! stops the controller: it holds every cylinder from then on and reports the failure through
//! [`crate::Controller::failure`], naming the FMU and the time, and the run ends as failed.
//!
//! The FMU runs its own code: whether it is deterministic is up to its author. The run's
//! result hash still covers everything logged, the FMU's outputs included.

//!
//! The loader ([`FmuController`]) is built with the cargo feature `fmu` (off by default): the
//! FMI bindings are generated when it is built, which needs libclang. Without it the
//! configuration is read and checked the same way, and building the controller is refused with
//! the command that builds the loader ([`crate::ControllerError::FmuNotBuilt`]).

mod config;
mod error;
mod signal;

#[cfg(feature = "fmu")]
mod archive;
#[cfg(feature = "fmu")]
mod controller;
#[cfg(feature = "fmu")]
mod fmi2;
#[cfg(feature = "fmu")]
mod fmi3;
#[cfg(feature = "fmu")]
mod link;
#[cfg(feature = "fmu")]
mod model;

pub use config::{FmuConfig, FmuDrive, FmuOutput};
pub use error::FmuError;
pub use signal::{Signal, Unit};

#[cfg(feature = "fmu")]
pub use controller::FmuController;
#[cfg(feature = "fmu")]
use controller::{archive_error, check_co_simulation};
