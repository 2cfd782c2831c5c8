//! The `[controller] type = "anti_rollover"` table and its checks.

use crate::error::{ControllerError, Problem};
use crate::fuzzy::Fis;
use chassis_model::Checks;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The feedback law of the stability part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    #[default]
    Pid,
    Fuzzy,
    /// No stability loop: levelling, anticipation and speed limiting only.
    None,
}

/// The PID law (`[controller.pid]`): the rate of the stability offset, m/s per rad of error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidLawConfig {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub derivative_filter_s: f64,
    /// The largest rate asked for, m/s (the cylinders' free speed is about 0.1 m/s).
    pub max_rate_m_s: f64,
}

impl Default for PidLawConfig {
    /// Starting points before tuning: an error of 0.1 rad (5.7°) asks for 0.03 m/s.
    fn default() -> Self {
        PidLawConfig {
            kp: 0.3,
            ki: 0.0,
            kd: 0.0,
            derivative_filter_s: 0.02,
            max_rate_m_s: 0.1,
        }
    }
}

/// The fuzzy law (`[controller.fuzzy]`): a rule base with inputs e and ec and one output u,
/// `rate = ku_m_s · FIS(ke · e, kec · de/dt)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FuzzyLawConfig {
    /// The rule base (`.toml` or `.fis`), relative to the scenario file's folder.
    pub rule_base: PathBuf,
    /// Universe units per rad of error.
    pub ke: f64,
    /// Universe units per rad/s of error rate.
    pub kec: f64,
    /// m/s per unit of the output.
    pub ku_m_s: f64,
}

impl Default for FuzzyLawConfig {
    /// Shaped for `assets/fuzzy/anti_rollover_e_ec.toml` ([-3, 3] universes): an error of
    /// 0.2 rad fills the e universe, 1 rad/s the ec one, u = 3 asks for 0.1 m/s.
    fn default() -> Self {
        FuzzyLawConfig {
            rule_base: PathBuf::new(),
            ke: 15.0,
            kec: 3.0,
            ku_m_s: 0.1 / 3.0,
        }
    }
}

/// Levelling (`[controller.levelling]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LevellingConfig {
    pub enabled: bool,
    /// m/s of offset per rad of lean beyond the target.
    pub gain_per_s: f64,
    /// Each frame's downhill lean against gravity to level toward, degrees (0: level).
    pub target_lean_deg: f64,
    /// Stroke every cylinder keeps at both ends while levelling, m.
    pub reserve_m: f64,
}

impl Default for LevellingConfig {
    fn default() -> Self {
        LevellingConfig {
            enabled: true,
            gain_per_s: 0.1,
            target_lean_deg: 0.0,
            reserve_m: 0.03,
        }
    }
}

/// Turn anticipation (`[controller.anticipation]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AnticipationConfig {
    /// m of offset per g of anticipated lateral acceleration toward the downhill side.
    pub gain_m_per_g: f64,
    /// How far ahead the curvature is extrapolated, s.
    pub horizon_s: f64,
    /// Time constant of the filter on the curvature's rate, s.
    pub rate_filter_s: f64,
}

impl Default for AnticipationConfig {
    fn default() -> Self {
        AnticipationConfig {
            gain_m_per_g: 0.05,
            horizon_s: 0.5,
            rate_filter_s: 0.1,
        }
    }
}

/// Speed limiting (`[controller.speed_limit]`), the paper's SPEED output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpeedLimitConfig {
    pub enabled: bool,
    /// The least angle the outer edge is allowed, degrees.
    pub gamma_min_deg: f64,
    /// The limit never goes below this, m/s.
    pub min_speed_m_s: f64,
    /// The fastest the limit may rise again, m/s².
    pub rise_m_s2: f64,
    /// How far ahead the outer edge's angle is extrapolated from its rate, s, before the time
    /// the drive needs to shed the speed is added.
    pub horizon_s: f64,
    /// The deceleration the drive and the brakes give the machine on the slope, m/s²: the
    /// time to shed a speed is the speed over it.
    pub decel_m_s2: f64,
    /// Time constant of the filter on the edges' rates, s. Short, so a fast turn is braked for
    /// in time; the price is a brake at the jolt of a slow turn's start (the edge's angle
    /// steps by a degree or two within 0.2 s as the waist starts to turn). 0.2 s was chosen on
    /// the tuning's training set against 0.5 and 1 s, which react too late at speed
    /// (docs/control/README.md).
    pub rate_filter_s: f64,
}

