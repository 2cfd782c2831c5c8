//! Sweeps and Monte-Carlo studies behind `chassis-sim sweep` and `chassis-sim merge`: a base
//! scenario run over a grid of overrides (and random draws), one physics world per thread.
//!
//! The output folder:
//!
//! ```text
//! sweep.json      the sweep (axes, labels, samples, map) and its fingerprint
//! cases/NNNNNN.json   one record per finished case, written atomically when it finishes
//! results.csv     one row per finished case, in case order, rewritten atomically after each
//!                 (in a sweep of many thousand cases, as often as costs a tenth of the time)
//! summary.md      counts, the figure over the map's axes, the critical boundary, failures
//! map.png         the heat map of the figure with the critical contour and rollovers marked
//! runs/NNNNNN/    a case's run while it runs (kept with --keep-runs)
//! ```
//!
//! Nothing in `sweep.json`, `results.csv`, `summary.md` or `map.png` depends on the order cases
//! finish in, the number of threads, the shard or the wall clock, so shards merged give the
//! same files as one run, byte for byte. Wall times are kept in the case records only.
//!
//! ```no_run
//! use sim::sweep::{self, Options, Sweep};
//! let sweep = Sweep::load("scenarios/sweeps/paper_speed_articulation.sweep.toml").expect("valid");
//! let report = sweep::run(&sweep, &Options::new("out/paper-sweep")).expect("ran");
//! println!("{} cases run, {} already done", report.ran, report.skipped);
//! ```

mod map;
mod results;
mod spec;

pub use results::{RESULTS_FILE, SUMMARY_FILE, results_csv, summary_markdown};
pub use spec::{Axis, Case, Distribution, MapSpec, MonteCarlo, Sweep, SweepError, sample_seed_of};

use crate::check::write_atomically;
use crate::metrics::Status;
use crate::scenario::{FIGURES, figure};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// How a sweep file's name ends, so scenario folders can hold sweeps beside scenarios.
pub const FILE_SUFFIX: &str = ".sweep.toml";
/// The sweep's description in its output folder.
pub const MANIFEST_FILE: &str = "sweep.json";
/// The folder of case records.
pub const CASES_DIR: &str = "cases";
/// The heat map.
pub const MAP_FILE: &str = "map.png";
/// Version of the output folder's layout.
const FORMAT: u32 = 1;

/// Why a sweep or a merge could not be carried out (bad input, exit 2). A case that fails is
/// not an error: it is recorded and the sweep goes on.
#[derive(Debug, thiserror::Error)]
pub enum SweepRunError {
    #[error("{0}")]
    Sweep(#[from] SweepError),
    #[error("{file}: no case of the sweep can be loaded; the first: {message}")]
    NoValidCase { file: String, message: String },
    #[error(
        "{}: holds the results of a different sweep ({found}; this one is {expected}): give another --out, or remove the folder",
        dir.display()
    )]
    OtherSweep {
        dir: PathBuf,
        expected: String,
        found: String,
    },
    #[error("{}: {message}", path.display())]
    Read { path: PathBuf, message: String },
    #[error("writing {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("--shard {0}: expected K/N with 1 <= K <= N")]
    Shard(String),
    #[error("--case {id}: the sweep has {count} cases (0 to {})", count.saturating_sub(1))]
    NoSuchCase { id: usize, count: usize },
    #[error("cannot start {jobs} worker threads: {message}")]
    Threads { jobs: usize, message: String },
    #[error("nothing to merge: {0}")]
    NothingToMerge(String),
}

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

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A bar with an ETA on a terminal, plain lines otherwise.
    Auto,
    /// One plain line per finished case, on standard error.
    Lines,
    /// Nothing.
    Quiet,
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
            jobs: std::thread::available_parallelism().map_or(1, usize::from),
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

/// What became of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// The run completed (rolled over or not).
    Ok,
    /// The run started and diverged.
    Failed,
    /// The case could not be run: its scenario is invalid, or does not fit the chassis.
    Error,
}

impl CaseStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Failed => "failed",
            Self::Error => "error",
        }
    }
}

/// One finished case: `cases/NNNNNN.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    pub fingerprint: String,
    pub case: Case,
    pub status: CaseStatus,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    pub rollover: Option<bool>,
    /// Every numeric summary figure (`None` where the run has none). Written as exact decimal
    /// strings (shortest round trip), since a JSON reader need not read a number back to the
    /// same bits and results merged from records must equal results of the run itself.
    #[serde(with = "exact")]
    pub figures: BTreeMap<String, Option<f64>>,
    pub result_hash: Option<String>,
    /// Wall time of the case, s (the one thing that differs between two runs of it).
    pub wall_s: f64,
}

