#![allow(clippy::unwrap_used)]

use super::*;
use crate::boundary::{CylinderCommand, CylinderId, LegKind, Side};

fn unlimited(kp: f64, ki: f64, kd: f64) -> PidGains {
    PidGains {
        kp,
        ki,
        kd,
        derivative_filter_s: 0.0,
        output_min: f64::NEG_INFINITY,
        output_max: f64::INFINITY,
        rate_limit_per_s: f64::INFINITY,
    }
}

/// First-order plant `tau dy/dt + y = K u`, advanced exactly over one step with `u` held.
struct Plant {
    tau: f64,
    gain: f64,
    y: f64,
}

impl Plant {
    fn step(&mut self, u: f64, dt: f64) {
        let a = (-dt / self.tau).exp();
        self.y = a * self.y + (1.0 - a) * self.gain * u;
    }
}

/// Runs the loop from rest and returns `(t, y)` samples.
fn closed_loop(pid: &mut Pid, plant: &mut Plant, r: f64, dt: f64, t_end: f64) -> Vec<(f64, f64)> {
    let steps = (t_end / dt).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let u = pid.update(r, plant.y, dt).output;
        plant.step(u, dt);
        out.push(((k + 1) as f64 * dt, plant.y));
    }
    out
}

#[test]
fn p_control_of_a_first_order_plant_matches_the_analytic_step_response() {
    // tau y' + y = K kp (r - y)  =>  y(t) = y_ss (1 - exp(-t / tau_cl)),
    // y_ss = K kp r / (1 + K kp) = 2*1.5/(1 + 3) = 0.75, tau_cl = tau / (1 + K kp) = 0.125 s.
    let (tau, k, kp, r) = (0.5, 2.0, 1.5, 1.0);
    let mut pid = Pid::new(unlimited(kp, 0.0, 0.0));
    let mut plant = Plant {
        tau,
        gain: k,
        y: 0.0,
    };
    let y_ss = k * kp * r / (1.0 + k * kp);
    let tau_cl = tau / (1.0 + k * kp);
    for (t, y) in closed_loop(&mut pid, &mut plant, r, 1e-4, 3.0) {
        let analytic = y_ss * (1.0 - (-t / tau_cl).exp());
        assert!((y - analytic).abs() < 1e-3, "t = {t}: {y} vs {analytic}");
    }
    // P control leaves the classic offset r - y_ss = r / (1 + K kp).
    assert!((plant.y - 0.75).abs() < 1e-6);
}

#[test]
fn pi_control_with_pole_zero_cancellation_is_first_order_without_offset() {
    // ki = kp / tau cancels the plant pole: C P = K kp / (tau s), so the closed loop is
    // 1 / (1 + s tau / (K kp)): y(t) = r (1 - exp(-t K kp / tau)), time constant 0.25 s here.
    let (tau, k, kp, r) = (0.5, 2.0, 1.0, 0.8);
    let mut pid = Pid::new(unlimited(kp, kp / tau, 0.0));
    let mut plant = Plant {
        tau,
        gain: k,
        y: 0.0,
    };
    for (t, y) in closed_loop(&mut pid, &mut plant, r, 1e-4, 4.0) {
        let analytic = r * (1.0 - (-t * k * kp / tau).exp());
        assert!((y - analytic).abs() < 2e-3, "t = {t}: {y} vs {analytic}");
    }
    assert!((plant.y - r).abs() < 1e-4);
}

#[test]
fn anti_windup_keeps_the_integral_bounded_while_saturated() {
    // A stuck plant (y = 0) and a setpoint that can never be reached: a plain integrator would
    // grow to ki * e * t = 1 * 2 * 20 = 40. Conditional integration refuses every step that
    // would take p + i past output_max = 1 with p = 0.2, so i stops just below 0.8 (within one
    // step of ki e dt = 0.02) and the output just below the limit.
    let gains = PidGains {
        output_min: -1.0,
        output_max: 1.0,
        ..unlimited(0.1, 1.0, 0.0)
    };
    let mut pid = Pid::new(gains);
    let dt = 0.01;
    for _ in 0..2000 {
        let step = pid.update(2.0, 0.0, dt);
        assert!(step.i <= 1.0, "integral wound up to {}", step.i);
    }
    let last = pid.update(2.0, 0.0, dt);
    assert!(last.i <= 0.8 && last.i > 0.78, "integral {}", last.i);
    assert!(last.output <= 1.0 && last.output > 0.98, "{last:?}");
    // When the error goes away the output leaves saturation at once instead of unwinding.
    let after = pid.update(0.0, 0.0, dt);
    assert!(!after.saturated && after.output < 0.85, "{after:?}");
}

