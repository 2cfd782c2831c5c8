//! PID: a signal-level core ([`Pid`]) and the anti-rollover controller built on it
//! ([`PidController`]).
//!
//! The core computes `u = P + I + D` on `e = r - y`:
//! - `P = kp e`;
//! - `I` integrates `ki e dt`, but not while the output is saturated and `e` would push it
//!   further (conditional integration), and it never leaves the output limits: the integral
//!   stays bounded however long the saturation lasts;
//! - `D` acts on the measurement, not the error (a setpoint change gives no kick), through a
//!   first-order filter `tf dD/dt + D = -kd dy/dt` (backward Euler), zero on the first tick;
//! - the output is clipped to `[output_min, output_max]`, then its change per tick to
//!   `rate_limit_per_s * dt`.

use crate::Controller;
use crate::boundary::{Command, LegKind, NUM_CYLINDERS, Observation};
use crate::signal::RegulatedSignal;
use serde::{Deserialize, Serialize};

/// Immutable PID parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Time constant of the derivative filter; 0 differentiates without filtering.
    pub derivative_filter_s: f64,
    pub output_min: f64,
    pub output_max: f64,
    /// Largest change of the output per second; `f64::INFINITY` for none.
    pub rate_limit_per_s: f64,
}

/// The PID's memory; [`Pid::reset`] restores the default.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidState {
    pub integral: f64,
    pub derivative: f64,
    pub previous_measurement: Option<f64>,
    pub previous_output: f64,
}

/// The parts of one update, for logging.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidStep {
    pub error: f64,
    pub p: f64,
    pub i: f64,
    pub d: f64,
    /// `P + I + D` before the limits.
    pub raw: f64,
    pub output: f64,
    /// The output or rate limit changed the output this tick.
    pub saturated: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    gains: PidGains,
    state: PidState,
}

impl Pid {
    pub fn new(gains: PidGains) -> Self {
        Pid {
            gains,
            state: PidState::default(),
        }
    }

    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    pub fn state(&self) -> &PidState {
        &self.state
    }

    pub fn reset(&mut self) {
        self.state = PidState::default();
    }

    /// One update with setpoint `r`, measurement `y` and time step `dt` (s). A `dt` that is not
    /// positive skips integration, differentiation and the rate limit for this call.
    pub fn update(&mut self, r: f64, y: f64, dt: f64) -> PidStep {
        let g = self.gains;
        let dt = if dt.is_finite() && dt > 0.0 { dt } else { 0.0 };
        let error = r - y;
        let p = g.kp * error;
        let d = self.derivative(y, dt);
        let limits = (g.output_min, g.output_max);
        let bounded = |i: f64| i.clamp(limits.0.min(0.0), limits.1.max(0.0));
        let mut i = bounded(self.state.integral + g.ki * error * dt);
        let mut raw = p + i + d;
        let mut output = self.limit(raw, dt);
        if output != raw && (raw - output) * error > 0.0 {
            // Saturated and the error pushes further: hold the integral (anti-windup).
            i = self.state.integral;
            raw = p + i + d;
            output = self.limit(raw, dt);
        }
        self.state.integral = i;
        self.state.previous_measurement = Some(y);
        self.state.previous_output = output;
        PidStep {
            error,
            p,
            i,
            d,
            raw,
            output,
            saturated: output != raw,
        }
    }

    fn derivative(&mut self, y: f64, dt: f64) -> f64 {
        let tf = self.gains.derivative_filter_s;
        if let Some(prev) = self.state.previous_measurement
            && tf + dt > 0.0
        {
            self.state.derivative =
                (tf * self.state.derivative - self.gains.kd * (y - prev)) / (tf + dt);
        }
        self.state.derivative
    }

    fn limit(&self, raw: f64, dt: f64) -> f64 {
        let g = &self.gains;
        let clipped = raw.clamp(g.output_min, g.output_max);
        if dt == 0.0 || g.rate_limit_per_s.is_infinite() {
            return clipped;
        }
        let step = g.rate_limit_per_s * dt;
        let prev = self.state.previous_output;
        clipped.clamp(prev - step, prev + step)
    }
}

/// What the PID output means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputMode {
    /// A differential cylinder rate in m/s.
    #[default]
    RateMS,
    /// A differential length offset in m about the lengths at the first update after a reset.
    LengthM,
}