impl CaseRecord {
    /// The value of a figure, if the case has it.
    pub fn figure(&self, name: &str) -> Option<f64> {
        self.figures.get(name).copied().flatten()
    }
}

/// f64 values as the strings Rust prints and parses exactly.
mod exact {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::collections::BTreeMap;

    pub fn serialize<S: Serializer>(
        m: &BTreeMap<String, Option<f64>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let text: BTreeMap<&String, Option<String>> = m
            .iter()
            .map(|(k, v)| (k, v.map(|v| v.to_string())))
            .collect();
        text.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<BTreeMap<String, Option<f64>>, D::Error> {
        let text = BTreeMap::<String, Option<String>>::deserialize(d)?;
        text.into_iter()
            .map(|(k, v)| {
                let v = v
                    .map(|t| t.parse::<f64>().map_err(serde::de::Error::custom))
                    .transpose()?;
                Ok((k, v))
            })
            .collect()
    }
}

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: u32,
    pub fingerprint: String,
    pub case_count: usize,
    pub sweep: Sweep,
}

/// The outcome of [`run`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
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
    pub wall_s: f64,
    /// Files written at the end.
    pub files: Vec<PathBuf>,
    /// Why the map was not drawn, if it was not.
    pub map_note: Option<String>,
}

/// The sweep's fingerprint: its own description, the base scenario's text, every file its cases
/// read (by content, so the same inputs at another path agree) and the simulator's version.
pub fn fingerprint(sweep: &Sweep, cases: &[Case]) -> Result<String, SweepRunError> {
    let mut h = Fnv::default();
    h.write(env!("CARGO_PKG_VERSION").as_bytes());
    h.write(&serde_json::to_vec(sweep).unwrap_or_default());
    let read = |path: &Path| {
        std::fs::read(path).map_err(|e| SweepRunError::Read {
            path: path.to_path_buf(),
            message: format!("cannot read: {e}"),
        })
    };
    h.write(&read(&sweep.base)?);
    let mut files = std::collections::BTreeSet::new();
    for c in cases {
        if let Ok(s) = sweep.scenario(c) {
            files.extend(s.chassis.clone());
            if let crate::scenario::Terrain::Heightfield(t) = &s.terrain
                && let crate::scenario::HeightfieldSource::File(f) = &t.source
            {
                files.insert(f.clone());
            }
            if let crate::scenario::ControllerConfig::Fuzzy(f) = &s.controller {
                files.insert(f.rule_base.clone());
            }
            if let crate::scenario::ControllerConfig::Fmu(f) = &s.controller {
                files.insert(f.fmu.clone());
            }
        }
    }
    let mut contents: Vec<u64> = Vec::new();
    for f in &files {
        let mut fh = Fnv::default();
        fh.write(&read(f)?);
        contents.push(fh.0);
    }
    contents.sort_unstable();
    for c in contents {
        h.write(&c.to_le_bytes());
    }
    Ok(format!("{:016x}", h.0))
}

#[derive(Debug)]
struct Fnv(u64);
impl Default for Fnv {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}
impl Fnv {
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// The record file of case `id`.
pub fn record_path(dir: &Path, id: usize) -> PathBuf {
    dir.join(CASES_DIR).join(format!("{id:06}.json"))
}

/// Run the sweep into `opts.out_dir`, skipping cases already finished there.
pub fn run(sweep: &Sweep, opts: &Options) -> Result<RunReport, SweepRunError> {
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
            message: e.to_string(),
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

    let progress = ProgressView::new(opts.progress, todo.len(), skipped);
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
        progress.finished(sweep, &record);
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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| SweepRunError::Threads {
            jobs: opts.jobs,
            message: e.to_string(),
        })?;
    pool.install(|| todo.par_iter().for_each(work));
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
    Ok(RunReport {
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

/// Make the folder, or check that it holds this sweep; write the manifest.
fn prepare_dir(dir: &Path, manifest: &Manifest) -> Result<(), SweepRunError> {
    let mpath = dir.join(MANIFEST_FILE);
    let cases = claim_dir(dir, manifest)?;
    remove_temporaries(dir);
    remove_temporaries(&cases);
    write_json(&mpath, manifest)
}

/// Check that `dir` holds no other sweep (its `sweep.json` has `ours`' fingerprint, or there is
/// none) and make its `cases/` folder.
fn claim_dir(dir: &Path, ours: &Manifest) -> Result<PathBuf, SweepRunError> {
    if dir.join(MANIFEST_FILE).is_file() {
        same_sweep(dir, ours, &read_manifest(dir)?)?;
    }
    let cases = dir.join(CASES_DIR);
    std::fs::create_dir_all(&cases).map_err(|source| SweepRunError::Write {
        path: cases.clone(),
        source,
    })?;
    Ok(cases)
}

fn same_sweep(dir: &Path, ours: &Manifest, found: &Manifest) -> Result<(), SweepRunError> {
    if found.fingerprint == ours.fingerprint {
        return Ok(());
    }
    Err(SweepRunError::OtherSweep {
        dir: dir.to_path_buf(),
        expected: format!("`{}` {}", ours.sweep.name, ours.fingerprint),
        found: format!("`{}` {}", found.sweep.name, found.fingerprint),
    })
}

fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), SweepRunError> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|e| SweepRunError::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    })?;
    bytes.push(b'\n');
    write_atomically(path, &bytes).map_err(|source| SweepRunError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Temporary files an interrupted atomic write left behind (`.NAME.tmp-PID`).
fn remove_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.contains(".tmp-") {
            let _ = std::fs::remove_file(e.path()); // only ever our own temporary files
        }
    }
}

