//! Running a sweep: the cases of a shard or a selection, those already recorded skipped, the
//! rest on a pool of worker threads (one physics world per thread), each case's record written
//! as it finishes and the results table rewritten while that stays cheap; the tables and the
//! map at the end.

use super::progress::{self, Progress};
use super::record::{CaseRecord, CaseStatus};
use super::results::write_outputs;
use super::store::{
    FORMAT, Manifest, fingerprint, lock_dir, prepare_dir, read_manifest, read_records, record_path,
};
use super::table::{RESULTS_FILE, results_csv};
use super::{Case, Sweep, SweepRunError};
use crate::batch;
use rayon::prelude::*;
use sim::error_chain::ErrorChain;
use sim::metrics::{FIGURES, Status, figure};
use sim::record::write_atomically;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The K-th of N deterministic slices of a sweep: cases whose id ≡ K − 1 (mod N). Round robin,
/// so every slice gets a like share of the fast and the slow corners of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = SweepRunError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || SweepRunError::Shard(s.to_owned());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    pub fn holds(&self, id: usize) -> bool {
        id % self.count == self.index - 1
    }
}

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct Options {
    pub out_dir: PathBuf,
    /// Worker threads, each running one case at a time.
    pub jobs: usize,
    pub shard: Option<Shard>,
    /// Run only these cases, again if they are already recorded, keeping their run folders.
    pub only: Option<Vec<usize>>,
    /// Keep each case's run folder (time series, summary, resolved scenario) under `runs/`.
    pub keep_runs: bool,
    /// Run again the cases whose record says failed or error.
    pub retry_failed: bool,
    /// Stop after this many newly run cases (a time-boxed job; run again to go on).
    pub max_cases: Option<usize>,
    pub progress: Progress,
    /// Font for the map's text; the usual system fonts when `None`.
    pub font: Option<PathBuf>,
    /// Once set, no further case starts: those running finish and are recorded, the rest are
    /// left for a later run of the same sweep (an interrupt from a caller that embeds it).
    pub stop: Option<Arc<AtomicBool>>,
}

impl Options {
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            jobs: batch::default_jobs(),
            shard: None,
            only: None,
            keep_runs: false,
            retry_failed: false,
            max_cases: None,
            progress: Progress::Auto,
            font: None,
            stop: None,
        }
    }
}

/// The outcome of [`run`].
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// Cases of this shard (or selection).
    pub selected: usize,
    /// Run now.
    pub ran: usize,
    /// Already finished in the output folder.
    pub skipped: usize,
    /// Left for later by `max_cases` or by [`Options::stop`].
    pub left: usize,
    /// Among the cases run now: failed (diverged) and error (could not run).
    pub failed: usize,
    pub errors: usize,
    /// Among all the selected cases recorded in the folder, those run now and those run before:
    /// failed and error. A sweep run again over a folder with failures still reports them.
    pub recorded_failed: usize,
    pub recorded_errors: usize,
    /// Why the first selected case that could not run could not (by case id), if one could not.
    pub first_error: Option<(usize, String)>,
    pub wall_s: f64,
    /// Files written at the end.
    pub files: Vec<PathBuf>,
    /// Why the map was not drawn, if it was not.
    pub map_note: Option<String>,
}

/// Run the sweep into `opts.out_dir`, skipping cases already finished there.
///
/// The stages, in order: the cases selected (a shard or the ids asked for), probed for one that
/// loads, the folder claimed (fingerprint, lock, `sweep.json`), the cases already recorded
/// there set aside, the rest run on the pool, the tables and the map written, the outcome
/// counted.
pub fn run(sweep: &Sweep, opts: &Options) -> Result<SweepOutcome, SweepRunError> {
    let started = Instant::now();
    let cases = sweep.cases()?;
    let selected = select(&cases, opts)?;
    probe(sweep, &selected)?;
    let fp = fingerprint(sweep, &cases)?;
    let dir = &opts.out_dir;
    let _lock = lock_dir(dir)?;
    prepare_dir(dir, &manifest(sweep, &cases, &fp))?;
    let mut plan = resume(dir, &fp, &selected, opts)?;
    let done = std::mem::take(&mut plan.done);
    let state = run_pool(sweep, opts, &fp, &plan, done)?;
    let outputs = write_final_outputs(dir, &state.records, opts)?;
    Ok(outcome(&selected, &plan, &state, outputs, started))
}

