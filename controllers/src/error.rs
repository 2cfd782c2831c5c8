//! What can be wrong with a controller: its configuration, its rule base, or its FMU.

use crate::fmu::FmuError;
use crate::fuzzy::FisError;

/// One thing wrong with a controller configuration: the key path and what is wrong there (the
/// same type the chassis description reports its problems with).
pub use chassis_model::Problem;

/// Why a controller could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ControllerError {
    #[error("the controller configuration is not valid:\n{}", chassis_model::error::bullet_list(.0))]
    Invalid(Vec<Problem>),
    /// The rule base could not be read; the error names the file.
    #[error(transparent)]
    RuleBase(#[from] FisError),
    /// The FMU could not be opened or does not fit the mapping; the error names the FMU.
    #[error(transparent)]
    Fmu(#[from] FmuError),
    /// `type = "fmu"` in a build without the FMU loader (the cargo feature `fmu`).
    #[error(
        "type = \"fmu\": this chassis-sim was built without the FMU loader (the cargo feature \
         `fmu`, off by default because building it needs libclang); build it with \
         `cargo build --release --bin chassis-sim --features fmu` (see the README's FMU section)"
    )]
    FmuNotBuilt,
}

impl ControllerError {
    /// The problems of an `Invalid` error (empty for the other kinds).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ControllerError::Invalid(p) => p,
            ControllerError::RuleBase(_)
            | ControllerError::Fmu(_)
            | ControllerError::FmuNotBuilt => &[],
        }
    }
}
