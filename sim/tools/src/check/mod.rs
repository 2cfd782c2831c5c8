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
use serde::Serialize;
use sim::metrics::{Status, Summary, figure};
use sim::scenario::{Bound, Expect, Scenario};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a check could not start or finish: the input is wrong (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error(transparent)]
    Batch(#[from] BatchError),
    #[error("writing {}: {source}", path.display())]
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
}

impl Options {
    /// One job per core, outputs under `out_dir`, golden traces compared.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            jobs: batch::default_jobs(),
            out_dir: out_dir.into(),
            update_golden: false,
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
}

/// The outcome of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioOutcome {
    pub file: String,
    pub name: String,
    pub verdict: Verdict,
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
    /// The first failing figure against its bound, for the one-line summary.
    pub fn first_failure(&self) -> Option<String> {
        if let Some(p) = &self.problem {
            return Some(p.clone());
        }
        if let Some(c) = self.checks.iter().find(|c| !c.passed) {
            let actual = c
                .actual
                .as_ref()
                .map_or_else(|| "none".to_owned(), ToString::to_string);
            return Some(format!("{} = {actual}, expected {}", c.figure, c.expected));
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

    /// One line per scenario: verdict, file, name, the failing figure, wall time.
    pub fn lines(&self) -> Vec<String> {
        self.scenarios
            .iter()
            .map(|s| {
                let verdict = match s.verdict {
                    Verdict::Pass => "pass ",
                    Verdict::Fail => "FAIL ",
                    Verdict::Error => "ERROR",
                };
                let why = s
                    .first_failure()
                    .filter(|_| s.verdict != Verdict::Pass)
                    .map(|w| format!("  {w}"))
                    .unwrap_or_default();
                let updated = s
                    .golden_updated
                    .as_ref()
                    .map(|g| format!("  (golden trace rewritten: {g})"))
                    .unwrap_or_default();
                format!(
                    "{verdict} {}  [{}]{why}{updated}  {:.2} s",
                    s.file, s.name, s.wall_s
                )
            })
            .collect()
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
    let outcomes = batch::map(&with, opts.jobs, |(file, s)| check_one(file, s, opts))?;
    let count = |v: Verdict| outcomes.iter().filter(|o| o.verdict == v).count();
    Ok(CheckOutcome {
        passed: count(Verdict::Pass),
        failed: count(Verdict::Fail),
        errors: count(Verdict::Error),
        without_expectations: without
            .iter()
            .map(|(f, _)| f.display().to_string())
            .collect(),
        scenarios: outcomes,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Run one scenario and judge it.
pub fn check_one(file: &Path, scenario: &Scenario, opts: &Options) -> ScenarioOutcome {
    let started = Instant::now();
    let mut outcome = ScenarioOutcome {
        file: file.display().to_string(),
        name: scenario.name.clone(),
        verdict: Verdict::Error,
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
        });
    }
    for (name, bound) in expect.bounds() {
        let actual = figure(summary, name).flatten();
        out.push(FigureCheck {
            figure: name.to_owned(),
            expected: bound.to_string(),
            actual: actual.map(number),
            passed: Bound::holds(bound, actual),
        });
    }
    out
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
    .map_err(|e| format!("{}: {e}", file.display()))?;
    if update {
        let text = golden::render(&run, &file.display().to_string());
        sim::record::write_atomically(&spec.file, text.as_bytes())
            .map_err(|e| format!("{}: {e}", file.display()))?;
        return Ok(GoldenStep::Updated(spec.file.display().to_string()));
    }
    let reference = golden::read(&spec.file).map_err(|e| format!("{}: {e}", file.display()))?;
    golden::compare(spec, &run, &reference)
        .map(GoldenStep::Compared)
        .map_err(|e| format!("{}: {e}", file.display()))
}
