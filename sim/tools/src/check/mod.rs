//! The rollover regression harness behind `chassis-sim check`: find scenario files, run every
//! one that has an `[expect]` table (in parallel, one physics world per thread), compare its
//! summary with the bounds and its time series with the golden trace, and report.
//!
//! ```no_run
//! use sim_tools::{batch, check::{self, Options}};
//! let files = batch::discover(&["scenarios".into()]).expect("paths exist");
//! let scenarios = batch::load_all(&files).expect("valid scenarios");
//! let outcome = check::run_all(&scenarios, &Options::new("check-report")).expect("threads");
//! check::write_reports(&outcome, std::path::Path::new("check-report")).expect("written");
//! std::process::exit(outcome.exit_code());
//! ```
//!
//! Results are in the order of the files (sorted paths), whatever order the threads finish in,
//! and wall times are kept in fields of their own (`wall_s`, JUnit's `time`), so two checks of
//! the same tree give identical reports apart from those.

mod files;
pub mod golden;

pub use files::{JSON_FILE, JUNIT_FILE, junit_xml, write_reports};

use crate::batch::{self, BatchError};
use crate::progress::{Progress, ProgressView};
use serde::Serialize;
use sim::error_chain::ErrorChain;
use sim::metrics::{Status, Summary, figure};
use sim::scenario::{Bound, BoundKind, Expect, Scenario};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a check could not start or finish: the input is wrong (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error(transparent)]
    Batch(#[from] BatchError),
    #[error("writing {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// How to check.
#[derive(Debug, Clone)]
pub struct Options {
    /// Worker threads, each running one scenario at a time.
    pub jobs: usize,
    /// Where each run's outputs go, one folder per scenario (`<dir>/runs/...`).
    pub out_dir: PathBuf,
    /// Rewrite golden traces from this run instead of comparing.
    pub update_golden: bool,
    /// A line (or on a terminal, a bar) as each scenario finishes.
    pub progress: Progress,
}

impl Options {
    /// One job per core, outputs under `out_dir`, golden traces compared, no progress shown.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            jobs: batch::default_jobs(),
            out_dir: out_dir.into(),
            update_golden: false,
            progress: Progress::Quiet,
        }
    }
}

/// The verdict on one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every expectation held.
    Pass,
    /// An expectation failed, or the run diverged.
    Fail,
    /// The scenario could not be checked: bad input found only when running it (a chassis file,
    /// a golden file, a channel name).
    Error,
}

/// One figure against its bound.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureCheck {
    pub figure: String,
    /// The bound as written: `> 0.1`, `40.04 ± 0.5`, `none`, `false`.
    pub expected: String,
    /// The run's value (`null` when the summary has none).
    pub actual: Option<serde_json::Value>,
    pub passed: bool,
    /// How far inside the bound the value is, in the figure's unit (negative outside); `null`
    /// for `rollover`, `none` and `some`.
    pub margin: Option<f64>,
    /// The margin over the bound's scale (its tolerance, or its largest edge), which ranks the
    /// tightest bound of a scenario.
    #[serde(skip)]
    pub relative_margin: Option<f64>,
}

impl FigureCheck {
    /// `rollover_time_s = 14.75, expected > 14.4 (margin 0.35)`.
    /// Numbers to four significant figures (whole numbers from 1000 up): `check.json` keeps
    /// them whole.
    pub fn describe(&self) -> String {
        let actual = match &self.actual {
            None => "none".to_owned(),
            Some(serde_json::Value::Number(n)) => n.as_f64().map_or_else(|| n.to_string(), short),
            Some(v) => v.to_string(),
        };
        let margin = self
            .margin
            .map(|m| format!(" (margin {})", short(m)))
            .unwrap_or_default();
        format!(
            "{} = {actual}, expected {}{margin}",
            self.figure, self.expected
        )
    }
}

