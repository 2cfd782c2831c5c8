//! FMI 3.0 co-simulation FMUs through the `fmi` crate: `Float64` variables, step mode (no event
//! mode, no early return).

use super::error::FmuError;
use super::link::{Open, Slave, open_with};
use super::model::{self, Description, Plan, Variable};
use super::{FmuConfig, archive_error};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::schema::{Fmi3ModelDescription, TypeDefinition, Variable as V};
use fmi::fmi3::{CoSimulation, Common, Fmi3Error, Fmi3Model, Fmi3Res, GetSet};
use fmi::traits::FmiImport;
use std::path::Path;

/// As [`super::fmi2::prepare`], for an FMI 3.0 FMU.
pub(crate) fn prepare(fmu: &Path, config: &FmuConfig) -> Result<(Plan, Open), FmuError> {
    let import: Fmi3Import = fmi::import::from_path(fmu).map_err(|e| archive_error(fmu, e))?;
    let md = import.model_description();
    let id = md
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.as_str());
    super::check_co_simulation(&import, fmu, id)?;
    let plan = description(md).plan(config, fmu)?;
    let parameters = plan.parameters.clone();
    let open = open_with(fmu, "fmi3InstantiateCoSimulation", move || {
        let instance = import
            .instantiate_cs("controller", false, false, false, false, &[])
            .map_err(|e| e.to_string())?;
        Ok(Fmi3Slave {
            instance,
            parameters,
            _import: import,
        })
    });
    Ok((plan, open))
}

/// The variables and units of an FMI 3.0 model description. A unit comes from the variable's
/// declared type (the crate's schema has no `unit` attribute on a variable).
fn description(md: &Fmi3ModelDescription) -> Description {
    let type_unit = |declared: Option<&String>| {
        let name = declared?;
        let types = md.type_definitions.as_ref()?;
        types.type_definitions.iter().find_map(|t| match t {
            TypeDefinition::Float64(f) if &f.name == name => f.unit.clone(),
            _ => None,
        })
    };
    let all = &md.model_variables;
    let variables = all
        .variables
        .iter()
        .zip(all.iter_abstract())
        .map(|(v, a)| {
            let (non_real, unit) = match v {
                V::Float64(f) if f.dimensions.is_empty() => {
                    (None, type_unit(f.declared_type.as_ref()))
                }
                V::Float64(_) => (Some("Float64 (an array)".to_string()), None),
                _ => (Some(format!("{:?}", a.data_type())), None),
            };
            Variable {
                name: a.name().to_string(),
                value_reference: a.value_reference(),
                causality: a.causality().to_string(),
                variability: a.variability().to_string(),
                non_real,
                unit,
            }
        })
        .collect();
    let units = model::unit_definitions!(md);
    Description { variables, units }
}

struct Fmi3Slave {
    instance: InstanceCS,
    parameters: Vec<(u32, f64)>,
    _import: Fmi3Import,
}

/// `call returned Error`.
fn status(call: &'static str) -> impl Fn(Result<Fmi3Res, Fmi3Error>) -> Result<(), String> {
    move |r| r.map(|_| ()).map_err(|e| format!("{call} returned {e}"))
}

impl Slave for Fmi3Slave {
    fn initialize(&mut self) -> Result<(), String> {
        let (vrs, values): (Vec<u32>, Vec<f64>) = self.parameters.iter().copied().unzip();
        if !vrs.is_empty() {
            status("fmi3SetFloat64")(self.instance.set_float64(&vrs, &values))?;
        }
        status("fmi3EnterInitializationMode")(Common::enter_initialization_mode(
            &mut self.instance,
            None,
            0.0,
            None,
        ))?;
        status("fmi3ExitInitializationMode")(Common::exit_initialization_mode(&mut self.instance))
    }

    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        if vrs.is_empty() {
            return Ok(());
        }
        status("fmi3SetFloat64")(self.instance.set_float64(vrs, values))
    }

    fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        status("fmi3GetFloat64")(self.instance.get_float64(vrs, values))
    }

    fn step(&mut self, time_s: f64, step_s: f64) -> Result<(), String> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        status("fmi3DoStep")(self.instance.do_step(
            time_s,
            step_s,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        ))?;
        if terminate {
            return Err("fmi3DoStep asked to terminate the simulation".into());
        }
        Ok(())
    }

    fn reset(&mut self) -> Result<(), String> {
        status("fmi3Reset")(Common::reset(&mut self.instance))
    }
}
