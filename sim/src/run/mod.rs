//! The step loop: one run of a scenario, from the world's construction to the written results.
//!
//! ```text
//! before t = 0: settle (brakes on, cylinders holding, nothing logged or controlled)
//! each step:   [control tick] sense -> controller.update(obs) -> hold the command
//!              manoeuvre targets (speed, articulation, table tilt) -> actuate (hydraulics:
//!              valve lag, flow, force and stroke limits) -> physics step -> finite check ->
//!              [log tick] metrics -> record
//! ```
//!
//! The tilt table turns gravity instead of the ground: for a table tilting at 0.25°/s the two
//! are the same experiment, and the ground stays one fixed collider.

mod observe;
mod sample;
mod setup;

use crate::metrics::{MetricsConfig, MetricsState};
use crate::record::{self, TimeseriesWriter};
use crate::scenario::{Manoeuvre, Scenario};
use crate::vehicle::{ContactModel, actuate};
use chassis_model::{Chassis, Tyre};
use controllers::{Command, Controller};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use observe::{LogTick, NoObserver, ObserverError, RunObserver, RunStart};
pub use setup::World;

/// The files a run writes into its output folder.
pub const SCENARIO_FILE: &str = "scenario.toml";

/// Why a run could not be carried out at all. A run that starts and then diverges is not an
/// error: it ends with a failed summary.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Terrain(#[from] crate::terrain::TerrainError),
    #[error("{0}")]
    Record(#[from] crate::record::RecordError),
    #[error("cylinder {name}: {source}")]
    Cylinder {
        name: &'static str,
        #[source]
        source: crate::hydraulics::CylinderSpecError,
    },
    #[error("{path}: cannot create the output folder: {source}")]
    OutputDir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("writing {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{0}")]
    Observer(ObserverError),
}

/// The outcome of a run: its summary (also written as `summary.json`).
pub type Outcome = crate::metrics::Summary;

/// Run a scenario with a chassis and a controller, writing `timeseries.csv`, `summary.json` and
/// the resolved `scenario.toml` into `out_dir`.
pub fn run(
    scenario: &Scenario,
    chassis: &Chassis,
    controller: Box<dyn Controller + Send>,
    out_dir: &Path,
) -> Result<Outcome, RunError> {
    run_observed(scenario, chassis, controller, out_dir, &mut NoObserver)
}

