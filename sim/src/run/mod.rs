//! The step loop: one run of a scenario, from the world's construction to the written results.
//!
//! [`run_observed`] is a short list of named stages, one file each, in the order of MuJoCo's
//! `mj_step`:
//!
//! ```text
//! before t = 0:  settle         standing as the manoeuvre starts (on the brakes, or held by the
//!                               drive), cylinders holding, nothing logged or controlled
//! each step:     control tick   (every control period) sense -> controller.update(obs) -> hold
//!                actuate        the manoeuvre's targets (speed, articulation, table tilt), the
//!                               drive's wheel torques or the brakes, the steering, and the
//!                               cylinders' oil springs through the hydraulics
//!                physics step   the engine's substeps -> finite check -> read the cylinders back
//!                log tick       (every log period) sense -> metrics -> the CSV row -> observer
//!                               -> the watchdog (watchdog.rs: under the ground, long in the
//!                               air) -> the manoeuvre's detectors
//! end:           finish         summary.json, the result hash, the observer's end
//! ```
//!
//! `Model` is what the stages read and never change (the scenario, the chassis, the engine's
//! contact model, the metrics' configuration, the clocks); `State` is everything that
//! changes, the engine's [`World`] first. Stages read the model and change the state, in that
//! order of arguments. [`prepare`] makes a scenario ready to run: loaded, checked against its
//! chassis, with its controller.
//!
//! The tilt table turns gravity instead of the ground: for a table tilting at 0.25°/s the two
//! are the same experiment, and the ground stays one fixed collider.

mod actuate;
mod control;
mod failure;
pub mod fit;
mod log;
mod observe;
mod physics;
mod prepare;
mod profile;
mod sense;
mod settle;
#[cfg(test)]
mod tests;
mod watchdog;
mod world;

use crate::metrics::{ManoeuvreDetector, MetricsConfig, MetricsState, Summary, Watch};
use crate::record::{self, TimeseriesWriter};
use crate::scenario::{Manoeuvre, Scenario};
use crate::vehicle::ContactModel;
use chassis_model::{Chassis, Side};
use controllers::{Command, Controller};
use profile::{Stage, StageClock};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use failure::Divergence;
pub use observe::{Both, LogTick, NoObserver, ObserverError, RunObserver, RunStart, StageTimer};
pub use prepare::{PrepareError, Prepared, load_chassis, prepare};
pub use profile::{EngineTimes, StageTimes};
pub use world::World;

pub use crate::record::SCENARIO_FILE;

/// Why a run could not be carried out at all. A run that starts and then diverges is not an
/// error: it ends with a failed summary.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Terrain(#[from] crate::terrain::TerrainError),
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    #[error(transparent)]
    Drive(crate::drive::DriveSpecError),
    #[error("cylinder {name}")]
    Cylinder {
        name: &'static str,
        #[source]
        source: crate::hydraulics::CylinderSpecError,
    },
    #[error("{path}: cannot create the output folder")]
    OutputDir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "{}: the output folder holds this run's input {}; give another --out",
        out.display(),
        input.display()
    )]
    OutputHoldsInput { out: PathBuf, input: PathBuf },
    #[error("writing {path}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Observer(ObserverError),
}

/// Run a scenario with a chassis and a controller, writing `timeseries.csv`, `summary.json` and
/// the resolved `scenario.toml` into `out_dir`.
pub fn run(
    scenario: &Scenario,
    chassis: &Chassis,
    controller: Box<dyn Controller + Send>,
    out_dir: &Path,
) -> Result<Summary, RunError> {
    run_observed(scenario, chassis, controller, out_dir, &mut NoObserver)
}

/// [`run`], telling `observer` about the start, every logged step and the outcome.
pub fn run_observed(
    scenario: &Scenario,
    chassis: &Chassis,
    controller: Box<dyn Controller + Send>,
    out_dir: &Path,
    observer: &mut dyn RunObserver,
) -> Result<Summary, RunError> {
    write_scenario(scenario, out_dir)?;
    let model = Model::new(scenario, chassis);
    let mut state = State::new(&model, controller, out_dir)?;
    observer
        .on_start(&RunStart {
            scenario,
            chassis,
            terrain: &state.world.terrain,
            columns: state.log.columns(),
        })
        .map_err(RunError::Observer)?;
    let started = Instant::now();
    if observer.times_stages() {
        state.clock = StageClock::on();
        state.world.physics.physics_pipeline.counters.enable();
    }

    settle::settle(&model, &mut state);
    state.clock.lap(Stage::Settle);
    for k in 0..model.clock.steps {
        if state.failure.is_some() {
            break;
        }
        let t = k as f64 * model.clock.dt;
        let ticked = control::tick(&model, &mut state, k, t);
        state.clock.lap(Stage::Control);
        if ticked.is_break() {
            break;
        }
        actuate::actuate(&model, &mut state, t);
        state.clock.lap(Stage::Actuate);
        if physics::step(&model, &mut state, k, t).is_break() {
            break;
        }
        let logged = log::tick(&model, &mut state, t, observer)?;
        state.clock.lap(Stage::Log);
        if logged.is_break() {
            break;
        }
    }
    finish(&model, state, started, out_dir, observer)
}

