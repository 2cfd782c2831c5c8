//! Choosing a controller in a scenario: `[controller] type = "none" | "pid" | "fuzzy" | "fmu"`.

use crate::Controller;
use crate::anti_rollover::{AntiRolloverConfig, AntiRolloverController, Law};
use crate::error::{ControllerError, Problem};
use crate::fmu::FmuConfig;
use crate::fuzzy::Fis;
use crate::fuzzy_controller::{FuzzyConfig, FuzzyController};
use crate::none::NoControl;
use crate::pid::{PidConfig, PidController};
use chassis_model::Checks;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The scenario's `[controller]` table. Every field has a default in code; unknown keys are
/// errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerConfig {
    /// No control: every cylinder holds. (A struct variant, so that `deny_unknown_fields`
    /// also refuses stray keys next to `type = "none"`.)
    None {},
    Pid(PidConfig),
    Fuzzy(FuzzyConfig),
    /// A co-simulation FMU ([`crate::fmu`]).
    Fmu(FmuConfig),
    /// The anti-rollover structure ([`crate::anti_rollover`]): levelling, the weakest edges,
    /// turn anticipation and speed limiting, with a PID or fuzzy law.
    AntiRollover(AntiRolloverConfig),
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig::None {}
    }
}

impl ControllerConfig {
    /// Every problem found, with key paths under `controller.`.
    pub fn validate(&self) -> Vec<Problem> {
        self.validate_at("controller")
    }

    /// Every problem found, with key paths under `prefix`.
    pub fn validate_at(&self, prefix: &str) -> Vec<Problem> {
        match self {
            ControllerConfig::None {} => Vec::new(),
            ControllerConfig::Pid(c) => pid_problems(c, prefix),
            ControllerConfig::Fuzzy(c) => c.problems(prefix),
            ControllerConfig::Fmu(c) => c.problems(prefix),
            ControllerConfig::AntiRollover(c) => c.problems(prefix),
        }
    }

    /// Validates, loads the rule base or the FMU (relative to `base_dir`, the scenario file's
    /// folder) and builds the controller in its reset state.
    pub fn build(&self, base_dir: &Path) -> Result<Box<dyn Controller + Send>, ControllerError> {
        let problems = self.validate();
        if !problems.is_empty() {
            return Err(ControllerError::Invalid(problems));
        }
        Ok(match self {
            ControllerConfig::None {} => Box::new(NoControl),
            ControllerConfig::Pid(c) => Box::new(PidController::new(c.clone())),
            ControllerConfig::Fuzzy(c) => {
                let fis = Fis::load(base_dir.join(&c.rule_base))?;
                Box::new(FuzzyController::new(c.clone(), fis)?)
            }
            #[cfg(feature = "fmu")]
            ControllerConfig::Fmu(c) => Box::new(crate::fmu::FmuController::open(c, base_dir)?),
            #[cfg(not(feature = "fmu"))]
            ControllerConfig::Fmu(_) => return Err(ControllerError::FmuNotBuilt),
            ControllerConfig::AntiRollover(c) => {
                let fis = match c.law {
                    Law::Fuzzy => Some(Fis::load(base_dir.join(&c.fuzzy.rule_base))?),
                    Law::Pid | Law::None => None,
                };
                Box::new(AntiRolloverController::new(c.clone(), fis)?)
            }
        })
    }
}

fn pid_problems(c: &PidConfig, prefix: &str) -> Vec<Problem> {
    let mut checks = Checks::under(prefix);
    pid_gains(&mut checks, c);
    pid_output(&mut checks, c);
    pid_groups(&mut checks, c);
    checks.into_problems()
}

fn pid_gains(checks: &mut Checks, c: &PidConfig) {
    if !c.target.is_finite() {
        checks.fail("target", format!("must be finite, got {}", c.target));
    }
    // Negative gains would silently invert the documented sign convention.
    for (key, v) in [
        ("kp", c.kp),
        ("ki", c.ki),
        ("kd", c.kd),
        ("derivative_filter_s", c.derivative_filter_s),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            checks.fail(key, format!("must be finite and >= 0, got {v}"));
        }
    }
}

