//! The paper comparison (`chassis-sim report paper`): run the paper's cases
//! (`scenarios/paper/`), plot them as the paper's figures (`figures`: a PNG and an SVG each)
//! and write a markdown report with the paper's numbers (`reference`) beside this model's
//! (`tables`), closing with where and why they differ (`discussion`); both read the shipped
//! chassis' quasi-static speeds (`statics`).

mod discussion;
mod figures;
mod reference;
mod statics;
mod tables;

use crate::batch::{self, BatchError};
use crate::check;
use crate::plot::PlotError;
use crate::progress::{Progress, ProgressView};
use chassis_model::CylinderId;
use sim::metrics::Summary;
use sim::scenario::{Manoeuvre, Scenario};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One paper case: the scenario's file stem and what it is.
#[derive(Debug, Clone, Copy)]
struct Case {
    stem: &'static str,
    articulation_deg: u32,
    speed_m_s: u32,
    control: &'static str,
}

const CASES: &[Case] = &[
    case("drive_turn_30deg_5ms", 30, 5, "none"),
    case("drive_turn_30deg_6ms", 30, 6, "none"),
    case("drive_turn_30deg_7ms", 30, 7, "none"),
    case("drive_turn_30deg_8ms", 30, 8, "none"),
    case("drive_turn_30deg_9ms", 30, 9, "none"),
    case("drive_turn_25deg_8ms", 25, 8, "none"),
    case("drive_turn_25deg_9ms", 25, 9, "none"),
    case("drive_turn_25deg_9ms_pid", 25, 9, "pid"),
    case("drive_turn_25deg_9ms_fuzzy", 25, 9, "fuzzy"),
    case("drive_turn_30deg_9ms_pid", 30, 9, "pid"),
    case("drive_turn_30deg_9ms_fuzzy", 30, 9, "fuzzy"),
];

/// The cases run for the two readings of the paper's speeds: the open loop read as km/h, and
/// the anti-rollover structure with each law in both readings. Shown only in the report's
/// table of both readings.
const READINGS: &[Reading] = &[
    reading("drive_turn_30deg_9kmh", 30, true, "none"),
    reading("drive_turn_25deg_9kmh", 25, true, "none"),
    reading("drive_turn_30deg_9ms_structure_pid", 30, false, "pid"),
    reading("drive_turn_30deg_9kmh_structure_pid", 30, true, "pid"),
    reading("drive_turn_30deg_9ms_structure_fuzzy", 30, false, "fuzzy"),
    reading("drive_turn_30deg_9kmh_structure_fuzzy", 30, true, "fuzzy"),
    reading("drive_turn_25deg_9ms_structure_pid", 25, false, "pid"),
    reading("drive_turn_25deg_9kmh_structure_pid", 25, true, "pid"),
    reading("drive_turn_25deg_9ms_structure_fuzzy", 25, false, "fuzzy"),
    reading("drive_turn_25deg_9kmh_structure_fuzzy", 25, true, "fuzzy"),
];

/// A case of the two readings: the paper's 9 (m/s as printed, or km/h), one articulation,
/// the open loop (`none`) or the structure with a law.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Reading {
    pub stem: &'static str,
    pub articulation_deg: u32,
    pub kmh: bool,
    pub law: &'static str,
}

const fn reading(stem: &'static str, art: u32, kmh: bool, law: &'static str) -> Reading {
    Reading {
        stem,
        articulation_deg: art,
        kmh,
        law,
    }
}

const fn case(stem: &'static str, art: u32, v: u32, control: &'static str) -> Case {
    Case {
        stem,
        articulation_deg: art,
        speed_m_s: v,
        control,
    }
}

/// A finished case: its summary, the channels the plots need and the scenario's times.
#[derive(Debug)]
struct CaseRun {
    case: Case,
    summary: Summary,
    series: BTreeMap<String, Vec<(f64, f64)>>,
    /// When the waist starts to turn, s, and how fast it turns, °/s (a drive-turn
    /// manoeuvre's).
    turn_start_s: Option<f64>,
    articulation_rate_deg_s: Option<f64>,
    /// The terrain's slope, °.
    slope_deg: f64,
    /// The run's length, s.
    duration_s: f64,
}

impl CaseRun {
    /// A channel up to the rollover (past it the machine lies on its side and the index no
    /// longer describes it), or the whole run.
    fn until_rollover(&self, channel: &str) -> Vec<(f64, f64)> {
        let end = self.summary.rollover_time_s.unwrap_or(f64::INFINITY);
        self.series
            .get(channel)
            .map(|s| s.iter().copied().filter(|(t, _)| *t <= end).collect())
            .unwrap_or_default()
    }