/// The outcome of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioOutcome {
    pub file: String,
    pub name: String,
    pub verdict: Verdict,
    /// Where the bounds come from (the `[expect]` table's `kind`).
    pub kind: BoundKind,
    pub checks: Vec<FigureCheck>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub golden: Option<golden::GoldenOutcome>,
    /// A golden file rewritten by `--update-golden`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub golden_updated: Option<String>,
    /// Why the scenario could not be checked, or how its run failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
    /// The run's time-series hash.
    pub result_hash: Option<String>,
    /// Wall time of the run, s (differs between checks; everything else does not).
    pub wall_s: f64,
}

impl ScenarioOutcome {
    /// One line: verdict, file, name, the kind of bounds, the failing figure (or, when every
    /// bound held, the tightest with its margin), the golden trace, wall time.
    pub fn line(&self) -> String {
        format!("{}  {:.2} s", self.verdict_line(), self.wall_s)
    }

    /// [`ScenarioOutcome::line`] without the wall time.
    pub fn verdict_line(&self) -> String {
        let verdict = match self.verdict {
            Verdict::Pass => "pass ",
            Verdict::Fail => "FAIL ",
            Verdict::Error => "ERROR",
        };
        let why = match self.verdict {
            Verdict::Pass => self
                .tightest()
                .map(|c| format!("; tightest {}", c.describe()))
                .unwrap_or_default(),
            _ => self
                .first_failure()
                .map(|w| format!("; {w}"))
                .unwrap_or_default(),
        };
        let golden = match &self.golden {
            Some(g) if g.passed => "; golden trace matches",
            _ => "",
        };
        let updated = self
            .golden_updated
            .as_ref()
            .map(|g| format!("; golden trace rewritten: {g}"))
            .unwrap_or_default();
        format!(
            "{verdict} {}  [{}]  {}{why}{golden}{updated}",
            self.file,
            self.name,
            self.kind.name(),
        )
    }

    /// The bound with the least relative margin.
    pub fn tightest(&self) -> Option<&FigureCheck> {
        self.checks
            .iter()
            .filter(|c| c.relative_margin.is_some())
            .min_by(|a, b| {
                let key = |c: &FigureCheck| c.relative_margin.unwrap_or(f64::INFINITY);
                key(a).total_cmp(&key(b))
            })
    }

    /// The first failing figure against its bound, for the one-line summary.
    pub fn first_failure(&self) -> Option<String> {
        if let Some(p) = &self.problem {
            return Some(p.clone());
        }
        if let Some(c) = self.checks.iter().find(|c| !c.passed) {
            return Some(c.describe());
        }
        let g = self.golden.as_ref().filter(|g| !g.passed)?;
        Some(format!(
            "golden trace: {} ({} disagreements)",
            g.mismatches.first().cloned().unwrap_or_default(),
            g.mismatch_count
        ))
    }
}

/// The outcome of a whole check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckOutcome {
    pub scenarios: Vec<ScenarioOutcome>,
    /// Files read and validated but without an `[expect]` table, so not run.
    pub without_expectations: Vec<String>,
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    /// Wall time of the whole check, s.
    pub wall_s: f64,
}

impl CheckOutcome {
    /// 0 all pass, 1 an expectation failed, 2 a scenario could not be checked.
    pub fn exit_code(&self) -> i32 {
        if self.errors > 0 {
            2
        } else if self.failed > 0 {
            1
        } else {
            0
        }
    }

    /// One line per scenario, see [`ScenarioOutcome::line`].
    pub fn lines(&self) -> Vec<String> {
        self.scenarios.iter().map(ScenarioOutcome::line).collect()
    }
}