/// Configuration of the PID anti-rollover controller (`[controller] type = "pid"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidConfig {
    pub measurement: RegulatedSignal,
    /// Setpoint: an index (dimensionless) or a downhill lean (rad), per `measurement`.
    pub target: f64,
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub derivative_filter_s: f64,
    /// Output limits, in the output's unit (m/s for `rate_m_s`, m for `length_m`).
    pub output_min: f64,
    pub output_max: f64,
    /// Largest change of the output per second (`inf` for none).
    pub rate_limit_per_s: f64,
    pub output: OutputMode,
    /// The cylinder pairs the output drives.
    pub groups: Vec<LegKind>,
    /// Keep each bogie at its attitude to the front frame while the front legs move
    /// ([`Command::level_bogies`]); the bogie group cannot then be driven as well.
    pub level_bogies: bool,
}

impl Default for PidConfig {
    /// Starting points, not tuned values: a target index of 0.5, a proportional rate of 0.2 m/s
    /// per unit of index error with a little integral and derivative action, limited to the
    /// cylinders' free extension speed (about 0.1 m/s at 30 L/min).
    fn default() -> Self {
        PidConfig {
            measurement: RegulatedSignal::IndexWhole,
            target: 0.5,
            kp: 0.2,
            ki: 0.05,
            kd: 0.01,
            derivative_filter_s: 0.02,
            output_min: -0.1,
            output_max: 0.1,
            rate_limit_per_s: 1.0,
            output: OutputMode::RateMS,
            // The legs that raise or lower a side; the bogies follow their front legs.
            groups: vec![LegKind::Rear, LegKind::Front],
            level_bogies: true,
        }
    }
}

impl PidConfig {
    pub fn gains(&self) -> PidGains {
        PidGains {
            kp: self.kp,
            ki: self.ki,
            kd: self.kd,
            derivative_filter_s: self.derivative_filter_s,
            output_min: self.output_min,
            output_max: self.output_max,
            rate_limit_per_s: self.rate_limit_per_s,
        }
    }
}

/// PID on the stability index (or the downhill lean), output as a differential cylinder
/// command: positive output raises the downhill side.
#[derive(Debug, Clone)]
pub struct PidController {
    config: PidConfig,
    pid: Pid,
    last: PidStep,
    /// Lengths at the first update after a reset: the neutral of `length_m` output.
    neutral_m: Option<[f64; NUM_CYLINDERS]>,
    /// Swings at the first update after a reset: the bogies' levelled attitude.
    neutral_swing_rad: Option<[f64; NUM_CYLINDERS]>,
}

impl PidController {
    /// Builds the controller; check the configuration first with
    /// [`crate::ControllerConfig::validate`] (or use [`crate::ControllerConfig::build`]).
    pub fn new(config: PidConfig) -> Self {
        PidController {
            pid: Pid::new(config.gains()),
            config,
            last: PidStep::default(),
            neutral_m: None,
            neutral_swing_rad: None,
        }
    }

    pub fn config(&self) -> &PidConfig {
        &self.config
    }

    pub fn last_step(&self) -> &PidStep {
        &self.last
    }
}

impl Controller for PidController {
    fn update(&mut self, obs: &Observation) -> Command {
        let (r, y) = self.config.measurement.oriented(self.config.target, obs);
        let mut cmd = Command::hold();
        let neutral_swing = *self.neutral_swing_rad.get_or_insert(obs.leg_swing_rad);
        if self.config.level_bogies {
            cmd.level_bogies(obs, &neutral_swing);
        }
        if !y.is_finite() {
            // Nothing sensible to regulate on; hold rather than poison the state.
            return cmd;
        }
        self.last = self.pid.update(r, y, obs.dt_s);
        let u = self.last.output;
        match self.config.output {
            OutputMode::RateMS => {
                cmd.set_differential_rate(&self.config.groups, obs.uphill_side, u)
            }
            OutputMode::LengthM => {
                let neutral = *self.neutral_m.get_or_insert(obs.cylinder_length_m);
                cmd.set_differential_length(&self.config.groups, obs, &neutral, u);
            }
        }
        cmd
    }

    fn reset(&mut self) {
        self.pid.reset();
        self.last = PidStep::default();
        self.neutral_m = None;
        self.neutral_swing_rad = None;
    }

    fn name(&self) -> &str {
        "pid"
    }

    fn signal_names(&self) -> Vec<String> {
        ["error", "p", "i", "d", "u_raw", "u", "saturated"]
            .iter()
            .map(|n| format!("pid.{n}"))
            .collect()
    }

    fn signal_values(&self) -> Vec<f64> {
        let s = &self.last;
        let saturated = if s.saturated { 1.0 } else { 0.0 };
        vec![s.error, s.p, s.i, s.d, s.raw, s.output, saturated]
    }
}

#[cfg(test)]
mod tests;
