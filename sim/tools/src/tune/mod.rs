//! Controller gain candidates ranked over a finished sweep: what `chassis-sim tune` prints.
//!
//! A tuning sweep crosses gain axes (`controller.kp`, ...) with a training set of scenario
//! axes (speed, articulation, turn direction, ...). Its `results.csv`, grouped by the values of
//! the gain axes (`--by`), gives the candidates, in the order they first appear (the sweep's
//! case order); a candidate's rows are its training cases, told apart by the values of the
//! other axes and the Monte-Carlo sample. Every candidate must have the same training cases.
//!
//! The objective is lexicographic: each criterion decides only where those before it tie.
//! 1. The fewest rolled-over cases (`rollover` true). A case that did not run to the end
//!    (`status` not `ok`) is a failed case: a candidate with one ranks after every candidate
//!    without (fewer failed cases first), and its other figures are taken over the cases that
//!    did run to the end.
//! 2. The largest least-stable-edge index: the least `min_index_polygon` over the candidate's
//!    cases. Indices within [`INDEX_TOLERANCE`] of the best one of their group are a tie, left
//!    to the next criterion (a group starts at the best index not yet in one, so near ties never
//!    chain down a long way); a candidate with no index at all comes after those with one.
//! 3. The least speed given up: the mean `speed_given_up_m_s` over the candidate's cases
//!    (smaller is better; a candidate without one comes after those with one). With
//!    Monte-Carlo draws, each training case counts with its worst draw (its largest speed
//!    given up), as the first two criteria count the worst draw by their nature. Where
//!    `results.csv` has no such column the criterion is absent and its ties stay ties.
//!
//! Candidates still tied keep their order in `results.csv`.
//!
//! The axes are the sweep's, as `sweep.json` names them; a folder without one (a results table
//! copied on its own) takes every column between the case's number (and its sample) and
//! `status` for an axis.
//!
//! ```
//! let csv = "case,controller.kp,manoeuvre.speed_m_s,status,rollover,min_index_polygon\n\
//!            0,1,4,ok,false,0.30\n1,2,4,ok,false,0.35\n2,1,6,ok,true,0.01\n3,2,6,ok,false,0.20\n";
//! let ranking = sim_tools::tune::rank(
//!     std::path::Path::new("results.csv"),
//!     csv,
//!     None,
//!     &["controller.kp".to_owned()],
//! )
//! .expect("a table to rank");
//! assert_eq!(ranking.candidates[0].values, ["2"]);
//! ```

//!
//! The ranking in stages, one file each: the rows of `results.csv` as the ranking sees them
//! ([`read`], through the sweep's own reader of the table), the candidates grouped and ordered
//! ([`order`]), and what is printed and written ([`report`]).

mod order;
mod read;
mod report;
#[cfg(test)]
mod tests;

pub use report::objective;

use crate::sweep::{RESULTS_FILE, ResultsTable, SweepRunError, read_manifest_if_present};
use std::path::{Path, PathBuf};

/// The name the ranking's files take in the sweep's folder (`tune.csv`, `tune.md`).
pub const TUNE_STEM: &str = "tune";
/// The figure of the second criterion.
pub const INDEX_FIGURE: &str = "min_index_polygon";
/// The figure of the third criterion.
pub const SPEED_FIGURE: &str = "speed_given_up_m_s";
/// Least indices closer than this are a tie for the second criterion.
pub const INDEX_TOLERANCE: f64 = 1e-3;

/// Why a sweep's results could not be ranked (bad input).
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    #[error("{}: no such folder (give the output folder of a sweep)", dir.display())]
    NoFolder { dir: PathBuf },
    #[error("{}: no such file: the folder holds no sweep's results (is it a sweep's --out?)", path.display())]
    NoResults { path: PathBuf },
    #[error("{}: cannot read it", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {message}", path.display())]
    Malformed { path: PathBuf, message: String },
    #[error(transparent)]
    Results(#[from] SweepRunError),
    #[error(
        "--by: the list of axes is empty: name the candidates' axes (--by controller.kp,controller.kd)"
    )]
    NoAxisNamed,
    #[error("--by {list}: axis {place} of the list has no name")]
    EmptyAxisName { list: String, place: usize },
    #[error("--by {name}: named twice")]
    RepeatedAxis { name: String },
    #[error("{}: --by {name}: no such axis; the sweep's axes are {}", path.display(), names(axes))]
    UnknownAxis {
        path: PathBuf,
        name: String,
        axes: Vec<String>,
    },
    #[error("{}: no finished case, so no candidate to rank", path.display())]
    NoCandidates { path: PathBuf },
    #[error(
        "{}: candidate {candidate} has {cases} training cases, candidate {reference} has \
         {expected}: every candidate is ranked over the same cases (is the sweep finished?)",
        path.display()
    )]
    UnequalCases {
        path: PathBuf,
        candidate: String,
        cases: usize,
        reference: String,
        expected: usize,
    },
    #[error(
        "{}: candidate {candidate} has no training case {case}, which candidate {reference} \
         has: every candidate is ranked over the same cases",
        path.display()
    )]
    DifferentCases {
        path: PathBuf,
        candidate: String,
        reference: String,
        case: String,
    },
    #[error("writing {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

