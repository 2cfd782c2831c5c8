//! Cross-field and range checks, run once after loading. Every problem is collected, each with
//! its key path.

use super::Scenario;
use super::error::Problem;
use super::manoeuvre::Manoeuvre;
use super::sections::{HeightfieldSource, TerrainConfig};

/// Limits that come from the chassis rather than the scenario. [`Scenario::load`] checks against
/// the defaults; the run checks again with the chassis file's values
/// ([`Scenario::validate_with`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Largest articulation (steering) magnitude, degrees.
    pub articulation_limit_deg: f64,
}

impl Default for Limits {
    /// This chassis family steers −30°..30°.
    fn default() -> Self {
        Self {
            articulation_limit_deg: 30.0,
        }
    }
}

/// Longest run a scenario may ask for, s.
pub const MAX_DURATION_S: f64 = 3600.0;
/// Steepest terrain slope, degrees.
pub const MAX_SLOPE_DEG: f64 = 45.0;
/// Steepest tilt-table angle, degrees (beyond the terrain limit: the table must tip the machine).
pub const MAX_TILT_DEG: f64 = 60.0;
/// Fastest speed a manoeuvre may ask for, m/s.
pub const MAX_SPEED_M_S: f64 = 30.0;
/// Largest heightfield, in samples.
pub const MAX_HEIGHTFIELD_SAMPLES: u64 = 16 * 1024 * 1024;
/// Largest heightfield extent each way, m. The engine works in single precision: 10 km from the
/// origin a position still resolves to about a millimetre, and no run of this machine drives that
/// far.
pub const MAX_TERRAIN_SIZE_M: f64 = 10_000.0;
/// Largest height of the ground off the slope plane, either way, m (a height file's samples, a
/// generated surface's). Forest ground stands metres, not kilometres, off its mean slope: beyond
/// this a height is a unit or a file mistake, and a few kilometres further the single-precision
/// surface can no longer carry the machine.
pub const MAX_TERRAIN_HEIGHT_M: f64 = 1_000.0;
/// Largest RMS height of generated roughness, m: its peaks, a few RMS heights, stay well inside
/// [`MAX_TERRAIN_HEIGHT_M`].
pub const MAX_ROUGHNESS_RMS_M: f64 = 100.0;

/// A number as a message shows it: as Rust prints it, or in exponent form when that would run to
/// dozens of digits (`1e300`, not three hundred of them).
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Collects problems; each check also rejects NaN and infinities.
struct Checks(Vec<Problem>);

impl Checks {
    fn fail(&mut self, key: &str, message: String) {
        self.0.push(Problem::new(key, message));
    }

    fn finite(&mut self, key: &str, v: f64) -> bool {
        if v.is_finite() {
            return true;
        }
        self.fail(key, format!("{} is not a finite number", number(v)));
        false
    }

    fn positive(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v <= 0.0 {
            self.fail(key, format!("{} must be greater than 0", number(v)));
        }
    }

    fn non_negative(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v < 0.0 {
            self.fail(key, format!("{} must not be negative", number(v)));
        }
    }

    /// In (0, hi].
    fn positive_at_most(&mut self, key: &str, v: f64, hi: f64) {
        if self.finite(key, v) && !(v > 0.0 && v <= hi) {
            self.fail(key, format!("{} is outside (0, {hi}]", number(v)));
        }
    }

    fn range(&mut self, key: &str, v: f64, lo: f64, hi: f64) {
        if self.finite(key, v) && !(lo..=hi).contains(&v) {
            self.fail(key, format!("{} is outside {lo}..={hi}", number(v)));
        }
    }

    /// `path` must be a file that exists (a folder is named as one).
    fn file(&mut self, key: &str, path: &std::path::Path) {
        if path.is_dir() {
            self.fail(key, format!("{} is a folder, not a file", path.display()));
        } else if !path.is_file() {
            self.fail(
                key,
                format!(
                    "no such file: {} (a relative path in a scenario file is resolved against \
                     the file's folder, one given with --set against the current folder)",
                    path.display()
                ),
            );
        }
    }