    /// Least and greatest length of any cylinder up to the rollover, cm.
    fn cylinder_range_cm(&self) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for id in CylinderId::ALL {
            for (_, l) in self.until_rollover(&format!("cyl_{}_length_m", id.name())) {
                lo = lo.min(l * 100.0);
                hi = hi.max(l * 100.0);
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// Why the paper comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    #[error(transparent)]
    Batch(#[from] BatchError),
    #[error("{0}: no summary")]
    NoSummary(String),
    #[error(transparent)]
    Trace(#[from] check::golden::GoldenError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("writing {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// The plotted series' step, s: the logged series decimated to it.
pub(crate) const PLOT_STEP_S: f64 = 0.05;

/// The time-series channels read from each run.
fn channels() -> Vec<String> {
    let mut c: Vec<String> = ["index_whole", "index_front", "index_rear", "speed_m_s"]
        .map(String::from)
        .to_vec();
    c.extend(CylinderId::ALL.map(|id| format!("cyl_{}_length_m", id.name())));
    c
}

/// Run the paper's cases from `paper_dir` (`jobs` at a time, outputs under `runs_dir`, each
/// shown as it finishes) and write `README.md` and the PNG figures into `out`. Returns the path
/// of the `README.md`.
pub fn write_comparison(
    paper_dir: &Path,
    out: &Path,
    runs_dir: &Path,
    jobs: usize,
    progress: Progress,
) -> Result<PathBuf, PaperError> {
    let files: Vec<PathBuf> = CASES
        .iter()
        .map(|c| c.stem)
        .chain(READINGS.iter().map(|r| r.stem))
        .map(|stem| paper_dir.join(format!("{stem}.toml")))
        .collect();
    let scenarios: Vec<(PathBuf, Scenario)> = batch::load_all(&files)?;
    // A case that cannot run or diverges shows as a missing or failed summary below.
    let view = ProgressView::new(progress, scenarios.len(), "cases");
    let ran = batch::map(&scenarios, jobs, |(file, s)| {
        let started = std::time::Instant::now();
        let run = batch::run_one(file, s, &batch::run_dir(runs_dir, file));
        view.finished(&outcome(file, &run), started.elapsed().as_secs_f64());
    });
    view.done();
    ran?;
    let read_summary = |file: &Path| -> Result<Summary, PaperError> {
        // Read back as written, so the figures are those of the file.
        let dir = batch::run_dir(runs_dir, file);
        std::fs::read_to_string(dir.join(sim::record::SUMMARY_FILE))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| PaperError::NoSummary(batch::shown(file).display().to_string()))
    };
    let mut readings = Vec::new();
    for (reading, (file, _)) in READINGS.iter().zip(&scenarios[CASES.len()..]) {
        readings.push((*reading, read_summary(file)?));
    }
    let mut runs = Vec::new();
    for (case, (file, scenario)) in CASES.iter().zip(&scenarios) {
        let dir = batch::run_dir(runs_dir, file);
        let summary = read_summary(file)?;
        let series = read_series(&dir.join(sim::record::TIMESERIES_FILE), &channels())?;
        runs.push(CaseRun {
            case: *case,
            summary,
            series,
            turn_start_s: match &scenario.manoeuvre {
                Manoeuvre::DriveTurn(d) => Some(d.turn_start_s),
                _ => None,
            },
            articulation_rate_deg_s: match &scenario.manoeuvre {
                Manoeuvre::DriveTurn(d) => Some(d.articulation_rate_deg_s),
                _ => None,
            },
            slope_deg: scenario.terrain.slope_deg(),
            duration_s: scenario.manoeuvre.duration_s(&scenario.terrain),
        });
    }
    std::fs::create_dir_all(out).map_err(|source| PaperError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let figures = figures::draw_all(&runs, out)?;
    let text = tables::markdown(&runs, &readings, &figures);
    let path = out.join("README.md");
    std::fs::write(&path, text).map_err(|source| PaperError::Write {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// `scenarios/paper/x.toml: rolled over at 11.88 s`, for the progress line.
fn outcome(file: &Path, run: &Result<Summary, String>) -> String {
    let what = match run {
        Err(problem) => format!("could not run: {problem}"),
        Ok(s) if s.status == sim::metrics::Status::Failed => {
            format!("FAILED: {}", s.failure.as_deref().unwrap_or_default())
        }
        Ok(s) => match s.rollover_time_s {
            Some(t) => format!("rolled over at {t:.2} s"),
            None => format!(
                "upright, least index {}",
                s.min_index
                    .map_or_else(|| "-".into(), |i| format!("{i:.3}"))
            ),
        },
    };
    format!("{}: {what}", batch::shown(file).display())
}

fn read_series(
    path: &Path,
    channels: &[String],
) -> Result<BTreeMap<String, Vec<(f64, f64)>>, check::golden::GoldenError> {
    let trace = check::golden::decimate(path, channels, PLOT_STEP_S)?;
    let mut out = BTreeMap::new();
    for (i, c) in channels.iter().enumerate() {
        let points = trace.rows.iter().map(|r| (r[0], r[i + 1])).collect();
        out.insert(c.clone(), points);
    }
    Ok(out)
}

fn find<'a>(runs: &'a [CaseRun], art: u32, v: u32, control: &str) -> Option<&'a CaseRun> {
    runs.iter().find(|r| {
        r.case.articulation_deg == art && r.case.speed_m_s == v && r.case.control == control
    })
}

/// A figure written: its file name and caption.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    pub file: String,
    pub caption: String,
}
