//! The fuzzy anti-rollover controller: forms the rule base's inputs from the observation,
//! evaluates it, and turns its outputs into differential cylinder rates (and, optionally, a
//! speed limit).

use crate::Controller;
use crate::boundary::{Command, LegKind, Observation};
use crate::error::{ControllerError, Problem};
use crate::fuzzy::Fis;
use crate::signal::RegulatedSignal;
use chassis_model::Checks;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A signal that can feed a rule-base input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FuzzySignal {
    /// `e`, oriented as for the PID: positive when less stable than wanted.
    Error,
    /// `ec = de/dt` (per second), optionally low-pass filtered; 0 on the first tick.
    ErrorRate,
    /// The raw measured value (an index, or a downhill lean in rad): Table 2's stability level.
    Measurement,
    /// Forward speed in m/s.
    SpeedMS,
}

/// One rule-base input: a signal times a scale factor (`ke`, `kec`) onto the input's universe.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyInput {
    pub signal: FuzzySignal,
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

/// Where a rule-base output goes: the cylinders or the speed limit (the output's `drive` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FuzzyOutputTarget {
    /// A differential rate `gain_m_s * output` on `groups` (positive raises the downhill side).
    #[default]
    Cylinders,
    /// A speed adjustment `gain_m_s * output`: when negative, the speed limit becomes the
    /// present speed plus the adjustment (never below 0); otherwise no limit.
    SpeedLimit,
}

/// One rule-base output, by name, and what it drives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzyOutput {
    pub output: String,
    #[serde(default)]
    pub drive: FuzzyOutputTarget,
    /// For `drive = "cylinders"`; the rear and front legs when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub groups: Option<Vec<LegKind>>,
    pub gain_m_s: f64,
}

impl FuzzyOutput {
    pub fn groups(&self) -> Vec<LegKind> {
        self.groups
            .clone()
            .unwrap_or_else(|| vec![LegKind::Rear, LegKind::Front])
    }
}

/// Configuration of the fuzzy controller (`[controller] type = "fuzzy"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyConfig {
    /// The rule base (`.toml` or `.fis`), relative to the scenario file's folder.
    pub rule_base: PathBuf,
    pub measurement: RegulatedSignal,
    pub target: f64,
    /// One entry per rule-base input, in the rule base's input order.
    pub inputs: Vec<FuzzyInput>,
    pub outputs: Vec<FuzzyOutput>,
    /// Time constant of the low-pass filter on `ec`; 0 for none.
    pub rate_filter_s: f64,
    /// Keep each bogie at its attitude to the front frame while the front legs move
    /// ([`Command::level_bogies`]); no output may then drive the bogie group.
    pub level_bogies: bool,
}

impl Default for FuzzyConfig {
    /// Shaped for `assets/fuzzy/anti_rollover_e_ec.toml`: an index error of 0.5 fills the
    /// [-3, 3] universe (ke = 6), so does an error rate of 5 /s (kec = 0.6); u = 3 asks for
    /// 0.1 m/s, the cylinders' free extension speed. Starting points, not tuned values.
    fn default() -> Self {
        FuzzyConfig {
            rule_base: PathBuf::new(),
            measurement: RegulatedSignal::IndexWhole,
            target: 0.5,
            inputs: vec![
                FuzzyInput {
                    signal: FuzzySignal::Error,
                    scale: 6.0,
                },
                FuzzyInput {
                    signal: FuzzySignal::ErrorRate,
                    scale: 0.6,
                },
            ],
            outputs: vec![FuzzyOutput {
                output: "u".to_string(),
                drive: FuzzyOutputTarget::Cylinders,
                groups: None,
                gain_m_s: 0.1 / 3.0,
            }],
            rate_filter_s: 0.02,
            level_bogies: true,
        }
    }
}

impl FuzzyConfig {
    /// The checks that need no rule base; keys are prefixed with `prefix`.
    pub(crate) fn problems(&self, prefix: &str) -> Vec<Problem> {
        let mut c = Checks::under(prefix);
        if self.rule_base.as_os_str().is_empty() {
            c.fail("rule_base", "a rule-base file is required");
        }
        if !self.target.is_finite() {
            c.fail("target", format!("must be finite, got {}", self.target));
        }
        if !(self.rate_filter_s.is_finite() && self.rate_filter_s >= 0.0) {
            c.fail(
                "rate_filter_s",
                format!("must be >= 0, got {}", self.rate_filter_s),
            );
        }
        self.check_inputs(&mut c);
        self.check_outputs(&mut c);
        c.into_problems()
    }