#[test]
fn derivative_acts_on_the_measurement_through_its_filter() {
    let gains = PidGains {
        derivative_filter_s: 0.05,
        ..unlimited(0.0, 0.0, 2.0)
    };
    let mut pid = Pid::new(gains);
    let dt = 0.01;
    // A setpoint jump with a constant measurement: no derivative kick.
    assert_eq!(pid.update(0.0, 1.0, dt).d, 0.0);
    assert_eq!(pid.update(5.0, 1.0, dt).d, 0.0);
    // A measurement ramp y = 1 + 0.5 t: the backward-Euler filter settles exactly at
    // -kd dy/dt = -1; after one tick it has covered dt / (tf + dt) = 1/6 of the way.
    let mut y = 1.0;
    y += 0.5 * dt;
    let first = pid.update(5.0, y, dt).d;
    assert!((first - (-1.0 / 6.0)).abs() < 1e-9, "{first}");
    let mut d = first;
    for _ in 0..300 {
        y += 0.5 * dt;
        d = pid.update(5.0, y, dt).d;
    }
    assert!((d + 1.0).abs() < 1e-9, "{d}");
}

#[test]
fn output_and_rate_limits() {
    let gains = PidGains {
        output_min: -0.1,
        output_max: 0.1,
        rate_limit_per_s: 1.0,
        ..unlimited(1.0, 0.0, 0.0)
    };
    let mut pid = Pid::new(gains);
    let dt = 0.02;
    // The rate limit allows 0.02 per tick: 0.02, 0.04, ... up to the 0.1 output limit.
    for k in 1..=5 {
        let s = pid.update(1.0, 0.0, dt);
        assert!(
            (s.output - 0.02 * k as f64).abs() < 1e-12,
            "tick {k}: {}",
            s.output
        );
        assert!(s.saturated);
    }
    let s = pid.update(1.0, 0.0, dt);
    assert_eq!(s.output, 0.1);
    assert_eq!(s.raw, 1.0);
    // Back inside both limits: 0.09 is within 0.02 of the previous 0.1.
    let inside = pid.update(0.09, 0.0, dt);
    assert!(!inside.saturated && inside.output == 0.09, "{inside:?}");
    // A fall to 0 is rate-limited to 0.09 - 0.02.
    let falling = pid.update(0.0, 0.0, dt);
    assert!(
        falling.saturated && (falling.output - 0.07).abs() < 1e-15,
        "{falling:?}"
    );
}

#[test]
fn reset_restores_the_initial_state() {
    let mut pid = Pid::new(unlimited(1.0, 1.0, 1.0));
    let fresh = pid.clone();
    for k in 0..10 {
        pid.update(1.0, 0.1 * k as f64, 0.01);
    }
    assert_ne!(pid, fresh);
    pid.reset();
    assert_eq!(pid, fresh);
}

fn tilted(index: f64, uphill: Side) -> Observation {
    Observation {
        dt_s: 0.01,
        index_whole: index,
        index_front: index,
        index_rear: index,
        uphill_side: uphill,
        slope_rad: 30f64.to_radians(),
        cylinder_length_m: [0.6; NUM_CYLINDERS],
        cylinder_min_length_m: [0.55; NUM_CYLINDERS],
        cylinder_max_length_m: [0.65; NUM_CYLINDERS],
        ..Observation::default()
    }
}

fn rate(cmd: &Command, id: CylinderId) -> f64 {
    match cmd.cylinder(id) {
        CylinderCommand::Rate { m_s } => m_s,
        other => panic!("{id:?}: expected a rate, got {other:?}"),
    }
}

