//! The FMU loaded and stepped: [`FmuController`] (built with the cargo feature `fmu`).

use super::archive;
use super::config::{FmuConfig, FmuDrive};
use super::error::FmuError;
use super::link::Link;
use super::model::Plan;
use super::{fmi2, fmi3};
use crate::Controller;
use crate::boundary::{Command, CylinderCommand, NUM_CYLINDERS, Observation};
use std::path::{Path, PathBuf};

/// A co-simulation FMU stepped at the control period, its variables mapped by name.
#[derive(Debug)]
pub struct FmuController {
    config: FmuConfig,
    fmu: PathBuf,
    plan: Plan,
    link: Link,
    /// The outputs read after the latest step, in the order of `config.outputs`.
    outputs: Vec<f64>,
    failure: Option<String>,
    /// Lengths at the first tick after a reset: the neutral of differential length drives.
    neutral_m: Option<[f64; NUM_CYLINDERS]>,
    /// Swings at the first tick after a reset: the bogies' levelled attitude.
    neutral_swing_rad: Option<[f64; NUM_CYLINDERS]>,
}

impl FmuController {
    /// Opens the FMU named by `config.fmu` (relative to `base_dir`), checks the mapping against
    /// its model description and initialises an instance. Check the configuration first with
    /// [`crate::ControllerConfig::validate`] (or use [`crate::ControllerConfig::build`]).
    pub fn open(config: &FmuConfig, base_dir: &Path) -> Result<Self, FmuError> {
        let fmu = base_dir.join(&config.fmu);
        match std::fs::metadata(&fmu) {
            Err(error) => return Err(FmuError::Read { fmu, error }),
            Ok(m) if m.is_dir() => {
                let message = "a folder, not an FMU archive (a .fmu file)".to_owned();
                return Err(FmuError::Archive { fmu, message });
            }
            Ok(_) => {}
        }
        // Checked before the FMI crate unpacks it: a refused archive is never unpacked.
        let xml = archive::check(&fmu)?;
        let version = fmi::import::peek_descr_path(&fmu)
            .map_err(|e| archive_error(&fmu, e))?
            .fmi_version;
        let (plan, open) = match version.split('.').next() {
            Some("2") => fmi2::prepare(&fmu, config, &xml)?,
            Some("3") => fmi3::prepare(&fmu, config)?,
            _ => return Err(FmuError::Version { fmu, version }),
        };
        let input_vrs = plan.inputs.iter().map(|(vr, _)| *vr).collect();
        let link = Link::start(&fmu, open, input_vrs, plan.outputs.clone())?;
        Ok(FmuController {
            outputs: vec![0.0; plan.outputs.len()],
            config: config.clone(),
            fmu,
            plan,
            link,
            failure: None,
            neutral_m: None,
            neutral_swing_rad: None,
        })
    }

    /// The command the latest outputs give at `obs`.
    fn command(&mut self, obs: &Observation) -> Command {
        let mut cmd = Command::hold();
        let neutral_swing = *self.neutral_swing_rad.get_or_insert(obs.leg_swing_rad);
        if self.config.level_bogies {
            cmd.level_bogies(obs, &neutral_swing);
        }
        for (o, &u) in self.config.outputs.iter().zip(&self.outputs) {
            match o.drive {
                FmuDrive::RateMS => {
                    for c in o.driven() {
                        cmd.set(c, CylinderCommand::Rate { m_s: u });
                    }
                }
                FmuDrive::LengthM => {
                    for c in o.driven() {
                        cmd.set(c, CylinderCommand::Length { target_m: u });
                    }
                }
                FmuDrive::DifferentialRateMS => {
                    cmd.set_differential_rate(&o.groups, obs.uphill_side, u)
                }
                FmuDrive::DifferentialLengthM => {
                    let neutral = *self.neutral_m.get_or_insert(obs.cylinder_length_m);
                    cmd.set_differential_length(&o.groups, obs, &neutral, u);
                }
                FmuDrive::SpeedLimitMS => cmd.speed_limit_m_s = Some(u),
            }
        }
        cmd
    }

    fn fail(&mut self, message: String) -> Command {
        self.failure = Some(format!("FMU {}: {message}", self.fmu.display()));
        Command::hold()
    }
}

impl Controller for FmuController {
    fn update(&mut self, obs: &Observation) -> Command {
        if self.failure.is_some() {
            return Command::hold();
        }
        let inputs = self.plan.inputs.iter().map(|(_, s)| s.value(obs)).collect();
        match self.link.step(obs.time_s, obs.dt_s, inputs) {
            Ok(outputs) => self.outputs = outputs,
            Err(e) => {
                let at = format!(
                    " (the step from t = {:.4} s over {} s)",
                    obs.time_s, obs.dt_s
                );
                return self.fail(e + &at);
            }
        }
        let bad = self
            .config
            .outputs
            .iter()
            .zip(&self.outputs)
            .find(|(_, u)| !u.is_finite());
        if let Some((o, u)) = bad {
            let message = format!(
                "output `{}` is {u} after the step from t = {:.4} s",
                o.variable, obs.time_s
            );
            return self.fail(message);
        }
        self.command(obs)
    }

    fn reset(&mut self) {
        self.outputs.iter_mut().for_each(|u| *u = 0.0);
        self.neutral_m = None;
        self.neutral_swing_rad = None;
        self.failure = None;
        if let Err(e) = self.link.restart() {
            self.failure = Some(format!("FMU {}: {e}", self.fmu.display()));
        }
    }

    fn name(&self) -> &str {
        "fmu"
    }

    /// The mapped outputs, as `fmu.<variable>`.
    fn signal_names(&self) -> Vec<String> {
        self.config
            .outputs
            .iter()
            .map(|o| format!("fmu.{}", o.variable))
            .collect()
    }

    fn signal_values(&self) -> Vec<f64> {
        self.outputs.clone()
    }

    fn failure(&self) -> Option<String> {
        self.failure.clone()
    }
}

/// The FMU must have a co-simulation interface (its model identifier, if it has one), and its
/// platform binary must be in the archive (the FMI crate would only fail to load it).
pub(super) fn check_co_simulation<I: fmi::traits::FmiImport>(
    import: &I,
    fmu: &Path,
    model_identifier: Option<&str>,
) -> Result<(), FmuError> {
    let Some(model_identifier) = model_identifier else {
        return Err(FmuError::NotCoSimulation {
            fmu: fmu.to_path_buf(),
        });
    };
    let missing = |binary: String| FmuError::NoBinary {
        fmu: fmu.to_path_buf(),
        binary,
    };
    let binary = import
        .shared_lib_path(model_identifier)
        .map_err(|e| missing(e.to_string()))?;
    if import.archive_path().join(&binary).is_file() {
        Ok(())
    } else {
        Err(missing(binary.display().to_string()))
    }
}

/// An error of the FMI crate while unpacking the FMU or reading its model description (the
/// file itself was readable).
pub(super) fn archive_error(fmu: &Path, e: fmi::Error) -> FmuError {
    FmuError::Archive {
        fmu: fmu.to_path_buf(),
        message: e.to_string(),
    }
}
