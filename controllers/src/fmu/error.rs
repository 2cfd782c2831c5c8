//! Why an FMU could not be made a controller. Every message names the FMU file; those about a
//! variable name it and the scenario key that maps it.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("FMU {}: cannot read it", fmu.display())]
    Read {
        fmu: PathBuf,
        #[source]
        error: std::io::Error,
    },
    #[error("FMU {}: not a readable FMU archive: {message}", fmu.display())]
    Archive { fmu: PathBuf, message: String },
    #[error("FMU {}: FMI version {version} is not supported (FMI 2.0 and 3.0 are)", fmu.display())]
    Version { fmu: PathBuf, version: String },
    #[error(
        "FMU {}: it has no co-simulation interface (model exchange only); a controller FMU must \
         step itself, export it for co-simulation",
        fmu.display()
    )]
    NotCoSimulation { fmu: PathBuf },
    #[error(
        "FMU {}: no binary for this platform ({os}/{arch}): `{binary}` is not in the archive",
        fmu.display(),
        os = std::env::consts::OS,
        arch = std::env::consts::ARCH
    )]
    NoBinary { fmu: PathBuf, binary: String },
    #[error("FMU {}: {key}: variable `{variable}`: {problem}", fmu.display())]
    Variable {
        fmu: PathBuf,
        key: String,
        variable: String,
        problem: String,
    },
    #[error("FMU {}: {call} failed: {message}", fmu.display())]
    Call {
        fmu: PathBuf,
        call: &'static str,
        message: String,
    },
}