    fn check_inputs(&self, c: &mut Checks) {
        if self.inputs.is_empty() {
            c.fail("inputs", "at least one input is needed");
        }
        for (i, input) in self.inputs.iter().enumerate() {
            if !(input.scale.is_finite() && input.scale != 0.0) {
                c.fail(
                    &format!("inputs[{i}].scale"),
                    format!("must be finite and non-zero, got {}", input.scale),
                );
            }
        }
    }

    /// Each output's gain and target; every cylinder group driven once at most, and the speed
    /// limit by one output at most.
    fn check_outputs(&self, c: &mut Checks) {
        if self.outputs.is_empty() {
            c.fail("outputs", "at least one output is needed");
        }
        let mut driven: Vec<LegKind> = Vec::new();
        let mut speed_outputs = 0;
        for (i, o) in self.outputs.iter().enumerate() {
            let key = format!("outputs[{i}]");
            if !o.gain_m_s.is_finite() {
                c.fail(
                    &format!("{key}.gain_m_s"),
                    format!("must be finite, got {}", o.gain_m_s),
                );
            }
            match o.drive {
                FuzzyOutputTarget::SpeedLimit => {
                    speed_outputs += 1;
                    if o.groups.is_some() {
                        c.fail(
                            &format!("{key}.groups"),
                            "a speed_limit output drives no cylinders",
                        );
                    }
                }
                FuzzyOutputTarget::Cylinders => {
                    self.check_groups(c, &format!("{key}.groups"), &o.groups(), &mut driven);
                }
            }
        }
        if speed_outputs > 1 {
            c.fail("outputs", "more than one output drives the speed limit");
        }
    }

    /// One output's cylinder groups at `key`, none already in `driven` (which they join).
    fn check_groups(
        &self,
        c: &mut Checks,
        key: &str,
        groups: &[LegKind],
        driven: &mut Vec<LegKind>,
    ) {
        if groups.is_empty() {
            c.fail(key, "no cylinder group to drive");
        }
        for &g in groups {
            if driven.contains(&g) {
                c.fail(
                    key,
                    format!(
                        "the {g:?} cylinders are already driven by another output or listed twice"
                    ),
                );
            }
            if g == LegKind::Bogie && self.level_bogies {
                c.fail(
                    key,
                    "the bogie cylinders are levelled (level_bogies = true): drive them or level \
                     them, not both",
                );
            }
            driven.push(g);
        }
    }
}

/// The fuzzy controller's memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct FuzzyState {
    previous_error: Option<f64>,
    error_rate: f64,
    /// Swings at the first update after a reset: the bogies' levelled attitude.
    neutral_swing_rad: Option<[f64; crate::boundary::NUM_CYLINDERS]>,
}

/// Mamdani fuzzy control of the cylinders from a rule base.
#[derive(Debug, Clone)]
pub struct FuzzyController {
    config: FuzzyConfig,
    fis: Fis,
    /// For each configured output, the index of the rule-base output.
    output_index: Vec<usize>,
    state: FuzzyState,
    last_inputs: Vec<f64>,
    last_outputs: Vec<f64>,
}

impl FuzzyController {
    /// Pairs a configuration with a loaded rule base, checking that they fit together.
    pub fn new(config: FuzzyConfig, fis: Fis) -> Result<Self, ControllerError> {
        let problems = config.problems("controller");
        if !problems.is_empty() {
            return Err(ControllerError::Invalid(problems));
        }
        let output_index = match_to_rule_base(&config, &fis)?;
        Ok(FuzzyController {
            last_inputs: vec![f64::NAN; fis.inputs().len()],
            last_outputs: vec![f64::NAN; fis.outputs().len()],
            config,
            fis,
            output_index,
            state: FuzzyState::default(),
        })
    }

    pub fn fis(&self) -> &Fis {
        &self.fis
    }

    pub fn config(&self) -> &FuzzyConfig {
        &self.config
    }

