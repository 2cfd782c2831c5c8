//! `[controller] type = "fmu"`: which FMU, and how its variables map onto the observation and
//! the command.

use super::signal::{Signal, Unit};
use crate::boundary::{CylinderId, LegKind};
use chassis_model::Problem;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// What an FMU output drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FmuDrive {
    /// The rate of each cylinder in `cylinders`, m/s, positive extending.
    RateMS,
    /// The target length of each cylinder in `cylinders`, m.
    LengthM,
    /// A differential rate on each pair in `groups`: the downhill cylinder at `+u`, the uphill
    /// one at `-u` ([`crate::Command::set_differential_rate`]).
    DifferentialRateMS,
    /// A differential length offset about the lengths at the first tick on each pair in
    /// `groups` ([`crate::Command::set_differential_length`]).
    DifferentialLengthM,
    /// An upper bound on the forward speed, m/s.
    SpeedLimitMS,
}

impl FmuDrive {
    /// As a scenario spells it.
    pub fn name(self) -> &'static str {
        match self {
            FmuDrive::RateMS => "rate_m_s",
            FmuDrive::LengthM => "length_m",
            FmuDrive::DifferentialRateMS => "differential_rate_m_s",
            FmuDrive::DifferentialLengthM => "differential_length_m",
            FmuDrive::SpeedLimitMS => "speed_limit_m_s",
        }
    }

    pub fn unit(self) -> Unit {
        match self {
            FmuDrive::LengthM | FmuDrive::DifferentialLengthM => Unit::Metre,
            FmuDrive::RateMS | FmuDrive::DifferentialRateMS | FmuDrive::SpeedLimitMS => {
                Unit::MetrePerSecond
            }
        }
    }

    fn takes_groups(self) -> bool {
        matches!(
            self,
            FmuDrive::DifferentialRateMS | FmuDrive::DifferentialLengthM
        )
    }

    fn takes_cylinders(self) -> bool {
        matches!(self, FmuDrive::RateMS | FmuDrive::LengthM)
    }
}

/// One FMU output and what it drives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuOutput {
    /// The FMU's output variable, by name.
    pub variable: String,
    pub drive: FmuDrive,
    /// The cylinder pairs a differential drive acts on.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub groups: Vec<LegKind>,
    /// The cylinders a rate or length drive acts on, by name (`rear_left` .. `bogie_right`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cylinders: Vec<String>,
}

impl FmuOutput {
    /// The cylinders this output commands, in model order of its groups or names; unknown
    /// names are left out (validation reports them).
    pub fn driven(&self) -> Vec<CylinderId> {
        if self.drive.takes_groups() {
            self.groups
                .iter()
                .flat_map(|&g| CylinderId::ALL.into_iter().filter(move |c| c.kind == g))
                .collect()
        } else if self.drive.takes_cylinders() {
            self.cylinders
                .iter()
                .filter_map(|n| CylinderId::from_name(n))
                .collect()
        } else {
            Vec::new()
        }
    }
}

/// Configuration of a controller that is a co-simulation FMU (`[controller] type = "fmu"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FmuConfig {
    /// The `.fmu` file, relative to the scenario file.
    pub fmu: PathBuf,
    /// FMU input variable name -> the observation signal it is fed each tick.
    pub inputs: BTreeMap<String, Signal>,
    /// The FMU outputs read after each step and what they drive.
    pub outputs: Vec<FmuOutput>,
    /// FMU parameter name -> value, set before the FMU is initialized.
    pub parameters: BTreeMap<String, f64>,
    /// Keep each bogie at its attitude to the front frame ([`crate::Command::level_bogies`]),
    /// as the built-in controllers do; no output may then drive a bogie cylinder.
    pub level_bogies: bool,
}

impl Default for FmuConfig {
    fn default() -> Self {
        FmuConfig {
            fmu: PathBuf::new(),
            inputs: BTreeMap::new(),
            outputs: Vec::new(),
            parameters: BTreeMap::new(),
            level_bogies: true,
        }
    }
}

impl FmuConfig {
    /// Every problem found that needs no FMU to see, with key paths under `prefix`.
    pub fn problems(&self, prefix: &str) -> Vec<Problem> {
        let mut out = Vec::new();
        let mut bad = |key: String, message: String| {
            out.push(Problem {
                key: format!("{prefix}.{key}"),
                message,
            })
        };
        if self.fmu.as_os_str().is_empty() {
            bad("fmu".into(), "required: the .fmu file to run".into());
        }
        if self.outputs.is_empty() {
            bad("outputs".into(), "no FMU output drives anything".into());
        }
        for (name, v) in &self.parameters {
            if !v.is_finite() {
                bad(
                    format!("parameters.{name}"),
                    format!("must be finite, got {v}"),
                );
            }
        }
        let mut claimed: Vec<(CylinderId, usize)> = Vec::new();
        let mut speed_limit = None;
        for (i, o) in self.outputs.iter().enumerate() {
            let key = |k: &str| format!("outputs[{i}].{k}");
            let drive = o.drive.name();
            match (o.drive.takes_groups(), o.groups.is_empty()) {
                (true, true) => bad(key("groups"), format!("`{drive}` needs groups")),
                (false, false) => bad(key("groups"), format!("`{drive}` takes no groups")),
                _ => {}
            }
            match (o.drive.takes_cylinders(), o.cylinders.is_empty()) {
                (true, true) => bad(key("cylinders"), format!("`{drive}` needs cylinders")),
                (false, false) => bad(key("cylinders"), format!("`{drive}` takes no cylinders")),
                _ => {}
            }
            for n in &o.cylinders {
                if CylinderId::from_name(n).is_none() {
                    bad(
                        key("cylinders"),
                        format!("unknown cylinder `{n}` (rear_left .. bogie_right)"),
                    );
                }
            }
            if o.drive == FmuDrive::SpeedLimitMS {
                if let Some(first) = speed_limit {
                    bad(
                        key("drive"),
                        format!("outputs[{first}] already limits the speed"),
                    );
                }
                speed_limit = Some(i);
            }
            for c in o.driven() {
                if let Some((_, first)) = claimed.iter().find(|(d, _)| *d == c) {
                    bad(
                        key("drive"),
                        format!("{} is already driven by outputs[{first}]", c.name()),
                    );
                } else {
                    claimed.push((c, i));
                }
                if self.level_bogies && c.kind == LegKind::Bogie {
                    bad(
                        key("drive"),
                        format!(
                            "{} is levelled (level_bogies = true): drive it or level it, not both",
                            c.name()
                        ),
                    );
                }
            }
        }
        out
    }
}