    /// `period` must be a whole number (≥ 1) of `dt` steps, within 1e-9 relative.
    fn multiple_of_dt(&mut self, key: &str, period: f64, dt: f64) {
        if !(self.finite(key, period) && dt.is_finite() && dt > 0.0) {
            return;
        }
        let steps = (period / dt).round();
        if steps < 1.0 || (period - steps * dt).abs() > 1e-9 * period.abs() {
            self.fail(
                key,
                format!(
                    "{period} is not a multiple of dt_s = {dt} ({:.3} steps)",
                    period / dt
                ),
            );
        }
    }
}

pub(crate) fn validate(s: &Scenario, limits: &Limits) -> Result<(), Vec<Problem>> {
    let mut c = Checks(Vec::new());
    if s.name.trim().is_empty() {
        c.fail("name", "must not be empty".into());
    }
    if i64::try_from(s.seed).is_err() {
        c.fail(
            "seed",
            format!("{} is larger than TOML can hold ({})", s.seed, i64::MAX),
        );
    }
    if let Some(path) = &s.chassis {
        c.file("chassis", path);
    }
    c.range("heading_deg", s.heading_deg, -180.0, 180.0);
    terrain(&mut c, &s.terrain);
    manoeuvre(&mut c, &s.manoeuvre, &s.terrain, limits);
    for p in s.controller.validate() {
        c.fail(&p.key, p.message);
    }
    // A rule base is read when the controller is built; a missing one is named by its key here.
    // (An FMU is not: the shipped FMU example names one that is built on demand.)
    // Loading made it absolute; one still relative (a scenario built in code) is resolved by
    // the controller against its own folder.
    if let super::ControllerConfig::Fuzzy(f) = &s.controller
        && f.rule_base.is_absolute()
    {
        c.file("controller.rule_base", &f.rule_base);
    }
    if let super::ControllerConfig::AntiRollover(a) = &s.controller
        && a.law == controllers::anti_rollover::Law::Fuzzy
        && a.fuzzy.rule_base.is_absolute()
    {
        c.file("controller.fuzzy.rule_base", &a.fuzzy.rule_base);
    }
    let dt = s.timing.dt_s;
    c.range("timing.dt_s", dt, 1e-5, 0.01);
    if !(1..=64).contains(&s.timing.solver_iterations) {
        let n = s.timing.solver_iterations;
        c.fail("timing.solver_iterations", format!("{n} is outside 1..=64"));
    }
    if !(1..=64).contains(&s.timing.pgs_iterations) {
        let n = s.timing.pgs_iterations;
        c.fail("timing.pgs_iterations", format!("{n} is outside 1..=64"));
    }
    c.multiple_of_dt("timing.control_period_s", s.timing.control_period_s, dt);
    c.range("timing.settle_s", s.timing.settle_s, 0.0, 60.0);
    c.multiple_of_dt("output.log_period_s", s.output.log_period_s, dt);
    c.positive("output.visual_period_s", s.output.visual_period_s);
    let r = &s.rollover;
    c.positive_at_most("rollover.roll_limit_deg", r.roll_limit_deg, 90.0);
    c.non_negative("rollover.liftoff_threshold_n", r.liftoff_threshold_n);
    c.non_negative("rollover.liftoff_debounce_s", r.liftoff_debounce_s);
    c.range("rollover.accel_filter_hz", r.accel_filter_hz, 0.0, 1000.0);
    c.range("rollover.grace_s", r.grace_s, 0.0, 60.0);
    if let Some(e) = &s.expect {
        e.check(s.output.log_period_s, &mut c.0);
    }
    if c.0.is_empty() { Ok(()) } else { Err(c.0) }
}

fn terrain(c: &mut Checks, t: &TerrainConfig) {
    c.range("terrain.slope_deg", t.slope_deg(), 0.0, MAX_SLOPE_DEG);
    c.range("terrain.friction", t.friction(), 0.0, 2.0);
    let TerrainConfig::Heightfield(h) = t else {
        return;
    };
    for (i, size) in h.size_m.iter().enumerate() {
        c.positive_at_most(&format!("terrain.size_m[{i}]"), *size, MAX_TERRAIN_SIZE_M);
    }
    for (i, n) in h.cells.iter().enumerate() {
        if *n < 2 {
            c.fail(
                &format!("terrain.cells[{i}]"),
                format!("{n} must be at least 2"),
            );
        }
    }
    let samples = u64::from(h.cells[0]) * u64::from(h.cells[1]);
    if samples > MAX_HEIGHTFIELD_SAMPLES {
        c.fail(
            "terrain.cells",
            format!("{samples} samples exceed the limit of {MAX_HEIGHTFIELD_SAMPLES}"),
        );
    }
    match &h.source {
        HeightfieldSource::File(path) => c.file("terrain.source.file", path),
        HeightfieldSource::Generator(g) => {
            c.range(
                "terrain.source.generator.rms_height_m",
                g.rms_height_m,
                0.0,
                MAX_ROUGHNESS_RMS_M,
            );
            c.positive(
                "terrain.source.generator.correlation_length_m",
                g.correlation_length_m,
            );
        }
    }
}