    fn error_and_rate(&mut self, obs: &Observation) -> (f64, f64) {
        let (r, y) = self.config.measurement.oriented(self.config.target, obs);
        let e = r - y;
        // A sensor glitch (a non-finite index) must not poison the rate filter for the rest of
        // the run: hold the last good values instead.
        if !e.is_finite() {
            return (
                self.state.previous_error.unwrap_or(0.0),
                self.state.error_rate,
            );
        }
        let dt = obs.dt_s;
        if let Some(prev) = self.state.previous_error
            && dt > 0.0
        {
            let raw = (e - prev) / dt;
            let tf = self.config.rate_filter_s;
            self.state.error_rate += dt / (tf + dt) * (raw - self.state.error_rate);
        }
        self.state.previous_error = Some(e);
        (e, self.state.error_rate)
    }

    fn command(&mut self, obs: &Observation, outputs: &[f64]) -> Command {
        let mut cmd = Command::hold();
        let neutral_swing = *self
            .state
            .neutral_swing_rad
            .get_or_insert(obs.leg_swing_rad);
        if self.config.level_bogies {
            cmd.level_bogies(obs, &neutral_swing);
        }
        for (o, &m) in self.config.outputs.iter().zip(&self.output_index) {
            let value = o.gain_m_s * outputs[m];
            match o.drive {
                FuzzyOutputTarget::Cylinders => {
                    cmd.set_differential_rate(&o.groups(), obs.uphill_side, value)
                }
                FuzzyOutputTarget::SpeedLimit => {
                    cmd.speed_limit_m_s = (value < 0.0).then(|| (obs.speed_m_s + value).max(0.0));
                }
            }
        }
        cmd
    }
}

fn match_to_rule_base(config: &FuzzyConfig, fis: &Fis) -> Result<Vec<usize>, ControllerError> {
    let mut c = Checks::under("controller");
    if config.inputs.len() != fis.inputs().len() {
        c.fail(
            "inputs",
            format!(
                "{} inputs configured, but the rule base `{}` has {}",
                config.inputs.len(),
                fis.name(),
                fis.inputs().len()
            ),
        );
    }
    let mut index = Vec::new();
    for (i, o) in config.outputs.iter().enumerate() {
        match fis.output_index(&o.output) {
            Some(m) => index.push(m),
            None => {
                let names: Vec<&str> = fis.outputs().iter().map(|v| v.name.as_str()).collect();
                c.fail(
                    &format!("outputs[{i}].output"),
                    format!(
                        "the rule base `{}` has no output `{}` (it has {})",
                        fis.name(),
                        o.output,
                        names.join(", ")
                    ),
                );
            }
        }
    }
    c.into_result()
        .map(|()| index)
        .map_err(ControllerError::Invalid)
}

impl Controller for FuzzyController {
    fn update(&mut self, obs: &Observation) -> Command {
        let (e, ec) = self.error_and_rate(obs);
        let measured = self.config.measurement.value(obs);
        let inputs: Vec<f64> = self
            .config
            .inputs
            .iter()
            .map(|input| {
                input.scale
                    * match input.signal {
                        FuzzySignal::Error => e,
                        FuzzySignal::ErrorRate => ec,
                        FuzzySignal::Measurement => measured,
                        FuzzySignal::SpeedMS => obs.speed_m_s,
                    }
            })
            .collect();
        self.last_inputs.clone_from(&inputs);
        match self.fis.eval(&inputs) {
            Ok(outputs) => {
                let cmd = self.command(obs, &outputs);
                self.last_outputs = outputs;
                cmd
            }
            // Only a non-finite observation gets here (the input count is checked when the
            // controller is built): hold rather than act on it.
            Err(_) => {
                self.last_outputs.fill(f64::NAN);
                Command::hold()
            }
        }
    }

    fn reset(&mut self) {
        self.state = FuzzyState::default();
        self.last_inputs.fill(f64::NAN);
        self.last_outputs.fill(f64::NAN);
    }

    fn name(&self) -> &str {
        "fuzzy"
    }