/// The cases asked for by id (each must exist), or those of the shard (all without one).
fn select<'a>(cases: &'a [Case], opts: &Options) -> Result<Vec<&'a Case>, SweepRunError> {
    match &opts.only {
        Some(ids) => ids
            .iter()
            .map(|&id| {
                cases.get(id).ok_or(SweepRunError::NoSuchCase {
                    id,
                    count: cases.len(),
                })
            })
            .collect(),
        None => Ok(cases
            .iter()
            .filter(|c| opts.shard.is_none_or(|s| s.holds(c.id)))
            .collect()),
    }
}

/// A sweep none of whose cases loads is a wrong sweep file, not a set of failed cases. One
/// pass: stop at the first case that loads, keep the first error otherwise.
fn probe(sweep: &Sweep, selected: &[&Case]) -> Result<(), SweepRunError> {
    let mut first_err = None;
    for c in selected {
        match sweep.scenario(c) {
            Ok(_) => return Ok(()),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    match first_err {
        Some(e) => Err(SweepRunError::NoValidCase {
            file: sweep.file.clone(),
            message: ErrorChain(&e).to_string(),
        }),
        None => Ok(()),
    }
}

/// The folder's `sweep.json` for this sweep.
fn manifest(sweep: &Sweep, cases: &[Case], fp: &str) -> Manifest {
    Manifest {
        format: FORMAT,
        fingerprint: fp.to_owned(),
        case_count: cases.len(),
        sweep: sweep.clone(),
    }
}

/// What is left to run, and what the folder already holds.
struct Plan<'a> {
    /// The folder's records of this sweep, less those about to run again (taken by the pool).
    done: BTreeMap<usize, CaseRecord>,
    /// The cases to run now.
    todo: Vec<&'a Case>,
    /// Selected cases already recorded, not run again.
    skipped: usize,
    /// Selected cases left for later by `max_cases`.
    left: usize,
}

/// The folder's records read back: cases asked for by id run again (to look at their run
/// folders), failed ones again with `retry_failed`, others once; `max_cases` leaves the rest.
fn resume<'a>(
    dir: &Path,
    fp: &str,
    selected: &[&'a Case],
    opts: &Options,
) -> Result<Plan<'a>, SweepRunError> {
    let mut done = read_records(dir, fp)?;
    let is_done = |id: usize| {
        opts.only.is_none()
            && done
                .get(&id)
                .is_some_and(|r| !opts.retry_failed || r.status == CaseStatus::Ok)
    };
    let mut todo: Vec<&Case> = selected
        .iter()
        .copied()
        .filter(|c| !is_done(c.id))
        .collect();
    let skipped = selected.len() - todo.len();
    let left = opts.max_cases.map_or(0, |m| todo.len().saturating_sub(m));
    todo.truncate(todo.len() - left);
    if opts.retry_failed || opts.only.is_some() {
        for c in &todo {
            done.remove(&c.id);
        }
    }
    Ok(Plan {
        done,
        todo,
        skipped,
        left,
    })
}

/// Run the plan's cases on `opts.jobs` threads, each record written as it finishes and the
/// results table rewritten while that stays cheap; every record of the folder at the end.
fn run_pool(
    sweep: &Sweep,
    opts: &Options,
    fp: &str,
    plan: &Plan<'_>,
    done: BTreeMap<usize, CaseRecord>,
) -> Result<State, SweepRunError> {
    let dir = &opts.out_dir;
    let progress = progress::view(opts.progress, plan.todo.len(), plan.skipped);
    let state = Mutex::new(State {
        records: done,
        failed: 0,
        errors: 0,
        write_error: None,
        stopped: 0,
        last_write: Instant::now(),
        write_cost: std::time::Duration::ZERO,
    });
    let work = |case: &&Case| {
        if opts
            .stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::Relaxed))
        {
            let mut st = state
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            st.stopped += 1;
            return;
        }
        let record = run_case(sweep, case, fp, dir, opts.keep_runs || opts.only.is_some());
        let written = write_record(dir, &record);
        let mut st = state
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Err(e) = written {
            st.write_error.get_or_insert(e);
            return;
        }
        progress::finished(&progress, sweep, &record);
        st.add(record);
        st.rewrite_results_if_cheap(sweep, dir);
    };
    batch::in_pool(opts.jobs, || plan.todo.par_iter().for_each(work))?;
    progress.done();
    let st = state
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    match st.write_error {
        Some(e) => Err(e),
        None => Ok(st),
    }
}

/// `cases/NNNNNN.json`, replaced atomically.
fn write_record(dir: &Path, record: &CaseRecord) -> Result<(), SweepRunError> {
    let path = record_path(dir, record.case.id);
    serde_json::to_vec_pretty(record)
        .map_err(std::io::Error::other)
        .and_then(|bytes| write_atomically(&path, &bytes))
        .map_err(|source| SweepRunError::Write { path, source })
}