fn pid_output(checks: &mut Checks, c: &PidConfig) {
    if c.output_min.is_nan() || c.output_max.is_nan() || c.output_min >= c.output_max {
        checks.fail(
            "output_max",
            format!(
                "needs output_min < output_max, got {} and {}",
                c.output_min, c.output_max
            ),
        );
    }
    if !(c.output_min <= 0.0 && c.output_max >= 0.0) {
        checks.fail("output_min", "the output limits must include 0 (no action)");
    }
    if c.rate_limit_per_s.is_nan() || c.rate_limit_per_s <= 0.0 {
        checks.fail(
            "rate_limit_per_s",
            format!("must be > 0 (inf for none), got {}", c.rate_limit_per_s),
        );
    }
}

fn pid_groups(checks: &mut Checks, c: &PidConfig) {
    if c.groups.is_empty() {
        checks.fail("groups", "no cylinder group to drive");
    }
    for (i, g) in c.groups.iter().enumerate() {
        if c.groups[..i].contains(g) {
            checks.fail("groups", format!("{g:?} is listed twice"));
        }
    }
    if c.level_bogies && c.groups.contains(&crate::boundary::LegKind::Bogie) {
        checks.fail(
            "groups",
            "the bogie cylinders are levelled (level_bogies = true): drive them or level them, \
             not both",
        );
    }
}

