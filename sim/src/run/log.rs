//! The log tick, every `output.log_period_s`: the machine sensed, the metrics stage (measures,
//! lift-off and rollover detectors, the summary), the time series' row, the observer, and the
//! sanity watchdog (`watchdog`: a machine under the ground or long in the air stops the run as
//! failed), the manoeuvre's own detectors (which may end a tilt table once it has tipped). A run
//! ends `rollover.grace_s` after a rollover.

use super::failure::RunFailure;
use super::profile::Stage;
use super::{Flow, LogTick, Model, RunError, RunObserver, State, sense};
use crate::record::{RecordError, TimeseriesWriter};
use controllers::Controller;
use std::path::Path;

/// The time series' columns after the metrics: the targets, the speed the drive follows (the
/// target slewed down at its deceleration limit; 0 parked), the drive's pressure, the service
/// brakes (what they are asked for: 0 released, 1 retarding, 2 holding, 3 parked; the torque
/// they have reached as a fraction of theirs), how many loaded wheels spin and slide, the rear
/// axle's sideways speed, then the controller's signals.
const TARGET_COLUMNS: [&str; 10] = [
    "target_speed_m_s",
    "drive_speed_m_s",
    "target_articulation_deg",
    "table_tilt_deg",
    "drive_pressure_mpa",
    "brake_mode",
    "brake_torque_fraction",
    "wheels_spinning",
    "wheels_sliding",
    "sideslip_m_s",
];

/// Create the time series with the targets' and `controller`'s columns.
pub(super) fn create(
    path: &Path,
    controller: &(dyn Controller + Send),
) -> Result<TimeseriesWriter, RecordError> {
    let mut extra: Vec<String> = TARGET_COLUMNS.map(String::from).to_vec();
    extra.extend(controller.signal_names().into_iter().map(|n| sanitize(&n)));
    let names: Vec<&str> = extra.iter().map(String::as_str).collect();
    TimeseriesWriter::create(path, &names)
}

/// Log the step that ended at t + dt, if it ends a log period.
pub(super) fn tick(
    model: &Model<'_>,
    state: &mut State<'_>,
    t: f64,
    observer: &mut dyn RunObserver,
) -> Result<Flow, RunError> {
    if !state.done.is_multiple_of(model.clock.log_every) {
        return Ok(Flow::Continue(()));
    }
    let time_s = t + model.clock.dt;
    let sample = sense::take(&state.world, time_s);
    let outcome = state.metrics.step(&model.metrics, &sample);
    let drive = observe_actuators(model, state, &sample, time_s);
    let targets = state.targets;
    let count = |flags: &[bool; 6]| flags.iter().filter(|&&f| f).count() as f64;
    let brakes = &state.world.service_brakes;
    let mut extra = vec![
        targets.speed_m_s,
        state.world.drive.state().followed_m_s.unwrap_or(0.0),
        targets.articulation_rad.to_degrees(),
        targets.tilt_rad.to_degrees(),
        state.world.drive.state().pressure_pa * 1e-6,
        brake_mode_code(brakes.mode()),
        brakes.applied_fraction(),
        count(&drive.spinning),
        count(&drive.sliding),
        sample.sideslip_m_s,
    ];
    extra.extend(state.controller.signal_values());
    state.log.write(&outcome.metrics, &extra)?;
    state.clock.lap(Stage::Log);
    observer
        .on_log_tick(&LogTick::new(
            time_s,
            &sample,
            &outcome,
            &extra,
            &state.world,
        ))
        .map_err(RunError::Observer)?;
    state.clock.lap(Stage::Observer);
    if let Some(problem) = state.watchdog.check(&sample, &state.world.terrain) {
        state.failure = Some(RunFailure::Watchdog { time_s, problem });
        return Ok(Flow::Break(()));
    }
    let table_deg = model.scenario.ground_tilt_rad(time_s).to_degrees();
    let detected = state
        .manoeuvre
        .update(time_s, targets.tilt_rad, table_deg, &outcome.metrics);
    // A run ends a grace period after its rollover: what follows is the machine tumbling.
    let rolled = state
        .metrics
        .rollover()
        .is_some_and(|r| time_s >= r.time_s + model.scenario.rollover.grace_s - 1e-9);
    Ok(if rolled { Flow::Break(()) } else { detected })
}