impl Default for SpeedLimitConfig {
    fn default() -> Self {
        SpeedLimitConfig {
            enabled: false,
            gamma_min_deg: 5.0,
            min_speed_m_s: 1.0,
            rise_m_s2: 0.5,
            horizon_s: 0.5,
            decel_m_s2: 1.5,
            rate_filter_s: 0.2,
        }
    }
}

/// Configuration of the anti-rollover structure (`[controller] type = "anti_rollover"`); see
/// the module docs for what each part does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AntiRolloverConfig {
    pub law: Law,
    /// The angle γ the stability part keeps on the weakest edge of each side, degrees.
    pub gamma_target_deg: f64,
    /// Time constant with which the stability offset returns to zero while both edges keep
    /// the target, s (0: held).
    pub release_s: f64,
    /// Time constant of the filter on the error's rate, s.
    pub rate_filter_s: f64,
    pub pid: PidLawConfig,
    pub fuzzy: FuzzyLawConfig,
    pub levelling: LevellingConfig,
    pub anticipation: AnticipationConfig,
    pub speed_limit: SpeedLimitConfig,
}

impl Default for AntiRolloverConfig {
    fn default() -> Self {
        AntiRolloverConfig {
            law: Law::Pid,
            gamma_target_deg: 10.0,
            release_s: 2.0,
            rate_filter_s: 0.05,
            pid: PidLawConfig::default(),
            fuzzy: FuzzyLawConfig::default(),
            levelling: LevellingConfig::default(),
            anticipation: AnticipationConfig::default(),
            speed_limit: SpeedLimitConfig::default(),
        }
    }
}

impl AntiRolloverConfig {
    /// Every problem that needs no rule base and no chassis, keys prefixed with `prefix`.
    pub(crate) fn problems(&self, prefix: &str) -> Vec<Problem> {
        let mut c = Checks::under(prefix);
        self.check_signs(&mut c);
        self.check_angles(&mut c);
        self.check_drives_something(&mut c);
        c.into_problems()
    }

