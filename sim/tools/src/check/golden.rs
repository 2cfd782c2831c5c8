//! Golden traces: a few time-series channels, decimated, kept as a small CSV beside the scenario
//! and compared point by point with per-channel tolerances.
//!
//! The file: `#` comment lines, then a header `time_s,<channel>,...`, then one row per sample,
//! every value written so that it reads back to the same bits.

use serde::Serialize;
use sim::record::{RecordError, Timeseries, parse_cell};
use sim::scenario::Golden;
use std::path::{Path, PathBuf};

/// Samples of chosen channels: `rows[k][0]` is the time, then the channels in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub channels: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// How a run's trace compared with its golden file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoldenOutcome {
    pub file: String,
    pub passed: bool,
    /// Samples compared.
    pub samples: usize,
    /// The first few disagreements, each with its channel, time and tolerance.
    pub mismatches: Vec<String>,
    /// Disagreements in all (beyond the listed ones too).
    pub mismatch_count: usize,
}

/// Two samples' times are the same within this, s (times are sums of f64 steps).
const TIME_TOL_S: f64 = 1e-6;
/// Disagreements listed in a report; the rest are only counted.
const LISTED_MISMATCHES: usize = 5;

/// Why a trace could not be read or compared. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// The run's time series.
    #[error(transparent)]
    Timeseries(sim::record::RecordError),
    #[error("expect.golden.channels: `{0}` is not a column of the run's time series")]
    NoSuchChannel(String),
    #[error(
        "{}: cannot read the golden trace; `chassis-sim check --update-golden` writes it",
        path.display()
    )]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: no header line", path.display())]
    NoHeader { path: PathBuf },
    #[error("{}: the header must be `time_s,<channel>,...`, found `{header}`", path.display())]
    Header { path: PathBuf, header: String },
    #[error("{}:{line}: a value is not a number", path.display())]
    NotANumber { path: PathBuf, line: usize },
    #[error("{}:{line}: {values} values, the header has {columns}", path.display())]
    RowLength {
        path: PathBuf,
        line: usize,
        values: usize,
        columns: usize,
    },
    #[error(
        "{file}: the golden file's channels [{}] are not the scenario's [{}]; \
         rewrite it with `chassis-sim check --update-golden`",
        found.join(", "),
        expected.join(", ")
    )]
    Channels {
        file: String,
        found: Vec<String>,
        expected: Vec<String>,
    },
}

/// Read `channels` from a run's `timeseries.csv`, keeping the rows at whole multiples of
/// `every_s`.
pub fn decimate(
    timeseries: &Path,
    channels: &[String],
    every_s: f64,
) -> Result<Trace, GoldenError> {
    let names: Vec<&str> = std::iter::once("time_s")
        .chain(channels.iter().map(String::as_str))
        .collect();
    let series = Timeseries::read_columns(timeseries, &names).map_err(|e| match e {
        RecordError::NoSuchColumn { column, .. } => GoldenError::NoSuchChannel(column),
        e => GoldenError::Timeseries(e),
    })?;
    let rows = series
        .rows
        .into_iter()
        .filter(|row| {
            let k = (row[0] / every_s).round();
            k >= 1.0 && (row[0] - k * every_s).abs() <= TIME_TOL_S
        })
        .collect();
    Ok(Trace {
        channels: channels.to_vec(),
        rows,
    })
}

/// Read a golden file. Errors name the file and the line.
pub fn read(path: &Path) -> Result<Trace, GoldenError> {
    let text = std::fs::read_to_string(path).map_err(|source| GoldenError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| GoldenError::NoHeader {
        path: path.to_path_buf(),
    })?;
    let cells: Vec<&str> = header.split(',').map(str::trim).collect();
    if cells.first() != Some(&"time_s") || cells.len() < 2 {
        return Err(GoldenError::Header {
            path: path.to_path_buf(),
            header: header.to_owned(),
        });
    }
    let channels: Vec<String> = cells[1..].iter().map(|c| (*c).to_owned()).collect();
    let mut rows = Vec::new();
    for (i, line) in lines {
        let row = line
            .split(',')
            .map(parse_cell)
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| GoldenError::NotANumber {
                path: path.to_path_buf(),
                line: i + 1,
            })?;
        if row.len() != cells.len() {
            return Err(GoldenError::RowLength {
                path: path.to_path_buf(),
                line: i + 1,
                values: row.len(),
                columns: cells.len(),
            });
        }
        rows.push(row);
    }
    Ok(Trace { channels, rows })
}

/// The golden file's text for `trace`, with a comment saying where it came from.
pub fn render(trace: &Trace, scenario_file: &str) -> String {
    let mut out = format!(
        "# Golden trace of {scenario_file}: a recording of the model's behaviour when it was\n\
         # written, not a measured truth. Rewrite only on purpose: chassis-sim check --update-golden\n"
    );
    out.push_str("time_s");
    for c in &trace.channels {
        out.push(',');
        out.push_str(c);
    }
    out.push('\n');
    for row in &trace.rows {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Compare a run's trace with the golden one under `spec`'s tolerances.
pub fn compare(spec: &Golden, run: &Trace, golden: &Trace) -> Result<GoldenOutcome, GoldenError> {
    let file = spec.file.display().to_string();
    if golden.channels != spec.channels {
        return Err(GoldenError::Channels {
            file,
            found: golden.channels.clone(),
            expected: spec.channels.clone(),
        });
    }
    let mut mismatches = Vec::new();
    let mut count = 0;
    let mut note = |m: String| {
        count += 1;
        if mismatches.len() < LISTED_MISMATCHES {
            mismatches.push(m);
        }
    };
    if run.rows.len() != golden.rows.len() {
        note(format!(
            "the run has {} samples, the golden trace {}",
            run.rows.len(),
            golden.rows.len()
        ));
    }
    let tolerances: Vec<_> = spec.channels.iter().map(|c| spec.tolerance(c)).collect();
    for (r, g) in run.rows.iter().zip(&golden.rows) {
        if (r[0] - g[0]).abs() > TIME_TOL_S {
            note(format!(
                "sample at t = {} s against golden t = {} s",
                r[0], g[0]
            ));
            continue;
        }
        for (i, tol) in tolerances.iter().enumerate() {
            let (a, b) = (r[i + 1], g[i + 1]);
            if !tol.allows(a, b) {
                note(format!(
                    "{} at t = {} s: {a} against golden {b} (tolerance {} + {}·|golden|)",
                    spec.channels[i], r[0], tol.abs_tol, tol.rel_tol
                ));
            }
        }
    }
    Ok(GoldenOutcome {
        file,
        passed: count == 0,
        samples: run.rows.len().min(golden.rows.len()),
        mismatches,
        mismatch_count: count,
    })
}