#[test]
fn static_tilt_below_target_with_uphill_left_extends_the_right_cylinders() {
    // Index 0.2 below the 0.5 target, uphill on the left: e = 0.3 > 0, so the downhill (right)
    // side must rise: right cylinders extend, left ones retract, by the same rate.
    let mut c = PidController::new(PidConfig::default());
    let cmd = c.update(&tilted(0.2, Side::Left));
    for g in [LegKind::Rear, LegKind::Front] {
        let right = rate(&cmd, CylinderId::new(g, Side::Right));
        let left = rate(&cmd, CylinderId::new(g, Side::Left));
        assert!(right > 0.0, "{g:?} right: {right}");
        assert_eq!(left, -right);
    }
    // The bogies follow their front legs (which have not moved yet): each holds its swing.
    for side in [Side::Left, Side::Right] {
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Bogie, side)),
            CylinderCommand::Swing { target_rad: 0.0 }
        );
    }
    // First tick: P + one integral step, limited by the rate limit 1.0/s * 0.01 s = 0.01 m/s.
    assert_eq!(
        rate(&cmd, CylinderId::new(LegKind::Rear, Side::Right)),
        0.01
    );
    // The mirror case: uphill on the right raises the left side.
    let mut c = PidController::new(PidConfig::default());
    let cmd = c.update(&tilted(0.2, Side::Right));
    assert!(rate(&cmd, CylinderId::new(LegKind::Front, Side::Left)) > 0.0);
    assert!(rate(&cmd, CylinderId::new(LegKind::Front, Side::Right)) < 0.0);
}

#[test]
fn roll_error_leaning_downhill_raises_the_downhill_side() {
    let config = PidConfig {
        measurement: RegulatedSignal::RollRear,
        target: 0.0,
        groups: vec![LegKind::Rear],
        rate_limit_per_s: f64::INFINITY,
        ..PidConfig::default()
    };
    let mut c = PidController::new(config);
    let mut obs = tilted(0.5, Side::Left);
    obs.rear.roll_rad = 0.1; // left up: leaning toward the downhill right
    let cmd = c.update(&obs);
    assert!(rate(&cmd, CylinderId::new(LegKind::Rear, Side::Right)) > 0.0);
    assert_eq!(
        cmd.cylinder(CylinderId::new(LegKind::Front, Side::Right)),
        CylinderCommand::Hold
    );
    assert!((c.last_step().error - 0.1).abs() < 1e-15);
}

#[test]
fn length_mode_offsets_from_the_lengths_at_the_first_update() {
    let config = PidConfig {
        output: OutputMode::LengthM,
        kp: 0.1,
        ki: 0.0,
        kd: 0.0,
        output_min: -0.02,
        output_max: 0.02,
        rate_limit_per_s: f64::INFINITY,
        groups: vec![LegKind::Front],
        ..PidConfig::default()
    };
    let mut c = PidController::new(config);
    let mut obs = tilted(0.4, Side::Left); // e = 0.1 -> u = 0.01 m
    let cmd = c.update(&obs);
    let target = |cmd: &Command, id| match cmd.cylinder(id) {
        CylinderCommand::Length { target_m } => target_m,
        other => panic!("{other:?}"),
    };
    assert!((target(&cmd, CylinderId::new(LegKind::Front, Side::Right)) - 0.61).abs() < 1e-12);
    assert!((target(&cmd, CylinderId::new(LegKind::Front, Side::Left)) - 0.59).abs() < 1e-12);
    // The neutral stays where it was captured, even as the cylinders move.
    obs.cylinder_length_m = [0.62; NUM_CYLINDERS];
    let cmd = c.update(&obs);
    assert!((target(&cmd, CylinderId::new(LegKind::Front, Side::Right)) - 0.61).abs() < 1e-12);
    c.reset();
    let cmd = c.update(&obs);
    assert!((target(&cmd, CylinderId::new(LegKind::Front, Side::Right)) - 0.63).abs() < 1e-12);
}

#[test]
fn signals_expose_the_raw_output_and_saturation() {
    let mut c = PidController::new(PidConfig::default());
    c.update(&tilted(-0.5, Side::Left)); // a large error: rate-limited on the first tick
    let names = c.signal_names();
    let values = c.signal_values();
    assert_eq!(names.len(), values.len());
    let get = |n: &str| values[names.iter().position(|x| x == n).unwrap()];
    assert_eq!(get("pid.saturated"), 1.0);
    assert!(get("pid.u_raw") > get("pid.u"));
    assert_eq!(get("pid.u"), 0.01);
}