/// [`run`], telling `observer` about the start, every logged step and the outcome.
pub fn run_observed(
    scenario: &Scenario,
    chassis: &Chassis,
    mut controller: Box<dyn Controller + Send>,
    out_dir: &Path,
    observer: &mut dyn RunObserver,
) -> Result<Outcome, RunError> {
    std::fs::create_dir_all(out_dir).map_err(|source| RunError::OutputDir {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let resolved = scenario.to_toml_string().unwrap_or_default();
    let scenario_path = out_dir.join(SCENARIO_FILE);
    std::fs::write(&scenario_path, resolved).map_err(|source| RunError::Write {
        path: scenario_path,
        source,
    })?;

    let model = ContactModel::for_chassis(chassis);
    let mut w = World::new(scenario, chassis, &model)?;
    let cfg = MetricsConfig::new(chassis, &scenario.rollover);
    let mut state = MetricsState::new(&cfg);
    let mut extra_names: Vec<String> = vec![
        "target_speed_m_s".into(),
        "target_articulation_deg".into(),
        "table_tilt_deg".into(),
    ];
    extra_names.extend(controller.signal_names().into_iter().map(|n| sanitize(&n)));
    let extra_refs: Vec<&str> = extra_names.iter().map(String::as_str).collect();
    let mut log = TimeseriesWriter::create(&out_dir.join(record::TIMESERIES_FILE), &extra_refs)?;

    let dt = scenario.timing.dt_s;
    let steps = (scenario.duration_s() / dt).round() as u64;
    let control_every = ((scenario.timing.control_period_s / dt).round() as u64).max(1);
    let log_every = ((scenario.output.log_period_s / dt).round() as u64).max(1);
    observer
        .on_start(&RunStart {
            scenario,
            chassis,
            terrain: &w.terrain,
            columns: log.columns(),
        })
        .map_err(RunError::Observer)?;
    let weight = chassis.total_mass() * chassis_model::GRAVITY_M_S2;
    let mut command = Command::hold();
    let mut failure: Option<String> = None;
    let mut tilt_liftoff_deg = None;
    let mut tilt_tip_deg = None;
    let mut tip_time_s: Option<f64> = None;
    let mut circle_liftoff = None;
    let started = Instant::now();
    let mut done = 0;

    // Settling before t = 0: brakes on, articulation at its starting target, cylinders holding.
    let settle_steps = (scenario.timing.settle_s / dt).round() as u64;
    for k in 0..settle_steps {
        w.set_gravity_tilt(scenario.ground_tilt_rad(0.0) - w.terrain.slope_rad());
        w.drive_wheels(&model, None);
        actuate::set_articulation(
            &mut w.physics,
            &w.vehicle,
            &model,
            scenario.target_articulation_rad(0.0),
        );
        w.actuate_cylinders(&Command::hold(), &model, dt);
        w.physics.step();
        if let Some(problem) = w.divergence() {
            let into = (k + 1) as f64 * dt;
            failure = Some(format!(
                "diverged while settling, {into:.4} s into the {:.1} s before t = 0: {problem}",
                scenario.timing.settle_s
            ));
            break;
        }
        w.observe_cylinders();
        w.after_step(dt);
    }

    for k in 0..steps {
        if failure.is_some() {
            break;
        }
        let t = k as f64 * dt;
        if k % control_every == 0 {
            let s = sample::take(&w, t);
            let m = crate::metrics::evaluate(&cfg, &s);
            command = controller.update(&sample::observation(
                &w,
                &s,
                &m,
                scenario.timing.control_period_s,
            ));
            if let Some(why) = controller.failure() {
                failure = Some(format!("the controller failed at t = {t:.4} s: {why}"));
                break;
            }
        }
        let (target_speed, target_art, tilt) = targets(scenario, &w, t, &command);
        w.set_gravity_tilt(tilt);
        let wheel_rad_s =
            (!scenario.brakes_applied(t)).then(|| target_speed / chassis.wheel_radius());
        w.drive_wheels(&model, wheel_rad_s);
        actuate::set_articulation(&mut w.physics, &w.vehicle, &model, target_art);
        w.actuate_cylinders(&command, &model, dt);

        w.physics.step();
        done = k + 1;
        if let Some(problem) = w.divergence() {
            failure = Some(format!("diverged at t = {:.4} s: {problem}", t + dt));
            break;
        }
        w.observe_cylinders();
        w.after_step(dt);

        if done % log_every == 0 {
            let s = sample::take(&w, t + dt);
            let report = state.step(&cfg, &s);
            let mut extra = vec![target_speed, target_art.to_degrees(), tilt.to_degrees()];
            extra.extend(controller.signal_values());
            log.write(&report.metrics, &extra)?;
            observer
                .on_log_tick(&LogTick::new(t + dt, &s, &report, &extra, &w))
                .map_err(RunError::Observer)?;
            let uphill_load = side_load_n(&report.metrics.load_n, w.terrain.uphill_side());
            // Only once the table has started to turn: the machine lands at the start.
            if matches!(scenario.manoeuvre, Manoeuvre::TiltTable(_))
                && tilt > 0.0
                && tilt_liftoff_deg.is_none()
                && uphill_load < 0.01 * weight
            {
                tilt_liftoff_deg = Some(scenario.ground_tilt_rad(t + dt).to_degrees());
            }
            // The geometric answer measured on the deformed machine: the CM's line of
            // gravity leaves the polygon of the loaded contacts.
            if matches!(scenario.manoeuvre, Manoeuvre::TiltTable(_))
                && tilt > 0.0
                && tilt_tip_deg.is_none()
                && report
                    .metrics
                    .polygon_static
                    .as_ref()
                    .is_some_and(|p| p.edge.index <= 0.0)
            {
                tilt_tip_deg = Some(scenario.ground_tilt_rad(t + dt).to_degrees());
                tip_time_s = Some(t + dt);
            }
            // The circle's lift-off is the whole inner side's, as on the tilt table: one tyre
            // of an indeterminate six-wheel support unloads long before the machine tips.
            // The table's experiment is over once the machine has tipped: stop shortly after.
            if tip_time_s.is_some_and(|tip| t + dt >= tip + TILT_RUN_ON_S) {
                break;
            }
            if let Manoeuvre::SteadyCircle(m) = &scenario.manoeuvre
                && circle_liftoff.is_none()
            {
                let inner = if m.articulation_deg >= 0.0 {
                    chassis_model::Side::Left
                } else {
                    chassis_model::Side::Right
                };
                let inner_load = side_load_n(&report.metrics.load_n, inner);
                if report.metrics.speed_m_s > 0.1 && inner_load < 0.01 * weight {
                    circle_liftoff = Some(report.metrics.speed_m_s);
                }
            }
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let hash = log.finish()?;
    let summary = state.summary_mut();
    summary.result_hash = Some(hash.hex());
    summary.steps = done;
    summary.steps_per_s = Some(done as f64 / wall.max(1e-9));
    summary.realtime_factor = Some(done as f64 * dt / wall.max(1e-9));
    summary.tilt_liftoff_deg = tilt_liftoff_deg;
    summary.tilt_tip_deg = tilt_tip_deg;
    summary.circle_liftoff_speed_m_s = circle_liftoff;
    match failure {
        Some(f) => summary.fail(f),
        None => summary.complete(),
    }
    record::write_summary(&out_dir.join(record::SUMMARY_FILE), state.summary())?;
    observer
        .on_finish(state.summary())
        .map_err(RunError::Observer)?;
    Ok(state.summary().clone())
}

/// How long a tilt table runs on after the machine tipped, s (the start of the fall stays in
/// the record).
const TILT_RUN_ON_S: f64 = 0.5;

/// The load carried by one side's tyres, N.
fn side_load_n(load_n: &[f64; 6], side: chassis_model::Side) -> f64 {
    Tyre::ALL
        .iter()
        .filter(|ty| ty.side == side)
        .map(|ty| load_n[ty.index()])
        .sum()
}

/// Column names for controller signals: letters, digits and `_` only.
fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("ctrl_{s}")
}

/// The manoeuvre's targets at time t, after the controller's speed limit: (speed m/s,
/// articulation rad, table tilt above the terrain's slope rad).
fn targets(scenario: &Scenario, w: &World, t: f64, command: &Command) -> (f64, f64, f64) {
    let mut speed = scenario.target_speed_m_s(t);
    if let Some(limit) = command.speed_limit_m_s {
        speed = speed.min(limit.max(0.0));
    }
    let mut art = scenario.target_articulation_rad(t);
    if let Manoeuvre::DriveTurn(m) = &scenario.manoeuvre
        && t < m.turn_start_s
    {
        art += contour_hold_rad(w);
    }
    let tilt = scenario.ground_tilt_rad(t) - w.terrain.slope_rad();
    (speed, art, tilt)
}

/// Steering gain of the driver that holds the contour, rad of articulation per rad of heading
/// error, and its authority.
const CONTOUR_GAIN: f64 = 0.3;
const CONTOUR_MAX_RAD: f64 = 0.035;

/// The driver of a drive_turn until the turn: steer back to the contour (world x) when the
/// rear frame's heading in the slope plane wanders, as a driver on the slope would. Without it
/// any asymmetry (the cylinders levelling the frames, for one) steers the machine up or down
/// the slope before the manoeuvre starts.
fn contour_hold_rad(w: &World<'_>) -> f64 {
    let rear = setup::pose_of(w, chassis_model::BodyId::RearFrame);
    let forward = rear.rotation * Vector3::x();
    let left_in_plane = w.terrain.ground_frame() * Vector3::y();
    let heading = forward.dot(&left_in_plane).atan2(forward.x);
    (-CONTOUR_GAIN * heading).clamp(-CONTOUR_MAX_RAD, CONTOUR_MAX_RAD)
}

/// Gravity for a table tilted `extra_rad` beyond the terrain's slope, towards its downhill side.
pub(crate) fn tilted_gravity(uphill_sign: f64, extra_rad: f64) -> Vector3<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -uphill_sign * extra_rad)
        * Vector3::new(0.0, 0.0, -chassis_model::GRAVITY_M_S2)
}
