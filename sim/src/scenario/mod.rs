//! Scenarios: what to simulate, read from a strict TOML file.
//!
//! A scenario names the terrain, the manoeuvre, the controller, the clocks and the rollover
//! criteria. It is read in layers, all through one serde deserializer: the defaults in code, then
//! the file, then `--set key.path=value` overrides. Every table denies unknown keys; pluggable
//! parts are tables tagged by `type`; paths to other files are relative to the scenario file.
//! `scenarios/README.md` documents every key.
//!
//! ```
//! use sim::scenario::Scenario;
//!
//! let s = Scenario::from_str_with_base(
//!     "name = \"demo\"\n[manoeuvre]\ntype = \"park\"\nduration_s = 2.0\n",
//!     "demo.toml",
//!     std::path::Path::new("."),
//!     &["terrain.slope_deg=20".to_owned()],
//! )
//! .expect("valid scenario");
//! assert_eq!(s.terrain.slope_deg(), 20.0);
//! assert_eq!(s.timing.dt_s, 0.0025); // a default
//! let printed = s.to_toml_string().expect("printable");
//! assert!(printed.contains("control_period_s = 0.01"));
//! ```

mod error;
mod expect;
mod layering;
mod manoeuvre;
mod sections;
mod validate;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use error::{Problem, ScenarioError};
pub use expect::{Bound, BoundKind, Expect, Golden, RangeBound, Tolerance};
pub use manoeuvre::{DriveTurn, Manoeuvre, Park, SteadyCircle, TiltTable, Turn};
pub use sections::{
    ControllerConfig, HeightfieldSource, HeightfieldTerrain, Output, PlaneTerrain, Rollover,
    RoughnessGenerator, TerrainConfig, Timing,
};
pub use validate::{
    Limits, MAX_DURATION_S, MAX_HEIGHTFIELD_SAMPLES, MAX_ROUGHNESS_RMS_M, MAX_SLOPE_DEG,
    MAX_SPEED_M_S, MAX_TERRAIN_HEIGHT_M, MAX_TERRAIN_SIZE_M, MAX_TILT_DEG, number,
};

pub use layering::{FILE_KEYS, absolutize_file_keys};
/// The layering's reader, for formats built on it (a sweep file's `set` and axes).
pub use layering::{deserialize_strict, parse_document, parse_value};

use layering::Override;

/// The scenario the binary runs when given none: the paper's dangerous case.
pub const DEFAULT_SCENARIO_TOML: &str =
    include_str!("../../../scenarios/paper/drive_turn_30deg_9ms.toml");
/// The name [`Scenario::load_default`] reports in errors.
pub const DEFAULT_SCENARIO_SOURCE: &str = "scenarios/paper/drive_turn_30deg_9ms.toml (built in)";

/// A loaded, resolved and validated scenario. Paths in it are absolute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Seeds every random choice of the run.
    #[serde(default)]
    pub seed: u64,
    /// Chassis description file; `None` is the chassis shipped in the binary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chassis: Option<PathBuf>,
    /// The machine's heading as the run starts, degrees, against the slope: 0 along the
    /// contour (world +x), +90 facing up the fall line, −90 facing down it, ±180 along the
    /// contour the other way. Every manoeuvre starts from it; a drive_turn's driver holds it
    /// until the turn.
    #[serde(default)]
    pub heading_deg: f64,
    /// Values laid over the chassis file's (`[chassis_set.drive] relief_pressure_pa = 5.0e6`):
    /// the same machine with one value changed, without a copy of its file; a sweep's axis can
    /// name one (`chassis_set.wheel.friction`). Checked as the chassis file is.
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub chassis_set: toml::Table,
    #[serde(default)]
    pub terrain: TerrainConfig,
    pub manoeuvre: Manoeuvre,
    #[serde(default)]
    pub controller: ControllerConfig,
    #[serde(default)]
    pub timing: Timing,
    #[serde(default)]
    pub output: Output,
    #[serde(default)]
    pub rollover: Rollover,
    /// What the run must show, for `chassis-sim check`; `None` when the file has no `[expect]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expect: Option<Expect>,
}

