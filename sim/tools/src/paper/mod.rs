//! The paper comparison (`chassis-sim report paper`): run the paper's cases
//! (`scenarios/paper/`), plot them as the paper's figures and write a markdown report with the
//! paper's numbers beside this model's.

mod tables;

use crate::batch::{self, BatchError};
use crate::check;
use crate::plot::{self, Line, Panel, PlotError};
use crate::progress::{Progress, ProgressView};
use chassis_model::CylinderId;
use plotters::prelude::SeriesLabelPosition;
use sim::metrics::Summary;
use sim::scenario::Scenario;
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

const fn case(stem: &'static str, art: u32, v: u32, control: &'static str) -> Case {
    Case {
        stem,
        articulation_deg: art,
        speed_m_s: v,
        control,
    }
}

/// A finished case: its summary and the channels the plots need.
#[derive(Debug)]
struct CaseRun {
    case: Case,
    summary: Summary,
    series: BTreeMap<String, Vec<(f64, f64)>>,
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
}

/// Why the paper comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    #[error("{0}")]
    Batch(#[from] BatchError),
    #[error("{0}: no summary")]
    NoSummary(String),
    #[error(transparent)]
    Trace(#[from] check::golden::GoldenError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("writing {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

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
        .map(|c| paper_dir.join(format!("{}.toml", c.stem)))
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
    let mut runs = Vec::new();
    for (case, (file, _)) in CASES.iter().zip(&scenarios) {
        let dir = batch::run_dir(runs_dir, file);
        // Read back as written, so the figures are those of the file.
        let summary: Summary = std::fs::read_to_string(dir.join(sim::record::SUMMARY_FILE))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| PaperError::NoSummary(batch::shown(file).display().to_string()))?;
        let series = read_series(&dir.join(sim::record::TIMESERIES_FILE), &channels())?;
        runs.push(CaseRun {
            case: *case,
            summary,
            series,
        });
    }
    std::fs::create_dir_all(out).map_err(|source| PaperError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    let figures = draw_figures(&runs, out)?;
    let text = tables::markdown(&runs, &figures);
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
    let trace = check::golden::decimate(path, channels, 0.05)?;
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

const INDEX_RANGE: (f64, f64) = (-0.6, 1.2);
const TIME_RANGE: (f64, f64) = (0.0, 16.0);

fn draw_figures(runs: &[CaseRun], out: &Path) -> Result<Vec<Figure>, PlotError> {
    let mut figures = Vec::new();
    // Figs 4 and 5: the whole machine's index over time, one line per speed.
    for (art, speeds, fig) in [
        (30, &[5, 6, 7, 8, 9][..], "fig4"),
        (25, &[8, 9][..], "fig5"),
    ] {
        let lines = speeds
            .iter()
            .enumerate()
            .filter_map(|(i, &v)| {
                find(runs, art, v, "none").map(|r| Line {
                    label: format!("{v} m/s"),
                    colour: i,
                    dashed: false,
                    points: r.until_rollover("index_whole"),
                })
            })
            .collect();
        let file = format!("{fig}_index_{art}deg.png");
        plot::draw(
            &out.join(&file),
            900,
            420,
            &[Panel {
                title: format!(
                    "Whole-machine index, {art}° articulation, open loop (paper Fig. {})",
                    &fig[3..]
                ),
                y_label: "index i = tan γ".into(),
                x_range: TIME_RANGE,
                y_range: INDEX_RANGE,
                lines,
                zero_line: true,
                legend: SeriesLabelPosition::LowerLeft,
            }],
        )?;
        figures.push(Figure {
            file,
            caption: format!(
                "Index over time at {art}° articulation for each speed, open loop; each line \
                 ends at the rollover."
            ),
        });
    }
    // Figs 8 and 10: front and rear frame index, open loop / PID / fuzzy at 9 m/s.
    for (art, fig) in [(25, "fig8"), (30, "fig10")] {
        let mut panels = Vec::new();
        for frame in ["front", "rear"] {
            let lines = ["none", "pid", "fuzzy"]
                .iter()
                .enumerate()
                .filter_map(|(i, &control)| {
                    find(runs, art, 9, control).map(|r| Line {
                        label: match control {
                            "none" => "uncontrolled".to_owned(),
                            c => c.to_uppercase().replace("FUZZY", "fuzzy"),
                        },
                        colour: i,
                        dashed: false,
                        points: r.until_rollover(&format!("index_{frame}")),
                    })
                })
                .collect();
            panels.push(Panel {
                title: format!(
                    "{frame} frame index, {art}° at 9 m/s (paper Fig. {})",
                    &fig[3..]
                ),
                y_label: "index".into(),
                x_range: TIME_RANGE,
                y_range: INDEX_RANGE,
                lines,
                zero_line: true,
                legend: SeriesLabelPosition::LowerLeft,
            });
        }
        let file = format!("{fig}_frames_{art}deg.png");
        plot::draw(&out.join(&file), 900, 380, &panels)?;
        figures.push(Figure {
            file,
            caption: format!(
                "Front and rear frame index at {art}° and 9 m/s, uncontrolled, PID and fuzzy; \
                 each line ends at that run's rollover."
            ),
        });
    }
    // Figs 9 and 11: cylinder lengths under PID (solid) and fuzzy (dashed) control.
    for (art, fig) in [(25, "fig9"), (30, "fig11")] {
        let mut panels = Vec::new();
        for control in ["pid", "fuzzy"] {
            let Some(r) = find(runs, art, 9, control) else {
                continue;
            };
            let lines = CylinderId::ALL
                .iter()
                .enumerate()
                .map(|(i, id)| Line {
                    label: id.name().replace('_', " "),
                    colour: i,
                    dashed: false,
                    points: r
                        .until_rollover(&format!("cyl_{}_length_m", id.name()))
                        .into_iter()
                        .map(|(t, l)| (t, l * 100.0))
                        .collect(),
                })
                .collect();
            panels.push(Panel {
                title: format!(
                    "Cylinder lengths, {art}° at 9 m/s, {} control (paper Fig. {})",
                    if control == "pid" { "PID" } else { "fuzzy" },
                    &fig[3..]
                ),
                y_label: "length, cm".into(),
                x_range: TIME_RANGE,
                y_range: (35.0, 70.0),
                lines,
                zero_line: false,
                legend: SeriesLabelPosition::LowerLeft,
            });
        }
        let file = format!("{fig}_cylinders_{art}deg.png");
        plot::draw(&out.join(&file), 900, 380, &panels)?;
        figures.push(Figure {
            file,
            caption: format!(
                "The six cylinders' lengths at {art}° and 9 m/s under PID and fuzzy control, \
                 up to the rollover."
            ),
        });
    }
    Ok(figures)
}