    /// Gains, time constants and rates: finite and not negative (a negative gain would
    /// silently invert the sign convention); the PID's rate limit above zero.
    fn check_signs(&self, c: &mut Checks) {
        let non_negative = [
            ("release_s", self.release_s),
            ("rate_filter_s", self.rate_filter_s),
            ("pid.kp", self.pid.kp),
            ("pid.ki", self.pid.ki),
            ("pid.kd", self.pid.kd),
            ("pid.derivative_filter_s", self.pid.derivative_filter_s),
            ("fuzzy.ke", self.fuzzy.ke),
            ("fuzzy.kec", self.fuzzy.kec),
            ("fuzzy.ku_m_s", self.fuzzy.ku_m_s),
            ("levelling.gain_per_s", self.levelling.gain_per_s),
            ("levelling.reserve_m", self.levelling.reserve_m),
            ("anticipation.gain_m_per_g", self.anticipation.gain_m_per_g),
            ("anticipation.horizon_s", self.anticipation.horizon_s),
            (
                "anticipation.rate_filter_s",
                self.anticipation.rate_filter_s,
            ),
            ("speed_limit.min_speed_m_s", self.speed_limit.min_speed_m_s),
            ("speed_limit.rise_m_s2", self.speed_limit.rise_m_s2),
            ("speed_limit.horizon_s", self.speed_limit.horizon_s),
            ("speed_limit.rate_filter_s", self.speed_limit.rate_filter_s),
        ];
        for (key, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                c.fail(key, format!("must be finite and >= 0, got {v}"));
            }
        }
        let decel = self.speed_limit.decel_m_s2;
        if !(decel.is_finite() && decel > 0.0) {
            c.fail(
                "speed_limit.decel_m_s2",
                format!("must be finite and > 0, got {decel}"),
            );
        }
        if !(self.pid.max_rate_m_s.is_finite() && self.pid.max_rate_m_s > 0.0) {
            c.fail(
                "pid.max_rate_m_s",
                format!("must be > 0, got {}", self.pid.max_rate_m_s),
            );
        }
    }

    /// The edge angles within [0, 80)°, the levelling's target lean within ±45°.
    fn check_angles(&self, c: &mut Checks) {
        for (key, deg) in [
            ("gamma_target_deg", self.gamma_target_deg),
            ("speed_limit.gamma_min_deg", self.speed_limit.gamma_min_deg),
        ] {
            if !(deg.is_finite() && (0.0..80.0).contains(&deg)) {
                c.fail(key, format!("must be in [0, 80) degrees, got {deg}"));
            }
        }
        if !(self.levelling.target_lean_deg.is_finite()
            && self.levelling.target_lean_deg.abs() < 45.0)
        {
            c.fail(
                "levelling.target_lean_deg",
                format!(
                    "must be within ±45 degrees, got {}",
                    self.levelling.target_lean_deg
                ),
            );
        }
    }

    /// A law, or the structure as a whole, set so that it drives nothing.
    fn check_drives_something(&self, c: &mut Checks) {
        match self.law {
            Law::Pid if self.pid.kp == 0.0 && self.pid.ki == 0.0 && self.pid.kd == 0.0 => c.fail(
                "pid",
                "kp, ki and kd are all 0: the stability part would drive nothing",
            ),
            Law::Fuzzy if self.fuzzy.rule_base.as_os_str().is_empty() => {
                c.fail("fuzzy.rule_base", NEEDS_RULE_BASE)
            }
            Law::Fuzzy if self.fuzzy.ku_m_s == 0.0 || self.fuzzy.ke == 0.0 => c.fail(
                "fuzzy",
                "ke or ku_m_s is 0: the stability part would drive nothing",
            ),
            _ => {}
        }
        if self.law == Law::None
            && !self.levelling.enabled
            && self.anticipation.gain_m_per_g == 0.0
            && !self.speed_limit.enabled
        {
            c.fail(
                "law",
                "law = \"none\" with levelling, anticipation and speed limiting all off: the \
                 structure would drive nothing",
            );
        }
        if self.levelling.enabled && self.levelling.gain_per_s == 0.0 {
            c.fail(
                "levelling.gain_per_s",
                "levelling is enabled with a gain of 0: it would drive nothing (set enabled = \
                 false)",
            );
        }
    }
}

/// What a fuzzy law without its rule base is told.
const NEEDS_RULE_BASE: &str = "law = \"fuzzy\" needs a rule-base file";

/// The fuzzy law's rule base must map (e, ec) to one output.
pub(crate) fn check_rule_base(fis: &Fis) -> Result<(), ControllerError> {
    let mut c = Checks::under("controller");
    if fis.inputs().len() != 2 || fis.outputs().len() != 1 {
        c.fail(
            "fuzzy.rule_base",
            format!(
                "the rule base `{}` has {} inputs and {} outputs; the stability law needs 2 (e, \
                 ec) and 1",
                fis.name(),
                fis.inputs().len(),
                fis.outputs().len()
            ),
        );
    }
    c.into_result().map_err(ControllerError::Invalid)
}

pub(crate) fn missing_rule_base() -> ControllerError {
    let mut c = Checks::under("controller");
    c.fail("fuzzy.rule_base", NEEDS_RULE_BASE);
    ControllerError::Invalid(c.into_problems())
}