fn articulation(c: &mut Checks, key: &str, deg: f64, limits: &Limits) {
    let lim = limits.articulation_limit_deg;
    if c.finite(key, deg) && deg.abs() > lim {
        c.fail(
            key,
            format!("{} exceeds the articulation limit of ±{lim}", number(deg)),
        );
    }
}

fn manoeuvre(c: &mut Checks, m: &Manoeuvre, terrain: &TerrainConfig, limits: &Limits) {
    match m {
        Manoeuvre::DriveTurn(d) => {
            c.positive_at_most("manoeuvre.speed_m_s", d.speed_m_s, MAX_SPEED_M_S);
            c.positive("manoeuvre.accel_m_s2", d.accel_m_s2);
            c.positive("manoeuvre.jerk_m_s3", d.jerk_m_s3);
            articulation(c, "manoeuvre.articulation_deg", d.articulation_deg, limits);
            if d.articulation_deg < 0.0 {
                c.fail(
                    "manoeuvre.articulation_deg",
                    "is a magnitude; choose the direction with `turn`".into(),
                );
            }
            c.non_negative("manoeuvre.turn_start_s", d.turn_start_s);
            c.positive(
                "manoeuvre.articulation_rate_deg_s",
                d.articulation_rate_deg_s,
            );
            c.positive("manoeuvre.duration_s", d.duration_s);
            if d.turn_start_s >= d.duration_s {
                c.fail(
                    "manoeuvre.turn_start_s",
                    format!(
                        "{} must be before duration_s = {}",
                        d.turn_start_s, d.duration_s
                    ),
                );
            }
        }
        Manoeuvre::TiltTable(t) => {
            c.positive("manoeuvre.rate_deg_s", t.rate_deg_s);
            c.range("manoeuvre.max_tilt_deg", t.max_tilt_deg, 0.0, MAX_TILT_DEG);
            if t.max_tilt_deg <= terrain.slope_deg() {
                c.fail(
                    "manoeuvre.max_tilt_deg",
                    format!(
                        "{} must exceed the starting tilt terrain.slope_deg = {}",
                        t.max_tilt_deg,
                        terrain.slope_deg()
                    ),
                );
            }
            articulation(c, "manoeuvre.articulation_deg", t.articulation_deg, limits);
            c.non_negative("manoeuvre.settle_s", t.settle_s);
            if !matches!(terrain, TerrainConfig::Plane(_)) {
                c.fail(
                    "terrain.type",
                    "a tilt_table needs a `plane` terrain".into(),
                );
            }
        }
        Manoeuvre::SteadyCircle(s) => {
            articulation(c, "manoeuvre.articulation_deg", s.articulation_deg, limits);
            if s.articulation_deg == 0.0 {
                c.fail(
                    "manoeuvre.articulation_deg",
                    "0 drives a straight line, not a circle".into(),
                );
            }
            c.positive("manoeuvre.speed_ramp_m_s2", s.speed_ramp_m_s2);
            c.positive_at_most("manoeuvre.max_speed_m_s", s.max_speed_m_s, MAX_SPEED_M_S);
            c.non_negative("manoeuvre.settle_s", s.settle_s);
        }
        Manoeuvre::Park(p) => c.positive("manoeuvre.duration_s", p.duration_s),
    }
    // The length that follows from the keys together (a tilt table's sweep over its rate, a
    // circle's ramp to its top speed): infinite when a rate is tiny. NaN only follows from a key
    // reported above.
    let total = m.duration_s(terrain);
    if !total.is_nan() && total > MAX_DURATION_S {
        c.fail(
            "manoeuvre",
            if total < 1e9 {
                format!("the run would last {total:.1} s, more than {MAX_DURATION_S} s")
            } else {
                format!("the run would last {total:.3e} s, more than {MAX_DURATION_S} s")
            },
        );
    }
}
