//! Running a sweep: the cases of a shard or a selection, those already recorded skipped, the
//! rest on a pool of worker threads (one physics world per thread), each case's record written
//! as it finishes and the results table rewritten while that stays cheap; the tables and the
//! map at the end.

use super::progress::{self, Progress};
use super::record::{CaseRecord, CaseStatus};
use super::results::{RESULTS_FILE, results_csv, write_outputs};
use super::store::{
    FORMAT, Manifest, fingerprint, lock_dir, prepare_dir, read_manifest, read_records, record_path,
};
use super::{Case, Sweep, SweepRunError};
use crate::batch;
use rayon::prelude::*;
use sim::error_chain::ErrorChain;
use sim::metrics::{FIGURES, Status, figure};
use sim::record::write_atomically;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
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
    /// Left for later by `max_cases`.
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
pub fn run(sweep: &Sweep, opts: &Options) -> Result<SweepOutcome, SweepRunError> {
    let started = Instant::now();
    let cases = sweep.cases()?;
    let selected: Vec<&Case> = match &opts.only {
        Some(ids) => {
            let mut picked = Vec::new();
            for &id in ids {
                let c = cases.get(id).ok_or(SweepRunError::NoSuchCase {
                    id,
                    count: cases.len(),
                })?;
                picked.push(c);
            }
            picked
        }
        None => cases
            .iter()
            .filter(|c| opts.shard.is_none_or(|s| s.holds(c.id)))
            .collect(),
    };
    // A sweep none of whose cases loads is a wrong sweep file, not a set of failed cases.
    // One pass: stop at the first case that loads, keep the first error otherwise.
    let mut first_err = None;
    for c in &selected {
        match sweep.scenario(c) {
            Ok(_) => {
                first_err = None;
                break;
            }
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    if let Some(e) = first_err {
        return Err(SweepRunError::NoValidCase {
            file: sweep.file.clone(),
            message: ErrorChain(&e).to_string(),
        });
    }
    let fp = fingerprint(sweep, &cases)?;
    let manifest = Manifest {
        format: FORMAT,
        fingerprint: fp.clone(),
        case_count: cases.len(),
        sweep: sweep.clone(),
    };
    let dir = &opts.out_dir;
    let _lock = lock_dir(dir)?;
    prepare_dir(dir, &manifest)?;

    let mut done = read_records(dir, &fp)?;
    // Cases asked for by id run again (to look at their run folders); others run once.
    let is_done = |id: usize, done: &BTreeMap<usize, CaseRecord>| {
        opts.only.is_none()
            && done
                .get(&id)
                .is_some_and(|r| !opts.retry_failed || r.status == CaseStatus::Ok)
    };
    let mut todo: Vec<&Case> = selected
        .iter()
        .copied()
        .filter(|c| !is_done(c.id, &done))
        .collect();
    let skipped = selected.len() - todo.len();
    let left = opts.max_cases.map_or(0, |m| todo.len().saturating_sub(m));
    todo.truncate(todo.len() - left);
    if opts.retry_failed || opts.only.is_some() {
        for c in &todo {
            done.remove(&c.id);
        }
    }

    let progress = progress::view(opts.progress, todo.len(), skipped);
    let state = Mutex::new(State {
        records: done,
        failed: 0,
        errors: 0,
        write_error: None,
        last_write: Instant::now(),
        write_cost: std::time::Duration::ZERO,
    });
    let work = |case: &&Case| {
        let record = run_case(sweep, case, &fp, dir, opts.keep_runs || opts.only.is_some());
        let path = record_path(dir, case.id);
        let written = serde_json::to_vec_pretty(&record)
            .map_err(std::io::Error::other)
            .and_then(|bytes| write_atomically(&path, &bytes));
        let mut st = state
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Err(source) = written {
            st.write_error
                .get_or_insert(SweepRunError::Write { path, source });
            return;
        }
        match record.status {
            CaseStatus::Ok => {}
            CaseStatus::Failed => st.failed += 1,
            CaseStatus::Error => st.errors += 1,
        }
        progress::finished(&progress, sweep, &record);
        st.records.insert(case.id, record);
        // The table after every case, unless rewriting it has become dear (a sweep of many
        // thousand cases): then at most a tenth of the time goes to it. The records are the
        // truth either way, and the table is whole at the end.
        if st.last_write.elapsed() >= st.write_cost * 10 {
            let began = Instant::now();
            let csv = results_csv(sweep, &st.records);
            let path = dir.join(RESULTS_FILE);
            if let Err(source) = write_atomically(&path, csv.as_bytes()) {
                st.write_error
                    .get_or_insert(SweepRunError::Write { path, source });
            }
            st.write_cost = began.elapsed();
            st.last_write = Instant::now();
        }
    };
    batch::in_pool(opts.jobs, || todo.par_iter().for_each(work))?;
    progress.done();

    let st = state
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(e) = st.write_error {
        return Err(e);
    }
    // From the description as stored, as a merge reads it, so the two write the same bytes.
    let stored = read_manifest(dir)?.sweep;
    let (files, map_note) = write_outputs(dir, &stored, &st.records, opts.font.as_deref())?;
    let recorded = || selected.iter().filter_map(|c| st.records.get(&c.id));
    let count = |status| recorded().filter(|r| r.status == status).count();
    let first_error = recorded()
        .find(|r| r.status == CaseStatus::Error)
        .map(|r| (r.case.id, r.error.clone().unwrap_or_default()));
    Ok(SweepOutcome {
        recorded_failed: count(CaseStatus::Failed),
        recorded_errors: count(CaseStatus::Error),
        first_error,
        selected: selected.len(),
        ran: todo.len(),
        skipped,
        left,
        failed: st.failed,
        errors: st.errors,
        wall_s: started.elapsed().as_secs_f64(),
        files,
        map_note,
    })
}

struct State {
    records: BTreeMap<usize, CaseRecord>,
    failed: usize,
    errors: usize,
    write_error: Option<SweepRunError>,
    /// When `results.csv` was last rewritten, and how long that took.
    last_write: Instant,
    write_cost: std::time::Duration,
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