/// Run every scenario that has expectations, `opts.jobs` at a time. Results keep the input order.
pub fn run_all(
    scenarios: &[(PathBuf, Scenario)],
    opts: &Options,
) -> Result<CheckOutcome, CheckError> {
    let started = Instant::now();
    let (with, without): (Vec<_>, Vec<_>) = scenarios
        .iter()
        .partition(|(_, s)| s.expect.as_ref().is_some_and(|e| !e.is_empty()));
    let view = ProgressView::new(opts.progress, with.len(), "scenarios");
    let outcomes = batch::map(&with, opts.jobs, |(file, s)| {
        let outcome = check_one(file, s, opts);
        view.finished(&outcome.verdict_line(), outcome.wall_s);
        outcome
    });
    view.done();
    let outcomes = outcomes?;
    let count = |v: Verdict| outcomes.iter().filter(|o| o.verdict == v).count();
    Ok(CheckOutcome {
        passed: count(Verdict::Pass),
        failed: count(Verdict::Fail),
        errors: count(Verdict::Error),
        without_expectations: without
            .iter()
            .map(|(f, _)| batch::shown(f).display().to_string())
            .collect(),
        scenarios: outcomes,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Run one scenario and judge it.
pub fn check_one(file: &Path, scenario: &Scenario, opts: &Options) -> ScenarioOutcome {
    let started = Instant::now();
    let mut outcome = ScenarioOutcome {
        file: batch::shown(file).display().to_string(),
        name: scenario.name.clone(),
        verdict: Verdict::Error,
        kind: scenario.expect.as_ref().map(|e| e.kind).unwrap_or_default(),
        checks: Vec::new(),
        golden: None,
        golden_updated: None,
        problem: None,
        result_hash: None,
        wall_s: 0.0,
    };
    let expect = scenario.expect.clone().unwrap_or_default();
    let dir = batch::run_dir(&opts.out_dir, file);
    match batch::run_one(file, scenario, &dir) {
        Err(problem) => outcome.problem = Some(problem),
        Ok(summary) => {
            outcome.result_hash = summary.result_hash.clone();
            outcome.checks = judge(&expect, &summary);
            outcome.verdict = Verdict::Pass;
            if summary.status == Status::Failed {
                outcome.verdict = Verdict::Fail;
                outcome.problem = Some(format!(
                    "the run failed: {}",
                    summary.failure.clone().unwrap_or_default()
                ));
            }
            if outcome.checks.iter().any(|c| !c.passed) {
                outcome.verdict = Verdict::Fail;
            }
            // A failed run's trace is neither compared nor ever written as the golden one.
            if let Some(g) = expect
                .golden
                .as_ref()
                .filter(|_| summary.status != Status::Failed)
            {
                match golden_step(file, g, &dir, opts.update_golden) {
                    Err(problem) => {
                        outcome.verdict = Verdict::Error;
                        outcome.problem = Some(problem);
                    }
                    Ok(GoldenStep::Updated(path)) => outcome.golden_updated = Some(path),
                    Ok(GoldenStep::Compared(g)) => {
                        if !g.passed && outcome.verdict == Verdict::Pass {
                            outcome.verdict = Verdict::Fail;
                        }
                        outcome.golden = Some(g);
                    }
                }
            }
        }
    }
    outcome.wall_s = started.elapsed().as_secs_f64();
    outcome
}

/// Every bound of `expect` against the summary, `rollover` first, then in figure order.
pub fn judge(expect: &Expect, summary: &Summary) -> Vec<FigureCheck> {
    let mut out = Vec::new();
    if let Some(r) = expect.rollover {
        out.push(FigureCheck {
            figure: "rollover".into(),
            expected: r.to_string(),
            actual: Some(serde_json::Value::Bool(summary.rollover)),
            passed: summary.rollover == r,
            margin: None,
            relative_margin: None,
        });
    }
    for (name, bound) in expect.bounds() {
        let actual = figure(summary, name).flatten();
        out.push(FigureCheck {
            figure: name.to_owned(),
            expected: bound.to_string(),
            actual: actual.map(number),
            passed: Bound::holds(bound, actual),
            margin: bound.margin(actual),
            relative_margin: bound.margin(actual).map(|m| m / bound.scale()),
        });
    }
    out
}

/// `x` to four significant figures, trailing zeros dropped; whole from 1000 up.
fn short(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return x.to_string();
    }
    if x.abs() >= 1000.0 {
        return format!("{x:.0}");
    }
    let decimals = (3 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

fn number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

enum GoldenStep {
    Updated(String),
    Compared(golden::GoldenOutcome),
}

fn golden_step(
    file: &Path,
    spec: &sim::scenario::Golden,
    run_dir: &Path,
    update: bool,
) -> Result<GoldenStep, String> {
    let run = golden::decimate(
        &run_dir.join(sim::record::TIMESERIES_FILE),
        &spec.channels,
        spec.every_s,
    )
    .map_err(|e| format!("{}: {}", batch::shown(file).display(), ErrorChain(&e)))?;
    if update {
        let text = golden::render(&run, &batch::shown(file).display().to_string());
        sim::record::write_atomically(&spec.file, text.as_bytes())
            .map_err(|e| format!("{}: {}", batch::shown(file).display(), ErrorChain(&e)))?;
        return Ok(GoldenStep::Updated(
            batch::shown(&spec.file).display().to_string(),
        ));
    }
    let reference = golden::read(&spec.file)
        .map_err(|e| format!("{}: {}", batch::shown(file).display(), ErrorChain(&e)))?;
    golden::compare(spec, &run, &reference)
        .map(GoldenStep::Compared)
        .map_err(|e| format!("{}: {}", batch::shown(file).display(), ErrorChain(&e)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::scenario::RangeBound;

    fn range(r: RangeBound) -> Bound {
        Bound::Range(r)
    }

    #[test]
    fn a_margin_is_the_distance_to_the_nearest_edge() {
        let both = range(RangeBound {
            gt: Some(8.0),
            lt: Some(12.9),
            ..RangeBound::default()
        });
        assert_eq!(
            both.margin(Some(11.88)).map(|m| (m * 100.0).round()),
            Some(102.0)
        );
        assert_eq!(
            both.margin(Some(13.0)).map(|m| (m * 10.0).round()),
            Some(-1.0)
        );
        assert_eq!(both.margin(None), None);
        let tol = range(RangeBound {
            value: Some(40.04),
            tol: Some(0.5),
            ..RangeBound::default()
        });
        assert_eq!(
            tol.margin(Some(39.94)).map(|m| (m * 100.0).round()),
            Some(40.0)
        );
        assert_eq!(tol.scale(), 0.5);
        assert_eq!(Bound::Absent.margin(Some(1.0)), None);
    }

    #[test]
    fn the_line_names_the_kind_and_the_tightest_bound() {
        let mut summary = Summary::new();
        summary.complete();
        summary.min_index = Some(0.164_682_028);
        summary.max_cylinder_force_n = Some(7633.47);
        let expect: Expect = toml::from_str(
            "kind = \"validation\"\nmin_index = { gt = 0.08 }\n\
             max_cylinder_force_n = { lt = 70000 }\n",
        )
        .expect("an expect table");
        let outcome = ScenarioOutcome {
            file: "scenarios/x.toml".into(),
            name: "x".into(),
            verdict: Verdict::Pass,
            kind: expect.kind,
            checks: judge(&expect, &summary),
            golden: None,
            golden_updated: None,
            problem: None,
            result_hash: None,
            wall_s: 1.234,
        };
        // min_index is 106 % of its bound inside it, the force 89 %: the force is tightest.
        assert_eq!(
            outcome.line(),
            "pass  scenarios/x.toml  [x]  validation; tightest max_cylinder_force_n = 7633, \
             expected < 70000 (margin 62367)  1.23 s"
        );
        assert_eq!(short(0.001_878_438), "0.001878");
        assert_eq!(short(14.75), "14.75");
        assert_eq!(short(1.0), "1");
    }
}
