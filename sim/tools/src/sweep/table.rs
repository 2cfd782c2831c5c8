//! `results.csv`, one row per finished case: written from the case records ([`results_csv`])
//! and read back ([`ResultsTable`]) by what ranks or compares a sweep's cases. The one place
//! that knows the file's columns.

use super::Sweep;
use super::SweepRunError;
use super::record::{CaseRecord, CaseStatus};
use sim::metrics::FIGURES;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One row per finished case.
pub const RESULTS_FILE: &str = "results.csv";

/// `results.csv`: `case`, the Monte-Carlo sample and its seed (if any), one column per axis and
/// drawn parameter, `status`, `rollover`, every summary figure, `result_hash`, `error`. Rows in
/// case order; numbers printed shortest-exact, so the file is the same wherever it is written.
pub fn results_csv(sweep: &Sweep, records: &BTreeMap<usize, CaseRecord>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mc = sweep.monte_carlo.is_some();
    let mut header: Vec<String> = vec!["case".into()];
    if mc {
        header.extend(["sample".into(), "sample_seed".into()]);
    }
    header.extend(sweep.axes.iter().map(|a| a.name.clone()));
    if let Some(m) = &sweep.monte_carlo {
        header.extend(m.vary.keys().cloned());
    }
    header.extend(["status".into(), "rollover".into()]);
    header.extend(FIGURES.iter().map(|f| (*f).to_owned()));
    header.extend(["result_hash".into(), "error".into()]);
    // Writing into a Vec cannot fail.
    let _ = w.write_record(&header);
    for r in records.values() {
        let mut row: Vec<String> = vec![r.case.id.to_string()];
        if mc {
            row.push(r.case.sample.map(|s| s.to_string()).unwrap_or_default());
            row.push(
                r.case
                    .sample_seed
                    .map(|s| s.to_string())
                    .unwrap_or_default(),
            );
        }
        row.extend(r.case.params.iter().map(|(_, v)| v.clone()));
        row.push(r.status.as_str().into());
        row.push(r.rollover.map(|b| b.to_string()).unwrap_or_default());
        row.extend(
            FIGURES
                .iter()
                .map(|f| r.figure(f).map(|v| v.to_string()).unwrap_or_default()),
        );
        row.push(r.result_hash.clone().unwrap_or_default());
        row.push(r.error.clone().unwrap_or_default());
        let _ = w.write_record(&row);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// `results.csv` read back: the header and the rows, each row's status and rollover checked as
/// it is read; a figure is checked where it is asked for ([`ResultsRow::figure`]), so a table
/// from another build with figures this one does not know still reads.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultsTable {
    /// Where it was read from, for messages.
    pub path: PathBuf,
    pub header: Vec<String>,
    pub rows: Vec<ResultsRow>,
}

/// One row of `results.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultsRow {
    /// The row's line in the file (the header is line 1).
    pub line: u64,
    /// Every field as written, trimmed.
    pub fields: Vec<String>,
    pub status: CaseStatus,
    /// Empty for a case that could not run.
    pub rollover: Option<bool>,
}

impl ResultsTable {
    /// The table in `text`, read from `path`. Refused, naming the line, the column and its
    /// name: an empty file (no header), a header without `status`, a row of another width, a
    /// status other than `ok`, `failed` or `error`, a rollover other than `true`, `false` or
    /// empty.
    pub fn parse(path: &Path, text: &str) -> Result<Self, SweepRunError> {
        let bad = |message: String| SweepRunError::Read {
            path: path.to_path_buf(),
            message,
        };
        if text.trim().is_empty() {
            return Err(bad(
                "the file is empty: no header (a sweep's results.csv opens with its column \
                 names)"
                    .into(),
            ));
        }
        let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| bad(format!("cannot read the header: {e}")))?
            .iter()
            .map(|h| h.trim().to_owned())
            .collect();
        let mut table = Self {
            path: path.to_path_buf(),
            header,
            rows: Vec::new(),
        };
        let status = table.column("status")?;
        let rollover = table.column("rollover")?;
        for record in reader.records() {
            let record = record.map_err(|e| bad(e.to_string()))?;
            let line = record.position().map_or(0, csv::Position::line);
            let fields: Vec<String> = record.iter().map(|f| f.trim().to_owned()).collect();
            let mut row = ResultsRow {
                line,
                fields,
                status: CaseStatus::Error,
                rollover: None,
            };
            row.status = match row.field(status) {
                "ok" => CaseStatus::Ok,
                "failed" => CaseStatus::Failed,
                "error" => CaseStatus::Error,
                other => {
                    return Err(table.bad_field(
                        &row,
                        status,
                        &format!("`{other}` is not a status (ok, failed or error)"),
                    ));
                }
            };
            row.rollover = match row.field(rollover) {
                "" => None,
                "true" => Some(true),
                "false" => Some(false),
                other => {
                    return Err(table.bad_field(
                        &row,
                        rollover,
                        &format!("`{other}` (expected true, false or nothing)"),
                    ));
                }
            };
            table.rows.push(row);
        }
        Ok(table)
    }

    /// The column named `name`, if there is one.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The column named `name`; a table without it is refused.
    pub fn column(&self, name: &str) -> Result<usize, SweepRunError> {
        self.find(name).ok_or_else(|| SweepRunError::Read {
            path: self.path.clone(),
            message: format!("no column `{name}`"),
        })
    }

    /// The columns of the case's parameters: those between the case's number (and its sample)
    /// and `status`.
    pub fn parameter_columns(&self) -> Vec<String> {
        let status = self.find("status").unwrap_or(self.header.len());
        self.header[..status]
            .iter()
            .filter(|h| !matches!(h.as_str(), "case" | "sample" | "sample_seed"))
            .cloned()
            .collect()
    }

    /// A field's mistake, naming the line, the column (1-based, as an editor counts them) and
    /// its name.
    pub fn bad_field(&self, row: &ResultsRow, column: usize, problem: &str) -> SweepRunError {
        SweepRunError::Read {
            path: self.path.clone(),
            message: format!(
                "line {}, column {} (`{}`): {problem}",
                row.line,
                column + 1,
                self.header.get(column).map_or("", String::as_str)
            ),
        }
    }

    /// The number in `row`'s column `column`: `None` where the field is empty; refused where
    /// it is not a number, or not a finite one (`NaN`, `inf`: no run's figure is either).
    pub fn figure(&self, row: &ResultsRow, column: usize) -> Result<Option<f64>, SweepRunError> {
        let text = row.field(column);
        if text.is_empty() {
            return Ok(None);
        }
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            Ok(_) => Err(self.bad_field(row, column, &format!("`{text}` is not a finite number"))),
            Err(_) => Err(self.bad_field(row, column, &format!("`{text}` is not a number"))),
        }
    }
}

impl ResultsRow {
    /// The field of column `column` as written (empty past the row's end).
    pub fn field(&self, column: usize) -> &str {
        self.fields.get(column).map_or("", String::as_str)
    }
}
