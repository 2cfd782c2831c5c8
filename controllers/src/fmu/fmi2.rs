//! FMI 2.0 co-simulation FMUs through the `fmi` crate.

use super::error::FmuError;
use super::link::{Open, Slave, open_with};
use super::model::{self, Plan};
use super::{FmuConfig, archive_error};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiImport;
use std::path::Path;

/// Unpacks the FMU, checks it can be a controller and the mapping against its variables, and
/// returns the resolved mapping and how to open an initialised instance. `xml` is the model
/// description's text as the archive holds it ([`super::archive::check`]), for the units the FMI
/// crate's schema does not keep.
pub(crate) fn prepare(fmu: &Path, config: &FmuConfig, xml: &str) -> Result<(Plan, Open), FmuError> {
    let import: Fmi2Import = fmi::import::from_path(fmu).map_err(|e| archive_error(fmu, e))?;
    let md = import.model_description();
    let id = md
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.as_str());
    super::check_co_simulation(&import, fmu, id)?;
    let plan = model::from_fmi2(md, xml).plan(config, fmu)?;
    let parameters = plan.parameters.clone();
    let open = open_with(fmu, "fmi2Instantiate", move || {
        let instance = import
            .instantiate_cs("controller", false, false)
            .map_err(|e| e.to_string())?;
        Ok(Fmi2Slave {
            instance,
            parameters,
            _import: import,
        })
    });
    Ok((plan, open))
}

/// An instance and the unpacked FMU it was loaded from (dropped after it).
struct Fmi2Slave {
    instance: InstanceCS,
    parameters: Vec<(u32, f64)>,
    _import: Fmi2Import,
}

/// `call returned Error`, or `Pending` (asynchronous steps are not asked for).
fn status(call: &'static str) -> impl Fn(Result<Fmi2Res, Fmi2Error>) -> Result<(), String> {
    move |r| match r {
        Ok(Fmi2Res::OK | Fmi2Res::Warning) => Ok(()),
        Ok(Fmi2Res::Pending) => Err(format!("{call} returned Pending")),
        Err(e) => Err(format!("{call} returned {e}")),
    }
}

impl Slave for Fmi2Slave {
    fn initialize(&mut self) -> Result<(), String> {
        let (vrs, values): (Vec<u32>, Vec<f64>) = self.parameters.iter().copied().unzip();
        if !vrs.is_empty() {
            status("fmi2SetReal")(self.instance.set_real(&vrs, &values))?;
        }
        status("fmi2SetupExperiment")(Common::setup_experiment(
            &mut self.instance,
            None,
            0.0,
            None,
        ))?;
        status("fmi2EnterInitializationMode")(Common::enter_initialization_mode(
            &mut self.instance,
        ))?;
        status("fmi2ExitInitializationMode")(Common::exit_initialization_mode(&mut self.instance))
    }

    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        if vrs.is_empty() {
            return Ok(());
        }
        status("fmi2SetReal")(self.instance.set_real(vrs, values))
    }

    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        status("fmi2GetReal")(self.instance.get_real(vrs, values))
    }

    fn step(&mut self, time_s: f64, step_s: f64) -> Result<(), String> {
        status("fmi2DoStep")(self.instance.do_step(time_s, step_s, true))
    }

    fn reset(&mut self) -> Result<(), String> {
        status("fmi2Reset")(Common::reset(&mut self.instance))
    }
}
