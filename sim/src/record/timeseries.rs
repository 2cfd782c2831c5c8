//! `timeseries.csv`: one header row with units, then one row per logged step.

use super::RecordError;
use super::columns::{metric_columns, metric_values};
use crate::metrics::{Metrics, ResultHasher};
use std::fs::File;
use std::path::{Path, PathBuf};

/// The file name of the time series in a run's output directory.
pub const TIMESERIES_FILE: &str = "timeseries.csv";

/// Rows between flushes: at most this many rows are lost if the process is killed outright
/// (a failing run that returns an error, or panics, flushes on drop and loses none).
pub const DEFAULT_FLUSH_EVERY_ROWS: u64 = 10;

/// Writes the time series row by row, straight to its final path.
///
/// Values are written by `ryu`: the shortest text that parses back to the same bits (with an
/// exponent for very small or large magnitudes; NaN as `NaN`, infinities as `inf` and `-inf`),
/// at about half the cost of `{:?}`, which wrote the same values before (its texts differ only
/// in where the exponent starts). The same values, in the same order, go into the
/// [`ResultHasher`].
#[derive(Debug)]
pub struct TimeseriesWriter {
    path: PathBuf,
    // csv's writer flushes its buffer when dropped, so a run that stops early keeps its rows.
    out: csv::Writer<File>,
    columns: Vec<String>,
    extra: usize,
    hasher: ResultHasher,
    rows: u64,
    flush_every_rows: u64,
    values: Vec<f64>,
}

impl TimeseriesWriter {
    /// Create (or truncate) the file at `path` and write the header: the metric columns, then
    /// `extra_columns` (for example controller signals, named with their units). Extra names
    /// must be non-empty, of ASCII letters, digits and `_`, unique, and not a metric column.
    pub fn create(path: &Path, extra_columns: &[&str]) -> Result<Self, RecordError> {
        let mut columns = metric_columns();
        check_extra(&columns, extra_columns)?;
        columns.extend(extra_columns.iter().map(|s| s.to_string()));
        let file = File::create(path).map_err(|source| RecordError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut w = Self {
            path: path.to_path_buf(),
            out: csv::Writer::from_writer(file),
            values: Vec::with_capacity(columns.len()),
            extra: extra_columns.len(),
            columns,
            hasher: ResultHasher::new(),
            rows: 0,
            flush_every_rows: DEFAULT_FLUSH_EVERY_ROWS,
        };
        let header = w.out.write_record(&w.columns);
        w.csv(header)?;
        w.flush()?;
        Ok(w)
    }

    /// Flush after every `rows` rows (at least 1).
    pub fn with_flush_every(mut self, rows: u64) -> Self {
        self.flush_every_rows = rows.max(1);
        self
    }

    /// All column names, metric columns first.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The hash of every value written so far.
    pub fn hash(&self) -> &ResultHasher {
        &self.hasher
    }

    /// Append one row: the step's metrics and the extra columns' values.
    pub fn write(&mut self, m: &Metrics, extra: &[f64]) -> Result<(), RecordError> {
        if extra.len() != self.extra {
            return Err(RecordError::ExtraValues {
                expected: self.extra,
                got: extra.len(),
            });
        }
        let mut values = std::mem::take(&mut self.values);
        values.clear();
        metric_values(m, &mut values);
        values.extend_from_slice(extra);
        debug_assert_eq!(values.len(), self.columns.len());
        let written = self.write_values(&values);
        self.values = values;
        written?;
        self.rows += 1;
        if self.rows.is_multiple_of(self.flush_every_rows) {
            self.flush()?;
        }
        Ok(())
    }

    fn write_values(&mut self, values: &[f64]) -> Result<(), RecordError> {
        // Each number as the shortest text that reads back as the same number.
        let mut cell = ryu::Buffer::new();
        for &v in values {
            self.hasher.update(v);
            let r = self.out.write_field(cell.format(v));
            self.csv(r)?;
        }
        let r = self.out.write_record(None::<&[u8]>);
        self.csv(r)
    }

    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.out.flush().map_err(|source| RecordError::Io {
            path: self.path.clone(),
            source,
        })
    }

    /// Flush and close; the hash of everything written.
    pub fn finish(mut self) -> Result<ResultHasher, RecordError> {
        self.flush()?;
        Ok(self.hasher)
    }

    fn csv(&self, r: csv::Result<()>) -> Result<(), RecordError> {
        r.map_err(|source| RecordError::Csv {
            path: self.path.clone(),
            source,
        })
    }
}

fn check_extra(metric: &[String], extra: &[&str]) -> Result<(), RecordError> {
    let mut problems = Vec::new();
    for (k, name) in extra.iter().enumerate() {
        if name.is_empty() {
            problems.push(format!("column {} has an empty name", metric.len() + k + 1));
        } else if !name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
            problems.push(format!(
                "`{name}` may only have ASCII letters, digits and `_`"
            ));
        }
        if metric.iter().any(|m| m == name) {
            problems.push(format!("`{name}` is a metric column"));
        }
        if extra[..k].contains(name) {
            problems.push(format!("`{name}` is given twice"));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(RecordError::ExtraColumns { problems })
    }
}

/// A time series read back: column names and every row's values, in the file's order.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeseries {
    pub columns: Vec<String>,
    /// `rows[k][i]` is row k's value in `columns[i]`.
    pub rows: Vec<Vec<f64>>,
}

impl Timeseries {
    /// Read a whole time series (as [`TimeseriesWriter`] wrote it: every value back to the same
    /// bits, `NaN`, `inf` and `-inf` included).
    pub fn read(path: &Path) -> Result<Self, RecordError> {
        Self::read_some(path, None)
    }

    /// Read only `columns`, in that order.
    pub fn read_columns(path: &Path, columns: &[&str]) -> Result<Self, RecordError> {
        Self::read_some(path, Some(columns))
    }

    fn read_some(path: &Path, wanted: Option<&[&str]>) -> Result<Self, RecordError> {
        let csv_err = |source| RecordError::Csv {
            path: path.to_path_buf(),
            source,
        };
        let mut reader = csv::Reader::from_path(path).map_err(csv_err)?;
        let header: Vec<String> = reader
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(String::from)
            .collect();
        let (columns, index): (Vec<String>, Vec<usize>) = match wanted {
            None => (header.clone(), (0..header.len()).collect()),
            Some(names) => names
                .iter()
                .map(|&name| {
                    let i = header.iter().position(|h| h == name).ok_or_else(|| {
                        RecordError::NoSuchColumn {
                            path: path.to_path_buf(),
                            column: name.to_owned(),
                        }
                    })?;
                    Ok((name.to_owned(), i))
                })
                .collect::<Result<Vec<_>, RecordError>>()?
                .into_iter()
                .unzip(),
        };
        let mut rows = Vec::new();
        for (line, record) in reader.records().enumerate() {
            let record = record.map_err(csv_err)?;
            let row = index
                .iter()
                .map(|&i| parse_cell(record.get(i).unwrap_or("")))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| RecordError::NotANumber {
                    path: path.to_path_buf(),
                    row: line + 2,
                })?;
            rows.push(row);
        }
        Ok(Self { columns, rows })
    }

    /// The index of a column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// One column's values, row by row.
    pub fn values(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// A cell as the writer prints it (or as `{:?}` wrote it before): any number, `NaN`, `inf` or
/// `-inf`.
pub fn parse_cell(s: &str) -> Option<f64> {
    match s.trim() {
        "NaN" => Some(f64::NAN),
        "inf" => Some(f64::INFINITY),
        "-inf" => Some(f64::NEG_INFINITY),
        t => t.parse().ok(),
    }
}