fn names(axes: &[String]) -> String {
    if axes.is_empty() {
        return "none".into();
    }
    axes.iter()
        .map(|a| format!("`{a}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What separates a candidate from the one ranked just above it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decided {
    /// The first candidate: nothing above it.
    Top,
    FailedCases,
    Rollovers,
    LeastIndex,
    SpeedGivenUp,
    /// Tied on every criterion: the order in `results.csv`.
    Order,
}

impl Decided {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Top => "",
            Self::FailedCases => "failed cases",
            Self::Rollovers => "rollovers",
            Self::LeastIndex => "least index",
            Self::SpeedGivenUp => "speed given up",
            Self::Order => "tie: sweep order",
        }
    }
}

/// One candidate: a combination of values of the `--by` axes, over its training cases.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The value of each `--by` axis, in `--by` order, as written in `results.csv`.
    pub values: Vec<String>,
    /// Its place in `results.csv` (0 for the first candidate there).
    pub order: usize,
    pub cases: usize,
    /// Cases that did not run to the end.
    pub failed: usize,
    /// Cases that ran to the end and rolled over.
    pub rollovers: usize,
    /// The least `min_index_polygon` over the cases that ran to the end.
    pub least_index: Option<f64>,
    /// The mean `speed_given_up_m_s` over the cases that ran to the end and have one (with
    /// Monte-Carlo draws, over each case's worst draw), m/s.
    pub mean_speed_given_up_m_s: Option<f64>,
    /// What ranks it below the candidate above it.
    pub decided_by: Decided,
}

/// The candidates, best first.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranking {
    /// The table ranked.
    pub results: PathBuf,
    /// The sweep's name, where `sweep.json` says it.
    pub sweep: Option<String>,
    /// The candidates' axes (`--by`).
    pub by: Vec<String>,
    /// The other axes: the training set.
    pub training_axes: Vec<String>,
    /// Training cases of each candidate.
    pub cases_per_candidate: usize,
    /// Whether `results.csv` has the third criterion's column.
    pub speed_column: bool,
    pub candidates: Vec<Candidate>,
}

/// Rank the candidates of the sweep whose output folder is `dir`, from its `results.csv` (and
/// the axes' names from its `sweep.json`, where there is one).
pub fn rank_folder(dir: &Path, by: &[String]) -> Result<Ranking, TuneError> {
    if !dir.is_dir() {
        return Err(TuneError::NoFolder {
            dir: dir.to_path_buf(),
        });
    }
    let path = dir.join(RESULTS_FILE);
    let text = std::fs::read_to_string(&path).map_err(|source| {
        if source.kind() == std::io::ErrorKind::NotFound {
            TuneError::NoResults { path: path.clone() }
        } else {
            TuneError::Read {
                path: path.clone(),
                source,
            }
        }
    })?;
    let manifest = read_axes(dir)?;
    let mut ranking = rank(
        &path,
        &text,
        manifest.as_ref().map(|(_, axes)| axes.as_slice()),
        by,
    )?;
    ranking.sweep = manifest.map(|(name, _)| name);
    Ok(ranking)
}

/// The sweep's name and its axes' names, from the folder's `sweep.json` as the sweep reads it;
/// `None` where there is none.
fn read_axes(dir: &Path) -> Result<Option<(String, Vec<String>)>, TuneError> {
    Ok(read_manifest_if_present(dir)?.map(|m| {
        let axes = m.sweep.axes.iter().map(|a| a.name.clone()).collect();
        (m.sweep.name, axes)
    }))
}

/// Rank the candidates of a `results.csv` text (`path` is where it came from, for messages).
/// `axes` are the sweep's axes' names; `None` takes them from the header.
pub fn rank(
    path: &Path,
    text: &str,
    axes: Option<&[String]>,
    by: &[String],
) -> Result<Ranking, TuneError> {
    read::check_by(by)?;
    let table = ResultsTable::parse(path, text)?;
    let axes = match axes {
        Some(a) => a.to_vec(),
        None => table.parameter_columns(),
    };
    let columns = read::columns(&table, &axes, by)?;
    let training_axes: Vec<String> = axes.iter().filter(|a| !by.contains(a)).cloned().collect();
    let rows = table
        .rows
        .iter()
        .map(|r| read::row(&table, &columns, r))
        .collect::<Result<Vec<_>, _>>()?;
    let mut candidates =
        order::candidates(path, by, &training_axes, columns.sample.is_some(), &rows)?;
    let cases_per_candidate = candidates.first().map_or(0, |c| c.cases);
    order::order(&mut candidates);
    Ok(Ranking {
        results: path.to_path_buf(),
        sweep: None,
        by: by.to_vec(),
        training_axes,
        cases_per_candidate,
        speed_column: columns.speed.is_some(),
        candidates,
    })
}

/// `controller.kp=2, controller.kd=0.1`.
fn label(names: &[String], values: &[String]) -> String {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}