/// What the stages read and never change.
struct Model<'a> {
    scenario: &'a Scenario,
    chassis: &'a Chassis,
    contact: ContactModel,
    metrics: MetricsConfig,
    clock: Clock,
}

/// The loop's clocks, in physics steps of `dt` seconds.
struct Clock {
    dt: f64,
    /// Steps from t = 0 to the end of the manoeuvre.
    steps: u64,
    /// Steps of settling before t = 0.
    settle_steps: u64,
    control_every: u64,
    log_every: u64,
}

impl<'a> Model<'a> {
    fn new(scenario: &'a Scenario, chassis: &'a Chassis) -> Self {
        let dt = scenario.timing.dt_s;
        let every = |period_s: f64| ((period_s / dt).round() as u64).max(1);
        Self {
            scenario,
            chassis,
            contact: ContactModel::for_chassis(chassis),
            metrics: scenario.rollover.metrics_config(chassis),
            clock: Clock {
                dt,
                steps: (scenario.duration_s() / dt).round() as u64,
                settle_steps: (scenario.timing.settle_s / dt).round() as u64,
                control_every: every(scenario.timing.control_period_s),
                log_every: every(scenario.output.log_period_s),
            },
        }
    }
}

/// Everything that changes during a run.
struct State<'a> {
    /// The engine, the vehicle, the terrain and the cylinders' hydraulic state.
    world: World<'a>,
    controller: Box<dyn Controller + Send>,
    /// The controller's last command, held between control ticks.
    command: Command,
    /// The manoeuvre's targets of the current step.
    targets: actuate::Targets,
    metrics: MetricsState,
    manoeuvre: ManoeuvreDetector,
    log: TimeseriesWriter,
    /// Physics steps done after t = 0.
    done: u64,
    /// Why the run stopped early, if it did.
    failure: Option<failure::RunFailure>,
    watchdog: watchdog::Watchdog,
    /// The stages' clock, on when the observer asks for their times.
    clock: StageClock,
}

impl<'a> State<'a> {
    fn new(
        model: &Model<'a>,
        controller: Box<dyn Controller + Send>,
        out_dir: &Path,
    ) -> Result<Self, RunError> {
        let world = World::new(model.scenario, model.chassis, &model.contact)?;
        let log = log::create(&out_dir.join(record::TIMESERIES_FILE), controller.as_ref())?;
        let watch = match &model.scenario.manoeuvre {
            Manoeuvre::TiltTable(_) => Watch::TiltTable {
                uphill: world.terrain.uphill_side(),
            },
            Manoeuvre::SteadyCircle(c) => Watch::SteadyCircle {
                inner: if c.articulation_deg >= 0.0 {
                    Side::Left
                } else {
                    Side::Right
                },
            },
            _ => Watch::Nothing,
        };
        let weight_n = model.chassis.total_mass() * chassis_model::GRAVITY_M_S2;
        Ok(Self {
            world,
            controller,
            command: Command::hold(),
            targets: actuate::Targets::default(),
            metrics: MetricsState::new(&model.metrics),
            manoeuvre: ManoeuvreDetector::new(watch, weight_n),
            log,
            done: 0,
            failure: None,
            watchdog: watchdog::Watchdog::default(),
            clock: StageClock::off(),
        })
    }
}

/// Make the output folder and write the resolved scenario into it.
fn write_scenario(scenario: &Scenario, out_dir: &Path) -> Result<(), RunError> {
    std::fs::create_dir_all(out_dir).map_err(|source| RunError::OutputDir {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let resolved = scenario.to_toml_string().unwrap_or_default();
    let path = out_dir.join(SCENARIO_FILE);
    std::fs::write(&path, resolved).map_err(|source| RunError::Write { path, source })
}

/// The end of a run: the summary completed, written and handed to the observer.
fn finish(
    model: &Model<'_>,
    state: State<'_>,
    started: Instant,
    out_dir: &Path,
    observer: &mut dyn RunObserver,
) -> Result<Summary, RunError> {
    let wall = started.elapsed().as_secs_f64();
    let State {
        log,
        mut metrics,
        manoeuvre,
        done,
        failure,
        clock,
        ..
    } = state;
    let hash = log.finish()?;
    let summary = metrics.summary_mut();
    summary.result_hash = Some(hash.hex());
    summary.steps = done;
    summary.steps_per_s = Some(done as f64 / wall.max(1e-9));
    summary.realtime_factor = Some(done as f64 * model.clock.dt / wall.max(1e-9));
    manoeuvre.finish(summary);
    summary.round_times(model.scenario.output.log_period_s);
    match failure {
        Some(f) => summary.fail(f.to_string()),
        None => summary.complete(),
    }
    record::write_summary(&out_dir.join(record::SUMMARY_FILE), metrics.summary())?;
    if let Some(times) = clock.into_times() {
        observer.on_stage_times(&times);
    }
    observer
        .on_finish(metrics.summary())
        .map_err(RunError::Observer)?;
    Ok(metrics.into_summary())
}

/// The loop goes on, or stops here.
type Flow = ControlFlow<()>;
