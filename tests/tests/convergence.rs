//! Time-step convergence of the default settings: the validation and reference answers at the
//! default step and at half of it (the substeps and PGS sweeps per step kept) agree within the
//! criterion the defaults were chosen by (docs/performance.md): times within 1 % or one log
//! period, indices within 0.01, tilt angles within 0.1°, lift-off speeds within 1 %.
//!
//! Index minima are compared only on runs that stay upright: a rolled-over run's least index
//! is taken while the machine is already falling, and how far below zero it gets before the
//! roll limit is reached is not a converged quantity (its time is).

use chassis_tests::{run, scenario, scratch};
use sim::metrics::Summary;

/// The scenario at its step and at half of it.
fn at_dt_and_half(path: &str, name: &str) -> (Summary, Summary) {
    let base = scenario(path, &[]);
    let half = scenario(path, &[format!("timing.dt_s={}", base.timing.dt_s / 2.0)]);
    let chassis = sim::run::load_chassis(base.chassis.as_deref()).expect("the scenario's chassis");
    let a = run(
        &base,
        &chassis,
        &scratch(&format!("chassis_converge_{name}_dt")),
    );
    let b = run(
        &half,
        &chassis,
        &scratch(&format!("chassis_converge_{name}_half")),
    );
    assert_eq!(a.status, sim::metrics::Status::Completed, "{path}");
    assert_eq!(b.status, sim::metrics::Status::Completed, "{path}");
    (a, b)
}

fn close(what: &str, a: Option<f64>, b: Option<f64>, tol: f64) {
    let (a, b) = (
        a.unwrap_or_else(|| panic!("{what}: none at dt")),
        b.unwrap_or_else(|| panic!("{what}: none at dt/2")),
    );
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} at dt, {b} at dt/2 (tolerance {tol})"
    );
}

fn relative(what: &str, a: Option<f64>, b: Option<f64>, fraction: f64) {
    let tol = fraction * b.unwrap_or(0.0).abs();
    close(what, a, b, tol);
}

#[test]
fn the_straight_tilt_table_converges() {
    let (a, b) = at_dt_and_half("scenarios/validation/tilt_table_straight.toml", "tilt");
    close("tilt_tip_deg", a.tilt_tip_deg, b.tilt_tip_deg, 0.1);
    close(
        "tilt_liftoff_deg",
        a.tilt_liftoff_deg,
        b.tilt_liftoff_deg,
        0.1,
    );
}

#[test]
fn the_steady_circle_converges() {
    let (a, b) = at_dt_and_half("scenarios/validation/steady_circle.toml", "circle");
    relative(
        "circle_liftoff_speed_m_s",
        a.circle_liftoff_speed_m_s,
        b.circle_liftoff_speed_m_s,
        0.01,
    );
}

#[test]
fn the_parked_indices_converge() {
    let (a, b) = at_dt_and_half("scenarios/validation/park_30deg.toml", "park");
    assert!(!a.rollover && !b.rollover);
    close("min_index", a.min_index, b.min_index, 0.01);
    close(
        "min_index_front",
        a.min_index_front,
        b.min_index_front,
        0.01,
    );
    close("min_index_rear", a.min_index_rear, b.min_index_rear, 0.01);
    close(
        "min_index_polygon",
        a.min_index_polygon,
        b.min_index_polygon,
        0.01,
    );
}

#[test]
fn the_reference_rollover_time_converges() {
    let path = "scenarios/paper/drive_turn_30deg_9ms.toml";
    let (a, b) = at_dt_and_half(path, "reference");
    assert!(a.rollover && b.rollover);
    let log_period = scenario(path, &[]).output.log_period_s;
    let t = b.rollover_time_s.unwrap_or(0.0);
    close(
        "rollover_time_s",
        a.rollover_time_s,
        b.rollover_time_s,
        (0.01 * t).max(log_period),
    );
}