/// The summary's actuator figures: cylinder lengths and reserve, the speed given up.
/// The brakes' mode as the time series writes it.
fn brake_mode_code(mode: crate::drive::BrakeMode) -> f64 {
    use crate::drive::BrakeMode;
    match mode {
        BrakeMode::Released => 0.0,
        BrakeMode::Retarding => 1.0,
        BrakeMode::Holding => 2.0,
        BrakeMode::Parked => 3.0,
    }
}

/// The cylinders' and the drive's part of the summary from this logged step; what the drive
/// did, returned for the time series.
fn observe_actuators(
    model: &Model<'_>,
    state: &mut State<'_>,
    sample: &crate::metrics::Sample,
    t: f64,
) -> crate::metrics::DriveObservation {
    let strokes = state.world.strokes_m();
    let lengths = sample.cylinders.map(|c| c.length_m);
    let turn_start = match &model.scenario.manoeuvre {
        crate::scenario::Manoeuvre::DriveTurn(d) => Some(d.turn_start_s),
        _ => None,
    };
    let steady = turn_start.is_none_or(|start| t < start);
    let shortfall = turn_start
        .filter(|&start| t >= start)
        .map(|_| model.scenario.target_speed_m_s(t) - sample.speed_m_s);
    state
        .metrics
        .summary_mut()
        .observe_actuators(&lengths, &strokes, steady, shortfall);
    let threshold = model.scenario.rollover.liftoff_threshold_n;
    let loaded = |i: usize| sample.tyres[i].load_n > threshold;
    let margin = |i: usize| crate::metrics::slip_margin_m_s(sample.tyres[i].ground_speed_m_s);
    // The slip in the sense the wheel moves over the ground (the sense it turns, standing
    // still): positive its tread runs ahead (spinning), negative it lags (sliding, a locked
    // wheel sliding backwards among them).
    let slip = |i: usize| {
        let t = &sample.tyres[i];
        let tread = t.slip_m_s + t.ground_speed_m_s;
        let sense = if t.ground_speed_m_s.abs() > 0.05 {
            t.ground_speed_m_s.signum()
        } else {
            tread.signum()
        };
        t.slip_m_s * sense
    };
    let (speed_settled, parked_manoeuvre) = match &model.scenario.manoeuvre {
        crate::scenario::Manoeuvre::DriveTurn(d) => (t >= d.cruise_from_s() + 1.0, false),
        crate::scenario::Manoeuvre::Park(_) => (false, true),
        _ => (false, false),
    };
    let world = &state.world;
    let drive = crate::metrics::DriveObservation {
        time_s: t,
        speed_m_s: sample.speed_m_s,
        sideslip_m_s: sample.sideslip_m_s,
        target_m_s: state.world.drive.state().followed_m_s,
        held_forward_s: state.world.service_brakes.held_forward_s(),
        spinning: std::array::from_fn(|i| loaded(i) && slip(i) > margin(i)),
        sliding: std::array::from_fn(|i| loaded(i) && slip(i) < -margin(i)),
        speed_settled,
        parked_manoeuvre,
        cm_m: sample.whole.cm_m.coords,
        wheel_torque_n_m: world.brake_torque_n_m() + world.wheel_torques_n_m.iter().sum::<f64>(),
    };
    state
        .metrics
        .summary_mut()
        .observe_drive(&drive, model.scenario.output.log_period_s);
    drive
}

/// Column names for controller signals: letters, digits and `_` only.
fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("ctrl_{s}")
}
