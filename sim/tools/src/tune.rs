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
//!    (smaller is better; a candidate without one comes after those with one). Where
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

use serde_json::json;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::sweep::RESULTS_FILE;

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
    #[error("{}: no column `{column}`", path.display())]
    MissingColumn { path: PathBuf, column: String },
    #[error("--by: no axis named")]
    NoAxisNamed,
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
    /// The mean `speed_given_up_m_s` over the cases that ran to the end and have one, m/s.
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

/// One row of `results.csv` as the ranking sees it.
#[derive(Debug)]
struct Row {
    candidate: Vec<String>,
    case: Vec<String>,
    ok: bool,
    rollover: bool,
    index: Option<f64>,
    speed: Option<f64>,
}

/// The columns the ranking reads.
#[derive(Debug)]
struct Columns {
    by: Vec<usize>,
    training: Vec<usize>,
    sample: Option<usize>,
    status: usize,
    rollover: usize,
    index: usize,
    speed: Option<usize>,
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

/// The sweep's name and its axes' names from `sweep.json`; `None` where there is none. Read as
/// plain JSON, for the two things needed, so a folder from another build still ranks.
fn read_axes(dir: &Path) -> Result<Option<(String, Vec<String>)>, TuneError> {
    let path = dir.join(crate::sweep::MANIFEST_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(TuneError::Read { path, source }),
    };
    let malformed = |message: String| TuneError::Malformed {
        path: path.clone(),
        message,
    };
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| malformed(format!("not a sweep description: {e}")))?;
    let axes = v["sweep"]["axes"]
        .as_array()
        .ok_or_else(|| malformed("no list of axes at sweep.axes".into()))?
        .iter()
        .enumerate()
        .map(|(i, a)| {
            a["name"]
                .as_str()
                .map(str::to_owned)
                .ok_or_else(|| malformed(format!("sweep.axes[{i}] has no name")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let name = v["sweep"]["name"].as_str().unwrap_or_default().to_owned();
    Ok(Some((name, axes)))
}

/// Rank the candidates of a `results.csv` text (`path` is where it came from, for messages).
/// `axes` are the sweep's axes' names; `None` takes them from the header.
pub fn rank(
    path: &Path,
    text: &str,
    axes: Option<&[String]>,
    by: &[String],
) -> Result<Ranking, TuneError> {
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| TuneError::Malformed {
            path: path.to_path_buf(),
            message: format!("cannot read the header: {e}"),
        })?
        .iter()
        .map(str::to_owned)
        .collect();
    let axes = match axes {
        Some(a) => a.to_vec(),
        None => header_axes(path, &header)?,
    };
    let columns = columns(path, &header, &axes, by)?;
    let training_axes: Vec<String> = axes.iter().filter(|a| !by.contains(a)).cloned().collect();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| TuneError::Malformed {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        rows.push(row(path, &header, &columns, &record)?);
    }
    let mut candidates = candidates(path, by, &training_axes, columns.sample.is_some(), &rows)?;
    let cases_per_candidate = candidates.first().map_or(0, |c| c.cases);
    order(&mut candidates);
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

/// The columns between the case's number (and its sample) and `status`.
fn header_axes(path: &Path, header: &[String]) -> Result<Vec<String>, TuneError> {
    let status =
        header
            .iter()
            .position(|h| h == "status")
            .ok_or_else(|| TuneError::MissingColumn {
                path: path.to_path_buf(),
                column: "status".into(),
            })?;
    Ok(header[..status]
        .iter()
        .filter(|h| !matches!(h.as_str(), "case" | "sample" | "sample_seed"))
        .cloned()
        .collect())
}

fn columns(
    path: &Path,
    header: &[String],
    axes: &[String],
    by: &[String],
) -> Result<Columns, TuneError> {
    if by.is_empty() {
        return Err(TuneError::NoAxisNamed);
    }
    for (i, name) in by.iter().enumerate() {
        if by[..i].contains(name) {
            return Err(TuneError::RepeatedAxis { name: name.clone() });
        }
        if !axes.contains(name) {
            return Err(TuneError::UnknownAxis {
                path: path.to_path_buf(),
                name: name.clone(),
                axes: axes.to_vec(),
            });
        }
    }
    let find = |name: &str| header.iter().position(|h| h == name);
    let need = |name: &str| {
        find(name).ok_or_else(|| TuneError::MissingColumn {
            path: path.to_path_buf(),
            column: name.to_owned(),
        })
    };
    let by_columns = by.iter().map(|n| need(n)).collect::<Result<_, _>>()?;
    let training = axes
        .iter()
        .filter(|a| !by.contains(a))
        .map(|n| need(n))
        .collect::<Result<_, _>>()?;
    Ok(Columns {
        by: by_columns,
        training,
        sample: find("sample"),
        status: need("status")?,
        rollover: need("rollover")?,
        index: need(INDEX_FIGURE)?,
        speed: find(SPEED_FIGURE),
    })
}

fn row(
    path: &Path,
    header: &[String],
    columns: &Columns,
    record: &csv::StringRecord,
) -> Result<Row, TuneError> {
    let line = record.position().map_or(0, csv::Position::line);
    let field = |i: usize| record.get(i).unwrap_or_default().trim();
    let bad = |i: usize, what: &str| TuneError::Malformed {
        path: path.to_path_buf(),
        message: format!("line {line}: column `{}`: {what}", header[i]),
    };
    let number = |i: usize| -> Result<Option<f64>, TuneError> {
        let text = field(i);
        if text.is_empty() {
            return Ok(None);
        }
        let v: f64 = text
            .parse()
            .map_err(|_| bad(i, &format!("`{text}` is not a number")))?;
        Ok(v.is_finite().then_some(v))
    };
    let ok = field(columns.status) == "ok";
    let rollover = match (ok, field(columns.rollover)) {
        (_, "true") => true,
        (_, "false") | (false, _) => false,
        (true, other) => {
            return Err(bad(
                columns.rollover,
                &format!("`{other}` for a case that ran to the end (expected true or false)"),
            ));
        }
    };
    let mut case: Vec<String> = columns
        .training
        .iter()
        .map(|&i| field(i).to_owned())
        .collect();
    if let Some(s) = columns.sample {
        case.push(field(s).to_owned());
    }
    Ok(Row {
        candidate: columns.by.iter().map(|&i| field(i).to_owned()).collect(),
        case,
        ok,
        rollover,
        index: if ok { number(columns.index)? } else { None },
        speed: match columns.speed {
            Some(i) if ok => number(i)?,
            _ => None,
        },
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

/// The rows grouped into candidates (in the order they first appear), each checked to have the
/// first candidate's training cases.
fn candidates(
    path: &Path,
    by: &[String],
    training_axes: &[String],
    sampled: bool,
    rows: &[Row],
) -> Result<Vec<Candidate>, TuneError> {
    let mut groups: Vec<(&[String], Vec<&Row>)> = Vec::new();
    let mut seen: HashMap<&[String], usize> = HashMap::new();
    for r in rows {
        let i = *seen.entry(&r.candidate).or_insert_with(|| {
            groups.push((&r.candidate, Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push(r);
    }
    let Some((first, first_rows)) = groups.first() else {
        return Err(TuneError::NoCandidates {
            path: path.to_path_buf(),
        });
    };
    let mut case_names = training_axes.to_vec();
    if sampled {
        case_names.push("sample".into());
    }
    let sorted_cases = |rows: &[&Row]| {
        let mut cases: Vec<Vec<String>> = rows.iter().map(|r| r.case.clone()).collect();
        cases.sort();
        cases
    };
    let reference = sorted_cases(first_rows);
    let mut out = Vec::with_capacity(groups.len());
    for (order, (values, group)) in groups.iter().enumerate() {
        let describe = |v: &[String]| label(by, v);
        if group.len() != first_rows.len() {
            return Err(TuneError::UnequalCases {
                path: path.to_path_buf(),
                candidate: describe(values),
                cases: group.len(),
                reference: describe(first),
                expected: first_rows.len(),
            });
        }
        let cases = sorted_cases(group);
        if let Some(twice) = cases.windows(2).find(|w| w[0] == w[1]) {
            return Err(TuneError::Malformed {
                path: path.to_path_buf(),
                message: format!(
                    "candidate {} has training case {} twice",
                    describe(values),
                    label(&case_names, &twice[0])
                ),
            });
        }
        if let Some((theirs, ours)) = reference.iter().zip(&cases).find(|(a, b)| a != b) {
            // Both sorted, the first difference is the smaller case of the two, which the
            // other candidate lacks.
            let (lacking, having, case) = if theirs < ours {
                (values, first, theirs)
            } else {
                (first, values, ours)
            };
            return Err(TuneError::DifferentCases {
                path: path.to_path_buf(),
                candidate: describe(lacking),
                reference: describe(having),
                case: label(&case_names, case),
            });
        }
        out.push(summarise(values, order, group));
    }
    Ok(out)
}

fn summarise(values: &[String], order: usize, rows: &[&Row]) -> Candidate {
    let ran: Vec<&&Row> = rows.iter().filter(|r| r.ok).collect();
    let least_index = ran
        .iter()
        .filter_map(|r| r.index)
        .min_by(|a, b| a.total_cmp(b));
    let speeds: Vec<f64> = ran.iter().filter_map(|r| r.speed).collect();
    Candidate {
        values: values.to_vec(),
        order,
        cases: rows.len(),
        failed: rows.len() - ran.len(),
        rollovers: ran.iter().filter(|r| r.rollover).count(),
        least_index,
        mean_speed_given_up_m_s: (!speeds.is_empty())
            .then(|| speeds.iter().sum::<f64>() / speeds.len() as f64),
        decided_by: Decided::Top,
    }
}

/// Sort best first by the objective and say what decided each place. The tolerance is applied
/// by numbering groups of near-equal indices first, so every sort is by a total order.
fn order(candidates: &mut Vec<Candidate>) {
    use std::cmp::Ordering;
    // Larger first, none last.
    let larger = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => y.total_cmp(&x),
        (a, b) => b.is_some().cmp(&a.is_some()),
    };
    // Smaller first, none last.
    let smaller = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (a, b) => b.is_some().cmp(&a.is_some()),
    };
    candidates.sort_by(|a, b| {
        (a.failed, a.rollovers)
            .cmp(&(b.failed, b.rollovers))
            .then(larger(a.least_index, b.least_index))
            .then(a.order.cmp(&b.order))
    });
    let groups = index_groups(candidates);
    let mut keyed: Vec<(usize, Candidate)> = groups.into_iter().zip(candidates.drain(..)).collect();
    keyed.sort_by(|(ga, a), (gb, b)| {
        ga.cmp(gb)
            .then(smaller(
                a.mean_speed_given_up_m_s,
                b.mean_speed_given_up_m_s,
            ))
            .then(a.order.cmp(&b.order))
    });
    let mut above: Option<(usize, &Candidate)> = None;
    let mut decided = Vec::with_capacity(keyed.len());
    for (g, c) in &keyed {
        decided.push(match above {
            None => Decided::Top,
            Some((_, a)) if a.failed != c.failed => Decided::FailedCases,
            Some((_, a)) if a.rollovers != c.rollovers => Decided::Rollovers,
            Some((ga, _)) if ga != *g => Decided::LeastIndex,
            Some((_, a))
                if smaller(a.mean_speed_given_up_m_s, c.mean_speed_given_up_m_s)
                    != Ordering::Equal =>
            {
                Decided::SpeedGivenUp
            }
            Some(_) => Decided::Order,
        });
        above = Some((*g, c));
    }
    candidates.extend(keyed.into_iter().zip(decided).map(|((_, mut c), d)| {
        c.decided_by = d;
        c
    }));
}

/// For candidates sorted by failed cases, rollovers and least index (largest first), the number
/// of each one's group: the same failed cases and rollovers, and an index within
/// [`INDEX_TOLERANCE`] of the group's first (no index: a group of its own kind).
fn index_groups(sorted: &[Candidate]) -> Vec<usize> {
    let mut groups = Vec::with_capacity(sorted.len());
    let mut first: Option<&Candidate> = None;
    for c in sorted {
        let joins = first.is_some_and(|f| {
            (f.failed, f.rollovers) == (c.failed, c.rollovers)
                && match (f.least_index, c.least_index) {
                    (Some(top), Some(x)) => top - x <= INDEX_TOLERANCE,
                    (None, None) => true,
                    _ => false,
                }
        });
        if !joins {
            first = Some(c);
        }
        groups.push(groups.last().map_or(0, |g| g + usize::from(!joins)));
    }
    groups
}

/// The objective in words, one line per criterion, as the output files state it.
pub fn objective(speed_column: bool) -> [String; 3] {
    [
        "fewest rolled-over cases; a candidate with a case that did not run to the end \
         (status not ok) ranks after every candidate without"
            .to_owned(),
        format!(
            "largest least-stable-edge index: the least `{INDEX_FIGURE}` over the cases \
             (larger is better; within {INDEX_TOLERANCE} of the best of their group a tie)"
        ),
        if speed_column {
            format!("least speed given up: the mean `{SPEED_FIGURE}` over the cases (m/s)")
        } else {
            format!(
                "least speed given up: absent, results.csv has no `{SPEED_FIGURE}` column \
                 (ties stay ties)"
            )
        },
    ]
}

/// Whether column `j` of the table's `n` holds a number (the least index and the speed).
fn numeric_column(n: usize) -> impl Fn(usize) -> bool {
    move |j| j + 3 == n || j + 2 == n
}

/// A figure to the decimals the tables show, `–` where there is none.
fn shown(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.decimals$}"))
}

impl Candidate {
    /// `0/6`, or `0/6, 1 failed`.
    pub fn rollovers_text(&self) -> String {
        if self.failed > 0 {
            format!("{}/{}, {} failed", self.rollovers, self.cases, self.failed)
        } else {
            format!("{}/{}", self.rollovers, self.cases)
        }
    }
}

impl Ranking {
    /// The best candidate (there is always one: a table with no case is an error).
    pub fn best(&self) -> Option<&Candidate> {
        self.candidates.first()
    }

    /// `controller.kp=2, controller.kd=0.1`.
    pub fn label(&self, c: &Candidate) -> String {
        label(&self.by, &c.values)
    }

    fn what(&self) -> String {
        let training = if self.training_axes.is_empty() {
            "no other axis".to_owned()
        } else {
            self.training_axes.join(" × ")
        };
        format!(
            "{} candidates of {}, each over the same {} training cases ({training})",
            self.candidates.len(),
            self.by.join(" × "),
            self.cases_per_candidate
        )
    }

    /// Header and rows of the table printed and written to markdown.
    fn cells(&self) -> (Vec<String>, Vec<Vec<String>>) {
        let mut header = vec!["rank".to_owned()];
        header.extend(self.by.iter().cloned());
        header.extend(
            [
                "rollovers/cases",
                "least index",
                "speed given up m/s",
                "decided by",
            ]
            .map(str::to_owned),
        );
        let rows = self
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut row = vec![if i == 0 {
                    "1 best".to_owned()
                } else {
                    (i + 1).to_string()
                }];
                row.extend(c.values.iter().cloned());
                row.push(c.rollovers_text());
                row.push(shown(c.least_index, 4));
                row.push(shown(c.mean_speed_given_up_m_s, 3));
                row.push(c.decided_by.as_str().to_owned());
                row
            })
            .collect();
        (header, rows)
    }

    /// The ranking as a table for a terminal.
    pub fn table(&self) -> String {
        let mut s = String::new();
        if let Some(name) = &self.sweep {
            let _ = write!(s, "{name}: ");
        }
        let _ = writeln!(s, "{}", self.what());
        let _ = writeln!(
            s,
            "objective, each criterion deciding only where those above it tie:"
        );
        for (i, line) in objective(self.speed_column).iter().enumerate() {
            let _ = writeln!(s, "  {}. {line}", i + 1);
        }
        let _ = writeln!(s);
        let (header, rows) = self.cells();
        let widths: Vec<usize> = (0..header.len())
            .map(|j| {
                rows.iter()
                    .map(|r| r[j].chars().count())
                    .chain([header[j].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let numeric = numeric_column(header.len());
        for r in std::iter::once(&header).chain(&rows) {
            let cells: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, t)| {
                    let pad = widths[j] - t.chars().count();
                    if numeric(j) {
                        format!("{}{t}", " ".repeat(pad))
                    } else {
                        format!("{t}{}", " ".repeat(pad))
                    }
                })
                .collect();
            let _ = writeln!(s, "{}", cells.join("  ").trim_end());
        }
        if let Some(b) = self.best() {
            let _ = writeln!(s, "\nbest: {}", self.label(b));
        }
        s
    }

    /// `tune.md`: what was ranked, the objective and the table.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = match &self.sweep {
            Some(name) => writeln!(s, "# Tuning: {name}\n"),
            None => writeln!(s, "# Tuning\n"),
        };
        let _ = writeln!(s, "From `{}`: {}.\n", self.results.display(), self.what());
        let _ = writeln!(
            s,
            "The objective, each criterion deciding only where those above it tie (candidates \
             still tied keep the sweep's order):\n"
        );
        for (i, line) in objective(self.speed_column).iter().enumerate() {
            let _ = writeln!(s, "{}. {line}", i + 1);
        }
        let _ = writeln!(s);
        let (header, rows) = self.cells();
        let _ = writeln!(s, "| {} |", header.join(" | "));
        let n = header.len();
        let numeric = numeric_column(n);
        let align: Vec<&str> = (0..n)
            .map(|j| if numeric(j) { "---:" } else { "---" })
            .collect();
        let _ = writeln!(s, "|{}|", align.join("|"));
        for (i, r) in rows.iter().enumerate() {
            let mut r = r.clone();
            if i == 0 {
                r = r
                    .into_iter()
                    .map(|c| if c.is_empty() { c } else { format!("**{c}**") })
                    .collect();
            }
            let _ = writeln!(s, "| {} |", r.join(" | "));
        }
        if let Some(b) = self.best() {
            let _ = writeln!(s, "\nBest: **{}**.", self.label(b));
        }
        s
    }

    /// `tune.csv`: one row per candidate, best first; numbers printed shortest-exact.
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["rank".to_owned()];
        header.extend(self.by.iter().cloned());
        header.extend(
            [
                "cases",
                "failed",
                "rollovers",
                "least_min_index_polygon",
                "mean_speed_given_up_m_s",
                "decided_by",
                "best",
            ]
            .map(str::to_owned),
        );
        // Writing into a Vec cannot fail.
        let _ = w.write_record(&header);
        let number = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        for (i, c) in self.candidates.iter().enumerate() {
            let mut row = vec![(i + 1).to_string()];
            row.extend(c.values.iter().cloned());
            row.extend([
                c.cases.to_string(),
                c.failed.to_string(),
                c.rollovers.to_string(),
                number(c.least_index),
                number(c.mean_speed_given_up_m_s),
                c.decided_by.as_str().to_owned(),
                (i == 0).to_string(),
            ]);
            let _ = w.write_record(&row);
        }
        String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
    }

    /// The ranking as JSON, with the files it was written to.
    pub fn to_json(&self, files: &[PathBuf]) -> serde_json::Value {
        let candidates: Vec<serde_json::Value> = self
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let values: serde_json::Map<String, serde_json::Value> = self
                    .by
                    .iter()
                    .zip(&c.values)
                    .map(|(n, v)| (n.clone(), json!(v)))
                    .collect();
                json!({
                    "rank": i + 1,
                    "best": i == 0,
                    "values": values,
                    "cases": c.cases,
                    "failed": c.failed,
                    "rollovers": c.rollovers,
                    "least_min_index_polygon": c.least_index,
                    "mean_speed_given_up_m_s": c.mean_speed_given_up_m_s,
                    "decided_by": c.decided_by.as_str(),
                })
            })
            .collect();
        json!({
            "results": self.results.display().to_string(),
            "sweep": self.sweep,
            "by": self.by,
            "training_axes": self.training_axes,
            "cases_per_candidate": self.cases_per_candidate,
            "objective": objective(self.speed_column),
            "speed_column": self.speed_column,
            "index_tolerance": INDEX_TOLERANCE,
            "candidates": candidates,
            "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        })
    }

    /// Write `PREFIX.csv` and `PREFIX.md` (each replaced whole); the paths written.
    pub fn write_files(&self, prefix: &Path) -> Result<Vec<PathBuf>, TuneError> {
        let with = |ext: &str| {
            let mut name = prefix.as_os_str().to_owned();
            name.push(".");
            name.push(ext);
            PathBuf::from(name)
        };
        let mut files = Vec::new();
        for (path, text) in [(with("csv"), self.csv()), (with("md"), self.markdown())] {
            sim::record::write_atomically(&path, text.as_bytes()).map_err(|source| {
                TuneError::Write {
                    path: path.clone(),
                    source,
                }
            })?;
            files.push(path);
        }
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "case,controller.kp,manoeuvre.speed_m_s,status,rollover,min_index,\
                          min_index_polygon,speed_given_up_m_s,result_hash,error";

    /// A results table of `(kp, speed, status, rollover, polygon index, speed given up)` rows,
    /// with or without the speed-given-up column.
    fn table(rows: &[(&str, &str, &str, &str, &str, &str)], speed_column: bool) -> String {
        let header = if speed_column {
            HEADER.to_owned()
        } else {
            HEADER.replace(",speed_given_up_m_s", "")
        };
        let mut s = format!("{header}\n");
        for (i, (kp, v, status, roll, index, given_up)) in rows.iter().enumerate() {
            let speed = if speed_column {
                format!(",{given_up}")
            } else {
                String::new()
            };
            let _ = writeln!(s, "{i},{kp},{v},{status},{roll},0.1,{index}{speed},abc,");
        }
        s
    }

    fn by_kp() -> Vec<String> {
        vec!["controller.kp".to_owned()]
    }

    fn ranked(text: &str) -> Ranking {
        rank(Path::new("sweep/results.csv"), text, None, &by_kp()).expect("ranks")
    }

    fn order_of(r: &Ranking) -> Vec<&str> {
        r.candidates.iter().map(|c| c.values[0].as_str()).collect()
    }

    fn error(text: &str, by: &[String]) -> String {
        rank(Path::new("sweep/results.csv"), text, None, by)
            .expect_err("refused")
            .to_string()
    }

    #[test]
    fn fewer_rollovers_rank_first_whatever_the_index() {
        let r = ranked(&table(
            &[
                ("1", "4", "ok", "false", "0.50", "0.1"),
                ("2", "4", "ok", "false", "0.20", "0.1"),
                ("1", "6", "ok", "true", "0.45", "0.1"),
                ("2", "6", "ok", "false", "0.25", "0.1"),
            ],
            true,
        ));
        assert_eq!(order_of(&r), ["2", "1"]);
        assert_eq!(r.candidates[0].rollovers, 0);
        assert_eq!(r.candidates[1].rollovers, 1);
        assert_eq!(r.candidates[1].decided_by, Decided::Rollovers);
        assert_eq!(r.cases_per_candidate, 2);
        assert_eq!(r.training_axes, ["manoeuvre.speed_m_s"]);
    }

    #[test]
    fn the_least_index_over_the_cases_decides_equal_rollovers() {
        // kp=1 has the larger mean index, kp=3 the larger least one.
        let r = ranked(&table(
            &[
                ("1", "4", "ok", "false", "0.90", "0.0"),
                ("2", "4", "ok", "false", "0.30", "0.0"),
                ("3", "4", "ok", "false", "0.40", "0.5"),
                ("1", "6", "ok", "false", "0.10", "0.0"),
                ("2", "6", "ok", "false", "0.20", "0.0"),
                ("3", "6", "ok", "false", "0.35", "0.5"),
            ],
            true,
        ));
        assert_eq!(order_of(&r), ["3", "2", "1"]);
        assert_eq!(r.candidates[0].least_index, Some(0.35));
        assert_eq!(r.candidates[1].decided_by, Decided::LeastIndex);
        assert_eq!(r.candidates[2].least_index, Some(0.10));
    }

    #[test]
    fn indices_within_the_tolerance_tie_and_the_speed_given_up_decides() {
        let r = ranked(&table(
            &[
                ("1", "4", "ok", "false", "0.3008", "0.40"),
                ("2", "4", "ok", "false", "0.3000", "0.10"),
                ("1", "6", "ok", "false", "0.5", "0.40"),
                ("2", "6", "ok", "false", "0.5", "0.30"),
            ],
            true,
        ));
        assert_eq!(order_of(&r), ["2", "1"]);
        assert_eq!(r.candidates[0].mean_speed_given_up_m_s, Some(0.2));
        assert_eq!(r.candidates[1].decided_by, Decided::SpeedGivenUp);

        // Past the tolerance the index decides, however much speed it gives up.
        let r = ranked(&table(
            &[
                ("1", "4", "ok", "false", "0.3020", "0.40"),
                ("2", "4", "ok", "false", "0.3000", "0.10"),
            ],
            true,
        ));
        assert_eq!(order_of(&r), ["1", "2"]);
        assert_eq!(r.candidates[1].decided_by, Decided::LeastIndex);
    }

    #[test]
    fn near_ties_do_not_chain_past_the_tolerance_from_the_best() {
        // 0.2995 is within 1e-3 of 0.3000, 0.2989 of 0.2995 but not of 0.3000: it is ranked
        // below both however little speed it gives up.
        let r = ranked(&table(
            &[
                ("a", "4", "ok", "false", "0.3000", "0.3"),
                ("b", "4", "ok", "false", "0.2995", "0.2"),
                ("c", "4", "ok", "false", "0.2989", "0.0"),
            ],
            true,
        ));
        assert_eq!(order_of(&r), ["b", "a", "c"]);
        assert_eq!(r.candidates[2].decided_by, Decided::LeastIndex);
    }

    #[test]
    fn without_the_speed_column_ties_keep_the_sweep_order() {
        let text = table(
            &[
                ("3", "4", "ok", "false", "0.4000", ""),
                ("1", "4", "ok", "false", "0.4005", ""),
                ("2", "4", "ok", "false", "0.3000", ""),
            ],
            false,
        );
        let r = ranked(&text);
        assert!(!r.speed_column);
        assert_eq!(order_of(&r), ["3", "1", "2"]);
        assert_eq!(r.candidates[1].decided_by, Decided::Order);
        assert_eq!(r.candidates[0].mean_speed_given_up_m_s, None);
        assert!(objective(false)[2].contains("absent"));
        assert!(r.table().contains("absent") && r.markdown().contains("absent"));
    }

    #[test]
    fn a_candidate_with_a_failed_case_ranks_last() {
        let r = ranked(&table(
            &[
                ("1", "4", "ok", "true", "0.01", "0.5"),
                ("2", "4", "failed", "", "", ""),
                ("3", "4", "ok", "true", "0.02", "0.5"),
                ("1", "6", "ok", "true", "0.01", "0.5"),
                ("2", "6", "ok", "false", "0.90", "0.0"),
                ("3", "6", "error", "", "", ""),
            ],
            true,
        ));
        assert_eq!(order_of(&r), ["1", "2", "3"]);
        let failed = &r.candidates[1];
        assert_eq!((failed.failed, failed.rollovers), (1, 0));
        assert_eq!(failed.least_index, Some(0.90));
        assert_eq!(failed.decided_by, Decided::FailedCases);
        assert_eq!(failed.rollovers_text(), "0/2, 1 failed");
        assert_eq!(r.candidates[2].decided_by, Decided::Rollovers);
    }

    #[test]
    fn unequal_case_counts_are_refused_naming_the_candidate_and_the_counts() {
        let e = error(
            &table(
                &[
                    ("1", "4", "ok", "false", "0.3", "0.1"),
                    ("2", "4", "ok", "false", "0.3", "0.1"),
                    ("1", "6", "ok", "false", "0.3", "0.1"),
                ],
                true,
            ),
            &by_kp(),
        );
        assert!(
            e.contains("sweep/results.csv")
                && e.contains("candidate controller.kp=2 has 1 training cases")
                && e.contains("candidate controller.kp=1 has 2"),
            "{e}"
        );
    }

    #[test]
    fn different_cases_of_the_same_count_are_refused_naming_the_case() {
        let e = error(
            &table(
                &[
                    ("1", "4", "ok", "false", "0.3", "0.1"),
                    ("1", "6", "ok", "false", "0.3", "0.1"),
                    ("2", "4", "ok", "false", "0.3", "0.1"),
                    ("2", "8", "ok", "false", "0.3", "0.1"),
                ],
                true,
            ),
            &by_kp(),
        );
        assert!(
            e.contains("candidate controller.kp=2 has no training case manoeuvre.speed_m_s=6"),
            "{e}"
        );
    }

    #[test]
    fn an_unknown_axis_is_refused_naming_the_axes_there_are() {
        let text = table(&[("1", "4", "ok", "false", "0.3", "0.1")], true);
        let e = error(&text, &["controller.kd".to_owned()]);
        assert!(
            e.contains("--by controller.kd: no such axis")
                && e.contains("`controller.kp`, `manoeuvre.speed_m_s`"),
            "{e}"
        );
        // A figure's column is not an axis.
        let e = error(&text, &["min_index".to_owned()]);
        assert!(e.contains("no such axis"), "{e}");
        let e = error(&text, &[]);
        assert!(e.contains("--by"), "{e}");
        let e = error(&text, &[by_kp(), by_kp()].concat());
        assert!(e.contains("named twice"), "{e}");
    }

    #[test]
    fn the_axes_of_sweep_json_leave_drawn_parameters_out() {
        let text = "case,sample,sample_seed,controller.kp,terrain.mu,status,rollover,\
                    min_index_polygon\n\
                    0,0,11,1,0.61,ok,false,0.3\n1,1,12,1,0.55,ok,false,0.2\n\
                    2,0,11,2,0.61,ok,false,0.4\n3,1,12,2,0.55,ok,false,0.1\n";
        let axes = vec!["controller.kp".to_owned()];
        let r = rank(Path::new("results.csv"), text, Some(&axes), &by_kp()).expect("ranks");
        assert!(r.training_axes.is_empty());
        assert_eq!(
            r.cases_per_candidate, 2,
            "the samples are the training cases"
        );
        assert_eq!(order_of(&r), ["1", "2"]);
        let e = rank(
            Path::new("results.csv"),
            text,
            Some(&axes),
            &["terrain.mu".to_owned()],
        )
        .expect_err("a drawn parameter is not an axis")
        .to_string();
        assert!(e.contains("the sweep's axes are `controller.kp`"), "{e}");
    }

    #[test]
    fn a_table_with_no_case_or_a_bad_field_is_refused() {
        let e = error(&format!("{HEADER}\n"), &by_kp());
        assert!(e.contains("no finished case"), "{e}");
        let e = error(
            &table(&[("1", "4", "ok", "maybe", "0.3", "0.1")], true),
            &by_kp(),
        );
        assert!(e.contains("line 2: column `rollover`: `maybe`"), "{e}");
        let e = error(
            &table(&[("1", "4", "ok", "false", "high", "0.1")], true),
            &by_kp(),
        );
        assert!(
            e.contains("column `min_index_polygon`: `high` is not a number"),
            "{e}"
        );
        let e = error(
            &table(
                &[
                    ("1", "4", "ok", "false", "0.3", "0.1"),
                    ("1", "4", "ok", "false", "0.3", "0.1"),
                ],
                true,
            ),
            &by_kp(),
        );
        assert!(
            e.contains("candidate controller.kp=1 has training case manoeuvre.speed_m_s=4 twice"),
            "{e}"
        );
        let e = error(
            "case,controller.kp,status,rollover\n0,1,ok,false\n",
            &by_kp(),
        );
        assert!(e.contains("no column `min_index_polygon`"), "{e}");
    }

    #[test]
    fn the_folder_is_read_and_the_files_are_written() {
        let dir = std::env::temp_dir().join(format!("sim_tools_tune_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let e = rank_folder(&dir, &by_kp())
            .expect_err("no folder")
            .to_string();
        assert!(e.contains("no such folder"), "{e}");
        std::fs::create_dir_all(&dir).expect("folder");
        let e = rank_folder(&dir, &by_kp())
            .expect_err("no table")
            .to_string();
        assert!(e.contains("results.csv: no such file"), "{e}");
        std::fs::write(
            dir.join(RESULTS_FILE),
            table(
                &[
                    ("1", "4", "ok", "false", "0.3", "0.1"),
                    ("2", "4", "ok", "false", "0.4", "0.1"),
                ],
                true,
            ),
        )
        .expect("results");
        let r = rank_folder(&dir, &by_kp()).expect("ranks");
        assert_eq!(r.sweep, None);
        let files = r.write_files(&dir.join(TUNE_STEM)).expect("written");
        assert_eq!(files, [dir.join("tune.csv"), dir.join("tune.md")]);
        let csv = std::fs::read_to_string(&files[0]).expect("tune.csv");
        assert_eq!(csv.lines().nth(1), Some("1,2,1,0,0,0.4,0.1,,true"), "{csv}");
        let md = std::fs::read_to_string(&files[1]).expect("tune.md");
        assert!(md.contains("Best: **controller.kp=2**"), "{md}");
        let json = r.to_json(&files);
        assert_eq!(json["candidates"][0]["values"]["controller.kp"], "2");
        assert_eq!(json["candidates"][0]["best"], true);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
