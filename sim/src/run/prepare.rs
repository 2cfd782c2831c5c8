//! A run made ready: the scenario loaded (from a file or the embedded default, with `--set`
//! overrides), its chassis loaded, the scenario checked against the chassis' own limits (the
//! waist's steering range, the controller's reach and loop gain on the slope: `fit`), the
//! controller built. Every way of running a scenario (a single
//! run, a check, a sweep's case, a benchmark, a convergence study, the paper comparison) goes
//! through [`prepare`] or [`Prepared::new`], so every one of them is checked the same way.
//!
//! ```no_run
//! let prepared = sim::run::prepare(None, &["manoeuvre.duration_s=2".to_owned()])?;
//! let summary = prepared.run(std::path::Path::new("out"), &mut sim::run::NoObserver)?;
//! println!("{}", summary.result_hash.unwrap_or_default());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::{NoObserver, RunError, RunObserver};
use crate::metrics::Summary;
use crate::record::RunFolder;
use crate::scenario::{DEFAULT_SCENARIO_SOURCE, Limits, Problem, Scenario, ScenarioError};
use chassis_model::{Chassis, ChassisError};
use controllers::{Controller, ControllerError};
use std::path::{Path, PathBuf};

/// Why a scenario cannot be run: bad input (exit code 2 on the command line).
#[derive(Debug, thiserror::Error)]
pub enum PrepareError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The scenario's `chassis` file, or the embedded one (`file` is `None`).
    #[error("{}", if file.is_some() { "loading the chassis description" } else { "the embedded chassis description" })]
    Chassis {
        file: Option<PathBuf>,
        #[source]
        source: ChassisError,
    },
    /// The scenario asks for more than the chassis can do; `scenario` names the scenario file
    /// (or the embedded default).
    #[error(
        "{scenario}: the scenario does not fit the chassis {chassis}:\n{}",
        chassis_model::error::bullet_list(problems)
    )]
    DoesNotFit {
        scenario: String,
        chassis: String,
        problems: Vec<Problem>,
    },
    /// The scenario's controller could not be built; `file` is the scenario's.
    #[error("{file}: [controller]")]
    Controller {
        file: String,
        #[source]
        source: ControllerError,
    },
}

/// A scenario ready to run: checked against its chassis, with its controller built.
#[allow(missing_debug_implementations)] // a controller need not be Debug
pub struct Prepared {
    pub scenario: Scenario,
    pub chassis: Chassis,
    pub controller: Box<dyn Controller + Send>,
    /// The scenario file it was read from, `None` for the embedded default.
    pub file: Option<PathBuf>,
    /// What is doubtful about the controller on this machine and slope, each starting with
    /// its key ([`super::fit`]): a target the legs cannot reach, a loop that overshoots.
    pub warnings: Vec<String>,
}

/// Load the scenario `file` (the embedded default when `None`) with `overrides` and prepare it.
pub fn prepare(file: Option<&Path>, overrides: &[String]) -> Result<Prepared, PrepareError> {
    let scenario = match file {
        Some(path) => Scenario::load(path, overrides)?,
        None => Scenario::load_default(overrides)?,
    };
    Prepared::new(scenario, file)
}

impl Prepared {
    /// Prepare a loaded scenario; `file` is where it was read from (its folder is where the
    /// controller's files are looked up), `None` for the embedded default.
    pub fn new(scenario: Scenario, file: Option<&Path>) -> Result<Self, PrepareError> {
        let chassis = Chassis::load_with(scenario.chassis.as_deref(), &scenario.chassis_set)
            .map_err(|source| PrepareError::Chassis {
                file: scenario.chassis.clone(),
                source,
            })?;
        let does_not_fit = |problems: Vec<Problem>| PrepareError::DoesNotFit {
            scenario: file.map_or(DEFAULT_SCENARIO_SOURCE.into(), |f| f.display().to_string()),
            chassis: chassis.source().to_owned(),
            problems,
        };
        let (lo, hi) = chassis.waist_axes()[0].range_deg();
        scenario
            .validate_with(&Limits {
                articulation_limit_deg: hi.min(-lo),
            })
            .map_err(does_not_fit)?;
        let (problems, warnings) = super::fit::controller_fit(&scenario, &chassis);
        if !problems.is_empty() {
            return Err(does_not_fit(problems));
        }
        let base = file.and_then(Path::parent).unwrap_or(Path::new("."));
        let controller =
            scenario
                .controller
                .build(base)
                .map_err(|source| PrepareError::Controller {
                    file: file.map_or("(built in)".into(), |f| f.display().to_string()),
                    source,
                })?;
        Ok(Self {
            scenario,
            chassis,
            controller,
            file: file.map(Path::to_path_buf),
            warnings,
        })
    }

    /// Run it into `out_dir` (see [`super::run_observed`]), which is replaced whole when the
    /// run ends ([`RunFolder`]): a run that cannot start, or is killed, leaves it as it was.
    pub fn run(self, out_dir: &Path, observer: &mut dyn RunObserver) -> Result<Summary, RunError> {
        let folder = self.output_folder(out_dir)?;
        let summary = self.run_in(&folder, observer)?;
        folder.commit()?;
        Ok(summary)
    }

    /// The output folder `out_dir` opened for this run: refused when it holds anything but a
    /// run's files, or when the run reads one of its inputs from it (the scenario file of an
    /// earlier run, rerun into its own folder, would be replaced while it is the input).
    pub fn output_folder(&self, out_dir: &Path) -> Result<RunFolder, RunError> {
        let out = std::fs::canonicalize(out_dir).ok();
        let inputs = [
            self.file.as_deref(),
            self.scenario.chassis.as_deref(),
            self.scenario.terrain.height_file(),
        ];
        for input in inputs.into_iter().flatten() {
            let folder = input.parent().and_then(|p| std::fs::canonicalize(p).ok());
            if out.is_some() && folder == out {
                return Err(RunError::OutputHoldsInput {
                    out: out_dir.to_path_buf(),
                    input: input.to_path_buf(),
                });
            }
        }
        Ok(RunFolder::begin(out_dir)?)
    }

    /// Run it into the staging folder of `folder`; the caller commits it.
    pub fn run_in(
        self,
        folder: &RunFolder,
        observer: &mut dyn RunObserver,
    ) -> Result<Summary, RunError> {
        super::run_observed(
            &self.scenario,
            &self.chassis,
            self.controller,
            folder.path(),
            observer,
        )
    }

    /// Run it headless into `out_dir`.
    pub fn run_headless(self, out_dir: &Path) -> Result<Summary, RunError> {
        self.run(out_dir, &mut NoObserver)
    }
}

/// The chassis file a scenario names, or the shipped one.
pub fn load_chassis(file: Option<&Path>) -> Result<Chassis, PrepareError> {
    match file {
        Some(p) => Chassis::load(p),
        None => Chassis::default_asset(),
    }
    .map_err(|source| PrepareError::Chassis {
        file: file.map(Path::to_path_buf),
        source,
    })
}