    /// `fuzzy.in.<input>` for each rule-base input (after scaling), `fuzzy.out.<output>` for
    /// each rule-base output (before the gains).
    fn signal_names(&self) -> Vec<String> {
        let ins = self
            .fis
            .inputs()
            .iter()
            .map(|v| format!("fuzzy.in.{}", v.name));
        let outs = self
            .fis
            .outputs()
            .iter()
            .map(|v| format!("fuzzy.out.{}", v.name));
        ins.chain(outs).collect()
    }

    fn signal_values(&self) -> Vec<f64> {
        self.last_inputs
            .iter()
            .chain(&self.last_outputs)
            .copied()
            .collect()
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::boundary::{CylinderCommand, CylinderId, LegKind, Side};

    fn asset(name: &str) -> Fis {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/fuzzy")
            .join(name);
        Fis::load(path).unwrap()
    }

    fn observation(index: f64, uphill: Side) -> Observation {
        Observation {
            dt_s: 0.01,
            speed_m_s: 9.0,
            index_whole: index,
            index_front: index,
            index_rear: index,
            uphill_side: uphill,
            ..Observation::default()
        }
    }

    fn rate(cmd: &Command, id: CylinderId) -> f64 {
        match cmd.cylinder(id) {
            CylinderCommand::Rate { m_s } => m_s,
            other => panic!("{id:?}: {other:?}"),
        }
    }

    fn e_ec_controller() -> FuzzyController {
        let config = FuzzyConfig {
            rule_base: "anti_rollover_e_ec.toml".into(),
            ..FuzzyConfig::default()
        };
        FuzzyController::new(config, asset("anti_rollover_e_ec.toml")).unwrap()
    }

    #[test]
    fn e_ec_controller_raises_the_downhill_side_when_below_target() {
        let mut c = e_ec_controller();
        // Index 0.2, target 0.5: e = 0.3, ke e = 1.8 (between PS and PM), ec = 0 on the first
        // tick. The table's ZO column gives PS/PM: u > 0, so the downhill (right) side rises.
        let cmd = c.update(&observation(0.2, Side::Left));
        assert!(rate(&cmd, CylinderId::new(LegKind::Rear, Side::Right)) > 0.0);
        assert_eq!(
            rate(&cmd, CylinderId::new(LegKind::Rear, Side::Left)),
            -rate(&cmd, CylinderId::new(LegKind::Rear, Side::Right))
        );
        // The bogies are levelled, not driven: with the front legs where they were at the
        // first tick, each keeps its swing.
        assert_eq!(
            cmd.cylinder(CylinderId::new(LegKind::Bogie, Side::Right)),
            CylinderCommand::Swing { target_rad: 0.0 }
        );
        // The command is gain * the rule base's own output for the same inputs.
        let u = c.fis().eval(&[1.8, 0.0]).unwrap()[0];
        assert!(
            (rate(&cmd, CylinderId::new(LegKind::Front, Side::Right)) - u * 0.1 / 3.0).abs()
                < 1e-15
        );
        assert_eq!(c.signal_values()[..2], [6.0 * 0.3, 0.0]);
    }

    #[test]
    fn on_target_and_steady_the_e_ec_controller_is_silent() {
        let mut c = e_ec_controller();
        let cmd = c.update(&observation(0.5, Side::Right));
        // e = ec = 0: ZO/ZO -> ZO, symmetric about 0.
        assert!(rate(&cmd, CylinderId::new(LegKind::Front, Side::Left)).abs() < 1e-12);
    }

    #[test]
    fn error_rate_is_the_filtered_derivative_and_reset_clears_it() {
        let mut c = e_ec_controller();
        c.update(&observation(0.5, Side::Left));
        c.update(&observation(0.49, Side::Left));
        // e went 0 -> 0.01 in 0.01 s: raw rate 1 /s, filtered by dt/(tf+dt) = 1/3.
        let ec = c.state.error_rate;
        assert!((ec - 1.0 / 3.0).abs() < 1e-9, "{ec}");
        c.reset();
        assert_eq!(c.state, FuzzyState::default());
    }

    /// Regression: one infinite index (a tilt axis the force runs along) made the error rate
    /// NaN for the rest of a run, and the controller then commanded nothing.
    #[test]
    fn a_non_finite_index_does_not_poison_the_error_rate() {
        let mut c = e_ec_controller();
        c.update(&observation(0.5, Side::Left));
        c.update(&observation(f64::INFINITY, Side::Left));
        c.update(&observation(0.49, Side::Left));
        assert!(c.state.error_rate.is_finite());
        assert!(c.state.previous_error.is_some_and(f64::is_finite));
    }

    #[test]
    fn driving_the_bogies_while_levelling_them_is_refused() {
        let config = FuzzyConfig {
            rule_base: "anti_rollover_e_ec.toml".into(),
            outputs: vec![FuzzyOutput {
                output: "u".into(),
                drive: FuzzyOutputTarget::Cylinders,
                groups: Some(vec![LegKind::Rear, LegKind::Bogie]),
                gain_m_s: 0.1,
            }],
            ..FuzzyConfig::default()
        };
        let problems = config.problems("controller");
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(problems[0].key, "controller.outputs[0].groups");
        assert!(problems[0].message.contains("level_bogies"));
    }

    #[test]
    fn table2_controller_drives_groups_and_the_speed_limit() {
        let config = FuzzyConfig {
            rule_base: "table2_stability_level.toml".into(),
            // SECOND drives the bogies itself.
            level_bogies: false,
            inputs: vec![FuzzyInput {
                signal: FuzzySignal::Measurement,
                scale: 1.0,
            }],
            outputs: vec![
                FuzzyOutput {
                    output: "FIRST".into(),
                    drive: FuzzyOutputTarget::Cylinders,
                    groups: Some(vec![LegKind::Front]),
                    gain_m_s: 0.1,
                },
                FuzzyOutput {
                    output: "SECOND".into(),
                    drive: FuzzyOutputTarget::Cylinders,
                    groups: Some(vec![LegKind::Bogie]),
                    gain_m_s: 0.1,
                },
                FuzzyOutput {
                    output: "END".into(),
                    drive: FuzzyOutputTarget::Cylinders,
                    groups: Some(vec![LegKind::Rear]),
                    gain_m_s: 0.1,
                },
                FuzzyOutput {
                    output: "SPEED".into(),
                    drive: FuzzyOutputTarget::SpeedLimit,
                    groups: None,
                    gain_m_s: 2.0,
                },
            ],
            ..FuzzyConfig::default()
        };
        let mut c = FuzzyController::new(config, asset("table2_stability_level.toml")).unwrap();
        // Index -0.2 is level L1 only: FIRST PS, SECOND PS, END PB (extend downhill), SPEED M.
        let cmd = c.update(&observation(-0.2, Side::Left));
        let y = c.fis().eval(&[-0.2]).unwrap();
        assert!(y[1] > 0.0 && y[2] > 0.0 && y[3] > y[2]);
        assert!(
            (rate(&cmd, CylinderId::new(LegKind::Rear, Side::Right)) - 0.1 * y[3]).abs() < 1e-15
        );
        assert!(
            (rate(&cmd, CylinderId::new(LegKind::Bogie, Side::Right)) - 0.1 * y[2]).abs() < 1e-15
        );
        // SPEED is M, symmetric about 0: the adjustment rounds to +-1e-17, no real slowdown.
        assert!(cmd.speed_limit_m_s.is_none_or(|v| (v - 9.0).abs() < 1e-12));
        // Index 1.0 is L7: SPEED NB asks to slow down by 2 m/s * |centroid of NB|.
        let cmd = c.update(&observation(1.0, Side::Left));
        let y = c.fis().eval(&[1.0]).unwrap();
        assert_eq!(cmd.speed_limit_m_s, Some(9.0 + 2.0 * y[0]));
    }

    #[test]
    fn mismatched_rule_base_is_reported_by_key() {
        let config = FuzzyConfig {
            rule_base: "x.toml".into(),
            outputs: vec![FuzzyOutput {
                output: "v".into(),
                drive: FuzzyOutputTarget::Cylinders,
                groups: None,
                gain_m_s: 0.1,
            }],
            ..FuzzyConfig::default()
        };
        let err = FuzzyController::new(config, asset("table2_stability_level.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("controller.inputs: 2 inputs configured, but the rule base `table2_stability_level` has 1"), "{err}");
        assert!(err.contains("controller.outputs[0].output: the rule base `table2_stability_level` has no output `v`"), "{err}");
    }
}