/// The manifest of an output folder.
pub fn read_manifest(dir: &Path) -> Result<Manifest, SweepRunError> {
    let path = dir.join(MANIFEST_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| SweepRunError::Read {
        path: path.clone(),
        message: format!("cannot read the sweep's description: {e}"),
    })?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepRunError::Read {
        path: path.clone(),
        message: format!("not a sweep description: {e}"),
    })?;
    if m.format != FORMAT {
        return Err(SweepRunError::Read {
            path,
            message: format!("layout version {} (this build reads {FORMAT})", m.format),
        });
    }
    let mut m = m;
    for a in &mut m.sweep.axes {
        a.numbers = spec::numbers_of(&a.values);
    }
    Ok(m)
}

/// The case records of an output folder that belong to the sweep `fingerprint`. A record that
/// cannot be read (a file cut short by hand, say) is left out, so its case runs again.
pub fn read_records(
    dir: &Path,
    fingerprint: &str,
) -> Result<BTreeMap<usize, CaseRecord>, SweepRunError> {
    let cases = dir.join(CASES_DIR);
    let mut out = BTreeMap::new();
    let Ok(entries) = std::fs::read_dir(&cases) else {
        return Ok(out);
    };
    for e in entries.flatten() {
        let path = e.path();
        if path.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        match serde_json::from_str::<CaseRecord>(&text) {
            Ok(r) if r.fingerprint == fingerprint => {
                out.insert(r.case.id, r);
            }
            Ok(_) => {
                return Err(SweepRunError::Read {
                    path,
                    message: "a case record of a different sweep".into(),
                });
            }
            Err(_) => {}
        }
    }
    Ok(out)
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
        Err(e) => record.error = Some(e.to_string()),
        Ok(scenario) => match crate::check::run_scenario(&sweep.base, &scenario, &run_dir) {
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

/// Write `results.csv`, `summary.md` and `map.png` from the records.
pub fn write_outputs(
    dir: &Path,
    sweep: &Sweep,
    records: &BTreeMap<usize, CaseRecord>,
    font: Option<&Path>,
) -> Result<(Vec<PathBuf>, Option<String>), SweepRunError> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomically(&path, bytes)
            .map(|()| path.clone())
            .map_err(|source| SweepRunError::Write { path, source })
    };
    let mut files = vec![write(RESULTS_FILE, results_csv(sweep, records).as_bytes())?];
    let map_path = dir.join(MAP_FILE);
    let (drawn, note) = match map::draw(sweep, records, font, &map_path) {
        Ok(true) => (true, None),
        Ok(false) => (false, Some("no two numeric axes to map".to_owned())),
        Err(why) => (false, Some(why)),
    };
    let md = summary_markdown(
        sweep,
        records,
        sweep.case_count(),
        drawn.then_some(MAP_FILE),
    );
    files.push(write(SUMMARY_FILE, md.as_bytes())?);
    if drawn {
        files.push(map_path);
    }
    Ok((files, note))
}

/// The outcome of [`merge`].
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    pub cases: usize,
    pub case_count: usize,
    /// Ids of the sweep's cases no input holds (the first few).
    pub missing: Vec<usize>,
    pub files: Vec<PathBuf>,
    pub map_note: Option<String>,
}