impl Scenario {
    /// Read `path`, apply `overrides` (`key.path=value` each), resolve paths and validate.
    pub fn load(path: impl AsRef<Path>, overrides: &[String]) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            file: file.clone(),
            source,
        })?;
        let base_dir = path.parent().unwrap_or(Path::new("."));
        Self::from_str_with_base(&text, &file, base_dir, overrides)
    }

    /// Like [`Scenario::load`] for text already read: `source_name` names it in errors, relative
    /// paths in it are resolved against `base_dir`.
    pub fn from_str_with_base(
        text: &str,
        source_name: &str,
        base_dir: &Path,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let mut table = layering::parse_document(text, source_name)?;
        let overrides = overrides
            .iter()
            .map(|o| Override::parse(o, source_name))
            .collect::<Result<Vec<_>, _>>()?;
        for o in &overrides {
            o.apply(&mut table, source_name)?;
        }
        let invalid = |problems: Vec<Problem>| ScenarioError::Invalid {
            file: source_name.to_owned(),
            problems: annotate(problems, &overrides),
        };
        let mut scenario = layering::deserialize(&table).map_err(invalid)?;
        scenario.resolve(base_dir).map_err(invalid)?;
        scenario.validate().map_err(invalid)?;
        Ok(scenario)
    }

    /// The built-in default scenario with `overrides` applied.
    pub fn load_default(overrides: &[String]) -> Result<Self, ScenarioError> {
        Self::from_str_with_base(
            DEFAULT_SCENARIO_TOML,
            DEFAULT_SCENARIO_SOURCE,
            Path::new("."),
            overrides,
        )
    }

    /// The built-in default scenario (the paper's 30°, 9 m/s uphill turn).
    pub fn default_embedded() -> Self {
        // Shipped text, checked by the tests: failing here is a bug, not bad input.
        Self::load_default(&[]).expect("the built-in default scenario is valid")
    }

    /// Range and cross-field checks with the default [`Limits`]; every problem is reported.
    pub fn validate(&self) -> Result<(), Vec<Problem>> {
        self.validate_with(&Limits::default())
    }

    /// Range and cross-field checks against the chassis' own limits.
    pub fn validate_with(&self, limits: &Limits) -> Result<(), Vec<Problem>> {
        validate::validate(self, limits)
    }

    /// The fully resolved scenario as TOML, every default written out. Loading it again gives an
    /// identical scenario.
    pub fn to_toml_string(&self) -> Result<String, ScenarioError> {
        let body = toml::to_string(self).map_err(|e| ScenarioError::Serialize {
            message: e.to_string(),
        })?;
        let chassis_note = if self.chassis.is_none() {
            "# No `chassis` key: the chassis built into the binary.\n"
        } else {
            ""
        };
        Ok(format!(
            "# Resolved scenario: defaults, file and --set overrides merged.\n{chassis_note}\n{body}"
        ))
    }

    /// Length of the run, s.
    pub fn duration_s(&self) -> f64 {
        self.manoeuvre.duration_s(&self.terrain)
    }

    /// Forward speed target at `t_s`, m/s.
    pub fn target_speed_m_s(&self, t_s: f64) -> f64 {
        self.manoeuvre.target_speed_m_s(t_s)
    }

    /// Articulation target at `t_s`, radians, positive left, rate-limited.
    pub fn target_articulation_rad(&self, t_s: f64) -> f64 {
        self.manoeuvre.target_articulation_rad(t_s, &self.terrain)
    }

    /// Ground tilt about x at `t_s`, radians (grows only on a tilt table).
    pub fn ground_tilt_rad(&self, t_s: f64) -> f64 {
        self.manoeuvre.ground_tilt_rad(t_s, &self.terrain)
    }

    /// Whether the wheel brakes are on at `t_s`.
    pub fn brakes_applied(&self, t_s: f64) -> bool {
        self.manoeuvre.brakes_applied(t_s)
    }

    /// Make file paths absolute and fill defaults that depend on other keys.
    fn resolve(&mut self, base_dir: &Path) -> Result<(), Vec<Problem>> {
        let mut problems = Vec::new();
        if let Some(path) = &mut self.chassis {
            match layering::resolve_path(path, base_dir) {
                Ok(p) => *path = p,
                Err(m) => problems.push(Problem::new("chassis", m)),
            }
        }
        if let TerrainConfig::Heightfield(h) = &mut self.terrain {
            match &mut h.source {
                HeightfieldSource::File(path) => match layering::resolve_path(path, base_dir) {
                    Ok(p) => *path = p,
                    Err(m) => problems.push(Problem::new("terrain.source.file", m)),
                },
                HeightfieldSource::Generator(g) => {
                    g.seed.get_or_insert(self.seed);
                }
            }
        }
        if let ControllerConfig::Fuzzy(f) = &mut self.controller {
            match layering::resolve_path(&f.rule_base, base_dir) {
                Ok(p) => f.rule_base = p,
                Err(m) => problems.push(Problem::new("controller.rule_base", m)),
            }
        }
        if let ControllerConfig::AntiRollover(a) = &mut self.controller
            && !a.fuzzy.rule_base.as_os_str().is_empty()
        {
            match layering::resolve_path(&a.fuzzy.rule_base, base_dir) {
                Ok(p) => a.fuzzy.rule_base = p,
                Err(m) => problems.push(Problem::new("controller.fuzzy.rule_base", m)),
            }
        }
        if let ControllerConfig::Fmu(f) = &mut self.controller
            && !f.fmu.as_os_str().is_empty()
        {
            match layering::resolve_path(&f.fmu, base_dir) {
                Ok(p) => f.fmu = p,
                Err(m) => problems.push(Problem::new("controller.fmu", m)),
            }
        }
        if let Some(g) = self.expect.as_mut().and_then(|e| e.golden.as_mut()) {
            match layering::resolve_path(&g.file, base_dir) {
                Ok(p) => g.file = p,
                Err(m) => problems.push(Problem::new("expect.golden.file", m)),
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(problems)
        }
    }
}

/// Say which problems come from a `--set` (its key is a prefix of the problem's or the other way
/// round), and how to switch a tagged section's type cleanly.
fn annotate(problems: Vec<Problem>, overrides: &[Override]) -> Vec<Problem> {
    let related = |a: &str, b: &str| {
        a == b || a.starts_with(&format!("{b}.")) || b.starts_with(&format!("{a}."))
    };
    let mut hinted = false;
    problems
        .into_iter()
        .map(|mut p| {
            if let Some(o) = overrides.iter().rev().find(|o| related(&p.key, &o.key())) {
                p.message.push_str(&format!(" (from `--set {}`)", o.arg));
            }
            let section = p.key.split('.').next().unwrap_or_default().to_owned();
            let switched = overrides
                .iter()
                .any(|o| o.key() == format!("{section}.type"));
            if switched && !hinted && p.message.starts_with("unknown key for") {
                hinted = true;
                p.message.push_str(&format!(
                    "; to replace the whole section, set it as a table: \
                     --set '{section}={{ type = \"...\", ... }}'"
                ));
            }
            p
        })
        .collect()
}
