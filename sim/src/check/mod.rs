//! The rollover regression harness behind `chassis-sim check`: find scenario files, run every
//! one that has an `[expect]` table (in parallel, one physics world per thread), compare its
//! summary with the bounds and its time series with the golden trace, and report.
//!
//! ```no_run
//! use sim::check::{self, Options};
//! let files = check::discover(&["scenarios".into()]).expect("paths exist");
//! let scenarios = check::load_all(&files).expect("valid scenarios");
//! let report = check::run_all(&scenarios, &Options::new("check-report"));
//! check::write_reports(&report, std::path::Path::new("check-report")).expect("written");
//! std::process::exit(report.exit_code());
//! ```
//!
//! Results are in the order of the files (sorted paths), whatever order the threads finish in,
//! and wall times are kept in fields of their own (`wall_s`, JUnit's `time`), so two checks of
//! the same tree give identical reports apart from those.

pub mod golden;
mod report;

pub use report::{JSON_FILE, JUNIT_FILE, junit_xml, write_reports};

use crate::metrics::{Status, Summary};
use crate::scenario::{Bound, Expect, Limits, Scenario, ScenarioError, figure};
use chassis_model::Chassis;
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Why a check could not start: the input is wrong (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error("{}: no such file or folder", .0.display())]
    NoSuchPath(PathBuf),
    #[error("{}: cannot list the folder: {source}", path.display())]
    List {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
    Scenarios(Vec<ScenarioError>),
    #[error("writing {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot start {jobs} worker threads: {message}")]
    Threads { jobs: usize, message: String },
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
            jobs: std::thread::available_parallelism().map_or(1, usize::from),
            out_dir: out_dir.into(),
            update_golden: false,
        }
    }
}

/// Every `.toml` file under `paths` (files as given, folders recursively), sorted, each once.
/// Sweep files (`*.sweep.toml`) found in folders are not scenarios and are left out. Folders of
/// results are skipped: a check's report folder (it holds `check.json`) and a run's
/// output folder (it holds `summary.json`, beside the resolved `scenario.toml` of the run).
pub fn discover(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CheckError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_file() {
            files.push(p.clone());
        } else if p.is_dir() {
            walk(p, &mut files)?;
        } else {
            return Err(CheckError::NoSuchPath(p.clone()));
        }
    }
    files.sort();
    files.dedup();
    Ok(files)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), CheckError> {
    if dir.join(report::JSON_FILE).is_file() || dir.join(crate::record::SUMMARY_FILE).is_file() {
        return Ok(());
    }
    let list = |source| CheckError::List {
        path: dir.to_path_buf(),
        source,
    };
    let mut entries = std::fs::read_dir(dir)
        .map_err(list)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(list)?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            walk(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "toml") && !is_sweep_file(&path) {
            out.push(path);
        }
    }
    Ok(())
}

/// A sweep file (`*.sweep.toml`, read by `chassis-sim sweep`), not a scenario.
pub fn is_sweep_file(path: &Path) -> bool {
    path.file_name()
        .is_some_and(|n| n.to_string_lossy().ends_with(crate::sweep::FILE_SUFFIX))
}

/// Load and validate every file; all errors are reported together.
pub fn load_all(files: &[PathBuf]) -> Result<Vec<(PathBuf, Scenario)>, CheckError> {
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        match Scenario::load(f, &[]) {
            Ok(s) => ok.push((f.clone(), s)),
            Err(e) => errors.push(e),
        }
    }
    if errors.is_empty() {
        Ok(ok)
    } else {
        Err(CheckError::Scenarios(errors))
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
pub struct Report {
    pub scenarios: Vec<ScenarioOutcome>,
    /// Files read and validated but without an `[expect]` table, so not run.
    pub without_expectations: Vec<String>,
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    /// Wall time of the whole check, s.
    pub wall_s: f64,
}

impl Report {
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
pub fn run_all(scenarios: &[(PathBuf, Scenario)], opts: &Options) -> Report {
    let started = Instant::now();
    let (with, without): (Vec<_>, Vec<_>) = scenarios
        .iter()
        .partition(|(_, s)| s.expect.as_ref().is_some_and(|e| !e.is_empty()));
    let work = || -> Vec<ScenarioOutcome> {
        with.par_iter()
            .map(|(file, s)| check_one(file, s, opts))
            .collect()
    };
    let outcomes = match rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
    {
        Ok(pool) => pool.install(work),
        // No threads to be had: run them one after the other.
        Err(_) => with.iter().map(|(f, s)| check_one(f, s, opts)).collect(),
    };
    let count = |v: Verdict| outcomes.iter().filter(|o| o.verdict == v).count();
    Report {
        passed: count(Verdict::Pass),
        failed: count(Verdict::Fail),
        errors: count(Verdict::Error),
        without_expectations: without
            .iter()
            .map(|(f, _)| f.display().to_string())
            .collect(),
        scenarios: outcomes,
        wall_s: started.elapsed().as_secs_f64(),
    }
}

/// The folder of one scenario's run outputs: its path with separators made plain.
pub fn run_dir(opts: &Options, file: &Path) -> PathBuf {
    let flat: String = file
        .display()
        .to_string()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    opts.out_dir
        .join("runs")
        .join(flat.trim_start_matches(['_', '.']))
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
    let dir = run_dir(opts, file);
    match run_scenario(file, scenario, &dir) {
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

/// Load the chassis, fit the scenario to it, build the controller and run.
pub(crate) fn run_scenario(
    file: &Path,
    scenario: &Scenario,
    dir: &Path,
) -> Result<Summary, String> {
    let chassis = match &scenario.chassis {
        Some(p) => Chassis::load(p),
        None => Chassis::default_asset(),
    }
    .map_err(|e| format!("{}: the chassis: {e}", file.display()))?;
    let (lo, hi) = chassis.waist_axes()[0].range_deg();
    scenario
        .validate_with(&Limits {
            articulation_limit_deg: hi.min(-lo),
        })
        .map_err(|problems| {
            let list: Vec<String> = problems
                .iter()
                .map(|p| format!("{}: {p}", file.display()))
                .collect();
            format!(
                "does not fit the chassis {}: {}",
                chassis.source(),
                list.join("; ")
            )
        })?;
    let base = file.parent().unwrap_or(Path::new("."));
    let controller = scenario
        .controller
        .build(base)
        .map_err(|e| format!("{}: the controller: {e}", file.display()))?;
    crate::run::run(scenario, &chassis, controller, dir).map_err(|e| e.to_string())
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
    spec: &crate::scenario::Golden,
    run_dir: &Path,
    update: bool,
) -> Result<GoldenStep, String> {
    let run = golden::decimate(
        &run_dir.join(crate::record::TIMESERIES_FILE),
        &spec.channels,
        spec.every_s,
    )
    .map_err(|e| format!("{}: {e}", file.display()))?;
    if update {
        let text = golden::render(&run, &file.display().to_string());
        crate::record::write_atomically(&spec.file, text.as_bytes())
            .map_err(|e| format!("{}: {e}", file.display()))?;
        return Ok(GoldenStep::Updated(spec.file.display().to_string()));
    }
    let reference = golden::read(&spec.file).map_err(|e| format!("{}: {e}", file.display()))?;
    golden::compare(spec, &run, &reference)
        .map(GoldenStep::Compared)
        .map_err(|e| format!("{}: {e}", file.display()))
}