#[cfg(test)]
pub(crate) mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::boundary::{LegKind, Observation};
    use crate::pid::OutputMode;
    use crate::signal::RegulatedSignal;

    /// Scenario files nest the table as `[controller]`.
    #[derive(Debug, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    pub(crate) struct Scenario {
        pub(crate) controller: ControllerConfig,
    }

    pub(crate) fn parse(text: &str) -> Result<ControllerConfig, String> {
        toml::from_str::<Scenario>(text)
            .map(|s| s.controller)
            .map_err(|e| e.to_string())
    }

    fn assets() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/fuzzy")
    }

    #[test]
    fn the_three_types_parse_with_defaults_in_code() {
        assert_eq!(
            parse("[controller]\ntype = \"none\"").unwrap(),
            ControllerConfig::None {}
        );
        let pid = parse(
            "[controller]\ntype = \"pid\"\nkp = 2\noutput = \"length_m\"\ngroups = [\"rear\"]",
        )
        .unwrap();
        let ControllerConfig::Pid(p) = pid else {
            panic!("{pid:?}")
        };
        assert_eq!(p.kp, 2.0);
        assert_eq!(p.output, OutputMode::LengthM);
        assert_eq!(p.groups, vec![LegKind::Rear]);
        assert_eq!(p.ki, PidConfig::default().ki);
        let fuzzy = parse(
            "[controller]\ntype = \"fuzzy\"\nrule_base = \"a.fis\"\nmeasurement = \"roll_front\"\n\
             inputs = [{ signal = \"error\", scale = 3 }, { signal = \"error_rate\" }]",
        )
        .unwrap();
        let ControllerConfig::Fuzzy(f) = fuzzy else {
            panic!("{fuzzy:?}")
        };
        assert_eq!(f.measurement, RegulatedSignal::RollFront);
        assert_eq!(f.inputs[1].scale, 1.0);
        assert_eq!(f.outputs, FuzzyConfig::default().outputs);
    }

    #[test]
    fn unknown_keys_and_types_are_refused() {
        let e = parse("[controller]\ntype = \"pid\"\nkpp = 1").unwrap_err();
        assert!(e.contains("unknown field `kpp`"), "{e}");
        let e = parse("[controller]\ntype = \"lqr\"").unwrap_err();
        assert!(e.contains("unknown variant `lqr`"), "{e}");
        let e = parse("[controller]\ntype = \"none\"\nkp = 1").unwrap_err();
        assert!(e.contains("kp"), "{e}");
        let e = parse("[controller]\ntype = \"fuzzy\"\noutputs = [{ output = \"u\", gain = 1 }]")
            .unwrap_err();
        assert!(e.contains("unknown field `gain`"), "{e}");
    }

    #[test]
    fn the_resolved_config_serializes_back_to_the_same_value() {
        for c in [
            ControllerConfig::None {},
            ControllerConfig::Pid(PidConfig::default()),
            ControllerConfig::Fuzzy(FuzzyConfig {
                rule_base: "r.toml".into(),
                ..FuzzyConfig::default()
            }),
        ] {
            let text = toml::to_string(&Scenario {
                controller: c.clone(),
            })
            .unwrap();
            assert_eq!(parse(&text).unwrap(), c, "{text}");
        }
    }

    #[test]
    fn validate_reports_every_problem_with_its_key() {
        let c = ControllerConfig::Pid(PidConfig {
            kp: -1.0,
            kd: f64::NAN,
            output_min: 0.2,
            output_max: 0.1,
            rate_limit_per_s: 0.0,
            groups: vec![],
            ..PidConfig::default()
        });
        let keys: Vec<String> = c.validate().into_iter().map(|p| p.key).collect();
        for k in [
            "controller.kp",
            "controller.kd",
            "controller.output_max",
            "controller.output_min",
            "controller.rate_limit_per_s",
            "controller.groups",
        ] {
            assert!(keys.contains(&k.to_string()), "{k} missing from {keys:?}");
        }
        let f = ControllerConfig::Fuzzy(FuzzyConfig {
            inputs: vec![],
            outputs: vec![
                crate::FuzzyOutput {
                    output: "a".into(),
                    drive: crate::FuzzyOutputTarget::Cylinders,
                    groups: Some(vec![LegKind::Rear]),
                    gain_m_s: 1.0,
                },
                crate::FuzzyOutput {
                    output: "b".into(),
                    drive: crate::FuzzyOutputTarget::Cylinders,
                    groups: Some(vec![LegKind::Rear]),
                    gain_m_s: f64::INFINITY,
                },
            ],
            ..FuzzyConfig::default()
        });
        let msgs: Vec<String> = f
            .validate_at("scenario.controller")
            .iter()
            .map(Problem::to_string)
            .collect();
        for k in [
            "scenario.controller.rule_base",
            "scenario.controller.inputs",
            "scenario.controller.outputs[1].groups",
            "scenario.controller.outputs[1].gain_m_s",
        ] {
            assert!(
                msgs.iter().any(|m| m.starts_with(k)),
                "{k} missing from {msgs:?}"
            );
        }
    }

    /// The scenario snippet in assets/fuzzy/README.md must stay a working configuration.
    #[test]
    fn the_table2_example_in_the_asset_readme_builds() {
        let readme = std::fs::read_to_string(assets().join("README.md")).unwrap();
        let start = readme.find("[controller]\ntype = \"fuzzy\"").unwrap();
        let end = start + readme[start..].find("```").unwrap();
        let snippet = readme[start..end].replace("../../assets/fuzzy/", "");
        let config = parse(&snippet).unwrap();
        let mut ctl = config.build(&assets()).unwrap();
        let obs = Observation {
            dt_s: 0.01,
            index_whole: -0.1,
            ..Observation::default()
        };
        assert_ne!(ctl.update(&obs), crate::Command::hold());
    }

    #[test]
    fn build_resolves_the_rule_base_relative_to_the_base_dir() {
        let c = ControllerConfig::Fuzzy(FuzzyConfig {
            rule_base: "anti_rollover_e_ec.fis".into(),
            ..FuzzyConfig::default()
        });
        let mut ctl = c.build(&assets()).unwrap();
        assert_eq!(ctl.name(), "fuzzy");
        let cmd = ctl.update(&Observation {
            dt_s: 0.01,
            index_whole: 0.1,
            ..Observation::default()
        });
        assert_ne!(cmd, crate::Command::hold());
        assert_eq!(ctl.signal_names().len(), ctl.signal_values().len());

        let missing = ControllerConfig::Fuzzy(FuzzyConfig {
            rule_base: "nope.toml".into(),
            ..FuzzyConfig::default()
        });
        let e = missing.build(&assets()).unwrap_err().to_string();
        assert!(e.contains("nope.toml") && e.contains("cannot read"), "{e}");
        let invalid = ControllerConfig::Fuzzy(FuzzyConfig::default());
        let e = invalid.build(&assets()).unwrap_err();
        assert_eq!(e.problems()[0].key, "controller.rule_base");

        let mut none = ControllerConfig::None {}.build(&assets()).unwrap();
        assert_eq!(none.update(&Observation::default()), crate::Command::hold());
        assert_eq!(none.name(), "none");
        let pid = ControllerConfig::Pid(PidConfig::default())
            .build(&assets())
            .unwrap();
        assert_eq!(pid.name(), "pid");
    }
}

#[cfg(test)]
mod fmu_tests;