/// The tables and the map, from the description as stored, as a merge reads it, so the two
/// write the same bytes.
fn write_final_outputs(
    dir: &Path,
    records: &BTreeMap<usize, CaseRecord>,
    opts: &Options,
) -> Result<(Vec<PathBuf>, Option<String>), SweepRunError> {
    let stored = read_manifest(dir)?.sweep;
    write_outputs(dir, &stored, records, opts.font.as_deref())
}

/// The counts of the outcome (of the cases run now, and of every selected case recorded), the
/// files written and the time it took.
fn outcome(
    selected: &[&Case],
    plan: &Plan<'_>,
    st: &State,
    (files, map_note): (Vec<PathBuf>, Option<String>),
    started: Instant,
) -> SweepOutcome {
    let recorded = || selected.iter().filter_map(|c| st.records.get(&c.id));
    let count = |status| recorded().filter(|r| r.status == status).count();
    let first_error = recorded()
        .find(|r| r.status == CaseStatus::Error)
        .map(|r| (r.case.id, r.error.clone().unwrap_or_default()));
    SweepOutcome {
        recorded_failed: count(CaseStatus::Failed),
        recorded_errors: count(CaseStatus::Error),
        first_error,
        selected: selected.len(),
        ran: plan.todo.len() - st.stopped,
        skipped: plan.skipped,
        left: plan.left + st.stopped,
        failed: st.failed,
        errors: st.errors,
        wall_s: started.elapsed().as_secs_f64(),
        files,
        map_note,
    }
}

struct State {
    records: BTreeMap<usize, CaseRecord>,
    failed: usize,
    errors: usize,
    write_error: Option<SweepRunError>,
    /// Cases not started because [`Options::stop`] was set.
    stopped: usize,
    /// When `results.csv` was last rewritten, and how long that took.
    last_write: Instant,
    write_cost: std::time::Duration,
}

impl State {
    /// A case's record, counted by its status.
    fn add(&mut self, record: CaseRecord) {
        match record.status {
            CaseStatus::Ok => {}
            CaseStatus::Failed => self.failed += 1,
            CaseStatus::Error => self.errors += 1,
        }
        self.records.insert(record.case.id, record);
    }

    /// The table after every case, unless rewriting it has become dear (a sweep of many
    /// thousand cases): then at most a tenth of the time goes to it. The records are the
    /// truth either way, and the table is whole at the end.
    fn rewrite_results_if_cheap(&mut self, sweep: &Sweep, dir: &Path) {
        if self.last_write.elapsed() < self.write_cost * 10 {
            return;
        }
        let began = Instant::now();
        let csv = results_csv(sweep, &self.records);
        let path = dir.join(RESULTS_FILE);
        if let Err(source) = write_atomically(&path, csv.as_bytes()) {
            self.write_error
                .get_or_insert(SweepRunError::Write { path, source });
        }
        self.write_cost = began.elapsed();
        self.last_write = Instant::now();
    }
}

/// Run one case into `dir/runs/NNNNNN` and make its record.
fn run_case(sweep: &Sweep, case: &Case, fp: &str, dir: &Path, keep: bool) -> CaseRecord {
    let started = Instant::now();
    let mut record = CaseRecord {
        fingerprint: fp.to_owned(),
        case: case.clone(),
        status: CaseStatus::Error,
        error: None,
        rollover: None,
        figures: FIGURES.iter().map(|f| ((*f).to_owned(), None)).collect(),
        result_hash: None,
        wall_s: 0.0,
    };
    let run_dir = dir.join("runs").join(format!("{:06}", case.id));
    match sweep.scenario(case) {
        Err(e) => record.error = Some(ErrorChain(&e).to_string()),
        Ok(scenario) => match batch::run_one(&sweep.base, &scenario, &run_dir) {
            Err(e) => record.error = Some(e),
            Ok(summary) => {
                record.status = if summary.status == Status::Failed {
                    CaseStatus::Failed
                } else {
                    CaseStatus::Ok
                };
                record.error = summary.failure.clone();
                record.rollover = Some(summary.rollover);
                for f in FIGURES {
                    record
                        .figures
                        .insert((*f).to_owned(), figure(&summary, f).flatten());
                }
                record.result_hash = summary.result_hash.clone();
            }
        },
    }
    if !keep {
        let _ = std::fs::remove_dir_all(&run_dir); // the case's own scratch folder
    }
    record.wall_s = started.elapsed().as_secs_f64();
    record
}
