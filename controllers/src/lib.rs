//! How the chassis is driven: the controller boundary, a PID and a Mamdani fuzzy controller,
//! and a fuzzy inference engine compatible with MATLAB's Fuzzy Logic Toolbox.
//!
//! The simulator calls a [`Controller`] once per control period with an [`Observation`] (what
//! a real machine could measure) and receives a [`Command`] (cylinder targets and an optional
//! speed limit). It holds the command until the next tick and passes it through its hydraulic
//! actuator model (force, speed and stroke limits): a controller never moves the plant itself.
//! Nothing from the physics engine or the viewer crosses this boundary.
//!
//! Scenarios choose a controller with [`ControllerConfig`] (`[controller] type = "none" |
//! "pid" | "fuzzy" | "anti_rollover" | "fmu"`): `pid` and `fuzzy` are single loops as the paper
//! describes them, [`anti_rollover`] the structure of levelling, the weakest edges, turn
//! anticipation and speed limiting around either law; library users can pass any type implementing [`Controller`]
//! (`sim/examples/roll_levelling` is one). [`fmu`] runs a co-simulation FMU (FMI 2.0 or 3.0),
//! exported from Simulink, a Modelica tool or Python, as the controller.
//!
//! # Sign convention
//!
//! - A controller's error `e` is positive when the machine is less stable than wanted:
//!   `e = target - index` for a stability index, `e = lean - target` for a frame's roll toward
//!   the downhill side (see [`RegulatedSignal`]).
//! - A positive differential output `u` raises the downhill side: in every driven
//!   left/right cylinder pair (a [`LegKind`]) the downhill-side cylinder gets `+u` (a rate in
//!   m/s, or a length offset in m) and the uphill-side cylinder `-u`. Extending a cylinder
//!   raises its side of the frame (it increases the leg's swing angle).
//! - Roll is right-handed about the frame's forward axis (vehicle frame x forward, y left,
//!   z up): positive roll lifts the left side.
//!
//! So with the index below its target and the uphill side on the left, the right-side
//! cylinders extend and the left-side ones retract.
//!
//! # Example
//!
//! ```
//! use controllers::{
//!     Controller, ControllerConfig, CylinderCommand, CylinderId, LegKind, Observation, Side,
//! };
//! use std::path::Path;
//!
//! // A PID on the whole machine's index with its defaults (target 0.5).
//! let config: ControllerConfig = toml::from_str("type = \"pid\"\nkp = 0.2").unwrap();
//! assert!(config.validate().is_empty());
//! let mut controller = config.build(Path::new(".")).unwrap();
//!
//! // Standing on a slope, uphill on the left, less stable than wanted.
//! let obs = Observation { dt_s: 0.01, index_whole: 0.3, uphill_side: Side::Left, ..Default::default() };
//! let command = controller.update(&obs);
//! let rear_right = CylinderId::new(LegKind::Rear, Side::Right);
//! let CylinderCommand::Rate { m_s } = command.cylinder(rear_right) else { panic!() };
//! assert!(m_s > 0.0); // the downhill (right) side rises
//!
//! // The fuzzy engine on its own: a rule base evaluates like MATLAB's evalfis.
//! let fis = controllers::fuzzy::Fis::from_toml_str(r#"
//!     [[inputs]]
//!     name = "e"
//!     range = [-1, 1]
//!     terms = [{ name = "N", mf = "trimf", params = [-1, -1, 1] },
//!              { name = "P", mf = "trimf", params = [-1, 1, 1] }]
//!     [[outputs]]
//!     name = "u"
//!     range = [-1, 1]
//!     terms = [{ name = "N", mf = "trimf", params = [-1, -1, 0] },
//!              { name = "P", mf = "trimf", params = [0, 1, 1] }]
//!     [[rules]]
//!     if = { e = "N" }
//!     then = { u = "N" }
//!     [[rules]]
//!     if = { e = "P" }
//!     then = { u = "P" }
//! "#).unwrap();
//! let u = fis.eval(&[0.0]).unwrap();
//! assert!(u[0].abs() < 1e-12); // symmetric rules, zero error: no action
//! ```

pub mod anti_rollover;
pub mod boundary;
mod config;
mod error;
pub mod fmu;
pub mod fuzzy;
mod fuzzy_controller;
mod none;
pub mod pid;
mod signal;

pub use anti_rollover::{AntiRolloverConfig, AntiRolloverController};
pub use boundary::{
    Command, CylinderCommand, CylinderId, FrameState, LegKind, NUM_CYLINDERS, Observation, Side,
    WHEEL_NAMES,
};
pub use config::ControllerConfig;
pub use error::{ControllerError, Problem};
#[cfg(feature = "fmu")]
pub use fmu::FmuController;
pub use fmu::{FmuConfig, FmuError};
pub use fuzzy::{Fis, FisError};
pub use fuzzy_controller::{
    FuzzyConfig, FuzzyController, FuzzyInput, FuzzyOutput, FuzzyOutputTarget, FuzzySignal,
};
pub use none::NoControl;
pub use pid::{OutputMode, Pid, PidConfig, PidController, PidGains, PidStep};
pub use signal::RegulatedSignal;

/// A controller: called once per control period; its command is held until the next call.
///
/// Configuration is fixed at construction; everything that changes lives in the controller's
/// state, which [`Controller::reset`] restores to what it was at construction.
pub trait Controller: std::fmt::Debug {
    /// Computes the command for this tick. `obs.dt_s` is the time since the previous tick.
    fn update(&mut self, obs: &Observation) -> Command;

    /// Restores the state to that of a freshly built controller.
    fn reset(&mut self);

    /// A short name for logs: `"none"`, `"pid"`, `"fuzzy"`, ...
    fn name(&self) -> &str;

    /// Names of the internal signals worth recording (raw outputs, saturation, ...). Fixed for
    /// the controller's lifetime, so a recorder can set its channels up once.
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// The latest values of [`Controller::signal_names`], in the same order.
    fn signal_values(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Why the controller could not compute its last command, if it could not (an external
    /// model whose step failed, say); its command is then to hold. The step loop ends the run
    /// as failed at the first tick this is set, naming the time.
    fn failure(&self) -> Option<String> {
        None
    }
}