/// Combine the output folders of shards (or of any runs of the same sweep) into `out`: the same
/// `sweep.json`, case records, `results.csv`, `summary.md` and `map.png` one run would write.
pub fn merge(
    inputs: &[PathBuf],
    out: &Path,
    font: Option<&Path>,
) -> Result<MergeReport, SweepRunError> {
    let first = inputs
        .first()
        .ok_or_else(|| SweepRunError::NothingToMerge("no folders given".into()))?;
    let manifest = read_manifest(first)?;
    let mut records: BTreeMap<usize, CaseRecord> = BTreeMap::new();
    for dir in inputs {
        same_sweep(dir, &manifest, &read_manifest(dir)?)?;
        for (id, r) in read_records(dir, &manifest.fingerprint)? {
            match records.get(&id) {
                Some(old) if !same_result(old, &r) => {
                    return Err(SweepRunError::Read {
                        path: record_path(dir, id),
                        message: format!(
                            "case {id} disagrees with the same case in an earlier folder \
                             (result hash {:?} against {:?})",
                            r.result_hash, old.result_hash
                        ),
                    });
                }
                Some(_) => {}
                None => {
                    records.insert(id, r);
                }
            }
        }
    }
    claim_dir(out, &manifest)?;
    // The description's bytes as the shards wrote them (all alike: same fingerprint).
    let mpath = out.join(MANIFEST_FILE);
    let bytes = std::fs::read(first.join(MANIFEST_FILE)).map_err(|e| SweepRunError::Read {
        path: first.join(MANIFEST_FILE),
        message: e.to_string(),
    })?;
    write_atomically(&mpath, &bytes).map_err(|source| SweepRunError::Write {
        path: mpath.clone(),
        source,
    })?;
    for (id, r) in &records {
        let path = record_path(out, *id);
        if !path.is_file() {
            let bytes = serde_json::to_vec_pretty(r).map_err(|e| SweepRunError::Write {
                path: path.clone(),
                source: std::io::Error::other(e),
            })?;
            write_atomically(&path, &bytes)
                .map_err(|source| SweepRunError::Write { path, source })?;
        }
    }
    let (files, map_note) = write_outputs(out, &manifest.sweep, &records, font)?;
    let missing = (0..manifest.case_count)
        .filter(|id| !records.contains_key(id))
        .take(20)
        .collect();
    Ok(MergeReport {
        cases: records.len(),
        case_count: manifest.case_count,
        missing,
        files,
        map_note,
    })
}

/// Two records of one case agree (everything but the wall time).
fn same_result(a: &CaseRecord, b: &CaseRecord) -> bool {
    a.status == b.status
        && a.rollover == b.rollover
        && a.result_hash == b.result_hash
        && a.error == b.error
}

/// The progress shown while cases run.
struct ProgressView {
    bar: Option<indicatif::ProgressBar>,
    lines: bool,
    total: usize,
    started: Instant,
    finished: Mutex<usize>,
}

impl ProgressView {
    fn new(mode: Progress, total: usize, skipped: usize) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (mode == Progress::Auto && terminal).then(|| {
            let bar = indicatif::ProgressBar::new(total as u64);
            let style = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases  {elapsed} elapsed, ETA {eta}  {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar
        });
        let lines = mode == Progress::Lines || (mode == Progress::Auto && !terminal);
        if skipped > 0 && mode != Progress::Quiet {
            eprintln!("{skipped} cases already finished in the output folder: skipped");
        }
        Self {
            bar,
            lines,
            total,
            started: Instant::now(),
            finished: Mutex::new(0),
        }
    }

    fn finished(&self, sweep: &Sweep, r: &CaseRecord) {
        let mut n = self
            .finished
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *n += 1;
        let what = describe(sweep, r);
        if let Some(bar) = &self.bar {
            bar.set_message(what);
            bar.inc(1);
        } else if self.lines {
            let elapsed = self.started.elapsed().as_secs_f64();
            let eta = elapsed / *n as f64 * (self.total - *n) as f64;
            eprintln!(
                "[{:>w$}/{}] {what}  ({:.1} s; ETA {})",
                *n,
                self.total,
                r.wall_s,
                clock(eta),
                w = self.total.to_string().len()
            );
        }
    }

    fn done(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// `case 12 speed=6.5 articulation=10: min_index 0.132, rolled over`.
pub fn describe(sweep: &Sweep, r: &CaseRecord) -> String {
    let params: Vec<String> = r
        .case
        .params
        .iter()
        .map(|(k, v)| format!("{}={v}", short_name(k)))
        .collect();
    let figure = sweep
        .map
        .as_ref()
        .map_or("min_index", |m| m.figure.as_str());
    let outcome = match r.status {
        CaseStatus::Ok => format!(
            "{figure} {}, {}",
            r.figure(figure)
                .map_or_else(|| "none".to_owned(), |v| format!("{v:.3}")),
            if r.rollover == Some(true) {
                "rolled over"
            } else {
                "no rollover"
            }
        ),
        CaseStatus::Failed => format!("FAILED: {}", r.error.as_deref().unwrap_or("diverged")),
        CaseStatus::Error => format!("ERROR: {}", r.error.as_deref().unwrap_or("")),
    };
    format!("case {} {}: {outcome}", r.case.id, params.join(" "))
}

/// The last segment of a dotted key.
fn short_name(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, s / 60 % 60)
    } else {
        format!("{}m{:02}s", s / 60, s % 60)
    }
}

#[cfg(test)]
mod tests;
